"""Why a GR(1) spec is unrealizable, in the spec's own names.

Three findings, each with example states and environment moves:

1. the environment initial values from which no system initial values win;
2. safety: states from which the environment forces a step where every system answer breaks
   a system safety clause (the attractor of the dead ends, mu W. dead | cpre_env(W)), with the
   clauses each answer breaks;
3. liveness: for each system goal J^s_j, the losing states from which the environment can keep
   the play out of J^s_j forever (nu W. !J^s_j & cpre_env(W)), with a move that does it.
"""

from __future__ import annotations

import itertools
from collections.abc import Mapping
from typing import Any

from wbl_mujoco.spec.variables import Value
from wbl_mujoco.synth.fixpoint import attractor_env, trap_env
from wbl_mujoco.synth.gr1 import Solution


def _fmt(val: Mapping[str, Value]) -> str:
    return "{" + ", ".join(f"{k}={v}" for k, v in val.items()) + "}"


def _examples(sol: Solution, u: Any, names: list[str], bits: tuple[str, ...],
              limit: int, nxt: bool = False) -> list[dict[str, Value]]:
    enc = sol.game.enc
    out = []
    for b in itertools.islice(enc.bdd.pick_iter(u, care_vars=set(bits)), limit):
        out.append(enc.decode(b, names, nxt=nxt))
    return out


def diagnose(sol: Solution, limit: int = 3) -> str:
    """A multi-line explanation of why ``sol`` is not realizable ("" when it is)."""
    if sol.realizable:
        return ""
    game = sol.game
    enc = game.enc
    bdd = enc.bdd
    spec = enc.spec
    env_names = [v.name for v in spec.env_vars]
    sys_names = [v.name for v in spec.sys_vars]
    all_names = env_names + sys_names
    lines = []
    bad_init = _examples(sol, sol.losing_init, env_names, enc.env_bits, limit)
    lines.append(
        "no winning system initial values for environment initial values "
        + ", ".join(_fmt(v) for v in bad_init)
        + (" ..." if len(bad_init) == limit else "")
    )
    # Examples are drawn from the states a legal play can reach, so that they read sensibly.
    init = game.theta_e & game.theta_s
    legal = init
    while True:
        post = enc.unprimed(bdd.exist(enc.all_bits, legal & game.rho_e & game.rho_s))
        new = legal | post
        if new == legal:
            break
        legal = new
    losing = game.states & ~sol.winning & legal

    # 2. Safety: dead ends and the environment's attractor to them.
    can_move = game.exists_sys_move(bdd.true)
    dead_moves = game.rho_e & ~can_move & game.states
    dead = bdd.exist(enc.env_next, dead_moves)
    if dead != bdd.false:
        attr = attractor_env(game, dead)
        for b in itertools.islice(bdd.pick_iter(dead_moves & legal, care_vars=set(enc.all_bits)
                                                | set(enc.env_next)), 1):
            cur = enc.decode(b, all_names)
            env_next = enc.decode(b, env_names, nxt=True)
            answers = []
            domains = [spec.variables[n].domain.values for n in sys_names]
            for combo in itertools.islice(itertools.product(*domains), 6):
                nxt = {**env_next, **dict(zip(sys_names, combo, strict=True))}
                broken = spec.violations("sys_safety", cur, nxt)
                answers.append(f"{_fmt(dict(zip(sys_names, combo, strict=True)))} breaks "
                               f"{', '.join(broken)}")
            lines.append(
                f"safety: from {_fmt(cur)} the environment move {_fmt(env_next)} leaves the "
                f"system no legal answer ({'; '.join(answers)})"
            )
        reach = _examples(sol, attr & losing, all_names, enc.all_bits, limit)
        if reach:
            lines.append("the environment can force such a dead end from "
                         + ", ".join(_fmt(v) for v in reach))

    # 3. Liveness: keep the play away from a system goal forever.
    for j, (goal, label) in enumerate(zip(game.sys_goals, game.sys_goal_labels, strict=True)):
        avoid = trap_env(game, ~goal & game.states & ~sol.winning) & legal
        if avoid == bdd.false:
            continue
        text = spec.sys_liveness[j].text if j < len(spec.sys_liveness) else label
        ex = _examples(sol, avoid, all_names, enc.all_bits, limit)
        keep = game.rho_e & ~game.exists_sys_move(enc.primed(~avoid & game.states))
        move = ""
        for b in itertools.islice(bdd.pick_iter(keep & avoid, care_vars=set(enc.all_bits)
                                                | set(enc.env_next)), 1):
            move = (f"; e.g. from {_fmt(enc.decode(b, all_names))} the environment plays "
                    f"{_fmt(enc.decode(b, env_names, nxt=True))} and can repeat such moves")
        lines.append(
            f"liveness: the environment can keep the play out of system goal {label} "
            f"({text}) forever from " + ", ".join(_fmt(v) for v in ex) + move
        )
    if len(lines) == 1:
        lines.append("the environment wins by alternating its liveness goals; losing states "
                     "include " + ", ".join(_fmt(v) for v in _examples(
                         sol, losing, all_names, enc.all_bits, limit)))
    return "\n".join(lines)
