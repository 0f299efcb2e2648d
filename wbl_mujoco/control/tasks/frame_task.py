r"""SE(3) frame task: a frame's position and orientation, world axes.

With the frame pose (p, R), target (p*, R*), the 6-D error (linear; angular, world axes)

.. math:: e = \begin{bmatrix} p^* - p \\ R \log_3(R^\top R^*) \end{bmatrix}

[m], [rad], the frame's LOCAL_WORLD_ALIGNED Jacobian J (6, nv) (origin linear velocity and
angular velocity in world axes) and its classical drift acceleration :math:`\dot J\nu`. A row mask
keeps a subset of the six rows: ``mask=(0,0,0,1,1,1)`` is an orientation task (the torso).
For small errors :math:`\dot e \approx \dot x^* - J\nu`, which is what the PD uses.
"""

from __future__ import annotations

import numpy as np
import numpy.typing as npt
import pinocchio as pin

from wbl_mujoco.control.kinematics import RobotKinematics
from wbl_mujoco.control.tasks.task import TargetNotSet, Task
from wbl_mujoco.exceptions import WblError


class FrameTask(Task):
    """Pose task on a Pinocchio frame (rows selected by ``mask``).

    Args:
        frame: Pinocchio frame id.
        name: label.
        mask: 6 booleans (x, y, z, rx, ry, rz) selecting rows.
    """

    def __init__(
        self,
        frame: int,
        name: str,
        weight: npt.ArrayLike = 1.0,
        kp: npt.ArrayLike = 100.0,
        kd: npt.ArrayLike = 20.0,
        mask: npt.ArrayLike = (1, 1, 1, 1, 1, 1),
    ) -> None:
        rows = np.flatnonzero(np.asarray(mask, dtype=bool))
        if np.asarray(mask).shape != (6,) or rows.size == 0:
            raise WblError(f"frame task {name!r}: mask must be 6 flags with at least one set")
        super().__init__(name, int(rows.size), weight, kp, kd)
        self.frame = frame
        self.rows = rows
        self._pose: pin.SE3 | None = None
        self._vel = np.zeros(6)
        self._acc = np.zeros(6)

    def set_target(
        self,
        position: npt.ArrayLike,
        rotation: npt.ArrayLike | None = None,
        velocity: npt.ArrayLike | None = None,
        acceleration: npt.ArrayLike | None = None,
    ) -> None:
        """Target pose (position [m], rotation (3, 3) frame to world), twist and acceleration
        (6,) (linear, angular; world axes) [m/s], [rad/s], [m/s²], [rad/s²] (copies); None
        means identity rotation, zero twist, zero acceleration."""
        p = np.array(position, dtype=np.float64)
        r = np.eye(3) if rotation is None else np.array(rotation, dtype=np.float64)
        vel = np.zeros(6) if velocity is None else np.array(velocity, dtype=np.float64)
        acc = np.zeros(6) if acceleration is None else np.array(acceleration, dtype=np.float64)
        if p.shape != (3,) or r.shape != (3, 3) or vel.shape != (6,) or acc.shape != (6,):
            raise WblError(
                f"frame task {self.name!r}: target needs position (3,), rotation (3, 3), "
                "velocity (6,), acceleration (6,)"
            )
        self._pose = pin.SE3(r, p)
        self._vel = vel
        self._acc = acc

    def set_target_from_kinematics(self, kin: RobotKinematics) -> None:
        """Target = the frame's current pose, zero velocity."""
        pose = kin.frame_pose(self.frame)
        self.set_target(pose.translation.copy(), pose.rotation.copy())

    @property
    def target(self) -> pin.SE3:
        if self._pose is None:
            raise TargetNotSet(self.name)
        return self._pose

    def full_error(self, kin: RobotKinematics) -> np.ndarray:
        """The 6-D error (all rows) [m], [rad]."""
        target = self.target
        pose = kin.frame_pose(self.frame)
        err = np.empty(6)
        err[0:3] = target.translation - pose.translation
        err[3:6] = pose.rotation @ pin.log3(pose.rotation.T @ target.rotation)
        return err

    def compute_error(self, kin: RobotKinematics) -> np.ndarray:
        return self.full_error(kin)[self.rows]

    def compute_jacobian(self, kin: RobotKinematics) -> np.ndarray:
        return kin.frame_jacobian(self.frame)[self.rows]

    def compute_drift(self, kin: RobotKinematics) -> np.ndarray:
        return kin.frame_drift(self.frame)[self.rows]

    def compute_velocity_error(self, kin: RobotKinematics) -> np.ndarray:
        return (self._vel - kin.frame_velocity(self.frame))[self.rows]

    def reference_acceleration(self) -> np.ndarray:
        return self._acc[self.rows]
