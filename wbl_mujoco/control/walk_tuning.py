"""The walking tuning of the scenario driver: each value with the measurement that set it.

:class:`~wbl_mujoco.control.driver.ScenarioDriver` walks with these (its defaults); the mode
controllers (the PM swing, the hand pushes) and the tests read them from here.
"""

from __future__ import annotations

import math

from wbl_mujoco.control.gains import ControllerGains
from wbl_mujoco.control.pm_swing import SwingTimes
from wbl_mujoco.phase_space.params import PlannerParams

HEEL_OFF_DROP = 0.02
"""[m] A step whose landing lies this much below its foothold lets the stance foot lift its
heel (:meth:`~wbl_mujoco.control.driver.ScenarioDriver._heel_off_feet`)."""

WALK_COM_HEIGHT = 0.73
"""Nominal CoM height [m] of the walking plans (the planner's default is 0.88), from the leg's
reach. The hip is about 0.077 m below the CoM; the leg reaches 0.86 m from hip to sole (thigh
0.40, shank 0.40, ankle 0.06), soles flat (a heel-off only on steps down, see
:data:`HEEL_OFF_DROP`). The tightest pose of a 0.6 m step plan
is the final stop: the CoM comes to rest over the front foot (0.05 m behind its centre) while
the rear foot is still 0.55 m behind; that needs a hip height h with sqrt(0.55² + h²) <= 0.86,
h <= 0.66 m, a CoM at most about 0.74 m. Measured: at 0.88 the trailing knee straightens
during walking and the robot falls after 2-5 steps; at 0.80 all steps walk but in the stop the
rear knee is straight (ankle at -0.62 rad), the torso tips 20 deg, an arm hits the handrail
and the robot falls; at 0.73 the whole plan, stop included, walks (the robot then tips over
backwards in the final hold with the knees at 1.35 rad, which :class:`StopPosture` (the CoM
rising to :data:`STOP_COM_HEIGHT` in the closing swing) and the firm pelvis task of the stop
(:data:`STOP_PELVIS_GAINS`) remove). At 0.76 flat_walk's arm touches the rail in the stop
before the closing swing (with the -0.9 rad ankle range of the time).

This crouch needs ankle dorsiflexion: with the hip under the CoM and the sole flat, a stance
leg with the CoM dx ahead of its sole has its shank inclined by atan(dx / z) + acos(L / 0.8)
(z = 0.73 - 0.077 - 0.05 m hip over ankle, L = sqrt(dx² + z²)): 0.73 rad at dx = 0, 0.89 at
0.1 m, 1.02 at the launch's lift-off (0.23 m) and 1.05 at a 0.6 m step's switch (0.28 m);
the stop's rear foot (0.55 m behind) needs 0.95 even at a 0.69 m CoM. With the old -0.9 rad
ankle range the QP met the CoM reference by pitching the pelvis 45-50 deg forward (waist at its
-0.4 rad limit, torso 20-27 deg: flat_walk walked at 27 of the 30 deg tilt bar, stairs_moderate
tipped in step 1). models/humanoid.xml now allows -1.2 rad (measured: -1.0 and -1.1 still
tip in steps 1-3 or leave step-1 apex at 0.73-0.77 m/s; with -1.2 the pelvis pitch stays at
10-25 deg, the torso at 4-11 deg). The stance ankle still touches -1.2 rad in late stance
(100-300 ms per step on flat_walk, up to 470 ms on the 0.7 m descending steps); 0.75 walks
stairs_moderate but tips flat_walk in step 2, 0.77 lets an arm touch the rail in the stop."""

