"""Walks between swings (``phase_space/walks.py``): the split of a step sequence at its PM
steps and the plans of the walk up to a gap and the walk after it. Fast, no physics."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from phase_fixtures import STOP, cracked_stop, mixed, stop_before_swing

from wbl_mujoco.control.driver import ScenarioDriver
from wbl_mujoco.control.walk_tuning import WALK_PARAMS
from wbl_mujoco.phase_space import KeyframeGrid, PlannerParams, commands_from_steps, plan_steps
from wbl_mujoco.phase_space.errors import PlanError
from wbl_mujoco.phase_space.walks import (
    EDGE_REST_OFFSET,
    LANDING_STAGGER,
    SWING_LANDING_MARGIN,
    edge_foothold,
    final_landing,
    landing_feet,
    local_commands,
    local_waits,
    plan_walk,
    plan_walks,
    span_at,
)
from wbl_mujoco.spec.vocabulary import Mode
from wbl_mujoco.world.parse import load_scenario
from wbl_mujoco.world.scene import build_scene
from wbl_mujoco.world.steps import intended_steps

SCENARIOS = Path(__file__).resolve().parents[1] / "scenarios"
GRID = KeyframeGrid(3)
PARAMS = PlannerParams()


@pytest.fixture(scope="module")
def crack():
    sc = load_scenario(SCENARIOS / "stair_crack.toml")
    return sc, commands_from_steps(intended_steps(sc, GRID))


def test_spans_split_at_the_swing(crack) -> None:
    _, cmds = crack
    k_pm = next(c.k for c in cmds if c.p is Mode.PM)
    first = span_at(cmds, 0)
    assert (first.k0, first.k1, first.swing_after) == (0, k_pm, True)
    after = span_at(cmds, k_pm + 1)
    assert (after.k0, after.k1, after.swing_after) == (k_pm + 1, len(cmds), False)
    local = local_commands(cmds, after)
    assert [c.k for c in local] == list(range(len(local)))
    assert local[0].from_tread == cmds[k_pm].to_tread
    assert local_waits({k_pm + 2: 3.0, 0: 1.0}, after) == {1: 3.0}
    assert after.local(k_pm + 2) == 1


def test_walk_to_the_gap_ends_at_its_edge_and_the_next_starts_landed(crack) -> None:
    """The walk before the swing ends with its last foothold at the edge of the tread before
    the gap; the walk after it starts from the landing stance on the far tread."""
    sc, cmds = crack
    (span0, plan0), (span1, plan1) = plan_walks(cmds, sc.treads, GRID, PARAMS)
    k_pm = span0.k1
    before = sc.treads[cmds[k_pm].from_tread]
    assert plan0.steps[-1].landing[0] == pytest.approx(edge_foothold(before, PARAMS))
    assert len(plan0.steps) == k_pm
    after = sc.treads[cmds[k_pm].to_tread]
    assert span1.k0 == k_pm + 1 and span1.k1 == len(cmds)
    assert plan1.steps[0].foothold[0] == pytest.approx(after.x_start + SWING_LANDING_MARGIN
                                                       + LANDING_STAGGER)
    feet_x = sorted(p[0] for p in plan1.initial_state.foot_pos)
    assert feet_x[1] - feet_x[0] == pytest.approx(LANDING_STAGGER)


@pytest.mark.parametrize("first", ["walk", "stop"])
def test_the_walk_after_a_swing_starts_where_the_feet_landed(first: str) -> None:
    """``landed`` (the measured (left, right) sole x of the swing's landing) replaces the
    planned landing: the plan starts with the feet there (a normal first step: the right foot
    in front, its stance; a first stop: the right foot behind, its stance, the left closed
    ahead), so that its first step's length is measured from where the stance foot stands."""
    if first == "walk":
        sc = load_scenario(SCENARIOS / "stair_crack.toml")
        treads, cmds = sc.treads, commands_from_steps(intended_steps(sc, GRID))
    else:
        treads, cmds = cracked_stop(human_s=2.0)
    k_pm = next(c.k for c in cmds if c.p is Mode.PM)
    rear, front = landing_feet(treads[cmds[k_pm].to_tread])
    # the rear foot 1.5 cm short, the front 1.2 cm short of where they were to land
    rear, front = rear - 0.015, front - 0.012
    landed = (rear, front) if first == "walk" else (front, rear)
    _, plan = plan_walk(cmds, k_pm + 1, treads, GRID, PARAMS, landed=landed)
    r0 = plan.initial_state
    assert (r0.foot_pos[0][0], r0.foot_pos[1][0]) == pytest.approx(landed, abs=1e-9)
    assert plan.steps[0].foothold[0] == pytest.approx(landed[1], abs=1e-9)
    for st in plan.steps:
        assert GRID.cell(st.command.q).contains(st.apex_velocity, st.step_length)


def test_the_walk_to_the_gap_comes_to_rest_over_its_closed_feet(crack) -> None:
    """Before a swing the final stop rests the CoM over the front foot x_K
    (:data:`EDGE_REST_OFFSET`), not ``slm_rest_offset`` behind it as a walk's final stop
    elsewhere does (there the CoM was 2 cm inside the heels of the closed feet)."""
    sc, cmds = crack
    (_, plan0), (_, plan1) = plan_walks(cmds, sc.treads, GRID, PARAMS)
    x_k = plan0.steps[-1].landing[0]
    assert plan0.sample(plan0.t_end).com_pos[0] == pytest.approx(x_k + EDGE_REST_OFFSET,
                                                                 abs=1e-6)
    last = plan1.steps[-1].landing[0]  # the walk after the swing ends as any walk
    assert plan1.sample(plan1.t_end).com_pos[0] == pytest.approx(last + PARAMS.slm_rest_offset,
                                                                 abs=1e-6)


def test_the_driver_plans_the_first_walk(crack) -> None:
    sc, cmds = crack
    driver = ScenarioDriver(build_scene(sc), cmds, GRID)
    span, plan = plan_walk(cmds, 0, sc.treads, GRID, driver.params)
    assert driver.walk == span
    assert [s.foothold for s in driver.plan.steps] == [s.foothold for s in plan.steps]


def test_a_swing_without_a_step_before_it_is_a_plan_error(crack) -> None:
    sc, cmds = crack
    k_pm = next(c.k for c in cmds if c.p is Mode.PM)
    with pytest.raises(PlanError, match="walking step before it"):
        plan_walk(cmds, k_pm, sc.treads, GRID, PARAMS)


def test_a_sequence_may_end_with_a_swing(crack) -> None:
    """The swing is the last move (onto the map's last tread): only the walk before it is
    planned, ending at the gap's edge; the swing lands side by side on the last tread."""
    sc, cmds = crack
    k_pm = next(c.k for c in cmds if c.p is Mode.PM)
    walks = plan_walks(cmds[:k_pm + 1], sc.treads, GRID, PARAMS)
    assert [(s.k0, s.k1, s.swing_after) for s, _ in walks] == [(0, k_pm, True)]
    after = sc.treads[cmds[k_pm].to_tread]
    left, right = final_landing(after)
    assert left[0] == right[0] and left[1] > PARAMS.hip_width / 2 and right[1] == -left[1]
    for foot in (left, right):
        assert after.x_start + PARAMS.foot_half_length < foot[0] < after.x_end
        assert foot[2] == after.height


def test_edge_foothold_keeps_the_sole_on_the_tread(crack) -> None:
    sc, _ = crack
    t = sc.treads[2]
    assert t.x_end - edge_foothold(t, PARAMS) == pytest.approx(PARAMS.foot_half_length
                                                               + PARAMS.foothold_margin)


# ---- a walk after a swing that starts with a stop (a human right after the gap) -----------


@pytest.fixture(scope="module")
def stop_after_swing():
    treads, cmds = cracked_stop(human_s=2.0)
    walks = plan_walks(cmds, treads, GRID, PARAMS)
    assert [(w.k0, w.k1) for w, _ in walks] == [(0, 1), (2, 5)]
    return treads, cmds, walks[1][1]


def _foot_contacts(plan):
    return [c for c in plan.contact_schedule if c.limb.endswith("foot")]


def test_a_walk_starting_with_a_stop_starts_at_rest_in_its_closed_stance(stop_after_swing):
    treads, cmds, plan = stop_after_swing
    landed = treads[cmds[1].to_tread]
    st = plan.steps[0]
    assert st.command.p is Mode.SLM and st.t_start == 0.0
    rear, front = landing_feet(landed)
    assert front - rear == pytest.approx(LANDING_STAGGER)
    assert rear == pytest.approx(landed.x_start + SWING_LANDING_MARGIN)
    r0 = plan.initial_state
    assert r0.contacts == (True, True, False, False)
    assert r0.com_vel == pytest.approx([0, 0, 0], abs=1e-12)
    assert r0.com_acc == pytest.approx([0, 0, 0], abs=1e-12)
    # the stop's stance foot (right) is the rear landing foot, the closed (left) one the front
    assert r0.foot_pos[1] == pytest.approx(st.foothold, abs=1e-12)
    assert r0.foot_pos[0] == pytest.approx(st.landing, abs=1e-12)
    assert (r0.foot_pos[1][0], r0.foot_pos[0][0]) == pytest.approx((rear, front), abs=1e-12)
    m = PARAMS.foot_half_length + PARAMS.foothold_margin
    for f in r0.foot_pos:
        assert landed.x_start + m - 1e-12 <= f[0] <= landed.x_end - m + 1e-12
        assert f[2] == pytest.approx(landed.height)
    assert abs(r0.foot_pos[0][1] - r0.foot_pos[1][1]) > 0.1
    # the CoM at the stop's rest position, over the stance foot, at the CoM height
    assert r0.com_pos == pytest.approx(
        (rear + PARAMS.slm_rest_offset, st.foothold[1] + PARAMS.stop_inside,
         landed.height + PARAMS.com_height), abs=1e-12)


def test_the_first_stop_looks_like_the_hold_of_a_stop_inside_a_walk(stop_after_swing):
    _, _, plan = stop_after_swing
    treads, commands = mixed()
    mid = plan_steps(commands, treads)
    k = next(s.command.k for s in mid.steps if s.command.p is Mode.SLM)
    launch = next(s for s in mid.segments if s.k == k and s.label == "launch")
    a, b = mid.sample(launch.t0 - 1e-6), plan.initial_state

    def rel(r, stance: int) -> tuple[float, ...]:
        com, feet = r.com_pos, r.foot_pos
        side = 1.0 if stance == 0 else -1.0
        return (com[0] - feet[stance][0], side * (feet[stance][1] - com[1]),
                feet[1 - stance][0] - feet[stance][0], com[2] - feet[stance][2])

    ra, rb = rel(a, mid.steps[k].stance), rel(b, plan.steps[0].stance)
    # the CoM at the same place relative to the stance foot (behind it, just inside it)
    assert ra[:2] == pytest.approx(rb[:2], abs=1e-9)
    assert rb[:2] == pytest.approx((PARAMS.slm_rest_offset, PARAMS.stop_inside), abs=1e-9)
    # the other foot closed ahead by a stop's step length (that stop's: 0.11 m on its treads)
    cell = GRID.cell(STOP)
    assert cell.contains(0.0, ra[2]) and cell.contains(0.0, rb[2])
    assert rb[2] == pytest.approx(LANDING_STAGGER)
    assert rb[3] == pytest.approx(PARAMS.com_height)
    assert a.contacts == b.contacts == (True, True, False, False)


@pytest.mark.parametrize("wait", [None, 0.5])
def test_the_first_stop_holds_for_its_wait_then_relaunches(wait: float | None) -> None:
    treads, cmds = cracked_stop(human_s=2.0)
    _, plan = plan_walk(cmds, 2, treads, GRID, PARAMS, None if wait is None else {2: wait})
    expect = PARAMS.initial_hold_s + 2 * PARAMS.settle_s + PARAMS.close_s + PARAMS.human_margin_s \
        + (treads[4].human_s if wait is None else wait)
    st = plan.steps[0]
    segs = [(s.label, s.t0, s.t1) for s in plan.segments if s.k == 0]
    assert [lb for lb, *_ in segs] == ["stand", "hold", "launch"]
    t_launch = segs[2][1]
    assert t_launch == pytest.approx(expect, abs=1e-12)
    # measured: at rest on both (unmoving) feet from t = 0 until the launch, then moving
    r0 = plan.initial_state
    for t in np.linspace(0.0, t_launch, 200):
        r = plan.sample(float(t))
        assert r.com_pos == pytest.approx(r0.com_pos, abs=1e-12)
        assert r.com_vel == pytest.approx([0, 0, 0], abs=1e-12)
        assert r.foot_pos == pytest.approx(r0.foot_pos, abs=1e-12)
        assert r.contacts == (True, True, False, False) and r.k == 0 and r.mode is Mode.SLM
    assert plan.sample(t_launch + 0.01).com_vel[0] > 0.0
    # the relaunch ends at step 1's keyframe apex over its stance foot (the closed foot)
    nxt = plan.steps[1]
    v1 = GRID.value(nxt.command.q)[0]
    c, cv, _ = plan.com(st.t_end)
    assert (c[0], cv[0]) == pytest.approx((nxt.foothold[0], v1), abs=1e-9)
    assert nxt.foothold == pytest.approx(st.landing)


def test_the_first_stop_and_the_relaunch_lie_in_their_keyframe_cells(stop_after_swing):
    treads, cmds, plan = stop_after_swing
    feet = _foot_contacts(plan)
    for st in plan.steps:
        ts = np.linspace(st.t_start, st.t_end, 2000)
        if st.command.p is Mode.SLM:
            apex = min(abs(plan.com(float(t))[1][0]) for t in ts)
            # the closed foot stands from t = 0: its contact starts at the plan's start
            landing = [f for f in feet if f.t0 == 0.0 and f.position != st.foothold]
        else:
            xs = np.array([plan.com(float(t))[0][0] for t in ts])
            i = int(np.searchsorted(xs, st.foothold[0]))
            apex = plan.com(float(ts[i]))[1][0]
            landing = [f for f in feet if abs(f.t0 - st.t_end) < 1e-9]
        length = landing[0].position[0] - st.foothold[0]
        assert apex == pytest.approx(st.apex_velocity, abs=2e-3)
        assert length == pytest.approx(st.step_length, abs=1e-9)
        assert GRID.cell(st.command.q).contains(apex, length)
        if st.command.q.is_normal:
            assert GRID.abstraction(apex, length) == st.command.q
    assert plan.steps[0].command.q == STOP
    assert (plan.steps[0].apex_velocity, plan.steps[0].step_length) == pytest.approx(
        GRID.value(STOP), abs=0.05)


def test_a_walk_starting_with_a_stop_keeps_the_feet_on_their_treads(stop_after_swing):
    treads, _, plan = stop_after_swing
    for c in _foot_contacts(plan):
        tr = next(t for t in treads if t.x_start <= c.position[0] <= t.x_end)
        assert not tr.crack and c.position[2] == pytest.approx(tr.height)
        m = PARAMS.foot_half_length + (PARAMS.foothold_margin if c.t0 == 0.0 else 0.0)
        assert tr.x_start + m - 1e-9 <= c.position[0] <= tr.x_end - m + 1e-9
    for t in np.linspace(0.0, plan.t_end, 1500):
        r = plan.sample(float(t))
        for i in (0, 1):
            x, _, z = r.foot_pos[i]
            below = [tr.height for tr in treads if not tr.crack
                     and tr.x_start < x + 0.11 and tr.x_end > x - 0.11]
            assert z >= max(below, default=-1.0) - 1e-9


# ---- a walk before a swing that ends with a stop (a human beyond the gap) ------------------


@pytest.fixture(scope="module")
def stop_then_swing():
    treads, cmds = stop_before_swing(human_s=2.0)
    walks = plan_walks(cmds, treads, GRID, PARAMS)
    assert [(w.k0, w.k1, w.swing_after) for w, _ in walks] == [(0, 3, True), (4, 6, False)]
    return treads, cmds, walks


@pytest.mark.parametrize("wait", [None, 0.5])
def test_a_walk_ending_in_a_stop_stops_holds_for_its_wait_and_ends_there(wait) -> None:
    """The stop is planned as inside a walk up to the end of its hold (the human beyond the
    gap: its tread's human_s, or the caller's wait), then the plan stands end_hold_s at rest."""
    treads, cmds = stop_before_swing(human_s=2.0)
    _, plan = plan_walk(cmds, 0, treads, GRID, PARAMS, None if wait is None else {2: wait})
    st = plan.steps[-1]
    assert st.command.p is Mode.SLM and st.command.k == 2 and len(plan.steps) == 3
    segs = [(s.label, s.t0, s.t1) for s in plan.segments if s.k >= 2]
    assert [(lb, k) for (lb, *_), k in zip(segs, [2, 2, 3], strict=True)] == [
        ("stop", 2), ("hold", 2), ("hold", 3)]
    (_, t_in, t_rest), (_, _, t_hold_end), (_, t_fin, t_end) = segs
    human = treads[4].human_s if wait is None else wait
    assert t_hold_end - t_rest == pytest.approx(
        2 * PARAMS.settle_s + PARAMS.close_s + human + PARAMS.human_margin_s, abs=1e-12)
    assert st.t_end == pytest.approx(t_hold_end, abs=1e-12) and t_fin == st.t_end
    assert t_end - t_fin == pytest.approx(PARAMS.end_hold_s) and plan.t_end == t_end
    # measured: arrives moving, at rest from t_rest to the end of the plan, never backwards
    ts = np.linspace(t_in, plan.t_end, 3000)
    xd = np.array([plan.com(float(t))[1][0] for t in ts])
    assert xd[0] > 0.3 and np.all(xd >= -1e-12)
    assert np.all(np.abs(xd[ts >= t_rest]) < 1e-12)
    at_rest = ts[np.abs(xd) < 1e-12]
    assert at_rest[-1] - at_rest[0] >= human + PARAMS.human_margin_s
    # the stop's keyframe measured on the plan: apex 0 at rest, the closed foot's step length
    feet = _foot_contacts(plan)
    closed = [c for c in feet if c.t0 > t_rest and c.t1 == plan.t_end]
    assert len(closed) == 1
    apex = min(abs(v) for v in xd)
    length = closed[0].position[0] - st.foothold[0]
    assert length == pytest.approx(st.step_length, abs=1e-12)
    assert GRID.cell(STOP).contains(apex, length) and st.command.q == STOP
    # it closes while at rest, settle_s after coming to rest
    assert closed[0].t0 == pytest.approx(t_rest + PARAMS.settle_s + PARAMS.close_s)


def test_a_walk_ending_in_a_stop_ends_at_rest_with_the_front_foot_at_the_edge(
        stop_then_swing) -> None:
    treads, cmds, walks = stop_then_swing
    (_, plan0), (_, plan1) = walks
    st = plan0.steps[-1]
    tread = treads[st.command.to_tread]
    edge = edge_foothold(tread, PARAMS)
    end = plan0.sample(plan0.t_end)
    front = int(np.argmax(end.foot_pos[:, 0]))
    assert front == 1 - st.stance
    assert end.foot_pos[front] == pytest.approx(st.landing, abs=1e-12)
    assert end.foot_pos[front][0] == pytest.approx(edge, abs=1e-9)
    assert end.foot_pos[st.stance] == pytest.approx(st.foothold, abs=1e-12)
    assert end.foot_pos[front][0] - end.foot_pos[st.stance][0] == pytest.approx(st.step_length)
    m = PARAMS.foot_half_length + PARAMS.foothold_margin
    for f in end.foot_pos:
        assert tread.x_start + m - 1e-9 <= f[0] <= tread.x_end - m + 1e-9
        assert f[2] == pytest.approx(tread.height)
    assert abs(end.foot_pos[0][1] - end.foot_pos[1][1]) == pytest.approx(PARAMS.hip_width)
    assert end.contacts == (True, True, False, False) and end.k == len(plan0.steps)
    # at rest: at the stop's rest position behind the stance foot, laterally between the feet
    assert end.com_vel == pytest.approx([0, 0, 0], abs=1e-12)
    assert end.com_acc == pytest.approx([0, 0, 0], abs=1e-9)
    assert end.com_pos[0] == pytest.approx(st.foothold[0] + PARAMS.slm_rest_offset, abs=1e-12)
    assert end.com_pos[1] == pytest.approx(end.foot_pos[:, 1].mean(), abs=1e-12)
    # no second closing swing: after the stop's closing touchdown no foot moves
    t_close = max(c.t0 for c in _foot_contacts(plan0))
    assert t_close < st.t_end
    for t in np.linspace(t_close, plan0.t_end, 200):
        r = plan0.sample(float(t))
        assert r.foot_pos == pytest.approx(end.foot_pos, abs=1e-12)
        assert r.contacts == (True, True, False, False)
    # continuous everywhere, the feet never below a tread
    ts = {s.t0 for s in plan0.segments} | {q.t0 for q in plan0.y_pieces}
    for t in sorted(t for t in ts if 1e-6 < t < plan0.t_end - 1e-6):
        a, b = plan0.sample(t - 1e-9), plan0.sample(t + 1e-9)
        assert np.max(np.abs(a.com_pos - b.com_pos)) < 1e-6, t
        assert np.max(np.abs(a.com_vel - b.com_vel)) < 1e-5, t
        assert np.max(np.abs(a.foot_pos - b.foot_pos)) < 1e-6, t
    for s in plan0.steps:
        assert GRID.cell(s.command.q).contains(s.apex_velocity, s.step_length)
    # the walk after the swing plans from the landing stance on the human's tread
    landed = treads[cmds[3].to_tread]
    rear, front_x = landing_feet(landed)
    feet_x = sorted(f[0] for f in plan1.initial_state.foot_pos)
    assert feet_x == pytest.approx([rear, front_x], abs=1e-9)
    assert plan1.steps[0].foothold[0] == pytest.approx(front_x)


def test_plan_steps_rejects_a_final_stop_unless_a_swing_follows(stop_then_swing) -> None:
    treads, cmds, walks = stop_then_swing
    span = walks[0][0]
    local = local_commands(cmds, span)
    with pytest.raises(PlanError, match="the last step 2 is a SLM step: a stop needs the step "
                                        "after it"):
        plan_steps(local, treads, GRID, PARAMS)
    with pytest.raises(PlanError, match="end_in_stop: the last step 1 is a PIPM step"):
        plan_steps(local[:2], treads, GRID, PARAMS, end_in_stop=True)
    # what plan_walk passes: the same plan as its own
    plan = plan_steps(local, treads, GRID, PARAMS, None, None,
                      {3: edge_foothold(treads[2], PARAMS)}, end_in_stop=True)
    assert plan.t_end == walks[0][1].t_end
    assert [s.landing for s in plan.steps] == [s.landing for s in walks[0][1].steps]


RANDOM_50 = SCENARIOS / "random_50.toml"


@pytest.mark.parametrize("seed", range(20))
def test_random_50_seeds_plan_as_walks(seed: int) -> None:
    """Every walk of 20 draws of random_50 plans (6 of them have a stop right before a swing;
    seed 18's sequence ends with a swing onto the last tread),
    inside its cells with its feet on the treads; a walk ending in a stop ends at the edge."""
    sc = load_scenario(RANDOM_50, levels=GRID.n, seed=seed)
    cmds = commands_from_steps(intended_steps(sc, GRID))
    walks = plan_walks(cmds, sc.treads, GRID, PARAMS)
    assert sum(len(p.steps) for _, p in walks) + sum(w.swing_after for w, _ in walks) == len(
        cmds)
    for span, p in walks:
        for st in p.steps:
            assert GRID.cell(st.command.q).contains(st.apex_velocity, st.step_length)
        for c in _foot_contacts(p):
            tr = next(t for t in sc.treads if t.x_start <= c.position[0] <= t.x_end)
            assert not tr.crack and c.position[2] == pytest.approx(tr.height)
        if span.swing_after:
            end = p.sample(p.t_end)
            assert end.com_vel == pytest.approx([0, 0, 0], abs=1e-12)
            if p.steps[-1].command.p is Mode.SLM:  # (other walks may end short of the edge)
                edge = edge_foothold(sc.treads[cmds[span.k1].from_tread], PARAMS)
                assert max(end.foot_pos[:, 0]) == pytest.approx(edge, abs=1e-9)
    ends_in_stop = [w.k1 for w, p in walks if w.swing_after and p.steps[-1].command.p is Mode.SLM]
    assert bool(ends_in_stop) == (seed in (0, 4, 6, 8, 13, 18))


@pytest.mark.parametrize("seed", [1, 11])
def test_a_huge_drop_after_a_stop_keeps_the_com_within_the_legs_reach(seed: int) -> None:
    """random_50 draws 1 and 11 relaunch from a stop straight into a huge drop: its stance foot
    is the stop's closed foot, 0.12 m ahead. The drop's CoM lift rises at most
    ``drop_lift_slope`` per metre from the foothold before, so the CoM stays below the lifted
    walking height over the upper sole (with the whole lift it rose to 0.95 m there, beyond
    the leg's 0.94 m reach)."""
    sc = load_scenario(RANDOM_50, levels=GRID.n, seed=seed)
    cmds = commands_from_steps(intended_steps(sc, GRID))
    (span, plan), *_ = plan_walks(cmds, sc.treads, GRID, WALK_PARAMS)
    k = next(i for i, c in enumerate(cmds) if i > 0 and c.p is Mode.MMCM
             and cmds[i - 1].p is Mode.SLM)
    assert span.k0 == 0 and k < len(plan.steps)
    step = plan.steps[k]
    assert sc.treads[step.command.to_tread].height < sc.treads[step.command.from_tread].height
    ts = np.linspace(plan.steps[k - 1].t_start, step.t_end, 400)
    over = [plan.sample(float(t)).com_pos[2] - step.foothold[2] for t in ts]
    assert max(over) < WALK_PARAMS.com_height + WALK_PARAMS.drop_com_lift
