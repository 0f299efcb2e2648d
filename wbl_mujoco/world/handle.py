"""Ceiling handles above cracked treads (the PM swing of DESIGN.md section 3).

For a crack at tread i a static body ``handle_<i>`` sits at the grasp point: x at the gap's
centre, y = 0, z = (height of the lower of the treads before and after the gap) +
:data:`HANDLE_HEIGHT`. Over a landing tread below the take-off one, a handle at HANDLE_HEIGHT
above the take-off tread leaves the far tread out of the straight legs' reach: the pendulum
brings the CoM back up to its lift-off height at the far side, and in paper_fig6's second swing
(landing 0.05 m lower) the feet touched only at the turning point, 1.05 s after the lift-off
(0.83 s in the first swing), the CoM at rest 0.96 m above the tread, and the robot fell back
towards the gap. It carries a
horizontal bar along y (geom ``handle_bar_<i>``, radius :data:`HANDLE_RADIUS`) and the site
``handle_<i>`` at the bar's centre, hung from a ceiling slab by two rods. Two inactive
``connect`` equalities per handle, ``grasp_<i>_left`` / ``grasp_<i>_right``, join the robot's
grasp site and the handle site; the run loop activates one when the hand's grasp site is within
3 cm of the bar (DESIGN.md section 4) and releases it on command.
"""

from __future__ import annotations

from dataclasses import dataclass

import mujoco

from wbl_mujoco.phase_space import geometry as geo
from wbl_mujoco.world.scenario import Scenario
from wbl_mujoco.world.staircase import CORRIDOR_HALF_WIDTH, base_height

# One definition shared with the phase-space planner (wbl_mujoco.phase_space.geometry):
# HANDLE_HEIGHT [m], bar axis above the lower tread around the gap (the robot's grasp site at full
# upward stretch reaches about 2.0-2.1 m above its soles); HANDLE_HALF_LENGTH [m], bar extent
# along y (both hands, y = +-0.24 at home, fit); HANDLE_RADIUS [m].
HANDLE_HEIGHT = geo.HANDLE_HEIGHT
HANDLE_HALF_LENGTH = geo.HANDLE_HALF_WIDTH
HANDLE_RADIUS = geo.HANDLE_RADIUS
CEILING_CLEARANCE = 0.40  # [m], ceiling slab underside above the bar axis
HANDLE_RGBA = (0.85, 0.65, 0.10, 1.0)
CEILING_RGBA = (0.50, 0.50, 0.55, 1.0)


@dataclass(frozen=True)
class HandlePlacement:
    """A ceiling handle.

    Attributes:
        tread: index of the cracked tread below it.
        body: name of its static body (also the name of its grasp site).
        pos: grasp point (bar centre) in world [m].
    """

    tread: int
    body: str
    pos: tuple[float, float, float]


def handle_name(i: int) -> str:
    return f"handle_{i}"


def grasp_equality_name(i: int, side: str) -> str:
    return f"grasp_{i}_{side}"


def handle_placements(scenario: Scenario) -> tuple[HandlePlacement, ...]:
    out = []
    for t in scenario.treads:
        if t.crack:
            before = scenario.treads[t.index - 1]
            nxt = scenario.treads[min(t.index + 1, len(scenario.treads) - 1)]
            low = min(before.height, nxt.height)  # HANDLE_HEIGHT above the lower tread
            out.append(HandlePlacement(t.index, handle_name(t.index),
                                       (t.x_center, 0.0, low + HANDLE_HEIGHT)))
    return tuple(out)


def add_handles(spec: mujoco.MjSpec, scenario: Scenario, robot_prefix: str) -> None:
    """Add every crack's handle, ceiling and grasp equalities to ``spec``."""
    cap, box = mujoco.mjtGeom.mjGEOM_CAPSULE, mujoco.mjtGeom.mjGEOM_BOX
    for h in handle_placements(scenario):
        t = scenario.treads[h.tread]
        x, y, z = h.pos
        body = spec.worldbody.add_body(name=h.body, pos=[x, y, z])
        body.add_geom(name=f"handle_bar_{h.tread}", type=cap, size=[HANDLE_RADIUS, 0, 0],
                      fromto=[0, -HANDLE_HALF_LENGTH, 0, 0, HANDLE_HALF_LENGTH, 0],
                      rgba=list(HANDLE_RGBA))
        body.add_site(name=h.body, pos=[0, 0, 0], size=[0.015, 0, 0], rgba=[1, 0.2, 0.2, 0.8])
        for k, yy in enumerate((-HANDLE_HALF_LENGTH, HANDLE_HALF_LENGTH)):
            body.add_geom(name=f"handle_rod_{h.tread}_{k}", type=cap, size=[0.012, 0, 0],
                          fromto=[0, yy, 0, 0, yy, CEILING_CLEARANCE], rgba=list(HANDLE_RGBA))
        w = CORRIDOR_HALF_WIDTH
        y_lo, y_hi = -HANDLE_HALF_LENGTH - 0.15, w + 0.28  # slab from the bar to the column
        spec.worldbody.add_geom(
            name=f"ceiling_{h.tread}", type=box,
            pos=[x, (y_lo + y_hi) / 2.0, z + CEILING_CLEARANCE + 0.03],
            size=[t.length / 2.0 + 0.15, (y_hi - y_lo) / 2.0, 0.03], rgba=list(CEILING_RGBA))
        z_base = base_height(scenario)
        z_top = z + CEILING_CLEARANCE + 0.06
        # one column on the far (+y) side holds the ceiling, leaving the view from -y open
        spec.worldbody.add_geom(
            name=f"ceiling_column_{h.tread}", type=box,
            pos=[x, w + 0.2, (z_base + z_top) / 2.0], size=[0.08, 0.08, (z_top - z_base) / 2.0],
            rgba=list(CEILING_RGBA))
        for side in ("left", "right"):
            spec.add_equality(
                name=grasp_equality_name(h.tread, side), type=mujoco.mjtEq.mjEQ_CONNECT,
                objtype=mujoco.mjtObj.mjOBJ_SITE, name1=f"{robot_prefix}{side}_grasp",
                name2=h.body, active=False)
