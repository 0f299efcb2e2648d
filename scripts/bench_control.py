"""Benchmark the whole-body controller on one core at 1 kHz.

Reports the median and 99th percentile of the IK update (mink, every ``ik_period`` ticks),
the QP build (assembly of the matrices, task terms included) and the QP solve (ProxSuite
update + solve), the real-time factor of the whole closed loop (physics + control), and, in
the same run, the real-time factor of MuJoCo stepping alone: the recorded torques of the
closed loop replayed open loop from the same initial state (the same contacts, so the same
physics cost), which is the limit the loop can approach.

``--margins`` also bisects, per direction, the largest 0.1 s pelvis push the controller
recovers from in place (no fall: pelvis above 0.6 of standing height and torso tilt under 30
degrees; no QP failure; only the soles touch the world; soles moved < 1 cm; CoM back within
1 cm at the end), each trial 3 s long.

Usage: .venv/bin/python scripts/bench_control.py [--seconds 10] [--core 0] [--margins]
       [--json out.json]
"""

from __future__ import annotations

import os

for _var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")

import argparse  # noqa: E402
import json  # noqa: E402
import time  # noqa: E402

import mujoco  # noqa: E402
import numpy as np  # noqa: E402

from wbl_mujoco.control.trial import Push, Trial, stand_plan  # noqa: E402


def stats_us(samples: np.ndarray) -> dict[str, float]:
    return {
        "median_us": float(np.median(samples) * 1e6),
        "p99_us": float(np.percentile(samples, 99) * 1e6),
        "count": int(samples.size),
    }


def survives(force: np.ndarray) -> tuple[bool, str]:
    """One 3 s trial with a 0.1 s push of ``force`` [N] at t = 1 s: recovered in place?

    Recovered: no fall, no QP failure, only the soles touch the world, the soles moved less
    than 1 cm, and the CoM is back within 1 cm of its reference over the last 0.2 s.
    """
    result = Trial().run(3.0, stand_plan, [Push(1.0, 0.1, tuple(force))], stop_on_fall=True)
    final = np.linalg.norm(result.com[-200:] - result.com_ref[-200:], axis=1).max()
    ok = (
        not result.fell
        and result.qp_failures == 0
        and not result.foreign_contacts
        and result.sole_drift < 0.01
        and final < 0.01
    )
    return ok, result.summary()


def push_margin(direction: np.ndarray, low: float = 150.0, high: float = 1200.0,
                tol: float = 10.0) -> tuple[float, str]:
    """Largest survived push magnitude along ``direction`` [N] by bisection in [low, high]."""
    ok, summary = survives(low * direction)
    if not ok:
        return 0.0, summary
    best = summary
    while high - low > tol:
        mid = 0.5 * (low + high)
        ok, summary = survives(mid * direction)
        if ok:
            low, best = mid, summary
        else:
            high = mid
    return low, best


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seconds", type=float, default=10.0, help="simulated time [s]")
    parser.add_argument("--core", type=int, default=0, help="CPU core to pin to (-1: no pin)")
    parser.add_argument("--json", type=str, default=None, help="write the numbers here")
    parser.add_argument("--margins", action="store_true", help="bisect push margins")
    args = parser.parse_args()
    if args.core >= 0 and hasattr(os, "sched_setaffinity"):
        os.sched_setaffinity(0, {args.core})

    trial = Trial()
    qpos0 = trial.data.qpos.copy()
    pushes = [Push(2.0, 0.1, (150.0, 0.0, 0.0)), Push(5.0, 0.1, (0.0, 150.0, 0.0))]
    result = trial.run(args.seconds, stand_plan, pushes)

    # MuJoCo alone: replay the recorded torques and pushes open loop from the same state.
    model = trial.model
    data = mujoco.MjData(model)
    data.qpos[:] = qpos0
    mujoco.mj_forward(model, data)
    idx = trial.controller.index
    dt = float(model.opt.timestep)
    t0 = time.perf_counter()
    for k, tau in enumerate(result.tau):
        t = k * dt
        force = np.zeros(3)
        for p in pushes:
            if p.start <= t < p.start + p.duration:
                force += p.force
        data.xfrc_applied[idx.root_body, 0:3] = force
        data.ctrl[idx.actuator_ids] = tau
        mujoco.mj_step(model, data)
    mujoco_wall = time.perf_counter() - t0

    ik = result.ik_s[result.ik_s > 0.0]
    report = {
        "simulated_s": args.seconds,
        "ik_update": stats_us(ik),
        "qp_build": stats_us(result.build_s),
        "qp_solve": stats_us(result.solve_s),
        "mj_step_in_loop": stats_us(result.step_s),
        "loop_wall_s": result.wall_s,
        "loop_rtf": result.real_time_factor,
        "mujoco_alone_rtf": args.seconds / mujoco_wall,
        "qp_failures": result.qp_failures,
        "trial": result.summary(),
    }
    print(f"closed loop ({args.seconds:g} s at 1 kHz, stand + 150 N pushes): {result.summary()}")
    for key in ("ik_update", "qp_build", "qp_solve", "mj_step_in_loop"):
        s = report[key]
        print(f"  {key:16s} median {s['median_us']:8.1f} us   p99 {s['p99_us']:8.1f} us   "
              f"(n={s['count']})")
    print(f"  real-time factor: full loop {report['loop_rtf']:.2f}, "
          f"MuJoCo stepping alone {report['mujoco_alone_rtf']:.2f}")
    ok = report["loop_rtf"] >= 1.0 and report["qp_solve"]["median_us"] < 300.0
    print(f"  targets (loop RTF >= 1.0, QP solve median < 300 us): {'met' if ok else 'NOT met'}")
    if args.margins:
        report["push_margins_N"] = {}
        for name, direction in (("forward", (1, 0, 0)), ("backward", (-1, 0, 0)),
                                ("left", (0, 1, 0)), ("right", (0, -1, 0))):
            force, summary = push_margin(np.asarray(direction, dtype=float))
            report["push_margins_N"][name] = force
            print(f"  push margin {name:8s}: {force:6.0f} N for 0.1 s ({summary})")
    if args.json:
        with open(args.json, "w", encoding="utf-8") as fh:
            json.dump(report, fh, indent=2)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
