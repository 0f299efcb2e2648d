"""Free arms: regulated in joint space, kept off the handrails.

A free hand (no planned contact near) follows the reference IK's shoulder roll and yaw through
the QP's arm posture weights (:data:`~wbl_mujoco.control.driver.ARM_POSTURE_WEIGHTS`)
instead of swinging out sideways as a balance mass of the CoM task, and the reference IK keeps
it clear of the rails and rail posts (push surfaces) unless a push of that hand is near
(:meth:`ReferenceIK.exempt_hand`).

Measured on human_appears (``wbl run``, the stop on tread 2), before -> after: right forearm
touching the rail at 2.40 s and the hand at 2.72 s (the run fails) -> it passes, every arm geom
>= 4.5 cm from the rails and posts (right upper arm 4.5, forearm 4.6, hand 5.3 cm); right
shoulder roll [-0.27, 0.26] -> [-0.15, 0.01] rad; right hand y - CoM y [-0.36, -0.04] ->
[-0.29, -0.18] m; the final hold's arms (pitch, roll, yaw, elbow) (0.09, +-0.09, 0.00, -0.13)
rad, the hands 0.25 m beside and 0.26 m below the torso origin. The sagittal joints stay a
balance swing (right shoulder pitch [-0.66, 1.01] rad, elbow [-1.11, 0.00]; see
:data:`~wbl_mujoco.control.driver.ARM_POSTURE_WEIGHTS`).
"""

from __future__ import annotations

from pathlib import Path

import mujoco
import numpy as np
import pytest

from wbl_mujoco.control.driver import ScenarioDriver, scene_obstacles
from wbl_mujoco.control.hand_push import HandPushGate, PushContact
from wbl_mujoco.control.ik import BoxObstacle, ReferenceIK
from wbl_mujoco.control.references import (
    CoMReference,
    FrameReference,
    SupportSet,
    TaskReferences,
)
from wbl_mujoco.control.walk_tuning import (
    ARM_POSTURE_WEIGHTS,
    PUSH_HAND_TAIL,
    PUSH_HAND_WEIGHT,
    PUSH_TORSO_WEIGHT,
)
from wbl_mujoco.phase_space import KeyframeGrid, commands_from_steps
from wbl_mujoco.robot.model import ARM_JOINTS, JOINT_NAMES, SIDES, SOLE_SITES
from wbl_mujoco.world.parse import load_scenario
from wbl_mujoco.world.scene import build_scene
from wbl_mujoco.world.steps import intended_steps

SCENARIOS = Path(__file__).resolve().parent.parent / "scenarios"
GRID = KeyframeGrid(3)
ARM_GEOMS = ("upper_arm", "forearm", "hand")


@pytest.fixture(scope="module")
def driver() -> ScenarioDriver:
    scenario = load_scenario(SCENARIOS / "human_appears.toml")
    return ScenarioDriver(build_scene(scenario),
                          commands_from_steps(intended_steps(scenario, GRID)), GRID)


def _arm(side: str) -> list[int]:
    return [JOINT_NAMES.index(f"{side}_{j}") for j in ARM_POSTURE_WEIGHTS]


def test_free_arms_are_regulated_and_an_arm_near_a_push_is_not(driver: ScenarioDriver) -> None:
    task = driver.controller.posture_task
    base = driver.controller.gains.posture_weight
    expected = np.array(list(ARM_POSTURE_WEIGHTS.values()))
    for side in SIDES:
        assert np.allclose(task.weight[_arm(side)], expected)
    assert ARM_POSTURE_WEIGHTS["shoulder_roll"] > 100 * base  # the lateral swing is held
    legs = [j for j, n in enumerate(JOINT_NAMES) if "hip_pitch" in n or "knee" in n]
    assert np.allclose(task.weight[legs], base)
    try:
        driver._set_arm_weights((True, False))  # a right-hand push is near
        assert np.allclose(task.weight[_arm("left")], expected)
        assert np.allclose(task.weight[_arm("right")], base)
    finally:
        driver._set_arm_weights((True, True))


