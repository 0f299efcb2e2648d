"""``wbl bench [FILES...] [--random N] [--workers K] [--out report.json]``: a suite of closed-loop
runs, each with the synthesized automaton and the two baselines (open loop, greedy), in
parallel processes or on a Ray cluster (``--ray ADDRESS``).

With no FILES the suite is the shipped ``scenarios/*.toml``; ``--random N`` adds N draws of a
``[random]`` file (``--random-file``, default ``scenarios/random_50.toml``) with seeds
0..N-1. Prints one line per run (pass, monitor violations, fall, apex and step-length error
against the keyframe value, QP failures, real-time factor, the first monitor that fired) and
the totals per planner; ``--out`` writes every row and the totals as JSON. Exit 0 when every
automaton run passed, 1 otherwise, 2 on invalid input.
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

from wbl_mujoco.cli.args import levels

SCENARIOS = Path(__file__).resolve().parents[2] / "scenarios"


def _positive(text: str) -> int:
    try:
        n = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected an integer, got {text!r}") from None
    if n < 0:
        raise argparse.ArgumentTypeError(f"expected >= 0, got {n}")
    return n


def add_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("files", nargs="*", type=Path, metavar="FILE",
                   help="scenario files (default scenarios/*.toml)")
    p.add_argument("--random", type=_positive, default=0, metavar="N",
                   help="add N seeded draws of --random-file")
    p.add_argument("--random-file", type=Path, default=SCENARIOS / "random_50.toml",
                   help="the [random] scenario drawn by --random")
    p.add_argument("--planners", default="automaton,open-loop,greedy",
                   help="comma-separated planners (default automaton,open-loop,greedy)")
    p.add_argument("--workers", type=_positive, default=1, help="parallel processes")
    p.add_argument("--ray", default=None, metavar="ADDRESS",
                   help="send the jobs to the Ray cluster at ADDRESS (needs the ray extra)")
    p.add_argument("--levels", type=levels, default=3)
    p.add_argument("--out", type=Path, default=None, help="write the report as JSON")


def run(args: argparse.Namespace) -> int:
    from wbl_mujoco.exceptions import OutputError, WblError
    from wbl_mujoco.record.atomic import write_text_atomic
    from wbl_mujoco.run.bench import Job, format_table, run_suite, totals
    from wbl_mujoco.run.closed_loop import PLANNERS
    from wbl_mujoco.world.parse import load_scenario

    planners = [s.strip() for s in args.planners.split(",") if s.strip()]
    bad = [s for s in planners if s not in PLANNERS]
    if bad or not planners:
        raise WblError(f"--planners: unknown {', '.join(bad) or '(none given)'}; choose from "
                       f"{', '.join(PLANNERS)}")
    if args.out is not None and not args.out.parent.is_dir():
        raise OutputError(f"--out {args.out}: folder {args.out.parent} does not exist")
    files = list(args.files) or sorted(SCENARIOS.glob("*.toml"))
    for f in files:  # every file valid before any run starts
        load_scenario(f, levels=args.levels)
    entries: list[tuple[str, int | None]] = [(str(f), None) for f in files]
    if args.random:
        load_scenario(args.random_file, levels=args.levels)
        entries += [(str(args.random_file), i) for i in range(args.random)]
    jobs = [Job(path, planner, seed, args.levels) for path, seed in entries
            for planner in planners]
    tty = sys.stderr.isatty()

    def done(row: dict, n: int, total: int) -> None:
        if tty:
            print(f"\r  {n}/{total} runs done ({row['label']} {row['planner']}: "
                  f"{'pass' if row.get('passed') else 'FAIL'})   ", end="", file=sys.stderr,
                  flush=True)

    rows = run_suite(jobs, workers=args.workers, ray_address=args.ray, on_done=done)
    if tty:
        print(file=sys.stderr)
    print(format_table(rows))
    summary = totals(rows)
    if args.out is not None:
        write_text_atomic(args.out, json.dumps({"totals": summary, "runs": rows}, indent=1)
                          + "\n")
        print(f"wrote {args.out}")
    auto = summary.get("automaton")
    return 0 if auto is None or auto["passed"] == auto["runs"] else 1
