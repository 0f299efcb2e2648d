"""The strategy as the closed loop steps it: ``reaction(inputs) -> outputs``."""

from __future__ import annotations

import copy
from collections.abc import Mapping

from wbl_mujoco.exceptions import AssumptionViolated, WblError
from wbl_mujoco.spec.gr1 import GR1Spec
from wbl_mujoco.spec.variables import Value
from wbl_mujoco.synth.automaton import Automaton, State


class Strategy:
    """Steps a synthesized Mealy machine.

    The first call picks the initial state whose env part equals the inputs; each later call
    follows the transition whose target's env part equals them. Inputs that match no
    transition break an environment assumption: with a spec, the error names the clauses.

    Args:
        automaton: the machine (from :func:`wbl_mujoco.synth.strategy.extract` or JSON).
        spec: the spec it implements, to name the broken assumption in errors.
    """

    def __init__(self, automaton: Automaton, spec: GR1Spec | None = None) -> None:
        self.automaton = automaton
        self.spec = spec
        self._env = automaton.env_vars
        self._sys = automaton.sys_vars
        self._domains = {v.name: v.domain for v in automaton.variables}
        self._initial = {self._key(automaton.states[i].valuation): i for i in automaton.initial}
        self._next = [
            {self._key(automaton.states[t].valuation): t for t in succ}
            for succ in automaton.successors
        ]
        self._state: int | None = None
        self.steps = 0

    def _key(self, valuation: Mapping[str, Value]) -> tuple[Value, ...]:
        return tuple(valuation[n] for n in self._env)

    @property
    def state(self) -> State | None:
        """The current automaton state (None before the first reaction)."""
        return None if self._state is None else self.automaton.states[self._state]

    @property
    def state_index(self) -> int | None:
        """Index of the current state in ``automaton.states`` (None before the first reaction)."""
        return self._state

    def fork(self) -> Strategy:
        """An independent stepper in the same state (the machine itself is shared)."""
        other = copy.copy(self)
        return other

    def reset(self) -> None:
        self._state = None
        self.steps = 0

    def reaction(self, inputs: Mapping[str, Value]) -> dict[str, Value]:
        """System outputs answering the environment's ``inputs`` (all env variables)."""
        missing = [n for n in self._env if n not in inputs]
        extra = [n for n in inputs if n not in self._domains or n in self._sys]
        if missing or extra:
            raise WblError(
                f"strategy inputs must be exactly {self._env}; missing {missing}, "
                f"unexpected {extra}"
            )
        for n in self._env:
            if inputs[n] not in self._domains[n]:
                raise WblError(f"input {n}={inputs[n]!r} is not in {self._domains[n]}")
        key = self._key(inputs)
        table = self._initial if self._state is None else self._next[self._state]
        target = table.get(key)
        if target is None:
            raise self._violation(inputs)
        self._state = target
        self.steps += 1
        return self.automaton.states[target].part(self._sys)

    def _violation(self, inputs: Mapping[str, Value]) -> AssumptionViolated:
        shown = ", ".join(f"{k}={inputs[k]}" for k in self._env)
        if self._state is None:
            where = "as initial inputs"
            labels = self.spec.env_violations(None, inputs) if self.spec else []
        else:
            prev = self.automaton.states[self._state].valuation
            where = "after " + ", ".join(f"{k}={v}" for k, v in prev.items())
            labels = self.spec.env_violations(prev, inputs) if self.spec else []
        clause = ", ".join(labels) if labels else None
        why = f"break environment assumption {clause}" if clause else "match no transition"
        return AssumptionViolated(f"inputs {shown} {where} {why}", clause=clause)
