"""Propositional formulas over current and next ("X") values of finite-domain variables.

The abstract syntax is small: constants, atoms ``var op value`` (op in =, !=, <, <=, >, >=)
over the current or the next value of a variable, atoms comparing two variables, and the
connectives !, &, |, ->, <->. ``X f`` is not a node: it is pushed into the atoms of f when the
formula is built (GR(1) safety needs only one step of lookahead), so an atom knows whether it
reads the current or the next value.

:func:`evaluate` is the explicit semantics used by monitors, the model checker and error
messages; the BDD compiler in :mod:`wbl_mujoco.synth.encoding` is the symbolic one.
"""

from __future__ import annotations

import operator
from collections.abc import Callable, Iterator, Mapping
from dataclasses import dataclass

from wbl_mujoco.spec.variables import Value

COMPARISONS: dict[str, Callable[[object, object], bool]] = {
    "=": operator.eq,
    "!=": operator.ne,
    "<": operator.lt,
    "<=": operator.le,
    ">": operator.gt,
    ">=": operator.ge,
}


class Formula:
    """Base class of formula nodes (immutable). Supports ``&``, ``|``, ``~`` for building."""

    def __and__(self, other: Formula) -> Formula:
        return And((self, other))

    def __or__(self, other: Formula) -> Formula:
        return Or((self, other))

    def __invert__(self) -> Formula:
        return Not(self)


@dataclass(frozen=True)
class Const(Formula):
    value: bool

    def __str__(self) -> str:
        return "true" if self.value else "false"


TRUE = Const(True)
FALSE = Const(False)


@dataclass(frozen=True)
class Atom(Formula):
    """``var op value``, reading the next value of var when ``next`` is True."""

    var: str
    op: str
    value: Value
    next: bool = False

    def __str__(self) -> str:
        name = f"X {self.var}" if self.next else self.var
        if isinstance(self.value, bool):
            if (self.op == "=") == self.value:
                return name
            return f"!{name}"
        return f"{name} {self.op} {self.value}"


@dataclass(frozen=True)
class VarCompare(Formula):
    """``left op right`` between two variables (current or next values)."""

    left: str
    op: str
    right: str
    left_next: bool = False
    right_next: bool = False

    def __str__(self) -> str:
        lhs = f"X {self.left}" if self.left_next else self.left
        rhs = f"X {self.right}" if self.right_next else self.right
        return f"{lhs} {self.op} {rhs}"


@dataclass(frozen=True)
class Not(Formula):
    arg: Formula

    def __str__(self) -> str:
        return f"!{_paren(self.arg)}"


@dataclass(frozen=True)
class And(Formula):
    args: tuple[Formula, ...]

    def __str__(self) -> str:
        return " & ".join(_paren(a) for a in self.args) if self.args else "true"


@dataclass(frozen=True)
class Or(Formula):
    args: tuple[Formula, ...]

    def __str__(self) -> str:
        return " | ".join(_paren(a) for a in self.args) if self.args else "false"


@dataclass(frozen=True)
class Implies(Formula):
    lhs: Formula
    rhs: Formula

    def __str__(self) -> str:
        return f"{_paren(self.lhs)} -> {_paren(self.rhs)}"


@dataclass(frozen=True)
class Iff(Formula):
    lhs: Formula
    rhs: Formula

    def __str__(self) -> str:
        return f"{_paren(self.lhs)} <-> {_paren(self.rhs)}"


def _paren(f: Formula) -> str:
    if isinstance(f, (Const, Atom, Not, VarCompare)):
        return str(f)
    return f"({f})"


# Builders with the names of the paper's notation.
def eq(var: str, value: Value) -> Atom:
    return Atom(var, "=", value)


def ne(var: str, value: Value) -> Atom:
    return Atom(var, "!=", value)


def member(var: str, values: object) -> Formula:
    """``var in {values}``."""
    vals = tuple(values)  # type: ignore[call-overload]
    return Or(tuple(Atom(var, "=", v) for v in vals)) if len(vals) != 1 else eq(var, vals[0])


