"""Where MuJoCo's foot contacts are, expressed in the Pinocchio sole frames."""

from __future__ import annotations

import mujoco
import numpy as np

from wbl_mujoco.robot.model import SIDES, TOE_SITES
from wbl_mujoco.robot.robot_index import RobotIndex


def sole_corners(model: mujoco.MjModel, index: RobotIndex) -> tuple[np.ndarray, np.ndarray]:
    """Per side the (4, 3) lowest points of the corner spheres in the sole frame [m].

    Read from the MuJoCo model (corner geoms and sole sites share the foot body), so the QP's
    contact points are exactly where MuJoCo's contacts are.
    """
    out = []
    for side in range(len(SIDES)):
        site = index.sole_sites[side]
        rot = np.zeros(9)
        mujoco.mju_quat2Mat(rot, model.site_quat[site])
        rows = []
        for geom in index.corner_geoms[side]:
            p = rot.reshape(3, 3).T @ (model.geom_pos[geom] - model.site_pos[site])
            p[2] -= model.geom_size[geom][0]
            rows.append(p)
        out.append(np.array(rows))
    return out[0], out[1]


def toe_corners(model: mujoco.MjModel, index: RobotIndex) -> tuple[np.ndarray, np.ndarray]:
    """Per side the (2, 3) front corners (largest sole-frame x) in the toe frame [m]: the
    contact points of a heel-off foot. The toe site shares the sole site's axes."""
    out = []
    for side, corners in enumerate(sole_corners(model, index)):
        sole = index.sole_sites[side]
        toe = model.site(index.prefix + TOE_SITES[side]).id
        rot = np.zeros(9)
        mujoco.mju_quat2Mat(rot, model.site_quat[sole])
        offset = rot.reshape(3, 3).T @ (model.site_pos[toe] - model.site_pos[sole])
        front = corners[np.argsort(corners[:, 0])[-2:]]
        out.append(front - offset)
    return out[0], out[1]
