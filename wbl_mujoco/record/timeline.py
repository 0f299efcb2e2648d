"""The paper's Fig. 7: environment actions, system actions and keyframes over the steps."""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from wbl_mujoco.record.atomic import write_bytes_atomic  # noqa: E402
from wbl_mujoco.run.trace import DiscreteStep  # noqa: E402
from wbl_mujoco.spec.vocabulary import STOP, EnvAction, SysAction  # noqa: E402

ENV_ORDER = list(EnvAction)  # paper Eq. (5) order, indexed 0..5 as in its Figs. 5 and 7
SYS_ORDER = list(SysAction)  # paper Eq. (6) order


def keyframe_axis_index(level: int | None, special: str | None, n: int) -> int:
    """The paper's Fig. 7 axis: 0 = stop, 1..N = the levels, N + 1 = swing."""
    if special is not None:
        return 0 if special == STOP else n + 1
    return int(level or 0) + 1


def plot_timeline(steps: Sequence[DiscreteStep], out: str | Path, n_levels: int = 3,
                  title: str = "") -> None:
    """Three panels over step k: e_k, s_k, and q_k's apex-velocity and step-length levels;
    steps with a stair crack or a human are shaded. Writes a PNG atomically."""
    ks = [s.k for s in steps]
    fig, axes = plt.subplots(3, 1, figsize=(11, 6.5), sharex=True)
    ax_e, ax_q, ax_s = axes
    ax_e.step(ks, [ENV_ORDER.index(s.e) for s in steps], where="mid", color="tab:blue")
    ax_e.set_yticks(range(len(ENV_ORDER)), [e.value for e in ENV_ORDER])
    ax_e.set_ylabel("environment e")
    v = [keyframe_axis_index(s.q.v, s.q.special, n_levels) for s in steps]
    l = [keyframe_axis_index(s.q.l, s.q.special, n_levels) for s in steps]
    ax_q.step(ks, v, where="mid", color="tab:red", label="apex velocity level")
    ax_q.step(ks, l, where="mid", color="tab:green", ls="--", label="step length level")
    labels = ["stop"] + [f"L{i}" for i in range(n_levels)] + ["swing"]
    ax_q.set_yticks(range(n_levels + 2), labels)
    ax_q.set_ylabel("keyframe q")
    ax_q.legend(loc="upper right", fontsize=8, ncol=2)
    ax_s.step(ks, [SYS_ORDER.index(s.s) for s in steps], where="mid", color="tab:purple")
    ax_s.set_yticks(range(len(SYS_ORDER)), [a.value for a in SYS_ORDER])
    ax_s.set_ylabel("contact action s")
    ax_s.set_xlabel("step k")
    for s in steps:
        if not s.e.is_normal:
            color = "tab:orange" if s.e is EnvAction.SC else "tab:gray"
            for ax in axes:
                ax.axvspan(s.k - 0.5, s.k + 0.5, color=color, alpha=0.25, lw=0)
    for ax in axes:
        ax.grid(alpha=0.3)
    if title:
        fig.suptitle(title)
    fig.tight_layout()
    import io

    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=110)
    plt.close(fig)
    write_bytes_atomic(out, buf.getvalue())
