"""The human prop: dm_control's CMU humanoid as a rigid, standing body tree.

The model is read from the installed dm-control package (``humanoid_CMU_V2020.xml`` of
``dm_control/locomotion/walkers/assets``; not copied into this project). Its joints, actuators,
sensors, tendons, cameras and lights are removed, so it is one rigid tree, and its bodies are
re-posed from the CMU T-pose to a standing pose (legs straight down, arms hanging). The model is
y-up; :data:`Y_UP_TO_Z_UP` turns it z-up and :func:`human_spec` returns it with its soles on
z = 0 and facing +x in the frame it is attached to.

Collision: the human's geoms have contype 0 and conaffinity :data:`HUMAN_CONAFFINITY` (the
robot's leg and upper-body bits of models/humanoid.xml), so they touch the robot and nothing
else (no useless contacts with the treads the kinematic human stands on).
"""

from __future__ import annotations

from functools import lru_cache
from pathlib import Path

import mujoco
import numpy as np

HUMAN_CONAFFINITY = 2 | 4 | 8  # robot left leg, right leg, upper body (models/humanoid.xml)
HUMAN_RGBA = (0.80, 0.55, 0.35, 1.0)

# quaternion (w, x, y, z) of +90 deg about x: the CMU y-up frame -> z-up
Y_UP_TO_Z_UP = (np.sqrt(0.5), np.sqrt(0.5), 0.0, 0.0)

_LEGS = {"lfemur": 1.0, "rfemur": -1.0}  # side sign: +x is the human's left in the CMU frame
_ARMS = {"lhumerus": 1.0, "rhumerus": -1.0}
_KEEP_WORLD = ("lfoot", "rfoot")  # feet keep their T-pose orientation (flat)


def cmu_xml_path() -> Path:
    """Path of the CMU humanoid inside the installed dm_control package."""
    import dm_control

    return Path(dm_control.__file__).parent / "locomotion/walkers/assets/humanoid_CMU_V2020.xml"


def _rot_between(u: np.ndarray, w: np.ndarray) -> np.ndarray:
    """Quaternion rotating unit direction u onto w."""
    u, w = u / np.linalg.norm(u), w / np.linalg.norm(w)
    axis = np.cross(u, w)
    s = np.linalg.norm(axis)
    angle = float(np.arctan2(s, float(np.dot(u, w))))
    q = np.zeros(4)
    mujoco.mju_axisAngle2Quat(q, axis / s if s > 1e-12 else np.array([1.0, 0, 0]), angle)
    return q


def _qmul(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    out = np.zeros(4)
    mujoco.mju_mulQuat(out, a, b)
    return out


def _qconj(a: np.ndarray) -> np.ndarray:
    out = np.zeros(4)
    mujoco.mju_negQuat(out, a)
    return out


def _stripped() -> mujoco.MjSpec:
    spec = mujoco.MjSpec.from_file(str(cmu_xml_path()))
    spec.njmax = -1  # the scene sizes its own buffers
    spec.nconmax = -1
    for group in (spec.actuators, spec.sensors, spec.tendons, spec.excludes, spec.cameras,
                  spec.lights, spec.equalities, spec.keys, spec.joints):
        for element in list(group):
            spec.delete(element)
    for geom in spec.geoms:
        geom.contype = 0
        geom.conaffinity = HUMAN_CONAFFINITY
        geom.group = 0
        geom.material = ""
        geom.rgba = list(HUMAN_RGBA)
    for site in list(spec.sites):
        spec.delete(site)
    for name in ("humanoid", "contact"):  # colour set per geom; no material asset needed
        cls = spec.find_default(name)
        if cls is not None:
            cls.geom.material = ""
    for material in list(spec.materials):
        spec.delete(material)
    return spec


@lru_cache(maxsize=1)
def _standing_pose() -> tuple[dict[str, tuple[float, ...]], float]:
    """Local body quats of the standing pose and the sole height below the root [m] (y-up)."""
    spec = _stripped()
    model = spec.compile()
    data = mujoco.MjData(model)
    mujoco.mj_kinematics(model, data)
    world = {model.body(b).name: data.xquat[b].copy() for b in range(model.nbody)}
    parent = {model.body(b).name: model.body(model.body_parentid[b]).name
              for b in range(1, model.nbody)}
    fix: dict[str, np.ndarray] = {}
    for name, side in _LEGS.items():
        u = data.body(name.replace("femur", "foot")).xpos - data.body(name).xpos
        fix[name] = _rot_between(u, np.array([0.06 * side, -1.0, 0.0]))
    for name, side in _ARMS.items():
        u = data.body(name.replace("humerus", "wrist")).xpos - data.body(name).xpos
        fix[name] = _rot_between(u, np.array([0.25 * side, -1.0, 0.05]))
    new_world = dict(world)

    def chain_fix(body: str) -> np.ndarray | None:
        b = body
        while b in parent:
            if b in fix:
                return fix[b]
            b = parent[b]
        return None

    for name in world:
        f = chain_fix(name)
        if f is not None and name not in _KEEP_WORLD and parent.get(name, "") not in _KEEP_WORLD:
            new_world[name] = _qmul(f, world[name])
    local = {}
    for name in parent:
        if new_world[name] is not world[name] or new_world[parent[name]] is not world[parent[name]]:
            local[name] = tuple(_qmul(_qconj(new_world[parent[name]]), new_world[name]))
    posed = _stripped()
    for name, q in local.items():
        posed.body(name).quat = list(q)
    m = posed.compile()
    d = mujoco.MjData(m)
    mujoco.mj_kinematics(m, d)
    lowest = min(float(d.geom_xpos[g][1] - m.geom_rbound[g]) for g in range(m.ngeom)
                 if "foot" in m.geom(g).name or "toe" in m.geom(g).name)
    return local, -lowest


def human_spec() -> mujoco.MjSpec:
    """A fresh spec of the standing CMU human; attach its ``root`` body under a frame with
    :func:`human_frame_pose`'s placement."""
    local, _ = _standing_pose()
    spec = _stripped()
    for name, q in local.items():
        spec.body(name).quat = list(q)
    return spec


def human_frame_pose() -> tuple[list[float], list[float]]:
    """(pos, quat) of the CMU root relative to a z-up mount frame at the soles, facing +x.

    The CMU model faces +z in its own frame; +90 deg about x makes it face -y, and a further
    +90 deg about z makes it face +x.
    """
    _, root_height = _standing_pose()
    yaw = np.array([np.sqrt(0.5), 0.0, 0.0, np.sqrt(0.5)])
    quat = _qmul(yaw, np.array(Y_UP_TO_Z_UP))
    return [0.0, 0.0, root_height], list(quat)
