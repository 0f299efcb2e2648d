r"""Plan clocks: the plan time τ at which the driver samples the phase-space plan; and the
final stop's CoM reshaping (:class:`StopPosture`).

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
        descent: v_d [m/s]. max_wait: [s].
    """

    def __init__(self, descent: float = 0.15, max_wait: float = 0.1) -> None:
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


def _quintic(t: float, t0: float, duration: float) -> tuple[float, float, float]:
    """Minimum-jerk blend s(t) from 0 at t0 to 1 at t0 + duration, with ṡ [1/s], s̈ [1/s²]."""
    if duration <= 0.0 or t >= t0 + duration:
        return 1.0, 0.0, 0.0
    if t <= t0:
        return 0.0, 0.0, 0.0
    u = (t - t0) / duration
    s = u**3 * (10.0 - 15.0 * u + 6.0 * u * u)
    ds = 30.0 * u * u * (1.0 - u) ** 2 / duration
    dds = 60.0 * u * (1.0 - u) * (1.0 - 2.0 * u) / duration**2
    return s, ds, dds


class StopPosture:
    r"""Reshapes the CoM reference of the plan's final stop (samples with k = len(steps)).

    The walking plans keep the CoM at the low walking height ``z_walk`` above the stance sole
    (:data:`~wbl_mujoco.control.driver.WALK_COM_HEIGHT`, for the leg's reach in long steps)
    and end with the CoM at rest over the front foot. Held there with the feet together the
    knees are bent to about 1.4 rad, the pelvis pitch is nearly unobservable to the CoM and
    torso tasks and the robot tips over backwards. Once the trailing foot lifts for the
    closing swing (plan time :math:`t_0`, the first sample of the stop with a foot off), the
    height rises by minimum-jerk blend to ``height`` above the stance sole until the closing
    touchdown :math:`t_1` (reach is no longer the limit: the legs are under the CoM); from
    :math:`t_1` the horizontal CoM moves, over ``centre_s`` [s], to the centre of the two soles
    (the centre of the support polygon):

    .. math::

        c_z(t) = c_z^{plan}(t) + (h - z_{walk})\,s_{01}(t),\qquad
        c_{xy}(t) = c_{xy}^{plan}(t) + (m_{xy} - c_{xy}^{plan}(t_{end}))\,s_{1}(t)

    with the blends' derivatives added to the velocity and acceleration references. A plan
    whose stop has no closing swing is left unchanged.

    Args:
        plan: the walking plan.
        height: CoM height above the stance sole when the feet are together [m].
        centre_s: duration of the horizontal shift to the soles' centre [s].
        scan_dt: plan-time resolution of the search for t0, t1 [s].
    """

    def __init__(self, plan: Plan, height: float, centre_s: float = 0.3,
                 scan_dt: float = 0.002) -> None:
        self.plan = plan
        self.height = height
        self.centre_s = centre_s
        self.n_steps = len(plan.steps)
        t_stop = float(plan.step_intervals[-1, 1]) if self.n_steps else 0.0
        ts = np.arange(t_stop, plan.t_end, scan_dt)
        off = [float(t) for t in ts if not all(plan.sample(float(t)).contacts[:2])]
        self.active = bool(off)
        self.t0 = off[0] if off else plan.t_end
        self.t1 = off[-1] + scan_dt if off else plan.t_end
        if self.active:
            start = plan.sample(self.t0)
            stance = 0 if start.contacts[0] else 1
            self.dz = height - float(start.com_pos[2] - start.foot_pos[stance][2])
            end = plan.sample(plan.t_end)
            self.dxy = np.mean(np.asarray(end.foot_pos)[:, :2], axis=0) - end.com_pos[:2]
        else:
            self.dz = 0.0
            self.dxy = np.zeros(2)

    def shape(self, ref: Any) -> Any:
        """``ref`` (a plan sample) with the stop's CoM reference reshaped (see the class)."""
        if not self.active or ref.k < self.n_steps or ref.t <= self.t0:
            return ref
        pos = np.array(ref.com_pos, dtype=float)
        vel = np.array(ref.com_vel, dtype=float)
        acc = np.array(ref.com_acc, dtype=float)
        s, ds, dds = _quintic(ref.t, self.t0, self.t1 - self.t0)
        pos[2] += self.dz * s
        vel[2] += self.dz * ds
        acc[2] += self.dz * dds
        s, ds, dds = _quintic(ref.t, self.t1, self.centre_s)
        pos[:2] += self.dxy * s
        vel[:2] += self.dxy * ds
        acc[:2] += self.dxy * dds
        return ref._replace(com_pos=pos, com_vel=vel, com_acc=acc)
