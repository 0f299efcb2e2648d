r"""The executive: the discrete layer of the closed loop (DESIGN.md section 1, paper Section VI).

At each step boundary k (the plan clock entering step k) the executive

1. senses the environment's move (e_k, q_k) from the robot's measured stance
   (:mod:`.perception`: ray casts on the MuJoCo scene);
2. asks the decider (the synthesized automaton, or a baseline) for (s_k, p_k) and commits the
   discrete step γ_k = (q_k, p_k, e_k, s_k) to the trace;
3. senses the moves it can see beyond step k and predicts their answers on a fork of the
   decider; the phase-space planner needs them (step k's trajectory ends in the contact switch
   to step k+1, and the plan of a step depends on its neighbours);
4. when the committed or predicted commands differ from the ones the running plan was made
   for (a human stepped in, a prediction was wrong), hands the driver a :class:`Replan`.

A stop (p = SLM) waits at rest until the sensor sees the landing tread clear: the plan is made
with an open wait (:data:`OPEN_WAIT_S`), and while the robot holds, the tread is sensed every
:data:`HOLD_SENSE_S`; when it is clear the wait is cut so that the relaunch starts
``human_margin_s`` later (a :class:`Replan` with the new wait), and when the wait runs low with
the tread still taken it is extended.

The executive never looks at the scenario's events (cracks, humans, their timing): only at the
sensor and at the tread map (for indices and heights the planner plans on). Nothing here branches
on the scenario.
"""

from __future__ import annotations

from dataclasses import dataclass

import mujoco

from wbl_mujoco.control.drive_result import Replan
from wbl_mujoco.phase_space import KeyframeGrid, Plan, PlannerParams, StepCommand
from wbl_mujoco.run.deciders import Decider
from wbl_mujoco.run.perception import KeyframeRule, Move, sense_ahead, sensed_move, tread_at
from wbl_mujoco.run.trace import DiscreteStep
from wbl_mujoco.spec.vocabulary import EnvAction, Mode
from wbl_mujoco.world.scene import Scene
from wbl_mujoco.world.sensing import TerrainSensor

OPEN_WAIT_S = 20.0
"""Wait [s] a stop is first planned with (and extended by): the stop ends on sensing, this only
bounds the plan."""

HOLD_SENSE_S = 0.1
"""Sensing period [s] while a stop holds."""

HORIZON_MOVES = 6
"""Moves sensed and planned beyond the current step (a receding horizon, about 3.5 m of
staircase: what a head-mounted depth sensor sees). The planner needs at least the next move
(step k ends in the contact switch into step k+1); measured on paper_fig6, a horizon of 3 or
more leaves the plan of the current normal step unchanged when a move enters the horizon
(differences of centimetres remain next to stops and swings, which the blend of
:data:`~wbl_mujoco.control.driver.BLEND_S` absorbs). A longer horizon only costs planning time
and carries planner failures from far ahead into the present."""

LOOK_AHEAD_S = 0.1
"""Period [s] of sensing the moves ahead within a step (a human stepping in is seen as soon
as it is over a tread ahead, not only at the next step boundary)."""


@dataclass(frozen=True)
class Decision:
    """A committed discrete step and what the executive knew.

    Attributes:
        step: γ_k.
        t: simulation time of the commitment [s].
        state: automaton state index after the reaction (None for a rule decider).
        replanned: the commitment changed the commands the plan was made for.
    """

    step: DiscreteStep
    t: float
    state: int | None
    replanned: bool


