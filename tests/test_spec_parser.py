"""Formula language: syntax, X pushing, typing, error positions, evaluation."""

from __future__ import annotations

import pytest

from wbl_mujoco.exceptions import SpecError
from wbl_mujoco.spec.formula import Atom, evaluate, support
from wbl_mujoco.spec.parser import parse_formula
from wbl_mujoco.spec.variables import Domain, Owner, Variable

V = {
    "e": Variable("e", Owner.ENV, Domain.enum(["md", "hd", "mu"])),
    "x": Variable("x", Owner.ENV, Domain.boolean()),
    "n": Variable("n", Owner.SYS, Domain.integers(0, 3)),
    "m": Variable("m", Owner.SYS, Domain.integers(0, 3)),
}


def p(text: str):
    return parse_formula(text, V)


def test_precedence_and_associativity() -> None:
    f = p("x | x & !x -> x -> !x")
    # & binds tighter than |, which binds tighter than ->, which is right associative.
    assert evaluate(f, {"x": True}) is False
    assert evaluate(f, {"x": False}) is True


def test_next_is_pushed_into_atoms() -> None:
    f = p("X (e = hd & n < 2)")
    assert support(f) == (set(), {"e", "n"})
    g = p("x' <-> next(x)")
    assert evaluate(g, {"x": False}, {"x": True}) is True


def test_membership_and_comparisons() -> None:
    f = p("e in {md, mu} & n >= 1 & n != m")
    assert evaluate(f, {"e": "mu", "n": 2, "m": 3})
    assert not evaluate(f, {"e": "hd", "n": 2, "m": 3})
    assert not evaluate(f, {"e": "md", "n": 2, "m": 2})


def test_bool_atom() -> None:
    assert p("x") == Atom("x", "=", True)


@pytest.mark.parametrize(
    "text, message, col",
    [
        ("x & y", "unknown variable 'y'", 5),
        ("e = zz", "'zz' is not a value of e", 5),
        ("e < md", "'<' needs an integer variable", 3),
        ("n = md", "expected a number", 5),
        ("(x & x", "expected ')'", 7),
        ("x x", "unexpected 'x' after a complete formula", 3),
        ("X X x", "nested X", 1),
        ("e", "e is not boolean", 1),
        ("x $ x", "unexpected character '$'", 3),
    ],
)
def test_errors_point_at_line_and_column(text: str, message: str, col: int) -> None:
    with pytest.raises(SpecError) as info:
        parse_formula(text, V, source="f.spc", line=4)
    assert message in str(info.value)
    assert info.value.line == 4
    assert info.value.column == col
    assert str(info.value).startswith(f"f.spc:4:{col}: ")
