"""The CoM height path z = Z(x) (world frame [m]): the piecewise-linear CoM surface of the
PIPM/PM/SLM steps, z = a_j x + b_j between consecutive knots x_j (the contact switches),
joined C1 by parabolic blends of half width w_j around interior knots:

.. math:: Z(x) = L_j(x) + (a_{j+1} - a_j) (x - x_{j+1} + w)^2 / (4 w),
          \\quad |x - x_{j+1}| \\le w,

so that the vertical CoM velocity zdot = Z'(x) xdot is continuous at every switch.
"""

from __future__ import annotations

import bisect
from collections.abc import Sequence


class HeightPath:
    """Z(x) through knots (x_j, z_j) with blend half widths w_j (0 = a kink, none)."""

    def __init__(self, xs: Sequence[float], zs: Sequence[float],
                 widths: Sequence[float]) -> None:
        if len(xs) < 2 or len(xs) != len(zs) or len(widths) != len(xs):
            raise ValueError("HeightPath needs >= 2 knots with one height and width each")
        xs_l = [float(x) for x in xs]
        if any(b <= a for a, b in zip(xs_l, xs_l[1:], strict=False)):
            raise ValueError("HeightPath knots must increase strictly")
        self.xs = xs_l
        self.zs = [float(z) for z in zs]
        self.slopes = [(self.zs[j + 1] - self.zs[j]) / (xs_l[j + 1] - xs_l[j])
                       for j in range(len(xs_l) - 1)]
        ws = [0.0] + [float(w) for w in widths[1:-1]] + [0.0]
        for j in range(1, len(ws) - 1):  # blends must not overlap
            ws[j] = min(ws[j], 0.45 * (xs_l[j] - xs_l[j - 1]), 0.45 * (xs_l[j + 1] - xs_l[j]))
        self.widths = ws

    def slope_at(self, j: int) -> float:
        return self.slopes[max(0, min(j, len(self.slopes) - 1))]

    def eval(self, x: float) -> tuple[float, float, float]:
        """(Z [m], dZ/dx [-], d2Z/dx2 [1/m]) at x [m] (linear extrapolation outside)."""
        xs = self.xs
        j = bisect.bisect_right(xs, x) - 1
        j = max(0, min(j, len(xs) - 2))
        # nearest knot for blending
        kn = j if (x - xs[j]) < (xs[j + 1] - x) else j + 1
        w = self.widths[kn]
        if w > 0.0 and abs(x - xs[kn]) < w:
            a_l, a_r = self.slopes[kn - 1], self.slopes[kn]
            u = x - xs[kn] + w
            z_l = self.zs[kn] + a_l * (x - xs[kn])
            k = (a_r - a_l) / (4.0 * w)
            return z_l + k * u * u, a_l + 2.0 * k * u, 2.0 * k
        a = self.slopes[j]
        return self.zs[j] + a * (x - xs[j]), a, 0.0
