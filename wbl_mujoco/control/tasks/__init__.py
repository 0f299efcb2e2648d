"""Motion tasks of the whole-body QP (one per file): CoM, SE(3) frame, posture, angular momentum."""

from wbl_mujoco.control.tasks.com_task import ComTask
from wbl_mujoco.control.tasks.frame_task import FrameTask
from wbl_mujoco.control.tasks.momentum_task import AngularMomentumTask
from wbl_mujoco.control.tasks.posture_task import PostureTask
from wbl_mujoco.control.tasks.task import Objective, TargetNotSet, Task

__all__ = [
    "AngularMomentumTask",
    "ComTask",
    "FrameTask",
    "Objective",
    "PostureTask",
    "TargetNotSet",
    "Task",
]
