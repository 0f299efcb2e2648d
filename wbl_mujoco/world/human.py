"""Humans that step onto the staircase: placement and the kinematic walk-in/stand/leave script.

A human for tread j is the mocap body ``human_<j>`` (the CMU human of
:mod:`wbl_mujoco.world.human_model` underneath, geoms prefixed ``human_<j>/``). It waits on the
side landing beside tread j, out of the corridor. When the robot's pelvis passes
``trigger_x`` (the rear edge of the tread before the one the robot stops on, so that the human
stands on tread j before the robot lands where it must stop), it walks in along -y at
:data:`WALK_SPEED`, stands at the standing spot facing the robot for ``stand_s`` seconds, and
walks back out. The run loop writes only ``data.mocap_pos`` / ``data.mocap_quat`` of the human.
"""

from __future__ import annotations

import enum
from dataclasses import dataclass

import numpy as np

from wbl_mujoco.world.scenario import Scenario
from wbl_mujoco.world.staircase import CORRIDOR_HALF_WIDTH, LANDING_WIDTH

WALK_SPEED = 1.4  # [m/s]
STAND_OFFSET_X = 0.08  # [m], standing spot ahead of the tread centre (away from the robot)
PARK_Y = CORRIDOR_HALF_WIDTH + LANDING_WIDTH / 2.0  # [m], waiting spot on the side landing

# mocap quaternions (w, x, y, z) of the mount frame; the human faces the frame's +x
FACE_ROBOT = (0.0, 0.0, 0.0, 1.0)  # facing -x
FACE_IN = (np.sqrt(0.5), 0.0, 0.0, -np.sqrt(0.5))  # facing -y (walking into the corridor)
FACE_OUT = (np.sqrt(0.5), 0.0, 0.0, np.sqrt(0.5))  # facing +y


def human_body(j: int) -> str:
    return f"human_{j}"


@dataclass(frozen=True)
class HumanPlacement:
    """Where and when the human of tread ``tread`` appears.

    Attributes:
        tread: the tread the human steps onto.
        body: its mocap body name.
        stand_pos: standing spot (soles) in world [m].
        park_pos: waiting spot on the side landing [m].
        trigger_x: robot pelvis x [m] that starts the walk-in.
        stand_s: seconds it stands on the tread.
        stop_tread: the tread the robot stops on (before the human, or before the gap).
    """

    tread: int
    body: str
    stand_pos: tuple[float, float, float]
    park_pos: tuple[float, float, float]
    trigger_x: float
    stand_s: float
    stop_tread: int


def human_placements(scenario: Scenario) -> tuple[HumanPlacement, ...]:
    out = []
    treads = scenario.treads
    for t in treads:
        if t.human_s is None:
            continue
        stop = t.index - 2 if treads[t.index - 1].crack else t.index - 1
        trigger = treads[max(stop - 1, 0)].x_start
        x = t.x_center + STAND_OFFSET_X
        out.append(HumanPlacement(
            tread=t.index, body=human_body(t.index), stand_pos=(x, 0.0, t.height),
            park_pos=(x, PARK_Y, t.height), trigger_x=trigger, stand_s=t.human_s,
            stop_tread=stop))
    return tuple(out)


class HumanPhase(enum.StrEnum):
    PARKED = "parked"
    WALKING_IN = "walking_in"
    STANDING = "standing"
    WALKING_OUT = "walking_out"
    GONE = "gone"


@dataclass(frozen=True)
class HumanPose:
    """Mocap pose of a human: position [m] and quaternion (w, x, y, z), and its phase."""

    pos: tuple[float, float, float]
    quat: tuple[float, float, float, float]
    phase: HumanPhase


class HumanScript:
    """The state machine parked -> walking_in -> standing -> walking_out -> gone.

    Only the trigger time is state; :meth:`update` is otherwise a function of time.
    """

    def __init__(self, placement: HumanPlacement) -> None:
        self.placement = placement
        self.t_trigger: float | None = None
        self._walk_s = (PARK_Y - placement.stand_pos[1]) / WALK_SPEED

    def __repr__(self) -> str:
        return f"HumanScript(tread={self.placement.tread}, t_trigger={self.t_trigger})"

    def update(self, pelvis_x: float, t: float) -> HumanPose:
        """Pose at time ``t`` [s] given the robot's pelvis x [m]; the trigger fires once."""
        p = self.placement
        if self.t_trigger is None and pelvis_x >= p.trigger_x:
            self.t_trigger = t
        if self.t_trigger is None:
            return HumanPose(p.park_pos, FACE_IN, HumanPhase.PARKED)
        tau = t - self.t_trigger
        x, _, z = p.stand_pos
        if tau < self._walk_s:
            y = PARK_Y - WALK_SPEED * tau
            return HumanPose((x, y, z), FACE_IN, HumanPhase.WALKING_IN)
        tau -= self._walk_s
        if tau < p.stand_s:
            return HumanPose(p.stand_pos, FACE_ROBOT, HumanPhase.STANDING)
        tau -= p.stand_s
        if tau < self._walk_s:
            y = p.stand_pos[1] + WALK_SPEED * tau
            return HumanPose((x, y, z), FACE_OUT, HumanPhase.WALKING_OUT)
        return HumanPose(p.park_pos, FACE_OUT, HumanPhase.GONE)

    def standing_pose(self) -> HumanPose:
        """The pose on the tread (used for pictures)."""
        return HumanPose(self.placement.stand_pos, FACE_ROBOT, HumanPhase.STANDING)


class HumanDriver:
    """All humans of a scene: call :meth:`update` once per control step of the run loop.

    It writes only ``data.mocap_pos`` and ``data.mocap_quat`` of the human mocap bodies.
    """

    def __init__(self, placements: tuple[HumanPlacement, ...], mocap_ids: tuple[int, ...]) -> None:
        if len(placements) != len(mocap_ids):
            raise ValueError("one mocap id per human placement")
        self.scripts = tuple(HumanScript(p) for p in placements)
        self.mocap_ids = mocap_ids

    def __repr__(self) -> str:
        return f"HumanDriver({len(self.scripts)} humans)"

    def update(self, data: object, pelvis_x: float) -> tuple[HumanPose, ...]:
        """Advance every script to ``data.time`` and write the mocap poses; returns them."""
        poses = []
        for script, mid in zip(self.scripts, self.mocap_ids, strict=True):
            pose = script.update(pelvis_x, float(data.time))  # type: ignore[attr-defined]
            data.mocap_pos[mid] = pose.pos  # type: ignore[attr-defined]
            data.mocap_quat[mid] = pose.quat  # type: ignore[attr-defined]
            poses.append(pose)
        return tuple(poses)
