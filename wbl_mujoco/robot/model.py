"""Names and paths of the wbl_mujoco humanoid (``models/humanoid.xml``).

This module is the one definition of the robot's names that the other layers import: joint
order, actuator names, feet, soles, corner contacts, hands and grasp sites. The names are
*unprefixed*; in a composed scene the robot is attached with a prefix (e.g. ``"robot/"``) and
:class:`wbl_mujoco.robot.robot_index.RobotIndex` resolves ``prefix + name``.

Joint order (:data:`JOINT_NAMES`) is the order of Pinocchio's actuated coordinates
(``q[7:]``, ``v[6:]``) and of every joint-space vector the project passes between layers
(references, torques): left leg, right leg, waist, left arm, right arm. Actuators carry the name
of the joint they drive, so :data:`ACTUATOR_NAMES` equals :data:`JOINT_NAMES`.
"""

from __future__ import annotations

import os
from pathlib import Path
from typing import Final

from wbl_mujoco.exceptions import WblError

SIDES: Final = ("left", "right")
"""Limb sides, in the order used by every per-side tuple below."""

ROOT_BODY: Final = "pelvis"
ROOT_JOINT: Final = "root"
TORSO_BODY: Final = "torso"
HEAD_SITE: Final = "head"
TRACK_CAMERA: Final = "track"
HOME_KEY: Final = "home"

LEG_JOINTS: Final = (
    "hip_yaw",
    "hip_roll",
    "hip_pitch",
    "knee",
    "ankle_pitch",
    "ankle_roll",
)
"""Leg joints from the pelvis to the foot, without the side prefix."""

WAIST_JOINTS: Final = ("waist_yaw", "waist_pitch")

ARM_JOINTS: Final = ("shoulder_pitch", "shoulder_roll", "shoulder_yaw", "elbow")
"""Arm joints from the torso to the hand, without the side prefix."""


def _side(side: str, names: tuple[str, ...]) -> tuple[str, ...]:
    return tuple(f"{side}_{n}" for n in names)


LEFT_LEG_JOINTS: Final = _side("left", LEG_JOINTS)
RIGHT_LEG_JOINTS: Final = _side("right", LEG_JOINTS)
LEFT_ARM_JOINTS: Final = _side("left", ARM_JOINTS)
RIGHT_ARM_JOINTS: Final = _side("right", ARM_JOINTS)

JOINT_NAMES: Final = (
    LEFT_LEG_JOINTS + RIGHT_LEG_JOINTS + WAIST_JOINTS + LEFT_ARM_JOINTS + RIGHT_ARM_JOINTS
)
"""All actuated (hinge) joints, in Pinocchio order; 22 joints."""

ACTUATOR_NAMES: Final = JOINT_NAMES
"""One torque motor (gear 1) per joint, named like the joint."""

NUM_JOINTS: Final = len(JOINT_NAMES)
NQ: Final = 7 + NUM_JOINTS
"""Configuration size of the robot (free-flyer position + quaternion, then joints)."""
NV: Final = 6 + NUM_JOINTS
"""Velocity size of the robot (free-flyer twist, then joints)."""

FOOT_BODIES: Final = ("left_foot", "right_foot")
SOLE_SITES: Final = ("left_sole", "right_sole")
"""Sites at the centre of each sole, on the sole plane, z axis normal to the sole."""
TOE_SITES: Final = ("left_toe", "right_toe")
"""Sites at the middle of each sole's toe edge (the line through the two front corner
contacts), axes those of the sole site: the hinge of a heel-off stance foot."""
HAND_BODIES: Final = ("left_hand", "right_hand")
GRASP_SITES: Final = ("left_grasp", "right_grasp")
"""Sites at the palm centre of each hand (where a handle ``connect`` equality attaches)."""

NUM_CORNERS: Final = 4
CORNER_GEOMS: Final = tuple(
    tuple(f"{side}_foot_c{i}" for i in range(NUM_CORNERS)) for side in SIDES
)
"""Per side, the four sole-corner contact spheres: c0 toe-left, c1 toe-right, c2 heel-right,
c3 heel-left (clockwise seen from above)."""

CORNER_RADIUS: Final = 0.01
"""Radius of each corner sphere [m]; its lowest point lies on the sole plane."""

FOOT_LENGTH: Final = 0.24
"""Sole length along the foot x axis [m]."""
FOOT_WIDTH: Final = 0.11
"""Sole width along the foot y axis [m]."""

MODELS_DIR_ENV: Final = "WBL_MODELS_DIR"
"""Environment variable that, when set, replaces the repository's ``models/`` folder."""


def models_dir() -> Path:
    """Folder holding ``humanoid.xml``: ``$WBL_MODELS_DIR`` if set, else the repo's ``models/``.

    The package is installed editable, so the repository root is two levels above this package.
    """
    override = os.environ.get(MODELS_DIR_ENV)
    if override:
        return Path(override).expanduser().resolve()
    return Path(__file__).resolve().parents[2] / "models"


def humanoid_xml() -> Path:
    """Path of ``humanoid.xml``; raises :class:`WblError` naming the path when it is missing."""
    path = models_dir() / "humanoid.xml"
    if not path.is_file():
        raise WblError(
            f"{path}: humanoid model not found (set {MODELS_DIR_ENV} to the folder holding it)"
        )
    return path


HUMANOID_XML: Final = models_dir() / "humanoid.xml"
"""Path of the humanoid MJCF resolved at import time (use :func:`humanoid_xml` to re-resolve
after changing ``$WBL_MODELS_DIR``)."""
