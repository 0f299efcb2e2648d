"""From treads to the discrete steps of the game (DESIGN.md section 5 "Steps and treads").

Step k is one move (e_k, q_k) of the environment:

- a normal step lands the swing foot on the next tread; e_k is the rise class of that tread
  (|rise| < 0.10 m moderate, 0.10..0.20 m huge, rise >= 0 up, so flat is ``mu``) and q_k's
  step-length level is the level whose cell T^-1 holds the tread's length;
- before a tread with a human: a stop step (e = ha, q = stop) that stays on the current tread,
  then the step onto the human's tread;
- a cracked tread is never stepped on: one swing step (e = sc, q = swing) from the tread before
  the gap onto the tread after it.

The apex-velocity level of a normal step is not visible in the terrain. It is chosen
deterministically: the admissible level closest to the previous normal step's level (keeping it
first, in a tie the higher), starting at the nominal level N//2. Admissibility of every move is
decided by the WBL spec's environment clauses (:mod:`wbl_mujoco.world.admissible`); a sequence
with no admissible choice raises :class:`ScenarioError` naming the tread and the clause.
"""

from __future__ import annotations

from dataclasses import dataclass

from wbl_mujoco.phase_space.keyframes import KeyframeGrid
from wbl_mujoco.spec.vocabulary import STOP, SWING, EnvAction, Keyframe
from wbl_mujoco.world.admissible import env_violations
from wbl_mujoco.world.parse import fail
from wbl_mujoco.world.scenario import HUGE_RISE, Scenario


@dataclass(frozen=True)
class IntendedStep:
    """One discrete step of a scenario.

    Attributes:
        k: step index (0 = the first step, from the start tread).
        e: environment action of the step.
        q: keyframe of the step.
        from_tread: index of the tread the robot stands on when the step starts.
        to_tread: index of the tread it stands on when the step ends (== from_tread for a stop).
        tread: the tread that causes the step (the landing tread; the human's tread for a
            stop; the cracked tread for a swing).
    """

    k: int
    e: EnvAction
    q: Keyframe
    from_tread: int
    to_tread: int
    tread: int


def rise_class(rise: float) -> EnvAction:
    """Environment action of a normal tread with height change ``rise`` [m] (+ up)."""
    huge = abs(rise) >= HUGE_RISE
    if rise >= 0.0:
        return EnvAction.HU if huge else EnvAction.MU
    return EnvAction.HD if huge else EnvAction.MD


def _velocity_order(v_prev: int, n: int) -> list[int]:
    """Levels sorted by distance from v_prev, ties to the higher level."""
    return sorted(range(n), key=lambda v: (abs(v - v_prev), -v))


def choose_keyframe(
    prev: tuple[EnvAction, Keyframe] | None, e: EnvAction, level: int, v_prev: int, n: int
) -> Keyframe | None:
    """The normal keyframe (v, level) of a step with action ``e`` after ``prev``: the admissible
    apex-velocity level closest to ``v_prev`` (keep first, ties to the higher); the first step
    (``prev`` None) takes ``v_prev`` itself. None when no level is admissible."""
    order = [v_prev] if prev is None else _velocity_order(v_prev, n)
    for v in order:
        q = Keyframe(v, level)
        if not env_violations(prev, (e, q), n):
            return q
    return None


def intended_steps(scenario: Scenario, grid: KeyframeGrid) -> tuple[IntendedStep, ...]:
    """The step sequence the scenario asks for, each move admissible for the environment."""
    treads = scenario.treads
    src = scenario.source
    n = grid.n
    steps: list[IntendedStep] = []
    prev: tuple[EnvAction, Keyframe] | None = None
    v_prev = grid.nominal.v or 0
    cur = 0
    j = 1

    def add(e: EnvAction, q: Keyframe, to: int, tread: int) -> None:
        nonlocal prev
        bad = env_violations(prev, (e, q), n)
        if bad:
            before = "as the first step" if prev is None else f"after (e={prev[0]}, q={prev[1]})"
            raise fail(src, f"tread {tread}", bad[0],
                       f"step {len(steps)} (e={e}, q={q}, tread {cur} -> {to}) {before} breaks "
                       f"the environment assumption {', '.join(bad)}")
        steps.append(IntendedStep(len(steps), e, q, cur, to, tread))
        prev = (e, q)

    while j < len(treads):
        landing = j + 1 if treads[j].crack else j
        if treads[landing].human_s is not None:
            add(EnvAction.HA, Keyframe(special=STOP), cur, landing)
        if treads[j].crack:
            add(EnvAction.SC, Keyframe(special=SWING), landing, j)
        else:
            t = treads[landing]
            e = rise_class(t.rise)
            level = grid.level_of_step_length(t.length)
            if level is None:
                raise fail(src, f"tread {landing}.length", "range",
                           f"length {t.length:g} m is outside every step-length cell")
            chosen = choose_keyframe(prev, e, level, v_prev, n)
            # no admissible level: add() raises with the preferred candidate's clauses
            q = chosen if chosen is not None else Keyframe(v_prev, level)
            add(e, q, landing, landing)
            v_prev = q.v if q.v is not None else v_prev
        cur = landing
        j = landing + 1
    return tuple(steps)