def test_rails_and_posts_are_push_surfaces_of_every_hand(driver: ScenarioDriver) -> None:
    obstacles = {o.name: o for o in scene_obstacles(driver.scene)}
    post = obstacles["rail_post_right_2"]
    rail = obstacles["rail_right_2"]
    assert not post.hands and not rail.hands
    assert np.allclose(post.half_size, (0.015, 0.015, 0.4375 + 0.015))  # vertical capsule
    assert np.allclose(rail.half_size, (0.27 + 0.025, 0.025, 0.025))  # capsule along x
    ik = driver.controller.ik
    m = ik.model
    for i, side in enumerate(SIDES):
        lim = ik.hand_push_limits[i]
        assert lim is not None
        names = {frozenset((m.geom(a).name, m.geom(b).name)) for a, b in lim.geom_id_pairs}
        assert frozenset((f"{side}_hand", "rail_post_right_2")) in names
        assert frozenset((f"{side}_hand", "rail_right_2")) in names
        assert all(f"{side}_hand" in n for n in names)
    assert ik.active_limits()[-2:] == ik.hand_push_limits
    ik.exempt_hand(1, True)
    try:
        assert ik.hand_push_limits[1] not in ik.active_limits()
        assert ik.hand_push_limits[0] in ik.active_limits()
    finally:
        ik.exempt_hand(1, False)


def _site(ik: ReferenceIK, name: str) -> np.ndarray:
    return ik.configuration.data.site(name).xpos.copy()


def _reach_into_rail(exempt: bool) -> float:
    """Ask the right hand 15 cm into a rail-like push surface beside it (a bar along x at the
    grasp site's height, below the forearm); the hand's clearance from it [m]."""
    probe = ReferenceIK()
    hand0 = _site(probe, "right_grasp")
    rail = BoxObstacle("rail", (hand0[0], hand0[1] - 0.12, hand0[2] - 0.03),
                       (0.3, 0.025, 0.025), hands=False)
    ik = ReferenceIK(obstacles=[rail], obstacle_margin=0.05)
    ik.exempt_hand(1, exempt)
    feet = tuple((_site(ik, s), np.eye(3)) for s in SOLE_SITES)
    com = ik.configuration.data.subtree_com[1].copy()
    target = FrameReference(hand0 + np.array([0.0, -0.15, 0.0]))
    refs = TaskReferences(com=CoMReference(com), hands=(None, target))
    for _ in range(80):
        ik.update(refs, (feet[0], feet[1]), np.eye(3), 0.01)
    m, d = ik.model, ik.configuration.data
    hand = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_GEOM, "right_hand")
    box = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_GEOM, "rail")
    return float(mujoco.mj_geomDistance(m, d, hand, box, 0.5, np.zeros(6)))


def test_ik_hand_keeps_off_a_rail_unless_exempted() -> None:
    assert _reach_into_rail(exempt=False) > 0.04
    assert _reach_into_rail(exempt=True) < 0.01


def _arm_rail_clearance(m: mujoco.MjModel, d: mujoco.MjData) -> float:
    rails = [g for g in range(m.ngeom) if m.geom(g).name.startswith(("rail_", "rail_post_"))]
    arms = [mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_GEOM, f"robot/{s}_{n}")
            for s in SIDES for n in ARM_GEOMS]
    return min(mujoco.mj_geomDistance(m, d, a, r, 0.2, np.zeros(6))
               for a in arms for r in rails)


@pytest.mark.sim
def test_human_appears_arms_stay_off_the_rails_and_hang_in_the_final_hold() -> None:
    """``wbl run scenarios/human_appears.toml``: passes; the arms keep >= 3 cm from the rails
    and posts all run (measured 4.5 cm); in the final hold both arms hang near the home
    posture (measured within 0.17 rad, the elbow the farthest: -0.13 for -0.3)."""
    import wbl_mujoco.control.driver as drv
    from wbl_mujoco.run.closed_loop import run_scenario

    clearance = [1.0]
    final: list[np.ndarray] = []
    run = drv.ScenarioDriver.run

    def spy(self: ScenarioDriver, duration=None, stop_on_fall=True, on_tick=None,
            settle=drv.SETTLE_S):
        m = self.model
        arm_q = [m.jnt_qposadr[mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_JOINT, f"robot/{n}")]
                 for n in JOINT_NAMES if n.split("_", 1)[1] in ARM_JOINTS]

        def tick(d: mujoco.MjData, tau: float) -> None:
            if on_tick is not None:
                on_tick(d, tau)
            if int(round(d.time * 1000)) % 10 == 0:
                clearance[0] = min(clearance[0], _arm_rail_clearance(m, d))
                final[:] = [d.qpos[arm_q].copy()]

        return run(self, duration, stop_on_fall, tick, settle)

    mp = pytest.MonkeyPatch()
    mp.setattr(drv.ScenarioDriver, "run", spy)
    try:
        report = run_scenario(load_scenario(SCENARIOS / "human_appears.toml"))
    finally:
        mp.undo()
    assert report.passed, report.summary()
    assert clearance[0] > 0.03, clearance
    home = np.array([0.0, 0.08, 0.0, -0.3, 0.0, -0.08, 0.0, -0.3])
    assert np.max(np.abs(final[0] - home)) < 0.2, final[0]


