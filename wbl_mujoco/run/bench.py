"""A benchmark suite: scenarios x planners, run in parallel processes (or on a Ray cluster).

One :class:`Job` is one closed-loop run (a scenario file, an optional seed that replaces the
file's, a planner). :func:`run_job` is the whole job in one process: it loads the file, runs
:func:`~wbl_mujoco.run.closed_loop.run_scenario` and returns a JSON-able row, so the same
function serves the process pool and Ray. A run that cannot start (bad file, plan error) or
that raises is a row with ``error`` set (an internal error names the exception), not a crash of
the suite.
"""

from __future__ import annotations

import os
import time
from collections.abc import Callable, Iterable, Sequence
from concurrent.futures import ProcessPoolExecutor, as_completed
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any

from wbl_mujoco.exceptions import WblError


@dataclass(frozen=True)
class Job:
    """One run of the suite.

    Attributes:
        path: scenario TOML file.
        planner: one of :data:`~wbl_mujoco.run.closed_loop.PLANNERS`.
        seed: replaces the file's seed (None keeps it).
        levels: keyframe levels N.
    """

    path: str
    planner: str
    seed: int | None = None
    levels: int = 3

    @property
    def label(self) -> str:
        name = Path(self.path).stem
        return name if self.seed is None else f"{name}#{self.seed}"


def run_job(job: Job) -> dict[str, Any]:
    """Run one job; the report row (see :meth:`RunReport.to_json`) plus the job's fields."""
    # one BLAS thread per process: the workers are the parallelism, and runs stay repeatable
    for var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
        os.environ.setdefault(var, "1")
    from wbl_mujoco.phase_space import KeyframeGrid
    from wbl_mujoco.run.closed_loop import run_scenario
    from wbl_mujoco.world.parse import load_scenario

    row: dict[str, Any] = {"job": asdict(job), "label": job.label, "error": None}
    t0 = time.perf_counter()
    try:
        scenario = load_scenario(job.path, levels=job.levels, seed=job.seed)
        report = run_scenario(scenario, job.planner, grid=KeyframeGrid(job.levels))
        row.update(report.to_json())
    except WblError as exc:
        row.update({"scenario": job.label, "planner": job.planner, "passed": False,
                    "error": str(exc)})
    except Exception as exc:  # a bug in one run is that row's failure, not the suite's
        row.update({"scenario": job.label, "planner": job.planner, "passed": False,
                    "error": f"internal error: {type(exc).__name__}: {exc}"})
    row["job_wall_s"] = time.perf_counter() - t0
    return row


Done = Callable[[dict[str, Any], int, int], None]
"""Called in the parent after each finished job with (row, finished, total)."""


def run_suite(jobs: Sequence[Job], workers: int = 1, ray_address: str | None = None,
              on_done: Done | None = None) -> list[dict[str, Any]]:
    """Run ``jobs`` on ``workers`` processes (1: in this process), or on the Ray cluster at
    ``ray_address``; rows in the order of ``jobs``."""
    rows: list[dict[str, Any] | None] = [None] * len(jobs)
    if ray_address is not None:
        for i, row in _run_ray(jobs, ray_address):
            rows[i] = row
            if on_done is not None:
                on_done(row, sum(r is not None for r in rows), len(jobs))
    elif workers <= 1:
        for i, job in enumerate(jobs):
            rows[i] = run_job(job)
            if on_done is not None:
                on_done(rows[i], i + 1, len(jobs))  # type: ignore[arg-type]
    else:
        with ProcessPoolExecutor(max_workers=workers) as pool:
            futures = {pool.submit(run_job, job): i for i, job in enumerate(jobs)}
            for n, fut in enumerate(as_completed(futures), 1):
                i = futures[fut]
                rows[i] = fut.result()
                if on_done is not None:
                    on_done(rows[i], n, len(jobs))  # type: ignore[arg-type]
    return [r for r in rows if r is not None]


def _run_ray(jobs: Sequence[Job], address: str) -> Iterable[tuple[int, dict[str, Any]]]:
    try:
        import ray
    except ImportError:
        raise WblError("--ray needs Ray: install the project's `ray` extra "
                       "(pip install -e '.[ray]')") from None
    try:
        ray.init(address=address, ignore_reinit_error=True, log_to_driver=False)
    except Exception as exc:  # Ray raises ConnectionError, RuntimeError, ... by version
        raise WblError(f"--ray {address}: cannot connect: {exc}") from None
    remote = ray.remote(run_job)
    refs = {remote.remote(job): i for i, job in enumerate(jobs)}
    pending = list(refs)
    while pending:
        done, pending = ray.wait(pending, num_returns=1)
        for ref in done:
            yield refs[ref], ray.get(ref)


def totals(rows: Sequence[dict[str, Any]]) -> dict[str, dict[str, Any]]:
    """Per planner: runs, passes, success rate, guarantee violations, falls, median RTF."""
    out: dict[str, dict[str, Any]] = {}
    for planner in dict.fromkeys(r["planner"] for r in rows):
        mine = [r for r in rows if r["planner"] == planner]
        rtf = sorted(r["real_time_factor"] for r in mine if r.get("real_time_factor"))
        passed = sum(bool(r.get("passed")) for r in mine)
        out[planner] = {
            "runs": len(mine), "passed": passed, "success_rate": passed / len(mine),
            "guarantee_violations": sum(r.get("guarantee_violations", 0) for r in mine),
            "falls": sum(bool(r.get("fell")) for r in mine),
            "errors": sum(r.get("error") is not None for r in mine),
            "median_rtf": rtf[len(rtf) // 2] if rtf else None,
        }
    return out


def format_table(rows: Sequence[dict[str, Any]]) -> str:
    """One line per run and the totals per planner."""
    def f(x: Any, spec: str) -> str:
        return "-" if x is None else format(x, spec)

    lines = [f"{'scenario':<22} {'planner':<10} {'pass':<4} {'viol':>4} {'fell':<4} "
             f"{'apex err':>8} {'len err':>7} {'QPf':>3} {'RTF':>5}  first monitor"]
    for r in rows:
        fired = r.get("monitors_fired") or []
        first = r["error"] if r.get("error") else (fired[0] if fired else "")
        lines.append(
            f"{r['label']:<22} {r['planner']:<10} {'yes' if r.get('passed') else 'NO':<4} "
            f"{len(r.get('violations', [])):>4} {'yes' if r.get('fell') else 'no':<4} "
            f"{f(r.get('apex_error'), '.3f'):>8} {f(r.get('length_error'), '.3f'):>7} "
            f"{f(r.get('qp_failures'), 'd'):>3} {f(r.get('real_time_factor'), '.2f'):>5}  "
            f"{first}")
    lines.append("")
    for planner, t in totals(rows).items():
        lines.append(f"{planner:<10} {t['passed']}/{t['runs']} passed "
                     f"({100 * t['success_rate']:.0f} %), guarantee violations "
                     f"{t['guarantee_violations']}, falls {t['falls']}, errors {t['errors']}, "
                     f"median RTF {f(t['median_rtf'], '.2f')}")
    return "\n".join(lines)
