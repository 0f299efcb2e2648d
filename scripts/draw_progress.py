"""How far the closed loop gets on seeded random draws: one row per draw, steps walked in all.

Each draw of a ``[random]`` scenario (default ``scenarios/random_50.toml``) runs
with the chosen planner to its end (a fall, a broken assumption or the last tread), in its own
process. A row gives the steps the run started, whether it fell, and its first monitor event
(step, monitor, clause); the total of steps is the measure the README uses to compare two
commits (run this script in each checkout, on the same machine). Runs are not bitwise
repeatable across processes (see the README), so compare totals, not single rows.

Usage: .venv/bin/python scripts/draw_progress.py [--draws 0 16] [--planner automaton]
       [--file scenarios/random_50.toml] [--workers 2]
"""

from __future__ import annotations

import os

for _var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")

import argparse  # noqa: E402
import sys  # noqa: E402
from concurrent.futures import ProcessPoolExecutor  # noqa: E402
from pathlib import Path  # noqa: E402

from wbl_mujoco.exceptions import WblError  # noqa: E402
from wbl_mujoco.run.bench import Job, run_job  # noqa: E402
from wbl_mujoco.run.closed_loop import PLANNERS  # noqa: E402
from wbl_mujoco.world.parse import load_scenario  # noqa: E402


def run_draw(args: tuple[str, str, int]) -> tuple[int, bool, int, bool, str, str | None]:
    """(draw, passed, steps started, fell, first event, error) of one draw."""
    path, planner, seed = args
    row = run_job(Job(path, planner, seed=seed))
    events = row.get("violations") or []
    first = (f"step {events[0]['step']}: [{events[0]['monitor']}] {events[0]['clause']}"
             if events else "")
    return (seed, bool(row.get("passed")), len(row.get("steps") or []), bool(row.get("fell")),
            first, row.get("error"))


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--draws", type=int, nargs=2, default=(0, 16), metavar=("FIRST", "END"),
                    help="draw seeds FIRST..END-1 (default 0 16)")
    ap.add_argument("--planner", choices=PLANNERS, default="automaton")
    ap.add_argument("--file", default="scenarios/random_50.toml", help="a [random] scenario")
    ap.add_argument("--workers", type=int, default=2)
    a = ap.parse_args()
    first, end = a.draws
    if end <= first or first < 0 or a.workers < 1:
        print("error: --draws needs 0 <= FIRST < END, --workers >= 1", file=sys.stderr)
        return 2
    try:  # a bad file: one line and exit 2, before any worker starts
        load_scenario(Path(a.file), seed=first)
    except WblError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    jobs = [(a.file, a.planner, seed) for seed in range(first, end)]
    # one fresh process per draw: a run's state never leaks into the next
    with ProcessPoolExecutor(a.workers, max_tasks_per_child=1) as pool:
        rows = list(pool.map(run_draw, jobs))
    print(f"{'draw':>4}  pass  steps  fell  first event")
    for seed, passed, steps, fell, event, error in rows:
        what = f"error: {error}" if error else event
        print(f"{seed:>4}  {'yes' if passed else 'NO ':>4}  {steps:>5}  "
              f"{'yes' if fell else 'no':>4}  {what}")
    total = sum(r[2] for r in rows)
    print(f"{a.file} draws {first}..{end - 1} ({a.planner}): {sum(r[1] for r in rows)} of "
          f"{len(rows)} pass, {total} steps started in all, {sum(r[3] for r in rows)} falls")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
