"""Benchmark: realizability and full strategy extraction for the WBL spec at growing N.

Ours (BDDs on CUDD via dd) against gr1py (enumerative, from the registry) and, where it is
installed in the running Python, TuLiP with the omega solver, on the same spec, pairwise in
one run. Each external solver runs in a subprocess with a time limit.

Install TuLiP + omega into the project venv (optional; TuLiP's build needs old setuptools):

    .venv/bin/pip install "setuptools<70" wheel
    .venv/bin/pip install --no-build-isolation tulip omega

Usage: .venv/bin/python scripts/bench_synthesis.py [--levels 3 5 8 12 16 24 32]
       [--repeat 3] [--timeout 120]
"""

from __future__ import annotations

import argparse
import importlib.util
import json
import statistics
import subprocess
import sys
import time

from wbl_mujoco.spec.formula import And, Atom, Const, Formula, Iff, Implies, Not, Or, VarCompare
from wbl_mujoco.spec.gr1 import GR1Spec
from wbl_mujoco.spec.gr1c import write_gr1c
from wbl_mujoco.spec.wbl import wbl_spec
from wbl_mujoco.synth import extract, solve

GR1PY_SNIPPET = """
import json, sys, time
from gr1py.cli import loads
from gr1py.solve import check_realizable, synthesize
text = sys.stdin.read()
t0 = time.perf_counter(); tsys, et = loads(text); t_build = time.perf_counter() - t0
t0 = time.perf_counter(); ok = check_realizable(tsys, et); t_real = time.perf_counter() - t0
t0 = time.perf_counter(); strat = synthesize(tsys, et); t_syn = time.perf_counter() - t0
n = len(strat.nodes()) if strat is not None else 0
print(json.dumps({"realizable": ok, "real": t_build + t_real, "full": t_build + t_syn,
                  "states": n}))
"""

TULIP_SNIPPET = """
import json, sys, time, io, contextlib, threading
with contextlib.redirect_stdout(io.StringIO()), contextlib.redirect_stderr(io.StringIO()):
    from tulip import spec as tspec, synth
    from tulip.interfaces import omega as tomega
d = json.loads(sys.stdin.read())
for side in ("env_vars", "sys_vars"):  # JSON lists back to (lo, hi): a list is an enum in TuLiP
    d[side] = {k: tuple(v) if isinstance(v, list) else v for k, v in d[side].items()}
def make():
    s = tspec.GRSpec(env_vars=d["env_vars"], sys_vars=d["sys_vars"], env_init=d["env_init"],
                     sys_init=d["sys_init"], env_safety=d["env_safety"],
                     sys_safety=d["sys_safety"], env_prog=d["env_prog"],
                     sys_prog=d["sys_prog"])
    s.moore = False; s.plus_one = False; s.qinit = r"\\A \\E"
    return s
result = {}
def work():
    with contextlib.redirect_stdout(io.StringIO()):
        t0 = time.perf_counter(); ok = synth.is_realizable(make(), solver="omega")
        t_real = time.perf_counter() - t0
        # omega's solve + transducer + enumeration, as synth.synthesize runs them; TuLiP 1.4's
        # later conversion to a MealyMachine rejects out-of-range integers and is left out.
        t0 = time.perf_counter()
        m = tomega.synthesize_enumerated_streett(make()) if ok else None
        t_full = time.perf_counter() - t0
    result.update(realizable=bool(ok), real=t_real, full=t_full,
                  states=m.number_of_nodes() if m is not None else 0,
                  transitions=m.number_of_edges() if m is not None else 0)
# omega parses TuLiP's one conjunction of all clauses recursively: give it a deep stack
sys.setrecursionlimit(1_000_000)
threading.stack_size(1 << 29)
t = threading.Thread(target=work)
t.start(); t.join()
print(json.dumps(result))
"""


def _tulip_formula(f: Formula, spec: GR1Spec) -> str:
    if isinstance(f, Const):
        return "True" if f.value else "False"
    if isinstance(f, Atom):
        kind = spec.variables[f.var].domain.kind
        if kind == "bool":
            s = f.var if (f.op == "=") == bool(f.value) else f"!{f.var}"
        elif kind == "enum":  # as its value index: TuLiP 1.4 fails mapping string strategies
            s = f"{f.var} {f.op} {spec.variables[f.var].domain.index(f.value)}"
        else:
            s = f"{f.var} {f.op} {f.value}"
        return f"X({s})" if f.next else f"({s})"
    if isinstance(f, VarCompare):
        raise NotImplementedError("variable comparisons are not used by the WBL spec")
    if isinstance(f, Not):
        return f"!({_tulip_formula(f.arg, spec)})"
    if isinstance(f, (And, Or)):
        if not f.args:
            return "True" if isinstance(f, And) else "False"
        sep = " & " if isinstance(f, And) else " | "
        return "(" + sep.join(_tulip_formula(a, spec) for a in f.args) + ")"
    if isinstance(f, Implies):
        return f"(({_tulip_formula(f.lhs, spec)}) -> ({_tulip_formula(f.rhs, spec)}))"
    if isinstance(f, Iff):
        return f"(({_tulip_formula(f.lhs, spec)}) <-> ({_tulip_formula(f.rhs, spec)}))"
    raise TypeError(f)


