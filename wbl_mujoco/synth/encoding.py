"""Binary encoding of finite-domain variables and formulas into BDDs (dd.cudd by default).

A variable with a domain of size k gets ceil(log2 k) bits (at least one), named ``name@i``
for the current value and ``name@i'`` for the next one; current and next bits are declared
interleaved, the usual good order for transition relations. Value index j is the binary
number of the bits (bit 0 least significant). Indices >= k are outside the domain: the
``domain`` constraints exclude them, and the game solver conjoins them to the players' moves.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Mapping
from typing import Any, Protocol

from wbl_mujoco.spec.formula import (
    COMPARISONS,
    And,
    Atom,
    Const,
    Formula,
    Iff,
    Implies,
    Not,
    Or,
    VarCompare,
)
from wbl_mujoco.spec.gr1 import GR1Spec
from wbl_mujoco.spec.variables import Owner, Value, Variable


class BDDFunction(Protocol):
    """The operator interface of a BDD node (dd.autoref.Function, dd.cudd.Function)."""

    def __and__(self, other: Any) -> Any: ...
    def __or__(self, other: Any) -> Any: ...
    def __invert__(self) -> Any: ...
    def __eq__(self, other: object) -> bool: ...


class BDDManager(Protocol):
    """The part of dd's BDD manager API the solver uses."""

    true: Any
    false: Any

    def declare(self, *names: str) -> None: ...
    def var(self, name: str) -> Any: ...
    def exist(self, names: Iterable[str], u: Any) -> Any: ...
    def forall(self, names: Iterable[str], u: Any) -> Any: ...
    def let(self, definitions: Mapping[str, Any], u: Any) -> Any: ...
    def pick_iter(self, u: Any, care_vars: Iterable[str] | None = None) -> Any: ...


def default_manager() -> BDDManager:
    """A CUDD manager when dd was built with CUDD (the registry's Linux wheels are), else dd's
    pure-Python manager."""
    try:
        from dd import cudd

        return cudd.BDD()  # type: ignore[return-value]
    except ImportError:  # pragma: no cover - platform without the CUDD wheel
        from dd import autoref

        return autoref.BDD()  # type: ignore[return-value]


def prime(bit: str) -> str:
    return bit + "'"


