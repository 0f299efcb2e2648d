"""Runs are reproducible: the same command gives the same bits in another process.

Two things broke that: ProxSuite's AVX builds (a QP's solution depended on where its arrays
lay in memory) and the strategy's state numbering (it followed the BDD's variable order,
which changes with Python's hash seed)."""

from __future__ import annotations

import os
import subprocess
import sys


def test_proxsuite_runs_its_plain_build_under_wbl_mujoco() -> None:
    """Importing wbl_mujoco first keeps proxsuite off its AVX builds (even through mink)."""
    code = ("import wbl_mujoco, mink, proxsuite; "
            "from wbl_mujoco.control import proxqp_solver as p; "
            "print(proxsuite.proxqp.__name__, p.SIMD_BUILD)")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True).stdout.split()
    assert out == ["proxsuite.proxsuite_pywrap.proxqp", "False"], out


def test_synthesized_automaton_does_not_depend_on_the_hash_seed(tmp_path) -> None:
    texts = []
    for seed in ("1", "2"):
        out = tmp_path / seed
        env = dict(os.environ, PYTHONHASHSEED=seed)
        subprocess.run([sys.executable, "-m", "wbl_mujoco", "synth", "--out", str(out)],
                       env=env, capture_output=True, check=True)
        texts.append((out / "automaton.json").read_text())
    assert texts[0] == texts[1]
