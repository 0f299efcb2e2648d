"""Seeded random small GR(1) specs for cross-checking the solver (tests only)."""

from __future__ import annotations

import random

from wbl_mujoco.spec.formula import FALSE, TRUE, And, Atom, Formula, Iff, Implies, Not, Or
from wbl_mujoco.spec.gr1 import GR1Spec
from wbl_mujoco.spec.variables import Domain, Owner, Variable


def _atom(rng: random.Random, variables: list[Variable], allow_next: set[str]) -> Formula:
    v = rng.choice(variables)
    nxt = v.name in allow_next and rng.random() < 0.6
    if v.domain.kind == "bool":
        return Atom(v.name, "=", rng.random() < 0.5, nxt)
    op = rng.choice(["=", "!=", "<", ">="])
    return Atom(v.name, op, rng.choice(v.domain.values), nxt)


def _formula(rng: random.Random, variables: list[Variable], allow_next: set[str],
             depth: int) -> Formula:
    if depth == 0 or rng.random() < 0.3:
        r = rng.random()
        if r < 0.03:
            return TRUE if rng.random() < 0.5 else FALSE
        return _atom(rng, variables, allow_next)
    k = rng.random()
    a = _formula(rng, variables, allow_next, depth - 1)
    if k < 0.15:
        return Not(a)
    b = _formula(rng, variables, allow_next, depth - 1)
    if k < 0.45:
        return Or((a, b))
    if k < 0.65:
        return And((a, b))
    if k < 0.9:
        return Implies(a, b)
    return Iff(a, b)


def random_spec(seed: int) -> GR1Spec:
    """A spec of 1-2 env and 1-2 sys variables (booleans or 0..2 integers), few clauses."""
    rng = random.Random(seed)
    spec = GR1Spec(name=f"random{seed}")
    for owner, prefix in ((Owner.ENV, "x"), (Owner.SYS, "y")):
        for i in range(rng.randint(1, 2)):
            dom = Domain.boolean() if rng.random() < 0.7 else Domain.integers(0, 2)
            spec.declare(Variable(f"{prefix}{i}", owner, dom))
    env = spec.env_vars
    sys_ = spec.sys_vars
    both = env + sys_
    env_names = {v.name for v in env}
    all_names = {v.name for v in both}
    if rng.random() < 0.5:
        spec.add("env_init", "ENVINIT", _formula(rng, env, set(), 1))
    if rng.random() < 0.5:
        spec.add("sys_init", "SYSINIT", _formula(rng, sys_, set(), 1))
    for k in range(rng.randint(0, 2)):
        spec.add("env_safety", f"ENVTRANS[{k + 1}]", _formula(rng, both, env_names, 2))
    for k in range(rng.randint(1, 3)):
        spec.add("sys_safety", f"SYSTRANS[{k + 1}]", _formula(rng, both, all_names, 2))
    for k in range(rng.randint(0, 2)):
        spec.add("env_liveness", f"ENVGOAL[{k + 1}]", _formula(rng, both, set(), 1))
    for k in range(rng.randint(0, 2)):
        spec.add("sys_liveness", f"SYSGOAL[{k + 1}]", _formula(rng, both, set(), 1))
    return spec


