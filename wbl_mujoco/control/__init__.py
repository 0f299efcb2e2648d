"""Whole-body control: mink IK references + Pinocchio/ProxSuite inverse-dynamics QP -> torques.

Public API:

- :class:`WholeBodyController`: the closed loop (``reset(data)``, per phase
  ``set_support(SupportSet)``, per tick ``set_references(TaskReferences)`` then
  ``step(data) -> ControlInfo`` before ``mujoco.mj_step``).
- Value types: :class:`CoMReference`, :class:`FrameReference`, :class:`TaskReferences`,
  :class:`SupportSet` (and ``DOUBLE_SUPPORT``, ``LEFT_SUPPORT``, ``RIGHT_SUPPORT``),
  :class:`JointReference`, :class:`ControllerGains`.
- Building blocks: :class:`ReferenceIK` (mink layer, :class:`BoxObstacle` for stairs),
  :class:`WholeBodyQP`, :class:`QPResult`, :class:`RobotKinematics`, contacts
  :class:`SurfaceContact` / :class:`PointContact`, and the tasks in
  :mod:`wbl_mujoco.control.tasks`.
- :func:`phase_from_reference`: a phase-space planner sample -> :class:`Phase`.
- Test trajectories and trials: :class:`Trial`, :class:`Push`, :func:`stand_plan`,
  :func:`sway_plan`, :func:`shift_plan`, :class:`SingleStep`.
"""

from wbl_mujoco.control.contact import Contact, PointContact, SurfaceContact
from wbl_mujoco.control.controller import ControlInfo, WholeBodyController
from wbl_mujoco.control.gains import ControllerGains
from wbl_mujoco.control.ik import BoxObstacle, ReferenceIK
from wbl_mujoco.control.kinematics import RobotKinematics
from wbl_mujoco.control.plan_adapter import phase_from_reference
from wbl_mujoco.control.qp_result import QPResult
from wbl_mujoco.control.references import (
    DOUBLE_SUPPORT,
    LEFT_SUPPORT,
    RIGHT_SUPPORT,
    CoMReference,
    FrameReference,
    JointReference,
    Phase,
    SupportSet,
    TaskReferences,
)
from wbl_mujoco.control.sole_corners import sole_corners
from wbl_mujoco.control.step_plan import SingleStep
from wbl_mujoco.control.trial import (
    Push,
    Trial,
    TrialResult,
    shift_plan,
    stand_plan,
    sway_plan,
)
from wbl_mujoco.control.wbqp import WholeBodyQP

__all__ = [
    "DOUBLE_SUPPORT",
    "LEFT_SUPPORT",
    "RIGHT_SUPPORT",
    "BoxObstacle",
    "CoMReference",
    "Contact",
    "ControlInfo",
    "ControllerGains",
    "FrameReference",
    "JointReference",
    "Phase",
    "PointContact",
    "Push",
    "QPResult",
    "ReferenceIK",
    "RobotKinematics",
    "SingleStep",
    "SupportSet",
    "SurfaceContact",
    "TaskReferences",
    "Trial",
    "TrialResult",
    "WholeBodyController",
    "WholeBodyQP",
    "phase_from_reference",
    "shift_plan",
    "sole_corners",
    "stand_plan",
    "sway_plan",
]
