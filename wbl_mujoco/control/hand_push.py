r"""Hand pushes of the MMCM steps (a hand on a side rail's top): the planned pushes, the
grasp-site references around them and the touch gate.

The planner (:mod:`wbl_mujoco.phase_space`) gives a rail contact as its point p on the rail top
(world frame [m]), its interval :math:`[t_0, t_1)` and, around it, the hand's grasp-site
reference: a minimum-jerk move from the free hand (CoM + offset) to p ending at :math:`t_0`, p
held, and a move back from :math:`t_1`. Two things make that reference unfit for a push as is:
the grasp site lies inside the hand box (:class:`HandBox`), and the hand's orientation is
free, so which part of the box meets the rail changes with it; and the move to p rises from
below the rail and from inside it. With the contact normal n (+z on a rail top), o(R) the
vector from the site to the box's lowest point along n at the hand's current rotation R
(:meth:`HandBox.lowest`) and the press depth d [m]:

- in contact the site target is :math:`p - o(R) - d\,n` (the lowest point pressed d into the
  rail top);
- over the approach :math:`[t_0 - T, t_0)`, with :math:`u = (t - t_0 + T)/T`,

  .. math:: r(t) = r_{plan}(t) - o(R)\,s(u) + h \sin^2(\pi u)\,n

  (s the minimum-jerk blend, h the lift [m]): the hand rises over the rail and comes down on it
  along −n, its lowest point on the rail top at :math:`t_0`; the press d begins with the push
  (:meth:`HandPushGate.gate`). Ending the approach pressed, a hand that tracks it touches
  before its push: ``paper_fig6`` from a seeded start (``SEED=2``) had the hand on the rail
  0.052 s before step 11's push, past the relation monitor's 0.05 s;
- over the departure, from the contact target g to the free hand f(t) (CoM + the planner's
  offset), per axis a minimum-jerk blend: the lateral one (off the rail) over the first 40 %
  of :math:`[t_1, t_1 + T)`, the forward one over its last 3/4, the vertical one over the
  second half of the longer :math:`[t_1, t_1 + T_z)` (``lower_s``), with a lift
  :math:`h_d \sin^2(\pi u_z)\,n`. The plan's straight move back would drag the hand, at the
  rail's height, into the next tread's rail end and post ahead of it; a hand that comes down
  while it is still over the rail lands on it again; and an arm lowered fast (0.45 m in 0.2 s)
  right after a brace disturbs the next stance (see :data:`LOWER_S`);
- the touch gate: a planned push joins the QP's support only once MuJoCo reports that hand
  touching a rail (a unilateral contact the hand has not made pushes on nothing). Until then the
  site target keeps descending along −n at ``descent`` [m/s] from :math:`p - o(R) - d\,n`, at
  most ``max_press`` [m] deeper. There is no timeout: a push never joins without a touch.

The shaped reference carries its own time derivatives (the plan's hand velocity and
acceleration plus those of the shaping terms, at the hand's current rotation): without the
acceleration the hand task's PD lagged the approach's sideways move and overshot it, and on
``paper_fig7``'s huge drop the hand came down 1.8 cm outboard of its target, on the rail's
shoulder (contact normal 52 deg from +z), slid off and the forearm fell onto the rail.
"""

from __future__ import annotations

import bisect
import math
from collections.abc import Sequence
from dataclasses import dataclass

import mujoco
import numpy as np

from wbl_mujoco.control.references import FrameReference
from wbl_mujoco.control.step_plan import min_jerk
from wbl_mujoco.exceptions import WblError
from wbl_mujoco.phase_space import Plan
from wbl_mujoco.robot.model import GRASP_SITES, HAND_BODIES
from wbl_mujoco.spec.vocabulary import Mode

RAIL_NORMAL = (0.0, 0.0, 1.0)
"""Contact normal of a push on a rail top (world frame)."""

