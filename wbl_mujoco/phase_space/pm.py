"""Mode (b): the pendulum model, PM, hanging from the ceiling handle (paper Section V).

One hand on the handle at x_h [m]; the CoM moves on the line z = a x + b below it. The stable
(linearised) pendulum

.. math:: \\ddot x = -\\omega^2 (x - x_h), \\qquad
          \\omega = \\sqrt{g / z_{apex}}, \\quad z_{apex} = z_h - a x_h - b,

with z_apex [m] the handle height above the CoM line. Closed form (tau = t - t0):
x = x_h + (x0 - x_h) cos(w tau) + (xd0 / w) sin(w tau). The energy
E = xd^2/2 + w^2 (x - x_h)^2 / 2 [m^2/s^2] is conserved, the phase curve is the ellipse
xd^2 = 2E - w^2 (x - x_h)^2, and the apex is the lowest point under the handle (x = x_h) with
the largest speed sqrt(2E): the swing keyframe's apex velocity (1.7 m/s, paper Fig. 7).
"""

from __future__ import annotations

import math
from collections.abc import Callable

from wbl_mujoco.phase_space.mode import TRIG, LocomotionMode, PhaseState, Piece
from wbl_mujoco.spec.vocabulary import Mode


class PM(LocomotionMode):
    """Pendulum about the handle at ``handle`` [m] with rate ``omega`` [rad/s]."""

    mode = Mode.PM

    def __init__(self, handle: float | None = None, omega: float | None = None) -> None:
        super().__init__()
        self._handle: float | None = None
        self._omega: float | None = None
        if handle is not None and omega is not None:
            self.set_parameters(handle, omega)

    def set_parameters(self, handle: float, omega: float) -> None:
        """Handle position [m] and omega = sqrt(g / z_apex) [rad/s], omega > 0."""
        if not (math.isfinite(handle) and math.isfinite(omega)) or omega <= 0.0:
            raise ValueError(f"PM: need a finite handle and omega > 0, got {handle}, {omega}")
        self._handle, self._omega = float(handle), float(omega)

    def set_apex(self, apex_velocity: float) -> None:
        """Start the swing at its apex: x0 = x_h, xd0 = ``apex_velocity`` [m/s]."""
        self.set_initial_state(self.handle, apex_velocity)

    @property
    def handle(self) -> float:
        return self._require("handle", self._handle)

    @property
    def omega(self) -> float:
        return self._require("omega", self._omega)

    def accel(self, state: PhaseState, t: float) -> float:
        return -self.omega**2 * (state.x - self.handle)

    def energy(self, state: PhaseState) -> float:
        """E = xd^2/2 + w^2 (x - x_h)^2 / 2 [m^2/s^2]."""
        return 0.5 * state.xd**2 + 0.5 * self.omega**2 * (state.x - self.handle) ** 2

    def amplitude(self) -> float:
        """Largest |x - x_h| [m] of the swing, sqrt(2E) / w."""
        return math.sqrt(2.0 * self.energy(self.initial_state)) / self.omega

    def phase_velocity_sq(self, x: float) -> float:
        v2 = 2.0 * self.energy(self.initial_state) - self.omega**2 * (x - self.handle) ** 2
        return v2 if v2 >= 0.0 else math.nan

    def phase_curve(self) -> Callable[[float], float]:
        e2, w2, h = 2.0 * self.energy(self.initial_state), self.omega**2, self.handle

        def f(x: float) -> float:
            v2 = e2 - w2 * (x - h) * (x - h)
            return v2 if v2 >= 0.0 else math.nan

        return f

    def time_to(self, x: float) -> float:
        s, w = self.initial_state, self.omega
        a, b = s.x - self.handle, s.xd / w
        r = math.hypot(a, b)
        d = x - self.handle
        if r == 0.0 or abs(d) > r * (1 + 1e-12):
            return 0.0 if abs(d - a) < 1e-12 else math.inf
        phi = math.atan2(b, a)
        base = math.acos(max(-1.0, min(1.0, d / r)))
        best = math.inf
        for theta in (base, -base):
            tau = ((theta + phi) % (2 * math.pi)) / w
            if abs(theta + phi) < 1e-12 or abs(tau - 2 * math.pi / w) < 1e-12:
                tau = 0.0
            best = min(best, tau)
        return best

    @property
    def apex(self) -> PhaseState:
        v = math.sqrt(2.0 * self.energy(self.initial_state))
        return PhaseState(self.handle, math.copysign(v, self.initial_state.xd or 1.0))

    def pieces(self, t0: float, duration: float) -> list[Piece]:
        s = self.initial_state
        return [Piece(t0, t0 + duration, TRIG, self.handle, s.x - self.handle,
                      s.xd / self.omega, self.omega)]

    def _describe(self) -> str:
        if self._handle is None:
            return ""
        return f"handle={self._handle:.4f}, omega={self._omega:.4f}, "
