"""Exceptions of wbl_mujoco.

Every error a user can cause by their input derives from :class:`WblError`; the CLI prints such
an error on one line and exits with code 2. Any other exception is a bug and keeps its traceback.
"""

from __future__ import annotations

from typing import Any


class WblError(Exception):
    """Root of all project errors caused by user input or an impossible request."""


class SpecError(WblError):
    """A specification is malformed: a parse error, an unknown variable, a type mismatch.

    Attributes:
        source: file name or "<string>" the text came from.
        line: 1-based line of the error, or None when not tied to a position.
        column: 1-based column of the error, or None.
    """

    def __init__(
        self,
        message: str,
        *,
        source: str | None = None,
        line: int | None = None,
        column: int | None = None,
    ) -> None:
        self.source = source
        self.line = line
        self.column = column
        self.reason = message
        where = ""
        if source is not None:
            where = source
            if line is not None:
                where += f":{line}"
                if column is not None:
                    where += f":{column}"
            where += ": "
        super().__init__(f"{where}{message}")


class Unrealizable(WblError):
    """A GR(1) specification has no winning strategy for the system.

    Attributes:
        diagnosis: human-readable explanation in the specification's own names, naming the
            initial condition that failed and the environment states and moves that defeat
            the system.
    """

    def __init__(self, diagnosis: str) -> None:
        self.diagnosis = diagnosis
        super().__init__(f"specification is unrealizable: {diagnosis}")


class AssumptionViolated(WblError):
    """The environment inputs given to a strategy break an environment assumption.

    Attributes:
        clause: label of the violated clause (e.g. "S0"), or "init".
    """

    def __init__(self, message: str, clause: str | None = None) -> None:
        self.clause = clause
        super().__init__(message)


class ScenarioError(WblError):
    """A scenario file is malformed or its sequence breaks an environment assumption."""


class UnknownScenario(ScenarioError):
    """A named scenario does not exist; the message lists the ones that do."""

    def __init__(self, name: str, available: list[str]) -> None:
        self.name = name
        self.available = sorted(available)
        super().__init__(
            f"unknown scenario {name!r}; available: {', '.join(self.available) or '(none)'}"
        )


class QPInfeasible(WblError):
    """The whole-body QP has no solution.

    Attributes:
        problem: the QP data (matrices, bounds) that failed, for post-mortem inspection.
        status: solver status string.
    """

    def __init__(self, message: str, problem: Any = None, status: str | None = None) -> None:
        self.problem = problem
        self.status = status
        super().__init__(message)


class OutputError(WblError):
    """An output path cannot be written (missing folder, permissions)."""
