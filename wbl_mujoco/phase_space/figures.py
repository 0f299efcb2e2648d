"""Figures of a plan: the sagittal phase portraits per mode (the paper's Fig. 6) and the
contact schedule. Matplotlib is imported when a figure is drawn (Agg backend)."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from wbl_mujoco.phase_space.mode import POLY, eval_piece
from wbl_mujoco.phase_space.plan import LIMBS, Plan
from wbl_mujoco.spec.vocabulary import Mode

MODE_COLORS = {Mode.PIPM: "tab:blue", Mode.PM: "tab:red", Mode.SLM: "tab:green",
               Mode.MMCM: "tab:purple"}
PLANNED_MODES = (Mode.PIPM, Mode.SLM, Mode.MMCM)
"""The modes a plan has (a walk; PM swings run between walks, :mod:`.walks`)."""
PIVOT_NAME = {Mode.PIPM: "x - x_foot", Mode.PM: "x - x_handle", Mode.SLM: "x - x_rest",
              Mode.MMCM: "x - x_foot"}


def _curve(piece, n: int = 80) -> tuple[np.ndarray, np.ndarray]:
    ts = np.linspace(piece.t0, piece.t1, n)
    xs = np.array([eval_piece(piece, t)[:2] for t in ts])
    return xs[:, 0], xs[:, 1]


def plot_phase_portraits(plan: Plan, path: str | Path, title: str = "") -> None:
    """Per-mode phase portraits (x relative to the mode's pivot vs xdot) above the whole
    sagittal phase portrait coloured by mode, switches marked; saved as a PNG."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig = plt.figure(figsize=(13, 8.5), dpi=110)
    grid = fig.add_gridspec(2, len(PLANNED_MODES), height_ratios=(1.0, 1.25), hspace=0.32,
                            wspace=0.28)
    tops = {m: fig.add_subplot(grid[0, i]) for i, m in enumerate(PLANNED_MODES)}
    whole = fig.add_subplot(grid[1, :])
    pieces, segs = plan.x_pieces, plan.segments
    for i, (q, seg) in enumerate(zip(pieces, segs, strict=True)):
        if q.t1 <= q.t0:
            continue
        x, xd = _curve(q)
        color = MODE_COLORS[seg.model]
        whole.plot(x, xd, color=color, lw=1.8)
        if q.kind == POLY:  # SLM law: pivot = the rest position of its step
            rest = [p.c for p, s in zip(pieces, segs, strict=True)
                    if s.k == seg.k and s.model is Mode.SLM and p.A == 0.0 and p.B == 0.0]
            pivot = rest[0] if rest else pieces[i + 1].c if i + 1 < len(pieces) else q.c
            if seg.label == "launch":
                pivot = q.c
        else:
            pivot = q.c
        tops[seg.model].plot(x - pivot, xd, color=color, lw=1.2, alpha=0.85)
    for q in pieces[1:]:
        x0, xd0, _ = eval_piece(q, q.t0)
        whole.plot([x0], [xd0], "k.", ms=4)
    for st in plan.steps:
        if st.command.p in (Mode.PIPM, Mode.MMCM):
            whole.plot([st.foothold[0]], [st.apex_velocity], "x", color="0.3", ms=5)
    for m, ax in tops.items():
        ax.set_title(f"{m}", color=MODE_COLORS[m], fontweight="bold")
        ax.set_xlabel(f"{PIVOT_NAME[m]} [m]")
        ax.grid(alpha=0.3)
        if not ax.lines:
            ax.text(0.5, 0.5, "not used", ha="center", va="center", transform=ax.transAxes)
    tops[Mode.PIPM].set_ylabel("xdot [m/s]")
    whole.set_xlabel("CoM x [m]")
    whole.set_ylabel("CoM xdot [m/s]")
    whole.grid(alpha=0.3)
    handles = [plt.Line2D([], [], color=MODE_COLORS[m], lw=2, label=str(m))
               for m in PLANNED_MODES]
    handles += [plt.Line2D([], [], color="k", marker=".", ls="", label="contact switch"),
                plt.Line2D([], [], color="0.3", marker="x", ls="", label="apex over foot")]
    whole.legend(handles=handles, loc="upper left", ncol=6, fontsize=8)
    whole.set_title(f"Sagittal CoM phase portrait, {len(plan.steps)} steps"
                    + (f" ({title})" if title else ""))
    fig.savefig(path)
    plt.close(fig)


def plot_contact_schedule(plan: Plan, path: str | Path, title: str = "") -> None:
    """Contact intervals per limb over time with the step intervals shaded by mode, the
    CoM and limb heights below; saved as a PNG."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, (ax, az) = plt.subplots(2, 1, figsize=(13, 6.5), dpi=110, sharex=True,
                                 gridspec_kw={"height_ratios": (1, 1.3)})
    for st in plan.steps:
        ax.axvspan(st.t_start, st.t_end, color=MODE_COLORS[st.command.p], alpha=0.12, lw=0)
        ax.text(0.5 * (st.t_start + st.t_end), len(LIMBS) - 0.35, str(st.command.k),
                ha="center", va="center", fontsize=7)
    for c in plan.contact_schedule:
        row = LIMBS.index(c.limb)
        ax.broken_barh([(c.t0, c.t1 - c.t0)], (row - 0.35, 0.7),
                       color=("tab:gray" if "foot" in c.limb else "tab:orange"))
    ax.set_yticks(range(len(LIMBS)), [n.replace("_", " ") for n in LIMBS])
    ax.set_ylim(-0.6, len(LIMBS) - 0.1)
    ax.set_title("Contact schedule (shading: step mode, numbers: step k)"
                 + (f" ({title})" if title else ""))
    handles = [plt.Rectangle((0, 0), 1, 1, color=MODE_COLORS[m], alpha=0.3, label=str(m))
               for m in PLANNED_MODES]
    modes = handles
    ts = np.linspace(0.0, plan.t_end, 2000)
    refs = [plan.sample(t) for t in ts]
    az.plot(ts, [r.com_pos[2] for r in refs], color="tab:orange", lw=2.5, label="CoM z")
    for i, name in enumerate(("left foot", "right foot")):
        az.plot(ts, [r.foot_pos[i][2] for r in refs], lw=0.9, label=name)
    for i, name in enumerate(("left hand", "right hand")):
        az.plot(ts, [r.hand_pos[i][2] for r in refs], lw=0.9, ls="--", label=name)
    az.set_xlabel("t [s]")
    az.set_ylabel("z [m]")
    az.grid(alpha=0.3)
    az.add_artist(az.legend(handles=modes, loc="upper right", ncol=4, fontsize=8,
                            title="step mode (shading above)", title_fontsize=8))
    az.legend(loc="upper left", ncol=5, fontsize=8)
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)
