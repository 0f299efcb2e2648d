r"""Lateral foot placement: the swing foot lands where the CoM's lateral error needs it.

The phase-space plan fixes the footholds; the QP can only move the CoP inside the stance
sole. A lateral CoM error that the sole cannot brake (a hand push on a side rail, a late
touchdown) grows step after step. This is the capture-point rule applied to the next foothold,
sideways only (the step length, x, is the keyframe's and stays the plan's): with the lateral
CoM error and its rate against the plan, e_y = y - y_ref [m], ė_y = ẏ - ẏ_ref [m/s], and the
PIPM rate ω = √(g / z_0) [1/s], the swing foot aims

.. math:: \Delta y = \mathrm{clip}\big(k\,\mathrm{dz}_d(e_y + \dot e_y / \omega),\
          \pm\Delta_{max}\big)

beside its planned foothold, so that the stance sole that follows lies under the drifting CoM
(dz_d: a dead zone of ``deadband`` d [m]: errors the stance sole's CoP can brake keep the
plan's foothold).

- The error is low-passed over ``filter_s`` and Δy moves at most ``max_rate`` [m/s] toward
  its value (the QP's tick-to-tick velocity noise would otherwise step the foot reference).
- Δy follows the error while the swing is young (its share u < ``freeze``), then it is held.
- The foot blends from where it lifted off (its measured offset from the plan) to Δy with the
  swing's own horizontal blend s(u) (:meth:`Swing.horizontal_blend`), so it leaves and lands
  as the plan's swing does. A landed foot keeps its offset until its next swing, which starts
  from it; a swing replanned while under way goes on from its offset then.
- The swing foot never aims closer than ``min_width`` [m] sideways to the stance foot.
- Steps whose mode is not PIPM or MMCM (the stops' closing swings) aim at the plan (Δy = 0).
"""

from __future__ import annotations

import math

import numpy as np

from wbl_mujoco.phase_space.geometry import GRAVITY
from wbl_mujoco.phase_space.plan import Plan, Reference
from wbl_mujoco.phase_space.swing import Swing
from wbl_mujoco.spec.vocabulary import Mode

_PLACED_MODES = (Mode.PIPM, Mode.MMCM)


