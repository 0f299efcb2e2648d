"""Numbers of the phase-space planner (DESIGN.md section 3), one frozen value object."""

from __future__ import annotations

import math
from dataclasses import dataclass

from wbl_mujoco.phase_space import geometry as geo


@dataclass(frozen=True)
class PlannerParams:
    """Planner parameters; lengths [m], times [s], accelerations [m/s^2].

    Attributes:
        com_height: nominal CoM height above the stance foot at the apex (z_apex).
        drop_com_lift: a huge drop's stance foothold (an MMCM step that lands lower) carries
            the CoM height path this much higher: the stance knee, 1.6-1.9 rad bent at the
            walking height, holds the slow drop (q0_2) within its 300 N m only so (measured:
            without it the QP turned infeasible there, the relaxed solution asking -488 N m).
            It also keeps the upper (trailing) stance ankle off its dorsiflexion limit at the
            drop's end: with 0.05 m it stood at -1.18 of -1.2 rad from the switch on
            (stairs_huge step 5), the pelvis pitched back 30 deg, the next step's swing leg
            left the upper tread at its hip and ankle limits, the pelvis rolled 15 deg and
            the CoM ran 2-8 cm off its lateral plan (stairs_huge, long_drops and paper_fig6
            all fell one or two steps after a huge drop). With 0.155 m the ankle is at -0.9
            rad at the switch; long_drops and paper_fig6 pass (the latter from 5 of 5 starts;
            0 of 4 perturbed at 0.125, 2 of 4 at 0.14; stairs_huge falls in step 6 at 0.17).
        drop_lift_slope: the lift rises at most this much per metre from the foothold before
            (a walking step of 0.45 m or more gets all of it). A huge drop right after a stop
            starts from the stop's closed stance, 0.12 m behind: with the whole lift there the
            relaunch raised the CoM 0.15 m over those 0.12 m, the drop's constant vertical
            acceleration carried it on to 0.95 m above the upper sole (the leg's reach is
            0.94 m), and the drop ended at 0.50 m/s with 15-26 QP failures (random_50 draws 1
            and 11, cell [0.5, 0.7]); with the slope 0.589 and 0.585 m/s, no QP failure.
        cop_roll: alpha in [0, 1): the sagittal pendulum's CoP rolls along the stance sole with
            the CoM, x_cop = x_f + alpha (x - x_f), instead of staying on the foothold x_f (the
            paper's PIPM pivot, alpha = 0). The step's law is then the PIPM's with
            omega_s^2 = (1 - alpha) omega^2 (omega from the CoM height over the foot, which
            the lateral plan keeps): the CoP sits on the heel side while a landing brakes the
            CoM and on the toe side where the late stance accelerates it, as a walking
            person's does, and the largest accelerations of a step (its switches) fall by
            the factor 1 - alpha.
        hip_width: lateral distance between the feet.
        turn_offset: lateral turn distance c inside the stance foot (None: from the nominal
            keyframe so the feet land at +/- hip_width / 2 on a periodic walk).
        double_support_s: the trailing foot lifts this long after a contact switch.
        swing_clearance: the swing sole passes this far above the highest tread it crosses.
        stop_decel: SLM deceleration to rest.
        stop_entry_swing_s: the swing of a step into a stop lasts at least this long: the
            stop's deceleration rises (to at most ``stop_decel_max``) until the switch into it
            comes that late. A first step (its swing starts at the launch's apex) into a stop
            had 0.14 s for 0.63 m and 0.23 s for 0.87 m in random_50 draws 1 and 14 (landed
            0.14 m short; fell); at 0.3 s draw 14's step lands in its cell, at 0.4 s draw 1's
            stop falls. Walking steps into a stop swing 0.5-0.6 s and are not changed (0: off).
        stop_decel_max: the most that rise may reach: at rest 5 cm behind its stance sole's
            centre, a CoM at the walking height 0.73 m decelerated at 2.2 m/s^2 has its CoP
            0.16 m ahead, inside the toe edge (0.12 m ahead of the sole centre).
        slm_rest_offset: SLM rest position relative to the stance foot (x).
        final_rest_offset: the final stop's rest relative to the last foothold x_K (None:
            ``slm_rest_offset``); a walk to a gap's edge sets it to
            :data:`~.walks.EDGE_REST_OFFSET`.
        stop_step: where the free foot closes in a stop, ahead of the stance foot (x).
        close_s: duration of the closing swing of the free foot while at rest.
        settle_s: pause at rest before and after a closing swing.
        stop_inside: in a stop the lateral CoM comes to rest this far inside the stance foot's
            centre (y, towards the other foot), where it stays during the closing swing.
        stop_shift_s: duration of the final stop's lateral CoM shift from over the stance foot
            to the middle of the closed feet, from ``settle_s`` after the closing touchdown on
            (over ``settle_s`` from the touchdown, as before, it peaked at 30 m/s^2 and threw
            the arms up in the closed loop). A stop inside the walk stays over its stance foot
            until the relaunch: the shift's push towards the closing foot unloaded that foot as
            it landed, and the relaunch from the middle to the walking line at the lateral
            switch speed ended at 2.1 m/s^2, its CoP beyond the rear foot's outer edge; from over
            the stance foot it ends at 0.9 m/s^2 with the CoP on that foot (human_flat: the
            stop's contact mismatch 0.041 -> 0.012 s).
        human_margin_s: wait beyond the human's announced time (the closed loop: from seeing
            the way clear to the relaunch). With the settle and closing phases it is the
            shortest hold of a stop, over which the control's stop posture moves the CoM
            over the stance foot (``StopPosture.creep_s``): 1.0 s keeps that creep at 0.06 m/s.
        initial_hold_s: standing still at t = 0 before the launch.
        initial_stance_offset: first stance foot ahead of the start tread's centre.
        initial_rear_gap: the other foot this far behind it at t = 0 (kept on the tread).
        launch_fraction: the CoM starts the launch at this fraction of the foot gap.
        launch_lead: the launch from rest ends this far [m] behind step 0's foothold, on step
            0's pendulum curve, where the rear foot lifts (0: at the apex over the foothold).
            A first step's single support is the half of a step's after its apex; on
            stairs_huge (a huge rise first) it lasted 0.316 s for a 0.77 m, 0.23 m high swing,
            the sole struck tread 1's nose and the robot fell in step 1. With 0.03 m it lasts
            0.37 s (and with the first step's push point, ``limbs.FIRST_PUSH_OFFSETS``, the
            robot walked steps 0-6). The launch's CoP then starts 0.25 m behind step 0's
            foothold (the rear foot's heel is at 0.28 m).
        end_hold_s: standing still at the end (after the closing swing's settle; it holds
            the lateral shift to the middle of the feet, ``stop_shift_s``, and a rest after).
        blend_halfwidth: half width in x of the parabolic blends of the CoM height path.
        reach_s: duration of a hand reach to (and back from) a rail contact.
        mass: robot mass [kg] (MMCM forces). mu: friction coefficient of feet and hands.
        handle_height, rail_y, rail_height, foot_half_length: see :mod:`geometry`.
        foothold_margin: extra distance of a sole from a tread edge.
        riser_clearance: extra distance of a sole's toe from the riser of a huge rise ahead
            (:func:`~.footholds.plan_footholds`). Measured on paper_fig6: the walk to the
            first gap's edge shifted every foothold 0.17 m ahead of its tread centre, the toes
            2 cm from the risers, and the stance shank touched the huge rise's riser in step
            2. Before moderate risers it stretched the steps to the gap's edge to their
            cell's bound instead (stair_crack then failed in step 2 or 4).
        g: gravity.
    """

    com_height: float = 0.88
    drop_com_lift: float = 0.155
    drop_lift_slope: float = 0.35
    cop_roll: float = 0.0
    hip_width: float = 0.20
    turn_offset: float | None = None
    double_support_s: float = 0.05
    swing_clearance: float = 0.08
    stop_decel: float = 1.0
    stop_entry_swing_s: float = 0.3
    stop_decel_max: float = 2.2
    slm_rest_offset: float = -0.05
    final_rest_offset: float | None = None
    stop_step: float = 0.15
    close_s: float = 0.6
    settle_s: float = 0.15
    stop_inside: float = 0.025
    stop_shift_s: float = 0.6
    human_margin_s: float = 1.0
    initial_hold_s: float = 0.3
    initial_stance_offset: float = 0.0
    initial_rear_gap: float = 0.17  # 0.25 put the rear foot 0.25 m back when the first
    # stance moves ahead of the tread centre (the walk to a gap edge): an 0.85 m first swing in
    # 0.37 s that landed 2.3 cm short (stair_crack step 1 apex 0.74 m/s, cell [0.5, 0.7]); from
    # the centre of a 0.6 m tread the rear foot was clamped at 0.17 m behind anyway
    launch_fraction: float = 0.7
    launch_lead: float = 0.03
    end_hold_s: float = 0.8
    blend_halfwidth: float = 0.04
    reach_s: float = 0.6  # 0.4: the reach for a push in single support tips the robot
    mass: float = 60.0
    mu: float = 0.8
    handle_height: float = geo.HANDLE_HEIGHT
    rail_y: float = geo.RAIL_Y
    rail_height: float = geo.RAIL_HEIGHT
    foot_half_length: float = geo.FOOT_HALF_LENGTH
    foothold_margin: float = 0.02
    riser_clearance: float = 0.08
    g: float = geo.GRAVITY

    def __post_init__(self) -> None:
        for name in ("com_height", "hip_width", "stop_decel", "stop_decel_max", "close_s",
                     "mass", "mu", "g", "handle_height", "blend_halfwidth", "reach_s",
                     "launch_fraction"):
            if not getattr(self, name) > 0.0:
                raise ValueError(f"PlannerParams.{name} must be > 0, got {getattr(self, name)}")
        if self.stop_entry_swing_s < 0.0:
            raise ValueError("PlannerParams.stop_entry_swing_s must be >= 0, got "
                             f"{self.stop_entry_swing_s}")
        if self.launch_lead < 0.0:
            raise ValueError(f"PlannerParams.launch_lead must be >= 0, got {self.launch_lead}")
        if self.riser_clearance < 0.0:
            raise ValueError("PlannerParams.riser_clearance must be >= 0, got "
                             f"{self.riser_clearance}")
        if self.drop_lift_slope < 0.0:
            raise ValueError("PlannerParams.drop_lift_slope must be >= 0, got "
                             f"{self.drop_lift_slope}")
        if self.drop_com_lift < 0.0:
            raise ValueError(f"PlannerParams.drop_com_lift must be >= 0, got {self.drop_com_lift}")
        if not 0.0 <= self.cop_roll < 1.0:
            raise ValueError(f"PlannerParams.cop_roll must be in [0, 1), got {self.cop_roll}")
        if self.handle_height <= self.com_height:
            raise ValueError("PlannerParams.handle_height must exceed com_height")

    @property
    def sagittal_rate(self) -> float:
        """omega_s / omega = sqrt(1 - cop_roll): the sagittal law's rate over the pendulum's."""
        return math.sqrt(1.0 - self.cop_roll)
