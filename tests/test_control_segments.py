"""Walks between swings (``control/segments.py``) and the driver's plan of the walk up to a gap:
fast, no physics."""

from __future__ import annotations

from pathlib import Path

import pytest

from wbl_mujoco.control.driver import (
    LANDING_STAGGER,
    SWING_LANDING_MARGIN,
    ScenarioDriver,
)
from wbl_mujoco.control.segments import (
    edge_foothold,
    local_commands,
    local_waits,
    segment_at,
)
from wbl_mujoco.phase_space import KeyframeGrid, PlannerParams, commands_from_steps
from wbl_mujoco.phase_space.errors import PlanError
from wbl_mujoco.spec.vocabulary import Mode
from wbl_mujoco.world.parse import load_scenario
from wbl_mujoco.world.scene import build_scene
from wbl_mujoco.world.steps import intended_steps

SCENARIOS = Path(__file__).resolve().parents[1] / "scenarios"
GRID = KeyframeGrid(3)


@pytest.fixture(scope="module")
def crack():
    sc = load_scenario(SCENARIOS / "stair_crack.toml")
    return sc, commands_from_steps(intended_steps(sc, GRID))


def test_segments_split_at_the_swing(crack) -> None:
    _, cmds = crack
    k_pm = next(c.k for c in cmds if c.p is Mode.PM)
    first = segment_at(cmds, 0)
    assert (first.k0, first.k1, first.swing_after) == (0, k_pm, True)
    after = segment_at(cmds, k_pm + 1)
    assert (after.k0, after.k1, after.swing_after) == (k_pm + 1, len(cmds), False)
    local = local_commands(cmds, after)
    assert [c.k for c in local] == list(range(len(local)))
    assert local[0].from_tread == cmds[k_pm].to_tread
    assert local_waits({k_pm + 2: 3.0, 0: 1.0}, after) == {1: 3.0}
    assert after.local(k_pm + 2) == 1


def test_walk_to_the_gap_ends_at_its_edge(crack) -> None:
    """The walk before the swing ends with its last foothold at the edge of the tread before
    the gap; the walk after it starts from the landing stance on the far tread."""
    sc, cmds = crack
    driver = ScenarioDriver(build_scene(sc), cmds, GRID)
    k_pm = driver.segment.k1
    before = sc.treads[cmds[k_pm].from_tread]
    last = driver.plan.steps[-1]
    assert last.landing[0] == pytest.approx(edge_foothold(before, driver.params))
    assert len(driver.plan.steps) == k_pm
    seg, plan = driver._plan_segment(k_pm + 1)
    after = sc.treads[cmds[k_pm].to_tread]
    assert seg.k0 == k_pm + 1
    first = plan.steps[0]
    assert first.foothold[0] == pytest.approx(after.x_start + SWING_LANDING_MARGIN
                                              + LANDING_STAGGER)
    feet_x = sorted(p[0] for p in plan.initial_state.foot_pos)
    assert feet_x[1] - feet_x[0] == pytest.approx(LANDING_STAGGER)


def test_a_swing_without_a_step_before_it_is_a_plan_error(crack) -> None:
    sc, cmds = crack
    k_pm = next(c.k for c in cmds if c.p is Mode.PM)
    driver = ScenarioDriver(build_scene(sc), cmds, GRID)
    with pytest.raises(PlanError, match="walking step before it"):
        driver._plan_segment(k_pm)


def test_edge_foothold_keeps_the_sole_on_the_tread(crack) -> None:
    sc, _ = crack
    p = PlannerParams()
    t = sc.treads[2]
    assert t.x_end - edge_foothold(t, p) == pytest.approx(p.foot_half_length
                                                          + p.foothold_margin)
