"""Walks between swings: how a step sequence is planned around its PM steps.

The phase-space planner (:func:`~wbl_mujoco.phase_space.planner.plan_steps`) plans walking
steps (PIPM, MMCM, SLM) as one trajectory from rest to rest. A PM step is a swing from the
ceiling handle run from a standing start by its mode controller
(:class:`~wbl_mujoco.control.pm_swing.PendulumSwing`): with one arm at fixed length the swing
reaches about 1.1 m/s under the handle (``SWING_VALUE``), too slow to carry the CoM from the
handle into a walking step. So a sequence is planned as *walks*: the steps up to a PM step are
one walk whose final stop puts the feet at the gap's edge (:func:`edge_foothold`); the swing
takes the robot from there to rest on the far tread, on the feet where the next walk starts
(:func:`landing_feet`; the plan's ``initial_state``); and so on. A walk after a swing that
starts with a stop (a human on the tread ahead) starts in that stop's hold: at rest over its
stance foot (the rear one), the other foot closed ahead of it; a walk before a swing that
ends with a stop (a human beyond the gap) ends in that stop's hold, its closed (front) foot at
the gap's edge, and the swing starts from there. Step indices stay global
(the discrete trace); each walk is planned with its commands renumbered from 0.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping, Sequence
from dataclasses import dataclass

from wbl_mujoco.phase_space.commands import StepCommand
from wbl_mujoco.phase_space.errors import PlanError
from wbl_mujoco.phase_space.keyframes import KeyframeGrid
from wbl_mujoco.phase_space.params import PlannerParams
from wbl_mujoco.phase_space.plan import Plan
from wbl_mujoco.phase_space.planner import plan_steps
from wbl_mujoco.spec.vocabulary import Mode
from wbl_mujoco.world.scenario import Tread

SWING_LANDING_MARGIN = 0.15
"""The rear sole lands this far [m] beyond the far tread's near edge."""

LANDING_STAGGER = 0.15
"""The front sole lands this far [m] ahead of the rear one: the next walk's first stance foot
and the one behind it (that walk's :attr:`PlannerParams.initial_rear_gap`), as after a stop."""


@dataclass(frozen=True)
class WalkSpan:
    """Steps k0..k1-1 of a step sequence walked as one plan.

    Attributes:
        k0: global index of its first step.
        k1: one past its last step: the PM step that follows it, or the sequence's length.
        swing_after: a PM step (k1) follows the walk.
    """

    k0: int
    k1: int
    swing_after: bool

    def local(self, k: int) -> int:
        """The walk's own index of global step k."""
        return k - self.k0


def span_at(commands: Sequence[StepCommand], k0: int) -> WalkSpan:
    """The walk starting at step ``k0``: up to the next PM step or the end."""
    k1 = next((c.k for c in commands[k0:] if c.p is Mode.PM), len(commands))
    return WalkSpan(k0, k1, k1 < len(commands))


def local_commands(commands: Sequence[StepCommand], span: WalkSpan) -> tuple[StepCommand, ...]:
    """The walk's commands, renumbered from 0 (the planner's numbering)."""
    return tuple(dataclasses.replace(c, k=c.k - span.k0) for c in commands[span.k0:span.k1])


def local_waits(waits: Mapping[int, float], span: WalkSpan) -> dict[int, float]:
    """SLM waits of the walk's steps, keyed by the walk's own index."""
    return {k - span.k0: w for k, w in waits.items() if span.k0 <= k < span.k1}


def edge_foothold(tread: Tread, p: PlannerParams) -> float:
    """The foothold x [m] nearest the tread's far edge that keeps the sole on it (the stance
    a swing starts from: the handle hangs over the gap beyond that edge)."""
    return tread.x_end - (p.foot_half_length + p.foothold_margin)


def landing_feet(tread: Tread) -> tuple[float, float]:
    """Sole-centre x [m] of the (rear, front) foot where a swing lands on ``tread``: the rear
    :data:`SWING_LANDING_MARGIN` beyond its near edge, the front :data:`LANDING_STAGGER`
    ahead of it. The front foot is the next walk's first stance foot (the rear one behind it),
    or, when that walk starts with a stop (SLM), the stop's closed foot (the rear one its
    stance foot)."""
    rear = tread.x_start + SWING_LANDING_MARGIN
    return rear, rear + LANDING_STAGGER


FINAL_LANDING_MARGIN = 0.25
"""Sole centres [m] of a swing onto the last tread land this far beyond its near edge, side by
side :data:`FINAL_LANDING_HALF_WIDTH` off the centre line (the stand-alone swing's landing: at
x_start + 0.225 and y = +-0.1 the closed loop tipped forward, 30 deg, in the recover)."""

FINAL_LANDING_HALF_WIDTH = 0.15
"""[m], wider than the walking stance (0.1): the landing catches a lateral sway."""


