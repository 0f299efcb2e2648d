"""Parser for the formula language of :mod:`wbl_mujoco.spec.formula`.

Grammar (lowest precedence first; ``->`` is right associative)::

    formula  := iff
    iff      := implies ("<->" implies)*
    implies  := or ("->" implies)?
    or       := and (("|" | "||") and)*
    and      := unary (("&" | "&&") unary)*
    unary    := ("!" | "X") unary | "next" "(" formula ")" | primary
    primary  := "(" formula ")" | "true" | "false" | atom
    atom     := ref [cmp term | "in" "{" term ("," term)* "}"]
    ref      := IDENT ["'"]              (a prime reads the next value, as in gr1c)
    cmp      := "=" | "==" | "!=" | "<" | "<=" | ">" | ">="
    term     := NUMBER | IDENT           (an enum value, or a variable)

A bare boolean variable is an atom; an identifier after a comparison is a variable if one of
that name exists, otherwise an enum value. Errors raise :class:`SpecError` with line and column.
"""

from __future__ import annotations

import re
from collections.abc import Mapping
from dataclasses import dataclass

from wbl_mujoco.exceptions import SpecError
from wbl_mujoco.spec.formula import (
    FALSE,
    TRUE,
    And,
    Atom,
    Formula,
    Iff,
    Implies,
    Not,
    Or,
    VarCompare,
    X,
)
from wbl_mujoco.spec.variables import Value, Variable

_TOKEN = re.compile(
    r"""
    (?P<ws>[ \t\r\n]+|\#[^\n]*)
  | (?P<op><->|->|&&|\|\||==|!=|<=|>=|\[\]<>|\[\]|<>|[!&|()=<>{},;:'\[\]])
  | (?P<num>-?\d+)
  | (?P<ident>[A-Za-z_][A-Za-z0-9_.]*)
    """,
    re.VERBOSE,
)
_CONSTANTS = {"true": True, "True": True, "TRUE": True, "false": False, "False": False,
              "FALSE": False}
_CMP = {"=": "=", "==": "=", "!=": "!=", "<": "<", "<=": "<=", ">": ">", ">=": ">="}


@dataclass(frozen=True)
class Token:
    kind: str  # "op" | "num" | "ident" | "end"
    text: str
    line: int
    column: int


def tokenize(text: str, source: str = "<string>", line: int = 1, column: int = 1) -> list[Token]:
    """Split text into tokens with 1-based positions (offset by ``line``/``column``)."""
    out: list[Token] = []
    pos = 0
    ln, col = line, column
    while pos < len(text):
        m = _TOKEN.match(text, pos)
        if m is None:
            raise SpecError(f"unexpected character {text[pos]!r}", source=source, line=ln,
                            column=col)
        chunk = m.group(0)
        if m.lastgroup != "ws":
            out.append(Token(m.lastgroup or "", chunk, ln, col))
        nl = chunk.count("\n")
        if nl:
            ln += nl
            col = len(chunk) - chunk.rfind("\n")
        else:
            col += len(chunk)
        pos = m.end()
    out.append(Token("end", "", ln, col))
    return out


