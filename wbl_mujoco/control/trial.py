"""Closed-loop trials of the controller on flat ground: stand, pushes, CoM sway, one step.

A trial runs the humanoid alone on a floor (:func:`wbl_mujoco.robot.flat_ground_model`) at the
model's 1 kHz timestep from the ``home`` keyframe. The robot moves only by the controller's
torques and MuJoCo's contact forces; a push is an external disturbance written to
``data.xfrc_applied`` of the pelvis (force at the pelvis CoM, world axes). The trial measures
what the tests judge: CoM tracking error, pelvis height, torso tilt, QP failures and any touch of
the world by a robot geom other than a sole corner.
"""

from __future__ import annotations

import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field

import mujoco
import numpy as np

from wbl_mujoco.control.controller import ControlInfo, WholeBodyController
from wbl_mujoco.control.gains import ControllerGains
from wbl_mujoco.control.references import CoMReference, Phase, SupportSet, TaskReferences
from wbl_mujoco.robot.flat_ground import flat_ground_model

PREFIX = "robot/"


@dataclass(frozen=True)
class Push:
    """A constant force [N] (world axes) on the pelvis from ``start`` [s] for ``duration`` [s]."""

    start: float
    duration: float
    force: tuple[float, float, float]


Plan = Callable[[float, np.ndarray], Phase]
"""A reference plan: (time [s], initial CoM (3,) [m]) -> Phase."""


def stand_plan(t: float, com0: np.ndarray) -> Phase:
    """Hold the initial CoM in double support."""
    return Phase(TaskReferences(com=CoMReference(com0)), SupportSet())


def sway_plan(amplitude: float = 0.04, frequency: float = 0.5) -> Plan:
    """Lateral CoM sway y = A sin(2π f t) [m] in double support (position, velocity, accel)."""
    w = 2.0 * np.pi * frequency

    def plan(t: float, com0: np.ndarray) -> Phase:
        s, c = np.sin(w * t), np.cos(w * t)
        ref = CoMReference(
            com0 + np.array([0.0, amplitude * s, 0.0]),
            np.array([0.0, amplitude * w * c, 0.0]),
            np.array([0.0, -amplitude * w * w * s, 0.0]),
        )
        return Phase(TaskReferences(com=ref), SupportSet())

    return plan


def shift_plan(offset: tuple[float, float, float], duration: float = 1.0,
               start: float = 0.5) -> Plan:
    """Move the CoM by ``offset`` [m] with a quintic (minimum-jerk) blend over ``duration`` [s]
    from ``start`` [s], then hold, in double support."""
    d = np.asarray(offset, dtype=np.float64)

    def plan(t: float, com0: np.ndarray) -> Phase:
        x = min(max((t - start) / duration, 0.0), 1.0)
        s = x**3 * (10.0 - 15.0 * x + 6.0 * x * x)
        ds = 30.0 * x * x * (1.0 - x) ** 2 / duration
        dds = 60.0 * x * (1.0 - x) * (1.0 - 2.0 * x) / duration**2
        ref = CoMReference(com0 + s * d, ds * d, dds * d)
        return Phase(TaskReferences(com=ref), SupportSet())

    return plan


@dataclass
class TrialResult:
    """Measurements of one trial (arrays per control tick)."""

    time: np.ndarray
    com: np.ndarray
    com_ref: np.ndarray
    pelvis_height: np.ndarray
    torso_tilt: np.ndarray
    tau: np.ndarray
    qp_failures: int
    ik_failures: int
    foreign_contacts: list[tuple[float, str, str]]
    ik_s: np.ndarray
    build_s: np.ndarray
    solve_s: np.ndarray
    step_s: np.ndarray
    wall_s: float
    standing_height: float
    soles: np.ndarray = field(default_factory=lambda: np.zeros((0, 2, 3)))
    fell: bool = False

    @property
    def sole_drift(self) -> float:
        """Largest horizontal displacement of a sole from its initial position [m]."""
        if self.soles.shape[0] == 0:
            return 0.0
        return float(np.max(np.linalg.norm(self.soles[:, :, :2] - self.soles[0, :, :2], axis=2)))

    @property
    def com_rms(self) -> float:
        """RMS of ‖c − c_ref‖ over the trial [m]."""
        return float(np.sqrt(np.mean(np.sum((self.com - self.com_ref) ** 2, axis=1))))

    @property
    def min_height_ratio(self) -> float:
        """Lowest pelvis height over its initial height."""
        return float(self.pelvis_height.min() / self.standing_height)

    @property
    def max_tilt_deg(self) -> float:
        return float(np.degrees(self.torso_tilt.max()))

    @property
    def real_time_factor(self) -> float:
        return float(self.time[-1] + (self.time[1] - self.time[0])) / self.wall_s

    def summary(self) -> str:
        return (
            f"CoM RMS {100 * self.com_rms:.2f} cm, min pelvis {self.min_height_ratio:.3f} of "
            f"standing, max tilt {self.max_tilt_deg:.1f} deg, QP failures {self.qp_failures}, "
            f"foreign contacts {len(self.foreign_contacts)}, sole drift "
            f"{100 * self.sole_drift:.1f} cm, RTF {self.real_time_factor:.2f}"
        )


