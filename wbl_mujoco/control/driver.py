r"""The scenario driver: plan a list of step commands and walk it in MuJoCo physics at 1 kHz.

One run of :class:`ScenarioDriver`:

1. plan the commands as walks between swings (:func:`wbl_mujoco.phase_space.walks.plan_walk`:
   the walk up to a PM step ends at rest at the gap's edge; the PM step runs the swing's mode
   controller, :class:`~wbl_mujoco.control.pm_swing.PendulumSwing`, which lands on the next
   walk's first footholds; that walk starts on a fresh plan clock);
2. set the initial state, the only write of ``qpos`` (before the run): the configuration that
   :meth:`ReferenceIK.solve_static` finds for the plan's first instant (CoM and both soles
   flat on the start tread), at rest;
3. per tick (the model's 1 ms timestep): the plan clock τ(t) (:class:`PlanClock`: real time
   by default, or :class:`TimeShiftClock`, the measured phase-space progress) ->
   ``plan.sample(τ)`` (its final stop reshaped by
   :class:`~wbl_mujoco.control.feedback.StopPosture`, and the pelvis task firm from the stop's
   closing swing on) -> :func:`phase_from_reference` -> support set (a planned touchdown
   joins it when MuJoCo reports the foot touching, :class:`TouchdownGate`; an MMCM hand push
   is unilateral on the rail top and joins when MuJoCo reports the hand on a rail,
   :class:`~wbl_mujoco.control.hand_push.HandPushGate`) and references ->
   controller torques -> the human driver's mocap update -> ``mujoco.mj_step``; then the
   per-tick monitors (:class:`FallMonitor`, :class:`ContactMonitor`) on the new state;
4. per step k (the plan-clock interval of ``plan.steps[k]``): a :class:`StepMeasurement` for
   the :class:`RelationMonitor`:

   - apex velocity: the CoM's ẋ when the measured CoM x first passes the stance sole's x;
   - step length: x of the swing sole at its touchdown minus x of the stance sole at its own
     touchdown (MuJoCo sole sites);
   - contact mismatch: time the MuJoCo contacts do not realise s_k during the body of the
     step (where the plan's own contact flags realise s_k: not the launch's double support of
     step 0), outside windows of ``switch_window`` [s] (plan time) around each planned contact
     switch;
   - mode: the mode p of the plan samples the controller ran;
   - a PM step (from the start of the walk's final stop at the gap's edge to the swing's
     rest on the far tread): the apex is the CoM's ẋ under the handle, the step length the
     CoM's travel with no foot down, the contact set is judged while the robot hangs, and the
     mode is PM throughout.

The robot moves only by actuator torques and contact forces: after the initial state the
driver writes ``data.ctrl`` (through the controller) and the humans' mocap poses, nothing else.
"""

from __future__ import annotations

import dataclasses
import math
import time
from collections.abc import Callable, Mapping, Sequence

import mujoco
import numpy as np

from wbl_mujoco.control.controller import ControlInfo, WholeBodyController
from wbl_mujoco.control.drive_result import (
    DriveResult,
    Replan,
    StepHook,
    StepRecord,
    TickHook,
)
from wbl_mujoco.control.feedback import PlanClock, RealTimeClock, StopPosture, TouchdownGate
from wbl_mujoco.control.foot_placement import LateralPlacement
from wbl_mujoco.control.gains import ControllerGains
from wbl_mujoco.control.grasp import GraspManager, grasp_model
from wbl_mujoco.control.hand_push import HandBox, HandPushGate, push_contacts
from wbl_mujoco.control.ik import BoxObstacle
from wbl_mujoco.control.plan_adapter import phase_from_reference
from wbl_mujoco.control.pm_swing import (
    TOUCH_AFTER,
    PendulumSwing,
    SwingTargets,
)
from wbl_mujoco.control.references import (
    CoMReference,
    FrameReference,
    SupportSet,
    TaskReferences,
)
from wbl_mujoco.control.step_plan import min_jerk
from wbl_mujoco.control.walk_tuning import (
    ARM_POSTURE_WEIGHTS,
    BLEND_S,
    HEEL_OFF_DROP,
    PUSH_HAND_TAIL,
    PUSH_HAND_WEIGHT,
    PUSH_TORSO_LEAD,
    PUSH_TORSO_TAIL,
    PUSH_TORSO_WEIGHT,
    SETTLE_S,
    STOP_COM_HEIGHT,
    STOP_CORNER_FMIN,
    STOP_FOOT_WEIGHT,
    STOP_PELVIS_GAINS,
    SWING_HAND,
    SWING_MAX_S,
    SWING_TIMES,
    TOE_DOWN_CLIMB,
    TOE_DOWN_SHARE,
    WALK_GAINS,
    WALK_PARAMS,
    YAW_IK_COST,
    YAW_JOINTS,
    YAW_POSTURE_WEIGHT,
)
from wbl_mujoco.monitor.base import Violation
from wbl_mujoco.monitor.contacts import ContactReader, ContactState
from wbl_mujoco.monitor.physical import ContactMonitor, FallMonitor, GoalMonitor
from wbl_mujoco.monitor.relation import (
    RelationMonitor,
    StepMeasurement,
    contact_set_matches,
    expected_contacts,
)
from wbl_mujoco.phase_space import (
    KeyframeGrid,
    Plan,
    PlannerParams,
    Reference,
    StepCommand,
)
from wbl_mujoco.phase_space.errors import PlanError
from wbl_mujoco.phase_space.walks import WalkSpan, final_landing, local_commands, plan_walk
from wbl_mujoco.robot.model import FOOT_BODIES, HAND_BODIES, JOINT_NAMES, NV, SIDES
from wbl_mujoco.run.trace import DiscreteStep
from wbl_mujoco.spec.vocabulary import Mode
from wbl_mujoco.world.scenario import Tread
from wbl_mujoco.world.scene import ROBOT_PREFIX, Scene
from wbl_mujoco.world.sensing import SensedStep, TerrainSensor

