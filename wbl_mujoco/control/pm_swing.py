r"""The PM mode controller: a swing from the ceiling handle over a cracked tread.

One object, :class:`PendulumSwing`, runs the swing tick by tick on a
:class:`~wbl_mujoco.control.controller.WholeBodyController` from a standing start on the tread
before the gap: the hand reaches the handle (the grasp of :mod:`.grasp` closes within 3 cm),
the feet leave the tread (legs tucked), the body swings across as a rigid pendulum about the
handle, the feet land on the far tread while the hand still holds, the hand lets go and the
CoM comes to rest over the landing feet. The CoM reference of the hang is the *nonlinear*
pendulum of length :math:`L = \|c_0 - p_h\|`

.. math:: \ddot\theta = -\frac{g}{L}\sin\theta, \quad
          c = p_h + L\,(\sin\theta, 0, -\cos\theta),

started from the CoM's state at lift-off (the settle brings the CoM to the lead behind the
handle whose energy gives the PM keyframe's apex velocity, :func:`lift_lead`, and the feet lift
off once the energy is down to it): with the arm straight the grasp carries the load in
tension, which the one arm can; the paper's linear PM keeps the CoM on a line, which needs the
handle-to-CoM distance to shrink by about 10 cm under the full weight, a one-arm pull-up that
the 60 N m elbow cannot give (measured in session 1, see :class:`~.handle_swing.HandleSwing`).

The same object is the swing of :class:`~.handle_swing.HandleSwing` (a swing on its own, from a
set-up stance) and the PM step of :class:`~.driver.ScenarioDriver` (from the rest at the end of
the walk up to the gap's edge).
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass
from enum import Enum

import mujoco
import numpy as np
import pinocchio as pin

from wbl_mujoco.control.controller import WholeBodyController
from wbl_mujoco.control.gains import ControllerGains
from wbl_mujoco.control.grasp import GraspManager
from wbl_mujoco.control.references import (
    CoMReference,
    FrameReference,
    SupportSet,
    TaskReferences,
)
from wbl_mujoco.control.step_plan import min_jerk
from wbl_mujoco.exceptions import WblError
from wbl_mujoco.phase_space.geometry import FOOT_HALF_LENGTH, GRAVITY
from wbl_mujoco.robot.model import JOINT_NAMES, NV, SIDES

LANDING_SINK = 0.02  # [m] the swing feet aim this far below the far tread's top (touch for sure)
ARM_DOWN_Y, ARM_DOWN_Z = 0.20, 0.80  # [m] released hand's final spot beside the hip (tread up)
TORSO_LEAN = 0.3  # [rad] torso pitch of the grasping pose (leaning toward the handle)
LATE_DESCENT = 0.3  # [m/s] a foot not down at its planned touchdown keeps going down at this
GRASP_COM_AHEAD, GRASP_COM_Y = 0.075, -0.015  # [m] grasping pose's CoM x ahead of the soles'
# centre and its y (leaning forward on straight legs toward the handle)
TOUCH_AFTER = 0.6  # a swing foot may join the support after this fraction of the half period
APEX_EXCESS = 0.05
"""[m/s] by which the closed loop's CoM passes under the handle faster than the rigid pendulum
from its lift-off state: the lift-off aims the pendulum at the keyframe's apex velocity less
this. Measured on paper_fig6's two swings lifted from rest: 1.100 m/s for 1.054, 1.202 for
1.174; with this lift-off 1.057 for 1.049 and 1.091 for 1.052 (the cell is [1.0, 1.2])."""
HOLD_CAPTURE_MARGIN = 0.1
"""[m] a landed CoM whose capture point is this far ahead of the rear heel or more is brought
over the feet at the recover's pace (:func:`hold_span`); measured cases there."""
LIFT_SHIFT_MAX = 0.05  # [m] largest CoM x shift of the settle toward the lift-off point


