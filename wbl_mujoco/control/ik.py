r"""Reference layer: mink differential IK turning task-space references into a joint reference.

A :class:`mink.Configuration` on the robot *alone* (``models/humanoid.xml``, no scene joints,
since mink optimises every dof it is given) is integrated kinematically at the IK rate:

.. math:: \min_{\Delta q} \sum_i \|J_i \Delta q + \alpha_i e_i\|^2_{W_i} + \lambda\|\Delta q\|^2
          \ \text{s.t. configuration, velocity and collision limits},

with tasks on the CoM, both soles (SE(3)), both grasp sites (position), the torso orientation,
the pelvis orientation (level, with the torso target's heading: :math:`R_{pelvis}^* =
R_z(\psi_{torso})`) and a posture (the ``home`` keyframe). One collision limit keeps the two
legs apart (thigh, shank and foot geoms of one leg against those of the other); when the caller
passes the scene's static boxes (:class:`BoxObstacle`, e.g. stair treads; added as world geoms,
so no dof), a second one keeps the hands and forearms clear of them by its own margin. A box a
hand may push on (:attr:`BoxObstacle.hands` False: a handrail) has one limit per hand, which the
caller lifts for a hand with a planned push (:meth:`ReferenceIK.exempt_hand`); every other hand
keeps clear of it too. The result (q_ref, v_ref = Δq/dt) feeds the QP's posture task.
"""

from __future__ import annotations

import logging
from collections.abc import Sequence
from dataclasses import dataclass

import mink
import mujoco
import numpy as np
import qpsolvers
from qpsolvers.exceptions import QPError

from wbl_mujoco.control.references import JointReference, TaskReferences
from wbl_mujoco.exceptions import WblError
from wbl_mujoco.robot.model import (
    GRASP_SITES,
    HOME_KEY,
    JOINT_NAMES,
    ROOT_BODY,
    SIDES,
    SOLE_SITES,
    TOE_SITES,
    TORSO_BODY,
    humanoid_xml,
)
from wbl_mujoco.robot.robot_index import RobotIndex
from wbl_mujoco.robot.state import StateMap

_LOG = logging.getLogger(__name__)

LEG_COLLISION_GEOMS = ("thigh", "shank", "foot")
"""Per-leg geoms (``<side>_<name>``) kept apart by the collision-avoidance limit."""


class DisplacementCollisionLimit(mink.CollisionAvoidanceLimit):
    r"""mink's collision-avoidance velocity damper with its bound in displacement units.

    mink 1.3 solves for the displacement Δq (its velocity limit bounds Δq by dt·v_max), but the
    collision limit bounds the normal approach by :math:`\gamma (d - d_{min}) / dt`, a velocity,
    which lets a 10 ms IK step pass straight through the other leg. Here the bound is the
    intended damper :math:`n^\top J \Delta q \le \gamma (d - d_{min})` [m], also when
    :math:`d < d_{min}` (a negative bound pushes the pair apart again; mink holds it at 0, so
    linearisation errors could accumulate into a penetration).
    """

    def compute_qp_inequalities(
        self, configuration: mink.Configuration, dt: float
    ) -> mink.Constraint:
        constraint = super().compute_qp_inequalities(configuration, dt)
        h = np.array(constraint.h, dtype=np.float64)
        fromto = np.zeros(6)
        for idx in np.flatnonzero(np.isfinite(h)):
            g1, g2 = self.geom_id_pairs[idx]
            dist = mujoco.mj_geomDistance(
                self.model, configuration.data, g1, g2, self.collision_detection_distance, fromto
            )
            h[idx] = self.gain * (dist - self.minimum_distance_from_collisions)
        return mink.Constraint(G=constraint.G, h=h)


@dataclass(frozen=True)
class BoxObstacle:
    """A static box of the scene the hands must keep clear of (e.g. a stair tread).

    Attributes:
        name: geom name in the IK model (must not clash with robot names).
        center: box centre in the world [m].
        half_size: half extents along the world axes [m].
        hands: the hands always keep clear of it too (False: a surface a hand pushes on, e.g.
            a handrail: a hand keeps clear of it unless :meth:`ReferenceIK.exempt_hand` lifts
            that hand's limit around a planned push).
    """

    name: str
    center: tuple[float, float, float]
    half_size: tuple[float, float, float]
    hands: bool = True


