"""The measurement scripts answer bad input with one line and exit code 2, before any run."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]


def _run(*args: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run([sys.executable, *args], cwd=ROOT, capture_output=True, text=True,
                          timeout=120)


@pytest.mark.parametrize("script, args", [
    ("scripts/draw_progress.py", ["--file", "no/such.toml"]),
    ("scripts/draw_progress.py", ["--draws", "5", "5"]),
    ("scripts/draw_progress.py", ["--workers", "0"]),
    ("scripts/perturbed_starts.py", ["no/such.toml", "--seeds", "1"]),
    ("scripts/probe_window.py", ["no/such.toml", "--t0", "1", "--t1", "2"]),
    ("scripts/probe_window.py", ["tests/gate/flat.toml", "--t0", "2", "--t1", "1"]),
    ("scripts/probe_window.py", ["tests/gate/flat.toml", "--t0", "1", "--t1", "2",
                                 "--every", "0"]),
    ("scripts/probe_window.py", ["tests/gate/flat.toml", "--t0", "1", "--t1", "2",
                                 "--csv", "no/such/folder/probe.csv"]),
])
def test_bad_input_is_one_line_and_exit_2(script: str, args: list[str]) -> None:
    out = _run(script, *args)
    assert out.returncode == 2
    lines = out.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("error: ")
    assert "Traceback" not in out.stderr and out.stdout == ""


def test_draw_progress_names_the_file_it_cannot_read() -> None:
    out = _run("scripts/draw_progress.py", "--file", "no/such.toml")
    assert "no/such.toml" in out.stderr
