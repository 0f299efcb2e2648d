"""Reader and writer for the gr1c specification format (``.spc``), as read by gr1c and gr1py.

    ENV: x y [0,3];          # boolean x, integer y in 0..3
    SYS: z;
    ENVINIT: !x;
    ENVTRANS: [](x -> !x') & [](y' <= 2);
    ENVGOAL: []<>x;
    SYSINIT: z;
    SYSTRANS: [](z' <-> x');
    SYSGOAL: []<>z & []<>!z;

A section ends with ';'. Transition and goal sections are conjunctions of ``[]`` (resp.
``[]<>``) terms separated by ``&``; a term extends to the next ``& []``. Clauses read from a
file are labelled by section and position, e.g. ``ENVTRANS[2]``.
"""

from __future__ import annotations

from pathlib import Path

from wbl_mujoco.exceptions import SpecError
from wbl_mujoco.spec.formula import (
    And,
    Atom,
    Const,
    Formula,
    Iff,
    Implies,
    Not,
    Or,
    VarCompare,
    disj,
)
from wbl_mujoco.spec.gr1 import GR1Spec
from wbl_mujoco.spec.parser import Token, parse_tokens, tokenize
from wbl_mujoco.spec.variables import Domain, Owner, Variable

_SECTION_OF = {
    "ENVINIT": "env_init",
    "SYSINIT": "sys_init",
    "ENVTRANS": "env_safety",
    "SYSTRANS": "sys_safety",
    "ENVGOAL": "env_liveness",
    "SYSGOAL": "sys_liveness",
}
_HEADERS = ("ENV", "SYS", *_SECTION_OF)


def read_gr1c(path: str | Path) -> GR1Spec:
    """Read a ``.spc`` file; SpecError (with file:line:column) on any problem."""
    p = Path(path)
    try:
        text = p.read_text()
    except OSError as exc:
        raise SpecError(f"cannot read {p}: {exc.strerror}") from None
    spec = parse_gr1c(text, source=str(p))
    spec.name = p.stem
    return spec


def parse_gr1c(text: str, source: str = "<string>") -> GR1Spec:
    tokens = tokenize(text, source)
    sections: dict[str, tuple[Token, list[Token]]] = {}
    i = 0
    while tokens[i].kind != "end":
        head = tokens[i]
        if head.kind != "ident" or head.text not in _HEADERS or tokens[i + 1].text != ":":
            raise SpecError(
                f"expected a section header ({', '.join(h + ':' for h in _HEADERS)}), found "
                f"{head.text!r}",
                source=source, line=head.line, column=head.column,
            )
        if head.text in sections:
            raise SpecError(f"section {head.text} appears twice", source=source,
                            line=head.line, column=head.column)
        j = i + 2
        while tokens[j].text != ";":
            if tokens[j].kind == "end":
                raise SpecError(f"section {head.text} is not terminated by ';'", source=source,
                                line=head.line, column=head.column)
            j += 1
        sections[head.text] = (head, tokens[i + 2 : j])
        i = j + 1

    spec = GR1Spec(name=Path(source).stem)
    for header, owner in (("ENV", Owner.ENV), ("SYS", Owner.SYS)):
        if header in sections:
            for var in _parse_vars(sections[header][1], owner, source):
                if var.name in spec.variables:
                    raise SpecError(f"variable {var.name!r} declared twice", source=source)
                spec.declare(var)
    for header, section in _SECTION_OF.items():
        if header not in sections:
            continue
        head, toks = sections[header]
        if not toks:
            continue
        if section.endswith("init"):
            terms = [toks]
        else:
            terms = _split_terms(toks, liveness=section.endswith("liveness"), header=head,
                                 source=source)
        for k, term in enumerate(terms, 1):
            end = Token("end", "", term[-1].line, term[-1].column + len(term[-1].text))
            f = parse_tokens(term + [end], spec.variables, source)
            label = header if len(terms) == 1 else f"{header}[{k}]"
            try:
                spec.add(section, label, f)
            except SpecError as exc:
                raise SpecError(exc.reason, source=source, line=term[0].line,
                                column=term[0].column) from None
    return spec


def _parse_vars(toks: list[Token], owner: Owner, source: str) -> list[Variable]:
    out: list[Variable] = []
    i = 0
    while i < len(toks):
        t = toks[i]
        if t.kind != "ident":
            raise SpecError(f"expected a variable name, found {t.text!r}", source=source,
                            line=t.line, column=t.column)
        if i + 1 < len(toks) and toks[i + 1].text == "[":
            part = toks[i + 1 : i + 6]
            if (
                len(part) < 5
                or part[1].kind != "num"
                or part[2].text != ","
                or part[3].kind != "num"
                or part[4].text != "]"
            ):
                raise SpecError(f"bad range for {t.text}: expected [lo,hi]", source=source,
                                line=t.line, column=t.column)
            lo, hi = int(part[1].text), int(part[3].text)
            if hi < lo:
                raise SpecError(f"empty range [{lo},{hi}] for {t.text}", source=source,
                                line=t.line, column=t.column)
            out.append(Variable(t.text, owner, Domain.integers(lo, hi)))
            i += 6
        else:
            out.append(Variable(t.text, owner, Domain.boolean()))
            i += 1
    return out