def lift_lead(drop: float, apex_velocity: float) -> float:
    r"""Horizontal CoM lead [m] behind the handle from which the rigid pendulum, released at
    rest, passes under the handle at ``apex_velocity`` [m/s], the CoM hanging ``drop`` [m]
    below the handle at the lift-off.

    Energy from rest: :math:`v^2 = 2 g (L - \text{drop})`, so :math:`L = \text{drop} + v^2 /
    2g` and the lead is :math:`\sqrt{L^2 - \text{drop}^2}`.
    """
    length = drop + apex_velocity * apex_velocity / (2.0 * GRAVITY)
    return math.sqrt(max(length * length - drop * drop, 0.0))


SWING_GAINS = ControllerGains(hand_weight=10.0)
"""Task weights from the reach to the release: the stand-tuned ones with a firm hand task and
no level-pelvis IK task (the grasping pose leans the pelvis with the torso)."""


def _on_circle(pivot: np.ndarray, com: np.ndarray, com_velocity: np.ndarray
               ) -> tuple[float, float, float]:
    """The CoM on the circle about ``pivot`` in the x-z plane: radius L [m], angle theta from
    the downward vertical (positive toward +x) [rad], and the velocity's tangential part
    [m/s] (the tangent d(pos)/d(theta) / L is (cos theta, sin theta) in (x, z))."""
    d = np.asarray(com, dtype=np.float64) - pivot
    theta = math.atan2(float(d[0]), float(-d[2]))
    v_t = float(com_velocity[0]) * math.cos(theta) + float(com_velocity[2]) * math.sin(theta)
    return float(math.hypot(d[0], d[2])), theta, v_t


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
        return cls.from_state(pivot, com, np.zeros(3), dt)

    @classmethod
    def from_state(cls, pivot: np.ndarray, com: np.ndarray, com_velocity: np.ndarray,
                   dt: float = 1e-3) -> Pendulum:
        """The swing from CoM ``com`` [m] moving at ``com_velocity`` [m/s] (its part along the
        circle about ``pivot`` in the x-z plane) to the turning point beyond the handle."""
        length, theta0, v_t = _on_circle(pivot, com, com_velocity)
        if abs(theta0) < 1e-3:
            raise WblError("swing: the CoM is already under the handle (no swing to make)")
        theta_d0 = v_t / length
        w2 = GRAVITY / length

        def f(y: np.ndarray) -> np.ndarray:
            return np.array([y[1], -w2 * math.sin(y[0])])

        ys, y = [np.array([theta0, theta_d0])], np.array([theta0, theta_d0])
        direction = -math.copysign(1.0, theta0)
        for _ in range(int(10.0 / dt)):
            k1 = f(y)
            k2 = f(y + 0.5 * dt * k1)
            k3 = f(y + 0.5 * dt * k2)
            k4 = f(y + dt * k3)
            y = y + dt / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4)
            ys.append(y)
            if y[1] * direction <= 0.0 and y[0] * direction > 0.0:  # the far turning point
                break
        arr = np.array(ys)
        th = arr[:, 0]
        return cls(np.asarray(pivot, dtype=np.float64).copy(), length, theta0,
                   dt * np.arange(len(arr)), th, arr[:, 1], -w2 * np.sin(th))

    @staticmethod
    def energy(pivot: np.ndarray, com: np.ndarray, com_velocity: np.ndarray) -> float:
        """Energy per unit mass [m^2/s^2] of the CoM on the circle about ``pivot`` (x-z plane):
        g times its height above the circle's lowest point plus half its tangential speed
        squared. The apex speed of the swing from there is sqrt(2 E)."""
        length, theta, v_t = _on_circle(pivot, com, com_velocity)
        return GRAVITY * length * (1.0 - math.cos(theta)) + 0.5 * v_t * v_t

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
        settle: grasped, feet still down, before lift-off (at most).
        settle_min: the least settle: with a keyframe apex to aim at
            (:attr:`SwingTargets.apex_velocity`), the feet lift off as soon as the CoM's
            pendulum energy has come down to the keyframe's (after this), and from the CoM's
            state then (moving or not).
        touchdown: the swing feet land at this fraction of the pendulum's half period (before
            its turning point, so the CoM still moves toward the far tread).
        hold: feet landed, hand still holding (the CoM goes on from its touchdown state
            toward a point over the feet, :func:`hold_span`), then the hand releases.
        recover: after the release, from its state then, the CoM comes to rest at its target
            (cubic Hermite) and both hands come down beside their hips (min-jerk, from where
            they were at the release).
        stand: standing still at the end.
    """

    reach: float = 0.6
    settle: float = 0.3
    settle_min: float = 0.1
    touchdown: float = 0.85
    hold: float = 0.1
    recover: float = 1.2
    stand: float = 0.8


class SwingPhase(Enum):
    """Phases of :class:`PendulumSwing` in order."""

    REACH = "reach"
    SETTLE = "settle"
    SWING = "swing"
    HOLD = "hold"
    RECOVER = "recover"
    STAND = "stand"
    DONE = "done"


@dataclass(frozen=True)
class SwingTargets:
    """Where a swing goes (world frame [m]).

    Attributes:
        pivot: (3,) the handle site.
        handle: index of the cracked tread whose handle is grasped.
        landing: (2, 3) left and right sole targets on the far tread (centre, its top).
        com_grasp: (3,) CoM of the grasping pose (hand on the handle, feet where they stand),
            or None: solved at :meth:`PendulumSwing.begin` from the stance then
            (:func:`grasp_com`).
        com_rest: (3,) CoM at rest at the end, or None: over the landed soles at
            ``rest_height`` above the far tread.
        rest_height: CoM height above the far tread at the end when ``com_rest`` is None.
        gap: (x_start, x_end) of the gap (the min foot clearance is measured over it).
        floor: height of the higher of the two treads around the gap.
        apex_velocity: the PM keyframe's apex velocity [m/s]: over the settle the CoM moves to
            the lift-off lead (:func:`lift_lead`) that gives it, less :data:`APEX_EXCESS`
            (at most :data:`LIFT_SHIFT_MAX`); None: it comes to rest where its velocity at the
            grasp's closure takes it.
    """

    pivot: np.ndarray
    handle: int
    landing: np.ndarray
    com_grasp: np.ndarray | None = None
    com_rest: np.ndarray | None = None
    rest_height: float = 0.92
    gap: tuple[float, float] = (math.nan, math.nan)
    floor: float = 0.0
    apex_velocity: float | None = None


@dataclass
class SwingMeasurement:
    """What a :class:`PendulumSwing` measured [s, m, m/s].

    Attributes:
        t_lift, t_touchdown, t_release: phase instants (nan if not reached).
        com_lift, com_touchdown: CoM x at lift-off and at the first touchdown (nan before).
        apex_velocity: CoM x velocity as the CoM passes under the handle (nan before): the
            PM keyframe's apex (the lowest point of the swing, its largest speed).
        min_foot_clearance: lowest sole-corner height above ``floor`` while the corner is over
            the gap during the hang.
        com_speed_max: largest horizontal CoM speed while the hand held.
        peak_arm_torque_ratio: largest |tau| / limit over the grasping arm's shoulder and elbow
            joints while the hand held.
    """

    t_lift: float = math.nan
    t_touchdown: float = math.nan
    t_release: float = math.nan
    com_lift: float = math.nan
    com_touchdown: float = math.nan
    apex_velocity: float = math.nan
    min_foot_clearance: float = math.inf
    com_speed_max: float = 0.0
    peak_arm_torque_ratio: float = 0.0

    @property
    def flight(self) -> float:
        """CoM travel while no foot touched [m]: the PM step length."""
        return self.com_touchdown - self.com_lift


def foot_reference(p0: np.ndarray, p1: np.ndarray, lift: float, duration: float,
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


def hermite(p0: np.ndarray, v0: np.ndarray, p1: np.ndarray, duration: float,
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


def hold_span(com_land: np.ndarray, vcom_land: np.ndarray, landing: np.ndarray,
              times: SwingTimes) -> float:
    r"""Duration [s] of the hold's CoM reference: the cubic Hermite (:func:`hermite`) from the
    touchdown state to rest over the feet.

    The CoM lands behind the feet (0.10-0.26 m on paper_fig6, paper_fig7, stair_crack and the
    stand-alone swing). Where its capture point :math:`\xi = x + \dot x / \omega`
    (:math:`\omega^2 = g / h`, h the CoM's height over the landing soles) lies
    :data:`HOLD_CAPTURE_MARGIN` or more ahead of the rear sole's heel, the feet alone can bring
    it over them: the Hermite spans the hold and the recover together, at the recover's pace.
    Otherwise the hand, still on the handle, pulls it there within the hold. Within the hold
    always, the reference peaked at 2.7-3.3 m/s and on paper_fig7's first swing (capture point
    0.19 m ahead of the heel) the robot rolled over its left foot in the recover (torso tilt 30
    deg at 16.56 s); at the recover's pace always, paper_fig6's second swing (landed moving
    back at 0.05 m/s, its capture point 1 cm behind the heel) fell backward (27.99 s), and the
    stand-alone swing's (0.06 m ahead) free forearm came down on the rail.

    Args:
        com_land, vcom_land: CoM position [m] and velocity [m/s] at the touchdown (world).
        landing: (2, 3) the landed soles' targets [m] (centre, the tread's top).
    """
    h = max(float(com_land[2] - np.mean(landing[:, 2])), 0.1)
    xi = float(com_land[0] + vcom_land[0] / math.sqrt(GRAVITY / h))
    heel = float(np.min(landing[:, 0])) - FOOT_HALF_LENGTH
    return times.hold + times.recover if xi >= heel + HOLD_CAPTURE_MARGIN else times.hold


def pitch(rotation: np.ndarray, angle: float) -> np.ndarray:
    """``rotation`` turned by ``angle`` [rad] about the world y axis."""
    return pin.utils.rpyToMatrix(0.0, angle, 0.0) @ rotation


def grasp_com(ctl: WholeBodyController, model: mujoco.MjModel, data: mujoco.MjData,
              hand: int, pivot: np.ndarray, soles: np.ndarray, com_xy: np.ndarray,
              iterations: int = 400) -> np.ndarray:
    """CoM [m] of the grasping pose: feet flat at ``soles`` (2, 3), hand ``hand``'s grasp site
    on ``pivot``, the CoM's x, y near ``com_xy`` (its height free), the torso leaning
    :data:`TORSO_LEAN`. Solved with the controller's IK, which is then reset to ``data``'s
    state (the run goes on from there)."""
    ik = ctl.ik
    q_now = ctl.state_map.from_data(data)[0]
    hands: list[FrameReference | None] = [None, None]
    hands[hand] = FrameReference(np.asarray(pivot, dtype=np.float64))
    refs = TaskReferences(com=CoMReference(np.r_[com_xy, float(soles[:, 2].mean()) + 1.1]),
                          hands=(hands[0], hands[1]),
                          torso_rotation=pin.utils.rpyToMatrix(0.0, TORSO_LEAN, 0.0))
    hand_task = ik.hand_tasks[hand]
    saved = (np.copy(hand_task.position_cost), np.copy(ik.com_task.cost))
    hand_task.set_position_cost(50.0)
    ik.com_task.set_cost(np.array([10.0, 10.0, 0.01]))  # the height is the leg's to choose
    feet = tuple((np.asarray(p, dtype=np.float64).copy(), np.eye(3)) for p in soles)
    try:
        # from the legs as they stand and the upper body at home: the arms' state at the end
        # of a walk differs from run to run, and from one (the end_swing test's, its elbow
        # 0.004 rad away) the iteration ended on straight knees with the torso rolled 0.5 rad
        # and a foot 14 cm off its sole target (CoM 10 cm from com_xy)
        ik.reset(q_now)
        ik.home_joints([n for n in JOINT_NAMES
                        if any(part in n for part in ("waist", "shoulder", "elbow"))])
        q = ik.solve_static(refs, (feet[0], feet[1]), iterations=iterations)
    finally:
        hand_task.set_position_cost(saved[0])
        ik.com_task.set_cost(saved[1])
        ik.reset(q_now)
    probe = mujoco.MjData(model)  # kinematics of the grasping pose on a copy, not the run
    mujoco.mj_copyData(probe, model, data)
    ctl.state_map.to_data(q, np.zeros(NV), probe)
    mujoco.mj_forward(model, probe)
    return probe.subtree_com[ctl.index.root_body].copy()


class PendulumSwing:
    """The PM swing, one control tick at a time (module docstring).

    Per tick: :meth:`references` (before ``ctl.step``) advances the phase and returns the
    support set and task references, :meth:`observe` (after ``mj_step``) detects the
    touchdowns and measures. ``phase`` is :attr:`SwingPhase.DONE` at the end.

    Args:
        ctl: the whole-body controller (its state is the run's).
        grasp: the grasp manager of the scene (None: the grasp never closes; the controller
            still believes the hand holds from the end of the reach, the control experiment).
        hand: the grasping hand (0 left, 1 right).
        targets: where the swing goes.
        times: the phase durations.
        tuck: foot lift at mid-flight above the straight line between the treads [m].
        model: the MuJoCo model (the grasping pose is solved on a copy of the data).
        gains: task weights applied at :meth:`begin`.
        landed_gains: task weights applied at the release, on both feet (None: keep
            ``gains``): the closed loop's walking weights bring the CoM to rest over the feet.
    """

    def __init__(self, ctl: WholeBodyController, grasp: GraspManager | None, hand: int,
                 targets: SwingTargets, model: mujoco.MjModel,
                 times: SwingTimes | None = None, tuck: float = 0.35,
                 gains: ControllerGains = SWING_GAINS,
                 landed_gains: ControllerGains | None = None) -> None:
        self.ctl = ctl
        self.model = model
        self.gains = gains
        self.landed_gains = landed_gains
        self.grasp = grasp
        self.hand = hand
        self.targets = targets
        self.times = times or SwingTimes()
        self.tuck = float(tuck)
        self.index = ctl.index
        self.phase = SwingPhase.REACH
        self.pendulum: Pendulum | None = None
        self.measured = SwingMeasurement()
        self.held = False
        self._corners = np.asarray(self.index.corner_geoms)
        self._limits = np.asarray(self.index.ctrl_high)
        side = SIDES[hand]
        self._arm = np.array([i for i, n in enumerate(JOINT_NAMES) if n.startswith(side)
                              and ("shoulder" in n or "elbow" in n)])
        self._t_phase = math.nan
        self._feet_down = [True, True]
        self._sink = np.array([0.0, 0.0, LANDING_SINK])

    def __repr__(self) -> str:
        return f"PendulumSwing(handle={self.targets.handle}, phase={self.phase.value})"

    @property
    def done(self) -> bool:
        return self.phase is SwingPhase.DONE

    @property
    def released(self) -> bool:
        """The hand has let go (recovering or standing on the far tread, or done)."""
        return self.phase in (SwingPhase.RECOVER, SwingPhase.STAND, SwingPhase.DONE)

    @property
    def hanging(self) -> bool:
        """No foot is in the support: the hand alone carries the robot."""
        return self.phase is SwingPhase.SWING and not any(self._feet_down)

    def begin(self, data: mujoco.MjData) -> None:
        """Start the reach from the state in ``data`` (the swing's gains from now on)."""
        ctl = self.ctl
        ctl.apply_gains(self.gains)
        if self.targets.com_grasp is None:
            soles = data.site_xpos[self.index.sole_sites].copy()
            com_xy = np.r_[soles[:, 0].mean() + GRASP_COM_AHEAD, GRASP_COM_Y]
            self.targets = dataclasses.replace(self.targets, com_grasp=grasp_com(
                ctl, self.model, data, self.hand, self.targets.pivot, soles, com_xy))
        kin = ctl.kin
        self._t_phase = float(data.time)
        self._hand0 = data.site_xpos[self.index.grasp_sites[self.hand]].copy()
        self._torso0 = data.xmat[self.index.torso_body].reshape(3, 3).copy()
        self._torso_swing = self._torso_lift = self._torso0
        self._com_hold = kin.com.copy()
        self._com_lift, self._vcom_hold = self._com_hold, np.zeros(3)
        if self.grasp is not None:
            self.grasp.request(self.hand, self.targets.handle)

    def _lift_point(self, com: np.ndarray) -> np.ndarray:
        """Where the settle brings the CoM to rest [m], from ``com`` where it would stop: its x
        at the lift-off lead of the keyframe's apex (:attr:`SwingTargets.apex_velocity`)."""
        tg = self.targets
        out = np.asarray(com, dtype=np.float64).copy()
        if tg.apex_velocity is None:
            return out
        toward = math.copysign(1.0, float(tg.pivot[0] - com[0]))
        lead = lift_lead(float(tg.pivot[2] - com[2]), tg.apex_velocity - APEX_EXCESS)
        shift = float(tg.pivot[0]) - toward * lead - float(com[0])
        out[0] += min(max(shift, -LIFT_SHIFT_MAX), LIFT_SHIFT_MAX)
        return out

    def _lift_energy_reached(self) -> bool:
        """The CoM's pendulum energy is at most the keyframe apex's (less the excess)."""
        tg = self.targets
        if tg.apex_velocity is None:
            return False
        v = tg.apex_velocity - APEX_EXCESS
        return Pendulum.energy(tg.pivot, self.ctl.kin.com,
                               self.ctl.kin.com_velocity()) <= 0.5 * v * v

    def _enter(self, phase: SwingPhase, t: float) -> None:
        self.phase, self._t_phase = phase, t

    def references(self, data: mujoco.MjData) -> tuple[SupportSet, TaskReferences]:
        """Phase transitions and this tick's support set and references."""
        ctl, idx, tm, tg = self.ctl, self.index, self.times, self.targets
        t = float(data.time)
        if self.grasp is not None:
            self.grasp.update(data)
            held = self.grasp.grasping(self.hand)
        else:
            held = self.phase in (SwingPhase.SETTLE, SwingPhase.SWING, SwingPhase.HOLD)
        tau = t - self._t_phase
        m = self.measured
        ph = self.phase
        if ph is SwingPhase.REACH and ((self.grasp is not None and held)
                                       or (self.grasp is None and tau >= tm.reach)):
            self._enter(SwingPhase.SETTLE, t)
            self._com_hold = ctl.kin.com.copy()
            self._vcom_hold = ctl.kin.com_velocity().copy()
            self._com_lift = self._lift_point(self._com_hold + 0.5 * tm.settle
                                              * self._vcom_hold)
            held = True
        elif ph is SwingPhase.SETTLE and (tau >= tm.settle or (
                tau >= tm.settle_min and self._lift_energy_reached())):
            self._enter(SwingPhase.SWING, t)
            vcom = (ctl.kin.com_velocity() if tg.apex_velocity is not None else np.zeros(3))
            self.pendulum = Pendulum.from_state(tg.pivot, ctl.kin.com, vcom, ctl.timestep)
            m.t_lift, m.com_lift = t, float(ctl.kin.com[0])
            self._lift_feet = data.site_xpos[idx.sole_sites].copy()
            self._feet_down = [False, False]
            self._torso_lift = self._torso_swing
        elif ph is SwingPhase.SWING and all(self._feet_down):
            self._enter(SwingPhase.HOLD, t)
            self._com_land = ctl.kin.com.copy()
            self._vcom_land = ctl.kin.com_velocity().copy()
            self._com_target = np.r_[tg.landing[:, 0].mean(), 0.0, self._com_land[2]]
            self._hold_span = hold_span(self._com_land, self._vcom_land, tg.landing, tm)
            self._torso_land = self._torso_swing
        elif ph is SwingPhase.HOLD and tau >= tm.hold:
            self._enter(SwingPhase.RECOVER, t)
            m.t_release = t
            if self.grasp is not None:
                self.grasp.release(self.hand)
                self.grasp.update(data)
            if self.landed_gains is not None:
                ctl.apply_gains(self.landed_gains)
            held = False
            self._release_hand = data.site_xpos[idx.grasp_sites[self.hand]].copy()
            self._free_hand = data.site_xpos[idx.grasp_sites[1 - self.hand]].copy()
            self._com_release = ctl.kin.com.copy()
            self._vcom_release = ctl.kin.com_velocity().copy()
            self._torso_release = data.xmat[idx.torso_body].reshape(3, 3).copy()
            if tg.com_rest is not None:
                self._rest = np.asarray(tg.com_rest, dtype=np.float64).copy()
            else:
                self._rest = np.r_[np.mean(data.site_xpos[idx.sole_sites][:, :2], axis=0),
                                   float(tg.landing[:, 2].mean()) + tg.rest_height]
        elif ph is SwingPhase.RECOVER and tau >= tm.recover:
            self._enter(SwingPhase.STAND, t)
            # the released arm goes home with the posture task: its IK state first (the
            # straight-up grasping arm, shoulder pitch at its -3.2 rad limit, otherwise stays)
            ctl.ik.home_joints([n for n in JOINT_NAMES if n.startswith(SIDES[self.hand])
                                and ("shoulder" in n or "elbow" in n)])
        elif ph is SwingPhase.STAND and tau >= tm.stand:
            self._enter(SwingPhase.DONE, t)
        self.held = held
        return self._phase_references(data, t - self._t_phase)

    def _phase_references(self, data: mujoco.MjData, tau: float
                          ) -> tuple[SupportSet, TaskReferences]:
        tm, tg, hand = self.times, self.targets, self.hand
        hands: list[FrameReference | None] = [None, None]
        feet: list[FrameReference | None] = [None, None]
        torso = self._torso_swing
        ph = self.phase
        if ph is SwingPhase.REACH:
            s, ds, dds = min_jerk(tau / tm.reach)
            delta = tg.pivot - self._hand0
            hands[hand] = FrameReference(
                self._hand0 + s * delta, np.eye(3),
                np.r_[ds * delta / tm.reach, np.zeros(3)],
                np.r_[dds * delta / tm.reach**2, np.zeros(3)])
            assert tg.com_grasp is not None
            dc = tg.com_grasp - self._com_hold
            com = CoMReference(self._com_hold + s * dc, ds * dc / tm.reach,
                               dds * dc / tm.reach**2)
            torso = self._torso0 @ pin.exp3(s * pin.log3(self._torso0.T @ pitch(
                np.eye(3), TORSO_LEAN)))
            self._torso_swing = torso
        elif ph is SwingPhase.SETTLE:
            com = hermite(self._com_hold, self._vcom_hold, self._com_lift, tm.settle, tau)
        elif ph is SwingPhase.SWING:
            assert self.pendulum is not None
            pend = self.pendulum
            com, theta = pend.sample(tau)
            torso = self._torso_swing = pitch(self._torso_lift, -(theta - pend.theta0))
            t_td = tm.touchdown * pend.duration
            late = np.array([0.0, 0.0, LATE_DESCENT * max(tau - t_td, 0.0)])
            for k in range(2):
                if not self._feet_down[k]:  # a late foot keeps reaching down for the tread
                    feet[k] = foot_reference(self._lift_feet[k],
                                             tg.landing[k] - self._sink - late, self.tuck,
                                             t_td, tau)
        elif ph is SwingPhase.HOLD:
            torso = self._torso_land
            com = hermite(self._com_land, self._vcom_land, self._com_target, self._hold_span,
                          tau)
        else:  # recover, stand: arm down, CoM to its rest, torso upright
            rec = min(tau if ph is SwingPhase.RECOVER else tm.recover, tm.recover)
            com = hermite(self._com_release, self._vcom_release, self._rest, tm.recover, rec)
            s = min_jerk(rec / tm.recover)[0]
            side = 1.0 if hand == 0 else -1.0  # the hand comes down beside the hip
            low = np.r_[self._rest[0], self._rest[1] + side * ARM_DOWN_Y,
                        float(tg.landing[:, 2].mean()) + ARM_DOWN_Z]
            if ph is SwingPhase.RECOVER:  # standing: the posture takes the arm home
                hands[hand] = FrameReference(self._release_hand
                                             + s * (low - self._release_hand))
                # the free arm comes down beside its own hip: left to the posture task, the
                # QP spent it on momentum (up to 0.94 m above the pelvis, out by the rail posts)
                free_low = low.copy()
                free_low[1] = self._rest[1] - side * ARM_DOWN_Y
                hands[1 - hand] = FrameReference(self._free_hand
                                                 + s * (free_low - self._free_hand))
            r0 = self._torso_release
            torso = r0 @ pin.exp3(s * pin.log3(r0.T @ _level(r0)))
        if ph is SwingPhase.SWING:
            support = SupportSet(self._feet_down[0], self._feet_down[1], hand == 0, hand == 1)
        elif ph in (SwingPhase.SETTLE, SwingPhase.HOLD):
            support = SupportSet(True, True, hand == 0 and self.held, hand == 1 and self.held)
        else:
            support = SupportSet()
        return support, TaskReferences(com=com, feet=(feet[0], feet[1]),
                                       hands=(hands[0], hands[1]), torso_rotation=torso)

    def observe(self, data: mujoco.MjData, tau_joint: np.ndarray) -> None:
        """After ``mj_step``: touchdowns (a sole corner touching, late in the hang) and the
        measurements; ``tau_joint`` (22,) the torques just applied [N m]."""
        ctl, m = self.ctl, self.measured
        com, vcom = ctl.kin.com, ctl.kin.com_velocity()
        if self.held:
            m.peak_arm_torque_ratio = max(m.peak_arm_torque_ratio, float(
                (np.abs(tau_joint[self._arm]) / self._limits[self._arm]).max()))
            m.com_speed_max = max(m.com_speed_max, float(np.hypot(*vcom[:2])))
        if self.phase is not SwingPhase.SWING or self.pendulum is None:
            return
        tau = float(data.time) - self._t_phase
        if math.isnan(m.apex_velocity) and com[0] >= self.targets.pivot[0]:
            m.apex_velocity = float(vcom[0])
        corners = self._corners
        if tau > TOUCH_AFTER * self.pendulum.duration:
            geoms = set(data.contact.geom1[:data.ncon]) | set(data.contact.geom2[:data.ncon])
            for k in range(2):
                if not self._feet_down[k] and any(int(g) in geoms for g in corners[k]):
                    self._feet_down[k] = True
                    if math.isnan(m.t_touchdown):
                        m.t_touchdown, m.com_touchdown = float(data.time), float(com[0])
        cz = data.geom_xpos[corners.ravel()]
        x0, x1 = self.targets.gap
        over = (cz[:, 0] > x0) & (cz[:, 0] < x1)
        if np.any(over):
            m.min_foot_clearance = min(m.min_foot_clearance,
                                       float(cz[over, 2].min()) - 0.01 - self.targets.floor)


def _level(rotation: np.ndarray) -> np.ndarray:
    """Upright with the heading of ``rotation``."""
    yaw = float(np.arctan2(rotation[1, 0], rotation[0, 0]))
    return pin.utils.rpyToMatrix(0.0, 0.0, yaw)


def with_landing(targets: SwingTargets, landing: np.ndarray) -> SwingTargets:
    """``targets`` with other landing soles (2, 3) [m]."""
    return dataclasses.replace(targets, landing=np.asarray(landing, dtype=np.float64))
