r"""The PM swing over a cracked tread, on the grasp of :mod:`wbl_mujoco.control.grasp`.

**Swing** (:meth:`HandleSwing.run`): from standing on the tread before the gap, the right
hand reaches the handle, grasps, the feet leave the tread (legs tucked), the body swings
across as a rigid pendulum about the handle, the feet land on the far tread while the hand
still holds, the hand releases and the robot stands. The CoM reference of the swing is the
*nonlinear* pendulum of length :math:`L = \|c_0 - p_h\|`

.. math:: \ddot\theta = -\frac{g}{L}\sin\theta, \quad
          c = p_h + L\,(\sin\theta, 0, -\cos\theta),

started at rest from the CoM at lift-off (see :class:`HandleSwing` for why this, and not the
planner's linear PM, is the reference).
"""

from __future__ import annotations

import dataclasses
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
from wbl_mujoco.control.references import (
    CoMReference,
    FrameReference,
    SupportSet,
    TaskReferences,
)
from wbl_mujoco.control.step_plan import min_jerk
from wbl_mujoco.exceptions import WblError
from wbl_mujoco.monitor.base import Violation
from wbl_mujoco.monitor.contacts import ContactReader
from wbl_mujoco.monitor.physical import ContactMonitor, FallMonitor
from wbl_mujoco.phase_space.geometry import GRAVITY
from wbl_mujoco.robot.model import JOINT_NAMES, NV, SIDES
from wbl_mujoco.world.scenario import Scenario
from wbl_mujoco.world.scene import ROBOT_PREFIX, build_scene

HOLD_BEHIND = 0.0  # [m] hold phase: CoM target this far behind the landing soles' centre
LANDING_HALF_WIDTH = 0.15  # [m] landing soles at y = +-this (wider than the 0.09 stance)
ARM_DOWN_Y, ARM_DOWN_Z = 0.25, 0.80  # [m] released hand's final spot beside the hip (tread up)
LANDING_SINK = 0.02  # [m] the swing feet aim this far below the far tread's top (touch for sure)


@dataclass(frozen=True)
class Pendulum:
    r"""The rigid pendulum of the CoM about the handle, sampled at ``dt`` [s] (RK4).

    :math:`\theta` is the angle of the handle-to-CoM line from the downward vertical, positive
    toward +x; the swing starts at rest at ``theta0`` and ends at the opposite turning point.

    Attributes:
        pivot: (3,) handle point [m]; length: L [m]; theta0: start angle [rad].
        t: (n,) sample times from lift-off [s]; theta, theta_d, theta_dd: (n,) [rad], [rad/s],
            [rad/s^2].
    """

    pivot: np.ndarray
    length: float
    theta0: float
    t: np.ndarray
    theta: np.ndarray
    theta_d: np.ndarray
    theta_dd: np.ndarray

    @classmethod
    def from_rest(cls, pivot: np.ndarray, com: np.ndarray, dt: float = 1e-3) -> Pendulum:
        """The swing from rest at CoM ``com`` to its turning point on the other side."""
        d = np.asarray(com, dtype=np.float64) - pivot
        length = float(math.hypot(d[0], d[2]))
        theta0 = float(math.atan2(d[0], -d[2]))
        if abs(theta0) < 1e-3:
            raise WblError("swing: the CoM is already under the handle (no swing from rest)")
        w2 = GRAVITY / length

        def f(y: np.ndarray) -> np.ndarray:
            return np.array([y[1], -w2 * math.sin(y[0])])

        ys, y = [np.array([theta0, 0.0])], np.array([theta0, 0.0])
        direction = -math.copysign(1.0, theta0)
        for _ in range(int(10.0 / dt)):
            k1 = f(y)
            k2 = f(y + 0.5 * dt * k1)
            k3 = f(y + 0.5 * dt * k2)
            k4 = f(y + dt * k3)
            y = y + dt / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4)
            ys.append(y)
            if y[1] * direction <= 0.0:  # the turning point on the far side
                break
        arr = np.array(ys)
        th = arr[:, 0]
        return cls(np.asarray(pivot, dtype=np.float64).copy(), length, theta0,
                   dt * np.arange(len(arr)), th, arr[:, 1], -w2 * np.sin(th))

    @property
    def duration(self) -> float:
        """Lift-off to the far turning point [s]."""
        return float(self.t[-1])

    @property
    def apex_speed(self) -> float:
        """Largest CoM speed L |theta_d| [m/s] (at the lowest point)."""
        return float(self.length * np.abs(self.theta_d).max())

    def sample(self, tau: float) -> tuple[CoMReference, float]:
        """CoM reference and angle [rad] at ``tau`` [s] after lift-off (held after the end)."""
        i = min(max(int(round(tau / float(self.t[1] - self.t[0]))), 0), len(self.t) - 1)
        th, thd, thdd = float(self.theta[i]), float(self.theta_d[i]), float(self.theta_dd[i])
        s, c, L = math.sin(th), math.cos(th), self.length
        pos = self.pivot + L * np.array([s, 0.0, -c])
        vel = L * thd * np.array([c, 0.0, s])
        acc = L * thdd * np.array([c, 0.0, s]) + L * thd * thd * np.array([-s, 0.0, c])
        if i == len(self.t) - 1:
            vel, acc = np.zeros(3), np.zeros(3)
        return CoMReference(pos, vel, acc), th


