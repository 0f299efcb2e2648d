"""The two baselines of ``wbl bench`` (issue #6), beside the synthesized automaton.

- **open loop**: the plan made before the run from the tread map alone, as if no event
  happened: every step onto the next tread with the map's rise class and the environment's
  keyframe rule, answered by the fixed table :data:`OPEN_LOOP_TABLE`; the run never senses.
  Cracks and humans are events (the map does not show them), so it plans a normal step onto a
  cracked tread and walks on through a human.
- **greedy**: senses like the executive and answers each move by the hand-written rule table
  :data:`GREEDY_TABLE`: swing over a crack, stop for a human, and a plain walking step
  (no arm contact) for every rise, the locally obvious rule. It breaks S1 on a huge rise
  (the spec asks for the hind arm on hu and the fore arm on hd).
"""

from __future__ import annotations

import dataclasses
from types import MappingProxyType

from wbl_mujoco.exceptions import ScenarioError
from wbl_mujoco.phase_space import KeyframeGrid, StepCommand
from wbl_mujoco.phase_space.commands import DEFAULT_ACTION
from wbl_mujoco.spec.vocabulary import MODE_OF_ACTION, EnvAction, Keyframe, SysAction
from wbl_mujoco.world.scenario import Scenario
from wbl_mujoco.world.steps import rise_class

OPEN_LOOP_TABLE = DEFAULT_ACTION
"""e -> s of the open-loop plan (a valid answer for each action; it only ever sees rises)."""

GREEDY_TABLE: MappingProxyType[EnvAction, SysAction] = MappingProxyType({
    EnvAction.MD: SysAction.LH_AN,
    EnvAction.MU: SysAction.LH_AN,
    EnvAction.HU: SysAction.LH_AN,
    EnvAction.HD: SysAction.LH_AN,
    EnvAction.SC: SysAction.LN_AF,
    EnvAction.HA: SysAction.LD_AF,
})


def nominal_world(scenario: Scenario) -> Scenario:
    """The scenario as the map shows it before the run: no cracks, no humans."""
    treads = tuple(dataclasses.replace(t, crack=False, human_s=None) for t in scenario.treads)
    return dataclasses.replace(scenario, treads=treads)


def open_loop_commands(scenario: Scenario, grid: KeyframeGrid) -> tuple[StepCommand, ...]:
    """The open-loop baseline's commands: one step onto each next tread of
    ``nominal_world(scenario)`` (the treads they are planned on) with the rise class of the
    map, the nominal apex-velocity level and the step-length level of the tread's length, and
    s from :data:`OPEN_LOOP_TABLE`. The environment's keyframe rule is not applied: this plan is
    not an environment move, and without the events it may not be an admissible one."""
    world = nominal_world(scenario)
    v = grid.nominal.v
    out = []
    for j in range(1, len(world.treads)):
        t = world.treads[j]
        level = grid.level_of_step_length(t.length)
        if level is None:
            raise ScenarioError(f"{scenario.source}: tread {j}.length: range: length "
                                f"{t.length:g} m is outside every step-length cell")
        e = rise_class(t.rise)
        s = OPEN_LOOP_TABLE[e]
        out.append(StepCommand(j - 1, e, Keyframe(v, level), s, MODE_OF_ACTION[s], j - 1, j))
    return tuple(out)
