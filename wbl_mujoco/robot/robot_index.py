"""Where the humanoid lives inside a (composed) MuJoCo scene model.

A scene attaches ``models/humanoid.xml`` with a name prefix (``"robot/"`` by convention, via
``mujoco.MjSpec.attach``; ``""`` for the file loaded on its own). :class:`RobotIndex` resolves
every robot name once and keeps read-only integer index arrays, so the control loop indexes
``MjData`` without string look-ups:

- the robot's configuration is the contiguous block ``qpos[qpos_adr : qpos_adr + 29]`` and its
  velocity the block ``qvel[qvel_adr : qvel_adr + 28]`` (MuJoCo numbers joints depth-first over
  the body tree, and the robot is one subtree), in MuJoCo's layout; convert with
  :class:`wbl_mujoco.robot.state.StateMap`;
- per-joint arrays are in :data:`wbl_mujoco.robot.model.JOINT_NAMES` (Pinocchio) order.
"""

from __future__ import annotations

from dataclasses import dataclass

import mujoco
import numpy as np
import numpy.typing as npt

from wbl_mujoco.exceptions import WblError
from wbl_mujoco.robot.model import (
    CORNER_GEOMS,
    FOOT_BODIES,
    GRASP_SITES,
    HAND_BODIES,
    HOME_KEY,
    JOINT_NAMES,
    NQ,
    NV,
    ROOT_BODY,
    ROOT_JOINT,
    SOLE_SITES,
    TORSO_BODY,
)


def _ro(values: npt.ArrayLike, dtype: type = np.intp) -> np.ndarray:
    arr = np.array(values, dtype=dtype)
    arr.setflags(write=False)
    return arr


def _lookup(model: mujoco.MjModel, obj: mujoco.mjtObj, name: str, kind: str, prefix: str) -> int:
    idx = mujoco.mj_name2id(model, obj, name)
    if idx < 0:
        pelvises = [
            model.body(i).name for i in range(model.nbody) if model.body(i).name.endswith(ROOT_BODY)
        ]
        raise WblError(
            f"scene model has no {kind} {name!r} (robot prefix {prefix!r}); "
            f"bodies named like the robot root: {pelvises or 'none'}"
        )
    return int(idx)


