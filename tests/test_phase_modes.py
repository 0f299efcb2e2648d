"""The four locomotion modes: closed forms, energies, validated setters, MMCM forces."""

from __future__ import annotations

import math

import numpy as np
import pytest

from wbl_mujoco.phase_space import MMCM, PIPM, PM, SLM, ModeNotConfigured, PhaseState
from wbl_mujoco.phase_space.errors import PlanError
from wbl_mujoco.phase_space.mode import eval_piece
from wbl_mujoco.phase_space.pipm import hyperbolic_time_to, omega_from_surface

W = math.sqrt(9.81 / 0.88)


def _numeric(mode, t_end: float, dt: float = 1e-4) -> PhaseState:
    """RK4 integration of the mode's own acceleration law."""
    x, v = mode.initial_state
    t = 0.0
    while t < t_end - 1e-12:
        h = min(dt, t_end - t)
        a1 = mode.accel(PhaseState(x, v), t)
        a2 = mode.accel(PhaseState(x + h / 2 * v, v + h / 2 * a1), t + h / 2)
        a3 = mode.accel(PhaseState(x + h / 2 * (v + h / 2 * a1), v + h / 2 * a2), t + h / 2)
        a4 = mode.accel(PhaseState(x + h * (v + h / 2 * a2), v + h * a3), t + h)
        x += h * (v + h / 6 * (a1 + a2 + a3))
        v += h / 6 * (a1 + 2 * a2 + 2 * a3 + a4)
        t += h
    return PhaseState(x, v)


def test_pipm_closed_form_matches_its_law_and_conserves_energy() -> None:
    m = PIPM(0.3, W)
    m.set_initial_state(0.0, 1.1)
    e0 = m.energy(m.initial_state)
    for t in np.linspace(0.0, 0.6, 13):
        s = m.state(t)
        assert m.energy(s) == pytest.approx(e0, abs=1e-12)
    num = _numeric(m, 0.6)
    assert m.state(0.6).x == pytest.approx(num.x, abs=1e-9)
    assert m.state(0.6).xd == pytest.approx(num.xd, abs=1e-9)
    assert m.apex.xd == pytest.approx(math.sqrt(2 * e0))
    assert m.state(m.time_to(0.3)).xd == pytest.approx(m.apex.xd, abs=1e-9)


def test_pipm_omega_from_the_com_surface() -> None:
    # line z = 0.2 x + 0.9 over a foot at (0.5, 0.1): z_apex = 0.9 m
    assert omega_from_surface(0.2, 0.9, 0.5, 0.1) == pytest.approx(math.sqrt(9.81 / 0.9))
    with pytest.raises(ValueError, match="above the foot"):
        omega_from_surface(0.0, 0.1, 0.0, 0.2)


def test_pm_is_a_stable_pendulum_with_the_swing_apex() -> None:
    m = PM(1.0, 2.96)
    m.set_apex(1.7)
    assert m.apex == PhaseState(1.0, 1.7)
    assert m.amplitude() == pytest.approx(1.7 / 2.96)
    t_q = math.pi / (2 * 2.96)
    assert m.state(t_q).x == pytest.approx(1.0 + 1.7 / 2.96, abs=1e-12)
    assert m.state(t_q).xd == pytest.approx(0.0, abs=1e-12)
    num = _numeric(m, 0.5)
    assert m.state(0.5).x == pytest.approx(num.x, abs=1e-9)
    assert m.time_to(1.3) == pytest.approx(math.asin(0.3 * 2.96 / 1.7) / 2.96, abs=1e-12)
    assert math.isnan(m.phase_velocity_sq(1.0 + 0.6))  # beyond the amplitude


def test_slm_stops_holds_and_launches() -> None:
    m = SLM()
    m.set_parameters(rest=1.0, decel=1.0, hold_s=2.0, exit_state=(1.2, 0.6))
    m.set_initial_state(1.0 - 0.32, 0.8)  # on the stop branch: 0.8^2 = 2 * 1.0 * 0.32
    t_stop, t_hold, t_launch = m.durations()
    assert t_stop == pytest.approx(0.8)
    assert m.state(t_stop) == pytest.approx((1.0, 0.0), abs=1e-12)
    assert m.state(t_stop + 1.5) == pytest.approx((1.0, 0.0), abs=1e-12)
    end = m.state(t_stop + t_hold + t_launch)
    assert end.x == pytest.approx(1.2) and end.xd == pytest.approx(0.6)
    assert m.launch_accel == pytest.approx(0.36 / 0.4)
    assert m.apex == PhaseState(1.0, 0.0)
    assert m.energy(m.initial_state) is None


