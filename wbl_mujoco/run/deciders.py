"""Who answers the environment's move (e_k, q_k) with the system's (s_k, p_k).

- :class:`AutomatonDecider`: the synthesized strategy (:class:`~wbl_mujoco.synth.runtime.Strategy`),
  the planner of the paper. A move no transition answers breaks an environment assumption and
  raises :class:`~wbl_mujoco.exceptions.AssumptionViolated` naming the clauses.
- :class:`RuleDecider`: a fixed table e -> s, for the baselines (:mod:`.baselines`).

Both can be forked: the executive predicts the answers to the moves it senses ahead on a fork
and commits only the move of the step that starts.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Protocol

from wbl_mujoco.spec.vocabulary import MODE_OF_ACTION, EnvAction, Keyframe, Mode, SysAction
from wbl_mujoco.synth.runtime import Strategy


class Decider(Protocol):
    """Answers moves one at a time (stateful)."""

    name: str

    def react(self, e: EnvAction, q: Keyframe) -> tuple[SysAction, Mode]:
        """The system's (s, p) for the environment's (e, q); advances the decider's state."""
        ...

    def fork(self) -> Decider:
        """An independent copy in the same state (for predictions)."""
        ...

    @property
    def state(self) -> int | None:
        """The automaton state index after the last reaction, None when there is none."""
        ...


class AutomatonDecider:
    """The synthesized Mealy machine as the decider."""

    name = "automaton"

    def __init__(self, strategy: Strategy) -> None:
        self.strategy = strategy

    def __repr__(self) -> str:
        return f"AutomatonDecider(state={self.state})"

    def react(self, e: EnvAction, q: Keyframe) -> tuple[SysAction, Mode]:
        out = self.strategy.reaction({"e": e.value, "q": q.name})
        return SysAction(str(out["s"])), Mode(str(out["p"]))

    def fork(self) -> AutomatonDecider:
        return AutomatonDecider(self.strategy.fork())

    @property
    def state(self) -> int | None:
        return self.strategy.state_index


class RuleDecider:
    """A fixed table from the environment action to the contact action; the mode is the
    action's (MODE_OF_ACTION). Keyframes are ignored."""

    def __init__(self, name: str, table: Mapping[EnvAction, SysAction]) -> None:
        self.name = name
        self.table = dict(table)

    def __repr__(self) -> str:
        return f"RuleDecider({self.name!r})"

    def react(self, e: EnvAction, q: Keyframe) -> tuple[SysAction, Mode]:
        s = self.table[e]
        return s, MODE_OF_ACTION[s]

    def fork(self) -> RuleDecider:
        return self

    @property
    def state(self) -> int | None:
        return None
