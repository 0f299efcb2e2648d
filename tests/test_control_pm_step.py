"""The PM step inside the scenario driver (closed loop at 1 kHz, marker ``sim``): the control
experiment of the swing, with the grasp disabled the robot that walked to the gap's edge and
reached up falls (the monitors say so)."""

from __future__ import annotations

from pathlib import Path

import pytest

from wbl_mujoco.control.driver import ScenarioDriver
from wbl_mujoco.phase_space import KeyframeGrid, commands_from_steps
from wbl_mujoco.spec.vocabulary import Mode
from wbl_mujoco.world.parse import load_scenario
from wbl_mujoco.world.scene import build_scene
from wbl_mujoco.world.steps import intended_steps

pytestmark = pytest.mark.sim

GRID = KeyframeGrid(3)
CRACK = Path(__file__).resolve().parents[1] / "scenarios" / "stair_crack.toml"


def test_pm_step_without_the_grasp_falls() -> None:
    sc = load_scenario(CRACK)
    cmds = commands_from_steps(intended_steps(sc, GRID))
    k_pm = next(c.k for c in cmds if c.p is Mode.PM)
    driver = ScenarioDriver(build_scene(sc), cmds, GRID, grasp_enabled=False)
    result = driver.run()
    assert result.fell or result.violations_of("contact", "gap"), result.summary()
    # the walk to the edge was fine; it is the PM step that fails
    first = result.violations[0]
    assert first.step == k_pm, result.summary()
    assert len(result.steps) == k_pm + 1


END_SWING = """name = "end_swing"
description = "two steps, then a swing onto the last tread"
[[tread]]
[[tread]]
rise = 0.0
[[tread]]
rise = 0.0
[[tread]]
crack = true
[[tread]]
rise = 0.0
"""


def test_a_run_may_end_with_a_swing(tmp_path) -> None:
    """The last move is a swing onto the map's last tread: the executive keeps it (nothing
    comes after it to wait for), the robot lands side by side there and stands (goal)."""
    import json

    from wbl_mujoco.cli import main

    path = tmp_path / "end_swing.toml"
    path.write_text(END_SWING)
    report = tmp_path / "r.json"
    assert main(["run", str(path), "--quiet", "--json", str(report)]) == 0
    steps = json.loads(report.read_text())["steps"]
    assert [(s["e"], s["p"]) for s in steps][-1] == ("sc", "PM")
