"""Geometry the phase-space planner shares with the world builder (DESIGN.md sections 3, 5).

World frame: x forward (walking direction), y left, z up, [m]. The world helper imports these
to place the props the modes need; the planner reads them through :class:`PlannerParams`.

Ceiling handle (PM, the swing over a cracked tread): a horizontal bar along y, centred at
x = gap centre (the cracked tread's ``x_center``), y = 0, at height
z = ``height`` of the lower of the treads before and after the gap + :data:`HANDLE_HEIGHT`
(see :mod:`wbl_mujoco.world.handle`). With the nominal CoM height 0.88 m the hand-to-CoM
pendulum length is 1.95 - 0.88 = 1.07 m, omega_PM = sqrt(g / 1.07) = 3.03 rad/s; the bar
spans |y| <= :data:`HANDLE_HALF_WIDTH` so either hand reaches it.

Side rails (MMCM, huge rise/drop): a rail on each side at y = +/- :data:`RAIL_Y` whose top
surface follows the treads at :data:`RAIL_HEIGHT` above the tread below it. The hand pushes
down on its top (contact normal +z in the world frame).
"""

from __future__ import annotations

GRAVITY = 9.81  # [m/s^2]
HANDLE_HEIGHT = 1.95  # [m] above the lower tread around the gap
# 2.0 was at the robot's reach: standing on straight legs at the edge (sole centre 0.14 m behind
# it), the closed loop brought the grasp site to 2.067 m, 3.3 cm from the bar axis 0.3 m beyond
# the edge, just outside the 3 cm grasp radius (stair_crack, measured); 1.95 leaves 2 cm.
HANDLE_HALF_WIDTH = 0.3  # [m] half length of the handle bar along y
HANDLE_RADIUS = 0.02  # [m] bar radius (the grasp site targets the bar axis)
RAIL_Y = 0.40  # [m] lateral position of the left rail (the right one is at -RAIL_Y)
RAIL_HEIGHT = 0.90  # [m] rail top above the tread below it
FOOT_HALF_LENGTH = 0.11  # [m] half length of the sole along x (keeps footholds on a tread)