@dataclass(frozen=True, eq=False)
class RobotIndex:
    """Ids and addresses of the humanoid in a scene model (all arrays read-only).

    Attributes:
        prefix: the name prefix the robot was attached with.
        root_body: body id of the pelvis.
        root_joint: joint id of the free joint.
        qpos_adr: first qpos address of the robot; its qpos block has length 29.
        qvel_adr: first qvel (dof) address of the robot; its dof block has length 28.
        joint_ids: (22,) joint ids in JOINT_NAMES order.
        joint_qpos: (22,) absolute qpos address of each joint, JOINT_NAMES order.
        joint_dofs: (22,) absolute dof address of each joint, JOINT_NAMES order.
        actuator_ids: (22,) actuator driving each joint, JOINT_NAMES order.
        ctrl_low: (22,) lower ctrlrange [N m], JOINT_NAMES order.
        ctrl_high: (22,) upper ctrlrange [N m], JOINT_NAMES order.
        sole_sites: (2,) site ids of left_sole, right_sole.
        grasp_sites: (2,) site ids of left_grasp, right_grasp.
        foot_bodies: (2,) body ids of left_foot, right_foot.
        hand_bodies: (2,) body ids of left_hand, right_hand.
        torso_body: body id of the torso.
        corner_geoms: (2, 4) geom ids of the sole corners, row 0 left, row 1 right.
        home_key: keyframe id of the robot's ``home`` keyframe, or -1 if the scene has none.
    """

    prefix: str
    root_body: int
    root_joint: int
    qpos_adr: int
    qvel_adr: int
    joint_ids: np.ndarray
    joint_qpos: np.ndarray
    joint_dofs: np.ndarray
    actuator_ids: np.ndarray
    ctrl_low: np.ndarray
    ctrl_high: np.ndarray
    sole_sites: np.ndarray
    grasp_sites: np.ndarray
    foot_bodies: np.ndarray
    hand_bodies: np.ndarray
    torso_body: int
    corner_geoms: np.ndarray
    home_key: int

    @classmethod
    def from_model(cls, model: mujoco.MjModel, prefix: str = "robot/") -> RobotIndex:
        """Resolve the robot attached under ``prefix`` in ``model``.

        Raises:
            WblError: a robot name is missing, the free joint is not the root body's joint,
                the robot's coordinates are not one contiguous block, or an actuator does not
                drive its joint with gear 1.
        """
        mj = mujoco.mjtObj

        def find(obj: mujoco.mjtObj, name: str, kind: str) -> int:
            return _lookup(model, obj, prefix + name, kind, prefix)

        root_body = find(mj.mjOBJ_BODY, ROOT_BODY, "body")
        root_joint = find(mj.mjOBJ_JOINT, ROOT_JOINT, "joint")
        if (
            model.jnt_type[root_joint] != mujoco.mjtJoint.mjJNT_FREE
            or model.jnt_bodyid[root_joint] != root_body
        ):
            raise WblError(f"joint {prefix + ROOT_JOINT!r} is not the free joint of the pelvis")
        qpos_adr = int(model.jnt_qposadr[root_joint])
        qvel_adr = int(model.jnt_dofadr[root_joint])

        joint_ids = [find(mj.mjOBJ_JOINT, n, "joint") for n in JOINT_NAMES]
        joint_qpos = [int(model.jnt_qposadr[j]) for j in joint_ids]
        joint_dofs = [int(model.jnt_dofadr[j]) for j in joint_ids]
        in_block = all(qpos_adr + 7 <= a < qpos_adr + NQ for a in joint_qpos) and all(
            qvel_adr + 6 <= a < qvel_adr + NV for a in joint_dofs
        )
        if not in_block or len(set(joint_qpos)) != len(joint_qpos):
            raise WblError(
                f"robot {prefix!r}: joint coordinates are not one contiguous block after the root"
            )

        actuator_ids = [find(mj.mjOBJ_ACTUATOR, n, "actuator") for n in JOINT_NAMES]
        for name, act, jnt in zip(JOINT_NAMES, actuator_ids, joint_ids, strict=True):
            if (
                model.actuator_trntype[act] != mujoco.mjtTrn.mjTRN_JOINT
                or model.actuator_trnid[act, 0] != jnt
                or model.actuator_gear[act, 0] != 1.0
            ):
                raise WblError(
                    f"actuator {prefix + name!r} must drive joint {prefix + name!r} with gear 1"
                )
        ctrlrange = model.actuator_ctrlrange[actuator_ids]

        home_key = mujoco.mj_name2id(model, mj.mjOBJ_KEY, prefix + HOME_KEY)
        return cls(
            prefix=prefix,
            root_body=root_body,
            root_joint=root_joint,
            qpos_adr=qpos_adr,
            qvel_adr=qvel_adr,
            joint_ids=_ro(joint_ids),
            joint_qpos=_ro(joint_qpos),
            joint_dofs=_ro(joint_dofs),
            actuator_ids=_ro(actuator_ids),
            ctrl_low=_ro(ctrlrange[:, 0], np.float64),
            ctrl_high=_ro(ctrlrange[:, 1], np.float64),
            sole_sites=_ro([find(mj.mjOBJ_SITE, n, "site") for n in SOLE_SITES]),
            grasp_sites=_ro([find(mj.mjOBJ_SITE, n, "site") for n in GRASP_SITES]),
            foot_bodies=_ro([find(mj.mjOBJ_BODY, n, "body") for n in FOOT_BODIES]),
            hand_bodies=_ro([find(mj.mjOBJ_BODY, n, "body") for n in HAND_BODIES]),
            torso_body=find(mj.mjOBJ_BODY, TORSO_BODY, "body"),
            corner_geoms=_ro(
                [[find(mj.mjOBJ_GEOM, n, "geom") for n in side] for side in CORNER_GEOMS]
            ),
            home_key=int(home_key),
        )

    @property
    def qpos_slice(self) -> slice:
        """The robot's block of ``MjData.qpos`` (MuJoCo layout, length 29)."""
        return slice(self.qpos_adr, self.qpos_adr + NQ)

    @property
    def qvel_slice(self) -> slice:
        """The robot's block of ``MjData.qvel`` / any dof-space vector (length 28)."""
        return slice(self.qvel_adr, self.qvel_adr + NV)

    def qpos(self, data: mujoco.MjData) -> np.ndarray:
        """View of the robot's qpos block in ``data`` (MuJoCo layout)."""
        return data.qpos[self.qpos_slice]

    def qvel(self, data: mujoco.MjData) -> np.ndarray:
        """View of the robot's qvel block in ``data`` (MuJoCo layout)."""
        return data.qvel[self.qvel_slice]

    def home_qpos(self, model: mujoco.MjModel) -> np.ndarray:
        """The robot's qpos block (29,, MuJoCo layout) of its ``home`` keyframe in ``model``.

        Raises:
            WblError: the scene has no ``<prefix>home`` keyframe.
        """
        if self.home_key < 0:
            raise WblError(f"scene model has no keyframe {self.prefix + HOME_KEY!r}")
        return model.key_qpos[self.home_key][self.qpos_slice].copy()

    def write_ctrl(self, data: mujoco.MjData, torque: npt.ArrayLike) -> np.ndarray:
        """Write joint torques [N m] (JOINT_NAMES order) to ``data.ctrl``, clipped to ctrlrange.

        Returns:
            The clipped torques that were written, shape (22,).
        """
        tau = np.asarray(torque, dtype=np.float64)
        if tau.shape != self.ctrl_low.shape:
            raise WblError(f"torque vector has shape {tau.shape}; expected {self.ctrl_low.shape}")
        tau = np.clip(tau, self.ctrl_low, self.ctrl_high)
        data.ctrl[self.actuator_ids] = tau
        return tau

    def __repr__(self) -> str:
        return (
            f"RobotIndex(prefix={self.prefix!r}, qpos=[{self.qpos_adr}:{self.qpos_adr + NQ}], "
            f"qvel=[{self.qvel_adr}:{self.qvel_adr + NV}])"
        )