def final_landing(tread: Tread) -> tuple[tuple[float, float, float], ...]:
    """(left, right) sole centres [m] where a swing onto the *last* tread lands (no walk after
    it, :data:`FINAL_LANDING_MARGIN`)."""
    x, y = tread.x_start + FINAL_LANDING_MARGIN, FINAL_LANDING_HALF_WIDTH
    return (x, y, tread.height), (x, -y, tread.height)


EDGE_REST_OFFSET = 0.0
"""Where the CoM comes to rest at a gap's edge before a swing, relative to the front foot x_K
[m]: over the closed feet. The final stop elsewhere rests ``slm_rest_offset`` (5 cm) behind
x_K; before a swing the rear foot closes beside the front one, so that rest lies 6 cm inside
the heels, and after a 0.7 m closing swing (random_50 draw 9, q1_2) the CoM drifted 3 cm
behind it, 2 cm inside the heels, where the CoP cannot push it on: when the swing's approach
moved the CoM reference forward the QP threw the free arm forward and up and the torso pitched
past the 30 deg tilt limit before the grasp. Over the feet draw 9 swings and walks 13 steps
instead of 3; stair_crack passes with its CoM RMS 1.73 cm instead of 1.89 (-0.025 m: the same
draw 9, 1.76 cm)."""


def plan_walk(commands: Sequence[StepCommand], k0: int, treads: Sequence[Tread],
              grid: KeyframeGrid, params: PlannerParams,
              waits: Mapping[int, float] | None = None,
              pinned: Mapping[int, float] | None = None, soft_cells: bool = False,
              landed: tuple[float, float] | None = None) -> tuple[WalkSpan, Plan]:
    """Plan the walk that starts at global step ``k0`` (module docstring): up to the next PM
    step, ending with the feet at the gap's edge; after a swing (``k0`` > 0 following a PM
    step), from the landing stance (:func:`landing_feet`, or ``landed``: the (left, right)
    sole-centre x [m] where the swing's feet came down; a walk that starts with a stop starts
    in its hold, at rest on those feet; a walk whose last step is a stop ends in its hold,
    the closed front foot at the edge). ``waits`` (global step -> SLM wait [s]) and ``pinned``
    (the walk's own index -> foothold x [m]) and ``soft_cells`` as in :func:`plan_steps`."""
    span = span_at(commands, k0)
    if span.k1 == k0:
        raise PlanError(f"step {k0}: a swing needs a walking step before it (to the gap's "
                        "edge) and the robot does not stand there")
    cmds = local_commands(commands, span)
    pins = dict(pinned or {})
    p = params
    if k0 > 0 and commands[k0 - 1].p is Mode.PM:
        start = treads[cmds[0].from_tread]
        rear, front = landing_feet(start)
        if cmds[0].p is Mode.SLM:
            # a stop right after the swing: the landing stance is the stop's closed stance
            # (its stance foot, the right, the rear one, the closed left foot the front one)
            if landed is not None:
                front, rear = landed
            pins.setdefault(0, rear)
            pins.setdefault(1, front)
        else:  # the first stance foot, the right, in front
            if landed is not None:
                rear, front = landed
            pins.setdefault(0, front)
            p = dataclasses.replace(params, initial_rear_gap=front - rear)
    # before a swing the front foot stands at the gap's edge: x_K, where the final stop closes
    # the feet, or where a stop right before the swing (a human beyond the gap) closes its
    # free foot; the plan then ends in that stop's hold (end_in_stop)
    end_in_stop = span.swing_after and cmds[-1].p is Mode.SLM
    if span.swing_after and not end_in_stop:
        p = dataclasses.replace(p, final_rest_offset=EDGE_REST_OFFSET)
    prefer = {len(cmds): edge_foothold(treads[cmds[-1].to_tread], p)} if span.swing_after \
        else {}
    plan = plan_steps(cmds, treads, grid, p, local_waits(waits or {}, span), pins, prefer,
                      end_in_stop=end_in_stop, soft_cells=soft_cells)
    return span, plan


def plan_walks(commands: Sequence[StepCommand], treads: Sequence[Tread],
               grid: KeyframeGrid | None = None, params: PlannerParams | None = None,
               waits: Mapping[int, float] | None = None) -> tuple[tuple[WalkSpan, Plan], ...]:
    """Every walk of ``commands`` in order (the swings between and after them are not planned
    here; a sequence may end with a swing onto its last tread, :func:`final_landing`)."""
    grid = grid or KeyframeGrid()
    params = params or PlannerParams()
    out: list[tuple[WalkSpan, Plan]] = []
    k0 = 0
    while k0 < len(commands):
        span, plan = plan_walk(commands, k0, treads, grid, params, waits)
        out.append((span, plan))
        k0 = span.k1 + 1
    return tuple(out)