SWITCH_WINDOW = 0.06
"""Half width [s] (plan time) of the window around a planned contact switch in which the
contact set is not judged (a touchdown or lift-off takes a few ticks)."""

def _capsule_box(m: mujoco.MjModel, g: int) -> tuple[float, float, float]:
    """Half extents [m] along the world axes of the bounding box of static capsule ``g``
    (axis a = the geom's z axis, half length h, radius r: |a_i| h + r)."""
    rot = np.zeros(9)
    mujoco.mju_quat2Mat(rot, m.geom_quat[g])
    axis = np.abs(rot.reshape(3, 3)[:, 2])
    radius, half = float(m.geom_size[g][0]), float(m.geom_size[g][1])
    ext = axis * half + radius
    return (float(ext[0]), float(ext[1]), float(ext[2]))


def scene_obstacles(scene: Scene) -> tuple[BoxObstacle, ...]:
    """The scene's tread boxes, handrails and rail posts (capsules, as their bounding boxes) as
    IK obstacles: the hands and forearms keep clear of the treads; the rails and posts are push
    surfaces (:attr:`BoxObstacle.hands` False): the forearms keep clear of them, a hand only
    when it has no planned push near (the hands push on the rails in MMCM steps,
    :mod:`~wbl_mujoco.control.hand_push`; :meth:`ReferenceIK.exempt_hand`)."""
    out = []
    m = scene.model
    for g in range(m.ngeom):
        name = m.geom(g).name
        if name.startswith("tread_") and m.geom_type[g] == mujoco.mjtGeom.mjGEOM_BOX:
            out.append(BoxObstacle(name, tuple(m.geom_pos[g]), tuple(m.geom_size[g])))
        elif (name.startswith(("rail_left_", "rail_right_", "rail_post_"))
              and m.geom_type[g] == mujoco.mjtGeom.mjGEOM_CAPSULE):
            out.append(BoxObstacle(name, tuple(m.geom_pos[g]), _capsule_box(m, g),
                                   hands=False))
    return tuple(out)


def _blend(a: Reference, b: Reference, w: float) -> Reference:
    """(1 - w) a + w b for the continuous fields; contacts, mode and step from b."""
    def mix(x: np.ndarray, y: np.ndarray) -> np.ndarray:
        return x + w * (y - x)

    return b._replace(com_pos=mix(a.com_pos, b.com_pos), com_vel=mix(a.com_vel, b.com_vel),
                      com_acc=mix(a.com_acc, b.com_acc), foot_pos=mix(a.foot_pos, b.foot_pos),
                      foot_vel=mix(a.foot_vel, b.foot_vel), hand_pos=mix(a.hand_pos, b.hand_pos),
                      hand_vel=mix(a.hand_vel, b.hand_vel))


def _xyz(v: np.ndarray) -> tuple[float, float, float]:
    return (float(v[0]), float(v[1]), float(v[2]))


class _StepTracker:
    """Accumulates the measurements of the current step (global index k)."""

    def __init__(self, k: int, t: float, stance: np.ndarray, sensed: SensedStep | None,
                 planned: tuple[float, float], landing_foot: int, swing: bool = False) -> None:
        self.k = k
        self.t_start = t
        self.stance = stance.copy()
        self.sensed = sensed
        self.planned = planned  # (apex velocity [m/s], step length [m]) of the plan
        self.landing_foot = landing_foot
        self.swing = swing  # a PM step: its keyframe comes from the swing's measurement
        self.apex: float | None = None
        self.mismatch = 0.0
        self.seen: frozenset[str] = frozenset()
        self.modes: set[Mode] = set()


