"""The reference IK's pelvis orientation task and its hand/forearm obstacle margin (issue #5)."""

from __future__ import annotations

import math

import mujoco
import numpy as np

from wbl_mujoco.control.ik import BoxObstacle, ReferenceIK
from wbl_mujoco.control.references import CoMReference, FrameReference, TaskReferences
from wbl_mujoco.robot import GRASP_SITES, SOLE_SITES
from wbl_mujoco.robot.model import ROOT_BODY


def _at_home(**kwargs) -> ReferenceIK:
    ik = ReferenceIK(**kwargs)
    ik.reset(ik.state_map.q_to_pin(ik.configuration.q))
    return ik


def _site(ik: ReferenceIK, name: str) -> tuple[np.ndarray, np.ndarray]:
    data = ik.configuration.data
    sid = mujoco.mj_name2id(ik.model, mujoco.mjtObj.mjOBJ_SITE, name)
    return data.site_xpos[sid].copy(), data.site_xmat[sid].reshape(3, 3).copy()


def _pelvis_tilt(ik: ReferenceIK) -> float:
    """Angle [rad] of the pelvis z axis from the world vertical."""
    bid = mujoco.mj_name2id(ik.model, mujoco.mjtObj.mjOBJ_BODY, ROOT_BODY)
    return math.acos(min(1.0, float(ik.configuration.data.xmat[bid].reshape(3, 3)[2, 2])))


def _lean_forward(ik: ReferenceIK) -> float:
    """CoM 0.12 m ahead and 0.08 m below home over fixed feet; the pelvis tilt reached."""
    feet = (_site(ik, SOLE_SITES[0]), _site(ik, SOLE_SITES[1]))
    com = ik.configuration.data.subtree_com[1].copy() + np.array([0.12, 0.0, -0.08])
    refs = TaskReferences(com=CoMReference(com))
    for _ in range(80):
        ik.update(refs, feet, np.eye(3), 0.01)
    return _pelvis_tilt(ik)


def test_pelvis_task_keeps_the_pelvis_level() -> None:
    free = _lean_forward(_at_home())
    level = _lean_forward(_at_home(pelvis_cost=5.0))
    assert free > math.radians(3.0)  # the null space is used without the task
    assert level < 0.5 * free


def test_hands_keep_the_obstacle_margin() -> None:
    probe = _at_home()
    hand = _site(probe, GRASP_SITES[0])[0]
    # a wall 0.2 m beside the left hand; its reference asks the hand into it
    wall = BoxObstacle("wall", (hand[0], hand[1] + 0.25, hand[2]), (0.3, 0.05, 0.3))
    target = hand + np.array([0.0, 0.25, 0.0])
    gaps = []
    for margin in (0.02, 0.06):
        ik = _at_home(obstacles=[wall], obstacle_margin=margin)
        feet = (_site(ik, SOLE_SITES[0]), _site(ik, SOLE_SITES[1]))
        com = ik.configuration.data.subtree_com[1].copy()
        refs = TaskReferences(com=CoMReference(com),
                              hands=(FrameReference(target), None))
        for _ in range(80):
            ik.update(refs, feet, np.eye(3), 0.01)
        data = ik.configuration.data
        wid = mujoco.mj_name2id(ik.model, mujoco.mjtObj.mjOBJ_GEOM, "wall")
        fromto = np.zeros(6)
        gaps.append(min(
            mujoco.mj_geomDistance(ik.model, data, ik.model.geom(f"left_{g}").id, wid, 0.5,
                                   fromto)
            for g in ("hand", "forearm")))
    assert gaps[0] > 0.01 and gaps[1] > 0.05
    assert gaps[1] > gaps[0] + 0.03