class _Parser:
    def __init__(self, tokens: list[Token], variables: Mapping[str, Variable], source: str):
        self.toks = tokens
        self.i = 0
        self.vars = variables
        self.source = source

    # -- helpers ---------------------------------------------------------------------------
    def peek(self) -> Token:
        return self.toks[self.i]

    def take(self) -> Token:
        tok = self.toks[self.i]
        self.i += 1
        return tok

    def accept(self, *texts: str) -> Token | None:
        tok = self.peek()
        if tok.kind in ("op", "ident") and tok.text in texts:
            self.i += 1
            return tok
        return None

    def expect(self, text: str) -> Token:
        tok = self.peek()
        if tok.text != text:
            self.error(f"expected {text!r}, found {self.describe(tok)}", tok)
        return self.take()

    def error(self, message: str, tok: Token) -> None:
        raise SpecError(message, source=self.source, line=tok.line, column=tok.column)

    @staticmethod
    def describe(tok: Token) -> str:
        return "end of formula" if tok.kind == "end" else repr(tok.text)

    # -- grammar ---------------------------------------------------------------------------
    def formula(self) -> Formula:
        f = self.implies()
        while self.accept("<->"):
            f = Iff(f, self.implies())
        return f

    def implies(self) -> Formula:
        f = self.disjunction()
        if self.accept("->"):
            return Implies(f, self.implies())
        return f

    def disjunction(self) -> Formula:
        args = [self.conjunction()]
        while self.accept("|", "||"):
            args.append(self.conjunction())
        return args[0] if len(args) == 1 else Or(tuple(args))

    def conjunction(self) -> Formula:
        args = [self.unary()]
        while self.accept("&", "&&"):
            args.append(self.unary())
        return args[0] if len(args) == 1 else And(tuple(args))

    def unary(self) -> Formula:
        tok = self.peek()
        if self.accept("!"):
            return Not(self.unary())
        if tok.kind == "ident" and tok.text in ("X", "next") and tok.text not in self.vars:
            self.take()
            if tok.text == "next":
                self.expect("(")
                inner = self.formula()
                self.expect(")")
            else:
                inner = self.unary()
            try:
                return X(inner)
            except ValueError as exc:
                self.error(str(exc), tok)
        return self.primary()

    def primary(self) -> Formula:
        tok = self.peek()
        if self.accept("("):
            f = self.formula()
            self.expect(")")
            return f
        if tok.kind == "ident" and tok.text in _CONSTANTS and tok.text not in self.vars:
            self.take()
            return TRUE if _CONSTANTS[tok.text] else FALSE
        if tok.kind == "ident":
            return self.atom()
        self.error(f"expected a formula, found {self.describe(tok)}", tok)
        raise AssertionError  # unreachable: error() raises

    def ref(self) -> tuple[Variable, bool, Token]:
        tok = self.take()
        var = self.vars.get(tok.text)
        if var is None:
            known = ", ".join(sorted(self.vars)) or "(none)"
            self.error(f"unknown variable {tok.text!r} (variables: {known})", tok)
        nxt = self.accept("'") is not None
        return var, nxt, tok  # type: ignore[return-value]

    def atom(self) -> Formula:
        var, nxt, tok = self.ref()
        op_tok = self.peek()
        if op_tok.kind == "ident" and op_tok.text == "in":
            self.take()
            self.expect("{")
            values = [self.value(var, self.take())]
            while self.accept(","):
                values.append(self.value(var, self.take()))
            self.expect("}")
            return Or(tuple(Atom(var.name, "=", v, nxt) for v in values)) if len(
                values
            ) > 1 else Atom(var.name, "=", values[0], nxt)
        if op_tok.kind == "op" and op_tok.text in _CMP:
            self.take()
            op = _CMP[op_tok.text]
            rhs = self.peek()
            if rhs.kind == "ident" and rhs.text in self.vars:
                other, other_next, _ = self.ref()
                if other.domain != var.domain:
                    self.error(
                        f"cannot compare {var.name} ({var.domain}) with {other.name} "
                        f"({other.domain})",
                        op_tok,
                    )
                self.check_order(var, op, op_tok)
                return VarCompare(var.name, op, other.name, nxt, other_next)
            value = self.value(var, self.take())
            self.check_order(var, op, op_tok)
            return Atom(var.name, op, value, nxt)
        if var.domain.kind != "bool":
            self.error(f"{var.name} is not boolean ({var.domain}): compare it with a value", tok)
        return Atom(var.name, "=", True, nxt)

    def check_order(self, var: Variable, op: str, tok: Token) -> None:
        if op not in ("=", "!=") and var.domain.kind != "int":
            self.error(f"{op!r} needs an integer variable; {var.name} is {var.domain}", tok)

    def value(self, var: Variable, tok: Token) -> Value:
        dom = var.domain
        if dom.kind == "int":
            if tok.kind != "num":
                self.error(f"{var.name} is an integer {dom}: expected a number, found "
                           f"{self.describe(tok)}", tok)
            return int(tok.text)
        if dom.kind == "bool":
            if tok.kind == "num" and tok.text in ("0", "1"):
                return tok.text == "1"
            if tok.kind == "ident" and tok.text in _CONSTANTS:
                return _CONSTANTS[tok.text]
            self.error(f"{var.name} is boolean: expected true/false, found {self.describe(tok)}",
                       tok)
        if tok.kind != "ident" or tok.text not in dom.values:
            self.error(f"{self.describe(tok)} is not a value of {var.name} {dom}", tok)
        return tok.text


def parse_formula(
    text: str,
    variables: Mapping[str, Variable],
    source: str = "<string>",
    line: int = 1,
    column: int = 1,
) -> Formula:
    """Parse one formula; positions in errors are offset by ``line``/``column``."""
    return parse_tokens(tokenize(text, source, line, column), variables, source)


def parse_tokens(tokens: list[Token], variables: Mapping[str, Variable], source: str) -> Formula:
    """Parse a complete token list (ending with an ``end`` token) into one formula."""
    p = _Parser(tokens, variables, source)
    f = p.formula()
    tok = p.peek()
    if tok.kind != "end":
        p.error(f"unexpected {p.describe(tok)} after a complete formula", tok)
    return f