WALK_COP_ROLL = 0.2
"""The walking plans' rolling CoP (:attr:`PlannerParams.cop_roll`): the sagittal pendulum's
CoP moves along the stance sole with the CoM, x_f + 0.2 (x - x_f), instead of staying on the
foothold. At a switch 0.3-0.35 m from each foothold that is 6-7 cm onto the toe of the
trailing foot and onto the heel of the landing one, and the switch's accelerations fall by a
fifth (a 0.7 m step: 3.8 instead of 4.7 m/s^2 before and after the switch). The braking after
a fast landing and the push of a CoM that lags in late stance are the corrections the
walks need most; both get the CoP's far side of the sole (0.17-0.18 m instead of 0.11 m).

Measured with :data:`PUSH_HAND_TAIL` and the pelvis weight 6 of :data:`WALK_GAINS` (``wbl
run`` of every shipped scenario and gate, ``paper_fig6`` from 5 starts, draws 0-15 of
``random_50.toml``): the gates, ``flat_walk``, ``stairs_moderate``, ``human_appears`` and
``stair_crack`` pass as before; ``paper_fig6`` walks its 18 steps and first fails at step 16
at 32.52-32.55 s (3 of 5 starts) or at step 17 at 32.90 s (2 of 5), instead of step 16 at
32.15 s (5 of 5); draws 0-15 walk 86 steps instead of 74 (draw 3 to step 3, draws 9 and 13
past the step-1 apex that stopped them, a moderate step down after the first);
``long_drops`` and ``stairs_huge`` fail as before (step 4 at 4.26 s instead of 4.00 s;
step 1). With the pelvis weight 3 of before, draws 0-15 walk 89 steps, but
``tests/test_control_walk.py``'s ``stairs_moderate`` lands step 6 13 mm above its tread at
the switch (the stance ankle at its limit, the pelvis pitched 40 deg back and the swing sole
12 mm above its reference; 4 mm with 6); with 10, 84 steps, ``paper_fig6`` step 16 in 5 of 5
(32.51-32.58 s), but the standalone handle swing's free forearm touches ``rail_left_4`` after
the landing (``tests/test_control_grasp.py``). With the push hand's window of before (0.4 s
after the push) 0.1 and 0.2 both tip ``paper_fig6`` over in step 3 (3.21, 3.26 s; see
:data:`PUSH_HAND_TAIL`); 0.15 fails it at step 10 or 12 from 4 of 5 starts."""

WALK_PARAMS = PlannerParams(com_height=WALK_COM_HEIGHT, cop_roll=WALK_COP_ROLL)
"""The planner parameters of the robot's walking plans."""

WALK_GAINS = ControllerGains(com_weight=1000.0, com_kp=150.0, com_kd=70.0, foot_weight=30.0,
                             torso_weight=10.0, pelvis_weight=6.0, pelvis_kp=10.0,
                             pelvis_kd=10.0, joint_limit_horizon=0.1, ik_pelvis_cost=5.0,
                             ik_obstacle_margin=0.05, qp_relax_fallback=False,
                             momentum_weight=(0.05, 0.05, 1.0),
                             momentum_kd=(10.0, 10.0, 0.0),
                             com_feedback_limit=(math.inf, 4.0, math.inf))
