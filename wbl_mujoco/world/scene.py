"""Scene composition: the MuJoCo world of a scenario around the project's robot.

:func:`build_spec` composes, with :class:`mujoco.MjSpec`, an arena (floor, lights, sky), the
staircase (:mod:`~wbl_mujoco.world.staircase`), the handrails, the ceiling handles with their
grasp equalities, one kinematic CMU human per human tread (mocap body ``human_<j>``), and
``models/humanoid.xml`` attached unchanged under the prefix :data:`ROBOT_PREFIX` at the origin
(its ``home`` keyframe becomes ``robot/home``; the robot at home stands on tread 0's centre).
Physics options follow DESIGN.md section 4: 1 ms, implicitfast, elliptic cones, impratio 10.

:func:`build_scene` compiles it and fills the keyframe's mocap poses with the humans' waiting
spots, returning a :class:`Scene`.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import mujoco
import numpy as np

from wbl_mujoco.world.handle import HandlePlacement, add_handles, handle_placements
from wbl_mujoco.world.handrail import add_handrails
from wbl_mujoco.world.human import FACE_IN, HumanDriver, HumanPlacement, human_placements
from wbl_mujoco.world.human_model import human_frame_pose, human_spec
from wbl_mujoco.world.scenario import Scenario
from wbl_mujoco.world.staircase import add_staircase, base_height

ROBOT_PREFIX = "robot/"
HOME_KEY = ROBOT_PREFIX + "home"
TIMESTEP = 0.001  # [s]
IMPRATIO = 10.0


@dataclass(frozen=True)
class Scene:
    """A compiled scenario world.

    Attributes:
        scenario: the scenario it was built from.
        spec: the composed spec (recompile with ``spec.compile()``).
        model: the compiled model.
        humans: the human placements, in tread order (mocap bodies ``human_<j>``).
        handles: the ceiling handles, in tread order.
    """

    scenario: Scenario
    spec: mujoco.MjSpec
    model: mujoco.MjModel
    humans: tuple[HumanPlacement, ...]
    handles: tuple[HandlePlacement, ...]

    def reset(self, data: mujoco.MjData) -> None:
        """Put ``data`` at the home keyframe (robot at home, humans waiting aside)."""
        mujoco.mj_resetDataKeyframe(self.model, data, self.model.key(HOME_KEY).id)
        mujoco.mj_forward(self.model, data)

    def mocap_id(self, human: HumanPlacement) -> int:
        return int(self.model.body(human.body).mocapid[0])

    def human_driver(self) -> HumanDriver:
        """A fresh :class:`HumanDriver` for a run of this scene (all humans waiting)."""
        return HumanDriver(self.humans, tuple(self.mocap_id(h) for h in self.humans))


def robot_xml() -> Path:
    from wbl_mujoco.robot.model import humanoid_xml

    return humanoid_xml()


def _arena(spec: mujoco.MjSpec, scenario: Scenario) -> None:
    spec.option.timestep = TIMESTEP
    spec.option.integrator = mujoco.mjtIntegrator.mjINT_IMPLICITFAST
    spec.option.cone = mujoco.mjtCone.mjCONE_ELLIPTIC
    spec.option.impratio = IMPRATIO
    spec.visual.headlight.ambient = [0.35, 0.35, 0.35]
    spec.visual.headlight.diffuse = [0.45, 0.45, 0.45]
    spec.visual.map.znear = 0.01
    spec.visual.quality.shadowsize = 4096
    spec.stat.extent = 4.0
    spec.add_texture(name="sky", type=mujoco.mjtTexture.mjTEXTURE_SKYBOX,
                     builtin=mujoco.mjtBuiltin.mjBUILTIN_GRADIENT, rgb1=[0.55, 0.70, 0.90],
                     rgb2=[0.95, 0.97, 1.0], width=256, height=256)
    spec.add_texture(name="grid", type=mujoco.mjtTexture.mjTEXTURE_2D,
                     builtin=mujoco.mjtBuiltin.mjBUILTIN_CHECKER, rgb1=[0.25, 0.27, 0.30],
                     rgb2=[0.32, 0.34, 0.37], width=512, height=512)
    mat = spec.add_material(name="grid", texrepeat=[1, 1], texuniform=True, reflectance=0.0)
    mat.textures[mujoco.mjtTextureRole.mjTEXROLE_RGB] = "grid"
    treads = scenario.treads
    x_mid = (treads[0].x_start + treads[-1].x_end) / 2.0
    half = (treads[-1].x_end - treads[0].x_start) / 2.0 + 4.0
    spec.worldbody.add_geom(name="floor", type=mujoco.mjtGeom.mjGEOM_PLANE,
                            pos=[x_mid, 0, base_height(scenario)], size=[half, half, 0.1],
                            material="grid")
    top = max(t.height for t in treads)
    for k, x in enumerate(np.linspace(treads[0].x_start, treads[-1].x_end, 3)):
        spec.worldbody.add_light(name=f"light_{k}", pos=[float(x), -2.0, top + 5.0],
                                 dir=[0.0, 0.35, -1.0], diffuse=[0.35, 0.35, 0.35],
                                 castshadow=k == 1)


def _add_human(spec: mujoco.MjSpec, h: HumanPlacement) -> None:
    body = spec.worldbody.add_body(name=h.body, mocap=True, pos=list(h.park_pos),
                                   quat=list(FACE_IN))
    pos, quat = human_frame_pose()
    frame = body.add_frame(pos=pos, quat=quat)
    frame.attach_body(human_spec().body("root"), f"{h.body}/", "")


def build_spec(scenario: Scenario, robot: str | Path | None = None) -> mujoco.MjSpec:
    """Compose the scenario's world (uncompiled). ``robot``: MJCF path (default the project's)."""
    spec = mujoco.MjSpec()
    spec.modelname = f"wbl_{scenario.name}"
    _arena(spec, scenario)
    robot_spec = mujoco.MjSpec.from_file(str(robot if robot is not None else robot_xml()))
    robot_spec.option.timestep = TIMESTEP  # same values as the scene: no attach conflicts
    robot_spec.option.integrator = spec.option.integrator
    robot_spec.option.cone = spec.option.cone
    robot_spec.option.impratio = IMPRATIO
    spec.attach(robot_spec, prefix=ROBOT_PREFIX, frame=spec.worldbody.add_frame())
    add_staircase(spec, scenario)
    add_handrails(spec, scenario)
    add_handles(spec, scenario, ROBOT_PREFIX)
    for h in human_placements(scenario):
        _add_human(spec, h)
    return spec


def build_scene(scenario: Scenario, robot: str | Path | None = None) -> Scene:
    """Compose and compile the scenario's world."""
    spec = build_spec(scenario, robot)
    humans = human_placements(scenario)
    key = spec.key(HOME_KEY)
    if humans:  # mocap bodies are numbered in the order they were added: tread order
        key.mpos = [c for h in humans for c in h.park_pos]
        key.mquat = [c for _ in humans for c in FACE_IN]
    model = spec.compile()
    for h in humans:
        mid = int(model.body(h.body).mocapid[0])
        if not np.allclose(model.key_mpos[model.key(HOME_KEY).id, 3 * mid: 3 * mid + 3],
                           h.park_pos):
            raise RuntimeError(f"home keyframe misplaces {h.body}")  # a bug, never input
    return Scene(scenario, spec, model, humans, handle_placements(scenario))
