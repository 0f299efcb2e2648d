"""``wbl plot LOG.mcap --out DIR``: the paper's Figs. 6 and 7 from a run's MCAP log.

Writes DIR/fig6_portrait.png (sagittal CoM phase portraits per mode and of the whole run,
measured against reference, see :mod:`wbl_mujoco.record.portrait`) and DIR/fig7_timeline.png
(e_k, q_k and s_k over the steps, :func:`wbl_mujoco.record.timeline.plot_timeline`), and prints
their paths. Both figures are written, or neither.
"""

from __future__ import annotations

import argparse
from typing import TYPE_CHECKING

from wbl_mujoco.cli.args import levels

if TYPE_CHECKING:
    from wbl_mujoco.phase_space.keyframes import KeyframeGrid
    from wbl_mujoco.record.log_reader import RunLog
    from wbl_mujoco.record.portrait import PortraitStep

FIG6 = "fig6_portrait.png"
FIG7 = "fig7_timeline.png"


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("log", help="MCAP log of a run (wbl run --mcap)")
    parser.add_argument("--out", required=True, help="folder for the PNG figures")
    parser.add_argument("--levels", type=levels, default=3,
                        help="keyframe levels N of the run (default 3)")


def portrait_steps(log: RunLog, grid: KeyframeGrid) -> list[PortraitStep]:
    """Cut the CoM samples into steps: step i spans [t of /automaton k_i, t of k_{i+1}]
    (both ends included, so consecutive curves join). The keyframe cell is the logged
    ``v_cell``; a step without one (e.g. a fall before its end) gets T^-1(q_k) of ``grid``."""
    import numpy as np

    from wbl_mujoco.record.portrait import PortraitStep

    out = []
    for i, step in enumerate(log.steps):
        t0, t1 = log.step_interval(i)
        idx = log.com.window(t0, t1)
        kf = log.keyframes.get(step.k)
        v_cell = kf.v_cell if kf is not None else None
        if v_cell is None:
            cell = grid.cell(step.q)
            v_cell = (cell.v_lo, cell.v_hi)
        out.append(PortraitStep(
            k=step.k, mode=step.p,
            x=log.com.com[idx, 0], xdot=log.com.vcom[idx, 0],
            x_ref=log.com.com_ref[idx, 0], xdot_ref=log.com.vcom_ref[idx, 0],
            apex_velocity=kf.apex_velocity if kf is not None else float(np.nan),
            v_cell=v_cell))
    return out


def event_points(log: RunLog) -> list[tuple[float, float]]:
    """(CoM x [m], xdot [m/s]) at each monitor event's time, interpolated in the samples."""
    import numpy as np

    c = log.com
    ok = np.isfinite(c.com[:, 0]) & np.isfinite(c.vcom[:, 0])
    if not ok.any():
        return []
    t, x, xd = c.t[ok], c.com[ok, 0], c.vcom[ok, 0]
    return [(float(np.interp(ev.t, t, x)), float(np.interp(ev.t, t, xd)))
            for ev in log.events if t[0] <= ev.t <= t[-1]]


def flagged_steps(log: RunLog) -> tuple[int, ...]:
    """The steps k with at least one monitor event: the event's ``step``, or the step whose
    interval holds the event's time when it names none."""
    import numpy as np

    ks: set[int] = set()
    for ev in log.events:
        if ev.step is not None:
            ks.add(ev.step)
        else:
            i = int(np.searchsorted(log.step_start, ev.t, side="right")) - 1
            ks.add(log.steps[max(i, 0)].k)
    return tuple(sorted(ks))


def _check_levels(log: RunLog, n: int) -> None:
    from wbl_mujoco.exceptions import WblError

    for st in log.steps:
        q = st.q
        if q.is_normal and not (0 <= (q.v or 0) < n and 0 <= (q.l or 0) < n):
            raise WblError(f"{log.path}: step k={st.k} has keyframe {q}, not on the {n}x{n} "
                           f"grid; pass --levels")


def run(args: argparse.Namespace) -> int:
    import sys
    from pathlib import Path

    import numpy as np

    from wbl_mujoco.exceptions import WblError
    from wbl_mujoco.phase_space.keyframes import KeyframeGrid
    from wbl_mujoco.record.atomic import ensure_dir, write_bytes_atomic
    from wbl_mujoco.record.log_reader import read_run_log
    from wbl_mujoco.record.portrait import portrait_png
    from wbl_mujoco.record.timeline import plot_timeline

    log = read_run_log(args.log)
    _check_levels(log, args.levels)
    if not np.isfinite(log.com.com[:, 0]).any():
        raise WblError(f"{log.path}: no /com samples with a CoM x, so no phase portrait")
    if log.truncated:
        print(f"wbl plot: warning: {log.path} has no footer (the run was killed); read up to "
              f"its last complete chunk", file=sys.stderr)
    grid = KeyframeGrid(args.levels)
    steps = portrait_steps(log, grid)
    fig6 = portrait_png(steps, title=log.path.name, events=event_points(log))
    flagged = flagged_steps(log)
    title = f"{log.path.name}: {len(log.steps)} steps"
    if flagged:
        title += "; monitor events at k = " + ", ".join(str(k) for k in flagged)
    out = ensure_dir(args.out)
    fig6_path, fig7_path = out / FIG6, out / FIG7
    plot_timeline(log.steps, fig7_path, n_levels=args.levels, title=title)
    try:
        write_bytes_atomic(fig6_path, fig6)
    except WblError:
        Path(fig7_path).unlink(missing_ok=True)  # both or neither
        raise
    _, t1 = log.step_interval(len(log.steps) - 1)
    print(f"{log.path}: {len(log.steps)} steps over {float(log.step_start[0]):.2f}..{t1:.2f} s, "
          f"{len(log.com)} CoM samples, {len(log.events)} monitor events")
    print(fig6_path)
    print(fig7_path)
    return 0
