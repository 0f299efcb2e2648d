r"""The grasp abstraction (DESIGN.md section 4).

**Grasp.** Each ceiling handle ``handle_<i>`` carries two inactive ``connect`` equalities
``grasp_<i>_left`` / ``grasp_<i>_right`` that tie the robot's grasp site to the handle site
(:mod:`wbl_mujoco.world.handle`). :class:`GraspManager` is the only code that switches them: per
tick it activates a *requested* grasp only while the distance between the hand's grasp site and
the handle site is at most :data:`GRASP_RADIUS` (3 cm), so nothing is ever teleported, and it
deactivates the equality on release. ``data.eq_active`` is the one thing it writes; the
robot's state is left to the physics. While an equality is active the arm carries the load
through its joint torques (the controller's grasped hand is a bilateral point contact).

Two model parameters belong to the grasp:

- the contact exclusion, set before a run (:func:`grasp_model`): the hand bodies and the handle
  bodies do not collide with each other. The robot's hand is a box that cannot close around
  the bar, so at the grasp site (palm centre) the box necessarily overlaps the 2 cm bar; the
  closed fingers are what the equality stands for. Every other robot geom (forearms included)
  still collides with the handle;
- the equality's ``solref`` time constant: :func:`grasp_model` sets the closed value
  :data:`GRASP_TIMECONST` (MuJoCo's default 0.02 s lets a hanging grasp drift by millimetres),
  and :class:`GraspManager` lets a grasp close like fingers: from :data:`CLOSING_TIMECONST` at
  activation to the closed value over :data:`CLOSING_TIME` (a model parameter of the active
  grasp, written in ``model.eq_solref``; never a state write).
"""
from __future__ import annotations

import dataclasses
import math
from collections.abc import Sequence
from dataclasses import dataclass

import mujoco

from wbl_mujoco.exceptions import WblError
from wbl_mujoco.robot.model import SIDES
from wbl_mujoco.robot.robot_index import RobotIndex
from wbl_mujoco.world.handle import HandlePlacement, grasp_equality_name
from wbl_mujoco.world.scene import ROBOT_PREFIX, Scene

GRASP_RADIUS = 0.03  # [m] grasp site to handle site distance at which a grasp may close
GRASP_TIMECONST = 0.005  # [s] solref time constant of a closed grasp equality (MuJoCo: 0.02)
CLOSING_TIMECONST = 0.1  # [s] its time constant at the instant the grasp starts closing
CLOSING_TIME = 0.3  # [s] time over which the grasp stiffens from closing to closed

def side_index(hand: int | str) -> int:
    if isinstance(hand, str):
        if hand not in SIDES:
            raise WblError(f"grasp: hand must be one of {SIDES}, got {hand!r}")
        return SIDES.index(hand)
    if hand not in (0, 1):
        raise WblError(f"grasp: hand index must be 0 (left) or 1 (right), got {hand}")
    return int(hand)


def grasp_model(scene: Scene, timeconst: float = GRASP_TIMECONST,
                prefix: str = ROBOT_PREFIX) -> Scene:
    """The scene recompiled with the grasp's model parameters (module docstring).

    Adds a contact exclusion between each hand body and each handle body to the composed spec,
    recompiles, and stiffens every grasp equality's solref time constant to ``timeconst`` [s].
    Returns a new :class:`Scene` (the input is left unchanged apart from its spec, which gains
    the exclusions).
    """
    if timeconst < 2.0 * float(scene.model.opt.timestep):
        raise WblError(f"grasp: solref time constant {timeconst} s is below 2 timesteps")
    spec = scene.spec
    for h in scene.handles:
        for side in SIDES:
            name = f"grasp_exclude_{side}_hand_{h.tread}"
            if any(e.name == name for e in spec.excludes):
                continue
            spec.add_exclude(name=name, bodyname1=f"{prefix}{side}_hand", bodyname2=h.body)
    model = spec.compile()
    for h in scene.handles:
        for side in SIDES:
            eq = model.equality(grasp_equality_name(h.tread, side)).id
            model.eq_solref[eq, 0] = timeconst
    return dataclasses.replace(scene, model=model)


@dataclass(frozen=True)
class GraspEvent:
    """A grasp closing or opening.

    Attributes:
        t: simulation time [s].
        hand: 0 left, 1 right.
        handle: tread index of the handle.
        closed: True when the grasp closed, False when it was released.
        distance: grasp site to handle site distance at that instant [m].
    """

    t: float
    hand: int
    handle: int
    closed: bool
    distance: float


