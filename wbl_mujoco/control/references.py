"""Value types crossing from the planner into the controller (frozen; arrays are copies).

All quantities are in the world frame: positions [m], rotations (3, 3) frame to world,
twists (6,) = (linear [m/s], angular [rad/s]) and their accelerations (6,) [m/s²], [rad/s²].
Joint vectors are in Pinocchio layout (q (29,) with quaternion (x, y, z, w), v (28,)).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import numpy.typing as npt

from wbl_mujoco.control.finite import all_finite
from wbl_mujoco.exceptions import WblError
from wbl_mujoco.robot.model import SIDES


def _arr(value: npt.ArrayLike, shape: tuple[int, ...], what: str) -> np.ndarray:
    arr = np.array(value, dtype=np.float64)
    if arr.shape != shape or not all_finite(arr):
        raise WblError(f"{what} must be finite with shape {shape}, got {arr.shape}")
    arr.setflags(write=False)
    return arr


@dataclass(frozen=True, eq=False)
class CoMReference:
    """CoM position [m], velocity [m/s] and acceleration [m/s²] (3,) each."""

    position: np.ndarray
    velocity: np.ndarray = field(default_factory=lambda: np.zeros(3))
    acceleration: np.ndarray = field(default_factory=lambda: np.zeros(3))

    def __post_init__(self) -> None:
        object.__setattr__(self, "position", _arr(self.position, (3,), "CoM position"))
        object.__setattr__(self, "velocity", _arr(self.velocity, (3,), "CoM velocity"))
        object.__setattr__(
            self, "acceleration", _arr(self.acceleration, (3,), "CoM acceleration")
        )


@dataclass(frozen=True, eq=False)
class FrameReference:
    """Pose, twist and acceleration of a frame (sole or grasp site, torso)."""

    position: np.ndarray
    rotation: np.ndarray = field(default_factory=lambda: np.eye(3))
    velocity: np.ndarray = field(default_factory=lambda: np.zeros(6))
    acceleration: np.ndarray = field(default_factory=lambda: np.zeros(6))

    def __post_init__(self) -> None:
        object.__setattr__(self, "position", _arr(self.position, (3,), "frame position"))
        object.__setattr__(self, "rotation", _arr(self.rotation, (3, 3), "frame rotation"))
        object.__setattr__(self, "velocity", _arr(self.velocity, (6,), "frame twist"))
        object.__setattr__(
            self, "acceleration", _arr(self.acceleration, (6,), "frame acceleration")
        )


@dataclass(frozen=True, eq=False)
class TaskReferences:
    """What the planner asks of the whole body at one instant.

    Attributes:
        com: CoM reference.
        feet: per side (left, right) the sole-frame reference, or None to hold the pose the
            foot had when it last touched down (stance feet normally pass None).
        hands: per side the grasp-site reference (position used; orientation free), or None to
            leave the hand to the posture reference.
        torso_rotation: torso orientation (3, 3) [frame to world], or None for upright with the
            heading of the initial pose.
    """

    com: CoMReference
    feet: tuple[FrameReference | None, FrameReference | None] = (None, None)
    hands: tuple[FrameReference | None, FrameReference | None] = (None, None)
    torso_rotation: np.ndarray | None = None

    def __post_init__(self) -> None:
        if len(self.feet) != len(SIDES) or len(self.hands) != len(SIDES):
            raise WblError("TaskReferences: feet and hands are (left, right) pairs")
        if self.torso_rotation is not None:
            object.__setattr__(
                self, "torso_rotation", _arr(self.torso_rotation, (3, 3), "torso rotation")
            )


@dataclass(frozen=True, eq=False)
class JointReference:
    """Kinematically feasible whole-body reference from the IK layer (Pinocchio layout).

    Attributes:
        q: (29,) configuration; v: (28,) velocity.
    """

    q: np.ndarray
    v: np.ndarray


Normal = tuple[float, float, float]
"""A contact surface's unit normal in the world frame (pointing out of the surface, into the
robot)."""


@dataclass(frozen=True)
class SupportSet:
    """Which limbs are rigid contacts of the QP in the current phase.

    Feet are surface contacts (four corners, unilateral, friction pyramids). Hands are point
    contacts of one of two kinds, per hand in ``hand_normals``: None, a grasp (bilateral, a
    handle held in the hand: PM); a unit normal n (world frame), a push on a surface
    (unilateral: a friction pyramid about n and a normal force >= 0; MMCM on a rail top,
    n = +z). A foot in ``heel_off`` rests on its toe edge only (:class:`~wbl_mujoco.control.
    contact.ToeContact`: two corners, pitch about the edge free); the controller sets it for a
    trailing stance foot at its dorsiflexion limit (:class:`~wbl_mujoco.control.heel_off.
    HeelOffRule`), the planner's contact set does not.
    """

    left_foot: bool = True
    right_foot: bool = True
    left_hand: bool = False
    right_hand: bool = False
    hand_normals: tuple[Normal | None, Normal | None] = (None, None)
    heel_off: tuple[bool, bool] = (False, False)

    @property
    def feet(self) -> tuple[bool, bool]:
        return (self.left_foot, self.right_foot)

    @property
    def hands(self) -> tuple[bool, bool]:
        return (self.left_hand, self.right_hand)

    @property
    def names(self) -> tuple[str, ...]:
        """Active contact names, e.g. ``("left_foot", "right_foot")``."""
        flags = {
            "left_foot": self.left_foot,
            "right_foot": self.right_foot,
            "left_hand": self.left_hand,
            "right_hand": self.right_hand,
        }
        return tuple(name for name, on in flags.items() if on)

    def __post_init__(self) -> None:
        if not any((self.left_foot, self.right_foot, self.left_hand, self.right_hand)):
            raise WblError("SupportSet: at least one contact must be active (no flight phases)")
        if len(self.hand_normals) != len(SIDES):
            raise WblError("SupportSet: hand_normals is a (left, right) pair")
        if len(self.heel_off) != len(SIDES) or any(
                h and not f for h, f in zip(self.heel_off, self.feet, strict=True)):
            raise WblError("SupportSet: heel_off is a (left, right) pair of supporting feet")
        for n in self.hand_normals:
            if n is not None and (len(n) != 3 or not np.all(np.isfinite(n))
                                  or abs(float(np.linalg.norm(n)) - 1.0) > 1e-6):
                raise WblError(f"SupportSet: a push normal must be a finite unit 3-vector, got {n}")


DOUBLE_SUPPORT = SupportSet()
LEFT_SUPPORT = SupportSet(left_foot=True, right_foot=False)
RIGHT_SUPPORT = SupportSet(left_foot=False, right_foot=True)


@dataclass(frozen=True, eq=False)
class Phase:
    """What the controller is asked at one instant: the references and the contact set."""

    references: TaskReferences
    support: SupportSet