"""Walking weights. With the stand-tuned weights (CoM 10, foot 10, torso 2) the QP trades the
CoM for the fast swing foot: the CoM rises up to 9 cm over the stance foot, lags the plan by
up to 9 cm, and the apex velocity is 0.9 m/s for a planned 0.6 (cell [0.5, 0.7]). Torso 10
keeps the torso upright (with torso 2 it is the balance reserve and tips in the stop). The soft
pelvis task (weight 6, kp 10, kd 10, level with the torso's heading; 3 until the rolling CoP
of :data:`WALK_COP_ROLL`, measured there) restrains the pelvis
pitch that the dominant CoM task otherwise uses freely; a level pelvis with kp 100 (weight 5
or 20) falls in steps 0-1. The joint-limit horizon 0.1 s (instead of 0.05) softens the
joint-limit braking (with 0.05 or 0.07 s ProxSuite declared some QPs at the ankle limit primal
infeasible in some runs).

Issue #5 (stairs_moderate, with the -1.2 rad ankle of :data:`WALK_COM_HEIGHT` and the
touchdown gate's 0.5 m/s descent): the measured step-1 apex exceeds the plan's 0.6 m/s
because the CoP (at the stance toe) is spent on the angular momentum of the swing leg (on
stairs it lifts up to 0.21 m) instead of braking the CoM. The swing foot is the
subordinate task: foot weight 30 (instead of 100) lets the CoM win that trade, and CoM kp 150,
kd 70 (instead of 100, 60) hold the CoM on the plan. Measured on stairs_moderate, step-1 apex /
worst apex / CoM RMS: foot 100, kd 60 0.706-0.75 m/s (outside its cell); foot 100, kd 70
0.680-0.706 / 0.706 / 1.7 cm; foot 50 0.676 / 0.676 / 1.30 cm; foot 30 0.664 / 0.664 / 1.14
cm; foot 30, kp 150 0.658 / 0.658 / 0.89 cm (flat_walk: 0.640 / 0.640 / 0.74 cm). The
reference IK's pelvis task (cost 5, level with the torso's heading; 0 before) lowers the
step-1 apex by 0.02 m/s and the CoM RMS by 1 mm. Its hands and forearms keep 0.05 m from the
treads and handrails (instead of 0.02): at 0.02 the forearm on the stance side brushed the
rail in the stop's rest pose in some runs (measured sim clearance 1.9-2.2 cm there).

The yaw row of the angular momentum task weighs 1.0 with no damping (k̇_z toward 0: the QP
asks the feet for as little friction yaw moment as it can, and the arms and torso counter the
swing leg's yaw instead); roll and pitch keep 0.05 with kd 10. With 0.05 on every axis the
stance foot of the second step after a relaunch (human_flat step 4, the CoP at its toe edge,
where little friction torque is left) spun about its toe and slid 80-84 mm in every failing
run (3.3 mm in a passing one), and the robot fell in step 5: 16 of 24 perturbed starts passed
the gate; with this yaw row 8 of 8 (0.7 mm), the other gates unchanged. Yaw damped (kd 10)
instead: 12 of 12, but in the stop's hold the lightly loaded closing foot, asked for
friction to damp the yaw, flickers off the tread for 0.049 s (0.015 s before, 0.010 s without
damping). The pitch row is the CoP's: 1.0 on every axis also passes human_flat but slows the
stair swing foot (it stops rising 10 cm below its reference, paper_fig6 falls in step 1); a QP
CoP margin of 2 cm inside the sole corners leaves too little to brake the CoM (every gate
fails).

The CoM task's lateral PD feedback saturates at 4 m/s² (``com_feedback_limit``; the sagittal
and vertical rows are free). The stance sole can brake a lateral error by about g / z · 5 cm ≈
0.7 m/s²; a larger demand the QP meets by rolling the torso over the stance hip. Measured on
paper_fig6 after the huge drop's late landing (a lateral error of 3 cm and 0.08 m/s asked 10
m/s²): the torso rolled from 3 to 30 deg in 0.6 s and the robot fell in step 7; with the limit
step 7 walks in its cell and the run goes on to the stop for the human (step 8). Over random_50
draws 6-15 the runs reach 52 steps instead of 44, none fewer (draws 2 and 3 of the bench then
fail two to five steps earlier, an upper arm on the rail). Saturating the sagittal row too (3 or
5 m/s²) lets the apex after a large swing overshoot (step 1 0.70-0.77 m/s in [0.5, 0.7], step 3
0.64-0.73 in [0.3, 0.5])."""

YAW_JOINTS = ("left_hip_yaw", "right_hip_yaw", "waist_yaw")
YAW_POSTURE_WEIGHT = 50.0
"""QP posture weight of :data:`YAW_JOINTS`: the pelvis yaw (both hip yaws and the waist yaw
turning together, torso and feet fixed) is a null-space motion that a dominant CoM task uses
freely (measured: pelvis yaw swinging by +/-40 deg, an arm then hits the handrail)."""
YAW_IK_COST = 5.0
"""mink posture cost of :data:`YAW_JOINTS` in the reference IK (default 0.1), for the same
null space: without it the IK reference itself drifts to the hip-yaw limits on long steps."""

ARM_POSTURE_WEIGHTS = {"shoulder_roll": 10.0, "shoulder_yaw": 10.0}
"""QP posture weight of the arms' out-of-plane joints (both arms), instead of the walking
posture weight (``gains.posture_weight`` 0.05): a free arm tracks the reference IK's shoulder
roll and yaw (its hand at the planner's free-hand offset, which the IK keeps clear of the rails
and posts by its obstacle margin) instead of serving the dominant CoM task (weight 1000) as a
balance mass that swings out sideways. The sagittal joints (shoulder pitch, elbow) keep the
walking weight: with the shoulder roll and yaw held their swing stays in the arm's sagittal
plane, clear of the rails, and still balances the legs.

Measured on human_appears (``wbl run``; the automaton stops on tread 2), before -> after: with
0.05 on every arm joint the right arm swings out and forward in the stop (right shoulder roll
-0.27 to +0.26 rad; the right hand up to 0.36 m right of the CoM and 0.35 m ahead of its
reference), the forearm touches the rail at 2.40 s and the hand at 2.72 s; with these weights
see tests/test_control_arms.py. Alternatives measured: 3 or 10 on all four arm joints keeps
the arms off the rails, but the closing swing of the stop, no longer balanced by the arms,
lands the foot at 0.20 m with 0.10-0.13 s of bouncing (contact_set mismatch); 10 on roll, yaw
and elbow with 0.5 on the pitch passes human_appears, but stairs_moderate (intended steps) has
one primal-infeasible QP in 3 of 3 runs (waist pitch at -0.39 of -0.4 rad, stance ankle at
-1.19 of -1.2), and with 0.05 on the pitch human_flat (intended steps) 6-8 in step 4 (the
stance ankle rolling at 9 rad/s; 1 with 3 on roll, yaw and elbow, 0 with the elbow at 0.05);
1 on roll, yaw and elbow passes human_appears with the right hand 1 mm from the rail."""

