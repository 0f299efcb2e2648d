"""Weights and gains of the whole-body controller (one frozen record, defaults tuned on the
stand and push tests; see tests/test_control_sim.py)."""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class ControllerGains:
    """QP task weights [cost per (task unit/s²)²], PD gains [1/s²], [1/s], contact settings.

    Attributes:
        com_weight, com_kp, com_kd: CoM task.
        com_feedback_limit: saturation of the CoM task's PD feedback [m/s²], one value or per
            world axis (None: none).
        momentum_weight, momentum_kd: centroidal angular momentum damping; each is one value
            or per world axis (x, y, z), which for a walk along +x is (roll, pitch, yaw).
        torso_weight, torso_kp, torso_kd: torso orientation.
        pelvis_weight, pelvis_kp, pelvis_kd: pelvis (floating base) orientation, level with
            the torso target's heading (weight 0: off; a caller may switch it per phase with
            ``controller.pelvis_task.set_weight``).
        foot_weight, foot_kp, foot_kd: swing-foot SE(3) task.
        hand_weight, hand_kp, hand_kd: free-hand position task (when a reference is given).
        posture_weight, posture_kp, posture_kd: posture toward the IK reference.
        force_weight: force regularisation toward an equal share of the weight.
        acc_regularisation: ε‖ν̇‖².
        friction: μ of the feet (the pyramid uses μ/√2).
        corner_fmin: minimum normal force per stance corner [N].
        contact_kd: velocity damping in the contact rows [1/s].
        hand_fmax: grasp force bound per component [N].
        push_fmax: normal force bound of a hand push (unilateral, MMCM on a rail top) [N].
            Measured on stairs_huge: with 800 N the 1 s push of step 2 rolls the CoM 18 cm
            away from the pushing hand and the robot falls in step 3; with 150 N step 2 ends
            with no contact mismatch and the fall moves to the end of step 3.
        joint_limit_horizon: horizon T [s] of the joint-limit acceleration bounds (0: off).
        ik_period: run the IK every this many control ticks.
        ik_pelvis_cost: mink cost of the reference IK's pelvis orientation task (level, the
            torso target's heading; 0: off), see :class:`~wbl_mujoco.control.ik.ReferenceIK`.
        ik_obstacle_margin: the reference IK keeps the hands and forearms this far from the
            scene's obstacles (treads, handrails) [m].
        qp_eps: ProxSuite absolute tolerance; qp_max_iter, qp_max_iter_in: its outer and inner
            iteration caps.
        qp_relax_fallback: an infeasible QP falls back on the relaxed problem (no torque or
            joint-limit bounds) before the previous torques (False: straight to the previous
            torques).
        heel_off_margin, heel_off_lead: a trailing stance foot this close to its ankle's
            dorsiflexion limit [rad], with the CoM this far ahead of its sole centre [m], goes
            on its toe edge (:class:`~wbl_mujoco.control.heel_off.HeelOffRule`; margin 0: off).
        toe_down_margin, toe_down_share: a swing foot allowed to (early in a climbing swing)
            this close to its ankle's dorsiflexion limit [rad] has its task's pitch row at
            this share of its weight (:class:`~wbl_mujoco.control.swing_pitch.SwingPitchRule`;
            margin 0: off).
    """

    com_weight: float = 10.0
    com_kp: float = 100.0
    com_kd: float = 20.0
    com_feedback_limit: float | tuple[float, float, float] | None = None
    momentum_weight: float | tuple[float, float, float] = 0.05
    momentum_kd: float | tuple[float, float, float] = 10.0
    torso_weight: float = 2.0
    torso_kp: float = 100.0
    torso_kd: float = 20.0
    pelvis_weight: float = 0.0
    pelvis_kp: float = 100.0
    pelvis_kd: float = 20.0
    foot_weight: float = 10.0
    foot_kp: float = 400.0
    foot_kd: float = 40.0
    hand_weight: float = 1.0
    hand_kp: float = 100.0
    hand_kd: float = 20.0
    posture_weight: float = 0.05
    posture_kp: float = 40.0
    posture_kd: float = 12.0
    force_weight: float = 1e-5
    acc_regularisation: float = 1e-6
    friction: float = 0.7
    corner_fmin: float = 2.0
    contact_kd: float = 0.0
    hand_fmax: float = 800.0
    push_fmax: float = 150.0
    joint_limit_horizon: float = 0.05
    ik_period: int = 10
    ik_pelvis_cost: float = 0.0
    ik_obstacle_margin: float = 0.02
    qp_eps: float = 1e-6
    qp_max_iter: int = 50
    qp_max_iter_in: int = 30
    qp_relax_fallback: bool = True
    heel_off_margin: float = 0.05
    heel_off_lead: float = 0.10
    toe_down_margin: float = 0.1
    toe_down_share: float = 0.1
