"""An explicit-state model checker for extracted strategies (tests only).

Independent of the BDD code path: it evaluates the spec's formulas with the explicit
semantics of :func:`wbl_mujoco.spec.formula.evaluate` on the automaton's states.
"""

from __future__ import annotations

from _random_specs import valuations

from wbl_mujoco.spec.formula import evaluate
from wbl_mujoco.spec.gr1 import GR1Spec
from wbl_mujoco.spec.variables import Owner
from wbl_mujoco.synth.automaton import Automaton


def _holds(clauses, cur, nxt=None) -> bool:
    return all(evaluate(c.formula, cur, nxt) for c in clauses)


def _sccs(nodes: list[int], succ: dict[int, list[int]]) -> list[list[int]]:
    """Tarjan's strongly connected components (iterative)."""
    index: dict[int, int] = {}
    low: dict[int, int] = {}
    on: set[int] = set()
    stack: list[int] = []
    out: list[list[int]] = []
    counter = 0
    for root in nodes:
        if root in index:
            continue
        work = [(root, iter(succ[root]))]
        index[root] = low[root] = counter
        counter += 1
        stack.append(root)
        on.add(root)
        while work:
            v, it = work[-1]
            advanced = False
            for w in it:
                if w not in index:
                    index[w] = low[w] = counter
                    counter += 1
                    stack.append(w)
                    on.add(w)
                    work.append((w, iter(succ[w])))
                    advanced = True
                    break
                if w in on:
                    low[v] = min(low[v], index[w])
            if advanced:
                continue
            work.pop()
            if work:
                low[work[-1][0]] = min(low[work[-1][0]], low[v])
            if low[v] == index[v]:
                comp = []
                while True:
                    w = stack.pop()
                    on.discard(w)
                    comp.append(w)
                    if w == v:
                        break
                out.append(comp)
    return out


def check_strategy(spec: GR1Spec, aut: Automaton) -> list[str]:
    """Problems found, [] when the automaton implements the spec."""
    problems: list[str] = []
    env = [v.name for v in spec.env_vars]
    states = aut.states
    env_key = lambda val: tuple(val[n] for n in env)  # noqa: E731

    # Initial states: one for every env initial valuation, each satisfying both inits.
    init_keys = {env_key(states[i].valuation) for i in aut.initial}
    for x in valuations(spec, Owner.ENV):
        if _holds(spec.env_init, x) and env_key(x) not in init_keys:
            problems.append(f"no initial state for env init {x}")
    for i in aut.initial:
        v = states[i].valuation
        if not (_holds(spec.env_init, v) and _holds(spec.sys_init, v)):
            problems.append(f"initial state {i} {v} breaks an init clause")

    env_moves = valuations(spec, Owner.ENV)
    for s in states:
        succ_keys = {}
        for t in aut.successors[s.id]:
            tv = states[t].valuation
            if not _holds(spec.env_safety, s.valuation, tv):
                problems.append(f"transition {s.id}->{t} follows an illegal env move")
            for c in spec.sys_safety:
                if not evaluate(c.formula, s.valuation, tv):
                    problems.append(f"transition {s.id}->{t} breaks {c.label}: {c.formula}")
            succ_keys[env_key(tv)] = t
        for x in env_moves:
            if _holds(spec.env_safety, s.valuation, x) and env_key(x) not in succ_keys:
                problems.append(f"state {s.id} has no answer to env move {x}")

    # Liveness: no cycle avoiding a sys goal on which every env goal holds somewhere.
    sys_goals = spec.sys_liveness
    env_goals = spec.env_liveness
    for j, g in enumerate(sys_goals):
        keep = [s.id for s in states if not evaluate(g.formula, s.valuation)]
        keep_set = set(keep)
        succ = {i: [t for t in aut.successors[i] if t in keep_set] for i in keep}
        for comp in _sccs(keep, succ):
            cyclic = len(comp) > 1 or comp[0] in succ[comp[0]]
            if not cyclic:
                continue
            fair = all(any(evaluate(e.formula, states[i].valuation) for i in comp)
                       for e in env_goals)
            if fair:
                problems.append(f"an env-fair cycle through states {sorted(comp)[:8]} never "
                                f"visits sys goal {j} ({g.label})")
    return problems
