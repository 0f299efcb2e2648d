"""The humanoid in MuJoCo and Pinocchio from one MJCF file, and the state mapping between them.

Public API:

- :mod:`~wbl_mujoco.robot.model`: names (``JOINT_NAMES``, ``SOLE_SITES``, ``GRASP_SITES``,
  ``CORNER_GEOMS``, ...) and the path of ``models/humanoid.xml`` (``HUMANOID_XML``,
  ``humanoid_xml()``).
- :class:`PinocchioRobot` / :func:`build_pinocchio_model`: the Pinocchio model and frame ids.
- :class:`RobotIndex`: ids and addresses of the robot inside a (prefixed) scene MjModel.
- :class:`StateMap`: MuJoCo <-> Pinocchio conversion of q, v, accelerations and forces.
- :func:`flat_ground_model` / :func:`flat_ground_spec`: the robot alone on a floor, for tests.
"""

from wbl_mujoco.robot.flat_ground import copy_options, flat_ground_model, flat_ground_spec
from wbl_mujoco.robot.model import (
    ACTUATOR_NAMES,
    ARM_JOINTS,
    CORNER_GEOMS,
    FOOT_BODIES,
    GRASP_SITES,
    HAND_BODIES,
    HOME_KEY,
    HUMANOID_XML,
    JOINT_NAMES,
    LEG_JOINTS,
    NQ,
    NUM_JOINTS,
    NV,
    ROOT_BODY,
    ROOT_JOINT,
    SIDES,
    SOLE_SITES,
    TORSO_BODY,
    TRACK_CAMERA,
    WAIST_JOINTS,
    humanoid_xml,
)
from wbl_mujoco.robot.pinocchio_model import PinocchioRobot, build_pinocchio_model, frame_id
from wbl_mujoco.robot.robot_index import RobotIndex
from wbl_mujoco.robot.state import StateMap, quat_wxyz_to_matrix

__all__ = [
    "ACTUATOR_NAMES",
    "ARM_JOINTS",
    "CORNER_GEOMS",
    "FOOT_BODIES",
    "GRASP_SITES",
    "HAND_BODIES",
    "HOME_KEY",
    "HUMANOID_XML",
    "JOINT_NAMES",
    "LEG_JOINTS",
    "NQ",
    "NUM_JOINTS",
    "NV",
    "PinocchioRobot",
    "ROOT_BODY",
    "ROOT_JOINT",
    "RobotIndex",
    "SIDES",
    "SOLE_SITES",
    "StateMap",
    "TORSO_BODY",
    "TRACK_CAMERA",
    "WAIST_JOINTS",
    "build_pinocchio_model",
    "copy_options",
    "flat_ground_model",
    "flat_ground_spec",
    "frame_id",
    "humanoid_xml",
    "quat_wxyz_to_matrix",
]
