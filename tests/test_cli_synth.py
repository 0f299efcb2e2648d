"""``wbl synth``: outputs, exit codes, one-line errors."""

from __future__ import annotations

import json
import os
import subprocess
import sys

from _random_specs import arbiter_spc

from wbl_mujoco.cli import main


def test_paper_spec(tmp_path, capsys) -> None:
    assert main(["synth", "--out", str(tmp_path)]) == 0
    out = capsys.readouterr().out
    assert "REALIZABLE: 38 states, 392 transitions" in out
    assert "27 states, 148 transitions" in out
    data = json.loads((tmp_path / "automaton.json").read_text())
    assert len(data["states"]) == 38
    assert (tmp_path / "automaton.dot").read_text().startswith("digraph")
    # atomic writes keep the usual file mode, not the temporary file's 0600
    mask = os.umask(0)
    os.umask(mask)
    assert (tmp_path / "automaton.json").stat().st_mode & 0o777 == 0o666 & ~mask


def test_unrealizable_exits_1_with_diagnosis(tmp_path, capsys) -> None:
    assert main(["synth", "--keyframes", "sys", "--out", str(tmp_path)]) == 1
    out = capsys.readouterr().out
    assert "UNREALIZABLE" in out and "liveness" in out
    assert not (tmp_path / "automaton.json").exists()


def test_gr1c_file(tmp_path, capsys) -> None:
    spc = tmp_path / "arbiter2.spc"
    spc.write_text(arbiter_spc(2))
    assert main(["synth", "--spec", str(spc), "--out", str(tmp_path / "o")]) == 0
    assert (tmp_path / "o" / "automaton.json").exists()


def test_invalid_input_is_one_line_exit_2(tmp_path) -> None:
    spc = tmp_path / "bad.spc"
    spc.write_text("ENV: x;\nENVTRANS: [](x -> y');\n")
    cases = [
        ["--spec", str(spc)],
        ["--spec", str(tmp_path / "missing.spc")],
        ["--levels", "0"],
        ["--levels", "three"],
        ["--spec", str(spc), "--levels", "3"],
        ["--out", "/proc/forbidden/x"],
    ]
    for args in cases:
        r = subprocess.run([sys.executable, "-m", "wbl_mujoco", "synth", *args],
                           capture_output=True, text=True, cwd=tmp_path)
        assert r.returncode == 2, (args, r.stdout, r.stderr)
        assert r.stderr.count("\n") == 1 and "Traceback" not in r.stderr, (args, r.stderr)
    assert not list(tmp_path.glob("**/automaton.json"))
