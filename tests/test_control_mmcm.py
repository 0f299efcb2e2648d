"""MMCM hand pushes on the side rails (stairs_huge): the push contact kind, the planned pushes,
the IK obstacles, and closed-loop runs (marker ``sim``).

A planned MMCM hand contact is a unilateral push on the rail top (friction pyramid about +z)
at the hand box's lowest point; it joins the QP's support only when MuJoCo reports that hand on
a rail; the IK keeps the forearms clear of the rails, and a hand only while no push of that
hand is near (its own limit, lifted by :meth:`ReferenceIK.exempt_hand`). The full scenario does
not walk yet: that run is an xfail with the measured numbers.
"""

from __future__ import annotations

from pathlib import Path

import mujoco
import numpy as np
import pytest

from wbl_mujoco.control.contact import PointContact
from wbl_mujoco.control.drive_result import DriveResult
from wbl_mujoco.control.driver import ScenarioDriver, scene_obstacles
from wbl_mujoco.control.hand_push import HandBox, HandPushGate, PushContact, push_contacts
from wbl_mujoco.control.references import DOUBLE_SUPPORT, FrameReference, SupportSet
from wbl_mujoco.exceptions import WblError
from wbl_mujoco.phase_space import KeyframeGrid, commands_from_steps
from wbl_mujoco.world.parse import load_scenario
from wbl_mujoco.world.scene import build_scene
from wbl_mujoco.world.steps import intended_steps

SCENARIOS = Path(__file__).resolve().parent.parent / "scenarios"
GRID = KeyframeGrid(3)
PUSH = SupportSet(left_foot=False, right_foot=True, right_hand=True,
                  hand_normals=(None, (0.0, 0.0, 1.0)))


def make_driver() -> ScenarioDriver:
    scenario = load_scenario(SCENARIOS / "stairs_huge.toml")
    return ScenarioDriver(build_scene(scenario),
                          commands_from_steps(intended_steps(scenario, GRID)), GRID)


@pytest.fixture(scope="module")
def driver() -> ScenarioDriver:
    return make_driver()


def test_support_set_push_normal_is_checked() -> None:
    assert PUSH.hand_normals[1] == (0.0, 0.0, 1.0)
    assert SupportSet(right_hand=True) != SupportSet(right_hand=True,
                                                     hand_normals=(None, (0.0, 0.0, 1.0)))
    with pytest.raises(WblError, match="unit"):
        SupportSet(hand_normals=(None, (0.0, 0.0, 2.0)))
    with pytest.raises(WblError, match="pair"):
        SupportSet(hand_normals=(None,))  # type: ignore[arg-type]


def test_plan_pushes_are_mmcm_hands_on_rail_tops(driver: ScenarioDriver) -> None:
    pushes = push_contacts(driver.plan)
    assert [p.hand for p in pushes] == [1, 1, 0, 0]  # hu, hu: right; hd, hd: left
    treads = driver.scene.scenario.treads
    for p in pushes:
        x, y, z = p.point
        under = [t for t in treads if t.x_start <= x <= t.x_end]
        assert abs(abs(y) - 0.40) < 1e-9 and y * (1 - 2 * p.hand) > 0
        assert abs(z - (under[0].height + 0.90)) < 1e-9  # the rail top
        assert p.normal == (0.0, 0.0, 1.0)


def test_hand_box_lowest_point(driver: ScenarioDriver) -> None:
    box = driver.hand_box
    n = np.array([0.0, 0.0, 1.0])
    # hanging hand: the end face, 0.055 m below the grasp site
    assert np.allclose(box.lowest(np.eye(3), n), [0.0, 0.0, -0.055], atol=1e-4)
    # hand turned fingers-sideways (about x by 90 deg): a 0.02 m half-width face
    r = np.array([[1.0, 0.0, 0.0], [0.0, 0.0, -1.0], [0.0, 1.0, 0.0]])
    assert box.lowest(r, n)[2] == pytest.approx(-0.02, abs=1e-4)
    gate = HandPushGate([PushContact(1, 1.0, 2.0, (0.0, -0.4, 0.9))], box, press=0.01)
    assert np.allclose(gate.contact_target(gate.pushes[0], np.eye(3)), [0.0, -0.4, 0.945],
                       atol=1e-4)


