"""GR(1) specifications (Bloem et al., JCSS 2012; paper Eq. (3)-(4)).

    (theta_e & G rho_e & AND_i GF J^e_i)  ->  (theta_s & G rho_s & AND_j GF J^s_j)

Each conjunct is a labelled :class:`Clause` so that monitors, diagnoses and error messages can
name it ("S0", "S5", "phi_q", ...). Semantics: Mealy (the system sees the environment's next
values before choosing its own), initial condition "for every env init there is a sys init".
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from dataclasses import dataclass, field

from wbl_mujoco.exceptions import SpecError
from wbl_mujoco.spec.formula import Formula, evaluate, support
from wbl_mujoco.spec.variables import Owner, Value, Variable

SECTIONS = ("env_init", "sys_init", "env_safety", "sys_safety", "env_liveness", "sys_liveness")


@dataclass(frozen=True)
class Clause:
    """A labelled conjunct of one section. Several clauses may share a label (a family)."""

    label: str
    formula: Formula
    text: str = ""  # human-readable origin, e.g. the paper's formula

    def __str__(self) -> str:
        return f"[{self.label}] {self.formula}"


@dataclass
class GR1Spec:
    """A GR(1) game: variables and the six sections of clauses.

    Safety clauses may read next values (X); init and liveness clauses read the current ones.
    The environment's safety may read the system's current values but not its next ones.
    """

    variables: dict[str, Variable] = field(default_factory=dict)
    env_init: list[Clause] = field(default_factory=list)
    sys_init: list[Clause] = field(default_factory=list)
    env_safety: list[Clause] = field(default_factory=list)
    sys_safety: list[Clause] = field(default_factory=list)
    env_liveness: list[Clause] = field(default_factory=list)
    sys_liveness: list[Clause] = field(default_factory=list)
    name: str = "spec"

    # -- construction ----------------------------------------------------------------------
    def declare(self, var: Variable) -> Variable:
        if var.name in self.variables:
            raise SpecError(f"variable {var.name!r} declared twice")
        self.variables[var.name] = var
        return var

    def add(self, section: str, label: str, formula: Formula, text: str = "") -> None:
        """Append a clause to ``section`` (one of :data:`SECTIONS`) after checking it."""
        if section not in SECTIONS:
            raise ValueError(f"unknown section {section!r}; sections: {', '.join(SECTIONS)}")
        self._check(section, label, formula)
        getattr(self, section).append(Clause(label, formula, text))

    def _check(self, section: str, label: str, formula: Formula) -> None:
        cur, nxt = support(formula)
        for name in cur | nxt:
            if name not in self.variables:
                raise SpecError(f"clause {label} in {section} reads undeclared variable {name!r}")
        if nxt and not section.endswith("safety"):
            raise SpecError(f"clause {label} in {section} may not use X (next)")
        if section == "env_safety":
            bad = sorted(n for n in nxt if self.variables[n].owner is Owner.SYS)
            if bad:
                raise SpecError(
                    f"env safety clause {label} reads next values of system variables {bad}"
                )

    # -- queries ---------------------------------------------------------------------------
    def owned(self, owner: Owner) -> list[Variable]:
        return [v for v in self.variables.values() if v.owner is owner]

    @property
    def env_vars(self) -> list[Variable]:
        return self.owned(Owner.ENV)

    @property
    def sys_vars(self) -> list[Variable]:
        return self.owned(Owner.SYS)

    def clauses(self) -> Iterable[tuple[str, Clause]]:
        for section in SECTIONS:
            for c in getattr(self, section):
                yield section, c

    def labels(self, section: str) -> list[str]:
        return list(dict.fromkeys(c.label for c in getattr(self, section)))

    def violations(
        self,
        section: str,
        current: Mapping[str, Value],
        next_: Mapping[str, Value] | None = None,
    ) -> list[str]:
        """Labels of the clauses of ``section`` false on (current, next_), in order, once each.

        Init and liveness sections are evaluated on ``current`` alone. A clause reading a
        variable absent from the valuations raises SpecError naming it.
        """
        out: list[str] = []
        for c in getattr(self, section):
            if c.label in out:
                continue
            try:
                ok = evaluate(c.formula, current, next_)
            except KeyError as exc:
                raise SpecError(f"clause {c.label} needs a value for {exc.args[0]}") from None
            if not ok:
                out.append(c.label)
        return out

    def env_violations(
        self, prev: Mapping[str, Value] | None, cur: Mapping[str, Value]
    ) -> list[str]:
        """Environment assumptions broken by the env values ``cur`` following ``prev``.

        ``prev=None`` checks the initial condition (label of each failing env_init clause).
        Only the environment's clauses are evaluated, so the valuations need only the
        variables those clauses read.
        """
        if prev is None:
            return self.violations("env_init", cur)
        return self.violations("env_safety", prev, cur)

    def __repr__(self) -> str:
        sizes = ", ".join(f"{s}={len(getattr(self, s))}" for s in SECTIONS)
        return f"GR1Spec({self.name!r}, vars={list(self.variables)}, {sizes})"
