"""Swing trajectories of the feet and reaches of the hands (world frame [m], time [s]).

Foot swing from p0 (lift-off) to p1 (touch-down) over [t0, t1], with s(u) = 10u^3 - 15u^4 + 6u^5
the minimum-jerk profile of u in [0, 1]: the sole rises over u in [0, 0.4] to z_peak (the
highest tread it crosses plus a clearance), stays there to u = 0.6 and descends to p1 over
[0.6, 1]; x and y move over u in [0.1, 0.9], so the foot leaves and lands vertically and clears
the tread edges.
"""

from __future__ import annotations

from typing import NamedTuple


def min_jerk(u: float) -> tuple[float, float]:
    """(s, ds/du) of the minimum-jerk profile, u clipped to [0, 1]."""
    if u <= 0.0:
        return 0.0, 0.0
    if u >= 1.0:
        return 1.0, 0.0
    u2 = u * u
    return u2 * u * (10.0 - 15.0 * u + 6.0 * u2), 30.0 * u2 * (1.0 - 2.0 * u + u2)


def _window(u: float, a: float, b: float) -> tuple[float, float]:
    s, ds = min_jerk((u - a) / (b - a))
    return s, ds / (b - a)


class Swing(NamedTuple):
    """A foot swing: lift-off at t0 from p0, touch-down at t1 on p1, apex height z_peak."""

    t0: float
    t1: float
    p0: tuple[float, float, float]
    p1: tuple[float, float, float]
    z_peak: float

    def eval(self, t: float) -> tuple[tuple[float, float, float], tuple[float, float, float]]:
        """(position [m], velocity [m/s]) at time t [s]."""
        T = self.t1 - self.t0
        u = (t - self.t0) / T
        sh, dsh = _window(u, 0.1, 0.9)
        x0, y0, z0 = self.p0
        x1, y1, z1 = self.p1
        if u < 0.5:
            sz, dsz = _window(u, 0.0, 0.4)
            z, dz = z0 + (self.z_peak - z0) * sz, (self.z_peak - z0) * dsz
        else:
            sz, dsz = _window(u, 0.6, 1.0)
            z, dz = self.z_peak + (z1 - self.z_peak) * sz, (z1 - self.z_peak) * dsz
        return ((x0 + (x1 - x0) * sh, y0 + (y1 - y0) * sh, z),
                ((x1 - x0) * dsh / T, (y1 - y0) * dsh / T, dz / T))
