"""Monitors: simulation relation, specification and physical checks of a run."""

from wbl_mujoco.monitor.base import Kind, Monitor, Violation
from wbl_mujoco.monitor.spec_monitor import SpecMonitor

__all__ = ["Kind", "Monitor", "SpecMonitor", "Violation"]