def test_push_gate_waits_for_touch_and_descends() -> None:
    box = HandBox((0.0, 0.0, 0.005), (0.04, 0.02, 0.06))
    push = PushContact(0, 1.0, 2.0, (0.0, 0.4, 0.9))
    gate = HandPushGate([push], box, press=0.01, descent=0.1, max_press=0.04)
    assert gate.push_at(0, 1.5) is push and gate.push_at(1, 1.5) is None
    assert gate.push_at(0, 2.0) is None
    z = []
    for _ in range(600):  # 0.6 s without a touch: never joins, descends at most 4 cm
        joined, ref = gate.gate(push, False, False, np.eye(3), 1e-3)
        assert not joined
        z.append(float(ref.position[2]))
    assert z[0] == pytest.approx(0.945, abs=1e-6)
    assert z[-1] == pytest.approx(0.905, abs=1e-6) and np.all(np.diff(z) <= 0.0)
    joined, _ = gate.gate(push, False, True, np.eye(3), 1e-3)
    assert joined


def test_approach_ends_on_the_rail_top_from_above() -> None:
    """At t0 the box's lowest point is on the rail top, the press d not yet begun (the
    contact target lies d below)."""
    box = HandBox((0.0, 0.0, 0.005), (0.04, 0.02, 0.06))
    push = PushContact(1, 1.0, 2.0, (0.0, -0.4, 0.9))
    gate = HandPushGate([push], box, press=0.01, lift=0.3, approach_s=0.4)
    goal = gate.contact_target(push, np.eye(3)) + np.array([0.0, 0.0, 0.01])
    plan_ref = FrameReference(np.array(push.point))  # the plan's move has arrived at p
    com, vel = np.zeros(3), np.zeros(3)
    before = gate.shape(1, 1.0 - 1e-6, plan_ref, np.eye(3), com, vel)
    assert np.allclose(before.position, goal, atol=1e-4)
    lowest = before.position + box.lowest(np.eye(3), np.array([0.0, 0.0, 1.0]))
    assert lowest[2] == pytest.approx(push.point[2], abs=1e-4)
    near = gate.shape(1, 0.95, plan_ref, np.eye(3), com, vel)
    assert near.position[2] > goal[2] and near.velocity[2] < 0.0  # coming down onto it
    free = FrameReference(np.array([0.0, -0.25, 0.58]))
    assert gate.shape(1, 0.5, free, np.eye(3), com, vel) is free  # outside the windows


def test_departure_leaves_sideways_first_and_comes_down_over_lower_s() -> None:
    box = HandBox((0.0, 0.0, 0.005), (0.04, 0.02, 0.06))
    push = PushContact(1, 1.0, 2.0, (0.0, -0.4, 0.9))
    nxt = PushContact(1, 3.0, 3.5, (0.6, -0.4, 0.9))  # the same hand's next push
    gate = HandPushGate([push, nxt], box, approach_s=0.4, depart_lift=0.1, lower_s=1.0)
    goal = gate.contact_target(push, np.eye(3))
    free = FrameReference(np.array([0.0, -0.25, 0.58]))  # the plan's hand, back at its offset
    com, vel = np.array([0.0, 0.0, 0.73]), np.zeros(3)
    at_04 = gate.shape(1, 2.4, free, np.eye(3), com, vel)
    # sideways and forward done by approach_s; still up (above the rail) until lower_s / 2
    assert at_04.position[1] == pytest.approx(-0.25) and at_04.position[0] == pytest.approx(0.0)
    assert at_04.position[2] > goal[2]
    late = gate.shape(1, 2.9, free, np.eye(3), com, vel)
    assert free.position[2] < late.position[2] < at_04.position[2] and late.velocity[2] < 0.0
    assert gate.shape(1, 3.0 + 1e-6, free, np.eye(3), com, vel) is free  # lowered by t1 + 1.0
    # the next approach wins over a lowering that would still run
    early = HandPushGate([push, nxt], box, approach_s=0.4, lower_s=1.2)
    alone = HandPushGate([nxt], box, approach_s=0.4, lower_s=1.2)
    assert np.allclose(early.shape(1, 2.8, free, np.eye(3), com, vel).position,
                       alone.shape(1, 2.8, free, np.eye(3), com, vel).position)
    assert not np.allclose(early.shape(1, 2.5, free, np.eye(3), com, vel).position,
                           free.position)  # before that approach: still lowering
    with pytest.raises(WblError):
        HandPushGate([push], box, approach_s=0.4, lower_s=0.3)


