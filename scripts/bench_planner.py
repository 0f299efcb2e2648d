"""Benchmark the phase-space planner (issue #4): planning a 50-tread scenario and sampling
its reference at one instant, each against a baseline measured in the same run.

    .venv/bin/python scripts/bench_planner.py [--file scenarios/random_50.toml] [--repeats 20]

Planning: all walks between the scenario's swings (:func:`plan_walks`, as the closed loop
plans them; the swings are not planned). Sampling: the longest walk's plan.

Planning baseline: pre-sampling the planned walks into a dense 1 kHz table (what a table-based
reference would have to do). Sampling baseline: np.interp on that dense table, one call per
channel (33 channels: CoM pos/vel/acc, feet and hands pos/vel), at a random instant.
"""

from __future__ import annotations

import argparse
import statistics
import time
from pathlib import Path

import numpy as np

from wbl_mujoco.phase_space import KeyframeGrid, commands_from_steps
from wbl_mujoco.phase_space.walks import plan_walks
from wbl_mujoco.world.parse import load_scenario
from wbl_mujoco.world.steps import intended_steps

ROOT = Path(__file__).resolve().parents[1]


def _flat(r) -> np.ndarray:
    return np.concatenate([r.com_pos, r.com_vel, r.com_acc, r.foot_pos.ravel(),
                           r.foot_vel.ravel(), r.hand_pos.ravel(), r.hand_vel.ravel()])


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--file", default=str(ROOT / "scenarios" / "random_50.toml"))
    ap.add_argument("--repeats", type=int, default=20)
    ap.add_argument("--samples", type=int, default=5000)
    args = ap.parse_args()
    grid = KeyframeGrid()
    sc = load_scenario(args.file)
    commands = commands_from_steps(intended_steps(sc, grid))
    plan_times = []
    for _ in range(args.repeats):
        t0 = time.perf_counter()
        walks = plan_walks(commands, sc.treads, grid)
        plan_times.append(time.perf_counter() - t0)
    t0 = time.perf_counter()
    tables = []
    for _, w in walks:
        w_ts = np.arange(0.0, w.t_end, 1e-3)
        tables.append((w_ts, np.array([_flat(w.sample(t)) for t in w_ts])))
    t_table = time.perf_counter() - t0
    i = max(range(len(walks)), key=lambda j: walks[j][1].t_end)  # the longest walk
    span, plan = walks[i]
    ts, table = tables[i]
    cols = [np.ascontiguousarray(table[:, j]) for j in range(table.shape[1])]

    rng = np.random.default_rng(0)
    queries = rng.uniform(0.0, plan.t_end, args.samples).tolist()
    ours, base = [], []
    for _ in range(5):
        t0 = time.perf_counter()
        for t in queries:
            plan.sample(t)
        ours.append((time.perf_counter() - t0) / len(queries))
        t0 = time.perf_counter()
        for t in queries:
            [np.interp(t, ts, col) for col in cols]
        base.append((time.perf_counter() - t0) / len(queries))
    p_plan, p_s = statistics.median(plan_times), statistics.median(ours)
    b_s = statistics.median(base)
    moves = sum(1 for t in sc.treads if not t.crack) - 1
    swings = sum(s.swing_after for s, _ in walks)
    print(f"scenario {sc.name}: {len(sc.treads)} treads, {len(commands)} steps in "
          f"{len(walks)} walks and {swings} swings, {sum(w.t_end for _, w in walks):.1f} s of "
          f"walking ({moves} landings)")
    print(f"sampled: the longest walk, steps {span.k0}..{span.k1 - 1}, {plan.t_end:.1f} s")
    print(f"{'quantity':44s} {'ours':>12s} {'baseline':>12s} {'ratio':>8s}")
    label = f"plan all walks [ms] (median of {args.repeats})"
    print(f"{label:44s} {p_plan * 1e3:12.1f} "
          f"{t_table * 1e3:12.1f} {p_plan / t_table:8.2f}")
    print(f"{'reference at one instant [us] (median)':44s} {p_s * 1e6:12.2f} {b_s * 1e6:12.2f} "
          f"{p_s / b_s:8.2f}")
    print("baselines: dense 1 kHz tables built by sampling the walks; np.interp per channel")
    print(f"targets: planning < 500 ms -> {'met' if p_plan < 0.5 else 'MISSED'}; "
          f"one sample < 20 us -> {'met' if p_s < 20e-6 else 'MISSED'}")


if __name__ == "__main__":
    main()
