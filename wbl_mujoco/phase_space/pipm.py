"""Mode (a): the prismatic inverted pendulum model, PIPM (paper Section V, ref. [4]).

Single foot contact at x_f [m]; the CoM moves on the line z = a x + b of the step. Moment
balance about the foot with no ankle torque, (x - x_f)(zdd + g) = (z - z_f) xdd, and zdd = a xdd
give exactly

.. math:: \\ddot x = \\omega^2 (x - x_f), \\qquad
          \\omega = \\sqrt{g / z_{apex}}, \\quad z_{apex} = a x_f + b - z_f,

with z_apex [m] the height of the CoM line above the foot. Closed form (tau = t - t0):
x = x_f + (x0 - x_f) cosh(w tau) + (xd0 / w) sinh(w tau). The orbital energy
E = xd^2/2 - w^2 (x - x_f)^2 / 2 [m^2/s^2] is conserved, the phase curve is the hyperbola
xd^2 = 2E + w^2 (x - x_f)^2 and the apex (CoM over the foot) has velocity sqrt(2E) when E > 0.
The same law with y, y_f is the lateral PIPM.
"""

from __future__ import annotations

import math
from collections.abc import Callable

from wbl_mujoco.phase_space.geometry import GRAVITY
from wbl_mujoco.phase_space.mode import HYP, LocomotionMode, PhaseState, Piece
from wbl_mujoco.spec.vocabulary import Mode


def omega_from_surface(a: float, b: float, x_foot: float, z_foot: float,
                       g: float = GRAVITY) -> float:
    """omega [rad/s] of a PIPM on the CoM line z = a x + b over the foot (x_foot, z_foot) [m]."""
    z_apex = a * x_foot + b - z_foot
    if not z_apex > 0.0:
        raise ValueError(f"CoM line is {z_apex:.3f} m above the foot; it must be above it")
    return math.sqrt(g / z_apex)


def hyperbolic_time_to(x0: float, xd0: float, c: float, w: float, x: float) -> float:
    """First tau >= 0 [s] with c + (x0-c) cosh(w tau) + (xd0/w) sinh(w tau) = x; inf if never."""
    a, b, d = x0 - c, xd0 / w, x - c
    # with u = exp(w tau): (a+b) u^2 - 2 d u + (a-b) = 0, u >= 1
    p, q = a + b, a - b
    roots: list[float] = []
    if abs(p) < 1e-15:
        if abs(d) > 1e-15:
            roots.append(q / (2.0 * d))
    else:
        disc = d * d - p * q
        if disc >= 0.0:
            sq = math.sqrt(disc)
            roots += [(d - sq) / p, (d + sq) / p]
    good = [u for u in roots if u >= 1.0 - 1e-12]
    return math.log(max(min(good), 1.0)) / w if good else math.inf


class PIPM(LocomotionMode):
    """PIPM about a pivot (the stance foot) at ``foot`` [m] with rate ``omega`` [rad/s]."""

    mode = Mode.PIPM

    def __init__(self, foot: float | None = None, omega: float | None = None) -> None:
        super().__init__()
        self._foot: float | None = None
        self._omega: float | None = None
        if foot is not None and omega is not None:
            self.set_parameters(foot, omega)

    def set_parameters(self, foot: float, omega: float) -> None:
        """Foot (pivot) position [m] and omega = sqrt(g / z_apex) [rad/s], omega > 0."""
        if not (math.isfinite(foot) and math.isfinite(omega)):
            raise ValueError("PIPM: foot and omega must be finite")
        if omega <= 0.0:
            raise ValueError(f"PIPM: omega must be > 0 rad/s, got {omega}")
        self._foot, self._omega = float(foot), float(omega)

    @property
    def foot(self) -> float:
        return self._require("foot", self._foot)

    @property
    def omega(self) -> float:
        return self._require("omega", self._omega)

    def accel(self, state: PhaseState, t: float) -> float:
        return self.omega**2 * (state.x - self.foot)

    def energy(self, state: PhaseState) -> float:
        """Orbital energy E = xd^2/2 - w^2 (x - x_f)^2 / 2 [m^2/s^2]."""
        return 0.5 * state.xd**2 - 0.5 * self.omega**2 * (state.x - self.foot) ** 2

    def phase_velocity_sq(self, x: float) -> float:
        return 2.0 * self.energy(self.initial_state) + self.omega**2 * (x - self.foot) ** 2

    def phase_curve(self) -> Callable[[float], float]:
        e2, w2, f = 2.0 * self.energy(self.initial_state), self.omega**2, self.foot
        return lambda x: e2 + w2 * (x - f) * (x - f)

    def time_to(self, x: float) -> float:
        s = self.initial_state
        return hyperbolic_time_to(s.x, s.xd, self.foot, self.omega, x)

    @property
    def apex(self) -> PhaseState | None:
        e = self.energy(self.initial_state)
        return PhaseState(self.foot, math.copysign(math.sqrt(2 * e), self.initial_state.xd)) \
            if e > 0.0 else None

    def pieces(self, t0: float, duration: float) -> list[Piece]:
        s = self.initial_state
        return [Piece(t0, t0 + duration, HYP, self.foot, s.x - self.foot, s.xd / self.omega,
                      self.omega)]

    def _describe(self) -> str:
        if self._foot is None:
            return ""
        return f"foot={self._foot:.4f}, omega={self._omega:.4f}, "