def test_departure_never_holds_the_hand_below_a_rising_plan_reference() -> None:
    """A hand that hops from one push to the next (the plan's hand rises over the rails,
    ``phase_space.hands.HAND_CLEARANCE``) follows the plan's height as soon as that is above
    the departure's: holding it at the rail top drove it into the next rail's post on
    stairs_huge (step 1, up to 500 N)."""
    box = HandBox((0.0, 0.0, 0.005), (0.04, 0.02, 0.06))
    push = PushContact(1, 1.0, 2.0, (0.0, -0.4, 0.9))
    nxt = PushContact(1, 2.7, 3.5, (0.9, -0.4, 0.9))
    gate = HandPushGate([push, nxt], box, approach_s=0.4, depart_lift=0.1, lower_s=1.0)
    com, vel = np.array([0.0, 0.0, 0.73]), np.zeros(3)
    hop = FrameReference(np.array([0.2, -0.4, 1.13]), velocity=np.r_[1.0, 0.0, 0.5, 0, 0, 0],
                         acceleration=np.r_[0.0, 0.0, -2.0, 0, 0, 0])
    shaped = gate.shape(1, 2.2, hop, np.eye(3), com, vel)
    assert shaped.position[2] == pytest.approx(1.13)
    assert shaped.velocity[2] == pytest.approx(0.5)
    assert shaped.acceleration[2] == pytest.approx(-2.0)
    # x still leaves on the departure's windows (not the plan's yet)
    assert shaped.position[0] < 0.2
    low = FrameReference(np.array([0.2, -0.25, 0.58]))  # a plan hand going back down
    assert gate.shape(1, 2.2, low, np.eye(3), com, vel).position[2] > 0.9


def test_shaped_hand_reference_carries_its_own_velocity_and_acceleration() -> None:
    """The approach and the departure give the hand task the time derivatives of the shaped
    position (the PD alone lagged 1.8 cm sideways at paper_fig7's huge drop, and the hand met
    the rail's shoulder): central differences of the position over a moving plan reference."""
    box = HandBox((0.0, 0.0, 0.005), (0.04, 0.02, 0.06))
    push = PushContact(1, 1.0, 2.0, (0.3, -0.4, 0.9))
    gate = HandPushGate([push], box, approach_s=0.4, depart_lift=0.1, lower_s=1.0)
    a0, v0, acc = np.array([0.1, -0.3, 0.6]), np.array([0.8, -0.1, 0.2]), np.array([-1.0, 0.5, 2.0])
    com, vel = np.array([0.0, 0.0, 0.73]), np.zeros(3)

    def shaped(tau: float) -> FrameReference:
        plan = FrameReference(a0 + v0 * tau + 0.5 * acc * tau * tau,
                              velocity=np.r_[v0 + acc * tau, 0.0, 0.0, 0.0],
                              acceleration=np.r_[acc, 0.0, 0.0, 0.0])
        return gate.shape(1, tau, plan, np.eye(3), com, vel)

    h = 1e-4
    for tau in (0.7, 0.85, 0.95, 2.05, 2.12, 2.3, 2.6, 2.9):
        lo, mid, hi = shaped(tau - h), shaped(tau), shaped(tau + h)
        np.testing.assert_allclose(mid.velocity[:3], (hi.position - lo.position) / (2 * h),
                                   atol=1e-5, err_msg=f"velocity at {tau}")
        fd = (hi.position - 2.0 * mid.position + lo.position) / (h * h)
        np.testing.assert_allclose(mid.acceleration[:3], fd, atol=2e-3 * (1.0 + abs(fd).max()),
                                   err_msg=f"acceleration at {tau}")
    assert abs(shaped(0.85).acceleration[2] - acc[2]) > 1.0  # the lift's own, not the plan's


