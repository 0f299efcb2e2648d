r"""The whole-body controller: MuJoCo state -> (IK reference, QP) -> joint torques in data.ctrl.

Per control tick (the physics rate, 1 kHz):

1. sense the robot's Pinocchio state (q, ν) from ``MjData`` through
   :class:`~wbl_mujoco.robot.state.StateMap` (the one conversion);
2. every ``gains.ik_period`` ticks, step the mink reference layer
   (:class:`~wbl_mujoco.control.ik.ReferenceIK`) toward the current :class:`TaskReferences`;
3. evaluate the dynamics once (:class:`~wbl_mujoco.control.kinematics.RobotKinematics`), set
   the task targets, solve the :class:`~wbl_mujoco.control.wbqp.WholeBodyQP` of the current
   :class:`SupportSet` (one per contact set, built on first use and kept);
4. write the torques with :meth:`RobotIndex.write_ctrl` (clipped to ctrlrange).

A caller sets the contact set per phase with :meth:`WholeBodyController.set_support` and the
references per tick with :meth:`WholeBodyController.set_references`, then calls
:meth:`WholeBodyController.step` before each ``mj_step``.
"""

from __future__ import annotations

import dataclasses
import time
from collections.abc import Sequence
from dataclasses import dataclass

import mujoco
import numpy as np
import pinocchio as pin

from wbl_mujoco.control.contact import Contact, PointContact, SurfaceContact, ToeContact
from wbl_mujoco.control.gains import ControllerGains
from wbl_mujoco.control.hand_push import HandBox
from wbl_mujoco.control.heel_off import HeelOffRule
from wbl_mujoco.control.ik import BoxObstacle, ReferenceIK
from wbl_mujoco.control.kinematics import RobotKinematics
from wbl_mujoco.control.references import (
    DOUBLE_SUPPORT,
    CoMReference,
    FrameReference,
    JointReference,
    SupportSet,
    TaskReferences,
)
from wbl_mujoco.control.sole_corners import sole_corners, toe_corners
from wbl_mujoco.control.swing_pitch import PITCH_ROW, SwingPitchRule
from wbl_mujoco.control.tasks import AngularMomentumTask, ComTask, FrameTask, PostureTask, Task
from wbl_mujoco.control.wbqp import QPResult, WholeBodyQP
from wbl_mujoco.exceptions import WblError
from wbl_mujoco.robot.model import ROOT_BODY, SIDES
from wbl_mujoco.robot.pinocchio_model import PinocchioRobot, build_pinocchio_model
from wbl_mujoco.robot.robot_index import RobotIndex
from wbl_mujoco.robot.state import StateMap


@dataclass(frozen=True, eq=False)
class ControlInfo:
    """What one control tick did.

    Attributes:
        qp: the QP result (torques before clipping, status, timings).
        tau: (22,) torques written to data.ctrl (clipped) [N m].
        com: (3,) measured CoM [m]; com_ref: (3,) its reference [m].
        ik_s: IK time this tick [s] (0 when the IK did not run).
        total_s: controller time this tick [s].
    """

    qp: QPResult
    tau: np.ndarray
    com: np.ndarray
    com_ref: np.ndarray
    ik_s: float
    total_s: float


_TASK_GAIN_FIELDS = tuple(f"{task}_{x}" for task in ("com", "torso", "pelvis", "foot", "hand",
                                                    "posture") for x in ("weight", "kp", "kd")
                          ) + ("momentum_weight", "momentum_kd", "com_feedback_limit")
"""The :class:`ControllerGains` fields :meth:`WholeBodyController.apply_gains` changes."""


def _feedback_limit(g: ControllerGains) -> float | tuple[float, float, float]:
    """The CoM task's feedback saturation of ``g`` (inf: none)."""
    return np.inf if g.com_feedback_limit is None else g.com_feedback_limit


def _level_with_heading_of(rotation: np.ndarray) -> np.ndarray:
    """The level rotation (3, 3) with the heading (yaw about world z) of ``rotation``."""
    yaw = float(np.arctan2(rotation[1, 0], rotation[0, 0]))
    return np.asarray(pin.utils.rpyToMatrix(0.0, 0.0, yaw))