STOP_COM_HEIGHT = 0.80
"""CoM height [m] above the stance sole the final stop rises to during the closing swing
(:class:`~wbl_mujoco.control.feedback.StopPosture`); None in :class:`ScenarioDriver` keeps
the plan's walking height."""

STOP_CORNER_FMIN = 10.0
"""Least normal force [N] of each sole corner in the QP over a stop's hold (the walking floor
is ``gains.corner_fmin``, 2 N), and through the swing that follows the stop at a gap's edge
(its phases with feet down; the driver sets the floor in its walks only): a stop inside the
walk keeps the CoM over its stance foot (``PlannerParams.stop_inside``), and the QP then
leaves the closed foot at the floor. At 2 N per corner that foot chattered on its tread (one
to four corners off for 1 ms at a time), and over the 5.2 s stop before the human of
paper_fig6 the relation monitor counted 0.086-0.093 s with one foot down (step 8, tolerance
0.05 s); at 10 N: 0.009-0.028 s. The floor holds over the whole of a stop inside the walk
(:meth:`~wbl_mujoco.control.stop_posture.StopPosture.pressed`), its braking and relaunch
too: there the CoM moves from one foot to the other and the QP leaves the far one at the
floor. Braking, the rear foot of random_50 draw 13 (0.6 m behind the CoM, on the tread below)
lifted off for 0.12 s at 2 N; in draw 1 a foot for 0.09 s (braking and relaunch). Measured over
draws 0-15: 144 steps instead of 122, the first monitor event later in draws 1, 11 and 13
and earlier in none; every gate and shipped scenario as before (paper_fig6 from 4 of 4
perturbed starts)."""

STOP_FOOT_WEIGHT = 200.0
"""QP weight of the swing foot's task in a stop's closing swing (the walking one is
``WALK_GAINS.foot_weight``, 30, under the CoM's 1000): the CoM stands still there, and where
the closing foot lands fixes the relaunch's step length. With the walking weight the foot
lagged its 0.7 m, 0.5 s closing swing by 3 cm and then ran 2.4 cm past its foothold (measured
on paper_fig7's stop before the human, step 17: 11.126 m for 11.102); the relaunch, planned
2 mm inside its cell's lower edge (:mod:`~wbl_mujoco.phase_space.footholds`), then measured
0.534 m for [0.55, 0.65] (steps 18 and 19 failed). With 200: 0.4 cm past it, and steps 18-31
pass."""

STOP_PELVIS_GAINS = (20.0, 100.0, 20.0)
"""QP weight, kp [1/s²], kd [1/s] of the pelvis orientation task (level, the torso's heading)
from the closing swing of the final stop on, firmer than the walking one
(:data:`WALK_GAINS`). Without a pelvis task the pelvis pitch is a null-space motion of the
CoM and torso tasks that runs away in the stop (measured on flat_walk: pelvis from +22 deg to
-70 deg in the 0.75 s closing swing, the waist pitch at 1.1 rad keeping the torso upright; the
robot then tips over backwards 80 ms after the plan's end). Walking with these gains falls in
steps 0-1."""

PUSH_HAND_WEIGHT = 300.0
"""QP weight of a hand's position task around a planned push (its approach, its wait for the
touch, its departure; :class:`~wbl_mujoco.control.hand_push.HandPushGate`), instead of the
free hand's ``gains.hand_weight``: with the free hand's weight the dominant CoM task swings the
arm as a balance mass and the hand ends 0.3 m from the rail point (measured on stairs_huge)."""

