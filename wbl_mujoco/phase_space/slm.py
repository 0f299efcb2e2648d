"""Mode (c): the stop-launch model, SLM (paper Section V), in double support.

Constant CoM accelerations (paper: u = (a_x, a_y, a_z)) in three stages, x in [m], t in [s]:

1. stop: constant deceleration from the entry state (x0, xd0) to rest at x_r,
   a_d = -xd0^2 / (2 (x_r - x0)); phase curve xd^2 = 2 |a_d| (x_r - x), duration 2 (x_r - x0)/xd0;
2. hold: at rest at x_r for ``hold_s`` (the human is on the next tread; the free foot closes);
3. launch: constant acceleration a_l = v_e^2 / (2 (x_e - x_r)) from rest to the next keyframe
   state (x_e, v_e); phase curve xd^2 = 2 a_l (x - x_r).

Both branches are parabolas in the phase plane. There is no conserved energy; the apex is the
rest state (x_r, 0), which is the ``stop`` keyframe's apex velocity.
"""

from __future__ import annotations

import math

from wbl_mujoco.phase_space.mode import POLY, LocomotionMode, PhaseState, Piece
from wbl_mujoco.spec.vocabulary import Mode


class SLM(LocomotionMode):
    """Stop at ``rest`` [m] with deceleration ``decel`` [m/s^2], hold, launch to (x_e, v_e)."""

    mode = Mode.SLM

    def __init__(self) -> None:
        super().__init__()
        self._rest: float | None = None
        self._decel: float | None = None
        self._hold: float | None = None
        self._exit: PhaseState | None = None

    def set_parameters(self, rest: float, decel: float, hold_s: float,
                       exit_state: PhaseState) -> None:
        """rest position [m], stop deceleration magnitude [m/s^2] (> 0), hold [s] (>= 0),
        and the launch target exit_state = (x_e [m] > rest, v_e [m/s] >= 0)."""
        if not decel > 0.0:
            raise ValueError(f"SLM: deceleration must be > 0 m/s^2, got {decel}")
        if not hold_s >= 0.0:
            raise ValueError(f"SLM: hold must be >= 0 s, got {hold_s}")
        x_e, v_e = float(exit_state[0]), float(exit_state[1])
        if v_e < 0.0 or (v_e > 0.0 and not x_e > rest):
            raise ValueError(f"SLM: launch target ({x_e}, {v_e}) must lie ahead of the rest "
                             f"position {rest} with a velocity >= 0")
        self._rest, self._decel, self._hold = float(rest), float(decel), float(hold_s)
        self._exit = PhaseState(x_e, v_e)

    @property
    def rest(self) -> float:
        return self._require("rest position", self._rest)

    @property
    def decel(self) -> float:
        return self._require("deceleration", self._decel)

    @property
    def hold_s(self) -> float:
        return self._require("hold", self._hold)

    @property
    def exit_state(self) -> PhaseState:
        if self._exit is None:
            return PhaseState(self._require("launch target", None), 0.0)
        return self._exit

    @property
    def launch_accel(self) -> float:
        """a_l [m/s^2] of the launch stage."""
        x_e, v_e = self.exit_state
        return 0.0 if v_e == 0.0 else v_e * v_e / (2.0 * (x_e - self.rest))

    def durations(self) -> tuple[float, float, float]:
        """(stop, hold, launch) durations [s]."""
        x0, v0 = self.initial_state
        t_stop = 0.0 if v0 == 0.0 else 2.0 * (self.rest - x0) / v0
        x_e, v_e = self.exit_state
        t_launch = 0.0 if v_e == 0.0 else 2.0 * (x_e - self.rest) / v_e
        return t_stop, self.hold_s, t_launch

    @property
    def total_s(self) -> float:
        return sum(self.durations())

    def set_initial_state(self, x0: float, xd0: float) -> None:
        """Entry state; it must lie on the stop branch xd^2 = 2 decel (rest - x)."""
        super().set_initial_state(x0, xd0)
        if xd0 < 0.0 or x0 > self.rest + 1e-9:
            raise ValueError(f"SLM: entry ({x0}, {xd0}) must be behind the rest position "
                             f"{self.rest} moving forward")

    def accel(self, state: PhaseState, t: float) -> float:
        t_stop, t_hold, _ = self.durations()
        if t < t_stop:
            return -self.initial_state.xd**2 / (2.0 * (self.rest - self.initial_state.x))
        return 0.0 if t < t_stop + t_hold else self.launch_accel

    def phase_velocity_sq(self, x: float) -> float:
        """Stop branch xd^2 = 2 decel (rest - x) (the curve an incoming step meets)."""
        return 2.0 * self.decel * (self.rest - x) if x <= self.rest else math.nan

    def launch_velocity_sq(self, x: float) -> float:
        """Launch branch xd^2 = 2 a_l (x - rest)."""
        return 2.0 * self.launch_accel * (x - self.rest) if x >= self.rest else math.nan

    def time_to(self, x: float) -> float:
        x0, v0 = self.initial_state
        t_stop, t_hold, t_launch = self.durations()
        if x <= self.rest:
            if x < x0:
                return math.inf
            if v0 == 0.0:
                return 0.0
            a = v0 * v0 / (2.0 * (self.rest - x0))
            return (v0 - math.sqrt(max(v0 * v0 - 2.0 * a * (x - x0), 0.0))) / a
        if x > self.exit_state.x or self.launch_accel == 0.0:
            return math.inf
        return t_stop + t_hold + math.sqrt(2.0 * (x - self.rest) / self.launch_accel)

    @property
    def apex(self) -> PhaseState:
        return PhaseState(self.rest, 0.0)

    def pieces(self, t0: float, duration: float) -> list[Piece]:
        x0, v0 = self.initial_state
        t_stop, t_hold, t_launch = self.durations()
        out = []
        if t_stop > 0.0:
            a = -v0 / t_stop
            out.append(Piece(t0, t0 + t_stop, POLY, x0, v0, 0.5 * a, 0.0))
        t = t0 + t_stop
        if t_hold > 0.0 or t_launch == 0.0:
            out.append(Piece(t, t + t_hold, POLY, self.rest, 0.0, 0.0, 0.0))
        t += t_hold
        if t_launch > 0.0:
            out.append(Piece(t, t + t_launch, POLY, self.rest, 0.0, 0.5 * self.launch_accel, 0.0))
        return out

    def _describe(self) -> str:
        if self._rest is None:
            return ""
        return f"rest={self._rest:.4f}, decel={self._decel:.3f}, hold={self._hold:.3f}, "
