"""``wbl synth``: synthesize the WBL planner (or any gr1c spec) into an automaton.

Exit codes: 0 realizable (automaton.json and automaton.dot written), 1 unrealizable (with
the diagnosis), 2 invalid input.
"""

from __future__ import annotations

import argparse
import json
import time
from pathlib import Path

from wbl_mujoco.cli.args import levels
from wbl_mujoco.exceptions import SpecError
from wbl_mujoco.record.atomic import ensure_dir, write_text_atomic

PAPER_STATES, PAPER_TRANSITIONS = 27, 148  # paper Section VII, for N = 3


def add_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("--levels", type=levels, default=None,
                   help="keyframe levels N per axis (default 3, the paper's)")
    p.add_argument("--keyframes", choices=("env", "sys"), default=None,
                   help="who owns the keyframe q: env (paper, default) or sys (goal GF nominal)")
    p.add_argument("--spec", type=Path, default=None,
                   help="synthesize a gr1c-format .spc file instead of the WBL spec")
    p.add_argument("--out", type=Path, default=Path("runs/synth"),
                   help="output folder for automaton.json and automaton.dot (default runs/synth)")


def run(args: argparse.Namespace) -> int:
    from wbl_mujoco.spec.gr1c import read_gr1c
    from wbl_mujoco.spec.wbl import wbl_spec
    from wbl_mujoco.synth import diagnose, extract, solve

    if args.spec is not None and (args.levels is not None or args.keyframes is not None):
        raise SpecError("--spec cannot be combined with --levels or --keyframes")
    t0 = time.perf_counter()
    if args.spec is not None:
        spec = read_gr1c(args.spec)
    else:
        spec = wbl_spec(args.levels if args.levels is not None else 3, args.keyframes or "env")
    t_build = time.perf_counter() - t0
    out = ensure_dir(args.out)  # fail on an unwritable folder before spending the solve time

    sol = solve(spec)
    n_vars = len(spec.variables)
    print(f"spec {spec.name}: {n_vars} variables, "
          f"{sum(len(getattr(spec, s)) for s in ('env_safety', 'sys_safety'))} safety clauses, "
          f"{len(spec.env_liveness)} env / {len(spec.sys_liveness)} sys liveness goals "
          f"(built in {t_build:.3f} s)")
    if not sol.realizable:
        print(f"UNREALIZABLE (realizability {sol.seconds:.3f} s)")
        print(diagnose(sol))
        return 1
    aut, stats = extract(sol)
    print(f"REALIZABLE: {stats.states} states, {stats.transitions} transitions, "
          f"{len(aut.initial)} initial")
    print(f"  realizability {sol.seconds:.3f} s, strategy extraction {stats.seconds:.3f} s")
    if args.spec is None and (args.levels in (None, 3)) and (args.keyframes in (None, "env")):
        print(f"  paper (TuLiP, its own spec): {PAPER_STATES} states, "
              f"{PAPER_TRANSITIONS} transitions")
    write_text_atomic(out / "automaton.json", json.dumps(aut.to_json(), indent=1) + "\n")
    write_text_atomic(out / "automaton.dot", aut.to_dot())
    print(f"  wrote {out / 'automaton.json'} and {out / 'automaton.dot'}")
    return 0
