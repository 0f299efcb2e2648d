"""The closed-loop window probe: its geometry helpers, its window, and a real run (``sim``)."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from wbl_mujoco.exceptions import WblError
from wbl_mujoco.run.closed_loop import run_scenario
from wbl_mujoco.run.probe import COLUMNS, WindowProbe, corner_cop, task_costs, torso_angles
from wbl_mujoco.world.parse import load_scenario

GATE = Path(__file__).resolve().parent / "gate"


def _rx(a: float) -> np.ndarray:
    c, s = math.cos(a), math.sin(a)
    return np.array([[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]])


def _rz(a: float) -> np.ndarray:
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def test_torso_angles_read_roll_and_yaw_back() -> None:
    roll, pitch, yaw = torso_angles(_rz(0.3) @ _rx(0.2))
    assert roll == pytest.approx(math.degrees(0.2))
    assert pitch == pytest.approx(0.0, abs=1e-12)
    assert yaw == pytest.approx(math.degrees(0.3))


def test_corner_cop_is_the_normal_force_weighted_mean() -> None:
    corners = np.array([[0.1, 0.05, 0.0], [0.1, -0.05, 0.0], [-0.1, -0.05, 0.0],
                        [-0.1, 0.05, 0.0]])
    forces = np.zeros((4, 3))
    forces[:, 2] = [300.0, 100.0, 0.0, 0.0]
    x, y, fz = corner_cop(forces, corners)
    assert (x, y, fz) == pytest.approx((0.1, 0.025, 400.0))
    x, y, fz = corner_cop(np.zeros((4, 3)), corners)
    assert math.isnan(x) and math.isnan(y) and fz == 0.0


class _Task:
    def __init__(self, name: str, residual: float, weight: float, enabled: bool = True) -> None:
        self.name, self.enabled = name, enabled
        self._r, self._w = residual, weight

    def compute_qp_objective(self, kin: object) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        return np.eye(1, 2), np.array([-self._r]), np.array([self._w])


def test_task_costs_rank_the_weighted_residuals() -> None:
    tasks = [_Task("a", 1.0, 2.0), _Task("b", 3.0, 1.0), _Task("off", 9.0, 9.0, enabled=False)]
    assert task_costs(tasks, None, np.zeros(2)) == [("b", 9.0), ("a", 2.0)]


@pytest.mark.parametrize("t0, t1, every", [(2.0, 1.0, 20), (1.0, 1.0, 20), (1.0, 2.0, 0),
                                           (math.nan, 2.0, 20)])
def test_the_window_must_make_sense(t0: float, t1: float, every: int) -> None:
    with pytest.raises(WblError):
        WindowProbe(t0, t1, every)


@pytest.mark.sim
def test_the_probe_samples_its_window_of_a_run() -> None:
    probe = WindowProbe(2.0, 2.3, every=50, top=3)
    report = run_scenario(load_scenario(GATE / "flat.toml"), "automaton", observer=probe)
    assert report.passed
    assert [round(r["t"], 3) for r in probe.rows] == [2.05, 2.1, 2.15, 2.2, 2.25, 2.3]
    for r in probe.rows:
        assert set(r) == set(COLUMNS)
        assert abs(r["com_y"] - r["com_ref_y"]) < 0.03  # the flat walk tracks its plan
        assert abs(r["torso_roll"]) < 10.0
        assert len(r["tasks"].split()) == 3
        # one foot in the support: its CoP under it, the other's NaN
        feet = [s for s in ("left", "right") if f"{s}_foot" in r["support"]]
        assert feet and all(math.isfinite(r[f"cop_{s}_y"]) for s in feet)
        assert r[f"fz_{feet[0]}"] > 300.0
        # a stance sole on the tread heading +x; the CoP often at its toe edge, so 2-4 of its
        # corners in contact (the heel's unloaded corners lift off), never one
        assert all(2 <= r[f"corners_{s}"] <= 4 and abs(r[f"sole_{s}_yaw"]) < 2.0 for s in feet)
        assert all(r[f"corners_{s}"] in (0, 1, 2, 3, 4) for s in ("left", "right"))
