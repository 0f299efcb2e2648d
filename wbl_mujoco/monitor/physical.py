"""Physical monitors (DESIGN.md section 6): no fall, no touch of a gap's floor or of the human,
no link other than feet and hands touching the world, and the last tread reached.

Each reports a requirement at most once per step, so a long violation is one event per step.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import mujoco
import numpy as np

from wbl_mujoco.monitor.base import Kind, Monitor, Violation
from wbl_mujoco.monitor.contacts import OTHER, ContactState
from wbl_mujoco.robot.robot_index import RobotIndex
from wbl_mujoco.world.scenario import Tread

FALL_HEIGHT_RATIO = 0.6  # pelvis above this fraction of its standing height (issue #5)
MAX_TILT = math.radians(30.0)  # torso tilt from vertical [rad]


def ground_height(treads: Sequence[Tread], x: float) -> float:
    """Height [m] of the tread under world x (a cracked tread counts at the height of the tread
    before it, as the scenario stores it; beyond the ends, the end treads)."""
    for t in treads:
        if x < t.x_end:
            return t.height
    return treads[-1].height


class _OncePerStep(Monitor):
    def __init__(self) -> None:
        self._seen: set[tuple[int, str]] = set()

    def _once(self, step: int, clause: str) -> bool:
        key = (step, clause)
        if key in self._seen:
            return False
        self._seen.add(key)
        return True


class FallMonitor(_OncePerStep):
    """Pelvis height above the ground under it, and torso tilt from vertical.

    Args:
        index: the robot in the scene.
        treads: the scenario's treads (the ground).
        standing_height: pelvis height above the soles when standing at ``home`` [m].
    """

    name = "fall"

    def __init__(self, index: RobotIndex, treads: Sequence[Tread],
                 standing_height: float) -> None:
        super().__init__()
        self.index = index
        self.treads = tuple(treads)
        self.min_height = FALL_HEIGHT_RATIO * standing_height

    def observe(self, step: int, t: float, data: mujoco.MjData,
                contacts: ContactState | None = None, hanging: bool = False) -> list[Violation]:
        pelvis = data.xpos[self.index.root_body]
        height = float(pelvis[2] - ground_height(self.treads, float(pelvis[0])))
        torso_z = data.xmat[self.index.torso_body].reshape(3, 3)[:, 2]
        tilt = float(np.arccos(np.clip(torso_z[2], -1.0, 1.0)))
        out = []
        # hanging from the handle over a gap, the pelvis is above the gap, not a tread
        if not hanging and height < self.min_height and self._once(step, "pelvis_height"):
            out.append(Violation(self.name, "pelvis_height", Kind.PHYSICAL, step, t,
                                 {"height": height, "min": self.min_height},
                                 f"pelvis {height:.3f} m above the ground "
                                 f"(< {self.min_height:.3f})"))
        if tilt > MAX_TILT and self._once(step, "tilt"):
            out.append(Violation(self.name, "tilt", Kind.PHYSICAL, step, t,
                                 {"tilt_deg": math.degrees(tilt)},
                                 f"torso tilted {math.degrees(tilt):.1f} deg (> 30)"))
        return out


class ContactMonitor(_OncePerStep):
    """Forbidden touches: a gap's floor, the human, and any link but feet and hands."""

    name = "contact"

    def observe(self, step: int, t: float, contacts: ContactState) -> list[Violation]:
        out = []
        for kind, clause in (("gap", "gap"), ("human", "human")):
            if contacts.touches(kind) and self._once(step, clause):
                limbs = sorted(a for a, b in contacts.pairs if b == kind)
                out.append(Violation(self.name, clause, Kind.PHYSICAL, step, t,
                                     {"limbs": limbs}, f"{', '.join(limbs)} touched the {kind}"))
        if OTHER in contacts.limbs and self._once(step, "link"):
            kinds = sorted(b for a, b in contacts.pairs if a == OTHER)
            links = sorted(contacts.links)
            where = (f" ({', '.join(f'{a} on {b}' for a, b in links)})" if links else "")
            out.append(Violation(self.name, "link", Kind.PHYSICAL, step, t,
                                 {"world": kinds, "links": [list(p) for p in links]},
                                 f"a link other than feet and hands touched "
                                 f"{', '.join(kinds)}{where}"))
        return out


class GoalMonitor(Monitor):
    """At the end of the run: the robot stands on the last tread."""

    name = "goal"

    def __init__(self, treads: Sequence[Tread]) -> None:
        self.treads = tuple(treads)

    def observe(self, step: int, t: float, sole_x: Sequence[float]) -> list[Violation]:
        last = self.treads[-1]
        on = [last.x_start <= x <= last.x_end for x in sole_x]
        if all(on):
            return []
        return [Violation(self.name, "goal", Kind.PHYSICAL, step, t,
                          {"sole_x": [float(x) for x in sole_x],
                           "last_tread": [last.x_start, last.x_end]},
                          f"the feet are not on the last tread {last.index}")]
