"""A planned scenario: time-parameterised references cheap to sample at 1 kHz.

Conventions (world frame: x forward, y left, z up [m]; plan time t [s]):

- t = 0 is the start of the plan: the robot stands at rest on the start tread, the first
  stance foot (the right foot) ahead and the left foot behind; ``initial_state`` gives the
  CoM and the feet. The plan ends at rest in double support on the last tread (t_end).
- Step k occupies ``step_intervals[k]`` = (t_start, t_end): from the contact switch that
  made its stance foot the support to the switch that ends it (its swing foot lands). The
  steps are walking steps (PIPM, MMCM, SLM): a swing (PM) lies between two plans
  (:mod:`.walks`). The stance foot of step k is the right foot
  for even k and the left foot for odd k. After the last step, until t_end, the reference's
  ``k`` is len(steps) (the final stop).
- Feet and hands are indexed 0 = left, 1 = right; contact flags are
  (left foot, right foot, left hand, right hand). Foot targets are sole centres (soles flat,
  yaw 0); hand targets are grasp-site positions.
- ``extras``: "omega" (per step [rad/s], from the CoM height over the foot; the lateral
  plan's), "omega_sagittal" (the sagittal law's, omega sqrt(1 - cop_roll)), "turn_offset"
  c [m], "lateral_switches" (k, t_switch [s], next lateral foothold y [m], planned lateral
  turn time [s]), "vertical" (MMCM step: (z0 [m], zdot0 [m/s], a_z [m/s^2])), "mmcm_forces"
  (MMCM step: [(t, hand, ContactForces)]).
"""

from __future__ import annotations

import bisect
from collections.abc import Sequence
from dataclasses import dataclass
from typing import NamedTuple

import numpy as np

from wbl_mujoco.phase_space.commands import StepCommand
from wbl_mujoco.phase_space.mode import Piece, eval_piece
from wbl_mujoco.phase_space.path import HeightPath
from wbl_mujoco.phase_space.swing import Swing, min_jerk
from wbl_mujoco.spec.vocabulary import Mode

LIMBS = ("left_foot", "right_foot", "left_hand", "right_hand")
PATH = -1  # z piece kind: z = Z(x) of the height path


class Reference(NamedTuple):
    """The reference at one instant.

    Attributes:
        t: plan time [s].
        com_pos, com_vel, com_acc: CoM [m], [m/s], [m/s^2], shape (3,).
        foot_pos, foot_vel: sole centre targets of (left, right) foot [m], [m/s], (2, 3).
        hand_pos, hand_vel: grasp-site targets of (left, right) hand, (2, 3).
        contacts: (left foot, right foot, left hand, right hand) in contact.
        mode: the commanded mode p_k of the current step (SLM during the final stop).
        k: current step index (len(steps) after the last step).
    """

    t: float
    com_pos: np.ndarray
    com_vel: np.ndarray
    com_acc: np.ndarray
    foot_pos: np.ndarray
    foot_vel: np.ndarray
    hand_pos: np.ndarray
    hand_vel: np.ndarray
    contacts: tuple[bool, bool, bool, bool]
    mode: Mode
    k: int


@dataclass(frozen=True)
class ContactInterval:
    """Limb ``limb`` (one of LIMBS) touches the world at ``position`` [m] for t in [t0, t1)
    (:meth:`Plan.sample` reports the limb in contact on that half-open interval)."""

    limb: str
    t0: float
    t1: float
    position: tuple[float, float, float]


@dataclass(frozen=True)
class Segment:
    """One phase of the sagittal CoM motion: ``model`` is the mode whose law it follows
    (the launch before a step is an SLM-law phase of that step), ``label`` names the phase."""

    k: int
    t0: float
    t1: float
    model: Mode
    label: str


@dataclass(frozen=True)
class PlannedStep:
    """What the plan does in step k, measured on the plan.

    Attributes:
        command: the step command.
        t_start, t_end: the step interval [s].
        stance: stance foot (0 left, 1 right) and ``foothold`` its position [m].
        landing: where the swing foot lands at the end of the step [m].
        apex_velocity: CoM xdot [m/s] where the CoM passes over the stance foot (PIPM, MMCM),
            or the rest velocity 0 (SLM).
        step_length: landing x - stance x [m].
    """

    command: StepCommand
    t_start: float
    t_end: float
    stance: int
    foothold: tuple[float, float, float]
    landing: tuple[float, float, float]
    apex_velocity: float
    step_length: float