@dataclass(frozen=True)
class SwingTimes:
    """Durations of the swing's phases [s].

    Attributes:
        reach: hand from its start to the handle (min-jerk).
        settle: grasped, feet still down, before lift-off.
        touchdown: the swing feet land at this fraction of the pendulum's half period (before
            its turning point, so the CoM still moves toward the far tread).
        hold: feet landed, hand still holding (the CoM keeps its touchdown velocity toward a
            point over the heels, cubic Hermite), then the hand releases.
        recover: after the release, from its state then, the CoM comes to rest over the feet
            (cubic Hermite) and the arm goes down (min-jerk).
        stand: standing still at the end.
    """

    reach: float = 0.6
    settle: float = 0.3
    touchdown: float = 0.85
    hold: float = 0.1
    recover: float = 1.2
    stand: float = 0.8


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


def _foot_reference(p0: np.ndarray, p1: np.ndarray, lift: float, duration: float,
                    tau: float) -> FrameReference:
    """Sole reference from p0 to p1 [m] over ``duration`` [s] (min-jerk), raised by ``lift``
    [m] at mid-flight with the bump 16 s^2 (1 - s)^2 (zero slope at both ends), flat."""
    x = min(max(tau / duration, 0.0), 1.0)
    s, ds, dds = min_jerk(x)
    b = 16.0 * x * x * (1.0 - x) ** 2
    db = 32.0 * x * (1.0 - x) * (1.0 - 2.0 * x)
    ddb = 32.0 * (1.0 - 6.0 * x + 6.0 * x * x)
    up = np.array([0.0, 0.0, lift])
    pos = p0 + s * (p1 - p0) + b * up
    vel = np.zeros(6)
    acc = np.zeros(6)
    if 0.0 < x < 1.0:
        vel[:3] = (ds * (p1 - p0) + db * up) / duration
        acc[:3] = (dds * (p1 - p0) + ddb * up) / duration**2
    return FrameReference(pos, np.eye(3), vel, acc)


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
        landing_margin: landing sole centre to the far tread's edge [m].
        start_offset: (3,) initial grasp-site offset from the handle site [m].
        tuck: foot lift at mid-flight above the straight line between the treads [m].
        times: the phase durations.
    """

    def __init__(self, scenario: Scenario, hand: int | str = "right",
                 stance_margin: float = 0.13, landing_margin: float = 0.15,
                 start_offset: Sequence[float] = (-0.05, 0.0, -0.06),
                 tuck: float = 0.35, times: SwingTimes | None = None) -> None:
        cracks = [t for t in scenario.treads if t.crack]
        if not cracks:
            raise WblError(f"scenario {scenario.name!r}: no cracked tread, nothing to swing over")
        self.crack = cracks[0]
        self.before = scenario.treads[self.crack.index - 1]
        self.after = scenario.treads[self.crack.index + 1]
        self.hand = side_index(hand)
        self.times = times or SwingTimes()
        self.tuck = float(tuck)
        self.scene = grasp_model(build_scene(scenario))
        self.model = self.scene.model
        self.data = mujoco.MjData(self.model)
        self.controller = WholeBodyController(self.model, ROBOT_PREFIX,
                                              ControllerGains(hand_weight=10.0))
        self.index = self.controller.index
        self.handle = next(h for h in self.scene.handles if h.tread == self.crack.index)
        self.pivot = np.array(self.handle.pos, dtype=np.float64)
        x0 = self.before.x_end - stance_margin
        x1 = self.after.x_start + landing_margin
        self.stance0 = np.array([[x0, 0.09, self.before.height], [x0, -0.09, self.before.height]])
        w = LANDING_HALF_WIDTH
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
        hand_task = ik.hand_tasks[self.hand]
        com_cost = np.array([10.0, 10.0, 0.01])
        feet = tuple((p.copy(), np.eye(3)) for p in self.stance0)
        com = np.array([self.stance0[0, 0] + 0.075, -0.015, self.before.height + 1.1])
        hands: list[FrameReference | None] = [None, None]
        hands[self.hand] = FrameReference(self.pivot + self.start_offset)
        refs = TaskReferences(com=CoMReference(com), hands=(hands[0], hands[1]),
                              torso_rotation=pin.utils.rpyToMatrix(0.0, 0.3, 0.0))
        hand_task.set_position_cost(50.0)
        ik.com_task.set_cost(com_cost)
        # the grasping pose first (its CoM is the reach's CoM target), then the start pose
        grasp_hands = list(hands)
        grasp_hands[self.hand] = FrameReference(self.pivot)
        ik.reset(ctl.state_map.from_data(d)[0])
        q = ik.solve_static(dataclasses.replace(refs, hands=(grasp_hands[0], grasp_hands[1])),
                            (feet[0], feet[1]), iterations=400)
        probe = mujoco.MjData(m)  # kinematics of the grasping pose, off the run's data
        ctl.state_map.to_data(q, np.zeros(NV), probe)
        mujoco.mj_forward(m, probe)
        self.com_grasp = probe.subtree_com[self.index.root_body].copy()
        self.scene.reset(d)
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
        m, ctl, idx, tm = self.model, self.controller, self.index, self.times
        d = self.initial_state()
        dt = float(m.opt.timestep)
        hand = self.hand
        grasp = GraspManager(m, self.scene.handles, idx)
        reader = ContactReader(m, idx)
        fall = FallMonitor(idx, self.scene.scenario.treads, self.standing_height)
        contact = ContactMonitor()
        res = SwingResult()
        corners = np.asarray(idx.corner_geoms)
        limits = np.asarray(idx.ctrl_high)
        arm = np.array([i for i, n in enumerate(JOINT_NAMES) if n.startswith(SIDES[hand])
                        and ("shoulder" in n or "elbow" in n)])
        hand0 = d.site_xpos[idx.grasp_sites[hand]].copy()
        torso0 = torso_swing = d.xmat[idx.torso_body].reshape(3, 3).copy()
        com_hold = ctl.kin.com.copy()
        edges = (self.before.x_end, self.after.x_start)
        sink = np.array([0.0, 0.0, LANDING_SINK])
        phase, t_phase = "reach", 0.0
        pend: Pendulum | None = None
        feet_down = [True, True]
        lift_feet = self.stance0.copy()
        release_hand = hand0.copy()
        com_release = com_hold.copy()
        log = []
        com_land = vcom_land = com_target = vcom_release = np.zeros(3)
        torso_land = torso_release = torso0
        peak = np.zeros(limits.size)
        n = int(round(duration / dt))
        t_wall = time.perf_counter()
        for step in range(n):
            t = float(d.time)
            tau = t - t_phase
            hands: list[FrameReference | None] = [None, None]
            feet: list[FrameReference | None] = [None, None]
            torso = torso_swing
            if grasp_enabled:
                if phase == "reach":
                    grasp.request(hand, self.handle.tread)
                grasp.update(d)
            held = grasp.grasping(hand) if grasp_enabled else phase in ("settle", "swing",
                                                                         "hold")
            # --- phase transitions
            if phase == "reach" and ((grasp_enabled and held) or
                                     (not grasp_enabled and tau >= tm.reach)):
                phase, t_phase, tau = "settle", t, 0.0
                com_hold = ctl.kin.com.copy()
                held = True
            elif phase == "settle" and tau >= tm.settle:
                phase, t_phase, tau = "swing", t, 0.0
                pend = Pendulum.from_rest(self.pivot, ctl.kin.com, dt)
                res.pendulum, res.t_lift = pend, t
                lift_feet = d.site_xpos[idx.sole_sites].copy()
                feet_down = [False, False]
            elif phase == "swing" and all(feet_down):
                phase, t_phase, tau = "hold", t, 0.0
                res.t_touchdown = t
                com_hold = com_land = ctl.kin.com.copy()
                vcom_land = ctl.kin.com_velocity().copy()
                com_target = np.r_[self.stance1[0, 0] - HOLD_BEHIND, 0.0, com_land[2]]
                torso_land = torso
            elif phase == "hold" and tau >= tm.hold:
                phase, t_phase, tau = "recover", t, 0.0
                res.t_release = t
                if grasp_enabled:
                    grasp.release(hand)
                    grasp.update(d)
                held = False
                release_hand = d.site_xpos[idx.grasp_sites[hand]].copy()
                com_release = ctl.kin.com.copy()
                vcom_release = ctl.kin.com_velocity().copy()
                torso_release = d.xmat[idx.torso_body].reshape(3, 3).copy()
            # --- references of the phase
            if phase == "reach":
                s, ds, dds = min_jerk(tau / tm.reach)
                delta = self.pivot - hand0
                hands[hand] = FrameReference(
                    hand0 + s * delta, np.eye(3),
                    np.r_[ds * delta / tm.reach, np.zeros(3)],
                    np.r_[dds * delta / tm.reach**2, np.zeros(3)])
                dc = self.com_grasp - com_hold
                com = CoMReference(com_hold + s * dc, ds * dc / tm.reach,
                                   dds * dc / tm.reach**2)
            elif phase == "settle" or phase == "hold":
                com = CoMReference(com_hold)
                if phase == "hold":
                    torso = torso_land
                    com = _hermite(com_land, vcom_land, com_target, tm.hold, tau)
            elif phase == "swing":
                assert pend is not None
                com, theta = pend.sample(tau)
                torso = torso_swing = _pitch(torso0, -(theta - pend.theta0))
                for k in range(2):
                    if not feet_down[k]:
                        feet[k] = _foot_reference(lift_feet[k], self.stance1[k] - sink,
                                                  self.tuck, tm.touchdown * pend.duration, tau)
            else:  # recover: arm down, CoM over the feet, torso upright
                target = np.r_[np.mean(d.site_xpos[idx.sole_sites][:, :2], axis=0),
                               self.after.height + 0.92]
                com = _hermite(com_release, vcom_release, target, tm.recover, tau)
                s = min_jerk(tau / tm.recover)[0]
                side = 1.0 if hand == 0 else -1.0  # the hand comes down beside the hip
                low = np.r_[target[0], target[1] + side * ARM_DOWN_Y,
                            self.after.height + ARM_DOWN_Z]
                hands[hand] = FrameReference(release_hand + s * (low - release_hand))
                torso = torso_release @ pin.exp3(s * pin.log3(torso_release.T))
            if phase == "swing":
                support = SupportSet(feet_down[0], feet_down[1], hand == 0, hand == 1)
            elif phase in ("settle", "hold"):
                support = SupportSet(True, True, hand == 0 and held, hand == 1 and held)
            else:
                support = SupportSet()
            ctl.set_support(support)
            ctl.set_references(TaskReferences(com=com, feet=(feet[0], feet[1]),
                                              hands=(hands[0], hands[1]),
                                              torso_rotation=torso))
            info = ctl.step(d)
            mujoco.mj_step(m, d)
            peak = np.maximum(peak, np.abs(info.tau) / limits)
            if held:
                res.peak_arm_torque_ratio = max(
                    res.peak_arm_torque_ratio, float((np.abs(info.tau[arm]) / limits[arm]).max()))
                res.com_speed_max = max(res.com_speed_max,
                                        float(np.hypot(*ctl.kin.com_velocity()[:2])))
            state = reader.read(d)
            if phase == "swing":
                for k in range(2):
                    if not feet_down[k] and tau > 0.6 * pend.duration:
                        touching = any(d.contact.geom1[i] in corners[k] or
                                       d.contact.geom2[i] in corners[k]
                                       for i in range(d.ncon))
                        feet_down[k] = touching
                cz = d.geom_xpos[corners.ravel()]
                over = (cz[:, 0] > edges[0]) & (cz[:, 0] < edges[1])
                if np.any(over):
                    res.min_foot_clearance = min(res.min_foot_clearance,
                                                 float(cz[over, 2].min()) - 0.01
                                                 - max(self.before.height, self.after.height))
            viol = fall.observe(step, float(d.time), d, state, hanging=held)
            viol += contact.observe(step, float(d.time), state)
            res.violations += viol
            log.append([float(d.time), *info.com, *info.com_ref,
                        *d.xpos[idx.root_body], float(held)])
            if on_tick is not None:
                on_tick(float(d.time), d, phase)
            if stop_on_fall and any(v.monitor == "fall" or v.clause == "gap" for v in viol):
                break
        res.wall_s = time.perf_counter() - t_wall
        res.sim_s = float(d.time)
        res.grasp_events = list(grasp.events)
        res.peak_torque_ratio = peak
        res.soles_final = d.site_xpos[idx.sole_sites].copy()
        res.qp_failures, res.ik_failures = ctl.qp_failures, ctl.ik.failures
        res.log = np.array(log)
        return res


def _hermite(p0: np.ndarray, v0: np.ndarray, p1: np.ndarray, duration: float,
             tau: float) -> CoMReference:
    """Cubic Hermite from (p0, v0) to (p1, 0) over ``duration`` [s], held after."""
    x = min(max(tau / duration, 0.0), 1.0)
    h00, h10, h01 = 2 * x**3 - 3 * x**2 + 1, x**3 - 2 * x**2 + x, -2 * x**3 + 3 * x**2
    d00, d10, d01 = 6 * x**2 - 6 * x, 3 * x**2 - 4 * x + 1, -6 * x**2 + 6 * x
    a00, a10, a01 = 12 * x - 6, 6 * x - 4, -12 * x + 6
    tv = duration * v0
    pos = h00 * p0 + h10 * tv + h01 * p1
    if x >= 1.0:
        return CoMReference(pos)
    vel = (d00 * p0 + d10 * tv + d01 * p1) / duration
    acc = (a00 * p0 + a10 * tv + a01 * p1) / duration**2
    return CoMReference(pos, vel, acc)


def _pitch(rotation: np.ndarray, angle: float) -> np.ndarray:
    """``rotation`` turned by ``angle`` [rad] about the world y axis."""
    return pin.utils.rpyToMatrix(0.0, angle, 0.0) @ rotation
