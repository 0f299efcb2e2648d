"""Planner inputs: one step command per discrete step k (DESIGN.md section 5).

Step k goes from tread ``from_tread`` (where its stance foot stands) to tread ``to_tread``
(where its swing foot lands at the step's closing contact switch): the next tread for a normal
step, the same tread for a stop (``ha``: the free foot closes beside the stance foot), and the
tread after the gap for a swing (``sc``: the robot hangs from the handle above the gap).
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass
from types import MappingProxyType
from typing import Protocol

from wbl_mujoco.phase_space.errors import PlanError
from wbl_mujoco.spec.vocabulary import (
    MODE_OF_ACTION,
    EnvAction,
    Keyframe,
    Mode,
    SysAction,
)

# A deterministic valid (s, p) per environment action, for planning without the automaton.
DEFAULT_ACTION: MappingProxyType[EnvAction, SysAction] = MappingProxyType({
    EnvAction.MD: SysAction.LH_AN,
    EnvAction.MU: SysAction.LH_AN,
    EnvAction.HU: SysAction.LH_AH,
    EnvAction.HD: SysAction.LH_AF,
    EnvAction.SC: SysAction.LN_AF,
    EnvAction.HA: SysAction.LD_AF,
})


@dataclass(frozen=True)
class StepCommand:
    """One discrete step (e_k, q_k, s_k, p_k) with the treads it goes from and to.

    Raises PlanError when the step cannot be planned: p is not the mode of s, the kind of
    motion does not fit e (a swing exactly over a crack, a stop exactly for a human: PM iff
    e = sc, SLM iff e = ha), q does not match e (S6, S7), or the treads do not fit the kind of
    step. Which contact action the spec allows for e (S1: the arm on a huge rise) is not
    checked here: a baseline may break it, and the spec monitor is the judge.
    """

    k: int
    e: EnvAction
    q: Keyframe
    s: SysAction
    p: Mode
    from_tread: int
    to_tread: int

    def __post_init__(self) -> None:
        where = f"step {self.k} (e={self.e}, q={self.q}, s={self.s}, p={self.p})"
        if (self.p is Mode.PM) != (self.e is EnvAction.SC) or \
                (self.p is Mode.SLM) != (self.e is EnvAction.HA):
            raise PlanError(f"{where}: a {self.e} step cannot be planned in mode {self.p} "
                            "(PM exactly over a crack, SLM exactly for a human)")
        if MODE_OF_ACTION[self.s] is not self.p:
            raise PlanError(f"{where}: the mode of s={self.s} is {MODE_OF_ACTION[self.s]}")
        if (self.e is EnvAction.SC) != (self.q.special == "swing"):
            raise PlanError(f"{where}: q = swing exactly when e = sc (S6)")
        if (self.e is EnvAction.HA) != (self.q.special == "stop"):
            raise PlanError(f"{where}: q = stop exactly when e = ha (S7)")
        gap = {EnvAction.HA: 0, EnvAction.SC: 2}.get(self.e, 1)
        if self.to_tread - self.from_tread != gap:
            raise PlanError(f"{where}: goes from tread {self.from_tread} to {self.to_tread}; "
                            f"a {self.e} step spans {gap} tread(s)")


class _StepLike(Protocol):
    k: int
    e: EnvAction
    q: Keyframe
    from_tread: int
    to_tread: int


def commands_from_steps(steps: Iterable[_StepLike]) -> tuple[StepCommand, ...]:
    """Step commands for intended steps (fields k, e, q, from_tread, to_tread) with the
    deterministic (s, p) of :data:`DEFAULT_ACTION`."""
    out = []
    for st in steps:
        s = DEFAULT_ACTION[st.e]
        out.append(StepCommand(st.k, st.e, st.q, s, MODE_OF_ACTION[s], st.from_tread,
                               st.to_tread))
    return tuple(out)