def conj(args: object) -> Formula:
    items = tuple(args)  # type: ignore[call-overload]
    return items[0] if len(items) == 1 else And(items)


def disj(args: object) -> Formula:
    items = tuple(args)  # type: ignore[call-overload]
    return items[0] if len(items) == 1 else Or(items)


def implies(a: Formula, b: Formula) -> Formula:
    return Implies(a, b)


def iff(a: Formula, b: Formula) -> Formula:
    return Iff(a, b)


def X(f: Formula) -> Formula:
    """The next-step operator: the same formula over the next values of its variables.

    Raises ValueError on ``X X f`` (GR(1) transitions look one step ahead only).
    """
    if isinstance(f, Const):
        return f
    if isinstance(f, Atom):
        if f.next:
            raise ValueError(f"nested X on {f}")
        return Atom(f.var, f.op, f.value, True)
    if isinstance(f, VarCompare):
        if f.left_next or f.right_next:
            raise ValueError(f"nested X on {f}")
        return VarCompare(f.left, f.op, f.right, True, True)
    if isinstance(f, Not):
        return Not(X(f.arg))
    if isinstance(f, And):
        return And(tuple(X(a) for a in f.args))
    if isinstance(f, Or):
        return Or(tuple(X(a) for a in f.args))
    if isinstance(f, Implies):
        return Implies(X(f.lhs), X(f.rhs))
    if isinstance(f, Iff):
        return Iff(X(f.lhs), X(f.rhs))
    raise TypeError(f"not a formula: {f!r}")


def atoms(f: Formula) -> Iterator[Atom | VarCompare]:
    """All atoms of f, depth first."""
    if isinstance(f, (Atom, VarCompare)):
        yield f
    elif isinstance(f, Not):
        yield from atoms(f.arg)
    elif isinstance(f, (And, Or)):
        for a in f.args:
            yield from atoms(a)
    elif isinstance(f, (Implies, Iff)):
        yield from atoms(f.lhs)
        yield from atoms(f.rhs)


def support(f: Formula) -> tuple[set[str], set[str]]:
    """(variables read at the current step, variables read at the next step)."""
    cur: set[str] = set()
    nxt: set[str] = set()
    for a in atoms(f):
        if isinstance(a, Atom):
            (nxt if a.next else cur).add(a.var)
        else:
            (nxt if a.left_next else cur).add(a.left)
            (nxt if a.right_next else cur).add(a.right)
    return cur, nxt


def evaluate(
    f: Formula, current: Mapping[str, Value], next_: Mapping[str, Value] | None = None
) -> bool:
    """Truth of f on a pair of consecutive valuations (``next_`` needed only if f uses X).

    Raises KeyError naming the variable when a valuation lacks one that f reads.
    """
    if isinstance(f, Const):
        return f.value
    if isinstance(f, Atom):
        val = _lookup(f.var, f.next, current, next_)
        return COMPARISONS[f.op](val, f.value)
    if isinstance(f, VarCompare):
        lhs = _lookup(f.left, f.left_next, current, next_)
        rhs = _lookup(f.right, f.right_next, current, next_)
        return COMPARISONS[f.op](lhs, rhs)
    if isinstance(f, Not):
        return not evaluate(f.arg, current, next_)
    if isinstance(f, And):
        return all(evaluate(a, current, next_) for a in f.args)
    if isinstance(f, Or):
        return any(evaluate(a, current, next_) for a in f.args)
    if isinstance(f, Implies):
        return (not evaluate(f.lhs, current, next_)) or evaluate(f.rhs, current, next_)
    if isinstance(f, Iff):
        return evaluate(f.lhs, current, next_) == evaluate(f.rhs, current, next_)
    raise TypeError(f"not a formula: {f!r}")


def _lookup(
    var: str, nxt: bool, current: Mapping[str, Value], next_: Mapping[str, Value] | None
) -> Value:
    if nxt:
        if next_ is None:
            raise KeyError(f"X {var} read without a next valuation")
        return next_[var]
    return current[var]
