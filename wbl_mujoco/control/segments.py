"""Walks between swings: how the scenario driver splits a step sequence at its PM steps.

The phase-space planner plans walking steps (PIPM, MMCM, SLM) as one trajectory from rest to
rest; a PM step is run by its own mode controller
(:class:`~wbl_mujoco.control.pm_swing.PendulumSwing`) from a standing start. So the driver
walks in *segments*: the steps up to a PM step are planned as one walk whose final stop puts
the feet at the gap's edge; the swing takes the robot from there to rest on the far tread, on
the feet where the next walk starts; and so on. Step indices stay global (the discrete trace);
each walk is planned with its own commands renumbered from 0.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping, Sequence
from dataclasses import dataclass

from wbl_mujoco.phase_space import PlannerParams, StepCommand
from wbl_mujoco.spec.vocabulary import Mode
from wbl_mujoco.world.scenario import Tread


@dataclass(frozen=True)
class Segment:
    """Steps k0..k1-1 of a step sequence walked as one plan.

    Attributes:
        k0: global index of its first step.
        k1: one past its last step: the PM step that follows it, or the sequence's length.
        swing_after: a PM step (k1) follows the walk.
    """

    k0: int
    k1: int
    swing_after: bool

    def local(self, k: int) -> int:
        """The walk's own index of global step k."""
        return k - self.k0


def segment_at(commands: Sequence[StepCommand], k0: int) -> Segment:
    """The walk starting at step ``k0``: up to the next PM step or the end."""
    k1 = next((c.k for c in commands[k0:] if c.p is Mode.PM), len(commands))
    return Segment(k0, k1, k1 < len(commands))


def local_commands(commands: Sequence[StepCommand], seg: Segment) -> tuple[StepCommand, ...]:
    """The walk's commands, renumbered from 0 (the planner's numbering)."""
    return tuple(dataclasses.replace(c, k=c.k - seg.k0) for c in commands[seg.k0:seg.k1])


def local_waits(waits: Mapping[int, float], seg: Segment) -> dict[int, float]:
    """SLM waits of the walk's steps, keyed by the walk's own index."""
    return {k - seg.k0: w for k, w in waits.items() if seg.k0 <= k < seg.k1}


def edge_foothold(tread: Tread, p: PlannerParams) -> float:
    """The foothold x [m] nearest the tread's far edge that keeps the sole on it (the stance
    a swing starts from: the handle hangs over the gap beyond that edge)."""
    return tread.x_end - (p.foot_half_length + p.foothold_margin)
