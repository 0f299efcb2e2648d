"""Scenario files: `wbl check`, one-line errors naming file, tread and clause; tread geometry."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

from wbl_mujoco.cli import main
from wbl_mujoco.exceptions import ScenarioError
from wbl_mujoco.world.parse import load_scenario, parse_scenario

ROOT = Path(__file__).resolve().parents[1]
SHIPPED = sorted((ROOT / "scenarios").glob("*.toml"))
BAD = sorted((ROOT / "tests" / "bad_scenarios").glob("*.toml"))
EXPECTED_SHIPPED = {"flat_walk", "stairs_moderate", "stairs_huge", "stair_crack", "human_appears",
                    "paper_fig6", "paper_fig7", "random_50"}


def _expected_clause(path: Path) -> str:
    m = re.match(r"# expect: (\S+)", path.read_text().splitlines()[0])
    assert m, f"{path} lacks its '# expect: CLAUSE' first line"
    return m.group(1)


def test_shipped_scenarios_exist() -> None:
    assert {p.stem for p in SHIPPED} >= EXPECTED_SHIPPED


def test_check_all_shipped_exits_0(capsys) -> None:
    assert main(["check", *map(str, SHIPPED)]) == 0
    lines = capsys.readouterr().out.strip().splitlines()
    assert len(lines) == len(SHIPPED)
    assert all(": ok: " in line for line in lines)
    fig6 = next(line for line in lines if "paper_fig6" in line)
    assert "20 treads" in fig6 and "sc 2" in fig6 and "ha 1" in fig6
    fig7 = next(line for line in lines if "paper_fig7" in line)
    assert "50 treads" in fig7


def test_bad_folder_covers_the_required_cases() -> None:
    clauses = {p.stem: _expected_clause(p) for p in BAD}
    assert clauses["malformed"] == "toml"
    assert clauses["unknown_key"] == "format"
    assert clauses["rise_035"] == "range"
    assert clauses["two_huge_in_a_row"] == "S0"
    assert clauses["step_length_jump"] == "S5"
    assert clauses["negative_human_s"] == "range"


@pytest.mark.parametrize("path", BAD, ids=lambda p: p.stem)
def test_bad_file_exits_2_naming_file_and_clause(path: Path, capsys) -> None:
    assert main(["check", str(path)]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1
    assert str(path) in err
    assert f": {_expected_clause(path)}: " in err


def test_messages_name_the_tread() -> None:
    with pytest.raises(ScenarioError) as exc:
        load_scenario(ROOT / "tests/bad_scenarios/two_huge_in_a_row.toml")
    assert ": tread 3: S0: " in str(exc.value)
    with pytest.raises(ScenarioError) as exc:
        load_scenario(ROOT / "tests/bad_scenarios/rise_035.toml")
    assert ": tread 1.rise: range: " in str(exc.value)


def test_missing_file() -> None:
    with pytest.raises(ScenarioError, match="no such file"):
        load_scenario(ROOT / "scenarios/does_not_exist.toml")


def test_geometry_and_defaults() -> None:
    text = """
    name = "g"
    [world]
    tread_length = 0.5
    [[tread]]
    [[tread]]
    rise = 0.05
    [[tread]]
    crack = true
    length = 0.6
    [[tread]]
    rise = -0.04
    [[tread]]
    rise = 0.0
    length = 0.6  # S5': the step after a swing has the nominal step length
    """
    sc = parse_scenario(text, "t.toml")
    t = sc.treads
    assert sc.name == "g" and sc.seed == 0 and sc.source == "t.toml"
    assert t[0].x_start == pytest.approx(-0.25) and t[0].height == 0.0
    assert t[1].x_start == pytest.approx(0.25) and t[1].height == pytest.approx(0.05)
    assert t[2].crack and t[2].length == 0.6 and t[2].height == pytest.approx(0.05)
    # the rise after a crack is measured from the tread before the gap
    assert t[3].height == pytest.approx(0.01) and t[3].x_start == pytest.approx(1.35)
    assert t[4].x_center == pytest.approx(1.35 + 0.5 + 0.3)


@pytest.mark.parametrize(
    ("text", "where", "clause"),
    [
        ("[[tread]]\n[[tread]]\nrise = true\n", "tread 1.rise", "format"),
        ("[[tread]]\nrise = 0.05\n[[tread]]\n", "tread 0.rise", "geometry"),
        ("[[tread]]\n", "tread", "geometry"),
        ("[[tread]]\n[[tread]]\nrise = -0.001\n", "tread 1.rise", "range"),
        ("[[tread]]\n[[tread]]\nrise = 0.1\n", "tread 1.rise", "range"),
        ("[[tread]]\n[[tread]]\nlength = 0.55\n", "tread 1.length", "range"),
        ("[[tread]]\n[[tread]]\ncrack = true\nrise = 0.0\n[[tread]]\n", "tread 1.rise",
         "geometry"),
        ("[[tread]]\n[[tread]]\n[[tread]]\ncrack = true\nhuman_s = 1.0\n[[tread]]\n",
         "tread 2.human_s", "geometry"),
        ("[[tread]]\n[[tread]]\ncrack = true\n[[tread]]\n", "tread 1", "env_init"),
        ("seed = -1\n[[tread]]\n[[tread]]\n", "seed", "range"),
        ("colour = 1\n[[tread]]\n[[tread]]\n", "file", "format"),
        ("[world]\nwidth = 1\n[[tread]]\n[[tread]]\n", "world", "format"),
        ("name = 'x'\n", "file", "format"),
        ("[random]\ntreads = 5\n[[tread]]\n[[tread]]\n", "file", "format"),
        ("[random]\ntreads = 1\n", "random.treads", "range"),
        ("[random]\np_swim = 0.1\n", "random", "format"),
        ("[random]\np_huge = 0.6\np_crack = 0.3\np_human = 0.3\n", "random", "range"),
    ],
)
def test_one_line_errors(text: str, where: str, clause: str) -> None:
    with pytest.raises(ScenarioError) as exc:
        parse_scenario(text, "x.toml")
    msg = str(exc.value)
    assert "\n" not in msg
    assert msg.startswith(f"x.toml: {where}: {clause}: "), msg


def test_random_file_expands_to_treads() -> None:
    sc = load_scenario(ROOT / "scenarios/random_50.toml")
    assert len(sc.treads) == 50
    assert sc.seed == 7


def test_check_reports_every_file(capsys) -> None:
    good = str(ROOT / "scenarios/flat_walk.toml")
    assert main(["check", str(BAD[0]), good, str(BAD[1])]) == 2
    cap = capsys.readouterr()
    assert len(cap.err.strip().splitlines()) == 2
    assert cap.out.strip() == f"{good}: ok: 8 treads, 7 steps (mu 7)"
