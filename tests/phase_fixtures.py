"""Treads and step commands built by hand for the phase-space planner tests."""

from __future__ import annotations

from wbl_mujoco.phase_space.commands import DEFAULT_ACTION, StepCommand
from wbl_mujoco.spec.vocabulary import MODE_OF_ACTION, EnvAction, Keyframe
from wbl_mujoco.world.scenario import Tread

E = EnvAction
STOP, SWING = Keyframe(special="stop"), Keyframe(special="swing")


def make_treads(spec: list[tuple]) -> list[Tread]:
    """spec: (rise, length, crack, human_s) per tread; tread 0 is centred on x = 0. A cracked
    tread keeps the height of the tread before it; the next rise is measured from there."""
    out, x, z = [], None, 0.0
    for i, (rise, length, crack, human) in enumerate(spec):
        x = -length / 2.0 if x is None else x
        z = z if crack else z + rise
        out.append(Tread(i, rise, length, crack, human, x, z))
        x += length
    return out


def cmd(k: int, e: EnvAction, q: Keyframe, frm: int, to: int) -> StepCommand:
    s = DEFAULT_ACTION[e]
    return StepCommand(k, e, q, s, MODE_OF_ACTION[s], frm, to)


def mixed() -> tuple[list[Tread], list[StepCommand]]:
    """Moderate and huge stairs, a flat stretch and one human (tread 9): a walk with every
    walking mode (PIPM, MMCM on the huge rises, SLM for the human), no swing."""
    treads = make_treads([
        (0.0, 0.6, False, None), (0.05, 0.6, False, None), (0.08, 0.6, False, None),
        (0.15, 0.6, False, None), (0.05, 0.6, False, None), (0.0, 0.6, False, None),
        (-0.06, 0.6, False, None), (-0.15, 0.7, False, None), (0.04, 0.6, False, None),
        (0.0, 0.6, False, 2.0), (0.06, 0.6, False, None), (0.0, 0.5, False, None),
        (-0.03, 0.6, False, None),
    ])
    q = Keyframe
    steps = [
        (E.MU, q(1, 1), 0, 1), (E.MU, q(1, 1), 1, 2), (E.HU, q(0, 1), 2, 3),
        (E.MU, q(0, 1), 3, 4), (E.MU, q(1, 1), 4, 5), (E.MD, q(1, 1), 5, 6),
        (E.HD, q(1, 2), 6, 7), (E.MU, q(1, 1), 7, 8), (E.HA, STOP, 8, 8),
        (E.MU, q(2, 1), 8, 9), (E.MU, q(2, 1), 9, 10), (E.MU, q(2, 0), 10, 11),
        (E.MD, q(2, 1), 11, 12),
    ]
    return treads, [cmd(k, *s) for k, s in enumerate(steps)]


def cracked() -> tuple[list[Tread], list[StepCommand]]:
    """Flat treads with a gap (tread 2) and the swing over it (step 1, PM)."""
    treads = make_treads([(0.0, 0.6, False, None), (0.0, 0.6, False, None),
                          (0.0, 0.6, True, None), (0.0, 0.6, False, None),
                          (0.0, 0.6, False, None)])
    steps = [(E.MU, Keyframe(1, 1), 0, 1), (E.SC, SWING, 1, 3), (E.MU, Keyframe(1, 1), 3, 4)]
    return treads, [cmd(k, *s) for k, s in enumerate(steps)]


def flat(n: int = 6, v: int = 1) -> tuple[list[Tread], list[StepCommand]]:
    treads = make_treads([(0.0, 0.6, False, None)] * (n + 1))
    return treads, [cmd(k, E.MU, Keyframe(v, 1), k, k + 1) for k in range(n)]


def cracked_stop(human_s: float = 2.0) -> tuple[list[Tread], list[StepCommand]]:
    """Flat treads with a gap (tread 2), the swing over it (step 1, PM) and a human right after
    it (on tread 4, for ``human_s``): the walk after the swing starts with the stop (step 2)."""
    treads = make_treads([(0.0, 0.6, False, None), (0.0, 0.6, False, None),
                          (0.0, 0.6, True, None), (0.05, 0.6, False, None),
                          (0.0, 0.6, False, human_s), (0.0, 0.6, False, None)])
    steps = [(E.MU, Keyframe(1, 1), 0, 1), (E.SC, SWING, 1, 3), (E.HA, STOP, 3, 3),
             (E.MU, Keyframe(1, 1), 3, 4), (E.MU, Keyframe(1, 1), 4, 5)]
    return treads, [cmd(k, *s) for k, s in enumerate(steps)]


def stop_before_swing(human_s: float = 2.0) -> tuple[list[Tread], list[StepCommand]]:
    """Flat treads with a gap (tread 3) and a human beyond it (on tread 4, for ``human_s``):
    two steps to tread 2, the stop there (step 2), the swing over the gap (step 3) onto the
    human's tread, two steps on. The walk before the swing ends with the stop."""
    treads = make_treads([(0.0, 0.6, False, None), (0.0, 0.6, False, None),
                          (0.05, 0.6, False, None), (0.0, 0.6, True, None),
                          (0.0, 0.6, False, human_s), (0.0, 0.6, False, None),
                          (0.0, 0.6, False, None)])
    steps = [(E.MU, Keyframe(1, 1), 0, 1), (E.MU, Keyframe(1, 1), 1, 2), (E.HA, STOP, 2, 2),
             (E.SC, SWING, 2, 4), (E.MU, Keyframe(1, 1), 4, 5), (E.MU, Keyframe(1, 1), 5, 6)]
    return treads, [cmd(k, *s) for k, s in enumerate(steps)]
