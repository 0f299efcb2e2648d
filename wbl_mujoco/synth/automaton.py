"""Explicit Mealy machines: the synthesized strategy as states and labelled transitions.

A state carries the full valuation of the game variables after a step and the liveness
counter j (which system goal the strategy is heading for). A transition s -> t is taken when
the environment's next values equal t's env part (its inputs); the system then answers with
t's sys part (its outputs).

JSON schema ``wbl-automaton/1``::

    {"format": "wbl-automaton/1",
     "spec": "<spec name>",
     "variables": [{"name": "e", "owner": "env", "kind": "enum", "values": ["md", ...]}, ...],
     "env_vars": ["e", "q"], "sys_vars": ["s", "p"],
     "sys_goals": ["<label>", ...],
     "states": [{"id": 0, "valuation": {"e": "md", ...}, "goal": 0}, ...],
     "initial": [0, 3, ...],
     "transitions": [{"from": 0, "to": 5, "inputs": {"e": ..., "q": ...},
                      "outputs": {"s": ..., "p": ...}}, ...]}

Integer and boolean values are JSON numbers and booleans; enumeration values are strings.
"""

from __future__ import annotations

import json
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from wbl_mujoco.exceptions import SpecError
from wbl_mujoco.spec.variables import Domain, Owner, Value, Variable

FORMAT = "wbl-automaton/1"


@dataclass(frozen=True)
class State:
    id: int
    valuation: Mapping[str, Value]
    goal: int

    def part(self, names: Sequence[str]) -> dict[str, Value]:
        return {n: self.valuation[n] for n in names}


@dataclass
class Automaton:
    """A Mealy machine over the variables of a GR(1) spec.

    Attributes:
        spec_name: name of the spec it implements.
        variables: the game variables in declaration order.
        states: states indexed by id.
        initial: ids of the initial states (one per env initial valuation).
        successors: successors[id] = ids of the states reachable in one step.
        sys_goals: labels of the system liveness goals, indexed by the counter.
    """

    spec_name: str
    variables: list[Variable]
    states: list[State]
    initial: list[int]
    successors: list[list[int]]
    sys_goals: list[str] = field(default_factory=list)

    @property
    def env_vars(self) -> list[str]:
        return [v.name for v in self.variables if v.owner is Owner.ENV]

    @property
    def sys_vars(self) -> list[str]:
        return [v.name for v in self.variables if v.owner is Owner.SYS]

    @property
    def n_transitions(self) -> int:
        return sum(len(s) for s in self.successors)

    def __repr__(self) -> str:
        return (f"Automaton({self.spec_name!r}, states={len(self.states)}, "
                f"transitions={self.n_transitions}, initial={len(self.initial)})")

    # -- JSON ------------------------------------------------------------------------------
    def to_json(self) -> dict[str, Any]:
        env, sys_ = self.env_vars, self.sys_vars
        return {
            "format": FORMAT,
            "spec": self.spec_name,
            "variables": [
                {"name": v.name, "owner": v.owner.value, "kind": v.domain.kind,
                 "values": list(v.domain.values)}
                for v in self.variables
            ],
            "env_vars": env,
            "sys_vars": sys_,
            "sys_goals": list(self.sys_goals),
            "states": [
                {"id": s.id, "valuation": dict(s.valuation), "goal": s.goal} for s in self.states
            ],
            "initial": list(self.initial),
            "transitions": [
                {"from": s.id, "to": t, "inputs": self.states[t].part(env),
                 "outputs": self.states[t].part(sys_)}
                for s in self.states
                for t in self.successors[s.id]
            ],
        }

    def dump(self, path: str | Path) -> None:
        Path(path).write_text(json.dumps(self.to_json(), indent=1) + "\n")

    @classmethod
    def from_json(cls, data: Mapping[str, Any], source: str = "<json>") -> Automaton:
        """Inverse of :meth:`to_json`; SpecError naming the field on malformed input."""
        try:
            if data.get("format") != FORMAT:
                raise SpecError(f"{source}: not a {FORMAT} file (format={data.get('format')!r})")
            variables = []
            for v in data["variables"]:
                kind = v["kind"]
                vals = v["values"]
                dom = (Domain.boolean() if kind == "bool" else
                       Domain.integers(vals[0], vals[-1]) if kind == "int" else Domain.enum(vals))
                variables.append(Variable(v["name"], Owner(v["owner"]), dom))
            states = [State(int(s["id"]), dict(s["valuation"]), int(s.get("goal", 0)))
                      for s in data["states"]]
            for i, s in enumerate(states):
                if s.id != i:
                    raise SpecError(f"{source}: states[{i}] has id {s.id}; ids must be 0..n-1")
            succ: list[list[int]] = [[] for _ in states]
            for k, t in enumerate(data["transitions"]):
                a, b = int(t["from"]), int(t["to"])
                if not (0 <= a < len(states) and 0 <= b < len(states)):
                    raise SpecError(f"{source}: transitions[{k}] refers to a missing state")
                succ[a].append(b)
            initial = [int(i) for i in data["initial"]]
            return cls(str(data.get("spec", "spec")), variables, states, initial, succ,
                       list(data.get("sys_goals", [])))
        except (KeyError, TypeError, ValueError) as exc:
            raise SpecError(f"{source}: malformed automaton ({type(exc).__name__}: {exc})") \
                from None

    @classmethod
    def load(cls, path: str | Path) -> Automaton:
        p = Path(path)
        try:
            data = json.loads(p.read_text())
        except OSError as exc:
            raise SpecError(f"cannot read {p}: {exc.strerror}") from None
        except json.JSONDecodeError as exc:
            raise SpecError(f"{p}:{exc.lineno}:{exc.colno}: invalid JSON: {exc.msg}") from None
        return cls.from_json(data, str(p))

    # -- DOT -------------------------------------------------------------------------------
    def to_dot(self) -> str:
        """Graphviz DOT: nodes labelled with their valuation, initial states doubled."""
        lines = [f'digraph "{self.spec_name}" {{', "  rankdir=LR;", "  node [shape=box];"]
        init = set(self.initial)
        for s in self.states:
            label = "\\n".join(f"{k}={v}" for k, v in s.valuation.items())
            if len(self.sys_goals) > 1:
                label += f"\\nj={s.goal}"
            shape = ", peripheries=2" if s.id in init else ""
            lines.append(f'  s{s.id} [label="{s.id}\\n{label}"{shape}];')
        for s in self.states:
            for t in self.successors[s.id]:
                lines.append(f"  s{s.id} -> s{t};")
        lines.append("}")
        return "\n".join(lines) + "\n"
