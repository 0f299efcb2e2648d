"""The keyframe grid and the abstraction map T (phase_space/keyframes.py)."""

from __future__ import annotations

import numpy as np
import pytest

from wbl_mujoco.phase_space.keyframes import SWING_VALUE, KeyframeGrid
from wbl_mujoco.spec.vocabulary import Keyframe, keyframes


def test_paper_levels() -> None:
    g = KeyframeGrid(3)
    np.testing.assert_allclose(g.apex_velocities, [0.4, 0.6, 0.8])
    np.testing.assert_allclose(g.step_lengths, [0.5, 0.6, 0.7])
    assert g.value(Keyframe(special="stop")) == (0.0, 0.15)
    assert g.value(Keyframe(special="swing")) == SWING_VALUE
    assert g.nominal == Keyframe(1, 1)
    with pytest.raises(ValueError):
        g.apex_velocities[0] = 1.0  # read-only


@pytest.mark.parametrize("n", [1, 2, 3, 5, 8])
def test_cells_tile_the_range_and_T_inverts_them(n: int) -> None:
    g = KeyframeGrid(n)
    rng = np.random.default_rng(n)
    for q in keyframes(n):
        if not q.is_normal:
            continue
        c = g.cell(q)
        v, l = g.value(q)
        assert c.contains(v, l)
        for _ in range(20):
            a = rng.uniform(c.v_lo + 1e-9, c.v_hi - 1e-9)
            b = rng.uniform(c.l_lo + 1e-9, c.l_hi - 1e-9)
            assert g.abstraction(a, b) == q
    lo = g.cell(Keyframe(0, 0))
    hi = g.cell(Keyframe(n - 1, n - 1))
    assert g.abstraction(lo.v_lo - 0.01, 0.6) is None
    assert g.abstraction(0.6, hi.l_hi + 0.01) is None


def test_outer_cells_extend_half_a_spacing() -> None:
    g = KeyframeGrid(3)
    c = g.cell(Keyframe(0, 2))
    assert c.v_lo == pytest.approx(0.3) and c.v_hi == pytest.approx(0.5)
    assert c.l_lo == pytest.approx(0.65) and c.l_hi == pytest.approx(0.75)
    assert g.level_of_step_length(0.64) == 1
    assert g.level_of_step_length(0.66) == 2


def test_names_round_trip() -> None:
    for q in keyframes(4):
        assert Keyframe.parse(q.name) == q
    with pytest.raises(ValueError):
        Keyframe.parse("q1")
