"""Errors of the phase-space planner (all :class:`~wbl_mujoco.exceptions.WblError`)."""

from __future__ import annotations

from wbl_mujoco.exceptions import WblError


class PlanError(WblError):
    """A step sequence cannot be planned: curves that do not intersect, a foothold off its
    tread, forces outside the friction cones, inconsistent step commands."""


class ModeNotConfigured(PlanError):
    """A locomotion mode was used before its parameters were set."""

    def __init__(self, mode: str, missing: str) -> None:
        self.mode = mode
        self.missing = missing
        super().__init__(f"{mode}: {missing} not set; call set_parameters() first")
