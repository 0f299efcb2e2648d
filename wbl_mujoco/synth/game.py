"""A GR(1) specification compiled to BDDs: the game the fixpoints of :mod:`.fixpoint` solve.

Notation (Bloem et al. 2012): x env variables, y sys variables, primes for next values.

    theta_e(x), theta_s(x, y)        initial conditions
    rho_e(x, y, x'), rho_s(x, y, x', y')   the players' transition relations
    J^e_i(x, y), J^s_j(x, y)         liveness goals (a missing side counts as one goal "true")

The players' relations include the domain constraints of their next values, and every set
of states is kept inside the domain of the current values (``states``).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from wbl_mujoco.spec.gr1 import GR1Spec
from wbl_mujoco.spec.variables import Owner
from wbl_mujoco.synth.encoding import BDDManager, Encoding

try:  # one CUDD call for "exists y'. rho_s & Z'", the innermost operation of every fixpoint
    from dd.cudd import and_exists as _and_exists
except ImportError:  # pragma: no cover
    _and_exists = None


GOAL = "_goal"  # name of the strategy's liveness counter in the encoding


@dataclass
class Game:
    enc: Encoding
    states: Any  # in-domain current states
    theta_e: Any
    theta_s: Any
    rho_e: Any
    rho_s: Any
    env_goals: list[Any]
    sys_goals: list[Any]
    env_goal_labels: list[str]
    sys_goal_labels: list[str]

    @property
    def bdd(self) -> Any:
        return self.enc.bdd

    @classmethod
    def from_spec(cls, spec: GR1Spec, bdd: BDDManager | None = None) -> Game:
        # The strategy's goal counter j is declared up front so that all BDDs share one order.
        enc = Encoding(spec, bdd, extra={GOAL: max(1, len(spec.sys_liveness))})
        env_names = enc.owner_names(Owner.ENV)
        sys_names = enc.owner_names(Owner.SYS)
        states = enc.domain(env_names) & enc.domain(sys_names)
        theta_e = enc.compile_all(spec.env_init) & enc.domain(env_names)
        theta_s = enc.compile_all(spec.sys_init) & enc.domain(sys_names)
        rho_e = enc.compile_all(spec.env_safety) & enc.domain(env_names, nxt=True)
        rho_s = enc.compile_all(spec.sys_safety) & enc.domain(sys_names, nxt=True)
        env_goals = [enc.compile(c.formula) for c in spec.env_liveness] or [enc.bdd.true]
        sys_goals = [enc.compile(c.formula) for c in spec.sys_liveness] or [enc.bdd.true]
        env_labels = [c.label for c in spec.env_liveness] or ["true"]
        sys_labels = [c.label for c in spec.sys_liveness] or ["true"]
        return cls(enc, states, theta_e, theta_s, rho_e, rho_s, env_goals, sys_goals,
                   env_labels, sys_labels)

    def exists_sys_move(self, target_next: Any) -> Any:
        """exists y'. rho_s & target' (target already primed), over (x, y, x')."""
        if _and_exists is not None:
            return _and_exists(self.rho_s, target_next, self.enc.sys_next)
        return self.bdd.exist(self.enc.sys_next, self.rho_s & target_next)
