"""What crosses the scenario driver's boundary: a replan from the executive (:class:`Replan`
through a :class:`StepHook`), and what a run measured (:class:`StepRecord`,
:class:`DriveResult`)."""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from typing import Protocol

import mujoco

from wbl_mujoco.monitor.base import Violation
from wbl_mujoco.monitor.relation import StepMeasurement
from wbl_mujoco.phase_space import Plan, StepCommand

TickHook = Callable[[mujoco.MjData, float], None]
"""Called after every physics step with (data, plan time τ [s])."""


@dataclass(frozen=True)
class Replan:
    """New step commands from the current step on (the executive's answer to what it sensed).

    Attributes:
        commands: all commands 0..K-1; those before the current step are unchanged.
        waits: SLM step k -> wait at rest [s] (see :func:`~wbl_mujoco.phase_space.plan_steps`).
        reason: one line for the log.
    """

    commands: tuple[StepCommand, ...]
    waits: dict[int, float]
    reason: str


class StepHook(Protocol):
    """Consulted every control tick before the references are sampled."""

    def update(self, k: int, data: mujoco.MjData, tau: float, plan: Plan,
               k0: int = 0) -> Replan | None:
        """k: the (global) step at plan time τ [s] of ``plan``, the current walk's plan, whose
        step 0 is global step ``k0``; a :class:`Replan` replaces the plan."""
        ...


@dataclass(frozen=True)
class StepRecord:
    """One step as walked.

    Attributes:
        measurement: what the relation monitor judged.
        stance_sole: (3,) stance sole position at the step's start [m].
        landing_sole: (3,) swing sole position at its touchdown [m] (NaN if not reached).
        planned_apex_velocity, planned_step_length: the plan's values [m/s], [m].
        to_tread: the tread the swing foot should land on.
    """

    measurement: StepMeasurement
    stance_sole: tuple[float, float, float]
    landing_sole: tuple[float, float, float]
    planned_apex_velocity: float
    planned_step_length: float
    to_tread: int


@dataclass(frozen=True)
class DriveResult:
    """What a run measured.

    Attributes:
        scenario: scenario name.
        steps: per walked step its record (fewer than planned when the robot fell).
        violations: all monitor violations (physical, relation, goal), in time order.
        com_rms: RMS of ‖c − c_ref(τ)‖ over the run [m].
        com_max: largest ‖c − c_ref(τ)‖ [m].
        qp_failures, ik_failures: fallbacks used by the QP and the IK layer.
        sim_s: simulated time [s]; wall_s: wall-clock time of the loop [s].
        plan_t_end: the plan's duration [s]; plan_time: plan clock reached [s].
        fell: the fall monitor fired.
    """

    scenario: str
    steps: tuple[StepRecord, ...]
    violations: tuple[Violation, ...]
    com_rms: float
    com_max: float
    qp_failures: int
    ik_failures: int
    sim_s: float
    wall_s: float
    plan_t_end: float
    plan_time: float
    fell: bool
    replans: tuple[tuple[float, str], ...] = ()

    @property
    def real_time_factor(self) -> float:
        """Simulated seconds per wall-clock second of the loop."""
        return self.sim_s / self.wall_s if self.wall_s > 0.0 else math.inf

    def violations_of(self, monitor: str, clause: str | None = None) -> list[Violation]:
        return [v for v in self.violations
                if v.monitor == monitor and (clause is None or v.clause == clause)]

    def summary(self) -> str:
        lines = [
            f"{self.scenario}: {len(self.steps)} steps, fell={self.fell}, CoM RMS "
            f"{100 * self.com_rms:.2f} cm (max {100 * self.com_max:.2f}), QP failures "
            f"{self.qp_failures}, IK failures {self.ik_failures}, RTF "
            f"{self.real_time_factor:.2f}, plan clock {self.plan_time:.2f}/{self.plan_t_end:.2f}"
            f" s in {self.sim_s:.2f} s"
        ]
        for r in self.steps:
            m = r.measurement
            apex = float("nan") if m.apex_velocity is None else m.apex_velocity
            length = float("nan") if m.step_length is None else m.step_length
            lines.append(
                f"  k={m.k} apex {apex:.3f} (plan {r.planned_apex_velocity:.3f}) m/s, length "
                f"{length:.3f} (plan {r.planned_step_length:.3f}) m, landing "
                f"({r.landing_sole[0]:.3f}, {r.landing_sole[1]:.3f}, {r.landing_sole[2]:.3f}),"
                f" contact mismatch {m.contact_mismatch:.3f} s"
            )
        lines += [f"  {v}" for v in self.violations]
        return "\n".join(lines)