def arbiter_spc(n: int) -> str:
    """The N-client arbiter of Piterman, Pnueli & Sa'ar (VMCAI 2006), in gr1c syntax.

    Clients raise request r_i and keep it until granted; the arbiter grants g_i with mutual
    exclusion, keeps a grant while the request stays, and must answer every request.
    """
    rs = [f"r{i}" for i in range(1, n + 1)]
    gs = [f"g{i}" for i in range(1, n + 1)]
    env_trans = [f"[](({r} != {g}) -> ({r}' <-> {r}))".replace(" != ", " <-> !")
                 for r, g in zip(rs, gs, strict=True)]
    # r_i keeps its value while the request is pending or the grant still held
    env_trans = [f"[]((({r} & !{g}) | (!{r} & {g})) -> ({r}' <-> {r}))"
                 for r, g in zip(rs, gs, strict=True)]
    env_goal = [f"[]<>!({r} & {g})" for r, g in zip(rs, gs, strict=True)]
    mutex = [f"[](!{a}' | !{b}')" for i, a in enumerate(gs) for b in gs[i + 1 :]]
    hold = [f"[]((({r} & {g}) | (!{r} & !{g})) -> ({g}' <-> {g}))"
            for r, g in zip(rs, gs, strict=True)]
    sys_goal = [f"[]<>(({r} & {g}) | (!{r} & !{g}))" for r, g in zip(rs, gs, strict=True)]
    return "\n".join([
        f"ENV: {' '.join(rs)};",
        f"SYS: {' '.join(gs)};",
        f"ENVINIT: {' & '.join('!' + r for r in rs)};",
        "ENVTRANS: " + "\n & ".join(env_trans) + ";",
        "ENVGOAL: " + "\n & ".join(env_goal) + ";",
        f"SYSINIT: {' & '.join('!' + g for g in gs)};",
        "SYSTRANS: " + "\n & ".join(mutex + hold) + ";",
        "SYSGOAL: " + "\n & ".join(sys_goal) + ";",
        "",
    ])


def lift_spc(n: int) -> str:
    """The N-floor lift controller of Piterman, Pnueli & Sa'ar (2006), in gr1c syntax.

    Buttons b_i stay pressed until the lift is at floor i; the lift is on exactly one floor,
    moves one floor at a time, leaves the first floor only on a request, and serves all.
    """
    bs = [f"b{i}" for i in range(1, n + 1)]
    fs = [f"f{i}" for i in range(1, n + 1)]
    env_trans = [f"[](({b} & {f}) -> !{b}') & []((({b} & !{f}) -> {b}'))"
                 for b, f in zip(bs, fs, strict=True)]
    one_floor = [f"[](!({a}' & {b}'))" for i, a in enumerate(fs) for b in fs[i + 1 :]]
    some_floor = ["[](" + " | ".join(f + "'" for f in fs) + ")"]
    step = []
    for i, f in enumerate(fs):
        near = [fs[k] + "'" for k in (i - 1, i, i + 1) if 0 <= k < n]
        step.append(f"[]({f} -> ({' | '.join(near)}))")
    any_b = " | ".join(bs)
    up = [f"[](({fs[i]} & {fs[i + 1]}') -> ({any_b}))" for i in range(n - 1)]
    goals = [f"[]<>({b} -> {f})" for b, f in zip(bs, fs, strict=True)]
    goals.append(f"[]<>({fs[0]} | {any_b})")
    return "\n".join([
        f"ENV: {' '.join(bs)};",
        f"SYS: {' '.join(fs)};",
        f"ENVINIT: {' & '.join('!' + b for b in bs)};",
        "ENVTRANS: " + "\n & ".join(env_trans) + ";",
        "ENVGOAL:;",
        f"SYSINIT: {fs[0]} & {' & '.join('!' + f for f in fs[1:])};",
        "SYSTRANS: " + "\n & ".join(one_floor + some_floor + step + up) + ";",
        "SYSGOAL: " + "\n & ".join(goals) + ";",
        "",
    ])


def valuations(spec: GR1Spec, owner: Owner | None = None) -> list[dict]:
    """Every valuation of the spec's variables (of one owner when given)."""
    import itertools

    vs = [v for v in spec.variables.values() if owner is None or v.owner is owner]
    return [dict(zip([v.name for v in vs], combo, strict=True))
            for combo in itertools.product(*(v.domain.values for v in vs))]


def env_never_deadlocks(spec: GR1Spec) -> bool:
    """True when the environment has a legal move from every state (gr1py 0.3.1 crashes on
    environment dead ends, so the cross-check keeps to specs without them)."""
    from wbl_mujoco.spec.formula import evaluate

    env_next = valuations(spec, Owner.ENV)
    for cur in valuations(spec):
        if not any(all(evaluate(c.formula, cur, nx) for c in spec.env_safety) for nx in env_next):
            return False
    return True


def cross_check_specs(count: int, start: int = 0) -> list[GR1Spec]:
    """The first ``count`` random specs (from seed ``start``) without environment dead ends."""
    out = []
    seed = start
    while len(out) < count:
        s = random_spec(seed)
        if env_never_deadlocks(s):
            out.append(s)
        seed += 1
    return out