def test_modes_refuse_use_before_their_parameters() -> None:
    with pytest.raises(ModeNotConfigured,
                       match=r"PIPM: omega not set; call set_parameters\(\) first"):
        PIPM().accel(PhaseState(0.0, 0.0), 0.0)
    with pytest.raises(ModeNotConfigured, match="PM: initial state not set"):
        _ = PM(0.0, 3.0).apex
    with pytest.raises(ModeNotConfigured, match="SLM: rest position not set"):
        SLM().set_initial_state(0.0, 0.1)
    with pytest.raises(ModeNotConfigured, match="MMCM: contacts not set"):
        MMCM().contact_forces((0, 0, 0.9), 0.0, 0.0)
    with pytest.raises(ValueError, match="omega must be > 0"):
        PIPM(0.0, -1.0)
    with pytest.raises(ValueError, match="deceleration must be > 0"):
        SLM().set_parameters(0.0, 0.0, 1.0, (0.1, 0.5))


def test_hyperbolic_time_to_is_the_inverse_of_the_closed_form() -> None:
    m = PIPM(0.0, W)
    m.set_initial_state(-0.3, 1.2)
    for t in (0.0, 0.1, 0.35, 0.7):
        x = m.state(t).x
        assert hyperbolic_time_to(-0.3, 1.2, 0.0, W, x) == pytest.approx(t, abs=1e-9)
    assert hyperbolic_time_to(-0.3, 0.1, 0.0, W, 0.5) == math.inf  # turns back before


def _mmcm(hand) -> MMCM:
    m = MMCM()
    m.set_vertical(0.0, 0.88, 0.4)
    m.set_contacts((0.0, -0.1, 0.0), hand, mass=60.0, mu=0.8)
    return m


@pytest.mark.parametrize("hand", [(-0.15, 0.4, 0.9), (0.35, -0.4, 0.75)])
def test_mmcm_forces_realise_the_wrench_inside_the_cones(hand) -> None:
    m = _mmcm(hand)
    mu = 0.8 / math.sqrt(2)
    for x, y in ((-0.25, -0.05), (0.0, -0.08), (0.25, -0.05)):
        com = np.array([x, y, 0.9])
        xdd, ydd = m.omega**2 * x, m.omega**2 * (y + 0.1)
        f = m.contact_forces(com, xdd, ydd)
        total = f.foot + f.hand
        assert total == pytest.approx(60.0 * np.array([xdd, ydd, 9.81 + 0.4]), abs=1e-6)
        moment = np.cross(np.array([0.0, -0.1, 0.0]) - com, f.foot) + np.cross(
            np.array(hand) - com, f.hand)
        assert moment[:2] == pytest.approx([0.0, 0.0], abs=1e-6)
        for fc in (f.foot, f.hand):
            assert fc[2] >= f.margin - 1e-9 > 0.0
            assert abs(fc[0]) <= mu * fc[2] - f.margin + 1e-6
            assert abs(fc[1]) <= mu * fc[2] - f.margin + 1e-6


def test_mmcm_maximal_acceleration_bounds_the_feasible_ones() -> None:
    m = _mmcm((-0.15, 0.4, 0.9))
    com = (0.0, -0.05, 0.9)
    a_max = m.max_acceleration(com, ydd=0.5)
    a_min = -m.max_acceleration(com, ydd=0.5, direction=-1.0)  # most negative xdd
    assert a_min < 0.0 < a_max
    m.contact_forces(com, 0.99 * a_max, 0.5)
    with pytest.raises(PlanError, match="no contact forces inside the friction cones"):
        m.contact_forces(com, a_max + 0.5, 0.5)


def test_pieces_evaluate_position_velocity_acceleration() -> None:
    m = PIPM(0.2, W)
    m.set_initial_state(0.0, 0.9)
    (p,) = m.pieces(1.0, 0.5)
    x, xd, xdd = eval_piece(p, 1.3)
    s = m.state(0.3)
    assert (x, xd) == pytest.approx((s.x, s.xd))
    assert xdd == pytest.approx(W**2 * (x - 0.2))