def tulip_payload(spec: GR1Spec) -> dict:
    def dom(v):
        if v.domain.kind == "bool":
            return "boolean"
        if v.domain.kind == "int":
            return [v.domain.values[0], v.domain.values[-1]]
        return [0, v.domain.size - 1]

    out = {
        "env_vars": {v.name: dom(v) for v in spec.env_vars},
        "sys_vars": {v.name: dom(v) for v in spec.sys_vars},
    }
    for ours, theirs in (("env_init", "env_init"), ("sys_init", "sys_init"),
                         ("env_safety", "env_safety"), ("sys_safety", "sys_safety"),
                         ("env_liveness", "env_prog"), ("sys_liveness", "sys_prog")):
        out[theirs] = [_tulip_formula(c.formula, spec) for c in getattr(spec, ours)]
    return out


def run_external(snippet: str, payload: str, timeout: float) -> dict | None:
    try:
        r = subprocess.run([sys.executable, "-c", snippet], input=payload, text=True,
                           capture_output=True, timeout=timeout)
    except subprocess.TimeoutExpired:
        return None
    if r.returncode != 0:
        return {"error": r.stderr.strip().splitlines()[-1] if r.stderr else "failed"}
    return json.loads(r.stdout.strip().splitlines()[-1])


def ours(spec: GR1Spec, repeat: int) -> tuple[float, float, int, int]:
    reals, fulls = [], []
    states = transitions = 0
    for _ in range(repeat):
        t0 = time.perf_counter()
        solve(spec, layers=False)
        reals.append(time.perf_counter() - t0)
        t0 = time.perf_counter()
        aut, st = extract(solve(spec))
        fulls.append(time.perf_counter() - t0)
        states, transitions = st.states, st.transitions
    return statistics.median(reals), statistics.median(fulls), states, transitions


def fmt(x: float | None) -> str:
    return "   timeout" if x is None else f"{x:10.3f}"


def ratio(theirs: dict | None, key: str, mine: float) -> str:
    if theirs is None:
        return "  >limit"
    if "error" in theirs:
        return "   error"
    return f"{theirs[key] / mine:8.1f}x"


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--levels", type=int, nargs="+", default=[3, 5, 8, 12, 16, 24, 32])
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--timeout", type=float, default=120.0)
    ap.add_argument("--gr1py-max-levels", type=int, default=3,
                    help="largest N given to gr1py (it enumerates all state pairs)")
    args = ap.parse_args()
    have_tulip = importlib.util.find_spec("tulip") is not None
    print(f"# median of {args.repeat}; external solvers limited to {args.timeout:.0f} s; "
          f"TuLiP+omega {'installed' if have_tulip else 'not installed (see docstring)'}")
    head = (f"{'N':>3} {'keyfr':>6} {'states':>7} {'trans':>7} | {'ours real':>10} "
            f"{'ours full':>10} | {'gr1py full':>10} {'ratio':>9} | {'tulip real':>10} "
            f"{'tulip full':>10} {'ratio':>9} {'tulip st/tr':>12}")
    print(head)
    print("-" * len(head))
    for n in args.levels:
        spec = wbl_spec(n)
        real, full, states, trans = ours(spec, args.repeat)
        g = None
        if n <= args.gr1py_max_levels:
            g = run_external(GR1PY_SNIPPET, write_gr1c(spec), args.timeout)
        t = None
        if have_tulip:
            t = run_external(TULIP_SNIPPET, json.dumps(tulip_payload(spec)), args.timeout)
        g_full = g.get("full") if g and "error" not in g else None
        g_cell = fmt(g_full) if n <= args.gr1py_max_levels else "         -"
        t_real = t.get("real") if t and "error" not in t else None
        t_full = t.get("full") if t and "error" not in t else None
        g_ratio = ratio(g, "full", full) if n <= args.gr1py_max_levels else "  skipped"
        t_ratio = ratio(t, "full", full) if have_tulip else "      n/a"
        t_size = f"{t['states']}/{t['transitions']}" if t_full is not None else "-"
        print(f"{n:>3} {n * n + 2:>6} {states:>7} {trans:>7} | {real:10.3f} {full:10.3f} | "
              f"{g_cell} {g_ratio} | {fmt(t_real)} {fmt(t_full)} {t_ratio} {t_size:>12}",
              flush=True)


if __name__ == "__main__":
    main()
