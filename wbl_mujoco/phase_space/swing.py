"""Swing trajectories of the feet and reaches of the hands (world frame [m], time [s]).

Foot swing from p0 (lift-off) to p1 (touch-down) over [t0, t1], with s(u) = 10u^3 - 15u^4 + 6u^5
the minimum-jerk profile of u in [0, 1]: the sole rises over u in [0, 0.4] to z_peak (the
highest tread it crosses plus a clearance), stays there to u = 0.6 and descends to p1 over
[0.6, 1]; x and y move over u in [h0, 0.9] (h0 = 0.1 by default), so the foot leaves and lands
vertically and clears the tread edges. A foot that lifts off just behind a riser waits longer
before it moves forward (:func:`horizontal_start`): its toe reaches the riser's edge only once
the sole is above it.
"""

from __future__ import annotations

from collections.abc import Sequence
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


HORIZONTAL_START = 0.1
"""Default share u of a swing at which the foot starts to move horizontally."""
HORIZONTAL_END = 0.9
"""Share u of a swing at which the horizontal motion ends."""
LATEST_HORIZONTAL_START = 0.35
"""The latest horizontal start :func:`horizontal_start` may choose."""


class Swing(NamedTuple):
    """A foot swing: lift-off at t0 from p0, touch-down at t1 on p1, apex height z_peak,
    horizontal motion over u in [h0, HORIZONTAL_END]."""

    t0: float
    t1: float
    p0: tuple[float, float, float]
    p1: tuple[float, float, float]
    z_peak: float
    h0: float = HORIZONTAL_START

    def horizontal_blend(self, t: float) -> tuple[float, float]:
        """(s, ds/dt [1/s]) of the horizontal motion at time t [s]: the foot's x and y are
        p0 + (p1 - p0) s."""
        T = self.t1 - self.t0
        s, ds = _window((t - self.t0) / T, self.h0, HORIZONTAL_END)
        return s, ds / T

    def eval(self, t: float) -> tuple[tuple[float, float, float], tuple[float, float, float]]:
        """(position [m], velocity [m/s]) at time t [s]."""
        T = self.t1 - self.t0
        u = (t - self.t0) / T
        sh, dsh = _window(u, self.h0, HORIZONTAL_END)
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


def horizontal_start(p0: tuple[float, float, float], p1: tuple[float, float, float],
                     z_peak: float, edges: Sequence[tuple[float, float]], toe: float,
                     gap: float = 0.01, margin: float = 0.04, samples: int = 50) -> float:
    """The earliest horizontal start h0 in [HORIZONTAL_START, LATEST_HORIZONTAL_START] at which
    the sole is ``margin`` [m] above each rising edge (x_edge, z_edge) in ``edges`` (the fronts
    of higher treads ahead of p0, a walk along +x) while it straddles the edge: from its toe
    (``toe`` [m] ahead of the sole centre) ``gap`` [m] short of the edge until its heel (as far
    behind) has passed it. The latest start if none does."""
    # an edge the toe already stands within ``gap`` of: straddled as soon as the foot moves
    ahead = [(x, z, min(gap, max(x - p0[0] - toe, 0.0))) for x, z in edges
             if x > p0[0] and z > p0[2]]
    if not ahead or p1[0] <= p0[0]:
        return HORIZONTAL_START
    probe = Swing(0.0, 1.0, p0, p1, z_peak)
    h0 = HORIZONTAL_START
    while True:
        probe = probe._replace(h0=h0)
        clear = True
        for i in range(samples + 1):
            (x, _, z), _ = probe.eval(i / samples)
            if any(xe - g < x + toe and x - toe < xe and z < ze + margin
                   for xe, ze, g in ahead):
                clear = False
                break
        if clear or h0 >= LATEST_HORIZONTAL_START:
            return h0
        h0 = min(h0 + 0.025, LATEST_HORIZONTAL_START)
