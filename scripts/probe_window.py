"""Why a step fails: the closed loop's CoM, CoPs, torso roll, hands, contacts and QP trade-offs
over a time window.

Runs ``wbl run``'s closed loop on SCENARIO and, for simulated time in [T0, T1], records every
``--every``-th control tick with :class:`wbl_mujoco.run.probe.WindowProbe` (the fields are
described there). Prints a compact table (lateral and sagittal CoM against reference, the
support feet's CoP, torso roll, each foot's sole corners in contact and sole yaw, contacts
other than the soles, the largest QP task costs) and
with ``--csv`` writes every field. The run is the unperturbed one (see
``scripts/perturbed_starts.py`` for how much single runs vary).

Usage: .venv/bin/python scripts/probe_window.py scenarios/paper_fig6.toml --t0 31.4 --t1 32.4
       [--every 20] [--top 4] [--planner automaton] [--csv probe.csv]
"""

from __future__ import annotations

import os

for _var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")

import argparse  # noqa: E402
import csv  # noqa: E402
import io  # noqa: E402
import math  # noqa: E402
import sys  # noqa: E402
from pathlib import Path  # noqa: E402

from wbl_mujoco.exceptions import WblError  # noqa: E402
from wbl_mujoco.record.atomic import write_text_atomic  # noqa: E402
from wbl_mujoco.run.closed_loop import PLANNERS, run_scenario  # noqa: E402
from wbl_mujoco.run.probe import COLUMNS, WindowProbe  # noqa: E402
from wbl_mujoco.world.parse import load_scenario  # noqa: E402


def _f(x: float, width: int = 6, digits: int = 3) -> str:
    return f"{x:>{width}.{digits}f}" if math.isfinite(x) else f"{'-':>{width}}"


def table(rows: list[dict]) -> str:
    """The compact per-sample table of ``rows`` (WindowProbe rows)."""
    lines = ["     t  k  support              com_y  ref_y   vx  ref_vx    vy  ref_vy"
             "  copL_y copR_y  roll  cLR  yawL  yawR  contacts | tasks"]
    for r in rows:
        lines.append(
            f"{r['t']:6.2f} {r['step']:>2}  {r['support'][:19]:<19} {_f(r['com_y'])} "
            f"{_f(r['com_ref_y'])} {_f(r['vcom_x'], 5, 2)} {_f(r['vcom_ref_x'], 6, 2)} "
            f"{_f(r['vcom_y'], 5, 2)} {_f(r['vcom_ref_y'], 6, 2)}  {_f(r['cop_left_y'])} "
            f"{_f(r['cop_right_y'])} {_f(r['torso_roll'], 5, 1)}  "
            f"{r['corners_left']}{r['corners_right']:<2} {_f(r['sole_left_yaw'], 5, 1)} "
            f"{_f(r['sole_right_yaw'], 5, 1)}  {r['contacts'] or '-'} | "
            f"{r['tasks']}")
    return "\n".join(lines)


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("scenario")
    ap.add_argument("--t0", type=float, required=True, help="window start [s] (simulated)")
    ap.add_argument("--t1", type=float, required=True, help="window end [s] (simulated)")
    ap.add_argument("--every", type=int, default=20, help="record every N ticks (1 kHz)")
    ap.add_argument("--top", type=int, default=4, help="QP task costs to show")
    ap.add_argument("--planner", choices=PLANNERS, default="automaton")
    ap.add_argument("--csv", default=None, help="write every field here")
    ap.add_argument("--seed", type=int, default=None,
                    help="replaces the file's seed (draws a [random] file's sequence)")
    a = ap.parse_args()
    try:  # bad input: one line and exit 2, before the run
        probe = WindowProbe(a.t0, a.t1, a.every, a.top)
        scenario = load_scenario(Path(a.scenario), seed=a.seed)
        if a.csv is not None:  # checked without creating it: no empty file if the run fails
            out = Path(a.csv)
            if out.is_dir() or not out.parent.is_dir() or not os.access(out.parent, os.W_OK):
                raise WblError(f"cannot write {out}: not a file in a writable folder")
    except WblError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    report = run_scenario(scenario, a.planner, observer=probe)
    print(table(probe.rows))
    print(report.summary())
    if a.csv is not None:
        buf = io.StringIO()
        writer = csv.DictWriter(buf, fieldnames=COLUMNS)
        writer.writeheader()
        writer.writerows(probe.rows)
        write_text_atomic(a.csv, buf.getvalue())
        print(f"{len(probe.rows)} rows -> {a.csv}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
