"""Lateral foot placement (:class:`LateralPlacement`) on a planned flat walk, the robot's feet
taken where their (shifted) references put them."""

from __future__ import annotations

import numpy as np
import pytest
from phase_fixtures import flat

from wbl_mujoco.control.foot_placement import LateralPlacement
from wbl_mujoco.phase_space import KeyframeGrid, PlannerParams, plan_steps

DT = 0.002


@pytest.fixture(scope="module")
def plan():
    treads, commands = flat(4)
    return plan_steps(commands, treads, KeyframeGrid(3), PlannerParams(com_height=0.73))


def _walk(plan, placement: LateralPlacement, error_y=lambda t: 0.0):
    """Run the placement over the plan with the CoM ``error_y(t)`` [m] beside its reference (at
    the reference's velocity); the feet follow their shifted references exactly. Returns
    (t, planned foot y (2,), shifted foot y (2,)) per tick."""
    out = []
    feet_y = np.array(plan.sample(0.0).foot_pos)[:, 1].copy()
    for t in np.arange(0.0, plan.t_end, DT):
        ref = plan.sample(t)
        com = np.array(ref.com_pos)
        com[1] += error_y(t)
        placement.update(plan, t, ref, com, np.array(ref.com_vel), (feet_y[0], feet_y[1]))
        shifted = placement.apply(ref, plan)
        feet_y = np.array(shifted.foot_pos)[:, 1].copy()
        out.append((t, np.array(ref.foot_pos)[:, 1].copy(), feet_y))
    return out


def _swings(plan, foot: int):
    seen = []
    for t in np.arange(0.0, plan.t_end, DT):
        s = plan.foot_swing(foot, t)
        if s is not None and (not seen or seen[-1] != s):
            seen.append(s)
    return seen


def test_without_a_lateral_error_the_feet_keep_the_plan(plan) -> None:
    for _, planned, shifted in _walk(plan, LateralPlacement(0.73)):
        assert shifted == pytest.approx(planned, abs=1e-12)


def test_a_lateral_error_moves_the_landing_beside_the_plan(plan) -> None:
    placement = LateralPlacement(0.73, gain=1.0, deadband=0.02, limit=0.05)
    rows = _walk(plan, placement, error_y=lambda t: 0.05)  # the CoM 5 cm left of its plan
    by_t = {round(t, 6): (p, s) for t, p, s in rows}
    for foot in (0, 1):
        for sw in _swings(plan, foot)[:2]:
            lift = by_t[round(DT * np.ceil(sw.t0 / DT), 6)]
            land = by_t[round(DT * np.floor((sw.t1 - 1e-9) / DT), 6)]
            start = lift[1][foot] - lift[0][foot]
            assert land[1][foot] - land[0][foot] == pytest.approx(0.03, abs=1e-6)
            # the foot leaves from where it stood: no step in the reference at lift-off
            assert abs(start) < 1e-6 or start == pytest.approx(0.03, abs=1e-6)
    # the reference never jumps: at most the swing's own blend rate per tick
    ys = np.array([s for _, _, s in rows]) - np.array([p for _, p, _ in rows])
    assert np.max(np.abs(np.diff(ys, axis=0))) < 0.002


def test_errors_inside_the_dead_zone_keep_the_plan(plan) -> None:
    rows = _walk(plan, LateralPlacement(0.73, deadband=0.02), error_y=lambda t: 0.015)
    for _, planned, shifted in rows:
        assert shifted == pytest.approx(planned, abs=1e-12)


def test_the_swing_foot_keeps_its_distance_from_the_stance_foot(plan) -> None:
    # a large error toward the stance side: the aim stops min_width beside the stance foot
    placement = LateralPlacement(0.73, deadband=0.0, limit=0.1, min_width=0.18)
    rows = _walk(plan, placement, error_y=lambda t: -0.1)
    left = _swings(plan, 0)[0]  # the left foot swings past the right stance foot
    land = [s for t, _, s in rows if t < left.t1][-1]
    assert land[0] - land[1] >= 0.18 - 1e-6


def test_a_bad_setting_is_refused() -> None:
    with pytest.raises(ValueError, match="LateralPlacement"):
        LateralPlacement(0.73, freeze=0.0)
    with pytest.raises(ValueError, match="LateralPlacement"):
        LateralPlacement(0.73, deadband=-0.01)
