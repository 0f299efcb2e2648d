"""The humanoid alone on a flat floor: a minimal scene for robot and controller tests.

Scenario scenes are composed by :mod:`wbl_mujoco.world`; this helper exists so that robot and
controller tests need no scenario. It attaches ``humanoid.xml`` to an empty spec with
``MjSpec.attach`` under ``prefix`` exactly as scene composition does, after copying the
robot's ``<option>`` (1 ms, implicitfast, elliptic cones, impratio 10) into the parent so the
attach has no option conflict (MuJoCo would otherwise keep the parent's defaults, warn, and
write ``MUJOCO_LOG.TXT`` into the working directory). With ``prefix=""`` the floor is added to
the robot's own spec instead (MuJoCo warns on attaching with an empty prefix).
"""

from __future__ import annotations

from pathlib import Path

import mujoco

from wbl_mujoco.robot.model import humanoid_xml

FLOOR_NAME = "floor"


def copy_options(child: mujoco.MjSpec, parent: mujoco.MjSpec) -> None:
    """Copy the physics options that ``humanoid.xml`` sets from ``child`` into ``parent``."""
    parent.option.timestep = child.option.timestep
    parent.option.integrator = child.option.integrator
    parent.option.cone = child.option.cone
    parent.option.impratio = child.option.impratio


def flat_ground_spec(prefix: str = "robot/", xml: str | Path | None = None) -> mujoco.MjSpec:
    """A spec with a floor plane at z = 0, a light, and the humanoid attached under ``prefix``.

    Args:
        prefix: name prefix of every robot element (``""`` keeps the file's names).
        xml: robot MJCF; defaults to :func:`wbl_mujoco.robot.model.humanoid_xml`.
    """
    robot = mujoco.MjSpec.from_file(str(humanoid_xml() if xml is None else xml))
    if prefix:
        scene = mujoco.MjSpec()
        scene.modelname = "flat_ground"
        copy_options(robot, scene)
    else:
        # MuJoCo warns on an empty attach prefix; add the floor to the robot's own spec.
        scene = robot
    scene.worldbody.add_geom(
        name=FLOOR_NAME,
        type=mujoco.mjtGeom.mjGEOM_PLANE,
        size=[20.0, 20.0, 0.1],
        rgba=[0.55, 0.6, 0.65, 1.0],
    )
    scene.worldbody.add_light(
        pos=[0.0, 0.0, 4.0], dir=[0.0, 0.0, -1.0], type=mujoco.mjtLightType.mjLIGHT_DIRECTIONAL
    )
    if prefix:
        scene.attach(robot, prefix=prefix, frame=scene.worldbody.add_frame())
    return scene


def flat_ground_model(prefix: str = "robot/", xml: str | Path | None = None) -> mujoco.MjModel:
    """Compiled :func:`flat_ground_spec`."""
    return flat_ground_spec(prefix, xml).compile()
