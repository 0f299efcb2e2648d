"""Every subcommand answers bad input with one line on stderr and exit code 2."""

from __future__ import annotations

import subprocess
import sys

import pytest

CASES = [
    ["check", "--levels", "0", "scenarios/flat_walk.toml"],
    ["check", "missing.toml"],
    ["check", "tests/bad_scenarios/two_huge_in_a_row.toml"],
    ["plan", "missing.toml", "--out", "OUT"],
    ["plan", "--levels", "x", "scenarios/flat_walk.toml", "--out", "OUT"],
    ["plan", "tests/bad_scenarios/rise_035.toml", "--out", "OUT"],
    ["render", "scenarios/flat_walk.toml", "--out", "NOFOLDER/x.png"],
    ["render", "tests/bad_scenarios/malformed.toml", "--out", "OUT/x.png"],
    ["synth", "--levels", "65", "--out", "OUT"],
    ["nosuchcommand"],
]


@pytest.mark.parametrize("args", CASES, ids=[" ".join(c[:2]) for c in CASES])
def test_one_line_exit_2(args: list[str], tmp_path) -> None:
    import pathlib

    root = pathlib.Path(__file__).resolve().parents[1]
    out = tmp_path / "out"
    out.mkdir()
    argv = [a.replace("NOFOLDER", str(tmp_path / "nofolder")).replace("OUT", str(out))
            for a in args]
    r = subprocess.run([sys.executable, "-m", "wbl_mujoco", *argv], capture_output=True,
                       text=True, cwd=root)
    assert r.returncode == 2, (args, r.stdout, r.stderr)
    lines = [ln for ln in r.stderr.splitlines() if ln.strip()]
    assert "Traceback" not in r.stderr
    assert len([ln for ln in lines if "error" in ln]) == 1, r.stderr
    assert not any(out.iterdir()), "no partial output on bad input"
