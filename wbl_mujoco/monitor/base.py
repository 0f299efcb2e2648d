"""Monitors read the run and report violations; they never act on it (DESIGN.md section 6)."""

from __future__ import annotations

import abc
import enum
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any


class Kind(enum.StrEnum):
    """What a violation voids: a system guarantee, an environment assumption (not the
    planner's failure), the simulation relation (Definition 6), or a physical requirement."""

    GUARANTEE = "guarantee"
    ASSUMPTION = "assumption"
    RELATION = "relation"
    PHYSICAL = "physical"


@dataclass(frozen=True)
class Violation:
    """One monitor event.

    Attributes:
        monitor: name of the monitor that saw it.
        clause: label of the violated clause or requirement (e.g. "S1", "fall").
        kind: see :class:`Kind`.
        step: discrete step k during which it happened.
        time: simulation time [s] (NaN for purely discrete monitors without a clock).
        values: the values seen, by name.
        message: one line for people.
    """

    monitor: str
    clause: str
    kind: Kind
    step: int
    time: float
    values: Mapping[str, Any] = field(default_factory=dict)
    message: str = ""

    def __str__(self) -> str:
        t = "" if self.time != self.time else f" t={self.time:.3f}s"  # NaN check
        return f"[{self.monitor}] {self.kind} {self.clause} at step {self.step}{t}: {self.message}"


class Monitor(abc.ABC):
    """Base class: ``observe(...) -> list[Violation]``, ``[]`` meaning all holds."""

    name: str = "monitor"

    @abc.abstractmethod
    def observe(self, *args: Any, **kwargs: Any) -> list[Violation]:
        """Read one observation and return the violations it reveals."""

    def __repr__(self) -> str:
        return f"{type(self).__name__}()"