def test_controller_push_is_unilateral_at_the_push_frame(driver: ScenarioDriver) -> None:
    ctl = driver.controller
    driver.initial_state()
    ctl.set_support(PUSH)
    contacts = ctl.qp.contacts
    hand = [c for c in contacts if c.name == "right_hand"]
    assert len(hand) == 1 and isinstance(hand[0], PointContact)
    assert not hand[0].bilateral and np.allclose(hand[0].normal, [0.0, 0.0, 1.0])
    assert hand[0].frame == ctl.push_frames[1]
    c, lo, hi = hand[0].force_inequalities()
    assert lo[4] == 0.0  # the normal force is never a pull
    grasp = SupportSet(left_foot=False, right_foot=True, right_hand=True)
    ctl.set_support(grasp)
    assert [x for x in ctl.qp.contacts if x.name == "right_hand"][0].bilateral


def test_controller_turns_the_push_pyramid_to_the_sensed_normal(driver: ScenarioDriver) -> None:
    """While the hand pushes, the controller's QP uses the sensed rail normal for its friction
    pyramid; without one (no touch sensed) the support set's nominal +z."""
    ctl = driver.controller
    data = driver.initial_state()
    ctl.reset(data)
    ctl.set_support(PUSH)
    shoulder = np.array([0.0, -0.6, 0.8])  # the right rail's outboard shoulder
    ctl.set_push_normal(1, shoulder)
    ctl.step(data)
    (hand,) = [c for c in ctl.qp.contacts if c.name == "right_hand"]
    np.testing.assert_allclose(hand.normal, shoulder)
    np.testing.assert_allclose(hand.force_inequalities()[0][4], shoulder)  # the normal row
    ctl.set_push_normal(1, None)
    ctl.step(data)
    np.testing.assert_allclose(hand.normal, [0.0, 0.0, 1.0])
    ctl.set_support(DOUBLE_SUPPORT)


def test_ik_keeps_forearms_not_hands_off_the_rails(driver: ScenarioDriver) -> None:
    obstacles = scene_obstacles(driver.scene)
    rails = [o for o in obstacles if o.name.startswith("rail_")]
    treads = [o for o in obstacles if o.name.startswith("tread_")]
    assert rails and treads
    assert not any(o.hands for o in rails) and all(o.hands for o in treads)
    limit = driver.controller.ik.limits[-1]
    m = driver.controller.ik.model
    names = {(m.geom(a).name, m.geom(b).name) for a, b in limit.geom_id_pairs}
    rail = rails[0].name
    assert ("right_forearm", rail) in names or (rail, "right_forearm") in names
    assert ("right_hand", rail) not in names and (rail, "right_hand") not in names
    assert ("right_hand", treads[0].name) in names or (treads[0].name, "right_hand") in names
    ik = driver.controller.ik
    hand_limit = ik.hand_push_limits[1]
    assert hand_limit is not None
    hand_names = {frozenset((m.geom(a).name, m.geom(b).name))
                  for a, b in hand_limit.geom_id_pairs}
    assert frozenset(("right_hand", rail)) in hand_names  # off the rail unless exempted
    ik.exempt_hand(1, True)
    try:
        assert hand_limit not in ik.active_limits()
    finally:
        ik.exempt_hand(1, False)
    assert hand_limit in ik.active_limits()


def _run(driver: ScenarioDriver, duration: float | None) -> tuple[DriveResult, list[float]]:
    joined: list[float] = []

    def tick(d: mujoco.MjData, tau: float) -> None:
        s = driver.controller.support
        if s.right_hand and s.hand_normals[1] is not None:
            joined.append(tau)

    return driver.run(duration=duration, on_tick=tick), joined


