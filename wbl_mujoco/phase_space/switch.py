"""Contact switches (paper Definition 1) and the lateral foot placement (ref. [4]).

A contact switch is the intersection of two adjacent phase-space curves xd^2 = f_a(x) and
xd^2 = f_b(x) ([m], [m^2/s^2]). For two PIPM curves about feet x_k, x_{k+1} with apex
velocities v_k, v_{k+1} and the same omega it has the closed form

.. math:: x_{sw} = \\frac{v_{k+1}^2 - v_k^2 + \\omega^2 (x_{k+1}^2 - x_k^2)}
                         {2 \\omega^2 (x_{k+1} - x_k)};

otherwise (unequal omega, PM, SLM branches) it is found by root finding on f_a - f_b.

Lateral timing: the lateral CoM y switches feet at the sagittal switch time t_sw, and the
lateral keyframe of each step is its turn (ydot = 0) at the moment the sagittal CoM passes
over the new foot, so sagittal and lateral phases stay synchronised step after step. A
Newton-Raphson search on the lateral foothold y_f makes the lateral PIPM about y_f, started
from the lateral state at t_sw, turn at that time; the lateral switch, the intersection of the
old and the new lateral phase curves (Definition 1 in y), is then at t_sw.
"""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np
from scipy.optimize import brentq

from wbl_mujoco.phase_space.errors import PlanError
from wbl_mujoco.phase_space.mode import LocomotionMode
from wbl_mujoco.phase_space.pipm import PIPM

Curve = Callable[[float], float]


def pipm_switch(x_k: float, v_k: float, x_k1: float, v_k1: float, omega: float) -> float:
    """Closed-form switch position [m] of two PIPM curves with equal omega [rad/s]."""
    if x_k1 == x_k:
        raise PlanError("PIPM switch: the two feet are at the same x")
    return (v_k1**2 - v_k**2 + omega**2 * (x_k1**2 - x_k**2)) / (2.0 * omega**2 * (x_k1 - x_k))


def find_switch(f_a: Curve, f_b: Curve, lo: float, hi: float, *, last: bool = False,
                samples: int = 64) -> float:
    """Position [m] in [lo, hi] where the phase curves f_a and f_b (xd^2 as functions of x)
    cross: the first crossing (the last with ``last``). Raises PlanError when they do not
    cross there."""
    xs = np.linspace(lo, hi, samples)
    d = np.array([f_a(x) - f_b(x) for x in xs])
    idx = [i for i in range(samples - 1)
           if np.isfinite(d[i]) and np.isfinite(d[i + 1]) and d[i] * d[i + 1] <= 0.0]
    if not idx:
        raise PlanError(f"phase curves do not intersect in [{lo:.3f}, {hi:.3f}] m")
    i = idx[-1] if last else idx[0]
    if d[i] == 0.0:
        return float(xs[i])
    if d[i + 1] == 0.0:
        return float(xs[i + 1])
    return float(brentq(lambda x: f_a(x) - f_b(x), xs[i], xs[i + 1], xtol=1e-13, rtol=1e-13))


def contact_switch(a: LocomotionMode, b: LocomotionMode, lo: float, hi: float, *,
                   last: bool = False) -> float:
    """Switch position [m] from mode ``a`` to mode ``b`` (their phase curves through their
    initial states): closed form for two PIPM-law curves of equal omega, root finding
    otherwise."""
    if isinstance(a, PIPM) and isinstance(b, PIPM) and abs(a.omega - b.omega) < 1e-12:
        ea, eb = a.energy(a.initial_state), b.energy(b.initial_state)
        if ea > 0.0 and eb > 0.0:
            x = pipm_switch(a.foot, math.sqrt(2 * ea), b.foot, math.sqrt(2 * eb), a.omega)
            if lo - 1e-9 <= x <= hi + 1e-9:
                return x
            raise PlanError(f"PIPM switch at {x:.3f} m lies outside [{lo:.3f}, {hi:.3f}] m")
    return find_switch(a.phase_curve(), b.phase_curve(), lo, hi, last=last)


def lateral_switch_time(current: LocomotionMode, y_f: float, omega: float, y_apex: float,
                        t_lo: float, t_hi: float) -> float:
    """Time [s, from the current mode's start] at which the current lateral trajectory meets
    the next lateral curve ydot^2 = w^2 ((y - y_f)^2 - (y_f - y_apex)^2), the PIPM about the
    foot y_f [m] that turns at y_apex [m]. Raises PlanError if it does not in [t_lo, t_hi]."""
    c2 = (y_f - y_apex) ** 2

    def g(t: float) -> float:
        y, yd = current.state(t)
        return yd * yd - omega * omega * ((y - y_f) ** 2 - c2)

    ts = np.linspace(t_lo, t_hi, 33)
    vals = [g(t) for t in ts]
    for i in range(len(ts) - 1):
        if vals[i] <= 0.0 <= vals[i + 1]:
            return float(brentq(g, ts[i], ts[i + 1], xtol=1e-13, rtol=1e-13))
    raise PlanError(f"lateral curves do not meet between t = {t_lo:.3f} and {t_hi:.3f} s")


def lateral_foot_placement(y_s: float, yd_s: float, omega: float, t_turn: float,
                           guess: float, tol: float = 1e-12,
                           max_iter: int = 50) -> float:
    """Newton-Raphson search of the next lateral foothold y_f [m].

    From the lateral state (y_s [m], yd_s [m/s]) at the sagittal switch, the CoM follows the
    lateral PIPM about y_f, y(tau) = y_f + (y_s - y_f) cosh(w tau) + (yd_s / w) sinh(w tau).
    y_f is chosen so that the lateral CoM turns (ydot = 0, the lateral keyframe) at
    ``t_turn`` [s] after the switch, the time the sagittal CoM passes over the new foot; the
    lateral switch onto the new curve then happens at the sagittal switch time."""
    w = omega
    ch, sh = math.cosh(w * t_turn), math.sinh(w * t_turn)

    def err(y: float) -> float:  # ydot at the turn time [m/s]
        return w * (y_s - y) * sh + yd_s * ch

    y = guess
    for _ in range(max_iter):
        e = err(y)
        if abs(e) < tol:
            return y
        de = (err(y + 1e-6) - e) / 1e-6
        if de == 0.0:
            break
        y -= e / de
    if abs(err(y)) > 1e-9:
        raise PlanError(f"lateral foot placement did not converge (ydot {err(y):.2e} m/s)")
    return y


def lateral_foot_closed_form(y_s: float, yd_s: float, omega: float, t_turn: float) -> float:
    """The foothold [m] that makes the lateral CoM turn ``t_turn`` [s] after the switch:
    y_f = y_s + yd_s / (w tanh(w t_turn)) (the test oracle of the search)."""
    return y_s + yd_s / (omega * math.tanh(omega * t_turn))
