"""The cheap finiteness check of the per-tick value types rejects what np.isfinite rejects."""

from __future__ import annotations

import numpy as np
import pytest

from wbl_mujoco.control.finite import all_finite
from wbl_mujoco.control.references import CoMReference, FrameReference
from wbl_mujoco.control.tasks.com_task import ComTask
from wbl_mujoco.exceptions import WblError


@pytest.mark.parametrize("bad", [np.nan, np.inf, -np.inf])
@pytest.mark.parametrize("shape", [(3,), (6,), (3, 3)])
def test_all_finite_agrees_with_isfinite(bad: float, shape: tuple[int, ...]) -> None:
    rng = np.random.default_rng(0)
    for _ in range(20):
        arr = rng.normal(scale=100.0, size=shape)
        assert all_finite(arr) == bool(np.all(np.isfinite(arr)))
        arr.flat[rng.integers(arr.size)] = bad
        assert not all_finite(arr)


def test_references_reject_non_finite_entries() -> None:
    with pytest.raises(WblError, match="CoM velocity"):
        CoMReference([0.0, 0.0, 0.9], [0.0, np.nan, 0.0])
    with pytest.raises(WblError, match="frame rotation"):
        FrameReference([0.0, 0.0, 0.0], np.diag([1.0, np.inf, 1.0]))


@pytest.mark.parametrize("weight", [np.nan, -1.0, np.inf, (1.0, np.nan, 1.0)])
def test_task_weights_must_be_finite_and_non_negative(weight: object) -> None:
    task = ComTask()
    with pytest.raises(WblError, match="weight"):
        task.set_weight(weight)
    with pytest.raises(WblError, match="CoM position"):
        task.set_target([0.0, np.nan, 0.9])
