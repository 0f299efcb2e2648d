"""phase_space: the low-level phase-space motion planner (paper Sections III-A and V).

- keyframes: :class:`KeyframeGrid`, the abstraction map T and its cells T^-1(q).
- modes (one :class:`LocomotionMode` interface): :class:`PIPM`, :class:`PM`, :class:`SLM`,
  :class:`MMCM`.
- switches: :func:`pipm_switch` (closed form), :func:`contact_switch` (Definition 1),
  :func:`lateral_foot_placement` (Newton-Raphson).
- planning: :class:`StepCommand` -> :func:`plan_steps` -> :class:`Plan`;
  ``plan.sample(t)`` -> :class:`Reference`.
- geometry shared with the world builder: :mod:`wbl_mujoco.phase_space.geometry`.
"""

from wbl_mujoco.phase_space.commands import DEFAULT_ACTION, StepCommand, commands_from_steps
from wbl_mujoco.phase_space.errors import ModeNotConfigured, PlanError
from wbl_mujoco.phase_space.keyframes import Cell, KeyframeGrid
from wbl_mujoco.phase_space.mmcm import MMCM, ContactForces
from wbl_mujoco.phase_space.mode import LocomotionMode, PhaseState, Piece
from wbl_mujoco.phase_space.params import PlannerParams
from wbl_mujoco.phase_space.pipm import PIPM
from wbl_mujoco.phase_space.plan import (
    LIMBS,
    ContactInterval,
    Plan,
    PlannedStep,
    Reference,
    Segment,
)
from wbl_mujoco.phase_space.planner import plan_steps
from wbl_mujoco.phase_space.pm import PM
from wbl_mujoco.phase_space.slm import SLM
from wbl_mujoco.phase_space.switch import (
    contact_switch,
    find_switch,
    lateral_foot_closed_form,
    lateral_foot_placement,
    pipm_switch,
)

__all__ = [
    "DEFAULT_ACTION", "LIMBS", "MMCM", "PIPM", "PM", "SLM", "Cell", "ContactForces",
    "ContactInterval", "KeyframeGrid", "LocomotionMode", "ModeNotConfigured", "PhaseState",
    "Piece", "Plan", "PlanError", "PlannedStep", "PlannerParams", "Reference", "Segment",
    "StepCommand", "commands_from_steps", "contact_switch", "find_switch",
    "lateral_foot_closed_form", "lateral_foot_placement", "pipm_switch", "plan_steps",
]
