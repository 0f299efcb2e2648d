"""The toe-down rule of a climbing swing foot at its ankle's dorsiflexion limit, closed loop
(:mod:`wbl_mujoco.control.swing_pitch`)."""

from __future__ import annotations

from pathlib import Path

import pytest

from wbl_mujoco.run.closed_loop import run_scenario
from wbl_mujoco.world.parse import load_scenario

ROOT = Path(__file__).resolve().parents[1]


@pytest.mark.sim
def test_a_rear_foot_lifting_at_its_ankle_limit_clears_the_riser_it_climbs() -> None:
    """``random_50.toml`` draw 10: step 0 climbs a 0.13 m rise (hu, a hand push); in step 1 the
    right foot lifts off 0.46 m behind the CoM, its ankle at -1.02 of -1.2 rad, to cross that
    riser. Held level, its sole stayed at 0.117 m while its reference rose to 0.21 m, the toe
    struck the riser and the robot fell in step 1 (torso tilt 30 deg at 1.48 s). With the
    toe-down rule the foot pitches with its shank and steps 0 and 1 pass."""
    report = run_scenario(load_scenario(ROOT / "scenarios" / "random_50.toml", seed=10),
                          "automaton")
    assert [r.e for r in report.rows[:2]] == ["hu", "mu"], report.summary()
    assert [v for v in report.violations if v.step <= 1] == [], report.summary()