@pytest.mark.sim
def test_huge_rise_step_pushes_on_the_rail() -> None:
    """Step 0 (hu, lh_ah): the hind (right) hand lands on the rail top and pushes while the
    left foot climbs 0.15 m onto tread 1. Measured (session 15: the launch ends
    ``launch_lead`` short of the apex, the push about the middle of the CoM's travel): apex
    0.607 m/s, length 0.609 m, landing (0.609, 0.094, 0.155); no QP failure in the step; no
    link but a hand or foot on a rail. Before (the push at the foothold, the swing 0.316 s)
    the sole landed 0.10 m above tread 1 at the step's end and the robot fell in step 1."""
    driver = make_driver()
    result, joined = _run(driver, 1.1)
    assert not result.fell
    assert result.qp_failures == 0
    step0 = result.steps[0]
    assert step0.measurement.k == 0
    assert step0.landing_sole[2] == pytest.approx(0.15, abs=0.02)
    assert 0.3 < step0.landing_sole[0] < 0.9
    assert joined and min(joined) < 0.9 and max(joined) > 1.0
    assert not [v for v in result.violations if v.step == 0 and v.monitor in ("contact", "fall")]
    assert not [v for v in result.violations_of("relation", "contact_set") if v.step == 0]


@pytest.mark.sim
@pytest.mark.xfail(strict=False, reason=(
    "measured (session 15): no fall, no QP failure, all 9 steps land on their treads with "
    "steps 0-7 in their cells (the hu pushes of steps 0 and 2, the hd braces of steps 5 and 7 "
    "included); the right upper arm touches rail_right_7 at 6.967 s (the end of step 7, the "
    "second huge drop) and again in step 8, whose apex is 0.693 m/s for [0.70, 0.90] (q2_1); "
    "CoM RMS 13 cm (the last step and the final stop)"))
def test_stairs_huge_walks_with_arm_contacts() -> None:
    driver = make_driver()
    result, _ = _run(driver, None)
    assert not result.fell
    assert result.qp_failures == 0
    assert len(result.steps) == len(driver.plan.steps)
    assert not result.violations_of("relation", "contact_set")
    assert not result.violations_of("contact")
    for rec in result.steps:
        tread = driver.scene.scenario.treads[rec.to_tread]
        assert tread.x_start <= rec.landing_sole[0] <= tread.x_end


HD_FIRST = """name = "hd_first"
description = "one huge drop after a flat step: the fore hand braces on the rail"
seed = 0

[[tread]]
[[tread]]
rise = 0.0
[[tread]]
rise = -0.15
[[tread]]
rise = 0.0
[[tread]]
rise = 0.0
"""


@pytest.mark.sim
def test_huge_drop_step_braces_on_the_rail(tmp_path: Path) -> None:
    """Step 1 (hd, lh_af): the fore (left) hand braces on the upper tread's rail just ahead
    of the stance foot (:data:`~wbl_mujoco.phase_space.limbs.BRACE_OFFSETS`) and lets go
    after :data:`~wbl_mujoco.phase_space.limbs.BRACE_HOLD_S`; the stance foot lifts its
    heel at its dorsiflexion limit (:mod:`~wbl_mujoco.control.heel_off`). Before both, the reach
    to the lower tread's rail tipped the torso 30 deg before the touch."""
    path = tmp_path / "hd_first.toml"
    path.write_text(HD_FIRST)
    scenario = load_scenario(path)
    commands = commands_from_steps(intended_steps(scenario, GRID))
    assert [c.s.value for c in commands][1] == "lh_af"
    driver = ScenarioDriver(build_scene(scenario), commands, GRID)
    joined: list[float] = []

    def tick(d: mujoco.MjData, tau: float) -> None:
        s = driver.controller.support
        if s.left_hand and s.hand_normals[0] is not None:
            joined.append(tau)

    result = driver.run(duration=1.8, on_tick=tick)
    assert not result.fell
    assert result.qp_failures == 0
    assert joined
    assert not [v for v in result.violations_of("relation", "contact_set") if v.step == 1]
    assert not result.violations_of("contact")
