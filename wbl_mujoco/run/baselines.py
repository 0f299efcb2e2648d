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

from wbl_mujoco.phase_space import KeyframeGrid, StepCommand
from wbl_mujoco.phase_space.commands import DEFAULT_ACTION
from wbl_mujoco.spec.vocabulary import MODE_OF_ACTION, EnvAction, SysAction
from wbl_mujoco.world.scenario import Scenario
from wbl_mujoco.world.steps import intended_steps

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
    """The open-loop baseline's commands (module docstring) and the treads they are planned
    on are ``nominal_world(scenario).treads``."""
    out = []
    for st in intended_steps(nominal_world(scenario), grid):
        s = OPEN_LOOP_TABLE[st.e]
        out.append(StepCommand(st.k, st.e, st.q, s, MODE_OF_ACTION[s], st.from_tread,
                               st.to_tread))
    return tuple(out)