class LateralPlacement:
    """Per-foot lateral offsets of the plan's foot references (module docstring).

    Args:
        com_height: z_0 of ω [m].
        gain: k.
        limit: Δ_max [m].
        freeze: u after which Δy is held.
        min_width: least lateral distance [m] of the swing foot's aim from the stance foot.
        filter_s: time constant [s] of the error's low pass (0: none).
        max_rate: fastest change of Δy [m/s].
        deadband: d [m] of the dead zone.
    """

    def __init__(self, com_height: float, gain: float = 1.0, limit: float = 0.05,
                 freeze: float = 0.7, min_width: float = 0.14, filter_s: float = 0.05,
                 max_rate: float = 0.2, deadband: float = 0.02) -> None:
        if (not com_height > 0.0 or gain < 0.0 or limit < 0.0 or not 0.0 < freeze <= 1.0
                or min_width < 0.0 or filter_s < 0.0 or not max_rate > 0.0 or deadband < 0.0):
            raise ValueError("LateralPlacement: need com_height > 0, gain, limit, min_width, "
                             "filter_s and deadband >= 0, freeze in (0, 1] and max_rate > 0")
        self.omega = math.sqrt(GRAVITY / com_height)
        self.gain, self.limit, self.freeze, self.min_width = gain, limit, freeze, min_width
        self.filter_s, self.max_rate, self.deadband = filter_s, max_rate, deadband
        self.reset()

    def reset(self) -> None:
        """Forget every offset (the feet stand where the plan has them)."""
        self._offset = [0.0, 0.0]  # offset now [m] (a landed foot: the one it landed with)
        self._start = [0.0, 0.0]  # offset at the start of the current swing
        self._s0 = [0.0, 0.0]  # horizontal blend when that swing was first seen
        self._aim = [0.0, 0.0]  # the current swing's Δy
        self._swing: list[tuple[float, float] | None] = [None, None]  # (t0, t1) seen
        self._error: float | None = None  # the filtered e_y + ė_y / ω [m]
        self._tau: float | None = None  # plan time of the last update [s]

    @property
    def offsets(self) -> tuple[float, float]:
        """The feet's lateral offsets from the plan now [m]."""
        return self._offset[0], self._offset[1]

    def update(self, plan: Plan, tau: float, ref: Reference, com: np.ndarray,
               com_vel: np.ndarray, feet_y: tuple[float, float]) -> None:
        """One tick: plan time τ [s], the plan's sample ``ref`` at τ, the measured CoM [m] and
        its velocity [m/s] (world), the measured sole centres' y [m]."""
        dt = 0.0 if self._tau is None else max(tau - self._tau, 0.0)
        self._tau = tau
        e = float(com[1] - ref.com_pos[1]) + float(com_vel[1] - ref.com_vel[1]) / self.omega
        if self._error is None or self.filter_s == 0.0:
            self._error = e
        else:  # first-order low pass: the velocity error carries the QP's tick-to-tick noise
            self._error += min(dt / self.filter_s, 1.0) * (e - self._error)
        for i in range(2):
            swing = plan.foot_swing(i, tau)
            if swing is None:
                self._swing[i] = None  # landed (or standing): keep its offset
                continue
            key = (swing.t0, swing.t1)
            s, _ = swing.horizontal_blend(tau)
            if self._swing[i] != key:
                self._swing[i] = key
                # a swing lifting off starts from where the foot stands; one replanned while
                # under way goes on from its current offset (no step in the reference)
                self._start[i] = (float(feet_y[i]) - float(ref.foot_pos[i][1]) if s == 0.0
                                  else self._offset[i])
                self._s0[i] = s
                self._aim[i] = self._start[i]
            u = (tau - swing.t0) / (swing.t1 - swing.t0)
            if u < self.freeze:  # toward the wanted aim at max_rate (no step in the reference)
                want = self._aim_for(i, swing, ref, feet_y)
                step = self.max_rate * dt
                self._aim[i] += min(max(want - self._aim[i], -step), step)
            w = (s - self._s0[i]) / (1.0 - self._s0[i]) if self._s0[i] < 1.0 else 1.0
            self._offset[i] = self._start[i] + (self._aim[i] - self._start[i]) * w

    def _aim_for(self, i: int, swing: Swing, ref: Reference,
                 feet_y: tuple[float, float]) -> float:
        if ref.mode not in _PLACED_MODES or self._error is None:
            return 0.0
        e = self._error
        e = math.copysign(max(abs(e) - self.deadband, 0.0), e)
        aim = min(max(self.gain * e, -self.limit), self.limit)
        # never closer than min_width beside the stance foot (the other one)
        stance_y = float(feet_y[1 - i])
        side = 1.0 if swing.p1[1] > stance_y else -1.0
        landing = swing.p1[1] + aim
        if side * (landing - stance_y) < self.min_width:
            aim = stance_y + side * self.min_width - swing.p1[1]
        return aim

    def apply(self, ref: Reference, plan: Plan) -> Reference:
        """``ref`` with each foot's y moved by its offset at ``ref.t`` (and the swing's blend
        rate added to its y velocity)."""
        pos = np.array(ref.foot_pos, dtype=float)
        vel = np.array(ref.foot_vel, dtype=float)
        for i in range(2):
            off = self._offset[i]
            swing = plan.foot_swing(i, float(ref.t))
            if swing is not None and self._swing[i] == (swing.t0, swing.t1):
                s, ds = swing.horizontal_blend(float(ref.t))
                span = 1.0 - self._s0[i]
                if span > 0.0:
                    w = (s - self._s0[i]) / span
                    off = self._start[i] + (self._aim[i] - self._start[i]) * w
                    vel[i, 1] += (self._aim[i] - self._start[i]) * ds / span
            pos[i, 1] += off
        return ref._replace(foot_pos=pos, foot_vel=vel)

    def __repr__(self) -> str:
        return (f"LateralPlacement(gain={self.gain}, limit={self.limit}, freeze={self.freeze}, "
                f"offsets=({self._offset[0]:+.3f}, {self._offset[1]:+.3f}))")
