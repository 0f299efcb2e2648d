"""A read-only probe of the closed loop over a time window: what the controller wanted, got
and traded, tick by tick.

The monitors say which step failed and how; the probe says why. Every ``every``-th tick of
simulated time t in [t0, t1] it records (world frame, SI units):

- the step and the QP's support set;
- the CoM [m] and its velocity [m/s], each against its reference;
- per foot in the support, the CoP of the QP's corner forces [m] and their normal sum [N];
- per foot, its sole's yaw [deg] and how many of its four sole corners MuJoCo has in contact
  (a stance sole on one corner is a free pivot: it spins and slides);
- the torso's roll, pitch and yaw [deg] (R = Rz(yaw) Ry(pitch) Rx(roll));
- both grasp sites [m] and their references (NaN where a hand has none);
- the robot-world contacts other than the sole corners'
  (:meth:`~wbl_mujoco.monitor.contacts.ContactReader.robot_world`), as ``robot geom/world
  geom:normal force [N]``;
- the QP's ``top`` largest task costs w |A dv - b|^2 at the solution, as ``task:cost``.

It reads the driver, its controller and the MuJoCo state only (pass it as ``observer`` of
:func:`~wbl_mujoco.run.closed_loop.run_scenario`).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any

import mujoco
import numpy as np

from wbl_mujoco.exceptions import WblError
from wbl_mujoco.monitor.contacts import ContactReader

_XYZ = ("x", "y", "z")


def _vec_columns(name: str) -> list[str]:
    return [f"{name}_{a}" for a in _XYZ]


COLUMNS: tuple[str, ...] = (
    "t", "step", "support",
    *_vec_columns("com"), *_vec_columns("com_ref"),
    *_vec_columns("vcom"), *_vec_columns("vcom_ref"),
    "cop_left_x", "cop_left_y", "fz_left", "cop_right_x", "cop_right_y", "fz_right",
    "sole_left_yaw", "corners_left", "sole_right_yaw", "corners_right",
    "torso_roll", "torso_pitch", "torso_yaw",
    *_vec_columns("hand_left"), *_vec_columns("hand_left_ref"),
    *_vec_columns("hand_right"), *_vec_columns("hand_right_ref"),
    "contacts", "tasks",
)
"""The probe's row fields, in order (vectors as ``<name>_x``, ``_y``, ``_z``)."""


def torso_angles(rotation: np.ndarray) -> tuple[float, float, float]:
    """(roll, pitch, yaw) [deg] of a frame-to-world rotation (3, 3), R = Rz(yaw) Ry(pitch)
    Rx(roll)."""
    roll = math.atan2(rotation[2, 1], rotation[2, 2])
    pitch = -math.asin(max(-1.0, min(1.0, rotation[2, 0])))
    yaw = math.atan2(rotation[1, 0], rotation[0, 0])
    return math.degrees(roll), math.degrees(pitch), math.degrees(yaw)


def corner_cop(forces: np.ndarray, corners: np.ndarray) -> tuple[float, float, float]:
    """(x, y) of the centre of pressure [m] of corner forces (4, 3) [N] at corner positions
    (4, 3) [m], and the normal sum [N]; NaN for the CoP when the sum is not positive."""
    fz = np.asarray(forces, dtype=float).reshape(-1, 3)[:, 2]
    total = float(fz.sum())
    if not total > 0.0:
        return math.nan, math.nan, total
    cop = fz @ np.asarray(corners, dtype=float)[: fz.size, :2] / total
    return float(cop[0]), float(cop[1]), total


