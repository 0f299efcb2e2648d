"""The one interface of the four locomotion modes (paper Section V, Definition 5).

A mode describes one coordinate of the CoM (sagittal x, or lateral y) over one phase of a
step, in the world frame [m], time t [s] from the mode's own start t0. Every mode:

- is configured by validated setters (``set_parameters``, ``set_initial_state``); using it
  before raises :class:`~wbl_mujoco.phase_space.errors.ModeNotConfigured`;
- gives the acceleration law ``accel(state, t)`` [m/s^2] it follows;
- gives its phase curve through the initial state: the closed-form (or integrated) solution
  ``state(t)`` and the curve in the phase plane, ``phase_velocity_sq(x)`` = xdot^2 at x
  ([m^2/s^2], NaN where the curve does not reach x), used for the contact switch of
  Definition 1 (the intersection of two adjacent phase curves);
- names its apex (the keyframe state) and its conserved energy where one exists;
- compiles to a :class:`Piece` list, the cheap closed forms the plan samples at 1 kHz.
"""

from __future__ import annotations

import abc
import math
from collections.abc import Callable
from typing import NamedTuple

from wbl_mujoco.phase_space.errors import ModeNotConfigured
from wbl_mujoco.spec.vocabulary import Mode

HYP = 0  # x = c + A cosh(w tau) + B sinh(w tau)
TRIG = 1  # x = c + A cos(w tau) + B sin(w tau)
POLY = 2  # x = c + A tau + B tau^2 + w tau^3


class PhaseState(NamedTuple):
    """A point of the phase plane: position x [m] and velocity xd [m/s]."""

    x: float
    xd: float


class Piece(NamedTuple):
    """One closed-form piece of a 1-D trajectory, valid for t in [t0, t1] [s].

    ``kind`` is HYP, TRIG or POLY; (c, A, B, w) are its coefficients (see module constants),
    tau = t - t0.
    """

    t0: float
    t1: float
    kind: int
    c: float
    A: float
    B: float
    w: float


def eval_piece(p: Piece, t: float) -> tuple[float, float, float]:
    """(x [m], xd [m/s], xdd [m/s^2]) of piece ``p`` at time t [s]."""
    t0, _, kind, c, a, b, w = p
    tau = t - t0
    if kind == HYP:
        e = math.exp(w * tau)
        ie = 1.0 / e
        ch, sh = 0.5 * (e + ie), 0.5 * (e - ie)
        x = a * ch + b * sh
        return c + x, w * (a * sh + b * ch), w * w * x
    if kind == TRIG:
        co, si = math.cos(w * tau), math.sin(w * tau)
        x = a * co + b * si
        return c + x, w * (b * co - a * si), -w * w * x
    return (c + tau * (a + tau * (b + tau * w)), a + tau * (2.0 * b + 3.0 * tau * w),
            2.0 * b + 6.0 * tau * w)


class LocomotionMode(abc.ABC):
    """Base class: a 1-D CoM model with an initial state (x0 [m], xd0 [m/s]) at t = 0."""

    mode: Mode

    def __init__(self) -> None:
        self._x0: float | None = None
        self._xd0: float | None = None

    # -- validated setters -------------------------------------------------------------
    def set_initial_state(self, x0: float, xd0: float) -> None:
        """Set the state at the mode's start t = 0: position [m], velocity [m/s]."""
        x0, xd0 = float(x0), float(xd0)
        if not (math.isfinite(x0) and math.isfinite(xd0)):
            raise ValueError(f"{self.mode}: initial state must be finite, got ({x0}, {xd0})")
        self._x0, self._xd0 = x0, xd0

    @property
    def initial_state(self) -> PhaseState:
        if self._x0 is None or self._xd0 is None:
            raise ModeNotConfigured(str(self.mode), "initial state")
        return PhaseState(self._x0, self._xd0)

    def _require(self, name: str, value: float | None) -> float:
        if value is None:
            raise ModeNotConfigured(str(self.mode), name)
        return value

    # -- the interface -----------------------------------------------------------------
    @abc.abstractmethod
    def accel(self, state: PhaseState, t: float) -> float:
        """xdd [m/s^2] of the mode's law at ``state`` and time t [s] from the mode start."""

    @abc.abstractmethod
    def pieces(self, t0: float, duration: float) -> list[Piece]:
        """The closed-form pieces of x(t) over [t0, t0 + duration] (t0: the mode's start in
        plan time [s])."""

    def phase_curve(self) -> Callable[[float], float]:
        """A fast callable x -> xd^2 equal to :meth:`phase_velocity_sq` (parameters frozen)."""
        return self.phase_velocity_sq

    @abc.abstractmethod
    def phase_velocity_sq(self, x: float) -> float:
        """xd^2 [m^2/s^2] of the phase curve through the initial state at position x [m]
        (NaN where the curve does not reach x)."""

    @abc.abstractmethod
    def time_to(self, x: float) -> float:
        """First time t >= 0 [s] at which the mode reaches position x [m] (inf if never)."""

    @property
    @abc.abstractmethod
    def apex(self) -> PhaseState | None:
        """The keyframe state of the mode's curve (None where it has none)."""

    def energy(self, state: PhaseState) -> float | None:
        """Conserved orbital energy [m^2/s^2] at ``state``, None when the mode has none."""
        return None

    def state(self, t: float) -> PhaseState:
        """(x [m], xd [m/s]) at time t [s] from the mode start."""
        pieces = self.pieces(0.0, max(t, 0.0))
        p = next((q for q in pieces if t <= q.t1), pieces[-1])
        x, xd, _ = eval_piece(p, t)
        return PhaseState(x, xd)

    def __repr__(self) -> str:
        s = "unset" if self._x0 is None else f"x0={self._x0:.4f}, xd0={self._xd0:.4f}"
        return f"{type(self).__name__}({self._describe()}{s})"

    def _describe(self) -> str:
        return ""
