r"""The stops' CoM reshaping (:class:`StopPosture`): the final stop and the stops inside the
walk (:class:`MidStop`), applied by the scenario driver to every plan sample.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from wbl_mujoco.phase_space.plan import Plan
from wbl_mujoco.spec.vocabulary import Mode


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


@dataclass(frozen=True)
class MidStop:
    """The reshaping windows of one stop inside the walk (an SLM step k < K), plan time [s].

    Attributes:
        k: the stop's step.
        t_rest: the CoM comes to rest (end of the stop branch).
        t0, t1: the closing swing (free foot off at t0, down at t1).
        t_launch, t_out: the relaunch (launch stage of the SLM), ending at step k + 1.
        dz: CoM height added at the stop height [m].
        dx: forward creep of the CoM from the rest position [m].
    """

    k: int
    t_rest: float
    t0: float
    t1: float
    t_launch: float
    t_out: float
    dz: float
    dx: float


class StopPosture:
    r"""Reshapes the CoM reference of the plan's stops: the final stop (samples with
    k = len(steps)) and every stop inside the walk (SLM steps, :class:`MidStop`).

    The walking plans keep the CoM at the low walking height ``z_walk`` above the stance sole
    (:data:`~wbl_mujoco.control.driver.WALK_COM_HEIGHT`, for the leg's reach in long steps)
    and end with the CoM at rest over the front foot. Held there with the feet together the
    knees are bent to about 1.4 rad, the pelvis pitch is nearly unobservable to the CoM and
    torso tasks and the robot tips over backwards. Once the trailing foot lifts for the
    closing swing (plan time :math:`t_0`, the first sample of the stop with a foot off), the
    height rises by minimum-jerk blend to ``height`` above the stance sole until the closing
    touchdown :math:`t_1` (reach is no longer the limit: the legs are under the CoM); from
    :math:`t_1` the horizontal CoM of the final stop moves, over ``centre_s`` [s], to the
    centre of the two soles (the centre of the support polygon):

    .. math::

        c_z(t) = c_z^{plan}(t) + (h - z_{walk})\,s_{01}(t),\qquad
        c_{xy}(t) = c_{xy}^{plan}(t) + (m_{xy} - c_{xy}^{plan}(t_{end}))\,s_{1}(t)

    with the blends' derivatives added to the velocity and acceleration references. A plan
    whose stop has no closing swing is left unchanged.

    A stop inside the walk (SLM step k) rises the same way in its closing swing, but within
    its first ``rise_fraction`` (the CoM is still when the free foot comes down: rising until
    the touchdown, the foot landed with a bounce and hovered out of contact for 50-100 ms,
    longer than the relation monitor allows), and before its relaunch (plan time
    :math:`t_L`, the SLM's launch stage) comes back down to the walking height over
    ``lower_s``. Its x reference creeps forward, from the rest position :math:`x_r`
    (``slm_rest_offset`` behind the stance foot: the rear foot is a walking step behind, at
    the leg's reach) to ``creep_ahead`` (a) in front of the stance foot :math:`x_s`, over
    ``creep_s`` from the rest instant :math:`t_r` (while the free foot closes), and the
    offset fades out again during the launch :math:`[t_L, t_{out}]`:

    .. math::

        c_x(t) = c_x^{plan}(t) + (x_s + a - x_r)\,(s_{r}(t) - s_{L}(t))

    Three reasons: over the stance foot centre the closing swing's single support has its
    CoP margin on both sides; the launch then covers a shorter distance with a CoP that stays
    inside the feet (from the rest position the constant-acceleration launch needs its CoP at
    the rear heel); and the CoM passes the stance foot creeping (0.03 m/s planned), which is the
    stop keyframe's apex velocity (cell [0, 0.1] m/s), where the plan's own launch would pass
    it at 0.3 m/s. The relaunch ends on the plan's own state at the start of step k + 1.

    Args:
        plan: the walking plan.
        height: CoM height above the stance sole when the feet are together [m].
        centre_s: duration of the final stop's horizontal shift to the soles' centre [s]
            (0.6: with 0.3 the torso tilted 22-23 deg after the closing touchdown on flat_walk
            and stairs_moderate, 10-11 deg with 0.6).
        scan_dt: plan-time resolution of the search for t0, t1 [s].
        lower_s: duration of a mid-walk stop's descent to the walking height [s].
        creep_s: duration of a mid-walk stop's creep [s] (at most the time at rest; keep it
            within the shortest hold, ``2 settle_s + close_s + human_margin_s`` = 1.9 s, so
            that a replan that ends the wait early does not reshape a creep under way).
        creep_ahead: where the creep ends, ahead of the stance foot [m].
        rise_fraction: part of a mid-walk stop's closing swing over which the CoM rises.
    """

    def __init__(self, plan: Plan, height: float, centre_s: float = 0.6,
                 scan_dt: float = 0.002, lower_s: float = 0.4, creep_s: float = 1.8,
                 creep_ahead: float = 0.005, rise_fraction: float = 0.7) -> None:
        self.plan = plan
        self.height = height
        self.centre_s = centre_s
        self.lower_s = lower_s
        self.creep_s = creep_s
        self.rise_fraction = rise_fraction
        self.n_steps = len(plan.steps)
        self.scan_dt = scan_dt
        t_stop = float(plan.step_intervals[-1, 1]) if self.n_steps else 0.0
        off = self._feet_off(t_stop, plan.t_end)
        self.active = bool(off)
        self.t0 = off[0] if off else plan.t_end
        self.t1 = off[-1] + scan_dt if off else plan.t_end
        if self.active:
            self.dz = self._rise(self.t0)
            end = plan.sample(plan.t_end)
            self.dxy = np.mean(np.asarray(end.foot_pos)[:, :2], axis=0) - end.com_pos[:2]
        else:
            self.dz = 0.0
            self.dxy = np.zeros(2)
        self.stops = tuple(s for k in range(self.n_steps)
                           if (s := self._mid_stop(k, creep_ahead)) is not None)
        self._by_k = {s.k: s for s in self.stops}

    def _feet_off(self, t_a: float, t_b: float) -> list[float]:
        ts = np.arange(t_a, t_b, self.scan_dt)
        return [float(t) for t in ts if not all(self.plan.sample(float(t)).contacts[:2])]

    def _rise(self, t0: float) -> float:
        start = self.plan.sample(t0)
        stance = 0 if start.contacts[0] else 1
        return self.height - float(start.com_pos[2] - start.foot_pos[stance][2])

    def _mid_stop(self, k: int, creep_ahead: float) -> MidStop | None:
        step = self.plan.steps[k]
        if step.command.p is not Mode.SLM:
            return None
        segs = {s.label: s for s in self.plan.segments if s.k == k}
        if "hold" not in segs or "launch" not in segs:
            return None
        t_rest, t_launch = segs["hold"].t0, segs["launch"].t0
        # the closing swing: a foot contact ending inside the hold, the next one of that foot
        feet = [c for c in self.plan.contact_schedule if c.limb.endswith("foot")]
        lift = [c for c in feet if t_rest <= c.t1 < t_launch]
        if not lift:
            return None
        t0 = lift[0].t1
        land = [c.t0 for c in feet if c.limb == lift[0].limb and t0 < c.t0 <= t_launch]
        if not land:
            return None
        x_rest = float(self.plan.sample(t_rest).com_pos[0])
        dx = max(float(step.foothold[0]) + creep_ahead - x_rest, 0.0)
        return MidStop(k, t_rest, t0, min(land), t_launch, float(segs["launch"].t1),
                       self._rise(t0 + 1e-6), dx)

    def firm(self, tau: float, k: int) -> bool:
        """True while a stop wants the firm pelvis task: from the closing swing of the final
        stop on, and in a stop inside the walk from its closing swing until its relaunch."""
        if k >= self.n_steps:
            return self.active and tau >= self.t0
        st = self._by_k.get(k)
        return st is not None and st.t0 <= tau < st.t_launch

    def pressed(self, tau: float, k: int) -> bool:
        """True while a stop wants both soles pressed down: over the whole of a stop inside
        the walk (SLM step k: its braking, hold and relaunch, where the feet that are down
        carry the CoM very unequally), and where :meth:`firm` is."""
        return k in self._by_k or self.firm(tau, k)

    def shape(self, ref: Any) -> Any:
        """``ref`` (a plan sample) with the stop's CoM reference reshaped (see the class)."""
        if ref.k < self.n_steps:
            st = self._by_k.get(ref.k)
            if st is None or ref.t <= st.t_rest:
                return ref
            return self._shape_mid(ref, st)
        if not self.active or ref.t <= self.t0:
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

    def _shape_mid(self, ref: Any, st: MidStop) -> Any:
        t = ref.t
        pos = np.array(ref.com_pos, dtype=float)
        vel = np.array(ref.com_vel, dtype=float)
        acc = np.array(ref.com_acc, dtype=float)
        lower = min(self.lower_s, st.t_launch - st.t1)
        up = _quintic(t, st.t0, self.rise_fraction * (st.t1 - st.t0))
        down = _quintic(t, st.t_launch - lower, lower)
        pos[2] += st.dz * (up[0] - down[0])
        vel[2] += st.dz * (up[1] - down[1])
        acc[2] += st.dz * (up[2] - down[2])
        creep = _quintic(t, st.t_rest, min(self.creep_s, st.t_launch - st.t_rest))
        fade = _quintic(t, st.t_launch, st.t_out - st.t_launch)
        pos[0] += st.dx * (creep[0] - fade[0])
        vel[0] += st.dx * (creep[1] - fade[1])
        acc[0] += st.dx * (creep[2] - fade[2])
        return ref._replace(com_pos=pos, com_vel=vel, com_acc=acc)
