"""The paper's Fig. 6 from a run: sagittal CoM phase portraits, per mode and of the whole run.

Input is plain arrays per step (:class:`PortraitStep`), so the figure does not depend on how
they were logged. The sagittal axis is the world x axis. Measured curves are solid and
reference curves dashed, both coloured by the step's mode p with the colours of the planner's
figure (:data:`wbl_mujoco.phase_space.figures.MODE_COLORS`).

Top row, one panel per mode: :math:`x - x_{apex}` against :math:`\\dot x`, where
:math:`x_{apex}` is the *measured* CoM x at the step's apex, the sample where the measured
:math:`\\dot x` is extremal: its minimum for PIPM, MMCM (the CoM passes over the stance foot)
and SLM (the rest of the stop), its maximum for PM (the bottom of the swing under the handle).
The log holds no footholds, so the apex stands in for the pivot of the plan's Fig. 6; the
reference is shifted by the same :math:`x_{apex}`, so tracking errors in x stay visible.
Bottom: absolute CoM x [m] against :math:`\\dot x` [m/s] over the whole run.

The keyframe cell's apex-velocity interval (``v_cell`` of T^-1(q_k)) is a band of the mode's
colour; the measured apex velocity of the step is a ring at the apex.
"""

from __future__ import annotations

import io
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from wbl_mujoco.phase_space.figures import MODE_COLORS
from wbl_mujoco.record.atomic import write_bytes_atomic
from wbl_mujoco.spec.vocabulary import Mode

_MAX_STEP_LABELS = 30  # number the steps in the whole portrait up to this many steps


@dataclass(frozen=True)
class PortraitStep:
    """Sagittal samples of step k over its time interval.

    Attributes:
        k: step number.
        mode: locomotion mode p_k.
        x, xdot: measured CoM x [m] and xdot [m/s], world frame, shape (n,).
        x_ref, xdot_ref: reference CoM x [m] and xdot [m/s], shape (n,) (NaN where none).
        apex_velocity: measured apex velocity [m/s] of the step, NaN when not measured.
        v_cell: (lo, hi) apex-velocity bounds [m/s] of the keyframe cell T^-1(q_k), or None.
    """

    k: int
    mode: Mode
    x: np.ndarray
    xdot: np.ndarray
    x_ref: np.ndarray
    xdot_ref: np.ndarray
    apex_velocity: float = float("nan")
    v_cell: tuple[float, float] | None = None

    @property
    def has_samples(self) -> bool:
        return bool(np.isfinite(self.x).any() and np.isfinite(self.xdot).any())


def apex_index(mode: Mode, xdot: np.ndarray) -> int | None:
    """Index of the step's apex in ``xdot`` [m/s]: the maximum for PM, the minimum otherwise
    (NaNs ignored); None when there is no finite sample."""
    v = np.asarray(xdot, dtype=float)
    if not np.isfinite(v).any():
        return None
    return int(np.nanargmax(v) if mode is Mode.PM else np.nanargmin(v))


def _apex_x(step: PortraitStep) -> float:
    i = apex_index(step.mode, step.xdot)
    return float(step.x[i]) if i is not None else float("nan")


