"""The PM swing's pendulum: its energy, its start from a moving CoM, the lift-off lead, and the
hold's CoM reference after the touchdown."""

from __future__ import annotations

import math

import numpy as np
import pytest

from wbl_mujoco.control.pm_swing import (
    Pendulum,
    SwingTimes,
    hermite,
    hold_span,
    lift_lead,
)
from wbl_mujoco.phase_space.geometry import GRAVITY

PIVOT = np.array([3.0, 0.0, 2.28])


def _com(lead: float, drop: float) -> np.ndarray:
    return PIVOT + np.array([-lead, 0.0, -drop])


@pytest.mark.parametrize("drop", [0.95, 1.0, 1.05])
@pytest.mark.parametrize("apex", [0.9, 1.05, 1.2])
def test_the_lift_lead_gives_the_apex_from_rest(drop: float, apex: float) -> None:
    lead = lift_lead(drop, apex)
    pend = Pendulum.from_rest(PIVOT, _com(lead, drop))
    assert pend.apex_speed == pytest.approx(apex, abs=2e-3)
    # a lower handle (smaller drop) needs a shorter lead for the same apex
    assert lift_lead(drop - 0.05, apex) < lead


def test_energy_is_the_apex_of_the_swing_from_there() -> None:
    com = _com(0.34, 1.0)
    for vel in (np.zeros(3), np.array([0.2, 0.05, -0.06]), np.array([-0.1, 0.0, 0.03])):
        pend = Pendulum.from_state(PIVOT, com, vel)
        assert pend.apex_speed == pytest.approx(
            math.sqrt(2.0 * Pendulum.energy(PIVOT, com, vel)), abs=2e-3)
    # at rest the energy is g times the height above the circle's lowest point
    length = math.hypot(0.34, 1.0)
    assert Pendulum.energy(PIVOT, com, np.zeros(3)) == pytest.approx(GRAVITY * (length - 1.0))


def test_a_moving_start_swings_faster_and_sooner_than_from_rest() -> None:
    com = _com(0.34, 1.0)
    rest = Pendulum.from_rest(PIVOT, com)
    moving = Pendulum.from_state(PIVOT, com, np.array([0.2, 0.0, 0.0]))
    assert moving.theta_d[0] > 0.0 and rest.theta_d[0] == 0.0
    assert moving.apex_speed > rest.apex_speed
    assert moving.duration < rest.duration
    # both end at the far turning point, past the handle
    for pend in (rest, moving):
        assert pend.theta[-1] > 0.0 and abs(pend.theta_d[-1]) < 0.02


def test_a_start_moving_away_from_the_handle_still_swings_across() -> None:
    com = _com(0.30, 1.0)
    pend = Pendulum.from_state(PIVOT, com, np.array([-0.1, 0.0, 0.0]))
    assert pend.theta[-1] > abs(pend.theta0)  # it first rises, then passes the handle
    assert pend.apex_speed == pytest.approx(
        math.sqrt(2.0 * Pendulum.energy(PIVOT, com, np.array([-0.1, 0.0, 0.0]))), abs=2e-3)


def test_the_hold_pulls_the_com_over_the_feet_unless_its_capture_point_is_well_ahead() -> None:
    """Touchdown states measured on paper_fig7's first swing (0.74 m/s forward, 0.23 m behind
    the feet: the capture point 0.19 m ahead of the rear heel) and paper_fig6's second (moving
    back at 0.05 m/s, the capture point just behind the heel; the margin is
    ``HOLD_CAPTURE_MARGIN``). The first moves toward the feet at the recover's pace, below its
    touchdown speed (within the hold alone it peaked at 3.3 m/s) and still moving at the
    release; the second is pulled there within the hold."""
    times = SwingTimes()
    feet7 = np.array([[8.05, 0.1, 0.03], [8.2, -0.1, 0.03]])
    land, v = np.array([7.895, 0.009, 0.937]), np.array([0.742, -0.067, 0.09])
    target = np.array([feet7[:, 0].mean(), 0.0, land[2]])
    span = hold_span(land, v, feet7, times)
    assert span == pytest.approx(times.hold + times.recover)
    start = hermite(land, v, target, span, 0.0)
    np.testing.assert_allclose(start.position, land)
    np.testing.assert_allclose(start.velocity, v)
    taus = np.linspace(0.0, times.hold, 101)
    speeds = [np.linalg.norm(hermite(land, v, target, span, t).velocity) for t in taus]
    assert max(speeds) <= np.linalg.norm(v) + 1e-9
    end = hermite(land, v, target, span, times.hold)
    assert end.velocity[0] > 0.3 and land[0] < end.position[0] < target[0]

    feet6 = np.array([[8.95, 0.1, 0.34], [9.1, -0.1, 0.34]])
    land6, v6 = np.array([8.848, 0.022, 1.296]), np.array([-0.05, 0.151, 0.003])
    assert hold_span(land6, v6, feet6, times) == pytest.approx(times.hold)
    # forward at 0.5 m/s its capture point lies 0.16 m ahead of the heel
    assert hold_span(land6, np.array([0.5, 0.0, 0.0]), feet6, times) > times.hold