class WindowProbe:
    """Collects :data:`COLUMNS` rows over [t0, t1] [s] of simulated time (module docstring).

    Args:
        t0, t1: the window [s], t0 < t1.
        every: record every this many control ticks (at 1 kHz, 20 is every 20 ms).
        top: how many task costs to keep, largest first.
    """

    def __init__(self, t0: float, t1: float, every: int = 20, top: int = 4) -> None:
        if not (math.isfinite(t0) and math.isfinite(t1) and t0 < t1):
            raise WblError(f"probe window: need finite t0 < t1, got [{t0}, {t1}]")
        if every < 1 or top < 0:
            raise WblError(f"probe: need every >= 1 and top >= 0, got {every}, {top}")
        self.t0, self.t1, self.every, self.top = float(t0), float(t1), int(every), int(top)
        self.rows: list[dict[str, Any]] = []
        self._force = np.zeros(6)
        self._reader: ContactReader | None = None
        self._foot_of: dict[int, int] = {}  # sole corner geom -> foot (0 left, 1 right)

    def __call__(self, driver: Any, data: mujoco.MjData) -> None:
        t = float(data.time)
        if not self.t0 <= t <= self.t1 or round(t / driver.model.opt.timestep) % self.every:
            return
        ctl = driver.controller
        info = driver.last_info
        if info is None or ctl.references is None:
            return
        self.rows.append(self._row(driver, ctl, info, data, t))

    def _row(self, driver: Any, ctl: Any, info: Any, data: mujoco.MjData, t: float
             ) -> dict[str, Any]:
        idx, kin, refs = ctl.index, ctl.kin, ctl.references
        row: dict[str, Any] = {"t": t, "step": driver.current_step,
                               "support": "+".join(ctl.support.names)}
        for name, vec in (("com", kin.com), ("com_ref", refs.com.position),
                          ("vcom", kin.com_velocity()), ("vcom_ref", refs.com.velocity)):
            row.update(zip(_vec_columns(name), map(float, vec), strict=True))
        for i, side in enumerate(("left", "right")):
            f = info.qp.forces.get(f"{side}_foot")
            x, y, fz = (math.nan, math.nan, 0.0) if f is None else corner_cop(
                f, data.geom_xpos[idx.corner_geoms[i]])
            row.update({f"cop_{side}_x": x, f"cop_{side}_y": y, f"fz_{side}": fz})
            row[f"sole_{side}_yaw"] = torso_angles(
                data.site_xmat[idx.sole_sites[i]].reshape(3, 3))[2]
        roll, pitch, yaw = torso_angles(data.xmat[idx.torso_body].reshape(3, 3))
        row.update(torso_roll=roll, torso_pitch=pitch, torso_yaw=yaw)
        for i, side in enumerate(("left", "right")):
            ref = refs.hands[i]
            row.update(zip(_vec_columns(f"hand_{side}"),
                           map(float, data.site_xpos[idx.grasp_sites[i]]), strict=True))
            row.update(zip(_vec_columns(f"hand_{side}_ref"),
                           [math.nan] * 3 if ref is None else map(float, ref.position),
                           strict=True))
        others, corners = self._contacts(driver.model, data, idx)
        row["contacts"] = " ".join(others)
        row["corners_left"], row["corners_right"] = corners
        row["tasks"] = " ".join(f"{n}:{c:.3g}" for n, c in
                                task_costs(ctl.last_tasks, kin, info.qp.dv)[: self.top])
        return row

    def _contacts(self, model: mujoco.MjModel, data: mujoco.MjData, idx: Any
                  ) -> tuple[list[str], tuple[int, int]]:
        """The robot-world contacts other than the sole corners' (as ``robot/world:N``),
        and per foot the number of its sole corners in contact."""
        if self._reader is None:
            self._reader = ContactReader(model, idx)
            self._foot_of = {int(g): k for k, row in enumerate(np.asarray(idx.corner_geoms))
                             for g in row}
        foot_of, out, name = self._foot_of, [], self._reader.name
        touching: tuple[set[int], set[int]] = (set(), set())
        for i, robot, world in self._reader.robot_world(data):
            if robot in foot_of:
                touching[foot_of[robot]].add(robot)
                continue
            mujoco.mj_contactForce(model, data, i, self._force)
            out.append(f"{name(robot)}/{name(world)}:{self._force[0]:.0f}")
        return out, (len(touching[0]), len(touching[1]))


def task_costs(tasks: Sequence[Any], kin: Any, dv: np.ndarray) -> list[tuple[str, float]]:
    """(task name, w |A dv - b|^2) of each enabled task at the accelerations ``dv``, largest
    first (the tasks' targets as the last QP had them)."""
    out = []
    for task in tasks:
        if not task.enabled:
            continue
        a, b, w = task.compute_qp_objective(kin)
        r = a @ dv - b
        out.append((task.name, float(np.sum(w * r * r))))
    out.sort(key=lambda item: -item[1])
    return out
