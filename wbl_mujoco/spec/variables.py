"""Finite-domain variables of a GR(1) game, owned by the environment or the system.

A domain is booleans, an enumeration of names, or a bounded integer range. Every value has an
index 0..size-1 in its domain; the BDD encoding in :mod:`wbl_mujoco.synth.encoding` uses the
index, formulas and automata use the value.
"""

from __future__ import annotations

import enum
from collections.abc import Iterable
from dataclasses import dataclass

Value = bool | int | str


class Owner(enum.StrEnum):
    ENV = "env"
    SYS = "sys"


@dataclass(frozen=True)
class Domain:
    """Values a variable ranges over, in index order.

    Use :meth:`boolean`, :meth:`enum` or :meth:`integers` to build one.
    """

    kind: str  # "bool" | "enum" | "int"
    values: tuple[Value, ...]

    @staticmethod
    def boolean() -> Domain:
        return Domain("bool", (False, True))

    @staticmethod
    def enum(names: Iterable[str]) -> Domain:
        vals = tuple(names)
        if not vals:
            raise ValueError("an enumeration needs at least one value")
        if len(set(vals)) != len(vals):
            raise ValueError(f"duplicate values in enumeration {vals}")
        return Domain("enum", vals)

    @staticmethod
    def integers(lo: int, hi: int) -> Domain:
        if hi < lo:
            raise ValueError(f"empty integer range [{lo}, {hi}]")
        return Domain("int", tuple(range(lo, hi + 1)))

    @property
    def size(self) -> int:
        return len(self.values)

    def index(self, value: Value) -> int:
        """Index of ``value``; raises ValueError when it is not in the domain."""
        if self.kind == "bool":
            if isinstance(value, bool):
                return int(value)
        elif self.kind == "int":
            if isinstance(value, int) and not isinstance(value, bool):
                lo = self.values[0]
                if lo <= value <= self.values[-1]:
                    return value - lo  # type: ignore[operator]
        elif isinstance(value, str) and value in self.values:
            return self.values.index(value)
        raise ValueError(f"{value!r} is not in {self}")

    def __contains__(self, value: object) -> bool:
        try:
            self.index(value)  # type: ignore[arg-type]
        except ValueError:
            return False
        return True

    def __str__(self) -> str:
        if self.kind == "bool":
            return "boolean"
        if self.kind == "int":
            return f"[{self.values[0]}, {self.values[-1]}]"
        return "{" + ", ".join(map(str, self.values)) + "}"


@dataclass(frozen=True)
class Variable:
    """A game variable: its name, who sets it, and its domain."""

    name: str
    owner: Owner
    domain: Domain

    def __repr__(self) -> str:
        return f"Variable({self.name!r}, {self.owner.value}, {self.domain})"