class WholeBodyController:
    """Closed-loop whole-body controller of the humanoid in a MuJoCo scene.

    Args:
        model: the scene MjModel (the robot attached under ``prefix``).
        prefix: robot name prefix in the scene.
        gains: weights and gains.
        robot: a prebuilt Pinocchio model (built from ``humanoid.xml`` when None).
        ik_solver: qpsolvers solver of the mink layer.
        obstacles: static scene boxes (stair treads) the IK keeps the hands and forearms clear of.
    """

    def __init__(
        self,
        model: mujoco.MjModel,
        prefix: str = "robot/",
        gains: ControllerGains | None = None,
        robot: PinocchioRobot | None = None,
        ik_solver: str = "daqp",
        obstacles: Sequence[BoxObstacle] = (),
    ) -> None:
        self.gains = g = gains or ControllerGains()
        self.index = RobotIndex.from_model(model, prefix)
        self.timestep = float(model.opt.timestep)
        self.state_map = StateMap.from_index(self.index)
        self.robot = robot or build_pinocchio_model()
        self.hand_box = HandBox.from_model(model, prefix)
        self.push_frames = tuple(self._push_frame(i) for i in range(len(SIDES)))
        self.kin = RobotKinematics(self.robot.model)
        self.ik = ReferenceIK(solver=ik_solver, obstacles=obstacles,
                              pelvis_cost=g.ik_pelvis_cost,
                              obstacle_margin=g.ik_obstacle_margin)
        nv = self.robot.model.nv
        def soles(kind: type[SurfaceContact], frames: tuple[int, int],
                  corners: tuple[np.ndarray, np.ndarray]) -> tuple[SurfaceContact, ...]:
            return tuple(kind(f"{side}_foot", frames[i], corners[i], mu=g.friction,
                              fmin=g.corner_fmin, kd=g.contact_kd)
                         for i, side in enumerate(SIDES))

        # flat soles, and the toe edges of heel-off soles (same names: one foot, two contacts)
        self.foot_contacts = soles(SurfaceContact, self.robot.sole_frames,
                                   sole_corners(model, self.index))
        self.toe_contacts = soles(ToeContact, self.robot.toe_frames,
                                  toe_corners(model, self.index))
        self.heel_off_rule = HeelOffRule(g.heel_off_margin, g.heel_off_lead)
        self.toe_down_rule = SwingPitchRule(g.toe_down_margin, g.toe_down_share)
        m_pin = self.robot.model
        self._ankle_q = tuple(
            int(m_pin.joints[m_pin.getJointId(f"{side}_ankle_pitch")].idx_q) for side in SIDES)
        # the ankle pitch's dorsiflexion limits [rad], read by the heel-off and toe-down rules
        self._ankle_min = tuple(float(m_pin.lowerPositionLimit[a]) for a in self._ankle_q)
        self.hand_contacts = tuple(
            PointContact(
                f"{side}_hand", self.robot.grasp_frames[i], bilateral=True, fmax=g.hand_fmax,
                kd=g.contact_kd,
            )
            for i, side in enumerate(SIDES)
        )
        self.com_task = ComTask(g.com_weight, g.com_kp, g.com_kd)
        self.com_task.set_feedback_limit(_feedback_limit(g))
        self.momentum_task = AngularMomentumTask(g.momentum_weight, g.momentum_kd)
        self.torso_task = FrameTask(
            self.robot.torso_frame, "torso", g.torso_weight, g.torso_kp, g.torso_kd,
            mask=(0, 0, 0, 1, 1, 1),
        )
        self.pelvis_task = FrameTask(
            self.robot.frame_id(ROOT_BODY), "pelvis", g.pelvis_weight, g.pelvis_kp,
            g.pelvis_kd, mask=(0, 0, 0, 1, 1, 1),
        )
        self.foot_tasks = tuple(
            FrameTask(self.robot.sole_frames[i], f"{side}_foot", g.foot_weight, g.foot_kp,
                      g.foot_kd)
            for i, side in enumerate(SIDES)
        )
        # a heel-off foot's sole orientation, toward the reference IK's (whose pitch about the
        # toe edge is weakly held level): without it the free pitch let the heel rise until
        # the foot stood on its toes
        self.heel_tasks = tuple(
            FrameTask(self.robot.sole_frames[i], f"{side}_heel", g.foot_weight, g.foot_kp,
                      g.foot_kd, mask=(0, 0, 0, 1, 1, 1))
            for i, side in enumerate(SIDES)
        )
        self.hand_tasks = tuple(
            FrameTask(self.robot.grasp_frames[i], f"{side}_hand", g.hand_weight, g.hand_kp,
                      g.hand_kd, mask=(1, 1, 1, 0, 0, 0))
            for i, side in enumerate(SIDES)
        )
        self.posture_task = PostureTask(nv, g.posture_weight, g.posture_kp, g.posture_kd)
        model_pin = self.robot.model
        self._joint_limits = (
            np.array(model_pin.lowerPositionLimit[7:]),
            np.array(model_pin.upperPositionLimit[7:]),
        )
        self._qps: dict[SupportSet, WholeBodyQP] = {}
        self._push_contacts: dict[tuple[int, tuple[float, float, float]], PointContact] = {}
        self.support = DOUBLE_SUPPORT
        self._requested = DOUBLE_SUPPORT  # the caller's set (self.support adds heel-off)
        self.heel_off_allowed = (False, False)  # per foot, the caller's (a step down)
        self.toe_down_allowed = (False, False)  # per foot, the caller's (a climbing swing)
        self._toe_hold: list[tuple[np.ndarray, np.ndarray] | None] = [None, None]
        self.references: TaskReferences | None = None
        self.last_tasks: list[Task] = []
        """The QP's tasks of the last tick, their targets as set then (read-only use:
        diagnostics, :class:`~wbl_mujoco.run.probe.WindowProbe`)."""
        self.joint_reference: JointReference | None = None
        self._foot_hold: list[tuple[np.ndarray, np.ndarray]] = []
        self._hand_hold: list[FrameReference | None] = [None, None]
        self._push_normal: list[np.ndarray | None] = [None, None]
        self._push_normal_buf = (np.zeros(3), np.zeros(3))  # filled per tick, not reallocated
        self.corner_fmin: float | None = None
        """Floor [N] of every sole corner's normal force in the QP (None: ``gains.corner_fmin``;
        :meth:`WholeBodyQP.set_corner_fmin`)."""
        self._torso_rotation = np.eye(3)
        self._tick = 0
        self._last_tau = np.zeros(nv - 6)

    # ------------------------------------------------------------------ setup
    @property
    def qp(self) -> WholeBodyQP:
        """The QP of the current support set (built on first use)."""
        qp = self._qps.get(self.support)
        if qp is None:
            contacts: list[Contact] = [
                toe if heel else flat
                for flat, toe, on, heel in zip(self.foot_contacts, self.toe_contacts,
                                               self.support.feet, self.support.heel_off,
                                               strict=True) if on
            ]
            contacts += [self._hand_contact(i) for i, on in enumerate(self.support.hands) if on]
            g = self.gains
            qp = WholeBodyQP(
                self.robot.model.nv, contacts, self.index.ctrl_low, self.index.ctrl_high,
                force_weight=g.force_weight, acc_regularisation=g.acc_regularisation,
                eps_abs=g.qp_eps, max_iter=g.qp_max_iter, max_iter_in=g.qp_max_iter_in,
                joint_limits=self._joint_limits if g.joint_limit_horizon > 0.0 else None,
                limit_horizon=max(g.joint_limit_horizon, 1e-3),
                relax_fallback=g.qp_relax_fallback,
            )
            qp.set_force_reference(self.kin.mass)
            self._qps[self.support] = qp
        return qp

    def _push_frame(self, i: int) -> int:
        """Frame id of hand ``i``'s push point (``<side>_push``, on the hand's joint, added to
        the Pinocchio model once; placed at each push by :meth:`_place_push_frame`)."""
        m = self.robot.model
        name = f"{SIDES[i]}_push"
        if m.existFrame(name):
            return int(m.getFrameId(name))
        grasp = self.robot.grasp_frames[i]
        g = m.frames[grasp]
        return int(m.addFrame(pin.Frame(name, g.parentJoint, grasp, g.placement,
                                        pin.FrameType.OP_FRAME)))

    def _place_push_frame(self, i: int, normal: np.ndarray) -> None:
        """Put hand ``i``'s push frame on the hand box's lowest point along ``normal`` at the
        hand's current rotation (:meth:`HandBox.lowest_local`): the point that touches the
        surface, where the QP's push force acts (the grasp site lies inside the box)."""
        m = self.robot.model
        grasp = self.robot.grasp_frames[i]
        rot = self.kin.frame_pose(grasp).rotation
        local = self.hand_box.lowest_local(rot, normal)
        frame = m.frames[self.push_frames[i]]
        frame.placement = m.frames[grasp].placement * pin.SE3(np.eye(3), local)
        m.frames[self.push_frames[i]] = frame

    def _hand_contact(self, i: int) -> PointContact:
        """Hand ``i``'s contact of the current support set: the bilateral grasp, or a
        unilateral push about the set's normal for that hand (built on first use and kept)."""
        normal = self.support.hand_normals[i]
        if normal is None:
            return self.hand_contacts[i]
        push = self._push_contacts.get((i, normal))
        if push is None:
            g = self.gains
            push = PointContact(
                f"{SIDES[i]}_hand", self.push_frames[i], bilateral=False, mu=g.friction,
                fmin=0.0, fmax=g.push_fmax, normal=normal, kd=g.contact_kd,
            )
            self._push_contacts[(i, normal)] = push
        return push

    def apply_gains(self, gains: ControllerGains) -> None:
        """Use the task weights and PD gains of ``gains`` from the next tick on (a mode
        controller with its own tuning: the PM swing), and the reference IK's level-pelvis
        cost. Contact and QP settings stay those of construction (the contact sets' QPs are
        built once)."""
        g = self.gains = dataclasses.replace(self.gains, **{
            f: getattr(gains, f) for f in _TASK_GAIN_FIELDS + ("ik_pelvis_cost",)})
        self.ik.set_pelvis_cost(g.ik_pelvis_cost)
        self.com_task.set_weight(g.com_weight)
        self.com_task.set_gains(g.com_kp, g.com_kd)
        self.com_task.set_feedback_limit(_feedback_limit(g))
        self.momentum_task.set_weight(g.momentum_weight)
        self.momentum_task.set_gains(0.0, g.momentum_kd)
        for task, (w, kp, kd) in (
                (self.torso_task, (g.torso_weight, g.torso_kp, g.torso_kd)),
                (self.pelvis_task, (g.pelvis_weight, g.pelvis_kp, g.pelvis_kd)),
                *((t, (g.foot_weight, g.foot_kp, g.foot_kd))
                  for t in self.foot_tasks + self.heel_tasks),
                *((t, (g.hand_weight, g.hand_kp, g.hand_kd)) for t in self.hand_tasks),
                (self.posture_task, (g.posture_weight, g.posture_kp, g.posture_kd))):
            task.set_weight(w)
            task.set_gains(kp, kd)

    @property
    def qp_failures(self) -> int:
        """QP failures (fallbacks used) over all contact sets since construction."""
        return sum(qp.failures for qp in self._qps.values())

    def reset(self, data: mujoco.MjData) -> None:
        """Initialise from the state in ``data``: hold the current CoM, feet and torso."""
        q, v = self.state_map.from_data(data)
        self.kin.update(q, v)
        self._foot_hold = [self._pose_of(c.frame) for c in self.foot_contacts]
        self._hand_hold = [
            FrameReference(*self._pose_of(c.frame)) if on else None
            for c, on in zip(self.hand_contacts, self.support.hands, strict=True)
        ]
        torso = self.kin.frame_pose(self.robot.torso_frame).rotation
        yaw = float(np.arctan2(torso[1, 0], torso[0, 0]))
        self._torso_rotation = pin.utils.rpyToMatrix(0.0, 0.0, yaw)
        self.ik.reset(q)
        self.joint_reference = JointReference(q=q.copy(), v=np.zeros_like(v))
        self.references = TaskReferences(com=CoMReference(self.kin.com.copy()))
        self._tick = 0
        self._last_tau = np.zeros(self.robot.model.nv - 6)

    def _pose_of(self, frame: int) -> tuple[np.ndarray, np.ndarray]:
        pose = self.kin.frame_pose(frame)
        return pose.translation.copy(), pose.rotation.copy()

    def set_support(self, support: SupportSet) -> None:
        """Switch the contact set (call at a contact switch). A foot entering the set holds
        the pose it has now; a heel-off foot that stays in the set stays on its toe edge
        (:meth:`_update_heel_off`); the new QP starts from the last torques."""
        if support == self._requested:
            return
        self._requested = support
        keep = tuple(h and on for h, on in zip(self.support.heel_off, support.feet, strict=True))
        self._switch(dataclasses.replace(support, heel_off=(keep[0], keep[1])))

    def allow_heel_off(self, feet: tuple[bool, bool]) -> None:
        """Which feet may lift their heel (:meth:`_update_heel_off`) from now on: the caller's
        plan knows where the trailing foot is left above the next foothold (a step down)."""
        self.heel_off_allowed = (bool(feet[0]), bool(feet[1]))

    def allow_toe_down(self, feet: tuple[bool, bool]) -> None:
        """Which swing feet may pitch toe-down at their ankle's dorsiflexion limit
        (:class:`~wbl_mujoco.control.swing_pitch.SwingPitchRule`) from now on: the caller's
        plan knows which swings climb."""
        self.toe_down_allowed = (bool(feet[0]), bool(feet[1]))

    def _update_heel_off(self) -> None:
        """Put a trailing stance foot at its dorsiflexion limit on its toe edge
        (:class:`~wbl_mujoco.control.heel_off.HeelOffRule`) when the caller allows it; it holds
        the toe pose it has now."""
        rule = self.heel_off_rule
        if not rule.enabled:
            return
        heel = list(self.support.heel_off)
        feet = self.support.feet
        for i, on in enumerate(feet):
            # only the one foot down lifts its heel (in a stop both feet carry the CoM)
            if on and not heel[i] and not feet[1 - i] and self.heel_off_allowed[i]:
                pose = self.kin.frame_pose(self.foot_contacts[i].frame)
                a = self._ankle_q[i]
                if rule.lifts(float(self.kin.q[a]), self._ankle_min[i],
                              pose.translation, pose.rotation, self.kin.com):
                    heel[i] = True
                    self._toe_hold[i] = self._pose_of(self.toe_contacts[i].frame)
        if tuple(heel) != self.support.heel_off:
            self._switch(dataclasses.replace(self.support, heel_off=(heel[0], heel[1])))

    def _switch(self, support: SupportSet) -> None:
        if support == self.support:
            return
        for i, on in enumerate(support.feet):
            if on and not self.support.feet[i]:
                self._foot_hold[i] = self._pose_of(self.foot_contacts[i].frame)
        for i, on in enumerate(support.hands):
            normal = support.hand_normals[i]
            if on and not (self.support.hands[i]
                           and self.support.hand_normals[i] == normal):
                self._hand_hold[i] = FrameReference(*self._pose_of(self.hand_contacts[i].frame))
                if normal is not None:
                    self._place_push_frame(i, np.asarray(normal, dtype=float))
            elif not on:
                self._hand_hold[i] = None
        for i, heel in enumerate(support.heel_off):
            if not heel:
                self._toe_hold[i] = None
        self.support = support
        self.qp.set_previous_torques(self._last_tau)

    def set_push_normal(self, i: int, normal: np.ndarray | None) -> None:
        """The sensed surface normal (3,) under hand ``i`` (world; None: not sensed). While
        the hand pushes, its friction pyramid turns to it instead of the support set's nominal
        normal: a rail is round, and on its shoulder the forces about the top's normal slide
        the hand off (measured on paper_fig7's huge drop: the hand landed 1.8 cm outboard,
        normal 52 deg from +z, and slid off under the QP's force with the forearm after it)."""
        if normal is None:
            self._push_normal[i] = None
            return
        buf = self._push_normal_buf[i]
        buf[:] = normal
        self._push_normal[i] = buf

    def _turn_push_pyramids(self, qp: WholeBodyQP) -> None:
        for i, nominal in enumerate(self.support.hand_normals):
            if nominal is not None and self.support.hands[i]:
                sensed = self._push_normal[i]
                qp.set_contact_normal(f"{SIDES[i]}_hand",
                                      nominal if sensed is None else sensed)

    def set_references(self, refs: TaskReferences) -> None:
        """The planner's references for this tick (kept until replaced)."""
        self.references = refs

    # ------------------------------------------------------------------ loop
    def _set_targets(self, refs: TaskReferences, jref: JointReference) -> list[Task]:
        com = refs.com
        self.com_task.set_target(com.position, com.velocity, com.acceleration)
        torso = self._torso_rotation if refs.torso_rotation is None else refs.torso_rotation
        self.torso_task.set_target(np.zeros(3), torso)
        self.posture_task.set_target(jref.q[7:], jref.v[6:])
        tasks: list[Task] = [self.com_task, self.momentum_task, self.torso_task,
                             self.posture_task]
        if self.pelvis_task.enabled:
            self.pelvis_task.set_target(np.zeros(3), _level_with_heading_of(torso))
            tasks.append(self.pelvis_task)
        for i in range(len(SIDES)):
            if self.support.heel_off[i]:
                self.heel_tasks[i].set_target(np.zeros(3), self.ik.sole_rotation(i))
                tasks.append(self.heel_tasks[i])
            if not self.support.feet[i]:
                foot = refs.feet[i]
                task = self.foot_tasks[i]
                task.row_scale[PITCH_ROW] = self.toe_down_rule.pitch_scale(
                    float(self.kin.q[self._ankle_q[i]]), self._ankle_min[i]
                ) if self.toe_down_allowed[i] else 1.0
                if foot is None:
                    task.set_target(*self._foot_hold[i])
                else:
                    task.set_target(foot.position, foot.rotation, foot.velocity,
                                    foot.acceleration)
                tasks.append(task)
            hand = refs.hands[i]
            if hand is not None and not self.support.hands[i]:
                self.hand_tasks[i].set_target(hand.position, hand.rotation, hand.velocity,
                                              hand.acceleration)
                tasks.append(self.hand_tasks[i])
        return tasks

    def step(self, data: mujoco.MjData) -> ControlInfo:
        """Compute and write the torques for the state in ``data`` (call before mj_step)."""
        t0 = time.perf_counter()
        if self.references is None or self.joint_reference is None:
            self.reset(data)
        refs = self.references
        if refs is None or self.joint_reference is None:  # pragma: no cover - reset sets both
            raise WblError("controller: references missing after reset")
        q, v = self.state_map.from_data(data)
        ik_s = 0.0
        if self._tick % self.gains.ik_period == 0:
            ti = time.perf_counter()
            hold = (self._foot_hold[0], self._foot_hold[1])
            torso = self._torso_rotation if refs.torso_rotation is None else refs.torso_rotation
            dt_ik = self.gains.ik_period * self.timestep
            ik_refs = refs
            if any(h is not None and r is None for h, r in zip(self._hand_hold, refs.hands,
                                                                strict=True)):
                hands = tuple(r if r is not None else h
                              for h, r in zip(self._hand_hold, refs.hands, strict=True))
                ik_refs = dataclasses.replace(refs, hands=(hands[0], hands[1]))
            self.joint_reference = self.ik.update(ik_refs, hold, torso, dt_ik,
                                                  toe_poses=(self._toe_hold[0],
                                                             self._toe_hold[1]))
            ik_s = time.perf_counter() - ti
        self._tick += 1
        self.kin.update(q, v)
        self._update_heel_off()
        tasks = self._set_targets(refs, self.joint_reference)
        self.last_tasks = tasks
        qp = self.qp
        qp.set_corner_fmin(self.corner_fmin)
        self._turn_push_pyramids(qp)
        result = qp.solve(self.kin, tasks)
        tau = self.index.write_ctrl(data, result.tau)
        self._last_tau = tau
        return ControlInfo(
            qp=result, tau=tau, com=self.kin.com.copy(), com_ref=refs.com.position,
            ik_s=ik_s, total_s=time.perf_counter() - t0,
        )

    def __repr__(self) -> str:
        return (
            f"WholeBodyController(support={self.support.names}, tick={self._tick}, "
            f"qp_failures={self.qp_failures})"
        )