_DEPART_WINDOWS = ((0.25, 1.0), (0.0, 0.4), (0.5, 1.0))
"""Departure blend windows per world axis x, y, z (fractions of ``approach_s`` for x and y,
of ``lower_s`` for z): clear the rail sideways before coming down. Measured on paper_fig6
(the brace of the huge drop, step 6) with the vertical blend over the whole departure: the
left hand, 4 cm behind its lateral reference, came down on rail_left_7 again 0.2 s after the
release (92 N, unscheduled)."""


LOWER_S = 1.0
"""T_z [s]: the departing hand comes down over the second half of this (its sideways and
forward blends keep ``approach_s``). Measured with 0.4 (the whole departure's length, as
before), 0.7 and 1.0: the huge_drop gate's step 3 apex 0.697, 0.668 and 0.636 m/s in
[0.5, 0.7]; ``paper_fig6`` step 16 (SEED=3) still fails in all three, the upper arm on the rail
at 32.11, 32.24 and 32.20 s."""


APPROACH_LIFT = 0.15
"""h [m]: the approaching hand rises this far over the straight move to the push point. At 0.3
the hand climbed to shoulder height with the elbow trailing low behind it, and coming down on
the rail the forearm touched it first: paper_fig6 step 10, the approach of step 11's push, the
first violation in 3 of 4 perturbed starts (``scripts/perturbed_starts.py``); with 0.15 (and
:data:`TOUCH_DESCENT`) in 0 of 4, the huge_drop gate 4 of 4."""

TOUCH_DESCENT = 0.3
"""[m/s] the waiting hand's descent onto the rail until MuJoCo reports the touch. With the
lower :data:`APPROACH_LIFT` and 0.1 m/s the touch came late and step 11's contact set failed
(0.055 s without the hand, tolerance 0.05 s, 2 of 2); at 0.3 m/s 0.000-0.001 s."""


@dataclass(frozen=True)
class PushContact:
    """A planned hand push: hand (0 left, 1 right) on ``point`` [m] (world) for plan time
    t in [t0, t1) [s], surface normal ``normal`` (unit, world)."""

    hand: int
    t0: float
    t1: float
    point: tuple[float, float, float]
    normal: tuple[float, float, float] = RAIL_NORMAL


def push_contacts(plan: Plan) -> tuple[PushContact, ...]:
    """The plan's hand contacts made in MMCM steps (pushes on a rail top, normal +z); the hand
    contacts of other modes (the PM's handle grasp) are not pushes."""
    starts = [s.t_start for s in plan.steps]
    out = []
    for c in plan.contact_schedule:
        if c.limb not in HAND_BODIES or not plan.steps:
            continue
        k = max(bisect.bisect_right(starts, 0.5 * (c.t0 + c.t1)) - 1, 0)
        if plan.steps[k].command.p is Mode.MMCM:
            out.append(PushContact(HAND_BODIES.index(c.limb), float(c.t0), float(c.t1),
                                   (float(c.position[0]), float(c.position[1]),
                                    float(c.position[2]))))
    return tuple(out)


@dataclass(frozen=True)
class HandBox:
    """The hand's box geom seen from the grasp site, in the hand body's frame [m]:
    ``center`` (3,) box centre minus site, ``half`` (3,) half extents."""

    center: tuple[float, float, float]
    half: tuple[float, float, float]

    @classmethod
    def from_model(cls, model: mujoco.MjModel, prefix: str = "robot/") -> HandBox:
        """Measured on the left hand (both hands alike)."""
        site = model.site(prefix + GRASP_SITES[0])
        body = int(model.site_bodyid[site.id])
        boxes = [g for g in range(model.ngeom) if model.geom_bodyid[g] == body
                 and model.geom_type[g] == mujoco.mjtGeom.mjGEOM_BOX]
        if not boxes:
            raise WblError(f"hand body of site {site.name!r} has no box geom")
        g = boxes[0]
        c = model.geom_pos[g] - model.site_pos[site.id]
        h = model.geom_size[g]
        return cls((float(c[0]), float(c[1]), float(c[2])), (float(h[0]), float(h[1]),
                                                               float(h[2])))

    def lowest(self, rotation: np.ndarray, normal: np.ndarray, softness: float = 0.1
               ) -> np.ndarray:
        r"""World vector (3,) [m] from the grasp site to the box's lowest point along n, for
        the hand rotation R (3, 3) (body to world): :math:`R\,(c - h \odot
        \tanh(R^\top n / \epsilon))`, a face centre when a face is square to n and, smoothed
        over ``softness`` ε, an edge or corner otherwise."""
        return rotation @ self.lowest_local(rotation, normal, softness)

    def lowest_local(self, rotation: np.ndarray, normal: np.ndarray, softness: float = 0.1
                     ) -> np.ndarray:
        """The same vector in the hand's frame (the grasp site's axes) [m]."""
        q = rotation.T @ normal
        return np.asarray(self.center) - np.asarray(self.half) * np.tanh(q / softness)


