"""Keyframe levels and the abstraction map T (DESIGN.md section 3, paper Definition 6).

The one definition of what a discrete keyframe means in the continuous world. A normal
keyframe q{v}_{l} is the pair (apex velocity [m/s], step length [m]) of the next step at
levels v and l. T maps a measured (apex velocity, step length) to the keyframe whose cell
contains it; T^-1(q) is that cell. Level k's cell reaches half-way to its neighbours; the
outer cells extend by half a spacing beyond the outer levels.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from wbl_mujoco.spec.vocabulary import STOP, SWING, Keyframe, keyframes, nominal_keyframe

APEX_VELOCITY_RANGE = (0.4, 0.8)  # [m/s], outer normal levels
STEP_LENGTH_RANGE = (0.5, 0.7)  # [m]
STOP_VALUE = (0.0, 0.15)  # (apex velocity [m/s], step length [m]) of q = stop
SWING_VALUE = (1.1, 0.6)
"""(apex velocity [m/s], step length [m]) of q = swing: the speed under the handle and the CoM
travel in flight of *this* robot's swing. The paper's Fig. 7 has 1.7 m/s; a one-arm swing at
fixed arm length from the standing grasp at the gap's edge reaches sqrt(2 g L (1 - cos th0))
(L about 1.0 m, th0 about 0.3 rad), and 1.7 m/s would need about 1.4 m/s of CoM speed at the
grasp (the linear PM that gets it pulls the CoM up by about 10 cm on one arm, beyond the 60 N m
elbow). The swing lifts off at the pendulum energy of this apex (``control.pm_swing``).
Measured on stair_crack (closed loop, 1.95 m handle): 1.074 m/s, 0.620 m; paper_fig6's two
swings 1.057 m/s, 0.624 m and 1.086-1.091 m/s, 0.610-0.613 m."""


@dataclass(frozen=True)
class Cell:
    """An axis-aligned cell T^-1(q): apex velocity in [v_lo, v_hi] [m/s], step length in
    [l_lo, l_hi] [m]."""

    v_lo: float
    v_hi: float
    l_lo: float
    l_hi: float

    def contains(self, apex_velocity: float, step_length: float) -> bool:
        return (
            self.v_lo <= apex_velocity <= self.v_hi and self.l_lo <= step_length <= self.l_hi
        )


def _levels(lo: float, hi: float, n: int) -> np.ndarray:
    if n == 1:
        return np.array([(lo + hi) / 2.0])
    return np.linspace(lo, hi, n)


def _edges(levels: np.ndarray, spacing: float) -> np.ndarray:
    mids = (levels[1:] + levels[:-1]) / 2.0
    return np.concatenate(([levels[0] - spacing / 2.0], mids, [levels[-1] + spacing / 2.0]))


@dataclass(frozen=True)
class KeyframeGrid:
    """The N x N keyframe grid with its levels and cells.

    Attributes:
        n: number of levels per axis (N = 3 is the paper's small/normal/large).
        apex_velocities: level values [m/s], shape (n,).
        step_lengths: level values [m], shape (n,).
    """

    n: int = 3
    apex_velocities: np.ndarray = field(init=False, repr=False)
    step_lengths: np.ndarray = field(init=False, repr=False)
    _v_edges: np.ndarray = field(init=False, repr=False)
    _l_edges: np.ndarray = field(init=False, repr=False)

    def __post_init__(self) -> None:
        if self.n < 1:
            raise ValueError(f"number of levels must be >= 1, got {self.n}")
        v = _levels(*APEX_VELOCITY_RANGE, self.n)
        l = _levels(*STEP_LENGTH_RANGE, self.n)
        dv = (v[1] - v[0]) if self.n > 1 else APEX_VELOCITY_RANGE[1] - APEX_VELOCITY_RANGE[0]
        dl = (l[1] - l[0]) if self.n > 1 else STEP_LENGTH_RANGE[1] - STEP_LENGTH_RANGE[0]
        for name, arr in (
            ("apex_velocities", v),
            ("step_lengths", l),
            ("_v_edges", _edges(v, dv)),
            ("_l_edges", _edges(l, dl)),
        ):
            arr.setflags(write=False)
            object.__setattr__(self, name, arr)

    @property
    def keyframes(self) -> tuple[Keyframe, ...]:
        return keyframes(self.n)

    @property
    def nominal(self) -> Keyframe:
        return nominal_keyframe(self.n)

    def value(self, q: Keyframe) -> tuple[float, float]:
        """(apex velocity [m/s], step length [m]) of keyframe q."""
        if q.special == STOP:
            return STOP_VALUE
        if q.special == SWING:
            return SWING_VALUE
        self._check(q)
        return float(self.apex_velocities[q.v]), float(self.step_lengths[q.l])

    def level_of_step_length(self, step_length: float) -> int | None:
        """Step-length level whose cell holds ``step_length`` [m], None outside every cell."""
        return _bin(self._l_edges, step_length)

    def level_of_apex_velocity(self, apex_velocity: float) -> int | None:
        return _bin(self._v_edges, apex_velocity)

    def cell(self, q: Keyframe) -> Cell:
        """T^-1(q). The special keyframes get cells of the normal grid's half-spacings around
        their values (a stop ends at rest: its velocity cell is [0, half a spacing])."""
        if q.is_normal:
            self._check(q)
            return Cell(
                float(self._v_edges[q.v]),
                float(self._v_edges[q.v + 1]),
                float(self._l_edges[q.l]),
                float(self._l_edges[q.l + 1]),
            )
        hv = float(self._v_edges[1] - self._v_edges[0]) / 2.0
        hl = float(self._l_edges[1] - self._l_edges[0]) / 2.0
        v, l = self.value(q)
        return Cell(max(v - hv, 0.0), v + hv, l - hl, l + hl)

    def abstraction(self, apex_velocity: float, step_length: float) -> Keyframe | None:
        """T(apex_velocity [m/s], step_length [m]) -> the normal keyframe whose cell holds the
        pair, or None when it lies outside the grid."""
        v = self.level_of_apex_velocity(apex_velocity)
        l = self.level_of_step_length(step_length)
        if v is None or l is None:
            return None
        return Keyframe(v, l)

    def _check(self, q: Keyframe) -> None:
        if not (q.is_normal and 0 <= (q.v or 0) < self.n and 0 <= (q.l or 0) < self.n):
            raise ValueError(f"keyframe {q} is not on the {self.n}x{self.n} grid")


def _bin(edges: np.ndarray, x: float) -> int | None:
    if x < edges[0] or x > edges[-1]:
        return None
    return int(min(np.searchsorted(edges, x, side="right") - 1, len(edges) - 2))
