"""How robust a closed-loop run is: the same scenario from perturbed starts.

Runs are not bitwise repeatable across processes (ProxSuite's results depend on the memory
layout, see the README), so a gate that passes once may be one rounding away from failing.
This runs ``wbl run``'s closed loop (automaton planner) from ``--seeds`` starts, each with
``--sigma`` rad/s of seeded Gaussian noise on the initial joint velocities (the initial state
only: the run itself is untouched), and prints one row per start and the pass count.

Usage: .venv/bin/python scripts/perturbed_starts.py tests/gate/human_flat.toml [--seeds 8]
       [--sigma 1e-9] [--workers 2]
"""

from __future__ import annotations

import os

for _var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")

import argparse  # noqa: E402
import sys  # noqa: E402
from concurrent.futures import ProcessPoolExecutor  # noqa: E402
from pathlib import Path  # noqa: E402

import mujoco  # noqa: E402
import numpy as np  # noqa: E402

from wbl_mujoco.control import driver as driver_module  # noqa: E402
from wbl_mujoco.exceptions import WblError  # noqa: E402
from wbl_mujoco.run.closed_loop import run_scenario  # noqa: E402
from wbl_mujoco.world.parse import load_scenario  # noqa: E402


def _perturbed(seed: int, sigma: float):
    """ScenarioDriver.initial_state with N(0, sigma²) [rad/s] added to the joint velocities."""
    original = driver_module.ScenarioDriver.initial_state

    def initial_state(self) -> mujoco.MjData:
        d = original(self)
        rng = np.random.default_rng(seed)
        d.qvel[6:] += sigma * rng.standard_normal(d.qvel.size - 6)
        return d

    return initial_state


def run_one(args: tuple[str, int, float]) -> tuple[int, bool, int, str]:
    """(seed, passed, QP failures, first violation) of one perturbed run."""
    path, seed, sigma = args
    driver_module.ScenarioDriver.initial_state = _perturbed(seed, sigma)  # this worker only
    report = run_scenario(load_scenario(Path(path)), "automaton")
    first = report.violations[0] if report.violations else None
    where = (f"[{first.monitor}] {first.clause} at step {first.step} t={first.time:.2f}s"
             if first is not None else "")
    return seed, report.passed, report.qp_failures, where


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("scenario")
    ap.add_argument("--seeds", type=int, default=8)
    ap.add_argument("--sigma", type=float, default=1e-9, help="[rad/s] on the joint velocities")
    ap.add_argument("--workers", type=int, default=2)
    a = ap.parse_args()
    try:  # a bad file: one line and exit 2, before any worker starts
        load_scenario(Path(a.scenario))
    except WblError as exc:
        print(f"error: {exc}", file=sys.stderr)
        raise SystemExit(2) from None
    jobs = [(a.scenario, seed, a.sigma) for seed in range(a.seeds)]
    # one fresh process per run: a worker patches ScenarioDriver for its own run only
    with ProcessPoolExecutor(a.workers, max_tasks_per_child=1) as pool:
        rows = sorted(pool.map(run_one, jobs))
    print(f"{'seed':>4}  pass  QPf  first violation")
    for seed, passed, qpf, where in rows:
        print(f"{seed:>4}  {'yes' if passed else 'NO ':>4}  {qpf:>3}  {where}")
    n = sum(r[1] for r in rows)
    print(f"{a.scenario}: {n} of {len(rows)} perturbed starts pass (sigma {a.sigma:g} rad/s)")


if __name__ == "__main__":
    main()