def portrait_png(steps: Sequence[PortraitStep], title: str = "",
                 events: Sequence[tuple[float, float]] = (), dpi: int = 130) -> bytes:
    """Draw the figure and return it as PNG bytes.

    Args:
        steps: the steps in order.
        title: appended to the bottom panel's title (e.g. the log's name).
        events: (CoM x [m], xdot [m/s]) where a monitor reported an event; drawn as diamonds
            on the whole portrait.
    """
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.lines import Line2D
    from matplotlib.patches import Patch, Rectangle
    from matplotlib.transforms import blended_transform_factory

    fig = plt.figure(figsize=(13, 8.5), dpi=dpi)
    grid = fig.add_gridspec(2, 4, height_ratios=(1.0, 1.25), hspace=0.38, wspace=0.28)
    tops = {m: fig.add_subplot(grid[0, i]) for i, m in enumerate(MODE_COLORS)}
    whole = fig.add_subplot(grid[1, :])
    counts = dict.fromkeys(MODE_COLORS, 0)
    bands: dict[Mode, set[tuple[float, float]]] = {m: set() for m in MODE_COLORS}
    label_steps = len(steps) <= _MAX_STEP_LABELS
    ruler = blended_transform_factory(whole.transData, whole.transAxes)
    for st in steps:
        if not st.has_samples:
            continue
        color = MODE_COLORS[st.mode]
        counts[st.mode] += 1
        x_apex = _apex_x(st)
        ax = tops[st.mode]
        ax.plot(st.x - x_apex, st.xdot, color=color, lw=1.4)
        ax.plot(st.x_ref - x_apex, st.xdot_ref, color=color, lw=1.0, ls="--", alpha=0.8)
        whole.plot(st.x, st.xdot, color=color, lw=1.7)
        whole.plot(st.x_ref, st.xdot_ref, color=color, lw=1.0, ls="--", alpha=0.8)
        first = int(np.flatnonzero(np.isfinite(st.x) & np.isfinite(st.xdot))[0])
        whole.plot([st.x[first]], [st.xdot[first]], "k.", ms=4)
        if st.v_cell is not None:
            lo, hi = st.v_cell
            bands[st.mode].add((lo, hi))
            x0, x1 = float(np.nanmin(st.x)), float(np.nanmax(st.x))
            whole.add_patch(Rectangle((x0, lo), x1 - x0, hi - lo, color=color, alpha=0.13,
                                      lw=0))
        if np.isfinite(st.apex_velocity):
            ax.plot([0.0], [st.apex_velocity], "o", mfc="white", mec="k", ms=5, mew=1.0)
            whole.plot([x_apex], [st.apex_velocity], "o", mfc="white", mec="k", ms=4.5,
                       mew=1.0, zorder=3)
        if label_steps:  # step numbers along the top edge, at the step's mean x
            whole.text(float(np.nanmean(st.x)), 0.97, str(st.k), transform=ruler, ha="center",
                       va="top", fontsize=8, color="0.3")
    for x, xd in events:
        whole.plot([x], [xd], "D", mfc="none", mec="k", ms=7, mew=1.2, zorder=4)
    for m, ax in tops.items():
        for lo, hi in sorted(bands[m]):
            ax.axhspan(lo, hi, color=MODE_COLORS[m], alpha=0.13, lw=0)
        n = counts[m]
        ax.set_title(f"{m}  ({n} step{'s' if n != 1 else ''})", color=MODE_COLORS[m],
                     fontweight="bold")
        ax.set_xlabel(r"$x - x_\mathrm{apex}$ [m]")
        ax.grid(alpha=0.3)
        ax.axvline(0.0, color="0.5", lw=0.6)
        if n == 0:
            ax.text(0.5, 0.5, "not used", ha="center", va="center", transform=ax.transAxes,
                    color="0.4")
            ax.set_xticks([])
            ax.set_yticks([])
    tops[Mode.PIPM].set_ylabel(r"CoM $\dot x$ [m/s]")
    whole.set_xlabel("CoM x [m]")
    whole.set_ylabel(r"CoM $\dot x$ [m/s]")
    whole.grid(alpha=0.3)
    whole.autoscale_view()
    if label_steps:  # head room for the step numbers
        lo, hi = whole.get_ylim()
        whole.set_ylim(lo, hi + 0.08 * (hi - lo))
        whole.text(0.0, 1.0, "step k ", transform=whole.transAxes, ha="right", va="bottom",
                   fontsize=8, color="0.3")
    used = [m for m in MODE_COLORS if counts[m]]
    handles: list[object] = [Line2D([], [], color=MODE_COLORS[m], lw=2, label=str(m))
                             for m in used]
    handles += [Line2D([], [], color="k", lw=1.5, label="measured"),
                Line2D([], [], color="k", lw=1.0, ls="--", label="reference"),
                Patch(color="0.5", alpha=0.3, label=r"keyframe cell $T^{-1}(q_k)$"),
                Line2D([], [], color="k", marker="o", mfc="white", ls="", label="measured apex"),
                Line2D([], [], color="k", marker=".", ls="", label="step start")]
    if events:
        handles.append(Line2D([], [], color="k", marker="D", mfc="none", ls="",
                              label="monitor event"))
    whole.legend(handles=handles, loc="upper center", bbox_to_anchor=(0.5, -0.13),
                 ncol=min(len(handles), 7), fontsize=9, frameon=False)
    whole.set_title(f"Sagittal CoM phase portrait, {len(steps)} steps"
                    + (f" ({title})" if title else ""))
    buf = io.BytesIO()
    fig.savefig(buf, format="png", bbox_inches="tight")
    plt.close(fig)
    return buf.getvalue()


def plot_portrait(steps: Sequence[PortraitStep], path: str | Path, title: str = "",
                  events: Sequence[tuple[float, float]] = ()) -> None:
    """:func:`portrait_png` written atomically to ``path``."""
    write_bytes_atomic(path, portrait_png(steps, title, events))