def _split_terms(toks: list[Token], *, liveness: bool, header: Token,
                 source: str) -> list[list[Token]]:
    """Split ``[] f & [] g`` (or ``[]<> f & []<> g``) into the token lists of f and g."""

    def marker(k: int) -> int:
        """Length of the temporal marker at k (0 if none)."""
        if liveness:
            if toks[k].text == "[]<>":
                return 1
            if toks[k].text == "[]" and k + 1 < len(toks) and toks[k + 1].text == "<>":
                return 2
            return 0
        return 1 if toks[k].text == "[]" else 0

    want = "[]<>" if liveness else "[]"
    m = marker(0)
    if not m:
        t = toks[0]
        raise SpecError(f"{header.text} terms must start with {want}", source=source,
                        line=t.line, column=t.column)
    terms: list[list[Token]] = []
    cur: list[Token] = []
    k = m
    depth = 0
    while k < len(toks):
        t = toks[k]
        depth += (t.text == "(") - (t.text == ")")
        if depth == 0 and t.text == "&" and k + 1 < len(toks) and marker(k + 1):
            terms.append(cur)
            cur = []
            k += 1 + marker(k + 1)
            continue
        cur.append(t)
        k += 1
    terms.append(cur)
    for term in terms:
        if not term:
            raise SpecError(f"empty {want} term in {header.text}", source=source,
                            line=header.line, column=header.column)
    return terms


# -- writer ------------------------------------------------------------------------------


def write_gr1c(spec: GR1Spec) -> str:
    """The spec in gr1c syntax. Enumerations become integers (their value index), and
    variable-to-variable comparisons are expanded over the domain, so gr1py can read it."""
    lines = []
    for header, owner in (("ENV", Owner.ENV), ("SYS", Owner.SYS)):
        decls = []
        for v in spec.owned(owner):
            if v.domain.kind == "bool":
                decls.append(v.name)
            elif v.domain.kind == "int":
                decls.append(f"{v.name} [{v.domain.values[0]},{v.domain.values[-1]}]")
            else:
                decls.append(f"{v.name} [0,{v.domain.size - 1}]")
        lines.append(f"{header}: {' '.join(decls)};")
    for header, section in _SECTION_OF.items():
        clauses = getattr(spec, section)
        if not clauses:
            lines.append(f"{header}:;")
            continue
        parts = [_write(c.formula, spec) for c in clauses]
        if section.endswith("init"):
            body = " & ".join(f"({p})" for p in parts)
        else:
            mark = "[]<>" if section.endswith("liveness") else "[]"
            body = "\n  & ".join(f"{mark}({p})" for p in parts)
        lines.append(f"{header}: {body};")
    return "\n".join(lines) + "\n"


def _write(f: Formula, spec: GR1Spec) -> str:
    if isinstance(f, Const):
        return "True" if f.value else "False"
    if isinstance(f, Atom):
        var = spec.variables[f.var]
        name = f"{f.var}'" if f.next else f.var
        if var.domain.kind == "bool":
            positive = (f.op == "=") == bool(f.value)
            return name if positive else f"!{name}"
        value = var.domain.index(f.value) if var.domain.kind == "enum" else f.value
        return f"{name} {f.op} {value}"
    if isinstance(f, VarCompare):
        return _write(_expand(f, spec), spec)
    if isinstance(f, Not):
        return f"!({_write(f.arg, spec)})"
    if isinstance(f, (And, Or)):
        if not f.args:
            return "True" if isinstance(f, And) else "False"
        sep = " & " if isinstance(f, And) else " | "
        return sep.join(f"({_write(a, spec)})" for a in f.args)
    if isinstance(f, Implies):
        return f"({_write(f.lhs, spec)}) -> ({_write(f.rhs, spec)})"
    if isinstance(f, Iff):
        return f"({_write(f.lhs, spec)}) <-> ({_write(f.rhs, spec)})"
    raise TypeError(f"not a formula: {f!r}")


def _expand(f: VarCompare, spec: GR1Spec) -> Formula:
    from wbl_mujoco.spec.formula import COMPARISONS

    dom = spec.variables[f.left].domain
    pairs = [
        And((Atom(f.left, "=", a, f.left_next), Atom(f.right, "=", b, f.right_next)))
        for a in dom.values
        for b in dom.values
        if COMPARISONS[f.op](a, b)
    ]
    return disj(pairs) if pairs else Const(False)
