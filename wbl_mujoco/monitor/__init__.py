"""Monitors: simulation relation, specification and physical checks of a run."""

from wbl_mujoco.monitor.base import Kind, Monitor, Violation
from wbl_mujoco.monitor.contacts import ContactReader, ContactState
from wbl_mujoco.monitor.physical import ContactMonitor, FallMonitor, GoalMonitor
from wbl_mujoco.monitor.relation import RelationMonitor, StepMeasurement, contact_set_matches
from wbl_mujoco.monitor.spec_monitor import SpecMonitor

__all__ = [
    "ContactMonitor",
    "ContactReader",
    "ContactState",
    "FallMonitor",
    "GoalMonitor",
    "Kind",
    "Monitor",
    "RelationMonitor",
    "SpecMonitor",
    "StepMeasurement",
    "Violation",
    "contact_set_matches",
]