class Timeline:
    """A limb's motion as consecutive pieces; kinds: 'fix' (p), 'swing' (Swing),
    'free' (CoM + offset), 'move' (min-jerk blend between two of those)."""

    def __init__(self, pieces: Sequence[tuple]) -> None:
        self.pieces = list(pieces)
        self.starts = [p[1] for p in self.pieces]

    def eval(self, t: float, com: Sequence[float], com_vel: Sequence[float]
             ) -> tuple[tuple[float, float, float], tuple[float, float, float], bool]:
        i = bisect.bisect_right(self.starts, t) - 1
        p = self.pieces[i if i > 0 else 0]
        kind = p[0]
        if kind == "fix":
            return p[3], _ZERO, p[4]
        if kind == "swing":
            pos, vel = p[3].eval(min(max(t, p[1]), p[2]))
            return pos, vel, False
        return _eval_limb(p, t, com, com_vel)

    def swing_at(self, t: float) -> Swing | None:
        """The swing this limb is in at time t [s] (t0 <= t < t1), or None."""
        i = bisect.bisect_right(self.starts, t) - 1
        p = self.pieces[i if i > 0 else 0]
        if p[0] == "swing" and p[1] <= t < p[2]:
            return p[3]
        return None


_ZERO = (0.0, 0.0, 0.0)


def _eval_limb(p: tuple, t: float, com: Sequence[float], com_vel: Sequence[float]
               ) -> tuple[tuple[float, float, float], tuple[float, float, float], bool]:
    kind = p[0]
    if kind == "fix":
        return p[3], _ZERO, p[4]
    if kind == "swing":
        pos, vel = p[3].eval(min(max(t, p[1]), p[2]))
        return pos, vel, False
    if kind == "free":
        off = p[3]
        return ((com[0] + off[0], com[1] + off[1], com[2] + off[2]), tuple(com_vel), False)
    # "move": from end a to end b, each ('fix', p) or ('free', offset)
    t0, t1, a, b = p[1], p[2], p[3], p[4]
    s, ds = min_jerk((t - t0) / (t1 - t0))
    ds /= t1 - t0
    pa, va = _end(a, com, com_vel)
    pb, vb = _end(b, com, com_vel)
    return (tuple(pa[i] + s * (pb[i] - pa[i]) for i in range(3)),
            tuple(va[i] + s * (vb[i] - va[i]) + ds * (pb[i] - pa[i]) for i in range(3)),
            False)


def _end(e: tuple, com: Sequence[float], com_vel: Sequence[float]) -> tuple[tuple, tuple]:
    if e[0] == "fix":
        return e[1], (0.0, 0.0, 0.0)
    o = e[1]
    return (com[0] + o[0], com[1] + o[1], com[2] + o[2]), tuple(com_vel)