class Encoding:
    """Bits of every variable of a spec and the BDDs of formulas over them.

    Attributes:
        bdd: the manager.
        bits: variable name -> its current-value bit names, least significant first.
        env_bits, sys_bits: current bits by owner; ``*_next`` the primed ones.
    """

    def __init__(self, spec: GR1Spec, bdd: BDDManager | None = None,
                 extra: Mapping[str, int] | None = None) -> None:
        self.spec = spec
        self.bdd = bdd if bdd is not None else default_manager()
        self.variables: dict[str, Variable] = dict(spec.variables)
        self.bits: dict[str, tuple[str, ...]] = {}
        order: list[str] = []
        for v in self.variables.values():
            self.bits[v.name] = self._declare_bits(v.name, v.domain.size, order)
        self.extra_sizes = dict(extra or {})
        for name, size in self.extra_sizes.items():
            self.bits[name] = self._declare_bits(name, size, order)
        self.bdd.declare(*order)
        self.env_bits = self._bits_of(v.name for v in spec.env_vars)
        self.sys_bits = self._bits_of(v.name for v in spec.sys_vars)
        self.env_next = tuple(prime(b) for b in self.env_bits)
        self.sys_next = tuple(prime(b) for b in self.sys_bits)
        self.all_bits = self.env_bits + self.sys_bits
        self.all_next = self.env_next + self.sys_next
        self._prime_map = {b: prime(b) for bits in self.bits.values() for b in bits}
        self._unprime_map = {v: k for k, v in self._prime_map.items()}
        self._value_cache: dict[tuple[str, int, bool], Any] = {}

    @staticmethod
    def _declare_bits(name: str, size: int, order: list[str]) -> tuple[str, ...]:
        width = max(1, math.ceil(math.log2(size))) if size > 1 else 1
        bits = tuple(f"{name}@{i}" for i in range(width))
        for b in bits:
            order.extend((b, prime(b)))
        return bits

    def _bits_of(self, names: Iterable[str]) -> tuple[str, ...]:
        return tuple(b for n in names for b in self.bits[n])

    # -- values ----------------------------------------------------------------------------
    def size(self, name: str) -> int:
        if name in self.variables:
            return self.variables[name].domain.size
        return self.extra_sizes[name]

    def index_cube(self, name: str, index: int, nxt: bool = False) -> Any:
        """BDD of ``name`` having value index ``index`` (current or next)."""
        key = (name, index, nxt)
        u = self._value_cache.get(key)
        if u is None:
            u = self.bdd.true
            for i, b in enumerate(self.bits[name]):
                lit = self.bdd.var(prime(b) if nxt else b)
                u = u & (lit if (index >> i) & 1 else ~lit)
            self._value_cache[key] = u
        return u

    def value_cube(self, name: str, value: Value, nxt: bool = False) -> Any:
        return self.index_cube(name, self.variables[name].domain.index(value), nxt)

    def domain(self, names: Iterable[str], nxt: bool = False) -> Any:
        """BDD of every listed variable holding an in-domain value index."""
        u = self.bdd.true
        for name in names:
            size = self.size(name)
            if size < 2 ** len(self.bits[name]):
                ok = self.bdd.false
                for j in range(size):
                    ok = ok | self.index_cube(name, j, nxt)
                u = u & ok
        return u

    def assignment(self, valuation: Mapping[str, Value], nxt: bool = False) -> Any:
        """Cube of a (partial) valuation {var: value}."""
        u = self.bdd.true
        for name, value in valuation.items():
            if name in self.variables:
                u = u & self.value_cube(name, value, nxt)
            else:
                u = u & self.index_cube(name, int(value), nxt)
        return u

    def decode(self, bits: Mapping[str, bool], names: Iterable[str],
               nxt: bool = False) -> dict[str, Value]:
        """Valuation of ``names`` from a bit assignment as returned by pick/pick_iter."""
        out: dict[str, Value] = {}
        for name in names:
            idx = 0
            for i, b in enumerate(self.bits[name]):
                if bits[prime(b) if nxt else b]:
                    idx |= 1 << i
            out[name] = self.variables[name].domain.values[idx] if name in self.variables \
                else idx
        return out

    # -- renaming --------------------------------------------------------------------------
    def primed(self, u: Any) -> Any:
        return self.bdd.let(self._prime_map, u)

    def unprimed(self, u: Any) -> Any:
        return self.bdd.let(self._unprime_map, u)

    # -- formulas --------------------------------------------------------------------------
    def compile(self, f: Formula) -> Any:
        """BDD of formula f (values outside a domain are not excluded here)."""
        bdd = self.bdd
        if isinstance(f, Const):
            return bdd.true if f.value else bdd.false
        if isinstance(f, Atom):
            dom = self.variables[f.var].domain
            if f.op == "=":
                return self.value_cube(f.var, f.value, f.next) if f.value in dom else bdd.false
            u = bdd.false
            cmp = COMPARISONS[f.op]
            for j, val in enumerate(dom.values):
                if cmp(val, f.value):
                    u = u | self.index_cube(f.var, j, f.next)
            return u
        if isinstance(f, VarCompare):
            dom = self.variables[f.left].domain
            cmp = COMPARISONS[f.op]
            u = bdd.false
            for a, va in enumerate(dom.values):
                rhs = bdd.false
                for b, vb in enumerate(dom.values):
                    if cmp(va, vb):
                        rhs = rhs | self.index_cube(f.right, b, f.right_next)
                u = u | (self.index_cube(f.left, a, f.left_next) & rhs)
            return u
        if isinstance(f, Not):
            return ~self.compile(f.arg)
        if isinstance(f, And):
            u = bdd.true
            for a in f.args:
                u = u & self.compile(a)
            return u
        if isinstance(f, Or):
            u = bdd.false
            for a in f.args:
                u = u | self.compile(a)
            return u
        if isinstance(f, Implies):
            return ~self.compile(f.lhs) | self.compile(f.rhs)
        if isinstance(f, Iff):
            a, b = self.compile(f.lhs), self.compile(f.rhs)
            return (a & b) | (~a & ~b)
        raise TypeError(f"not a formula: {f!r}")

    def compile_all(self, clauses: Iterable[Any]) -> Any:
        u = self.bdd.true
        for c in clauses:
            u = u & self.compile(c.formula)
        return u

    def owner_names(self, owner: Owner) -> list[str]:
        return [v.name for v in self.spec.owned(owner)]
