"""A replan keeps the footholds already planted and, where the new moves allow it, the landing
of the step under way (:meth:`~wbl_mujoco.control.driver.ScenarioDriver._replan`).

The case is ``random_50.toml``'s draw 1: a human steps onto tread 2 while the robot walks
step 0 onto tread 1. The stop the executive then commands on tread 1 (its closing foot near
the tread's centre) pulls step 0's landing 4 cm back when only the planted stance foot is
pinned; a foot in the air then lands short of a step length already at its cell's edge.
"""

from __future__ import annotations

import dataclasses
from pathlib import Path

import pytest

from wbl_mujoco.control.drive_result import Replan
from wbl_mujoco.control.driver import ScenarioDriver
from wbl_mujoco.control.walk_tuning import WALK_PARAMS
from wbl_mujoco.phase_space import KeyframeGrid, commands_from_steps
from wbl_mujoco.phase_space.walks import plan_walk
from wbl_mujoco.spec.vocabulary import Mode
from wbl_mujoco.world.parse import load_scenario
from wbl_mujoco.world.scene import build_scene
from wbl_mujoco.world.steps import intended_steps

SCENARIOS = Path(__file__).resolve().parent.parent / "scenarios"
GRID = KeyframeGrid(3)


@pytest.fixture(scope="module")
def draw_1():
    scenario = load_scenario(SCENARIOS / "random_50.toml", seed=1)
    with_stop = commands_from_steps(intended_steps(scenario, GRID))
    assert with_stop[1].p is Mode.SLM and with_stop[1].from_tread == 1
    # what the executive commanded before it saw the human: no stop on tread 1
    unseen = (with_stop[0], *(dataclasses.replace(c, k=c.k - 1) for c in with_stop[2:]))
    return scenario, unseen, with_stop


def test_the_stop_alone_would_move_the_landing_of_the_step_under_way(draw_1) -> None:
    """The premise: with only the planted foot pinned the new plan lands step 0 elsewhere."""
    scenario, unseen, with_stop = draw_1
    _, old = plan_walk(unseen, 0, scenario.treads, GRID, WALK_PARAMS)
    _, free = plan_walk(with_stop, 0, scenario.treads, GRID, WALK_PARAMS,
                        pinned={0: float(old.steps[0].foothold[0])})
    assert abs(free.steps[1].foothold[0] - old.steps[0].landing[0]) > 0.02


def test_a_replan_keeps_the_landing_of_the_step_under_way(draw_1) -> None:
    scenario, unseen, with_stop = draw_1
    driver = ScenarioDriver(build_scene(scenario), unseen, GRID)
    old = driver.plan
    step = old.steps[0]
    tau = 0.5 * (step.t_start + step.t_end)
    assert old.sample(tau).k == 0
    driver.clock = driver.make_clock(old)  # as run() starts it
    driver._replan(Replan(tuple(with_stop), {}, "a human on tread 2"), tau)
    new = driver.plan
    assert new.steps[1].command.p is Mode.SLM
    assert new.steps[0].foothold[0] == pytest.approx(step.foothold[0], abs=1e-9)
    assert new.steps[1].foothold[0] == pytest.approx(step.landing[0], abs=1e-9)
    # the stop fits on tread 1 behind that landing: its closing foot stays on the tread
    tread = scenario.treads[1]
    assert tread.x_start < new.steps[1].landing[0] < tread.x_end
