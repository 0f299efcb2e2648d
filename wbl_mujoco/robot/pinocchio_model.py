"""The humanoid as a Pinocchio model, built from the same MJCF file MuJoCo loads.

Pinocchio's MJCF parser turns the ``<freejoint name="root"/>`` of the first worldbody body
into a free flyer (``JointModelFreeFlyer``, q = (x, y, z, qx, qy, qz, qw), v = body-frame
(linear, angular)), reads each joint's ``armature`` and ``damping`` into ``model.armature`` and
``model.damping``, ``actuatorfrcrange`` into ``model.effortLimit``, and creates an operational
frame (``pin.FrameType.OP_FRAME``) for every ``<site>``, placed exactly as in the MJCF. So the
sole and grasp frames are the MJCF sites themselves; no frame is added here by hand.

:func:`build_pinocchio_model` checks that the parsed model has the layout the rest of the
project relies on: a free-flyer root and the actuated joints in
:data:`wbl_mujoco.robot.model.JOINT_NAMES` order.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pinocchio as pin

from wbl_mujoco.exceptions import WblError
from wbl_mujoco.robot.model import (
    GRASP_SITES,
    HAND_BODIES,
    JOINT_NAMES,
    NQ,
    NV,
    ROOT_JOINT,
    SOLE_SITES,
    TOE_SITES,
    TORSO_BODY,
    humanoid_xml,
)


@dataclass(frozen=True, eq=False)
class PinocchioRobot:
    """A Pinocchio model of the humanoid and the ids of the frames the controller uses.

    Attributes:
        model: the kinematic/dynamic model (nq = 29, nv = 28); ``model.armature`` holds the
            MJCF joint armature, so ``pin.crba`` matches MuJoCo's ``mj_fullM``.
        sole_frames: frame ids of ``left_sole``, ``right_sole`` (sole centres, on the sole).
        toe_frames: frame ids of ``left_toe``, ``right_toe`` (toe-edge middles, on the sole).
        grasp_frames: frame ids of ``left_grasp``, ``right_grasp`` (palm centres).
        hand_frames: body-frame ids of ``left_hand``, ``right_hand``.
        torso_frame: body-frame id of ``torso``.
        path: the MJCF file the model was built from.
    """

    model: pin.Model
    sole_frames: tuple[int, int]
    toe_frames: tuple[int, int]
    grasp_frames: tuple[int, int]
    hand_frames: tuple[int, int]
    torso_frame: int
    path: Path

    def frame_id(self, name: str) -> int:
        """Id of the frame ``name``; raises :class:`WblError` listing the frames that exist."""
        return frame_id(self.model, name)

    def neutral(self) -> np.ndarray:
        """Neutral configuration (origin, identity orientation, all joints 0), shape (nq,)."""
        return pin.neutral(self.model)

    def __repr__(self) -> str:
        return (
            f"PinocchioRobot(nq={self.model.nq}, nv={self.model.nv}, "
            f"mass={pin.computeTotalMass(self.model):.2f} kg, path={str(self.path)!r})"
        )


def frame_id(model: pin.Model, name: str) -> int:
    """Id of frame ``name`` in ``model``; raises :class:`WblError` listing the available ones."""
    if not model.existFrame(name):
        available = ", ".join(f.name for f in model.frames)
        raise WblError(f"frame {name!r} not in the Pinocchio model; available: {available}")
    return int(model.getFrameId(name))


def build_pinocchio_model(path: str | Path | None = None) -> PinocchioRobot:
    """Build the humanoid's Pinocchio model from its MJCF file.

    Args:
        path: MJCF file; defaults to :func:`wbl_mujoco.robot.model.humanoid_xml`.

    Returns:
        The model with the sole, grasp, hand and torso frame ids.

    Raises:
        WblError: the file is missing, or the parsed model does not have a free-flyer root
            named ``root`` followed by the joints of ``JOINT_NAMES`` in that order.
    """
    xml = humanoid_xml() if path is None else Path(path)
    if not xml.is_file():
        raise WblError(f"{xml}: MJCF file not found")
    # One-argument form: the MJCF free joint becomes the free flyer (the two-argument form with
    # an explicit root joint is deprecated in pin 4 and returns a (model, constraints) tuple).
    model = pin.buildModelFromMJCF(str(xml))
    if model.njoints < 2 or model.joints[1].shortname() != "JointModelFreeFlyer":
        raise WblError(f"{xml}: first joint is not a free joint (Pinocchio free flyer)")
    names = tuple(model.names[2:])
    if model.names[1] != ROOT_JOINT or names != JOINT_NAMES:
        raise WblError(
            f"{xml}: joints {(model.names[1],) + names} differ from the expected "
            f"{(ROOT_JOINT,) + JOINT_NAMES}"
        )
    if model.nq != NQ or model.nv != NV:
        raise WblError(f"{xml}: nq={model.nq}, nv={model.nv}; expected {NQ}, {NV}")
    return PinocchioRobot(
        model=model,
        sole_frames=(frame_id(model, SOLE_SITES[0]), frame_id(model, SOLE_SITES[1])),
        toe_frames=(frame_id(model, TOE_SITES[0]), frame_id(model, TOE_SITES[1])),
        grasp_frames=(frame_id(model, GRASP_SITES[0]), frame_id(model, GRASP_SITES[1])),
        hand_frames=(frame_id(model, HAND_BODIES[0]), frame_id(model, HAND_BODIES[1])),
        torso_frame=frame_id(model, TORSO_BODY),
        path=xml,
    )
