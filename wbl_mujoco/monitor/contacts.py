"""Which robot limbs touch which parts of the world, read from MuJoCo's contact list.

The one place that classifies contacts: robot geoms map to a limb (``left_foot``,
``right_foot``, ``left_hand``, ``right_hand``) or to ``other`` (any other link), world geoms to a
kind by the scene's naming (``tread``, ``gap`` for ``gap_floor_*``, ``human`` for bodies under
``human_*``, ``rail``, ``handle``, ``floor`` for anything else). Contacts inside the robot or
inside the world are ignored.
"""

from __future__ import annotations

from collections.abc import Iterator
from dataclasses import dataclass

import mujoco
import numpy as np

from wbl_mujoco.robot.model import FOOT_BODIES, HAND_BODIES
from wbl_mujoco.robot.robot_index import RobotIndex

LIMBS = (*FOOT_BODIES, *HAND_BODIES)
OTHER = "other"
WORLD_KINDS = ("tread", "gap", "human", "rail", "handle", "floor")


@dataclass(frozen=True)
class ContactState:
    """The robot-world contacts at one instant: pairs (robot limb or ``other``, world kind),
    and for the ``other`` links the pairs (robot geom, world geom) by name (what a violation
    names)."""

    pairs: frozenset[tuple[str, str]]
    links: frozenset[tuple[str, str]] = frozenset()

    @property
    def limbs(self) -> frozenset[str]:
        """Robot limbs (and ``other``) touching anything in the world."""
        return frozenset(a for a, _ in self.pairs)

    def touches(self, world_kind: str) -> bool:
        return any(b == world_kind for _, b in self.pairs)

    @property
    def feet(self) -> int:
        return sum(f in self.limbs for f in FOOT_BODIES)

    @property
    def hands(self) -> int:
        return sum(h in self.limbs for h in HAND_BODIES)


def _world_kind(model: mujoco.MjModel, geom: int) -> str:
    name = model.geom(geom).name
    body = model.geom_bodyid[geom]
    root = model.body(model.body_rootid[body]).name
    if name.startswith("gap_floor_"):
        return "gap"
    if root.startswith("human_"):
        return "human"
    for kind in ("tread", "rail", "handle"):
        if name.startswith(kind + "_"):
            return kind
    return "floor"


class ContactReader:
    """Precomputed geom classification for a compiled scene.

    Args:
        model: the scene.
        index: the robot's index in it.
    """

    def __init__(self, model: mujoco.MjModel, index: RobotIndex) -> None:
        self.model = model
        robot_root = index.root_body
        n = model.ngeom
        self._robot = np.zeros(n, dtype=bool)
        self._label = [""] * n
        self._name = [model.geom(g).name or f"geom {g}" for g in range(n)]
        self._wrench = np.zeros(6)  # mj_contactForce's output, in the contact frame
        limb_of_body: dict[int, str] = {}
        for name, bid in zip(FOOT_BODIES, index.foot_bodies, strict=True):
            limb_of_body[int(bid)] = name
        for name, bid in zip(HAND_BODIES, index.hand_bodies, strict=True):
            limb_of_body[int(bid)] = name
        for g in range(n):
            b = int(model.geom_bodyid[g])
            if int(model.body_rootid[b]) == robot_root:
                self._robot[g] = True
                # a limb is its body or any body below it (toes, fingers)
                limb = OTHER
                while b != robot_root and b != 0:
                    if b in limb_of_body:
                        limb = limb_of_body[b]
                        break
                    b = int(model.body_parentid[b])
                self._label[g] = limb
            else:
                self._label[g] = _world_kind(model, g)

    def robot_world(self, data: mujoco.MjData) -> Iterator[tuple[int, int, int]]:
        """(contact index, robot geom, world geom) of every robot-world contact now."""
        for i in range(data.ncon):
            g1, g2 = int(data.contact.geom1[i]), int(data.contact.geom2[i])
            r1, r2 = self._robot[g1], self._robot[g2]
            if r1 != r2:
                yield (i, g1, g2) if r1 else (i, g2, g1)

    def name(self, geom: int) -> str:
        """The geom's name (``geom N`` when it has none)."""
        return self._name[geom]

    def surface_normal(self, data: mujoco.MjData, limb: str, kind: str,
                       out: np.ndarray | None = None) -> np.ndarray | None:
        """Unit normal (3,) of the world surface under ``limb`` (world frame, pointing from
        the world's ``kind`` geoms into the limb): the mean of the normals of the limb's
        contacts with them, weighted by their normal forces [N]; None without such a contact
        (or with no normal force in any). Written into ``out`` when given."""
        acc = np.zeros(3) if out is None else out
        acc[:] = 0.0
        found = False
        for i, g_robot, g_world in self.robot_world(data):
            if self._label[g_robot] != limb or self._label[g_world] != kind:
                continue
            mujoco.mj_contactForce(self.model, data, i, self._wrench)
            frame = data.contact.frame[i, :3]  # from geom1 to geom2
            sign = 1.0 if int(data.contact.geom2[i]) == g_robot else -1.0
            acc += (sign * self._wrench[0]) * frame
            found = found or self._wrench[0] > 0.0
        norm = float(np.linalg.norm(acc))
        if not found or not norm > 0.0:
            return None
        acc /= norm
        return acc

    def read(self, data: mujoco.MjData) -> ContactState:
        pairs = set()
        links = set()
        for _, limb, world in self.robot_world(data):
            pairs.add((self._label[limb], self._label[world]))
            if self._label[limb] == OTHER:
                links.add((self._name[limb], self._name[world]))
        return ContactState(frozenset(pairs), frozenset(links))
