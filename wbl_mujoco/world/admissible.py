"""Environment-assumption checks of one discrete move, by the WBL spec's own clauses.

The world layer never restates S0, S5, S5', S6, S7 or the env initial condition: it asks the
spec (:func:`wbl_mujoco.spec.wbl.wbl_spec`) which labelled environment clauses a move breaks.
"""

from __future__ import annotations

from functools import lru_cache
from typing import Any

from wbl_mujoco.spec.vocabulary import EnvAction, Keyframe


@lru_cache(maxsize=8)
def _spec(levels: int) -> Any:
    from wbl_mujoco.spec.wbl import wbl_spec

    return wbl_spec(levels=levels)


def assignment(e: EnvAction, q: Keyframe) -> dict[str, str]:
    """The spec's value names for (e, q): {"e": "mu", "q": "q1_1"}."""
    return {"e": e.value, "q": q.name}


def env_violations(
    prev: tuple[EnvAction, Keyframe] | None, cur: tuple[EnvAction, Keyframe], levels: int
) -> list[str]:
    """Labels of the environment clauses that the move prev -> cur breaks ([] = admissible).

    ``prev`` None checks the environment's initial condition on ``cur`` (label "env_init").
    """
    p = None if prev is None else assignment(*prev)
    return list(_spec(levels).env_violations(p, assignment(*cur)))
