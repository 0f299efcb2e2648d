r"""Plan clocks: the plan time τ at which the driver samples the phase-space plan; the
touchdown gate; and, re-exported from :mod:`.stop_posture`, the stops' CoM reshaping
(:class:`StopPosture`: the final stop and the stops inside the walk).

The phase-space planner is keyframe based: what matters is that the measured sagittal state
(x, ẋ) follows the planned phase-space curve and that the contact switches happen where the
plan puts them on that curve, not at a fixed wall-clock instant. A plan clock maps the
simulated time t to the plan time τ(t):

- :class:`RealTimeClock`: τ = t (open-loop timing).
- :class:`TimeShiftClock`: τ advances at a rate that keeps the plan's CoM x on the measured
  one. With the planned x(τ), ẋ(τ) at the current τ, the plan time at which the plan is where
  the robot is, to first order, is τ* = τ + (x_meas − x(τ)) / ẋ(τ). The clock rate is

      dτ/dt = clip(1 + k_τ (τ* − τ), r_min, r_max),

  so a CoM that lags the plan slows the plan (the swing and the next contact switch wait for
  it) and one that leads speeds it up. It acts only while the planned ẋ exceeds ``v_min``
  (while walking; standing phases run at rate 1). This is time shifting along the planned
  curve: every reference the controller gets is still a sample of the plan.

Measured on flat_walk (CoM 0.80 m, CoM weight 1000): with the real-time clock all 7 steps
walk; with the time-shift clock (k_τ = 8, rate in [0.5, 1.3]) the robot falls in step 3 -
slowing the plan while the CoM lags also slows the swing foot and lengthens single support,
which the lagging CoM cannot afford. The driver therefore runs real time by default.
"""

from __future__ import annotations

from typing import Any, Protocol

import numpy as np

from wbl_mujoco.control.stop_posture import MidStop, StopPosture
from wbl_mujoco.phase_space.plan import Plan


class PlanClock(Protocol):
    """The driver's plan clock: read :attr:`time`, then :meth:`advance` once per tick."""

    @property
    def time(self) -> float:
        """Current plan time τ [s]."""
        ...

    def advance(self, dt: float, com: np.ndarray, com_vel: np.ndarray, ref: Any) -> None:
        """Advance by one tick of ``dt`` [s] given the measured CoM (3,) [m], its velocity
        (3,) [m/s] and the plan sample ``ref`` used in that tick."""
        ...


class RealTimeClock:
    """τ = t: the plan runs open loop in time."""

    def __init__(self, plan: Plan) -> None:
        self._t = 0.0

    @property
    def time(self) -> float:
        return self._t

    def advance(self, dt: float, com: np.ndarray, com_vel: np.ndarray, ref: Any) -> None:
        self._t += dt

    def __repr__(self) -> str:
        return f"RealTimeClock(t={self._t:.3f})"


class TimeShiftClock:
    """Plan time advanced by the measured phase-space progress (see the module docstring).

    Args:
        plan: the plan (only its length is used: τ stops at ``plan.t_end``).
        gain: k_τ [1/s].
        rate_min, rate_max: bounds of dτ/dt.
        v_min: planned ẋ [m/s] below which the clock runs at rate 1.
        max_shift: bound of |τ* − τ| used in the law [s].
    """

    def __init__(self, plan: Plan, gain: float = 8.0, rate_min: float = 0.5,
                 rate_max: float = 1.3, v_min: float = 0.2, max_shift: float = 0.1) -> None:
        self.t_end = plan.t_end
        self.gain = gain
        self.rate_min = rate_min
        self.rate_max = rate_max
        self.v_min = v_min
        self.max_shift = max_shift
        self._tau = 0.0
        self.rate = 1.0

    @property
    def time(self) -> float:
        return self._tau

    def advance(self, dt: float, com: np.ndarray, com_vel: np.ndarray, ref: Any) -> None:
        v = float(ref.com_vel[0])
        rate = 1.0
        if v > self.v_min:
            shift = (float(com[0]) - float(ref.com_pos[0])) / v
            shift = min(max(shift, -self.max_shift), self.max_shift)
            rate = min(max(1.0 + self.gain * shift, self.rate_min), self.rate_max)
        self.rate = rate
        self._tau = min(self._tau + rate * dt, self.t_end)

    def __repr__(self) -> str:
        return f"TimeShiftClock(tau={self._tau:.3f}, rate={self.rate:.2f})"


class TouchdownGate:
    r"""Contact switches on measured touchdown, not on the clock.

    A foot that the plan puts in contact joins the QP's support set only once MuJoCo reports
    it touching the world: a QP that assumes a contact the foot has not made pushes on nothing
    and tips the robot. Until then the foot keeps a swing reference at its planned foothold
    p, lowered at ``descent`` [m/s]: z(t) = p_z − v_d (t − t_td), ż = −v_d, for at most
    ``max_wait`` [s] after the planned touchdown t_td (then the switch is made anyway).

    Args:
        descent: v_d [m/s] (0.5: the swing foot of a tracked swing hovers a few mm above its
            tread at the planned touchdown; at 0.15 m/s the contact came 40 ms late on
            stairs_moderate, the CoM kept its switch speed meanwhile and an arm touched the
            rail in step 3). max_wait: [s].
    """

    def __init__(self, descent: float = 0.5, max_wait: float = 0.1) -> None:
        self.descent = descent
        self.max_wait = max_wait
        self._wait = [0.0, 0.0]

    def gate(self, planned: tuple[bool, bool], active: tuple[bool, bool],
             touching: tuple[bool, bool], dt: float) -> tuple[tuple[bool, bool], list[float]]:
        """Per foot whether it is in the support set this tick, and for each held foot the
        time [s] it has waited past its planned touchdown (NaN for feet not held)."""
        out = []
        waits = []
        for i in range(2):
            hold = (planned[i] and not active[i] and not touching[i]
                    and self._wait[i] < self.max_wait)
            if hold:
                waits.append(self._wait[i])
                self._wait[i] += dt
            else:
                waits.append(float("nan"))
                if not planned[i] or active[i]:
                    self._wait[i] = 0.0
            out.append(planned[i] and not hold)
        return (out[0], out[1]), waits

    def __repr__(self) -> str:
        return f"TouchdownGate(descent={self.descent}, max_wait={self.max_wait})"


__all__ = ["MidStop", "PlanClock", "RealTimeClock", "StopPosture", "TimeShiftClock",
           "TouchdownGate"]