HAND_COLLISION_GEOMS = ("hand", "forearm")
"""Per-arm geoms (``<side>_<name>``) kept clear of the :class:`BoxObstacle` s."""


def ik_model(obstacles: Sequence[BoxObstacle] = ()) -> mujoco.MjModel:
    """The humanoid alone, plus static obstacle geoms on the world body (no extra dof)."""
    spec = mujoco.MjSpec.from_file(str(humanoid_xml()))
    for box in obstacles:
        if any(h <= 0.0 for h in box.half_size):
            raise WblError(f"obstacle {box.name!r}: half sizes must be > 0, got {box.half_size}")
        spec.worldbody.add_geom(
            name=box.name, type=mujoco.mjtGeom.mjGEOM_BOX, pos=list(box.center),
            size=list(box.half_size), contype=1, conaffinity=1,
        )
    try:
        return spec.compile()
    except ValueError as err:
        raise WblError(f"IK model with obstacles does not compile: {err}") from err


TOE_PITCH_COST = 0.5
"""mink cost of a heel-off foot's pitch about its toe edge, toward level (the foot task's
costs are 10): the heel rises as far as the CoM task needs."""


class ReferenceIK:
    """mink IK on the humanoid alone (plus optional static obstacles, which add no dof).

    Args:
        solver: qpsolvers solver name (``"daqp"`` or ``"proxqp"``).
        joint_velocity_limit: |q̇| bound of every actuated joint [rad/s].
        com_cost, foot_cost, hand_cost, torso_cost, posture_cost: mink task costs.
        pelvis_cost: orientation cost of the pelvis (floating base) task, level with the
            torso target's heading (0: off). Without it the pelvis pitch is a null-space
            motion of the CoM, sole and torso tasks (the waist pitch takes it up) and the
            reference drifts into a pitched pelvis.
        damping: Levenberg-Marquardt damping of the IK QP.
        collision_margin: minimum distance between the legs [m].
        obstacle_margin: minimum distance between the hands/forearms and each obstacle [m]
            (None: ``collision_margin``).
        obstacles: static boxes (stairs, handrails) the forearms and the hands must keep
            clear of; a hand exempted by :meth:`exempt_hand` may touch the push surfaces
            (:attr:`BoxObstacle.hands` False).
    """

    def __init__(
        self,
        solver: str = "daqp",
        joint_velocity_limit: float = 8.0,
        com_cost: float = 10.0,
        foot_cost: float = 10.0,
        hand_cost: float = 1.0,
        torso_cost: float = 2.0,
        posture_cost: float = 0.1,
        pelvis_cost: float = 0.0,
        damping: float = 1e-3,
        collision_margin: float = 0.02,
        obstacles: Sequence[BoxObstacle] = (),
        obstacle_margin: float | None = None,
    ) -> None:
        if solver not in qpsolvers.available_solvers:
            raise WblError(
                f"IK solver {solver!r} is not installed; available: "
                f"{', '.join(sorted(qpsolvers.available_solvers))}"
            )
        self.model = ik_model(obstacles)
        self.state_map = StateMap.from_index(RobotIndex.from_model(self.model, ""))
        self.solver = solver
        self.damping = damping
        self.configuration = mink.Configuration(self.model)
        self.configuration.update_from_keyframe(HOME_KEY)
        self.com_task = mink.ComTask(cost=com_cost)
        self.foot_tasks = [
            mink.FrameTask(site, "site", position_cost=foot_cost, orientation_cost=foot_cost)
            for site in SOLE_SITES
        ]
        # a heel-off foot: its toe edge held; the pitch about the edge (the site's y axis)
        # only weakly held level, so the heel rises as far as the CoM task needs (with no cost
        # it rose until the foot stood on its toes, sole centre 0.12 m up)
        self.toe_tasks = [
            mink.FrameTask(site, "site", position_cost=foot_cost,
                           orientation_cost=(foot_cost, TOE_PITCH_COST, foot_cost))
            for site in TOE_SITES
        ]
        self.hand_tasks = [
            mink.FrameTask(site, "site", position_cost=hand_cost, orientation_cost=0.0)
            for site in GRASP_SITES
        ]
        self.torso_task = mink.FrameTask(
            TORSO_BODY, "body", position_cost=0.0, orientation_cost=torso_cost
        )
        self.pelvis_task = mink.FrameTask(
            ROOT_BODY, "body", position_cost=0.0, orientation_cost=pelvis_cost
        )
        self.pelvis_cost = pelvis_cost
        self.posture_task = mink.PostureTask(self.model, cost=posture_cost)
        self.posture_task.set_target_from_configuration(self.configuration)
        left = [f"{SIDES[0]}_{n}" for n in LEG_COLLISION_GEOMS]
        right = [f"{SIDES[1]}_{n}" for n in LEG_COLLISION_GEOMS]
        self.limits = [
            mink.ConfigurationLimit(self.model),
            mink.VelocityLimit(self.model, {j: joint_velocity_limit for j in JOINT_NAMES}),
            DisplacementCollisionLimit(
                self.model,
                geom_pairs=[(left, right)],
                minimum_distance_from_collisions=collision_margin,
                collision_detection_distance=collision_margin + 0.08,
            ),
        ]
        self.hand_push_limits: list[DisplacementCollisionLimit | None] = [None, None]
        self.hands_exempt = [False, False]
        if obstacles:
            forearms = [f"{side}_{HAND_COLLISION_GEOMS[1]}" for side in SIDES]
            pairs = [(forearms, [box.name for box in obstacles])]
            hand_boxes = [box.name for box in obstacles if box.hands]
            if hand_boxes:
                pairs.append(([f"{side}_{HAND_COLLISION_GEOMS[0]}" for side in SIDES],
                              hand_boxes))
            margin = collision_margin if obstacle_margin is None else obstacle_margin
            self.limits.append(DisplacementCollisionLimit(
                self.model,
                geom_pairs=pairs,
                minimum_distance_from_collisions=margin,
                collision_detection_distance=margin + 0.08,
            ))
            push_boxes = [box.name for box in obstacles if not box.hands]
            if push_boxes:
                self.hand_push_limits = [
                    DisplacementCollisionLimit(
                        self.model,
                        geom_pairs=[([f"{side}_{HAND_COLLISION_GEOMS[0]}"], push_boxes)],
                        minimum_distance_from_collisions=margin,
                        collision_detection_distance=margin + 0.08,
                    )
                    for side in SIDES
                ]
        self._v = np.zeros(self.model.nv)
        self.failures = 0

    def reset(self, q: np.ndarray) -> None:
        """Restart the IK at Pinocchio configuration ``q`` (29,); posture target stays home."""
        self.configuration.update(self.state_map.q_to_mujoco(q))
        self._v[:] = 0.0

    def home_joints(self, names: Sequence[str]) -> None:
        """Put the named joints of the IK's own configuration back at the posture target
        (home), the others unchanged: a mode that moved a limb far from home (the PM swing's
        arm) hands the walk a reference whose null space holds that limb at home."""
        q = self.configuration.q.copy()
        for name in names:
            adr = int(self.model.joint(name).qposadr[0])
            q[adr] = self.posture_task.target_q[adr]
        self.configuration.update(q)

    def set_pelvis_cost(self, cost: float) -> None:
        """Orientation cost of the level-pelvis task (0: off; a mode that leans the whole
        body, the PM swing's reach, turns it off)."""
        self.pelvis_cost = float(cost)
        self.pelvis_task.set_orientation_cost(self.pelvis_cost)

    def exempt_hand(self, side: int, exempt: bool) -> None:
        """Let hand ``side`` (0 left, 1 right) touch the push surfaces (handrails) while
        ``exempt`` (around its planned push); otherwise it keeps the obstacle margin from them
        like the forearms do."""
        self.hands_exempt[side] = bool(exempt)

    def active_limits(self) -> list:
        """The limits of the next IK step: configuration, velocity, legs, obstacles, and the
        push-surface limit of each hand not exempted."""
        return self.limits + [lim for lim, ex in zip(self.hand_push_limits, self.hands_exempt,
                                                     strict=True)
                              if lim is not None and not ex]

    def _se3(self, position: np.ndarray, rotation: np.ndarray) -> mink.SE3:
        return mink.SE3.from_rotation_and_translation(mink.SO3.from_matrix(rotation), position)

    def sole_rotation(self, side: int) -> np.ndarray:
        """Orientation (3, 3) of sole ``side`` in the IK's own configuration (world frame)."""
        pose = self.configuration.get_transform_frame_to_world(SOLE_SITES[side], "site")
        return pose.rotation().as_matrix()

    def set_foot_pose(self, side: int, position: np.ndarray, rotation: np.ndarray) -> None:
        """Target of sole ``side`` (0 left, 1 right)."""
        self.foot_tasks[side].set_target(self._se3(position, rotation))

    def update(
        self,
        refs: TaskReferences,
        foot_poses: tuple[tuple[np.ndarray, np.ndarray], tuple[np.ndarray, np.ndarray]],
        torso_rotation: np.ndarray,
        dt: float,
        toe_poses: tuple[tuple[np.ndarray, np.ndarray] | None,
                         tuple[np.ndarray, np.ndarray] | None] = (None, None),
    ) -> JointReference:
        """One IK step of length ``dt`` [s] toward ``refs``.

        Args:
            refs: the planner's references (CoM, hands; feet where given).
            foot_poses: per side (position, rotation) used for feet whose reference is None.
            torso_rotation: torso orientation target (3, 3).
            dt: integration step [s].
            toe_poses: per side the toe-site pose of a heel-off stance foot (its toe edge held,
                the pitch free; :mod:`~wbl_mujoco.control.heel_off`), None for a flat foot.

        Returns:
            The joint reference (Pinocchio layout). A failing IK solve (mink/qpsolvers error)
            keeps the previous configuration with zero velocity and counts a failure.
        """
        if dt <= 0.0:
            raise WblError(f"IK step dt must be > 0, got {dt}")
        self.com_task.set_target(refs.com.position)
        tasks: list = [self.com_task, self.torso_task, self.posture_task]
        for side in range(len(SIDES)):
            foot, toe = refs.feet[side], toe_poses[side]
            if foot is None and toe is not None:
                self.toe_tasks[side].set_target(self._se3(*toe))
                tasks.append(self.toe_tasks[side])
            else:
                pos, rot = (
                    (foot.position, foot.rotation) if foot is not None else foot_poses[side]
                )
                self.foot_tasks[side].set_target(self._se3(pos, rot))
                tasks.append(self.foot_tasks[side])
            hand = refs.hands[side]
            if hand is not None:
                self.hand_tasks[side].set_target(self._se3(hand.position, hand.rotation))
                tasks.append(self.hand_tasks[side])
        self.torso_task.set_target(self._se3(np.zeros(3), torso_rotation))
        if self.pelvis_cost > 0.0:
            yaw = float(np.arctan2(torso_rotation[1, 0], torso_rotation[0, 0]))
            c, s = np.cos(yaw), np.sin(yaw)
            level = np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])
            self.pelvis_task.set_target(self._se3(np.zeros(3), level))
            tasks.append(self.pelvis_task)
        try:
            vel = mink.solve_ik(
                self.configuration,
                tasks,
                dt,
                self.solver,
                damping=self.damping,
                limits=self.active_limits(),
            )
            self.configuration.integrate_inplace(vel, dt)
            self._v[:] = vel
        except (mink.MinkError, QPError, ValueError) as err:  # fallback: hold the reference
            self.failures += 1
            self._v[:] = 0.0
            _LOG.warning("mink IK step failed (%s); holding the previous joint reference", err)
        sm = self.state_map
        q = sm.q_to_pin(self.configuration.q)
        return JointReference(q=q, v=sm.v_to_pin(q, self._v))

    def solve_static(
        self,
        refs: TaskReferences,
        foot_poses: tuple[tuple[np.ndarray, np.ndarray], tuple[np.ndarray, np.ndarray]],
        iterations: int = 300,
        dt: float = 0.01,
    ) -> np.ndarray:
        """Iterate the IK to convergence on fixed targets; returns the Pinocchio q (29,).

        For an *initial* state matching a plan's first instant (CoM over given footholds);
        the closed loop then starts from it. The IK's own state ends at that configuration.
        """
        torso = np.eye(3) if refs.torso_rotation is None else refs.torso_rotation
        for _ in range(iterations):
            jref = self.update(refs, foot_poses, torso, dt)
        return jref.q

    def __repr__(self) -> str:
        return f"ReferenceIK(solver={self.solver!r}, failures={self.failures})"
