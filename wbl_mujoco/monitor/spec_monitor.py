"""Every safety clause of the spec, evaluated on the discrete trace (e_k, q_k, s_k, p_k).

Guarantees (the system's init and safety clauses) and assumptions (the environment's) are
reported apart: a broken assumption voids the guarantee and is not the planner's failure.
The clauses are the spec's own (:mod:`wbl_mujoco.spec.wbl`), evaluated with the explicit
semantics of :func:`wbl_mujoco.spec.formula.evaluate`; nothing is restated here.
"""

from __future__ import annotations

from collections.abc import Mapping

from wbl_mujoco.monitor.base import Kind, Monitor, Violation
from wbl_mujoco.spec.gr1 import GR1Spec
from wbl_mujoco.spec.variables import Value


class SpecMonitor(Monitor):
    """Checks each new valuation against the previous one.

    Args:
        spec: the GR(1) spec whose init and safety clauses are checked.
    """

    name = "spec"

    def __init__(self, spec: GR1Spec) -> None:
        self.spec = spec
        self._prev: dict[str, Value] | None = None

    def reset(self) -> None:
        self._prev = None

    def observe(self, step: int, valuation: Mapping[str, Value],
                time: float = float("nan")) -> list[Violation]:
        """Check step ``step``'s full valuation (all spec variables)."""
        cur = dict(valuation)
        out: list[Violation] = []
        if self._prev is None:
            checks = (("env_init", Kind.ASSUMPTION), ("sys_init", Kind.GUARANTEE))
            args: tuple = (cur,)
        else:
            checks = (("env_safety", Kind.ASSUMPTION), ("sys_safety", Kind.GUARANTEE))
            args = (self._prev, cur)
        for section, kind in checks:
            for label in self.spec.violations(section, *args):
                out.append(Violation(
                    self.name, label, kind, step, time, dict(cur),
                    f"{section} clause {label} is false on "
                    + ", ".join(f"{k}={v}" for k, v in cur.items()),
                ))
        self._prev = cur
        return out
