"""The gr1c .spc reader and writer."""

from __future__ import annotations

import pytest
from _random_specs import arbiter_spc, cross_check_specs

from wbl_mujoco.exceptions import SpecError
from wbl_mujoco.spec.gr1c import parse_gr1c, read_gr1c, write_gr1c
from wbl_mujoco.spec.wbl import wbl_spec
from wbl_mujoco.synth import solve

TEXT = """# a comment line
ENV: r [0,2] b;
SYS: g;
ENVINIT: r = 0 & !b;
ENVTRANS: [](r' <= 2 & (b -> !b'))
        & [](r = 2 -> r' != 2);
ENVGOAL: []<>(r = 0) & []<>!b;
SYSINIT: !g;
SYSTRANS: [](g' <-> (r' > 0));
SYSGOAL: []<>(g | r = 0);
"""


def test_reads_sections_and_labels() -> None:
    spec = parse_gr1c(TEXT, "t.spc")
    assert [v.name for v in spec.env_vars] == ["r", "b"]
    assert spec.variables["r"].domain.values == (0, 1, 2)
    assert [c.label for c in spec.env_safety] == ["ENVTRANS[1]", "ENVTRANS[2]"]
    assert [c.label for c in spec.env_liveness] == ["ENVGOAL[1]", "ENVGOAL[2]"]
    assert spec.sys_liveness[0].label == "SYSGOAL"


def test_round_trip_preserves_realizability() -> None:
    for spec in cross_check_specs(30, start=1000) + [wbl_spec(2)]:
        again = parse_gr1c(write_gr1c(spec))
        assert solve(again, layers=False).realizable == solve(spec, layers=False).realizable


def test_empty_sections_and_reading_a_file(tmp_path) -> None:
    path = tmp_path / "arb.spc"
    path.write_text(arbiter_spc(2))
    spec = read_gr1c(path)
    assert spec.name == "arb"
    assert parse_gr1c("ENV:; SYS: y; SYSGOAL: []<>y;").env_vars == []


@pytest.mark.parametrize(
    "text, message",
    [
        ("ENV: x;\nFOO: x;", "2:1: expected a section header"),
        ("ENV: x;\nENVTRANS: x -> x';", "2:11: ENVTRANS terms must start with []"),
        ("ENV: x;\nENVTRANS: [](x -> y');", "2:19: unknown variable 'y'"),
        ("ENV: x [3,1];", "empty range"),
        ("ENV: x;\nENVINIT: x", "not terminated by ';'"),
        ("ENV: x;\nENVGOAL: []<>(x');", "may not use X"),
        ("SYS: y;\nENV: x;\nENVTRANS: [](y');", "reads next values of system variables"),
        ("ENV: x;\nENV: y;", "appears twice"),
    ],
)
def test_errors_name_file_line_column(text: str, message: str) -> None:
    with pytest.raises(SpecError) as info:
        parse_gr1c(text, "bad.spc")
    assert message in str(info.value)
    assert str(info.value).startswith("bad.spc")


def test_missing_file() -> None:
    with pytest.raises(SpecError, match="cannot read"):
        read_gr1c("/nonexistent/x.spc")
