r"""A single step on flat ground as a reference plan (a test trajectory, not the planner).

Phases (times from the start, [s]): ``shift`` the CoM in double support over the stance
foot; ``swing`` the other foot (stance-only support) forward by ``length`` with apex
``height``; ``settle`` back in double support with the CoM moved to the middle of the feet.
Every segment is a quintic (minimum-jerk) blend s(τ) = 10τ³ − 15τ⁴ + 6τ⁵, so positions,
velocities and accelerations are continuous; the swing height is a sin²-bump
z = h sin²(πτ) ending exactly on the floor.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from wbl_mujoco.control.references import (
    CoMReference,
    FrameReference,
    Phase,
    SupportSet,
    TaskReferences,
)


def min_jerk(tau: float) -> tuple[float, float, float]:
    """s, ds/dτ, d²s/dτ² of the quintic blend at τ clipped to [0, 1]."""
    x = min(max(tau, 0.0), 1.0)
    s = x**3 * (10.0 - 15.0 * x + 6.0 * x * x)
    ds = 30.0 * x * x * (1.0 - x) ** 2
    dds = 60.0 * x * (1.0 - x) * (1.0 - 2.0 * x)
    return s, ds, dds


@dataclass(frozen=True, eq=False)
class SingleStep:
    """Step the ``swing`` foot (0 left, 1 right) forward by ``length`` [m].

    Args:
        feet: initial sole positions (2, 3) [m] (left, right).
        swing: index of the swing foot.
        length: forward (x) step length [m].
        height: swing apex height [m].
        stance_offset: CoM target over the stance sole, lateral distance kept inside [m].
        com_drop: how far the CoM is lowered during the shift [m] (longer steps need the
            reach: with the CoM at its standing height a leg reaches about 0.3 m).
        shift, swing_time, settle: phase durations [s].
    """

    feet: np.ndarray
    swing: int = 1
    length: float = 0.15
    height: float = 0.05
    stance_offset: float = 0.015
    com_drop: float = 0.0
    shift: float = 1.5
    swing_time: float = 0.8
    settle: float = 1.5
    start: float = 0.5

    def landing(self) -> np.ndarray:
        """Final sole position of the swing foot [m]."""
        return self.feet[self.swing] + np.array([self.length, 0.0, 0.0])

    def __call__(self, t: float, com0: np.ndarray) -> Phase:
        stance = 1 - self.swing
        over = self.feet[stance].copy()
        over[1] -= np.sign(over[1] - self.feet[self.swing][1]) * self.stance_offset
        shift_to = np.array([over[0], over[1], com0[2] - self.com_drop])
        t1 = self.start + self.shift
        t2 = t1 + self.swing_time
        end_feet = self.feet.copy()
        end_feet[self.swing] = self.landing()
        mid = end_feet.mean(axis=0)
        final = np.array([mid[0], mid[1], com0[2] - self.com_drop])
        if t < t1:
            com = self._blend(com0, shift_to, (t - self.start) / self.shift, self.shift)
            return Phase(TaskReferences(com=com), SupportSet())
        if t < t2:
            tau = (t - t1) / self.swing_time
            s, ds, dds = min_jerk(tau)
            t_sw = self.swing_time
            p0 = self.feet[self.swing]
            pos = p0 + s * (self.landing() - p0)
            vel = np.zeros(6)
            acc = np.zeros(6)
            vel[0:3] = ds / t_sw * (self.landing() - p0)
            acc[0:3] = dds / t_sw**2 * (self.landing() - p0)
            w = np.pi / t_sw
            pos[2] += self.height * np.sin(np.pi * tau) ** 2
            vel[2] += self.height * w * np.sin(2 * np.pi * tau)
            acc[2] += 2.0 * self.height * w * w * np.cos(2 * np.pi * tau)
            feet: list[FrameReference | None] = [None, None]
            feet[self.swing] = FrameReference(pos, np.eye(3), vel, acc)
            support = SupportSet(left_foot=stance == 0, right_foot=stance == 1)
            refs = TaskReferences(com=CoMReference(shift_to), feet=(feet[0], feet[1]))
            return Phase(refs, support)
        com = self._blend(shift_to, final, (t - t2) / self.settle, self.settle)
        return Phase(TaskReferences(com=com), SupportSet())

    @staticmethod
    def _blend(a: np.ndarray, b: np.ndarray, tau: float, duration: float) -> CoMReference:
        s, ds, dds = min_jerk(tau)
        return CoMReference(a + s * (b - a), ds / duration * (b - a), dds / duration**2 * (b - a))
