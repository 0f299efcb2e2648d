"""Walks between swings (``phase_space/walks.py``): the split of a step sequence at its PM
steps and the plans of the walk up to a gap and the walk after it. Fast, no physics."""

from __future__ import annotations

from pathlib import Path

import pytest

from wbl_mujoco.control.driver import ScenarioDriver
from wbl_mujoco.phase_space import KeyframeGrid, PlannerParams, commands_from_steps
from wbl_mujoco.phase_space.errors import PlanError
from wbl_mujoco.phase_space.walks import (
    LANDING_STAGGER,
    SWING_LANDING_MARGIN,
    edge_foothold,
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


def test_the_driver_plans_the_first_walk(crack) -> None:
    sc, cmds = crack
    driver = ScenarioDriver(build_scene(sc), cmds, GRID)
    span, plan = plan_walk(cmds, 0, sc.treads, GRID, driver.params)
    assert driver.walk == span
    assert [s.foothold for s in driver.plan.steps] == [s.foothold for s in plan.steps]


def test_a_swing_without_a_step_before_or_after_it_is_a_plan_error(crack) -> None:
    sc, cmds = crack
    k_pm = next(c.k for c in cmds if c.p is Mode.PM)
    with pytest.raises(PlanError, match="walking step before it"):
        plan_walk(cmds, k_pm, sc.treads, GRID, PARAMS)
    with pytest.raises(PlanError, match="needs the step after it"):
        plan_walk(cmds[:k_pm + 1], 0, sc.treads, GRID, PARAMS)


def test_edge_foothold_keeps_the_sole_on_the_tread(crack) -> None:
    sc, _ = crack
    t = sc.treads[2]
    assert t.x_end - edge_foothold(t, PARAMS) == pytest.approx(PARAMS.foot_half_length
                                                               + PARAMS.foothold_margin)