def _robot_geoms(model: mujoco.MjModel, ctl: WholeBodyController) -> np.ndarray:
    root = ctl.index.root_body
    in_robot = np.zeros(model.nbody, dtype=bool)
    for b in range(model.nbody):
        a = b
        while a > 0 and a != root:
            a = model.body_parentid[a]
        in_robot[b] = a == root
    return in_robot[model.geom_bodyid]


class Trial:
    """A flat-ground scene, its data and a controller, ready to run."""

    def __init__(self, gains: ControllerGains | None = None) -> None:
        self.model = flat_ground_model(PREFIX)
        self.data = mujoco.MjData(self.model)
        self.controller = WholeBodyController(self.model, PREFIX, gains)
        idx = self.controller.index
        mujoco.mj_resetDataKeyframe(self.model, self.data, idx.home_key)  # the initial state
        mujoco.mj_forward(self.model, self.data)
        self.controller.reset(self.data)
        self.com0 = self.controller.kin.com.copy()
        self.standing_height = float(self.data.xpos[idx.root_body][2])
        """Pelvis height at the ``home`` keyframe [m], the reference of the fall criterion."""
        self._robot_geom = _robot_geoms(self.model, self.controller)
        self._corner = np.zeros(self.model.ngeom, dtype=bool)
        self._corner[np.asarray(idx.corner_geoms).ravel()] = True

    def __repr__(self) -> str:
        return f"Trial(controller={self.controller!r}, time={self.data.time:.3f} s)"

    def foreign_contacts(self) -> list[tuple[str, str]]:
        """Contacts between a robot geom other than a sole corner and a non-robot geom."""
        d, m = self.data, self.model
        if d.ncon == 0:
            return []
        geoms = d.contact.geom[: d.ncon]
        robot = self._robot_geom[geoms]
        mixed = robot[:, 0] != robot[:, 1]
        robot_geom = np.where(robot[:, 0], geoms[:, 0], geoms[:, 1])
        bad = mixed & ~self._corner[robot_geom]
        if not np.any(bad):
            return []
        other = np.where(robot[:, 0], geoms[:, 1], geoms[:, 0])
        return [(m.geom(int(a)).name, m.geom(int(b)).name)
                for a, b in zip(robot_geom[bad], other[bad], strict=True)]

    def run(
        self,
        duration: float,
        plan: Plan = stand_plan,
        pushes: Sequence[Push] = (),
        on_tick: Callable[[float, ControlInfo], None] | None = None,
        stop_on_fall: bool = False,
    ) -> TrialResult:
        """Run ``duration`` [s] of closed loop; returns the measurements.

        With ``stop_on_fall`` the run ends early once the pelvis is below 0.6 of its standing
        height or the torso tilts more than 30 degrees (``TrialResult.fell``); arrays are then
        truncated to the ticks that ran.
        """
        m, d, ctl = self.model, self.data, self.controller
        idx = ctl.index
        dt = float(m.opt.timestep)
        n = int(round(duration / dt))
        rec = {k: np.zeros(n) for k in ("t", "h", "tilt", "ik", "build", "solve", "step")}
        com = np.zeros((n, 3))
        com_ref = np.zeros((n, 3))
        tau = np.zeros((n, idx.actuator_ids.size))
        soles = np.zeros((n, 2, 3))
        fell = False
        foreign: list[tuple[float, str, str]] = []
        standing = self.standing_height
        torso = idx.torso_body
        t_wall = time.perf_counter()
        for k in range(n):
            t = k * dt
            phase = plan(t, self.com0)
            ctl.set_support(phase.support)
            ctl.set_references(phase.references)
            force = np.zeros(3)
            for p in pushes:
                if p.start <= t < p.start + p.duration:
                    force += p.force
            d.xfrc_applied[idx.root_body, 0:3] = force
            info = ctl.step(d)
            ts = time.perf_counter()
            mujoco.mj_step(m, d)
            rec["step"][k] = time.perf_counter() - ts
            rec["t"][k] = t
            rec["h"][k] = d.xpos[idx.root_body][2]
            rec["tilt"][k] = np.arccos(np.clip(d.xmat[torso][8], -1.0, 1.0))
            rec["ik"][k] = info.ik_s
            rec["build"][k] = info.qp.build_s
            rec["solve"][k] = info.qp.solve_s
            com[k] = info.com
            com_ref[k] = info.com_ref
            tau[k] = info.tau
            soles[k] = d.site_xpos[idx.sole_sites]
            foreign += [(t, a, b) for a, b in self.foreign_contacts()]
            if on_tick is not None:
                on_tick(t, info)
            if rec["h"][k] < 0.6 * standing or rec["tilt"][k] > np.radians(30.0):
                fell = True
                if stop_on_fall:
                    n = k + 1
                    break
        wall = time.perf_counter() - t_wall
        rec = {key: val[:n] for key, val in rec.items()}
        com, com_ref, tau, soles = com[:n], com_ref[:n], tau[:n], soles[:n]
        return TrialResult(
            time=rec["t"], com=com, com_ref=com_ref, pelvis_height=rec["h"],
            torso_tilt=rec["tilt"], tau=tau, qp_failures=ctl.qp_failures,
            ik_failures=ctl.ik.failures, foreign_contacts=foreign, ik_s=rec["ik"],
            build_s=rec["build"], solve_s=rec["solve"], step_s=rec["step"], wall_s=wall,
            standing_height=standing, soles=soles, fell=fell,
        )