class Plan:
    """Piecewise closed-form references of a scenario (see the module docstring).

    Built by :func:`wbl_mujoco.phase_space.planner.plan_steps`; read with :meth:`sample`.
    """

    def __init__(self, *, steps: Sequence[PlannedStep], segments: Sequence[Segment],
                 x_pieces: Sequence[Piece], y_pieces: Sequence[Piece],
                 z_pieces: Sequence[Piece], path: HeightPath, feet: Sequence[Timeline],
                 hands: Sequence[Timeline], contacts: Sequence[ContactInterval],
                 t_end: float, extras: dict | None = None) -> None:
        self.steps = tuple(steps)
        self.segments = tuple(segments)
        self.contact_schedule = tuple(sorted(contacts, key=lambda c: (c.t0, c.limb)))
        self.t_end = float(t_end)
        self.path = path
        self.extras = dict(extras or {})
        self._x = list(x_pieces)
        self._y = list(y_pieces)
        self._z = list(z_pieces)
        self._xs = [p.t0 for p in self._x]
        self._ys = [p.t0 for p in self._y]
        self._zs = [p.t0 for p in self._z]
        self._feet = list(feet)
        self._hands = list(hands)
        self._step_t = [s.t_start for s in self.steps]
        self._modes = [s.command.p for s in self.steps]
        self._t_last = self.steps[-1].t_end if self.steps else 0.0
        ivals = np.array([[s.t_start, s.t_end] for s in self.steps], dtype=float)
        ivals.setflags(write=False)
        self.step_intervals = ivals

    @property
    def x_pieces(self) -> tuple[Piece, ...]:
        """The closed-form pieces of the sagittal x(t), one per :attr:`segments` entry."""
        return tuple(self._x)

    @property
    def y_pieces(self) -> tuple[Piece, ...]:
        """The closed-form pieces of the lateral y(t)."""
        return tuple(self._y)

    @property
    def apex_velocities(self) -> np.ndarray:
        return np.array([s.apex_velocity for s in self.steps])

    @property
    def step_lengths(self) -> np.ndarray:
        return np.array([s.step_length for s in self.steps])

    @property
    def initial_state(self) -> Reference:
        """The reference at t = 0 (CoM and feet at rest): the initial state of a run."""
        return self.sample(0.0)

    def com(self, t: float) -> tuple[tuple[float, float, float], tuple[float, float, float],
                                     tuple[float, float, float]]:
        """(position [m], velocity [m/s], acceleration [m/s^2]) of the CoM at t [s]."""
        t = 0.0 if t < 0.0 else (self.t_end if t > self.t_end else t)
        i = bisect.bisect_right(self._xs, t) - 1
        x, xd, xdd = eval_piece(self._x[i if i > 0 else 0], t)
        i = bisect.bisect_right(self._ys, t) - 1
        y, yd, ydd = eval_piece(self._y[i if i > 0 else 0], t)
        i = bisect.bisect_right(self._zs, t) - 1
        pz = self._z[i if i > 0 else 0]
        if pz.kind == PATH:
            z, dz, ddz = self.path.eval(x)
            zd, zdd = dz * xd, ddz * xd * xd + dz * xdd
        else:
            z, zd, zdd = eval_piece(pz, t)
        return (x, y, z), (xd, yd, zd), (xdd, ydd, zdd)

    def foot_swing(self, foot: int, t: float) -> Swing | None:
        """The swing foot ``foot`` (0 left, 1 right) is in at plan time t [s], or None."""
        return self._feet[foot].swing_at(t)

    def sample(self, t: float) -> Reference:
        """The reference at plan time t [s] (clamped to [0, t_end])."""
        t = 0.0 if t < 0.0 else (self.t_end if t > self.t_end else t)
        c, cv, ca = self.com(t)
        lf, lfv, lfc = self._feet[0].eval(t, c, cv)
        rf, rfv, rfc = self._feet[1].eval(t, c, cv)
        lh, lhv, lhc = self._hands[0].eval(t, c, cv)
        rh, rhv, rhc = self._hands[1].eval(t, c, cv)
        a = np.array((c, cv, ca, lf, rf, lfv, rfv, lh, rh, lhv, rhv))
        if t <= self._t_last:
            k = bisect.bisect_right(self._step_t, t) - 1
            mode = self._modes[k]
        else:
            k, mode = len(self._modes), Mode.SLM
        return Reference(t, a[0], a[1], a[2], a[3:5], a[5:7], a[7:9], a[9:11],
                         (lfc, rfc, lhc, rhc), mode, k)

    def final_closing_start(self) -> float:
        """Plan time [s] at which the final stop's closing swing lifts its foot (the first foot
        contact to end after the last step), or ``t_end`` when the plan ends without one."""
        ends = [c.t1 for c in self.contact_schedule
                if c.limb.endswith("foot") and self._t_last + 1e-9 < c.t1 < self.t_end]
        return min(ends, default=self.t_end)

    def contacts_at(self, t: float) -> tuple[bool, bool, bool, bool]:
        """Contact flags (left foot, right foot, left hand, right hand) at t [s]."""
        out = [False] * 4
        for c in self.contact_schedule:
            if c.t0 <= t < c.t1:
                out[LIMBS.index(c.limb)] = True
        return tuple(out)  # type: ignore[return-value]

    def segment_at(self, t: float) -> Segment:
        for s in self.segments:
            if s.t0 <= t <= s.t1:
                return s
        return self.segments[-1]

    def __repr__(self) -> str:
        return (f"Plan(steps={len(self.steps)}, t_end={self.t_end:.3f} s, "
                f"segments={len(self.segments)})")

