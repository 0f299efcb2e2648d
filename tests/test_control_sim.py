"""Closed-loop MuJoCo runs of the whole-body controller at 1 kHz (marker ``sim``).

Each run starts from the ``home`` keyframe on flat ground; the robot moves only by the
controller's torques and MuJoCo's contact forces, pushes are external forces on the pelvis
(``data.xfrc_applied``). Every run asserts: no fall (pelvis above 0.6 of its standing height,
torso tilt under 30 degrees), CoM tracking RMS under 3 cm, zero QP failures, and no contact
between the world and any robot geom other than a sole corner.
"""

from __future__ import annotations

import numpy as np
import pytest

from wbl_mujoco.control.step_plan import SingleStep
from wbl_mujoco.control.trial import Push, Trial, TrialResult, shift_plan, stand_plan, sway_plan

pytestmark = pytest.mark.sim

PUSH = 150.0  # [N]
PUSH_TIME = 0.1  # [s]


def assert_nominal(result: TrialResult) -> None:
    assert result.min_height_ratio > 0.6, result.summary()
    assert result.max_tilt_deg < 30.0, result.summary()
    assert result.com_rms < 0.03, result.summary()
    assert result.qp_failures == 0, result.summary()
    assert result.ik_failures == 0, result.summary()
    assert result.foreign_contacts == [], result.foreign_contacts[:5]


def test_stand_10s():
    result = Trial().run(10.0, stand_plan)
    assert_nominal(result)
    # quiet standing: sub-millimetre CoM error and no torque ripple after the first second
    assert result.com_rms < 1e-3, result.summary()
    settled = result.tau[1000:]
    assert np.max(np.abs(np.diff(settled, axis=0))) < 0.05  # [N m] per tick


@pytest.mark.parametrize(
    "direction",
    [(1.0, 0.0, 0.0), (-1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, -1.0, 0.0)],
    ids=["forward", "backward", "left", "right"],
)
def test_push_recovery(direction):
    force = tuple(PUSH * np.asarray(direction))
    result = Trial().run(4.0, stand_plan, [Push(1.0, PUSH_TIME, force)])
    assert_nominal(result)
    # the push did move the robot (the test can fail) and it came back to the reference
    err = np.linalg.norm(result.com - result.com_ref, axis=1)
    assert err.max() > 0.005
    assert err[-200:].max() < 0.005


def test_lateral_sway():
    result = Trial().run(4.0, sway_plan(amplitude=0.04, frequency=0.5))
    assert_nominal(result)
    assert result.com_rms < 0.01
    assert np.ptp(result.com[:, 1]) > 0.07  # it really swayed ±4 cm


@pytest.mark.parametrize(
    ("swing", "length", "com_drop"), [(1, 0.15, 0.0), (0, 0.3, 0.06), (1, 0.4, 0.10)]
)
def test_single_step(swing, length, com_drop):
    trial = Trial()
    kin = trial.controller.kin
    feet = np.array([kin.frame_pose(c.frame).translation for c in trial.controller.foot_contacts])
    plan = SingleStep(feet, swing=swing, length=length, com_drop=com_drop)
    result = trial.run(5.0, plan)
    assert_nominal(result)
    sole = trial.data.site_xpos[trial.controller.index.sole_sites[swing]]
    np.testing.assert_allclose(sole, plan.landing(), atol=0.01)
    stance = trial.data.site_xpos[trial.controller.index.sole_sites[1 - swing]]
    np.testing.assert_allclose(stance, feet[1 - swing], atol=0.005)  # the stance foot held


def test_com_shift_and_hold():
    offset = (0.02, 0.05, -0.04)  # forward, toward the left foot, and down [m]
    result = Trial().run(3.0, shift_plan(offset, duration=1.0))
    assert_nominal(result)
    final = result.com[-1] - result.com[0]
    np.testing.assert_allclose(final, offset, atol=3e-3)
