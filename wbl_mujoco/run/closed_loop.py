"""One closed-loop run of a scenario: decider -> executive -> driver -> MuJoCo, monitored and
recorded (DESIGN.md sections 1, 6, 7).

``run_scenario`` wires the parts and judges the result; ``wbl run`` and ``wbl bench`` call it.

- planner ``automaton``: the executive with the synthesized strategy (:class:`AutomatonDecider`);
- planner ``greedy``: the executive with the rule table :data:`~.baselines.GREEDY_TABLE`;
- planner ``open-loop``: no executive; the commands of :func:`~.baselines.open_loop_commands`
  planned on the map without cracks and humans.

Monitors: the driver's per-tick physical monitors and per-step relation monitor, the goal
monitor, and the :class:`~wbl_mujoco.monitor.spec_monitor.SpecMonitor` on the committed discrete
trace (guarantees and assumptions apart). A move that no transition of the automaton answers
(a broken environment assumption) ends the run there and is reported as an assumption violation.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import mujoco

from wbl_mujoco.control.drive_result import DriveResult
from wbl_mujoco.control.driver import ScenarioDriver
from wbl_mujoco.control.grasp import grasp_model
from wbl_mujoco.control.walk_tuning import WALK_PARAMS
from wbl_mujoco.exceptions import AssumptionViolated, WblError
from wbl_mujoco.monitor.base import Kind, Violation
from wbl_mujoco.monitor.spec_monitor import SpecMonitor
from wbl_mujoco.phase_space import KeyframeGrid
from wbl_mujoco.phase_space.errors import PlanError
from wbl_mujoco.record.mcap_log import McapLog
from wbl_mujoco.record.video import VideoRecorder, tracking_camera
from wbl_mujoco.run.baselines import GREEDY_TABLE, nominal_world, open_loop_commands
from wbl_mujoco.run.deciders import AutomatonDecider, RuleDecider
from wbl_mujoco.run.executive import Executive
from wbl_mujoco.run.trace import DiscreteStep
from wbl_mujoco.spec.gr1 import GR1Spec
from wbl_mujoco.synth.automaton import Automaton
from wbl_mujoco.synth.runtime import Strategy
from wbl_mujoco.world.scenario import Scenario
from wbl_mujoco.world.scene import ROBOT_PREFIX, build_scene

PLANNERS = ("automaton", "greedy", "open-loop")
LOG_EVERY = 10
"""Ticks between logged robot-state, CoM, contact and QP messages (100 Hz at 1 kHz)."""
TF_EVERY = 33
"""Ticks between logged body transforms (about 30 Hz)."""


@dataclass(frozen=True)
class StepRow:
    """One row of the per-step table.

    Attributes:
        k, e, q, s, p: the discrete step as committed.
        apex_velocity, step_length: measured [m/s], [m] (None when not reached).
        verdict: "ok" or the names of the monitors that fired during the step.
    """

    k: int
    e: str
    q: str
    s: str
    p: str
    apex_velocity: float | None
    step_length: float | None
    verdict: str


@dataclass(frozen=True)
class RunReport:
    """What one run measured and how it was judged.

    Attributes:
        scenario, planner: names.
        rows: the per-step table.
        violations: every monitor event, in time order.
        goal_reached: the last tread was reached standing.
        fell, qp_failures, com_rms [m], real_time_factor, sim_s [s], wall_s [s]: from the drive.
        apex_error, length_error: largest |measured - cell centre| [m/s], [m] over the steps.
        replans: (time [s], reason) of each replan.
    """

    scenario: str
    planner: str
    rows: tuple[StepRow, ...]
    violations: tuple[Violation, ...]
    goal_reached: bool
    fell: bool
    qp_failures: int
    com_rms: float
    real_time_factor: float
    sim_s: float
    wall_s: float
    apex_error: float
    length_error: float
    replans: tuple[tuple[float, str], ...] = ()

    @property
    def passed(self) -> bool:
        return self.goal_reached and not self.violations

    @property
    def exit_code(self) -> int:
        """0 when every monitor holds and the goal is reached, else 1 (DESIGN.md section 6)."""
        return 0 if self.passed else 1

    def guarantee_violations(self) -> list[Violation]:
        return [v for v in self.violations if v.kind is Kind.GUARANTEE]

    def monitors_fired(self) -> list[str]:
        """Names of the monitors that fired, first event first, each once."""
        seen: list[str] = []
        for v in self.violations:
            if v.monitor not in seen:
                seen.append(v.monitor)
        return seen

    def table(self) -> str:
        head = f"{'k':>3} {'e':>3} {'q':>6} {'s':>6} {'p':>5} {'apex m/s':>9} {'len m':>7}  verdict"
        lines = [head]
        for r in self.rows:
            apex = "-" if r.apex_velocity is None else f"{r.apex_velocity:.3f}"
            length = "-" if r.step_length is None else f"{r.step_length:.3f}"
            lines.append(f"{r.k:>3} {r.e:>3} {r.q:>6} {r.s:>6} {r.p:>5} {apex:>9} {length:>7}"
                         f"  {r.verdict}")
        return "\n".join(lines)

    def summary(self) -> str:
        verdict = "PASS" if self.passed else "FAIL"
        first = self.violations[0] if self.violations else None
        lines = [
            f"{verdict} {self.scenario} ({self.planner}): {len(self.rows)} steps, goal "
            f"{'reached' if self.goal_reached else 'not reached'}, fell={self.fell}, "
            f"QP failures {self.qp_failures}, CoM RMS {100 * self.com_rms:.2f} cm, "
            f"RTF {self.real_time_factor:.2f} ({self.sim_s:.2f} s simulated), "
            f"{len(self.replans)} replans",
        ]
        if first is not None:
            lines.append(f"first violation: {first}")
            more = len(self.violations) - 1
            if more:
                lines.append(f"  and {more} more from: {', '.join(self.monitors_fired())}")
        return "\n".join(lines)

    def to_json(self) -> dict[str, Any]:
        def num(x: float | None) -> float | None:
            return None if x is None or not math.isfinite(x) else float(x)

        return {
            "scenario": self.scenario, "planner": self.planner, "passed": self.passed,
            "goal_reached": self.goal_reached, "fell": self.fell,
            "qp_failures": self.qp_failures, "com_rms": num(self.com_rms),
            "real_time_factor": num(self.real_time_factor), "sim_s": self.sim_s,
            "wall_s": self.wall_s, "apex_error": num(self.apex_error),
            "length_error": num(self.length_error), "replans": len(self.replans),
            "monitors_fired": self.monitors_fired(),
            "guarantee_violations": len(self.guarantee_violations()),
            "violations": [
                {"monitor": v.monitor, "clause": v.clause, "kind": str(v.kind), "step": v.step,
                 "time": num(v.time), "message": v.message} for v in self.violations
            ],
            "steps": [
                {"k": r.k, "e": r.e, "q": r.q, "s": r.s, "p": r.p,
                 "apex_velocity": num(r.apex_velocity), "step_length": num(r.step_length),
                 "verdict": r.verdict} for r in self.rows
            ],
        }


Progress = Callable[[float, float, int, int], None]
"""Called now and then with (simulated time [s], planned length [s], step k, steps K)."""


class _Recorder:
    """MCAP log and video of a run; reads the driver and the executive, never acts."""

    def __init__(self, driver: ScenarioDriver, executive: Executive | None,
                 log: McapLog | None, video: VideoRecorder | None, scenario: str) -> None:
        self.driver = driver
        self.executive = executive
        self.log = log
        self.video = video
        self.scenario = scenario
        self.ticks = 0
        self.n_decisions = 0
        self.n_violations = 0
        self.n_records = 0
        m = driver.model
        self.bodies = [b for b in range(1, m.nbody) if m.body(b).name.startswith(ROBOT_PREFIX)]
        self.names = [m.body(b).name for b in self.bodies]
        self.root = driver.controller.index.root_body
        self.status = "ok"

    def tick(self, d: mujoco.MjData, tau: float) -> None:
        self.ticks += 1
        t = float(d.time)
        drv = self.driver
        if self.log is not None:
            self.flush(t)
            if self.ticks % LOG_EVERY == 0:
                self._log_state(d, t, tau)
            if self.ticks % TF_EVERY == 0:
                for b, name in zip(self.bodies, self.names, strict=True):
                    self.log.frame_transform(t, "world", name, d.xpos[b], d.xquat[b])
        violations = drv.violations
        if len(violations) > self.n_violations:
            self.status = f"{violations[-1].monitor} {violations[-1].clause}"
        if self.video is not None and self.video.due(t):
            k = drv.current_step
            cmd = drv.commands[k] if k < len(drv.commands) else None
            step = (f"step {k} e={cmd.e} q={cmd.q} s={cmd.s} p={cmd.p}" if cmd is not None
                    else "final stop")
            self.video.capture(d, f"{self.scenario}  t={t:5.2f} s  {step}  monitors: "
                                  f"{self.status}")

    def flush(self, t: float) -> None:
        """Log the discrete events (decisions, finished steps, monitor events) not yet logged."""
        log = self.log
        assert log is not None
        ex = self.executive
        if ex is not None:
            for dec in ex.decisions[self.n_decisions:]:
                log.write("/automaton", dec.t, dict(k=dec.step.k, t=dec.t,
                                                     state=-1 if dec.state is None else dec.state,
                                                     **dec.step.valuation()))
            self.n_decisions = len(ex.decisions)
        else:
            while self.n_decisions < min(self.driver.current_step + 1, len(self.driver.commands)):
                c = self.driver.commands[self.n_decisions]
                step = DiscreteStep(c.k, c.e, c.q, c.s, c.p)
                log.write("/automaton", t, dict(k=c.k, t=t, state=-1, **step.valuation()))
                self.n_decisions += 1
        records = self.driver.records
        grid = self.driver.grid
        for rec in records[self.n_records:]:
            m = rec.measurement
            q = self.driver.commands[m.k].q
            cell = grid.cell(q)
            log.write("/keyframe", m.t_end, dict(
                k=m.k, t=m.t_end, q=q.name,
                apex_velocity=float("nan") if m.apex_velocity is None else m.apex_velocity,
                step_length=float("nan") if m.step_length is None else m.step_length,
                v_cell=[cell.v_lo, cell.v_hi], l_cell=[cell.l_lo, cell.l_hi]))
        self.n_records = len(records)
        violations = self.driver.violations
        for v in violations[self.n_violations:]:
            self.monitor_event(v)
        self.n_violations = len(violations)

    def monitor_event(self, v: Violation) -> None:
        if self.log is None:
            return
        t = 0.0 if v.time != v.time else v.time
        self.log.write("/monitor", t, dict(t=t, monitor=v.monitor, clause=v.clause,
                                           kind=str(v.kind), step=v.step, message=v.message,
                                           values={k: str(x) for k, x in v.values.items()}))

    def _log_state(self, d: mujoco.MjData, t: float, tau: float) -> None:
        log = self.log
        assert log is not None
        drv = self.driver
        ref = drv.last_reference
        info = drv.last_info
        com = d.subtree_com[self.root]
        vcom = drv.last_com_velocity
        log.write("/com", t, dict(t=t, com=com.tolist(),
                                  com_ref=[] if ref is None else ref.com_pos.tolist(),
                                  vcom=[] if vcom is None else vcom.tolist(),
                                  vcom_ref=[] if ref is None else ref.com_vel.tolist()))
        log.write("/robot/state", t, dict(t=t, qpos=d.qpos.tolist(), qvel=d.qvel.tolist(),
                                          ctrl=d.ctrl.tolist()))
        contacts = drv.last_contacts
        if contacts is not None:
            log.write("/contacts", t, dict(t=t, limbs=sorted(contacts.limbs),
                                           world=sorted({w for _, w in contacts.pairs})))
        if info is not None:
            qp = info.qp
            log.write("/qp", t, dict(t=t, status=str(qp.status), solve_us=1e6 * qp.solve_s,
                                     build_us=1e6 * qp.build_s, iterations=qp.iterations,
                                     fallback=bool(qp.fallback)))


def _cell_errors(driver_grid: KeyframeGrid, result: DriveResult,
                 commands: tuple) -> tuple[float, float]:
    apex_err = length_err = 0.0
    for rec in result.steps:
        m = rec.measurement
        q = commands[m.k].q
        if q.special is not None:
            continue
        v, length = driver_grid.value(q)
        if m.apex_velocity is not None:
            apex_err = max(apex_err, abs(m.apex_velocity - v))
        if m.step_length is not None:
            length_err = max(length_err, abs(m.step_length - length))
    return apex_err, length_err


def make_strategy(automaton: Automaton | None, spec: GR1Spec) -> Strategy:
    """The strategy for ``spec``: the given automaton, or one synthesized now (fast: ~0.04 s
    for N = 3). Raises WblError when the spec is unrealizable or lacks the WBL variables."""
    from wbl_mujoco.synth import extract, solve

    names = set(spec.variables)
    missing = sorted({"e", "q", "s", "p"} - names)
    if missing:
        raise WblError(f"spec {spec.name}: the robot needs the variables e, q, s, p; missing "
                       f"{', '.join(missing)}")
    if automaton is None:
        sol = solve(spec)
        if not sol.realizable:
            raise WblError(f"spec {spec.name} is unrealizable: no planner to run "
                           "(`wbl synth --spec` shows the diagnosis)")
        automaton, _ = extract(sol)
    return Strategy(automaton, spec)


def run_scenario(
    scenario: Scenario,
    planner: str = "automaton",
    spec: GR1Spec | None = None,
    automaton: Automaton | None = None,
    grid: KeyframeGrid | None = None,
    video: Path | None = None,
    mcap: Path | None = None,
    progress: Progress | None = None,
    observer: Callable[[ScenarioDriver, mujoco.MjData], None] | None = None,
    duration: float | None = None,
) -> RunReport:
    """Run ``scenario`` in closed loop with ``planner`` (one of :data:`PLANNERS`);
    ``observer`` (read only, e.g. :class:`~wbl_mujoco.run.probe.WindowProbe`) sees the driver
    and the MuJoCo state after every control tick; ``duration`` [s] of simulated time ends
    the run early (a test of its first steps; the goal monitor then reports the feet short of
    the last tread), None runs it to its end."""
    from wbl_mujoco.spec.wbl import wbl_spec

    if planner not in PLANNERS:
        raise WblError(f"planner must be one of {', '.join(PLANNERS)}, got {planner!r}")
    grid = grid or KeyframeGrid(3)
    spec = spec or wbl_spec(grid.n, "env")
    params = WALK_PARAMS
    scene = build_scene(scenario)
    if scene.handles:  # the grasp's contact exclusions, once, for every reader of the model
        scene = grasp_model(scene)
    executive: Executive | None = None
    if planner == "open-loop":
        commands = open_loop_commands(scenario, grid)
        plan_treads = nominal_world(scenario).treads
        waits: dict[int, float] = {}
    else:
        decider = (AutomatonDecider(make_strategy(automaton, spec)) if planner == "automaton"
                   else RuleDecider("greedy", GREEDY_TABLE))
        executive = Executive(scene, decider, grid, params)
        d0 = mujoco.MjData(scene.model)
        scene.reset(d0)
        mujoco.mj_forward(scene.model, d0)
        commands = executive.start(d0)
        plan_treads = scenario.treads
        waits = executive.waits
    if not commands:
        raise WblError(f"{scenario.source}: the robot senses no step from its start tread")
    try:
        driver = ScenarioDriver(scene, commands, grid, params, hook=executive, waits=waits,
                                plan_treads=plan_treads)
    except PlanError as exc:  # a valid scenario the planner cannot plan: its failure, exit 1
        # the continuous layer cannot realise the discrete steps: a relation failure (not a
        # spec guarantee: the automaton's steps are fine)
        v = Violation("planner", "plan", Kind.RELATION, 0, 0.0, {},
                      f"cannot plan the first {len(commands)} steps: {exc}")
        return RunReport(scenario.name, planner, (), (v,), False, False, 0, math.nan,
                         math.nan, 0.0, 0.0, math.nan, math.nan)

    log = McapLog(mcap) if mcap is not None else None
    rec = None
    extra: list[Violation] = []
    result: DriveResult | None = None
    try:
        vid = (VideoRecorder(video, scene.model,
                             tracking_camera(driver.controller.index.root_body))
               if video is not None else None)
        try:
            rec = _Recorder(driver, executive, log, vid, scenario.name)

            def on_tick(d: mujoco.MjData, tau: float) -> None:
                rec.tick(d, tau)
                if observer is not None:
                    observer(driver, d)
                if progress is not None and rec.ticks % 250 == 0:
                    progress(float(d.time), driver.t0 + driver.plan.t_end,
                             driver.current_step, len(driver.commands))

            try:
                result = driver.run(duration=duration, on_tick=on_tick)
            except AssumptionViolated as exc:
                k = len(executive.decisions) if executive is not None else 0
                extra.append(Violation("spec", exc.clause or "env", Kind.ASSUMPTION,
                                       k, float(driver.data.time), {}, str(exc)))
            except PlanError as exc:
                extra.append(Violation("planner", "plan", Kind.RELATION,
                                       len(driver.commands), float(driver.data.time), {},
                                       f"replanning failed: {exc}"))
        finally:
            if vid is not None:
                vid.close()
        trace = (executive.trace if executive is not None else
                 [DiscreteStep(c.k, c.e, c.q, c.s, c.p)
                  for c in driver.commands[:len(driver.records)]])
        times = ([dec.t for dec in executive.decisions] if executive is not None else
                 [r.measurement.t_start for r in driver.records])
        spec_monitor = SpecMonitor(spec)
        for st, t in zip(trace, times, strict=True):
            extra += spec_monitor.observe(st.k, st.valuation(), t)
        if log is not None and rec is not None:
            rec.flush(float(driver.data.time))
            for v in extra:
                rec.monitor_event(v)
    finally:
        if log is not None:
            log.close()
    return _report(scenario, planner, driver, executive, result, extra, grid)


def _report(scenario: Scenario, planner: str, driver: ScenarioDriver,
            executive: Executive | None, result: DriveResult | None, extra: list[Violation],
            grid: KeyframeGrid) -> RunReport:
    drive_violations = list(result.violations) if result is not None else list(
        driver.violations)
    violations = sorted(drive_violations + extra,
                        key=lambda v: (math.inf if v.time != v.time else v.time))
    measured = {r.measurement.k: r.measurement
                for r in (result.steps if result is not None else driver.records)}
    trace = executive.trace if executive is not None else [
        DiscreteStep(c.k, c.e, c.q, c.s, c.p) for c in driver.commands if c.k in measured]
    rows = []
    for st in trace:
        m = measured.get(st.k)
        fired = sorted({v.monitor for v in violations if v.step == st.k})
        val = st.valuation()
        rows.append(StepRow(st.k, val["e"], val["q"], val["s"], val["p"],
                            None if m is None else m.apex_velocity,
                            None if m is None else m.step_length,
                            "ok" if not fired else "FAIL " + ",".join(fired)))
    goal_missed = any(v.monitor == "goal" for v in violations)
    fell = result.fell if result is not None else False
    reached = result is not None and not fell and not goal_missed
    apex_err, len_err = (_cell_errors(grid, result, driver.commands) if result is not None
                         else (math.nan, math.nan))
    sim_s = result.sim_s if result is not None else float(driver.data.time)
    wall_s = result.wall_s if result is not None else math.nan
    return RunReport(
        scenario=scenario.name, planner=planner, rows=tuple(rows), violations=tuple(violations),
        goal_reached=reached, fell=fell,
        qp_failures=result.qp_failures if result is not None else driver.controller.qp_failures,
        com_rms=result.com_rms if result is not None else math.nan,
        real_time_factor=result.real_time_factor if result is not None else math.nan,
        sim_s=sim_s, wall_s=wall_s, apex_error=apex_err, length_error=len_err,
        replans=result.replans if result is not None else (),
    )

