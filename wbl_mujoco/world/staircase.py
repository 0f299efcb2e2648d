"""The staircase prop: treads as boxes, cracked treads as real holes with broken edges.

World frame: x forward, y left, z up [m]. Tread i is a box over x in [x_start, x_end],
|y| <= :data:`CORRIDOR_HALF_WIDTH`, from the base z_base up to its top at ``height``
(geom ``tread_<i>``). A cracked tread has no box: the gap is a pit down to the base, whose
bottom is the geom ``gap_floor_<i>`` (a monitor detects a fall by a contact with it), with
jagged, darker slab remains at both gap edges (visual only, contype 0) and debris on the pit
floor. A side landing ``landing_<i>`` beside a human's tread is where the human waits.
"""

from __future__ import annotations

import mujoco
import numpy as np

from wbl_mujoco.world.scenario import Scenario

CORRIDOR_HALF_WIDTH = 0.6  # [m], treads span |y| <= this
GAP_DEPTH = 1.0  # [m], the pit floor lies this far below the lowest tread
LANDING_WIDTH = 1.2  # [m], side landing beside a human's tread (y > corridor)
TREAD_RGBA = ((0.72, 0.70, 0.66, 1.0), (0.62, 0.60, 0.57, 1.0))  # alternating, to see edges
BROKEN_RGBA = (0.30, 0.27, 0.25, 1.0)
GAP_FLOOR_RGBA = (0.45, 0.12, 0.10, 1.0)
LANDING_RGBA = (0.55, 0.62, 0.55, 1.0)

BOX = mujoco.mjtGeom.mjGEOM_BOX


def tread_geom(i: int) -> str:
    return f"tread_{i}"


def gap_floor_geom(i: int) -> str:
    return f"gap_floor_{i}"


def base_height(scenario: Scenario) -> float:
    """z of the staircase base and pit floor [m]: GAP_DEPTH below the lowest tread."""
    return min(t.height for t in scenario.treads) - GAP_DEPTH


def _box(body: mujoco.MjsBody, name: str, lo: np.ndarray, hi: np.ndarray,
         rgba: tuple[float, ...], collide: bool = True) -> mujoco.MjsGeom:
    """An axis-aligned box geom spanning lo..hi (world corners)."""
    g = body.add_geom(name=name, type=BOX, pos=list((lo + hi) / 2.0),
                      size=list((hi - lo) / 2.0), rgba=list(rgba))
    if not collide:
        g.contype = 0
        g.conaffinity = 0
    return g


def add_staircase(spec: mujoco.MjSpec, scenario: Scenario) -> None:
    """Add treads, gaps (pit floor, broken edges, debris) and side landings to ``spec``."""
    world = spec.worldbody
    zb = base_height(scenario)
    w = CORRIDOR_HALF_WIDTH
    treads = scenario.treads
    for t in treads:
        if t.crack:
            _add_gap(world, scenario, t.index, zb)
            continue
        _box(world, tread_geom(t.index), np.array([t.x_start, -w, zb]),
             np.array([t.x_end, w, t.height]), TREAD_RGBA[t.index % 2])
        if t.human_s is not None:
            _box(world, f"landing_{t.index}", np.array([t.x_start, w, zb]),
                 np.array([t.x_end, w + LANDING_WIDTH, t.height]), LANDING_RGBA)


def _add_gap(world: mujoco.MjsBody, scenario: Scenario, i: int, zb: float) -> None:
    t = scenario.treads[i]
    before, after = scenario.treads[i - 1], scenario.treads[i + 1]
    w = CORRIDOR_HALF_WIDTH
    _box(world, gap_floor_geom(i), np.array([t.x_start, -w, zb]),
         np.array([t.x_end, w, zb + 0.02]), GAP_FLOOR_RGBA)
    rng = np.random.default_rng(1000 + i)  # fixed look per gap
    for side, edge_x, top, sign in (("rear", t.x_start, before.height, 1.0),
                                    ("front", t.x_end, after.height, -1.0)):
        ys = np.linspace(-w + 0.08, w - 0.08, 7)
        for k, y in enumerate(ys):
            reach = float(rng.uniform(0.02, 0.09))  # how far the slab remains stick out [m]
            drop = float(rng.uniform(0.008, 0.03))  # top below the tread surface [m]
            thick = float(rng.uniform(0.05, 0.12))
            half_w = float(rng.uniform(0.05, 0.09))
            x0, x1 = sorted((edge_x, edge_x + sign * reach))
            g = _box(world, f"crack_edge_{i}_{side}_{k}",
                     np.array([x0, y - half_w, top - drop - thick]),
                     np.array([x1, y + half_w, top - drop]), BROKEN_RGBA, collide=False)
            angle = float(rng.uniform(-0.35, 0.35))
            g.quat = [np.cos(angle / 2.0), np.sin(angle / 2.0), 0.0, 0.0]
    for k in range(3):  # fallen slab pieces on the pit floor
        x = float(rng.uniform(t.x_start + 0.1, t.x_end - 0.1))
        y = float(rng.uniform(-w + 0.15, w - 0.15))
        g = world.add_geom(name=f"debris_{i}_{k}", type=BOX, pos=[x, y, zb + 0.06],
                           size=[float(rng.uniform(0.05, 0.12)), float(rng.uniform(0.08, 0.2)),
                                 0.04], rgba=list(BROKEN_RGBA))
        g.contype = 0
        g.conaffinity = 0
        yaw = float(rng.uniform(0, np.pi))
        tilt = float(rng.uniform(-0.3, 0.3))
        q = np.zeros(4)
        mujoco.mju_euler2Quat(q, np.array([tilt, 0.0, yaw]), "xyz")
        g.quat = list(q)