class HandPushGate:
    """Grasp-site references around planned pushes and their touch gate (module docstring).

    Args:
        pushes: the plan's pushes (:func:`push_contacts`).
        box: the hand box (:meth:`HandBox.from_model`).
        press: d [m]. lift: h [m] of the approach; depart_lift: of the departure.
        approach_s: T [s]. lower_s: T_z [s] (at least T). descent: [m/s]. max_press: [m].
    """

    def __init__(self, pushes: Sequence[PushContact], box: HandBox, press: float = 0.01,
                 lift: float = APPROACH_LIFT, approach_s: float = 0.4,
                 descent: float = TOUCH_DESCENT,
                 max_press: float = 0.04, depart_lift: float = 0.1,
                 lower_s: float = LOWER_S) -> None:
        if approach_s <= 0.0 or descent < 0.0 or max_press < 0.0 or lower_s < approach_s:
            raise WblError("HandPushGate: need approach_s > 0, lower_s >= approach_s, "
                           "descent >= 0, max_press >= 0")
        self.lower_s = float(lower_s)
        self.pushes = tuple(pushes)
        self.box = box
        self.press = float(press)
        self.lift = float(lift)
        self.depart_lift = float(depart_lift)
        self.approach_s = float(approach_s)
        self.descent = float(descent)
        self.max_press = float(max_press)
        self._wait = [0.0, 0.0]

    def push_at(self, hand: int, tau: float) -> PushContact | None:
        """The push of ``hand`` planned at plan time τ [s], if any."""
        for p in self.pushes:
            if p.hand == hand and p.t0 <= tau < p.t1:
                return p
        return None

    def _offset(self, push: PushContact, rotation: np.ndarray) -> np.ndarray:
        """Site target minus contact point: −o(R) − d n [m]."""
        n = np.asarray(push.normal)
        return -self.box.lowest(rotation, n) - self.press * n

    def near(self, hand: int, tau: float, before: float | None = None,
             after: float | None = None) -> bool:
        """τ lies in a push of ``hand``, less than ``before`` [s] before it or ``after`` [s]
        after it (default both: the approach window ``approach_s``)."""
        T = self.approach_s
        lead = T if before is None else before
        tail = T if after is None else after
        return any(p.hand == hand and p.t0 - lead <= tau < p.t1 + tail for p in self.pushes)

    def contact_target(self, push: PushContact, rotation: np.ndarray) -> np.ndarray:
        """Site target in contact for hand rotation R: p − o(R) − d n [m]."""
        return np.asarray(push.point) + self._offset(push, rotation)

    def shape(self, hand: int, tau: float, ref: FrameReference, rotation: np.ndarray,
              com: np.ndarray, com_vel: np.ndarray) -> FrameReference:
        """The free hand's reference at τ, reshaped within ``approach_s`` before a push of
        ``hand`` (the approach) or after its end (the departure), see the module docstring;
        ``rotation``: the hand's current rotation R; ``com``, ``com_vel``: the CoM reference
        c (3,) [m], ċ [m/s] (the free hand f = c + o_h, o_h the planner's free-hand offset).
        Otherwise ``ref``."""
        T = self.approach_s
        for p in self.pushes:
            if p.hand != hand:
                continue
            n = np.asarray(p.normal)
            if p.t0 - T <= tau < p.t0:
                u = (tau - p.t0 + T) / T
                s, ds, dds = min_jerk(u)
                off = -self.box.lowest(rotation, n)  # on the rail top at t0, not pressed
                b = math.sin(math.pi * u) ** 2
                db = math.pi * math.sin(2.0 * math.pi * u)
                ddb = 2.0 * math.pi**2 * math.cos(2.0 * math.pi * u)
                vel = ref.velocity.copy()
                vel[:3] += (off * ds + self.lift * db * n) / T
                acc = ref.acceleration.copy()
                acc[:3] += (off * dds + self.lift * ddb * n) / (T * T)
                return FrameReference(ref.position + off * s + self.lift * b * n, ref.rotation,
                                      vel, acc)
            Tz = self.lower_s
            if p.t1 <= tau < p.t1 + T or (p.t1 + T <= tau < p.t1 + Tz and not any(
                    q.hand == hand and q.t0 - T <= tau < q.t1 for q in self.pushes)):
                # (the lowering's tail gives way to the hand's next approach or push)
                u = min((tau - p.t1) / T, 1.0)
                uz = (tau - p.t1) / Tz
                # toward the planner's hand reference (its move back to the free offset, at
                # the planner's pace): straight to c + o_h within approach_s swung the arm
                # 0.7 m forward in 0.25 s after a push and tipped the CoM ahead
                free = np.asarray(ref.position, dtype=float)
                dfree = np.asarray(ref.velocity[:3], dtype=float)
                ddfree = np.asarray(ref.acceleration[:3], dtype=float)
                goal = self.contact_target(p, rotation)
                keep = np.zeros(3)  # the share of the contact target, per axis
                dkeep = np.zeros(3)
                ddkeep = np.zeros(3)
                for a, (w0, w1) in enumerate(_DEPART_WINDOWS):
                    ua, ta = (uz, Tz) if a == 2 else (u, T)  # z over T_z (LOWER_S)
                    span = (w1 - w0) * ta
                    sa, dsa, ddsa = min_jerk((ua - w0) / (w1 - w0))
                    keep[a], dkeep[a], ddkeep[a] = 1.0 - sa, -dsa / span, -ddsa / (span * span)
                b = math.sin(math.pi * uz) ** 2
                db = math.pi * math.sin(2.0 * math.pi * uz) / Tz
                ddb = 2.0 * math.pi**2 * math.cos(2.0 * math.pi * uz) / (Tz * Tz)
                gap = goal - free
                pos = free + keep * gap + self.depart_lift * b * n
                vel = np.zeros(6)
                vel[:3] = dfree + dkeep * gap - keep * dfree + self.depart_lift * db * n
                acc = np.zeros(6)
                acc[:3] = (ddfree + ddkeep * gap - 2.0 * dkeep * dfree - keep * ddfree
                           + self.depart_lift * ddb * n)
                if free[2] > pos[2]:  # never below the planner's hand (a hop to the next push)
                    pos[2], vel[2], acc[2] = free[2], dfree[2], ddfree[2]
                return FrameReference(pos, ref.rotation, vel, acc)
        return ref

    def gate(self, push: PushContact, active: bool, touching: bool, rotation: np.ndarray,
             dt: float) -> tuple[bool, FrameReference]:
        """Whether the planned ``push`` is in the support this tick (already active, or the hand
        touches), and the site reference of a hand still waiting (descending onto the rail);
        ``rotation``: the hand's current rotation R."""
        h = push.hand
        n = np.asarray(push.normal)
        if active or touching:
            self._wait[h] = 0.0
            return True, FrameReference(self.contact_target(push, rotation))
        depth = self.descent * self._wait[h]
        self._wait[h] += dt
        vel = np.zeros(6)
        if depth >= self.max_press:
            depth = self.max_press
        else:
            vel[:3] = -self.descent * n
        return False, FrameReference(self.contact_target(push, rotation) - depth * n, np.eye(3),
                                     vel)

    def release(self, hand: int) -> None:
        """Forget a waiting hand's descent (its planned push ended or has joined)."""
        self._wait[hand] = 0.0

    def __repr__(self) -> str:
        return f"HandPushGate({len(self.pushes)} pushes, press={self.press}, lift={self.lift})"
