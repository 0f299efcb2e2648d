"""Handrails along the corridor, where the MMCM hand contacts (*_ah, *_af) land.

Every tread with a surface carries a rail segment on each side, following the stair: a
horizontal capsule along x at y = +-:data:`RAIL_Y` whose top lies :data:`RAIL_HEIGHT` above
the tread top (axis RAIL_RADIUS lower), from x_start + :data:`RAIL_INSET` to
x_end - RAIL_INSET (geoms ``rail_left_<i>``, ``rail_right_<i>``), on a post at its rear end.
Over a gap there is no rail (the swing uses the ceiling handle). The rails are on every other
tread, the human's included (the planner may put either hand on any tread's rail); the
kinematic human passes through the left one when it walks in (it collides with the robot only).
"""

from __future__ import annotations

import mujoco

from wbl_mujoco.phase_space import geometry as geo
from wbl_mujoco.world.scenario import Scenario

RAIL_Y = geo.RAIL_Y  # [m], |y| of the rail axes (shared with the phase-space planner)
RAIL_HEIGHT = geo.RAIL_HEIGHT  # [m], rail *top* above the tread top (where the hand pushes)
RAIL_RADIUS = 0.025  # [m]
RAIL_INSET = 0.03  # [m], gap between segments of adjacent treads
RAIL_RGBA = (0.35, 0.40, 0.45, 1.0)
SIDES = (("left", RAIL_Y), ("right", -RAIL_Y))


def rail_geom(i: int, side: str) -> str:
    return f"rail_{side}_{i}"


def add_handrails(spec: mujoco.MjSpec, scenario: Scenario) -> None:
    cap = mujoco.mjtGeom.mjGEOM_CAPSULE
    for t in scenario.treads:
        if t.crack:
            continue
        z = t.height + RAIL_HEIGHT - RAIL_RADIUS  # axis; the top is at RAIL_HEIGHT
        for side, y in SIDES:
            x0, x1 = t.x_start + RAIL_INSET, t.x_end - RAIL_INSET
            spec.worldbody.add_geom(name=rail_geom(t.index, side), type=cap,
                                    size=[RAIL_RADIUS, 0, 0], fromto=[x0, y, z, x1, y, z],
                                    rgba=list(RAIL_RGBA))
            spec.worldbody.add_geom(name=f"rail_post_{side}_{t.index}", type=cap,
                                    size=[0.015, 0, 0],
                                    fromto=[x0 + 0.03, y, t.height, x0 + 0.03, y, z],
                                    rgba=list(RAIL_RGBA))