class ScenarioDriver:
    """Plans step commands on a scene and walks them in closed loop.

    Args:
        scene: the compiled scenario world (robot under ``robot/``).
        commands: one :class:`StepCommand` per step.
        grid: the keyframe grid (cells of the relation monitor).
        params: planner parameters (default :data:`WALK_PARAMS`: the CoM height
            :data:`WALK_COM_HEIGHT`, the rolling CoP :data:`WALK_COP_ROLL`).
        gains: controller gains (default :data:`WALK_GAINS`).
        clock: the plan clock factory (default :class:`RealTimeClock`; :class:`TimeShiftClock`
            is the phase-progress alternative); a fresh clock per run.
        switch_window: see :data:`SWITCH_WINDOW`.
        touchdown_gate: switch contacts on measured touchdown (:class:`TouchdownGate`).
        regularise_yaw: see :data:`YAW_POSTURE_WEIGHT`, :data:`YAW_IK_COST`.
        regularise_arms: see :data:`ARM_POSTURE_WEIGHTS`.
        stop_height: CoM height of the final stop (:data:`STOP_COM_HEIGHT`), None: the plan's.
        hook: the executive (:class:`StepHook`); its :class:`Replan` replaces the plan during
            the run (only with the real-time plan clock: τ = t).
        waits: SLM waits of the first plan (see :func:`plan_steps`).
        plan_treads: the treads the planner plans on (default the scene's; a baseline that
            does not know of the cracks plans on treads without them).
        grasp_enabled: the PM grasp constraint (False: the test that shows the crack run
            falls without it).
        foot_placement: the swing foot's lateral landing follows the CoM's lateral error
            (:class:`LateralPlacement`); False (default): the plan's footholds. Off by default:
            with the walking gains' lateral CoM feedback limit it failed the fixed-command
            human_flat run to the end in 3 of 4 hash seeds (an upper arm on the left rail,
            CoM RMS 12 cm), while either one alone passes; over random_50 draws 0-15 the runs
            reach 99 steps with both, 82 with the limit alone, 87 with the placement alone.
    """

    def __init__(
        self,
        scene: Scene,
        commands: Sequence[StepCommand],
        grid: KeyframeGrid | None = None,
        params: PlannerParams | None = None,
        gains: ControllerGains | None = None,
        clock: Callable[[Plan], PlanClock] | None = None,
        switch_window: float = SWITCH_WINDOW,
        touchdown_gate: bool = True,
        regularise_yaw: bool = True,
        regularise_arms: bool = True,
        stop_height: float | None = STOP_COM_HEIGHT,
        hook: StepHook | None = None,
        waits: Mapping[int, float] | None = None,
        plan_treads: Sequence[Tread] | None = None,
        grasp_enabled: bool = True,
        foot_placement: bool = False,
    ) -> None:
        if scene.handles and not _has_grasp_model(scene):
            scene = grasp_model(scene)
        self.scene = scene
        self.commands = tuple(commands)
        self.grid = grid or KeyframeGrid(3)
        self.params = params or WALK_PARAMS
        self.plan_treads = tuple(plan_treads or scene.scenario.treads)
        self.waits = dict(waits or {})
        self.grasp_enabled = grasp_enabled
        self.placement = (LateralPlacement(self.params.com_height) if foot_placement
                          else None)
        self._landed: tuple[int, tuple[float, float]] | None = None  # (k0, soles' x)
        self.walk, self.plan = self._plan_walk(0)
        self.stop_height = stop_height
        self.stop_posture = (StopPosture(self.plan, stop_height) if stop_height is not None
                             else None)
        self.hook = hook
        self._blend: tuple[Plan, float] | None = None
        self.model = scene.model
        self.controller = WholeBodyController(self.model, ROBOT_PREFIX, gains or WALK_GAINS,
                                              obstacles=scene_obstacles(scene))
        self._walk_gains = self.controller.gains
        self._posture_weight = np.full(len(JOINT_NAMES), self.controller.gains.posture_weight)
        self._arm_weight = self._posture_weight.copy()
        if regularise_yaw:
            self._regularise_yaw()
        if regularise_arms:
            for j, name in enumerate(JOINT_NAMES):
                for joint, w in ARM_POSTURE_WEIGHTS.items():
                    if name in (f"{side}_{joint}" for side in SIDES):
                        self._arm_weight[j] = w
        self._arm_free: tuple[bool, bool] | None = None
        self._push_weights = False  # _gate_hands has set push-window weights
        self._set_arm_weights((True, True))
        self.touchdown_gate = touchdown_gate
        self.make_clock = clock or RealTimeClock
        self.switch_window = switch_window
        self.data = mujoco.MjData(self.model)
        self.hand_box = HandBox.from_model(self.model, ROBOT_PREFIX)
        self._plan_changed()
        self.standing_height = self._standing_height()
        self._stop_firm = False
        self._stop_pressed = False
        self.t0 = 0.0  # simulation time [s] at which the current walk's plan clock started
        self._k_now = 0
        self.swing: PendulumSwing | None = None
        self._released = False
        self._next: tuple[WalkSpan, Plan] | None = None
        self._grasp: GraspManager | None = None
        self.violations: list[Violation] = []
        self.records: list[StepRecord] = []
        self.last_reference: Reference | None = None
        self.last_info: ControlInfo | None = None
        self.last_com_velocity: np.ndarray | None = None
        self.last_contacts: ContactState | None = None

    @property
    def k0(self) -> int:
        """Global index of the current walk's first step (:class:`WalkSpan`)."""
        return self.walk.k0

    def global_step(self, k_local: int) -> int:
        """The global step of the current walk's step ``k_local`` (its final stop before a
        swing belongs to the PM step)."""
        return self.walk.k0 + k_local

    def _plan_walk(self, k0: int, pinned: Mapping[int, float] | None = None,
                   soft_cells: bool = False, landed: tuple[float, float] | None = None
                   ) -> tuple[WalkSpan, Plan]:
        """The walk from step ``k0`` (:func:`~wbl_mujoco.phase_space.walks.plan_walk`); a walk
        after a swing from where its feet landed (``landed``, or once it has started the
        landing it was planned from: a replan keeps the start of the walk under way)."""
        if landed is None and self._landed is not None and self._landed[0] == k0:
            landed = self._landed[1]
        return plan_walk(self.commands, k0, self.plan_treads, self.grid, self.params,
                         self.waits, pinned, soft_cells, landed)

    def _plan_changed(self) -> None:
        """Derived state of a new plan: the stop posture, the switch times, the pushes."""
        if self.stop_height is not None:
            self.stop_posture = StopPosture(self.plan, self.stop_height)
        self._switches = np.array(sorted({c.t0 for c in self.plan.contact_schedule}
                                         | {c.t1 for c in self.plan.contact_schedule}))
        self.push_gate = HandPushGate(push_contacts(self.plan), self.hand_box)

    def __repr__(self) -> str:
        return f"ScenarioDriver({self.scene.scenario.name!r}, {self.plan!r})"

    def _regularise_yaw(self) -> None:
        ctl = self.controller
        for name in YAW_JOINTS:
            self._posture_weight[JOINT_NAMES.index(name)] = YAW_POSTURE_WEIGHT
        ik_model = ctl.ik.model
        cost = np.full(ik_model.nv, 0.1)
        for name in YAW_JOINTS:
            cost[ik_model.joint(name).dofadr[0]] = YAW_IK_COST
        ctl.ik.posture_task.set_cost(cost)

    def _set_arm_weights(self, free: tuple[bool, bool]) -> None:
        """QP posture weights: :data:`ARM_POSTURE_WEIGHTS` on the arm of each free hand, the
        walking posture weight on an arm around its planned push (its hand task leads there,
        :data:`PUSH_HAND_WEIGHT`)."""
        if free == self._arm_free:
            return
        self._arm_free = free
        weight = self._posture_weight.copy()
        for i, side in enumerate(SIDES):
            if free[i]:
                arm = [j for j, n in enumerate(JOINT_NAMES) if n.startswith(f"{side}_")
                       and n.removeprefix(f"{side}_") in ARM_POSTURE_WEIGHTS]
                weight[arm] = self._arm_weight[arm]
        self.controller.posture_task.set_weight(weight)

    def _standing_height(self) -> float:
        """Pelvis height above the soles at the ``home`` keyframe [m]."""
        d = mujoco.MjData(self.model)
        self.scene.reset(d)
        idx = self.controller.index
        sole_z = float(np.mean(d.site_xpos[idx.sole_sites][:, 2]))
        return float(d.xpos[idx.root_body][2]) - sole_z

    def initial_state(self) -> mujoco.MjData:
        """Reset ``self.data`` to the plan's first instant (the only qpos write), at rest."""
        m, d, ctl = self.model, self.data, self.controller
        self.scene.reset(d)
        ref = self.plan.initial_state
        feet = tuple((np.asarray(p, dtype=float), np.eye(3)) for p in ref.foot_pos)
        refs = TaskReferences(com=CoMReference(ref.com_pos))
        q = ctl.ik.solve_static(refs, (feet[0], feet[1]))
        ctl.state_map.to_data(q, np.zeros(NV), d)  # the initial state, at rest
        mujoco.mj_forward(m, d)
        ctl.reset(d)
        return d

    @property
    def current_step(self) -> int:
        """Global index of the step being walked (len(commands): the final stop)."""
        return self._k_now

    def run(self, duration: float | None = None, stop_on_fall: bool = True,
            on_tick: TickHook | None = None, settle: float = SETTLE_S) -> DriveResult:
        """Walk the plan; ``duration`` [s] of simulated time (default: until the last walk's
        plan clock has reached its end and the robot has held the final reference ``settle``
        [s] more, at most 1.5 times each walk's plan length, :data:`SWING_MAX_S` per swing)."""
        m, ctl = self.model, self.controller
        d = self.initial_state()
        self._stop_firm = self._stop_pressed = True
        self._stop_gains(0.0, 0)
        idx = ctl.index
        dt = float(m.opt.timestep)
        replans: list[tuple[float, str]] = []
        self.clock = self.make_clock(self.plan)
        self.t0 = 0.0
        self._touchdown = TouchdownGate()
        if self.placement is not None:
            self.placement.reset()
        self._k_now = 0
        touching = (True, True)
        hand_touching = (False, False)
        reader = ContactReader(m, idx)
        rail_normal = (np.zeros(3), np.zeros(3))  # per hand, ContactReader.surface_normal's
        fall = FallMonitor(idx, self.scene.scenario.treads, self.standing_height)
        contact = ContactMonitor()
        relation = RelationMonitor(self.grid)
        sensor = TerrainSensor(m)
        humans = self.scene.human_driver()
        self._grasp = (GraspManager(m, self.scene.handles, idx) if self.scene.handles
                       else None)
        # live views for readers (recorders) during the run; monitors only append
        violations: list[Violation] = []
        records: list[StepRecord] = []
        self.violations, self.records = violations, records
        err2 = 0.0
        err_max = 0.0
        ticks = 0
        fell = False
        tracker: _StepTracker | None = None
        tau = 0.0
        settled = 0.0
        t_wall = time.perf_counter()

        def t_limit() -> float:
            if duration is not None:
                return duration
            if self.swing is not None:
                return self._swing_t0 + SWING_MAX_S
            return self.t0 + 1.5 * self.plan.t_end + settle

        while float(d.time) < t_limit() - 0.5 * dt:
            swing = self.swing
            if swing is None:
                tau = self.clock.time
                ref = self._sample(tau)
                if self.hook is not None:
                    new_plan = self.hook.update(self.global_step(ref.k), d, tau, self.plan,
                                                self.k0)
                    if new_plan is not None:
                        self._replan(new_plan, tau)
                        replans.append((float(d.time), new_plan.reason))
                        ref = self._sample(tau)
                k = self.global_step(ref.k)
                ctrl_ref, next_ref = ref, self._sample(tau + 1e-3)
                if self.placement is not None and self.last_info is not None:
                    feet_y = d.site_xpos[idx.sole_sites][:, 1]
                    self.placement.update(self.plan, tau, ref, self.last_info.com,
                                          self.last_com_velocity, (feet_y[0], feet_y[1]))
                    ctrl_ref = self.placement.apply(ref, self.plan)
                    next_ref = self.placement.apply(next_ref, self.plan)
                if tracker is None or k != tracker.k:
                    if tracker is not None:
                        records.append(self._close(tracker, d, relation, violations))
                    tracker = (self._open(k, ref.k, d, sensor) if k < len(self.commands)
                               else None)
                phase = phase_from_reference(ctrl_ref, next_ref=next_ref)
                support, refs = self._gate(self._touchdown, ctrl_ref, phase.support,
                                           phase.references, touching, dt)
                support, refs = self._gate_hands(tau, support, refs, hand_touching, dt)
                self._stop_gains(tau, ref.k)
                ctl.allow_heel_off(self._heel_off_feet(ref.k))
                ctl.allow_toe_down(self._toe_down_feet(tau))
            else:
                k = self._k_now
                if self.hook is not None:
                    new_plan = self.hook.update(k, d, float(d.time), self.plan, self.k0)
                    if new_plan is not None:
                        self._replan(new_plan, tau)
                        replans.append((float(d.time), new_plan.reason))
                support, refs = swing.references(d)
                ctl.allow_heel_off((False, False))
                ctl.allow_toe_down((False, False))
                if swing.released and not self._released:
                    # on both feet with the walking gains (the swing applied them): the
                    # driver's own arm and pelvis weights on top
                    self._released = True
                    self._set_arm_weights((True, True))
                    self._stop_firm = False  # the walking pelvis and foot gains are on
                    # the stop's corner floor stays on until the walk's first stop ends
                    self._stop_pressed = False
            self._k_now = k
            ctl.set_support(support)
            ctl.set_references(refs)
            info = ctl.step(d)
            com_vel = ctl.kin.com_velocity()
            self.last_info, self.last_com_velocity = info, com_vel
            if swing is None:
                self.last_reference = ref
            humans.update(d, float(d.xpos[idx.root_body][0]))
            mujoco.mj_step(m, d)
            ticks += 1
            e = float(np.linalg.norm(info.com - info.com_ref))
            err2 += e * e
            err_max = max(err_max, e)
            if swing is None:
                self.clock.advance(dt, info.com, com_vel, ref)
            else:
                swing.observe(d, info.tau)
            contacts = reader.read(d)
            self.last_contacts = contacts
            touching = (FOOT_BODIES[0] in contacts.limbs, FOOT_BODIES[1] in contacts.limbs)
            hand_touching = ((HAND_BODIES[0], "rail") in contacts.pairs,
                             (HAND_BODIES[1], "rail") in contacts.pairs)
            for i, on in enumerate(hand_touching):  # the rail's surface where the hand is
                ctl.set_push_normal(i, reader.surface_normal(d, HAND_BODIES[i], "rail",
                                                             rail_normal[i]) if on else None)
            step_k = k if tracker is not None else len(self.commands)
            hanging = swing is not None and swing.held
            new = fall.observe(step_k, float(d.time), d, contacts, hanging=hanging)
            new += contact.observe(step_k, float(d.time), contacts)
            violations += new
            if tracker is not None:
                if swing is None:
                    self._observe_step(tracker, ref, info.com, com_vel, contacts, dt, tau)
                else:
                    self._observe_swing(tracker, swing, contacts, dt)
            if on_tick is not None:
                on_tick(d, tau)
            if any(v.monitor == "fall" for v in new):
                fell = True
                if stop_on_fall:
                    break
            if swing is None:
                if self.walk.swing_after:
                    if tau >= self.plan.t_end:
                        self._start_swing(d)
                elif duration is None and tau >= self.plan.t_end:
                    settled += dt
                    if settled >= settle:
                        break
            elif swing.done:
                if tracker is not None:
                    records.append(self._close(tracker, d, relation, violations))
                tracker = None
                if self._next is None:  # the last step was a swing: the robot stands
                    self._k_now = len(self.commands)
                    break
                self._end_swing(d)
        wall = time.perf_counter() - t_wall
        if tracker is not None:  # a step cut short by a fall is judged as far as it went
            records.append(self._close(tracker, d, relation, violations))
        if not fell:
            sole_x = [float(d.site_xpos[s][0]) for s in idx.sole_sites]
            violations += GoalMonitor(self.scene.scenario.treads).observe(
                len(self.commands), float(d.time), sole_x)
        return DriveResult(
            scenario=self.scene.scenario.name, steps=tuple(records),
            violations=tuple(violations), com_rms=math.sqrt(err2 / max(ticks, 1)),
            com_max=err_max, qp_failures=ctl.qp_failures, ik_failures=ctl.ik.failures,
            sim_s=ticks * dt, wall_s=wall, plan_t_end=self.t0 + self.plan.t_end,
            plan_time=self.t0 + tau, fell=fell, replans=tuple(replans),
        )

    def _open(self, k: int, k_local: int, d: mujoco.MjData,
              sensor: TerrainSensor) -> _StepTracker:
        """Start measuring global step k (the walk's step ``k_local``; past the walk's last
        step, the final stop before a swing: the PM step k)."""
        idx = self.controller.index
        steps = self.plan.steps
        if k_local < len(steps):
            ps = steps[k_local]
            stance_foot, planned, swing = ps.stance, (ps.apex_velocity, ps.step_length), False
        else:  # the swing starts from the foot that landed last at the gap's edge
            stance_foot = 1 - steps[-1].stance
            planned, swing = self.grid.value(self.commands[k].q), True
        stance = d.site_xpos[idx.sole_sites[stance_foot]]
        sensed = sensor.sense(d, float(stance[0]), float(stance[2]))
        return _StepTracker(k, float(d.time), stance, sensed, planned, 1 - stance_foot, swing)

    def _start_swing(self, d: mujoco.MjData) -> None:
        """The walk to the gap's edge has come to rest: hand the PM step to the swing."""
        ctl = self.controller
        k = self.walk.k1
        cmd = self.commands[k]
        treads = self.plan_treads
        before, gap, after = (treads[cmd.from_tread], treads[cmd.from_tread + 1],
                              treads[cmd.to_tread])
        handle = next((h for h in self.scene.handles if h.tread == gap.index), None)
        if handle is None or self._grasp is None:
            raise PlanError(f"step {k}: no ceiling handle over tread {gap.index} to swing on")
        if k + 1 < len(self.commands):  # land where the next walk starts, at rest there
            self._next = nxt = self._plan_walk(k + 1)
            init = nxt[1].initial_state
            landing = np.array(init.foot_pos, dtype=np.float64)
            com_rest: np.ndarray | None = np.array(init.com_pos, dtype=np.float64)
        else:  # a swing onto the last tread: land and stand
            self._next = None
            landing = np.array(final_landing(after), dtype=np.float64)
            com_rest = None
        targets = SwingTargets(
            pivot=np.asarray(handle.pos, dtype=np.float64), handle=gap.index,
            landing=landing, com_rest=com_rest, gap=(gap.x_start, gap.x_end),
            floor=max(before.height, after.height),
            apex_velocity=float(self.grid.value(cmd.q)[0]))
        self._arm_free = None  # the walking arm weights come back at the release
        self._released = False
        self.swing = PendulumSwing(ctl, self._grasp if self.grasp_enabled else None,
                                   SWING_HAND, targets, self.model, SWING_TIMES,
                                   landed_gains=self._walk_gains)
        self.swing.begin(d)
        self._swing_t0 = float(d.time)

    def _end_swing(self, d: mujoco.MjData) -> None:
        """The swing has come to rest on the far tread: the next walk starts from there,
        planned again from where the feet came down (the swing lands them within 1-2 cm of
        the planned landing; a first step planned to its cell's bound from the planned
        landing measured 0.652 m for [0.55, 0.65] on ``random_50`` draw 5), or, when no plan
        fits that stance, from the planned landing."""
        assert self._next is not None
        span, plan = self._next
        sole_x = d.site_xpos[self.controller.index.sole_sites][:, 0]
        landed = (float(sole_x[0]), float(sole_x[1]))
        try:
            span, plan = self._plan_walk(span.k0, landed=landed)
            self._landed = (span.k0, landed)
        except PlanError:
            if local_commands(self.commands, span) != tuple(st.command for st in plan.steps):
                # replanned while hanging
                span, plan = self._plan_walk(span.k0)
        self.swing, self._next = None, None
        self.walk, self.plan = span, plan
        if self.placement is not None:  # the new walk is planned from where the feet landed
            self.placement.reset()
        self._plan_changed()
        self._blend = None
        self.t0 = float(d.time)
        self.clock = self.make_clock(plan)
        self._touchdown = TouchdownGate()

    def _replan(self, replan: Replan, tau: float) -> None:
        """Replace the plan by one for ``replan``'s commands; the references blend from the
        old plan into the new one over :data:`BLEND_S` from plan time τ. While the robot
        hangs, only the commands change (the next walk is planned at the landing).

        The new plan keeps the footholds already planted and the landing of the step under
        way; failing that (a new stop with no room on the tread), the planted ones only;
        failing that, the same two with step lengths that may leave their keyframe cells
        (``soft_cells``: the relation monitor then reports the step; a plan that moved a
        planted foothold moved the CoM's plan off the foot that stands there: on
        ``random_50`` draw 4 a second stop moved the stance foothold of step 0 11 cm back
        under way, and the robot fell in step 1; with the planted footholds and the landing
        kept it walks 20 steps); failing that, none. A landing moved under a foot in the air
        lands short of it: on ``random_50`` draw 1 a stop for a human replanned step 0's
        landing 4 cm back at 0.7 s (the step's length then 1 cm inside its cell) and the foot
        landed 3.3 cm short of that (measured length 0.427 m, cell [0.45, 0.55])."""
        if not isinstance(self.clock, RealTimeClock):
            raise TypeError("replanning needs the real-time plan clock")
        self.commands = tuple(replan.commands)
        self.waits = dict(replan.waits)
        if self.swing is not None:
            return
        old = self.plan
        # the footholds already planted (steps up to the current one) stay where they are,
        # and so, where the new moves allow it, does the landing of the step under way
        k_now = old.sample(tau).k
        n = len(old.steps)
        planted = {j: float(old.steps[j].foothold[0]) for j in range(min(k_now + 1, n))}
        if k_now >= n:  # in the final stop: the last step's foot has landed too
            planted[n] = float(old.steps[-1].landing[0])
        aiming = dict(planted)
        if k_now < len(old.steps):
            aiming[k_now + 1] = float(old.steps[k_now].landing[0])
        for pinned, soft in ((aiming, False), (planted, False), (aiming, True),
                             (planted, True)):
            try:
                self.walk, self.plan = self._plan_walk(self.k0, pinned, soft)
                break
            except PlanError:
                continue
        else:  # the new moves need the planted footholds elsewhere: let them move
            self.walk, self.plan = self._plan_walk(self.k0)
        self._plan_changed()
        self._blend = (old, tau)

    def _stop_gains(self, tau: float, k: int) -> None:
        """From the closing swing of the final stop on and, in a stop inside the walk, from
        its closing swing until its relaunch (:meth:`StopPosture.firm`): level the pelvis
        firmly (:data:`STOP_PELVIS_GAINS`) and track the closing foot closely
        (:data:`STOP_FOOT_WEIGHT`); the walking gains elsewhere. Press every sole corner with
        at least :data:`STOP_CORNER_FMIN` over the whole of a stop inside the walk and from
        the final stop's closing swing on (:meth:`StopPosture.pressed`); after a swing that
        floor stays on until the walk's first stop ends (measured: with the walking floor
        there ``paper_fig6`` fails 1 of 8 perturbed starts, an arm on the rail in step 7)."""
        sp = self.stop_posture
        stop = sp is not None and sp.firm(tau, k)
        pressed = sp is not None and sp.pressed(tau, k)
        ctl = self.controller
        if pressed != self._stop_pressed:
            self._stop_pressed = pressed
            ctl.corner_fmin = STOP_CORNER_FMIN if pressed else None
        if stop == self._stop_firm:
            return
        self._stop_firm = stop
        g = ctl.gains
        w, kp, kd = STOP_PELVIS_GAINS if stop else (g.pelvis_weight, g.pelvis_kp, g.pelvis_kd)
        ctl.pelvis_task.set_weight(w)
        ctl.pelvis_task.set_gains(kp, kd)
        for task in ctl.foot_tasks:
            task.set_weight(STOP_FOOT_WEIGHT if stop else g.foot_weight)

    def _heel_off_feet(self, k_local: int) -> tuple[bool, bool]:
        """The stance foot of walk step ``k_local`` may lift its heel when the step goes down
        (its landing :data:`HEEL_OFF_DROP` or more below the foothold): at this walking height
        a flat trailing foot left above the next foothold runs into its dorsiflexion limit
        (:mod:`~wbl_mujoco.control.heel_off`). On the level the heel stays down: there a
        heel-off just before the other foot's touchdown cost 7 QP fallbacks in human_flat."""
        steps = self.plan.steps
        if not 0 <= k_local < len(steps):
            return (False, False)
        st = steps[k_local]
        down = st.landing[2] < st.foothold[2] - HEEL_OFF_DROP
        return (down and st.stance == 0, down and st.stance == 1)

    def _toe_down_feet(self, tau: float) -> tuple[bool, bool]:
        """The feet whose swing at plan time τ climbs (lands :data:`TOE_DOWN_CLIMB` or more
        above its lift-off) and is within its first :data:`TOE_DOWN_SHARE`, outside a stop's
        closing swing: they may pitch toe-down at their ankle's dorsiflexion limit
        (:mod:`~wbl_mujoco.control.swing_pitch`)."""
        if self._stop_firm:
            return (False, False)
        out = [False, False]
        for f in (0, 1):
            sw = self.plan.foot_swing(f, tau)
            if sw is not None and sw.p1[2] > sw.p0[2] + TOE_DOWN_CLIMB:
                out[f] = (tau - sw.t0) < TOE_DOWN_SHARE * (sw.t1 - sw.t0)
        return (out[0], out[1])

    def _sample(self, tau: float) -> Reference:
        ref = self.plan.sample(tau)
        if self._blend is not None:
            old, t0 = self._blend
            w = (tau - t0) / BLEND_S
            if w >= 1.0:
                self._blend = None
            else:
                ref = _blend(old.sample(tau), ref, min_jerk(max(w, 0.0))[0])
        return ref if self.stop_posture is None else self.stop_posture.shape(ref)

    def _gate(self, gate: TouchdownGate, ref: Reference, support: SupportSet,
              refs: TaskReferences, touching: tuple[bool, bool], dt: float
              ) -> tuple[SupportSet, TaskReferences]:
        """Apply the :class:`TouchdownGate`: a planned touchdown not yet measured keeps the
        foot swinging down onto its foothold."""
        if not self.touchdown_gate:
            return support, refs
        feet_in, waits = gate.gate(support.feet, self.controller.support.feet, touching, dt)
        if feet_in == support.feet or not (any(feet_in) or any(support.hands)):
            return support, refs
        feet = list(refs.feet)
        for i, wait in enumerate(waits):
            if not math.isnan(wait):
                pos = np.array(ref.foot_pos[i], dtype=float)
                pos[2] -= gate.descent * wait
                vel = np.zeros(6)
                vel[2] = -gate.descent
                feet[i] = FrameReference(pos, np.eye(3), vel)
        refs = dataclasses.replace(refs, feet=(feet[0], feet[1]))
        support = dataclasses.replace(support, left_foot=feet_in[0], right_foot=feet_in[1])
        return support, refs

    def _gate_hands(self, tau: float, support: SupportSet, refs: TaskReferences,
                    touching: tuple[bool, bool], dt: float
                    ) -> tuple[SupportSet, TaskReferences]:
        """Planned hand pushes (MMCM, :class:`HandPushGate`): a push is unilateral about its
        normal and joins the support when MuJoCo reports the hand on a rail (with the touchdown
        gate; without it, on the plan's clock); the free hand's reference approaches and leaves
        a push from above. Other hand contacts (the PM grasp) pass unchanged."""
        pg = self.push_gate
        ctl = self.controller
        if not pg.pushes:
            if self._push_weights:  # a replan dropped the push they were set for
                ctl.torso_task.set_weight(ctl.gains.torso_weight)
                self._set_arm_weights((True, True))
                for i in range(2):
                    ctl.ik.exempt_hand(i, False)
                    ctl.hand_tasks[i].set_weight(ctl.gains.hand_weight)
                self._push_weights = False
            return support, refs
        self._push_weights = True  # the weights below follow the pushes from here on
        flags, normals, hands = list(support.hands), list(support.hand_normals), list(refs.hands)
        near = [pg.near(i, tau, after=PUSH_HAND_TAIL) for i in range(2)]
        firm = any(pg.near(i, tau, PUSH_TORSO_LEAD, PUSH_TORSO_TAIL) for i in range(2))
        ctl.torso_task.set_weight(PUSH_TORSO_WEIGHT if firm else ctl.gains.torso_weight)
        self._set_arm_weights((not near[0], not near[1]))
        for i in range(2):
            ctl.ik.exempt_hand(i, near[i])
            ctl.hand_tasks[i].set_weight(PUSH_HAND_WEIGHT if near[i] else ctl.gains.hand_weight)
            rot = self.data.xmat[ctl.index.hand_bodies[i]].reshape(3, 3)
            push = pg.push_at(i, tau) if flags[i] else None
            if push is not None:
                active = ctl.support.hands[i] and ctl.support.hand_normals[i] == push.normal
                joined, target = pg.gate(push, active, touching[i] or not self.touchdown_gate,
                                         rot, dt)
                normals[i] = push.normal
                if not joined:
                    flags[i] = False
                    hands[i] = target
            else:
                pg.release(i)
                if hands[i] is not None:
                    hands[i] = pg.shape(i, tau, hands[i], rot, refs.com.position,
                                        refs.com.velocity)
        if not any(support.feet) and not any(flags):  # no limb left: join on the clock
            flags = list(support.hands)
        normals = [n if f else None for f, n in zip(flags, normals, strict=True)]
        support = dataclasses.replace(support, left_hand=flags[0], right_hand=flags[1],
                                      hand_normals=(normals[0], normals[1]))
        refs = dataclasses.replace(refs, hands=(hands[0], hands[1]))
        return support, refs

    def _observe_step(self, tr: _StepTracker, ref: Reference, com: np.ndarray,
                      com_vel: np.ndarray, contacts: ContactState, dt: float,
                      tau: float) -> None:
        if tr.swing:  # the walk to the gap's edge: the PM mode controller's approach
            tr.modes.add(Mode.PM)
            return
        if tr.apex is None and com[0] >= tr.stance[0]:
            tr.apex = float(com_vel[0])
        tr.modes.add(ref.mode)
        s = self.commands[tr.k].s
        planned = ref.contacts
        body = (sum(planned[:2]), sum(planned[2:])) == expected_contacts(s)
        near = self._switches.size and np.min(np.abs(self._switches - tau)) < self.switch_window
        if body and not near:
            if not contact_set_matches(s, contacts, grasping=False):
                tr.mismatch += dt
                tr.seen = contacts.limbs

    def _observe_swing(self, tr: _StepTracker, swing: PendulumSwing, contacts: ContactState,
                       dt: float) -> None:
        """The PM step's contact set (the hand alone) is judged while the robot hangs,
        ``switch_window`` after the lift-off and until the first planned touchdown may come
        (:data:`~wbl_mujoco.control.pm_swing.TOUCH_AFTER` of the half period)."""
        tr.modes.add(Mode.PM)
        meas, pend = swing.measured, swing.pendulum
        if not swing.hanging or pend is None:
            return
        tau = float(self.data.time) - meas.t_lift
        if self.switch_window <= tau <= TOUCH_AFTER * pend.duration:
            grasping = self._grasp is not None and self._grasp.grasping(SWING_HAND)
            if not contact_set_matches(self.commands[tr.k].s, contacts, grasping=grasping):
                tr.mismatch += dt
                tr.seen = contacts.limbs

    def _close(self, tr: _StepTracker, d: mujoco.MjData, relation: RelationMonitor,
               violations: list[Violation]) -> StepRecord:
        cmd = self.commands[tr.k]
        landing = d.site_xpos[self.controller.index.sole_sites[tr.landing_foot]].copy()
        if tr.swing:
            meas = self.swing.measured if self.swing is not None else None
            apex = meas.apex_velocity if meas is not None else math.nan
            length = meas.flight if meas is not None else math.nan
            apex_v = None if math.isnan(apex) else apex
            length_v = None if math.isnan(length) else length
        else:
            apex_v, length_v = tr.apex, float(landing[0] - tr.stance[0])
        # the sensor sees nothing only past the last tread, never from a step's stance foot
        e_sensed = tr.sensed.e if tr.sensed is not None else cmd.e
        meas_k = StepMeasurement(
            k=tr.k, t_start=tr.t_start, t_end=float(d.time), e_sensed=e_sensed,
            apex_velocity=apex_v, step_length=length_v, contact_mismatch=tr.mismatch,
            contact_seen=tr.seen, modes=frozenset(tr.modes),
        )
        step = DiscreteStep(cmd.k, cmd.e, cmd.q, cmd.s, cmd.p)
        violations += relation.observe(step, meas_k)
        return StepRecord(
            measurement=meas_k, stance_sole=_xyz(tr.stance), landing_sole=_xyz(landing),
            planned_apex_velocity=float(tr.planned[0]),
            planned_step_length=float(tr.planned[1]), to_tread=cmd.to_tread,
        )


def _has_grasp_model(scene: Scene) -> bool:
    """The scene was compiled by :func:`grasp_model` (its hand-handle exclusions)."""
    return any(e.name.startswith("grasp_exclude_") for e in scene.spec.excludes)