class Executive:
    """Sense -> decide -> (re)plan at step boundaries; see the module docstring.

    Args:
        scene: the compiled world (the sensor casts rays on its model).
        decider: who answers the moves.
        grid: the keyframe grid.
        params: planner parameters (for ``settle_s``, ``close_s``, ``human_margin_s``).
    """

    def __init__(self, scene: Scene, decider: Decider, grid: KeyframeGrid,
                 params: PlannerParams) -> None:
        self.scene = scene
        self.decider = decider
        self.grid = grid
        self.params = params
        self.treads = scene.scenario.treads
        self.sensor = TerrainSensor(scene.model)
        self.rule = KeyframeRule(grid)
        self.decisions: list[Decision] = []
        self.commands: tuple[StepCommand, ...] = ()
        self.waits: dict[int, float] = {}
        self.replans = 0
        self._k = -1
        self._next_sense = 0.0
        self._next_look = 0.0
        self._committed: tuple[Move, KeyframeRule] | None = None

    def __repr__(self) -> str:
        return (f"Executive({self.decider.name}, {len(self.decisions)} steps committed, "
                f"{self.replans} replans)")

    @property
    def trace(self) -> list[DiscreteStep]:
        """The committed discrete execution γ_0..γ_k."""
        return [d.step for d in self.decisions]

    # -- prediction -------------------------------------------------------------------------
    def _commands(self, moves: list[Move], k0: int, decider: Decider) -> list[StepCommand]:
        out = []
        for i, m in enumerate(moves):
            s, p = decider.react(m.e, m.q)
            out.append(StepCommand(k0 + i, m.e, m.q, s, p, m.from_tread, m.to_tread))
        return out

    def _stance_tread(self, data: mujoco.MjData) -> int | None:
        x, _ = self.sensor.stance(data)
        return tread_at(self.treads, x)

    def start(self, data: mujoco.MjData) -> tuple[StepCommand, ...]:
        """The commands predicted from the initial state (nothing committed yet)."""
        cur = self._stance_tread(data)
        if cur is None:
            return ()
        moves = sense_ahead(self.sensor, data, self.treads, cur, self.rule,
                            max_moves=HORIZON_MOVES + 1)
        self._drop_open_end(moves)
        self.commands = tuple(self._commands(moves, 0, self.decider.fork()))
        self._open_waits()
        return self.commands

    def _open_waits(self) -> None:
        for c in self.commands:
            if c.p is Mode.SLM:
                self.waits.setdefault(c.k, OPEN_WAIT_S)

    # -- the loop's hook ----------------------------------------------------------------------
    def update(self, k: int, data: mujoco.MjData, tau: float, plan: Plan,
               k0: int = 0) -> Replan | None:
        """Called by the driver every control tick with the current step k (global) and the
        current walk's plan, whose step 0 is step ``k0``."""
        if k != self._k:
            self._k = k
            self._next_look = tau + LOOK_AHEAD_S
            if k < len(self.commands):
                return self._boundary(k, data)
            return self._extend(k, data, tau, plan)
        if self._committed is None:
            return None
        if k >= len(self.commands):
            if tau < self._next_look:
                return None
            self._next_look = tau + LOOK_AHEAD_S
            return self._extend(k, data, tau, plan)
        if self.commands[k].p is Mode.SLM and tau >= self._next_sense:
            self._next_sense = tau + HOLD_SENSE_S
            out = self._hold(k, data, tau, plan, k0)
            if out is not None:
                return out
        if tau >= self._next_look:
            self._next_look = tau + LOOK_AHEAD_S
            return self._look_ahead(k, data, "ahead")
        return None

    def _boundary(self, k: int, data: mujoco.MjData) -> Replan | None:
        t = float(data.time)
        planned = self.commands[k]
        # the step starts where the previous one ended; sensed from the measured stance when
        # the robot stands there, from that tread otherwise (a late or short landing: the
        # relation monitor judges the landing, the chain of treads stays the plan's)
        cur = planned.from_tread
        if self._stance_tread(data) == cur:
            sensed = self.sensor.sense(data)
        else:
            tread = self.treads[cur]
            sensed = self.sensor.sense(data, tread.x_center, tread.height)
        move = sensed_move(sensed, cur, self.treads, self.rule) if sensed is not None else None
        if move is None:  # nothing sensible to sense (off the map): keep the plan's move
            move = Move(planned.e, planned.q, planned.from_tread, planned.to_tread)
        s, p = self.decider.react(move.e, move.q)
        cmd = StepCommand(k, move.e, move.q, s, p, move.from_tread, move.to_tread)
        self._committed = (move, self.rule.copy())
        self.rule.advance(move.e, move.q)
        changed_k = cmd != planned
        self.decisions.append(Decision(DiscreteStep(k, cmd.e, cmd.q, cmd.s, cmd.p), t,
                                       self.decider.state, changed_k))
        if cmd.p is Mode.SLM:
            self._next_sense = 0.0
        self.commands = self.commands[:k] + (cmd,) + self.commands[k + 1:]
        out = self._look_ahead(k, data, f"step {k}: sensed {cmd.e}/{cmd.q}")
        if out is None and changed_k:
            out = self._replan(k, f"step {k}: sensed {cmd.e}/{cmd.q}")
        return out

    def _extend(self, k: int, data: mujoco.MjData, tau: float, plan: Plan) -> Replan | None:
        """In the final stop after the last command (k = len(commands)): the moves past it,
        when the sensor now sees some, their first one committed at once as step k.

        The sensed chain can dead-end: after some moves S5 allows the step onto the tread ahead
        only out of a stop, and the stop is for a human who steps onto that tread while the
        robot comes to rest (``random_50`` draw 3: tread 8, 0.6 m after 0.5 m treads, after
        ``mu`` at q1_0). The walk then ends in the final stop before the tread; when the human
        is seen, the stop, the step onto the tread and the moves beyond it continue the run:
        the walk's plan is made again with them, its footholds kept, the robot braking in the
        final stop now braking in that stop. Only until the final stop's closing swing lifts its
        foot: the stop closes its free foot ahead of the stance foot, the final stop beside it
        (a walk that starts from the closed stance is not built)."""
        if self._committed is None or tau >= plan.final_closing_start():
            return None
        out = self._look_ahead(k - 1, data, f"final stop: moves past step {k - 1} sensed")
        if out is None or k >= len(self.commands):
            return out
        return self._boundary(k, data) or out

    def _look_ahead(self, k: int, data: mujoco.MjData, why: str) -> Replan | None:
        """Sense the moves after the committed step k; a Replan when they changed."""
        assert self._committed is not None
        move, rule = self._committed
        ahead = sense_ahead(self.sensor, data, self.treads, move.from_tread, rule,
                            first=move, max_moves=HORIZON_MOVES + 1)[1:]
        self._drop_open_end(ahead)
        new = self.commands[:k + 1] + tuple(self._commands(ahead, k + 1, self.decider.fork()))
        if (new[-1].p is Mode.SLM or (new[-1].p is Mode.PM and not self._onto_last(new[-1]))
                or new == self.commands):
            return None
        self.commands = new
        return self._replan(k, why)

    def _onto_last(self, move: Move | StepCommand) -> bool:
        """The move lands on the map's last tread (nothing is planned after it)."""
        return move.to_tread == len(self.treads) - 1

    def _drop_open_end(self, moves: list[Move]) -> None:
        """The planner ends a walk on a normal step: a swing or stop at the end of what the
        sensor sees waits until the move after it is seen; a swing onto the last tread stays
        (the robot lands there and stands)."""
        while moves and moves[-1].e in (EnvAction.SC, EnvAction.HA) and not (
                moves[-1].e is EnvAction.SC and self._onto_last(moves[-1])):
            moves.pop()

    def _replan(self, k: int, why: str) -> Replan:
        self.waits = {j: w for j, w in self.waits.items() if j <= k}
        self._open_waits()
        self.replans += 1
        return Replan(self.commands, dict(self.waits), why)

    def _hold(self, k: int, data: mujoco.MjData, tau: float, plan: Plan,
              k0: int) -> Replan | None:
        hold = next((s for s in plan.segments if s.k == k - k0 and s.label == "hold"), None)
        if hold is None or not hold.t0 <= tau < hold.t1:
            return None
        p = self.params
        closed = hold.t0 + 2.0 * p.settle_s + p.close_s  # the free foot has closed beside
        if tau < closed:
            return None
        sensed = self.sensor.sense(data)
        if sensed is not None and not sensed.human:
            wait = max(0.0, tau - closed)
            if wait >= self.waits.get(k, OPEN_WAIT_S) - 1e-9:
                return None
            self.waits[k] = wait
            self.replans += 1
            return Replan(self.commands, dict(self.waits), f"step {k}: way clear at {tau:.2f} s")
        if hold.t1 - tau < 1.0:  # still taken near the planned relaunch: wait longer
            self.waits[k] = self.waits.get(k, OPEN_WAIT_S) + OPEN_WAIT_S
            self.replans += 1
            return Replan(self.commands, dict(self.waits), f"step {k}: still taken, waiting")
        return None
