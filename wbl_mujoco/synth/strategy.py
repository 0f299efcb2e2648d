"""Strategy extraction: from the GR(1) layers to a deterministic Mealy machine.

With the counter j of the system goal being pursued, the strategy relation (Bloem et al.
2012, Sec. 5) is the union of three kinds of moves, tried in this order per state:

    rho_1: Z & J^s_j              -> Z',          j' = j + 1 (mod #goals)
    rho_2: Y_j[r] \\ Y_j[r-1]      -> Y_j[r-1]',   j' = j   (closer to J^s_j)
    rho_3: X_j[r][i] & !J^e_i     -> X_j[r][i]',  j' = j   (the environment is failing goal i)

Every winning state falls under one of them (each layer state is in cpre of a lower layer or
in the !J^e_i part of its nu X), and every move of each kind exists for every environment
move. The relation is made deterministic symbolically (for each state and env move the least
system value in bit order), restricted to the states reachable from the initial ones, and only
then enumerated.
"""

from __future__ import annotations

import time
from dataclasses import dataclass
from typing import Any

from wbl_mujoco.exceptions import Unrealizable
from wbl_mujoco.synth.automaton import Automaton, State
from wbl_mujoco.synth.fixpoint import cpre
from wbl_mujoco.synth.game import GOAL
from wbl_mujoco.synth.gr1 import Solution


@dataclass(frozen=True)
class ExtractionStats:
    seconds: float
    states: int
    transitions: int


def strategy_relation(sol: Solution) -> Any:
    """The (nondeterministic) strategy over (x, y, j, x', y', j')."""
    game = sol.game
    enc = game.enc
    bdd = enc.bdd
    z = sol.winning
    n = len(game.sys_goals)
    rel = bdd.false
    for j in range(n):
        here = enc.index_cube(GOAL, j)
        stay = enc.index_cube(GOAL, j, nxt=True)
        advance = enc.index_cube(GOAL, (j + 1) % n, nxt=True)
        covered = z & game.sys_goals[j]
        moves = covered & game.rho_s & enc.primed(z) & advance
        ys = sol.y_layers[j]
        xs = sol.x_layers[j]
        for r in range(1, len(ys)):
            if covered == z:
                break
            layer = ys[r] & ~ys[r - 1] & ~covered
            if layer == bdd.false:
                continue
            p2 = layer & cpre(game, ys[r - 1])
            moves = moves | (p2 & game.rho_s & enc.primed(ys[r - 1]) & stay)
            covered = covered | p2
        for r in range(len(ys)):
            if covered == z:
                break
            below = ys[r - 1] if r > 0 else bdd.false
            for i, je in enumerate(game.env_goals):
                p3 = ys[r] & ~below & xs[r][i] & ~je & ~covered
                if p3 == bdd.false:
                    continue
                moves = moves | (p3 & game.rho_s & enc.primed(xs[r][i]) & stay)
                covered = covered | p3
        if covered != z:  # a bug in the layers, not a user error
            raise RuntimeError(f"strategy layers do not cover the winning set for goal {j}")
        rel = rel | (here & moves)
    return rel & game.rho_e


def determinize(bdd: Any, rel: Any, bits: tuple[str, ...]) -> Any:
    """Keep, for every assignment of the other variables, the least value of ``bits``
    (lexicographic, first bit most significant) among those rel allows."""
    for k, b in enumerate(bits):
        later = bits[k + 1 :]
        zero_possible = bdd.exist(later, rel & ~bdd.var(b)) if later else rel & ~bdd.var(b)
        zero_possible = bdd.exist([b], zero_possible)
        rel = rel & (~bdd.var(b) | ~zero_possible)
    return rel


def extract(sol: Solution) -> tuple[Automaton, ExtractionStats]:
    """The Mealy machine of a realizable solution, restricted to reachable states."""
    if not sol.realizable:
        raise Unrealizable("no strategy exists (see the diagnosis)")
    t0 = time.perf_counter()
    game = sol.game
    enc = game.enc
    bdd = enc.bdd
    goal_bits = enc.bits[GOAL]
    goal_next = tuple(b + "'" for b in goal_bits)
    rel = determinize(bdd, strategy_relation(sol), enc.sys_next + goal_next)

    init = game.theta_e & game.theta_s & sol.winning & enc.index_cube(GOAL, 0)
    init = determinize(bdd, init, enc.sys_bits)

    current = enc.all_bits + goal_bits
    reach = init
    frontier = init
    while frontier != bdd.false:
        img = enc.unprimed(bdd.exist(current, frontier & rel))
        frontier = img & ~reach
        reach = reach | frontier

    names = [v.name for v in enc.spec.variables.values()]
    states: list[State] = []
    index: dict[tuple, int] = {}
    found = []
    for bits in bdd.pick_iter(reach, care_vars=set(current)):
        val = enc.decode(bits, names)
        goal = int(enc.decode(bits, [GOAL])[GOAL])
        found.append(((*val.values(), goal), val, goal))
    # numbered in value order: pick_iter's order follows the BDD's variable order, which
    # dynamic reordering (over Python sets of names) changes with the hash seed
    for key, val, goal in sorted(found, key=lambda f: tuple(map(str, f[0]))):
        index[key] = len(states)
        states.append(State(len(states), val, goal))
    initial = sorted(
        index[(*enc.decode(b, names).values(), 0)]
        for b in bdd.pick_iter(init, care_vars=set(current))
    )
    successors: list[list[int]] = [[] for _ in states]
    all_vars = set(current) | {b + "'" for b in current}
    for bits in bdd.pick_iter(reach & rel, care_vars=all_vars):
        a = index[(*enc.decode(bits, names).values(), int(enc.decode(bits, [GOAL])[GOAL]))]
        nv = enc.decode(bits, names, nxt=True)
        b = index[(*nv.values(), int(enc.decode(bits, [GOAL], nxt=True)[GOAL]))]
        successors[a].append(b)
    for s in successors:
        s.sort()
    aut = Automaton(enc.spec.name, list(enc.spec.variables.values()), states, initial,
                    successors, list(game.sys_goal_labels))
    stats = ExtractionStats(time.perf_counter() - t0, len(states), aut.n_transitions)
    return aut, stats
