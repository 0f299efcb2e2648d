"""A PM swing on its own: the robot set up standing before the gap of a cracked tread swings
over it on the ceiling handle (:class:`~wbl_mujoco.control.pm_swing.PendulumSwing`, the same
mode controller the scenario driver runs for a PM step), with the fall and contact monitors.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field

import mujoco
import numpy as np
import pinocchio as pin

from wbl_mujoco.control.controller import WholeBodyController
from wbl_mujoco.control.gains import ControllerGains
from wbl_mujoco.control.grasp import GraspEvent, GraspManager, grasp_model, side_index
from wbl_mujoco.control.pm_swing import (
    GRASP_COM_AHEAD,
    GRASP_COM_Y,
    SWING_GAINS,
    TORSO_LEAN,
    Pendulum,
    PendulumSwing,
    SwingTargets,
    SwingTimes,
    grasp_com,
)
from wbl_mujoco.control.references import CoMReference, FrameReference, TaskReferences
from wbl_mujoco.control.walk_tuning import WALK_GAINS
from wbl_mujoco.exceptions import WblError
from wbl_mujoco.monitor.base import Violation
from wbl_mujoco.monitor.contacts import ContactReader
from wbl_mujoco.monitor.physical import ContactMonitor, FallMonitor
from wbl_mujoco.phase_space.walks import FINAL_LANDING_HALF_WIDTH, FINAL_LANDING_MARGIN
from wbl_mujoco.robot.model import NV, SIDES
from wbl_mujoco.world.scenario import Scenario
from wbl_mujoco.world.scene import ROBOT_PREFIX, build_scene

__all__ = ["HandleSwing", "Pendulum", "SwingResult", "SwingTimes", "SWING_GAINS"]



@dataclass
class SwingResult:
    """What :meth:`HandleSwing.run` measured.

    Attributes:
        grasp_events: the grasp closing / opening events.
        violations: monitor reports (FallMonitor, ContactMonitor) in order.
        t_lift, t_touchdown, t_release: phase instants [s] (nan if not reached).
        pendulum: the swing reference (None if the swing never started).
        peak_torque_ratio: per joint, max |tau| / limit over the run (22,).
        peak_arm_torque_ratio: same, over the grasping arm's joints while it held, max.
        com_speed_max: largest measured horizontal CoM speed while hanging [m/s].
        soles_final: (2, 3) sole positions at the end [m].
        min_foot_clearance: lowest sole-corner height above the treads' top while the corner
            is over the gap during the flight [m].
        apex_velocity: CoM x velocity under the handle [m/s]; flight: CoM travel while no
            foot touched [m] (the PM keyframe as measured).
        qp_failures, ik_failures: controller counts.
        wall_s: wall time of the loop [s]; sim_s: simulated time [s].
        log: per tick (t, com (3), com_ref (3), pelvis (3), grasping) rows.
    """

    grasp_events: list[GraspEvent] = field(default_factory=list)
    violations: list[Violation] = field(default_factory=list)
    t_lift: float = math.nan
    t_touchdown: float = math.nan
    t_release: float = math.nan
    pendulum: Pendulum | None = None
    peak_torque_ratio: np.ndarray = field(default_factory=lambda: np.zeros(22))
    peak_arm_torque_ratio: float = 0.0
    com_speed_max: float = 0.0
    soles_final: np.ndarray = field(default_factory=lambda: np.zeros((2, 3)))
    min_foot_clearance: float = math.inf
    apex_velocity: float = math.nan
    flight: float = math.nan
    qp_failures: int = 0
    ik_failures: int = 0
    wall_s: float = 0.0
    sim_s: float = 0.0
    log: np.ndarray = field(default_factory=lambda: np.zeros((0, 11)))

    def clauses(self) -> set[tuple[str, str]]:
        """(monitor, clause) pairs reported."""
        return {(v.monitor, v.clause) for v in self.violations}

    def summary(self) -> str:
        closed = [e for e in self.grasp_events if e.closed]
        d = f"{100 * closed[0].distance:.1f} cm" if closed else "never"
        return (f"grasp at {d}, lift {self.t_lift:.2f} s, touchdown {self.t_touchdown:.2f} s, "
                f"release {self.t_release:.2f} s, arm peak {self.peak_arm_torque_ratio:.2f} of "
                f"limit, CoM speed max {self.com_speed_max:.2f} m/s, soles "
                f"{np.round(self.soles_final[:, 0], 3).tolist()}, clearance "
                f"{self.min_foot_clearance:.3f} m, violations {sorted(self.clauses())}, "
                f"QP failures {self.qp_failures}, wall {self.wall_s:.1f} s")


class HandleSwing:
    r"""The closed-loop PM swing over a cracked tread (module docstring), ready to run.

    Set-up (the only state write): the robot stands on the tread before the gap, soles
    ``stance_margin`` behind its edge, right arm raised toward the handle with the grasp site
    ``start_offset`` from the handle site; the pose comes from ``ctl.ik.solve_static``.

    Why the CoM reference is a rigid pendulum and not the planner's PM step: the planner's PM
    step (``plan_steps`` on ``stair_crack``) grasps the handle at the end of a walking step
    (CoM at 0.6 m/s, 1.7 m/s apex, hanging 0.8 s), and its linear PM keeps the CoM on a line,
    which needs the handle-to-CoM distance to change by about 10 cm during the swing, a one-arm
    pull-up the 60 N m elbow cannot give. From a standing grasp the feasible swing is the
    nonlinear pendulum at (nearly) fixed length: the arm stays straight and carries the load
    mostly in tension. The handle (2.0 m above the tread, 0.3 m beyond its edge) is at the edge
    of the standing reach (arm straight, knees straight, CoM 2 cm behind the toes), so the swing
    starts at rest and its turning point mirrors the start about the handle, with the CoM
    over the far tread's edge. With the arm at full stretch the grasp is a tether: holding on
    after touchdown stops the CoM there. So the feet land at ``times.touchdown`` of the half
    period, while the CoM still moves toward the far tread, the hand lets go ``times.hold``
    later, and the CoM's remaining momentum carries it over the feet (capture).

    Phases (``SwingResult`` times): ``reach`` (double support, hand task to the handle site;
    the grasp closes when within 3 cm), ``settle`` (feet + grasped hand), ``swing`` (grasped
    hand only; feet tucked, a swing foot joins the support when a corner touches), ``hold``
    (feet + hand), ``recover`` (feet; CoM over the feet, torso upright, arm down).

    Args:
        scenario: a scenario with a cracked tread (the first crack is used).
        hand: the grasping hand (0 left, 1 right).
        stance_margin: sole centre to the near tread's edge at the start [m].
        landing_margin: landing sole centre to the far tread's edge [m] (0.15 with the 1.95 m
            handle: the faster swing, 1.08 m/s, carries the CoM past those feet and the robot
            falls forward in the recover; 0.25 captures it).
        start_offset: (3,) initial grasp-site offset from the handle site [m].
        tuck: foot lift at mid-flight above the straight line between the treads [m].
        times: the phase durations.
        landed_gains: task weights from the release on (None: the swing's); the walking ones
            by default, as in the closed loop (with the swing's, the 1.09 m/s landing of the
            1.95 m handle sinks the CoM to 0.87 m and the robot falls forward).
    """

    def __init__(self, scenario: Scenario, hand: int | str = "right",
                 stance_margin: float = 0.13, landing_margin: float = FINAL_LANDING_MARGIN,
                 start_offset: Sequence[float] = (-0.05, 0.0, -0.06),
                 tuck: float = 0.35, times: SwingTimes | None = None,
                 landed_gains: ControllerGains | None = WALK_GAINS) -> None:
        cracks = [t for t in scenario.treads if t.crack]
        if not cracks:
            raise WblError(f"scenario {scenario.name!r}: no cracked tread, nothing to swing over")
        self.crack = cracks[0]
        self.before = scenario.treads[self.crack.index - 1]
        self.after = scenario.treads[self.crack.index + 1]
        self.hand = side_index(hand)
        self.times = times or SwingTimes()
        self.tuck = float(tuck)
        self.landed_gains = landed_gains
        self.scene = grasp_model(build_scene(scenario))
        self.model = self.scene.model
        self.data = mujoco.MjData(self.model)
        self.controller = WholeBodyController(self.model, ROBOT_PREFIX,
                                              SWING_GAINS)
        self.index = self.controller.index
        self.handle = next(h for h in self.scene.handles if h.tread == self.crack.index)
        self.pivot = np.array(self.handle.pos, dtype=np.float64)
        x0 = self.before.x_end - stance_margin
        x1 = self.after.x_start + landing_margin
        self.stance0 = np.array([[x0, 0.09, self.before.height], [x0, -0.09, self.before.height]])
        w = FINAL_LANDING_HALF_WIDTH
        self.stance1 = np.array([[x1, w, self.after.height], [x1, -w, self.after.height]])
        self.start_offset = np.asarray(start_offset, dtype=np.float64)
        self.standing_height = self._standing_height()

    def __repr__(self) -> str:
        return f"HandleSwing(tread={self.crack.index}, hand={SIDES[self.hand]})"

    def _standing_height(self) -> float:
        d = mujoco.MjData(self.model)
        self.scene.reset(d)
        sole_z = float(np.mean(d.site_xpos[self.index.sole_sites][:, 2]))
        return float(d.xpos[self.index.root_body][2]) - sole_z

    def initial_state(self) -> mujoco.MjData:
        """Reset ``self.data`` to the reaching stance (the only qpos write), at rest."""
        m, d, ctl = self.model, self.data, self.controller
        self.scene.reset(d)
        ik = ctl.ik
        ctl.reset(d)
        # the grasping pose's CoM (the reach's CoM target), solved from the home pose
        com_xy = np.r_[self.stance0[0, 0] + GRASP_COM_AHEAD, GRASP_COM_Y]
        self.com_grasp = grasp_com(ctl, m, d, self.hand, self.pivot, self.stance0, com_xy)
        hand_task = ik.hand_tasks[self.hand]
        com_cost = np.array([10.0, 10.0, 0.01])
        feet = tuple((p.copy(), np.eye(3)) for p in self.stance0)
        com = np.r_[com_xy, self.before.height + 1.1]
        hands: list[FrameReference | None] = [None, None]
        hands[self.hand] = FrameReference(self.pivot + self.start_offset)
        refs = TaskReferences(com=CoMReference(com), hands=(hands[0], hands[1]),
                              torso_rotation=pin.utils.rpyToMatrix(0.0, TORSO_LEAN, 0.0))
        hand_task.set_position_cost(50.0)
        ik.com_task.set_cost(com_cost)
        ik.reset(ctl.state_map.from_data(d)[0])
        q = ik.solve_static(refs, (feet[0], feet[1]), iterations=400)
        ik.com_task.set_cost(10.0)
        ctl.state_map.to_data(q, np.zeros(NV), d)  # the initial state, at rest
        mujoco.mj_forward(m, d)
        ctl.reset(d)
        return d


    def run(self, duration: float = 4.5, grasp_enabled: bool = True,
            stop_on_fall: bool = True,
            on_tick: Callable[[float, mujoco.MjData, str], None] | None = None) -> SwingResult:
        """Run the swing closed loop for up to ``duration`` [s] of simulated time.

        ``grasp_enabled=False`` is the control experiment: the grasp equalities never close,
        but the controller follows the same schedule (it believes the hand holds from the end
        of the reach), so the robot is left without support over the gap.
        ``on_tick(t, data, phase_name)`` is called after each ``mj_step``.
        """
        m, ctl, idx = self.model, self.controller, self.index
        d = self.initial_state()
        grasp = GraspManager(m, self.scene.handles, idx)
        targets = SwingTargets(
            pivot=self.pivot, handle=self.handle.tread, landing=self.stance1,
            com_grasp=self.com_grasp, gap=(self.before.x_end, self.after.x_start),
            floor=max(self.before.height, self.after.height))
        swing = PendulumSwing(ctl, grasp if grasp_enabled else None, self.hand, targets, m,
                              self.times, self.tuck, landed_gains=self.landed_gains)
        swing.begin(d)
        reader = ContactReader(m, idx)
        fall = FallMonitor(idx, self.scene.scenario.treads, self.standing_height)
        contact = ContactMonitor()
        res = SwingResult()
        limits = np.asarray(idx.ctrl_high)
        peak = np.zeros(limits.size)
        log = []
        n = int(round(duration / m.opt.timestep))
        t_wall = time.perf_counter()
        for step in range(n):
            support, refs = swing.references(d)
            ctl.set_support(support)
            ctl.set_references(refs)
            info = ctl.step(d)
            mujoco.mj_step(m, d)
            swing.observe(d, info.tau)
            peak = np.maximum(peak, np.abs(info.tau) / limits)
            state = reader.read(d)
            viol = fall.observe(step, float(d.time), d, state, hanging=swing.held)
            viol += contact.observe(step, float(d.time), state)
            res.violations += viol
            log.append([float(d.time), *info.com, *info.com_ref,
                        *d.xpos[idx.root_body], float(swing.held)])
            if on_tick is not None:
                on_tick(float(d.time), d, swing.phase.value)
            if stop_on_fall and any(v.monitor == "fall" or v.clause == "gap" for v in viol):
                break
        meas = swing.measured
        res.wall_s = time.perf_counter() - t_wall
        res.sim_s = float(d.time)
        res.grasp_events = list(grasp.events)
        res.peak_torque_ratio = peak
        res.t_lift, res.t_touchdown, res.t_release = (meas.t_lift, meas.t_touchdown,
                                                      meas.t_release)
        res.pendulum = swing.pendulum
        res.peak_arm_torque_ratio = meas.peak_arm_torque_ratio
        res.com_speed_max = meas.com_speed_max
        res.min_foot_clearance = meas.min_foot_clearance
        res.apex_velocity, res.flight = meas.apex_velocity, meas.flight
        res.soles_final = d.site_xpos[idx.sole_sites].copy()
        res.qp_failures, res.ik_failures = ctl.qp_failures, ctl.ik.failures
        res.log = np.array(log)
        return res