PUSH_HAND_TAIL = 0.3
"""How long [s] after a planned push its hand keeps :data:`PUSH_HAND_WEIGHT` (and its arm the
walking posture weight, the hand exempt from the reference IK): through the departure's
sideways clearance off the rail (:mod:`~wbl_mujoco.control.hand_push`, its first 40 % of
``approach_s`` = 0.4 s), not its forward swing back to the free hand's offset, which the free
hand's weights track. Measured on ``paper_fig6`` with :data:`WALK_COP_ROLL`: held for the whole
0.4 s, the hand of the first huge rise's push swung forward at 3 m/s in step 3, the torso
pitched 21 deg and rolled 13 deg and tipped over at 3.26 s (without the rolling CoP it pitched
21 deg and recovered); with 0.3 s the run walks its 18 steps as before; with 0 the hand
came down on the rail again (step 3, 0.053 s of unplanned contact). Without the rolling CoP,
0.3 s fails the huge_drop gate (an arm on the rail in step 5)."""

PUSH_TORSO_WEIGHT = 100.0
"""QP weight of the torso orientation task from :data:`PUSH_TORSO_LEAD` before a planned push
to :data:`PUSH_TORSO_TAIL` after it (the walking weight elsewhere, :data:`WALK_GAINS`). The
arm's reach and push react on the torso: on stairs_huge with the walking weight 10 the torso
tilts 27 deg in step 0 and the robot falls in step 1 (1.45 s); with 100 from 0.1 s before to
0.4 s after each push it stays under 8 deg through step 2 and falls in step 3 (3.36 s). The
result is sensitive: 50 or 200, or a lead of 0.2-0.4 s, fall in steps 1-3 (0.4 s also puts
step 0's length at 0.527 m, outside its cell)."""

PUSH_TORSO_LEAD = 0.1
"""How long [s] before a planned push the torso task turns firm (:data:`PUSH_TORSO_WEIGHT`)."""

PUSH_TORSO_TAIL = 0.2
"""How long [s] after a planned push the torso task stays firm. Measured on paper_fig6 (step
3, the step after the hind-arm push of the huge rise): with 0.4 the firm torso covers the swing
leg's forward acceleration (1.2 m in 0.45 s, lifting 0.28 m over two risers), the QP cannot pay
the leg's angular momentum with the torso and pays it with the stance CoP instead (the CoP
2-4 cm behind the toe, the braking force 10-60 N where the pendulum gives 130 N); the CoM
runs 2.9 cm ahead of the plan and the apex is 0.521 m/s in the cell [0.3, 0.5]. With 0.2 the
apex is 0.491 m/s (0.05: 0.495); the huge_drop gate passes from 4 of 4 perturbed starts."""

SETTLE_S = 1.0
"""Simulated time [s] the robot holds the plan's final reference after its end before the
run's end is judged (a robot tipping over at the end falls within it)."""


BLEND_S = 0.3
"""Duration [s] over which the references pass from the old plan to a new one after a replan
(min-jerk weights): the plans agree on the past but a changed step ahead also reshapes the
current step's tail (the contact switch into it), so the new plan's present may differ by
centimetres."""


SWING_TIMES = SwingTimes(reach=1.5)
"""Phase durations of a PM step; the reach starts with the arm down beside the hip (1.2 m to
the handle), not next to the handle as in the swing set up on its own."""

SWING_HAND = 1
"""The hand that grasps the ceiling handle (right)."""

SWING_MAX_S = 12.0
"""Longest a PM step may run [s] (the reach, hang, landing and rest take about 6 s)."""

TOE_DOWN_CLIMB = 0.02
"""[m] A swing that lands this much above its lift-off climbs: its foot may pitch toe-down
at its ankle's dorsiflexion limit (:mod:`~wbl_mujoco.control.swing_pitch`) while the swing
is within its first :data:`TOE_DOWN_SHARE`. Measured with ``wbl run`` (pitch row at 0.1 of
the foot weight): over the first half of every swing, whatever the ankle, ``paper_fig6`` fell
in step 2 (51 QP failures; the swing after its huge rise); only at the ankle's limit, on
every swing, ``paper_fig6`` passes and ``random_50`` draw 10's step 1 passes; at the limit on
climbing swings only (these values) the same, and over ``random_50`` draws 0-15
(``scripts/draw_progress.py``) the first monitor event comes later in draws 3 (step 2 -> 7),
10 (1 -> 2) and 13 (4 -> 5) and earlier in none. ``stairs_huge`` fails its step 7 at 6.98 s
instead of its step 8 at 7.32 s in both variants: the same failure, an upper arm on the rail
after the second huge drop (its climbing swings, steps 0-3, take the rule for 0.1-0.35 s)."""

TOE_DOWN_SHARE = 0.5
"""The first share of a climbing swing in which its foot may pitch toe-down (the rise: the
sole climbs over u in [0, 0.4], :mod:`~wbl_mujoco.phase_space.swing`)."""