def test_the_push_hand_stays_firm_only_while_it_clears_the_rail(driver: ScenarioDriver) -> None:
    """After a push the hand keeps its firm weight through the departure's sideways clearance
    (PUSH_HAND_TAIL); its forward swing back to the free offset, still a shaped reference,
    is tracked with the free hand's weights."""
    ctl = driver.controller
    support = SupportSet(left_foot=True, right_foot=True)
    plain = FrameReference(np.array([0.3, -0.2, 0.8]))
    refs = TaskReferences(com=CoMReference(np.zeros(3)), hands=(None, plain))
    saved = driver.push_gate
    try:
        gate = HandPushGate([PushContact(1, 1.0, 1.5, (0.5, -0.4, 0.9))], driver.hand_box)
        driver.push_gate = gate
        assert PUSH_HAND_TAIL < gate.approach_s
        driver._gate_hands(1.5 + 0.5 * PUSH_HAND_TAIL, support, refs, (False, False), 1e-3)
        assert np.allclose(ctl.hand_tasks[1].weight, PUSH_HAND_WEIGHT)
        assert np.allclose(ctl.posture_task.weight[_arm("right")], ctl.gains.posture_weight)
        tau = 1.5 + 0.5 * (PUSH_HAND_TAIL + gate.approach_s)
        _, out = driver._gate_hands(tau, support, refs, (False, False), 1e-3)
        assert np.allclose(ctl.hand_tasks[1].weight, ctl.gains.hand_weight)
        assert np.allclose(ctl.posture_task.weight[_arm("right")],
                           list(ARM_POSTURE_WEIGHTS.values()))
        assert not ctl.ik.hands_exempt[1]
        assert not np.allclose(out.hands[1].position, plain.position)  # still departing
    finally:
        driver.push_gate = saved
        driver._gate_hands(0.0, support, TaskReferences(com=CoMReference(np.zeros(3))),
                           (False, False), 1e-3)


def test_a_replan_that_drops_every_push_restores_the_walking_weights(
        driver: ScenarioDriver) -> None:
    """Near a planned push the torso is firm, the pushing arm's posture free and its hand task
    firm; a new plan without pushes (a stop replanned before a huge drop's brace) puts the
    walking weights back at once."""
    ctl = driver.controller
    support = SupportSet(left_foot=True, right_foot=True)
    refs = TaskReferences(com=CoMReference(np.zeros(3)))
    saved = driver.push_gate
    try:
        driver.push_gate = HandPushGate([PushContact(1, 1.0, 1.5, (0.5, -0.4, 0.9))],
                                        driver.hand_box)
        driver._gate_hands(1.2, support, refs, (False, False), 1e-3)
        assert np.allclose(ctl.torso_task.weight, PUSH_TORSO_WEIGHT)
        assert np.allclose(ctl.hand_tasks[1].weight, PUSH_HAND_WEIGHT)
        assert np.allclose(ctl.posture_task.weight[_arm("right")],
                           ctl.gains.posture_weight)
        driver.push_gate = HandPushGate([], driver.hand_box)
        driver._gate_hands(1.2, support, refs, (False, False), 1e-3)
        assert np.allclose(ctl.torso_task.weight, ctl.gains.torso_weight)
        assert np.allclose(ctl.hand_tasks[1].weight, ctl.gains.hand_weight)
        assert np.allclose(ctl.posture_task.weight[_arm("right")],
                           list(ARM_POSTURE_WEIGHTS.values()))
        assert not any(ctl.ik.hands_exempt)
    finally:
        driver.push_gate = saved
