"""What the discrete layer costs in the closed loop, against the same walk without it.

Runs ``flat_walk`` (default) three ways in one process, each ``--repeats`` times, and prints
the median wall time and real-time factor of each:

- ``fixed``: the driver walks the scenario's intended commands, planned once (the baseline);
- ``executive``: the synthesized automaton decides every step from sensing, with look-ahead
  sensing every 0.1 s and replanning when the sensed moves change (the closed loop);
- ``executive+log``: the same with the MCAP log written (no video).

The ratio column is each variant's median wall time over the baseline's. On one core: run it
with ``taskset -c 0`` for a quiet number; the machine's other load changes the absolute times,
not much the ratios measured in the same run.

Usage: .venv/bin/python scripts/bench_closed_loop.py [--scenario scenarios/flat_walk.toml]
       [--repeats 3]
"""

from __future__ import annotations

import os

for _var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")

import argparse  # noqa: E402
import statistics  # noqa: E402
import tempfile  # noqa: E402
import time  # noqa: E402
from pathlib import Path  # noqa: E402

from wbl_mujoco.control.driver import ScenarioDriver  # noqa: E402
from wbl_mujoco.control.walk_tuning import WALK_PARAMS  # noqa: E402
from wbl_mujoco.phase_space import KeyframeGrid, commands_from_steps  # noqa: E402
from wbl_mujoco.run.closed_loop import run_scenario  # noqa: E402
from wbl_mujoco.world.parse import load_scenario  # noqa: E402
from wbl_mujoco.world.scene import build_scene  # noqa: E402
from wbl_mujoco.world.steps import intended_steps  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]


def fixed(path: Path) -> tuple[float, float, bool]:
    sc = load_scenario(path)
    grid = KeyframeGrid(3)
    drv = ScenarioDriver(build_scene(sc), commands_from_steps(intended_steps(sc, grid)), grid,
                         WALK_PARAMS)
    t0 = time.perf_counter()
    r = drv.run()
    return time.perf_counter() - t0, r.sim_s, not r.violations


def executive(path: Path, log: bool) -> tuple[float, float, bool]:
    sc = load_scenario(path)
    with tempfile.TemporaryDirectory() as tmp:
        mcap = Path(tmp) / "run.mcap" if log else None
        t0 = time.perf_counter()
        r = run_scenario(sc, "automaton", mcap=mcap)
        return time.perf_counter() - t0, r.sim_s, r.passed


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--scenario", type=Path, default=ROOT / "scenarios" / "flat_walk.toml")
    ap.add_argument("--repeats", type=int, default=3)
    args = ap.parse_args()
    variants = {
        "fixed": lambda: fixed(args.scenario),
        "executive": lambda: executive(args.scenario, log=False),
        "executive+log": lambda: executive(args.scenario, log=True),
    }
    results: dict[str, list[tuple[float, float, bool]]] = {k: [] for k in variants}
    for _ in range(args.repeats):  # interleaved, so that load drifts hit all variants alike
        for name, fn in variants.items():
            results[name].append(fn())
    base = statistics.median(w for w, _, _ in results["fixed"])
    print(f"{args.scenario.name}, {args.repeats} repeats (medians)")
    print(f"{'variant':<15} {'wall s':>7} {'sim s':>6} {'RTF':>5} {'ratio':>6}  passed")
    for name, rows in results.items():
        wall = statistics.median(w for w, _, _ in rows)
        sim = statistics.median(s for _, s, _ in rows)
        ok = sum(p for _, _, p in rows)
        print(f"{name:<15} {wall:>7.2f} {sim:>6.2f} {sim / wall:>5.2f} {wall / base:>6.2f}"
              f"  {ok}/{len(rows)}")


if __name__ == "__main__":
    main()
