"""Contact switches (Definition 1) and the lateral Newton-Raphson foot placement."""

from __future__ import annotations

import math

import numpy as np
import pytest

from wbl_mujoco.phase_space import (
    PIPM,
    PM,
    SLM,
    PlanError,
    contact_switch,
    find_switch,
    lateral_foot_closed_form,
    lateral_foot_placement,
    pipm_switch,
)

W = math.sqrt(9.81 / 0.88)


def _hyp(foot: float, v: float, w: float = W) -> PIPM:
    m = PIPM(foot, w)
    m.set_initial_state(foot, v)
    return m


@pytest.mark.parametrize("seed", range(5))
def test_closed_form_pipm_switch_equals_the_numerical_intersection(seed: int) -> None:
    rng = np.random.default_rng(seed)
    x_k, l = rng.uniform(-1, 1), rng.uniform(0.45, 0.75)
    v_k, v_k1 = rng.uniform(0.4, 0.8, size=2)
    x_sw = pipm_switch(x_k, v_k, x_k + l, v_k1, W)
    a, b = _hyp(x_k, v_k), _hyp(x_k + l, v_k1)
    num = find_switch(a.phase_velocity_sq, b.phase_velocity_sq, x_k, x_k + l)
    assert x_sw == pytest.approx(num, abs=1e-10)
    assert a.phase_velocity_sq(x_sw) == pytest.approx(b.phase_velocity_sq(x_sw), abs=1e-10)
    assert contact_switch(a, b, x_k, x_k + l) == pytest.approx(num, abs=1e-10)


def test_switch_with_unequal_omega_uses_root_finding() -> None:
    a, b = _hyp(0.0, 0.6, 3.2), _hyp(0.6, 0.7, 3.5)
    x = contact_switch(a, b, 0.0, 0.6)
    assert a.phase_velocity_sq(x) == pytest.approx(b.phase_velocity_sq(x), abs=1e-10)
    assert x != pytest.approx(pipm_switch(0.0, 0.6, 0.6, 0.7, 3.2), abs=1e-4)


def test_pipm_to_pm_and_pm_to_pipm_switches() -> None:
    pm = PM(0.6, 2.96)
    pm.set_apex(1.7)
    grasp = contact_switch(_hyp(0.0, 0.6), pm, 0.0, 0.6 - 0.3)
    release = contact_switch(pm, _hyp(1.2, 0.6), 0.6 + 0.3, 1.2)
    assert 0.0 < grasp < 0.3 and 0.9 < release < 1.2
    assert release - 0.6 == pytest.approx(0.6 - grasp, abs=1e-9)  # symmetric geometry


def test_pipm_to_slm_stop_branch() -> None:
    slm = SLM()
    slm.set_parameters(rest=0.55, decel=1.0, hold_s=0.0, exit_state=(0.7, 0.6))
    x = contact_switch(_hyp(0.0, 0.6), slm, 0.0, 0.55)
    assert _hyp(0.0, 0.6).phase_velocity_sq(x) == pytest.approx(2 * 1.0 * (0.55 - x))


def test_curves_that_do_not_meet_raise() -> None:
    with pytest.raises(PlanError, match="phase curves do not intersect"):
        find_switch(lambda x: 1.0 + x * x, lambda x: 0.5, 0.0, 1.0)


@pytest.mark.parametrize("y_s,yd_s,t_turn", [(0.0, 0.28, 0.38), (0.02, -0.2, 0.3),
                                              (-0.01, 0.35, 0.5)])
def test_newton_raphson_foot_placement_turns_the_lateral_com_in_time(y_s, yd_s, t_turn):
    y_f = lateral_foot_placement(y_s, yd_s, W, t_turn, guess=math.copysign(0.1, yd_s))
    assert y_f == pytest.approx(lateral_foot_closed_form(y_s, yd_s, W, t_turn), abs=1e-12)
    m = PIPM(y_f, W)
    m.set_initial_state(y_s, yd_s)
    assert m.state(t_turn).xd == pytest.approx(0.0, abs=1e-10)
    assert math.copysign(1.0, y_f - y_s) == math.copysign(1.0, yd_s)
