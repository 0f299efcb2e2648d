"""Foot swings: the lift-off's horizontal start behind a riser (:func:`horizontal_start`) and the
foothold program's clearance from a huge rise's riser (:func:`plan_footholds`)."""

from __future__ import annotations

import numpy as np
import pytest
from phase_fixtures import E, cmd, make_treads

from wbl_mujoco.phase_space import KeyframeGrid, PlannerParams
from wbl_mujoco.phase_space.errors import PlanError
from wbl_mujoco.phase_space.footholds import plan_footholds
from wbl_mujoco.phase_space.swing import (
    HORIZONTAL_START,
    LATEST_HORIZONTAL_START,
    Swing,
    horizontal_start,
)
from wbl_mujoco.spec.vocabulary import STOP, Keyframe

TOE = 0.11
MARGIN = 0.04


def _worst_clearance(swing: Swing, edge: tuple[float, float]) -> float:
    """Lowest sole height above the edge [m] while the sole straddles it (toe past it, heel
    not yet)."""
    xe, ze = edge
    worst = np.inf
    for t in np.linspace(swing.t0, swing.t1, 2001):
        (x, _, z), _ = swing.eval(t)
        if x + TOE > xe and x - TOE < xe:
            worst = min(worst, z - ze)
    return worst


def test_a_foot_away_from_any_riser_keeps_the_default_start() -> None:
    # from a tread centre to the next one, 0.05 m up: the toe is 0.19 m from the riser
    h0 = horizontal_start((0.0, -0.1, 0.0), (1.2, -0.1, 0.05), 0.13, [(0.3, 0.05)], TOE)
    assert h0 == HORIZONTAL_START


def test_a_foot_just_behind_a_riser_rises_before_it_moves() -> None:
    # the toe 2 cm behind a 0.07 m riser (measured on random_50: with the default start the
    # toe caught on the riser's edge and the robot fell)
    p0, p1, z_peak, edge = (0.17, -0.15, 0.0), (1.37, -0.1, 0.03), 0.15, (0.3, 0.07)
    h0 = horizontal_start(p0, p1, z_peak, [edge], TOE, margin=MARGIN)
    assert HORIZONTAL_START < h0 < LATEST_HORIZONTAL_START
    late = Swing(0.0, 0.5, p0, p1, z_peak, h0)
    early = Swing(0.0, 0.5, p0, p1, z_peak)
    assert _worst_clearance(late, edge) >= MARGIN - 2e-3
    # the default swing passes the edge 6 mm above it: the lagging foot hit it
    assert _worst_clearance(early, edge) < 0.01
    # the swing still lands where it should, and moves only horizontally after h0
    assert late.eval(0.5)[0] == pytest.approx(p1)
    assert late.eval(h0 * 0.5)[0][:2] == pytest.approx(p0[:2])


def test_horizontal_blend_is_the_swings_own() -> None:
    sw = Swing(1.0, 1.6, (0.0, 0.1, 0.0), (1.2, -0.1, 0.05), 0.13, 0.2)
    for t in np.linspace(1.0, 1.6, 13):
        s, ds = sw.horizontal_blend(t)
        (x, y, _), (vx, vy, _) = sw.eval(t)
        assert x == pytest.approx(1.2 * s)
        assert y == pytest.approx(0.1 - 0.2 * s)
        assert vx == pytest.approx(1.2 * ds)


def _riser_treads(rise: float):
    # the gap's edge pulls the footholds forward (prefer), a riser waits on tread 1
    return make_treads([(0.0, 0.6, False, None), (0.0, 0.6, False, None),
                        (rise, 0.6, False, None), (0.0, 0.6, False, None)])


@pytest.mark.parametrize("clearance", [0.0, 0.08])
def test_footholds_keep_the_toe_back_from_a_huge_riser(clearance: float) -> None:
    treads = _riser_treads(0.15)
    q = Keyframe(1, 1)
    commands = [cmd(0, E.MU, q, 0, 1), cmd(1, E.HU, Keyframe(0, 1), 1, 2),
                cmd(2, E.MU, q, 2, 3)]
    p = PlannerParams(com_height=0.73, riser_clearance=clearance)
    edge = treads[3].x_end - (p.foot_half_length + p.foothold_margin)
    xs = plan_footholds(commands, treads, KeyframeGrid(3), p, prefer={3: edge})
    toe_room = treads[1].x_end - (xs[1] + p.foot_half_length)
    if clearance:
        assert toe_room >= p.foothold_margin + clearance - 1e-6
    else:  # without it the preferred edge pushes that foot to the riser
        assert toe_room < p.foothold_margin + 0.08 - 1e-3


def test_moderate_risers_get_no_extra_room() -> None:
    treads = _riser_treads(0.05)
    q = Keyframe(1, 1)
    commands = [cmd(k, E.MU, q, k, k + 1) for k in range(3)]
    p = PlannerParams(com_height=0.73)
    free = plan_footholds(commands, treads, KeyframeGrid(3),
                          PlannerParams(com_height=0.73, riser_clearance=0.0))
    assert plan_footholds(commands, treads, KeyframeGrid(3), p) == pytest.approx(free)



def test_soft_cells_keep_planted_footholds_where_hard_cells_cannot() -> None:
    """A replan whose planted footholds leave two stops no room (random_50 draw 4: a stop on
    each of two 0.6 m treads after a planted step): with hard cells there are no footholds;
    with ``soft_cells`` the planted ones stay and the lengths leave their cells by as little
    as the treads allow. Before, the driver then planned without pins and moved the planted
    stance foot 11 cm back."""
    treads = make_treads([(0.0, 0.6, False, None), (0.15, 0.6, False, None),
                          (0.07, 0.6, False, 2.0), (0.0, 0.6, False, 2.0),
                          (0.0, 0.6, False, None)])
    q, stop = Keyframe(1, 1), Keyframe(special=STOP)
    grid = KeyframeGrid(3)
    commands = [cmd(0, E.HU, q, 0, 1), cmd(1, E.HA, stop, 1, 1), cmd(2, E.MU, q, 1, 2),
                cmd(3, E.HA, stop, 2, 2), cmd(4, E.MU, q, 2, 3)]
    p = PlannerParams(com_height=0.73)
    pinned = {0: 0.09, 1: 0.68}
    with pytest.raises(PlanError):
        plan_footholds(commands, treads, grid, p, pinned=pinned)
    xs = plan_footholds(commands, treads, grid, p, pinned=pinned, soft_cells=True)
    assert xs[0] == pytest.approx(0.09) and xs[1] == pytest.approx(0.68)
    lengths = [xs[c.k + 1] - xs[c.k] for c in commands]
    excess = [max(grid.cell(c.q).l_lo - d, d - grid.cell(c.q).l_hi, 0.0)
              for c, d in zip(commands, lengths, strict=True)]
    assert 0.0 < sum(excess) < 0.05, lengths
