"""What the robot perceives ahead: sensed environment moves (e, q) with the treads they join.

The environment's move of step k (paper Section IV) is the pair (e_k, q_k). The robot senses e_k
with :class:`~wbl_mujoco.world.sensing.TerrainSensor` (ray casts on the MuJoCo scene: rise class,
gap, human) and q_k as the keyframe the sensed terrain asks for: the step-length level whose
cell holds the sensed landing-tread length, and the apex-velocity level by the environment's
rule of :func:`wbl_mujoco.world.steps.choose_keyframe` (the level is not visible in the terrain).

:func:`sense_ahead` chains the sensor from a stance tread over the treads it can see, one step
per landing tread, as a depth sensor that has the staircase in view would. A human over a
landing tread gives a stop move (e = ha) before the step onto that tread; a gap gives a swing
(e = sc) onto the tread after it.

The tread indices of a move come from matching the sensed landing x against the scene's tread
map (the planner plans on the map; sensing decides the moves).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import mujoco

from wbl_mujoco.phase_space.keyframes import KeyframeGrid
from wbl_mujoco.spec.vocabulary import STOP, SWING, EnvAction, Keyframe
from wbl_mujoco.world.scenario import Tread
from wbl_mujoco.world.sensing import SensedStep, TerrainSensor
from wbl_mujoco.world.steps import choose_keyframe


@dataclass(frozen=True)
class Move:
    """One sensed environment move and the treads of its step.

    Attributes:
        e, q: the environment action and keyframe.
        from_tread, to_tread: tread indices of the stance at the step's start and its end.
    """

    e: EnvAction
    q: Keyframe
    from_tread: int
    to_tread: int


def tread_at(treads: Sequence[Tread], x: float) -> int | None:
    """Index of the tread whose x extent holds ``x`` [m], None over a gap or past the end."""
    for i, t in enumerate(treads):
        if t.x_start - 1e-6 <= x <= t.x_end + 1e-6:
            return i
    return None


@dataclass
class KeyframeRule:
    """The environment's apex-velocity level memory across normal steps (see module doc).

    Attributes:
        prev: the previous move (e, q), None before the first.
        v_prev: apex-velocity level of the last normal step.
    """

    grid: KeyframeGrid
    prev: tuple[EnvAction, Keyframe] | None = None
    v_prev: int = -1

    def __post_init__(self) -> None:
        if self.v_prev < 0:
            self.v_prev = self.grid.nominal.v or 0

    def copy(self) -> KeyframeRule:
        return KeyframeRule(self.grid, self.prev, self.v_prev)

    def keyframe(self, e: EnvAction, step_length: float) -> Keyframe | None:
        """q for a move with action ``e`` onto a landing tread ``step_length`` [m] long; None
        when no keyframe fits (length outside every cell, or no admissible level)."""
        if e is EnvAction.SC:
            return Keyframe(special=SWING)
        if e is EnvAction.HA:
            return Keyframe(special=STOP)
        level = self.grid.level_of_step_length(step_length)
        if level is None:
            return None
        return choose_keyframe(self.prev, e, level, self.v_prev, self.grid.n)

    def advance(self, e: EnvAction, q: Keyframe) -> None:
        self.prev = (e, q)
        if q.v is not None:
            self.v_prev = q.v


def sensed_move(sensed: SensedStep, from_tread: int, treads: Sequence[Tread],
                rule: KeyframeRule) -> Move | None:
    """The move for one sensing from the stance tread ``from_tread``; None when nothing fits
    (no keyframe, or the landing matches no tread of the map)."""
    landing = tread_at(treads, 0.5 * (sensed.landing_x_start + sensed.landing_x_end))
    if landing is None:
        return None
    e = sensed.e
    to = from_tread if e is EnvAction.HA else landing
    q = rule.keyframe(e, sensed.step_length)
    return None if q is None else Move(e, q, from_tread, to)


def sense_ahead(sensor: TerrainSensor, data: mujoco.MjData, treads: Sequence[Tread],
                from_tread: int, rule: KeyframeRule, first: Move | None = None,
                max_moves: int = 64) -> list[Move]:
    """Moves from ``from_tread`` on as far as the sensor sees (``rule`` is advanced on a copy).

    ``first``, when given, is the move already decided for the first step; the chain then
    continues from its end. At most ``max_moves`` moves, and more while the last one is a swing
    or a stop. A stop move is followed by the step onto the human's tread as the
    terrain asks for it (the human is expected to leave: assumption S4, GF !ha).
    """
    rule = rule.copy()
    out: list[Move] = []
    cur = from_tread
    if first is not None:
        out.append(first)
        rule.advance(first.e, first.q)
        cur = first.to_tread
        if first.e is EnvAction.HA:
            sensed = sensor.sense(data, treads[cur].x_center, treads[cur].height)
            if sensed is None:
                return out
            move = _terrain_move(sensed, cur, treads, rule)
            if move is None:
                return out
            out.append(move)
            rule.advance(move.e, move.q)
            cur = move.to_tread
    # a swing or a stop is never the last move planned: the planner ends a plan on a normal
    # step (a swing needs the step after its landing, a stop the relaunch)
    while len(out) < max_moves or (out and out[-1].e in (EnvAction.SC, EnvAction.HA)):
        sensed = sensor.sense(data, treads[cur].x_center, treads[cur].height)
        if sensed is None:
            break
        move = sensed_move(sensed, cur, treads, rule)
        if move is None:
            break
        out.append(move)
        rule.advance(move.e, move.q)
        if move.e is EnvAction.HA:
            move = _terrain_move(sensed, cur, treads, rule)
            if move is None:
                break
            out.append(move)
            rule.advance(move.e, move.q)
        cur = move.to_tread
    return out


def _terrain_move(sensed: SensedStep, cur: int, treads: Sequence[Tread],
                  rule: KeyframeRule) -> Move | None:
    """The step onto the sensed landing tread with the human ignored."""
    e = sensed.terrain_e
    landing = tread_at(treads, 0.5 * (sensed.landing_x_start + sensed.landing_x_end))
    q = rule.keyframe(e, sensed.step_length)
    if landing is None or q is None:
        return None
    return Move(e, q, cur, landing)