class GraspManager:
    """Switches the hand-handle ``connect`` equalities (the one grasp abstraction).

    Per tick the caller states what the planner wants with :meth:`request` / :meth:`release`
    and calls :meth:`update` (before ``mj_step``). A requested grasp closes at the first tick
    at which the grasp site is within ``radius`` of the handle site; a release opens it at the
    next :meth:`update`. Ids are resolved once; :meth:`update` costs two distance evaluations
    per pending request.

    Args:
        model: the compiled scene (with its ``grasp_<i>_<side>`` equalities).
        handles: the scene's handles.
        index: the robot in the scene.
        radius: activation distance [m] (default :data:`GRASP_RADIUS`).
        closing_time: the grasp closes like fingers around the bar: over this time [s] after
            activation the equality's solref time constant falls geometrically from
            ``closing_timeconst`` to ``closed_timeconst`` [s] (0: closed at once). Without it
            a grasp activated 3 cm from the bar at full arm stretch yanks the whole robot up
            by 3 cm within a few milliseconds.
    """

    def __init__(self, model: mujoco.MjModel, handles: Sequence[HandlePlacement],
                 index: RobotIndex, radius: float = GRASP_RADIUS,
                 closing_time: float = CLOSING_TIME,
                 closing_timeconst: float = CLOSING_TIMECONST,
                 closed_timeconst: float = GRASP_TIMECONST) -> None:
        if radius <= 0.0:
            raise WblError(f"grasp: radius must be > 0, got {radius}")
        if closing_time < 0.0 or not 0.0 < closed_timeconst <= closing_timeconst:
            raise WblError("grasp: need closing_time >= 0 and 0 < closed <= closing timeconst")
        self.model = model
        self.radius = float(radius)
        self.closing_time = float(closing_time)
        self.timeconsts = (float(closing_timeconst), float(closed_timeconst))
        self._closed_at: list[float] = [math.nan, math.nan]
        self.handles = {h.tread: h for h in handles}
        self._site = {h.tread: int(model.site(h.body).id) for h in handles}
        self._eq = {
            (h.tread, k): int(model.equality(grasp_equality_name(h.tread, side)).id)
            for h in handles for k, side in enumerate(SIDES)
        }
        self._grasp_site = tuple(int(s) for s in index.grasp_sites)
        self._wanted: list[int | None] = [None, None]
        self._held: list[int | None] = [None, None]
        self._release: list[bool] = [False, False]
        self.events: list[GraspEvent] = []

    def request(self, hand: int | str, handle: int) -> None:
        """The planner wants ``hand`` to grasp the handle over tread ``handle``."""
        k = side_index(hand)
        if handle not in self.handles:
            raise WblError(f"grasp: no handle over tread {handle} "
                           f"(handles: {sorted(self.handles)})")
        self._wanted[k] = handle
        self._release[k] = False

    def release(self, hand: int | str) -> None:
        """The planner wants ``hand`` to let go (at the next :meth:`update`)."""
        k = side_index(hand)
        self._wanted[k] = None
        self._release[k] = True

    def distance(self, data: mujoco.MjData, hand: int | str, handle: int) -> float:
        """Grasp site of ``hand`` to the site of handle ``handle`` [m] (``data`` after
        kinematics, e.g. the previous ``mj_step``)."""
        k = side_index(hand)
        diff = data.site_xpos[self._grasp_site[k]] - data.site_xpos[self._site[handle]]
        return float(math.sqrt(diff @ diff))

    def update(self, data: mujoco.MjData) -> list[GraspEvent]:
        """Close requested grasps within reach, open released ones; returns this tick's events."""
        out: list[GraspEvent] = []
        for k in range(len(SIDES)):
            held = self._held[k]
            if held is not None and not self._release[k]:
                self._stiffen(self._eq[(held, k)], float(data.time) - self._closed_at[k])
            if held is not None and self._release[k]:
                data.eq_active[self._eq[(held, k)]] = 0
                self._held[k] = None
                out.append(GraspEvent(float(data.time), k, held, False,
                                      self.distance(data, k, held)))
            self._release[k] = False
            wanted = self._wanted[k]
            if wanted is not None and self._held[k] is None:
                dist = self.distance(data, k, wanted)
                if dist <= self.radius:
                    eq = self._eq[(wanted, k)]
                    self._stiffen(eq, 0.0)
                    data.eq_active[eq] = 1
                    self._closed_at[k] = float(data.time)
                    self._held[k] = wanted
                    out.append(GraspEvent(float(data.time), k, wanted, True, dist))
        self.events += out
        return out

    def _stiffen(self, eq: int, age: float) -> None:
        soft, firm = self.timeconsts
        x = 1.0 if self.closing_time == 0.0 else min(max(age / self.closing_time, 0.0), 1.0)
        self.model.eq_solref[eq, 0] = soft * (firm / soft) ** x

    def grasping(self, hand: int | str) -> bool:
        """True while ``hand``'s grasp equality is active."""
        return self._held[side_index(hand)] is not None

    @property
    def any_grasping(self) -> bool:
        """True while any hand holds a handle (the ``grasping`` flag of the monitors)."""
        return any(h is not None for h in self._held)

    def held(self, hand: int | str) -> int | None:
        """The handle (tread index) ``hand`` holds, or None."""
        return self._held[side_index(hand)]

    def __repr__(self) -> str:
        return f"GraspManager(radius={self.radius}, held={self._held})"
