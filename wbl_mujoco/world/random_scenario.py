"""``[random]`` scenarios: a seeded walk through the environment's allowed moves.

At every step the generator lists the moves (e, q) the WBL spec's environment clauses admit
after the previous one (:func:`wbl_mujoco.world.admissible.env_violations`), weights them by the
event probabilities of the file and draws one with a seeded :class:`numpy.random.Generator`.
Each move becomes treads: a normal move a tread with a rise of its class and the length of its
step-length level, ``sc`` a gap (plus the tread after it), ``ha`` a human on the next landing
tread. The tread tables then go through the same validation as a hand-written file.

Weights of the environment actions, with p_mod = 1 - p_huge - p_crack - p_human:
md p_mod p_down, mu p_mod (1 - p_down), hd p_huge p_down, hu p_huge (1 - p_down), sc p_crack,
ha p_human; a normal move keeps the previous step-length level with weight 1 - p_length and
changes it with p_length. When every admissible move has weight 0 they are drawn uniformly.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from wbl_mujoco.phase_space.keyframes import KeyframeGrid
from wbl_mujoco.spec.vocabulary import NORMAL_ENV_ACTIONS, STOP, SWING, EnvAction, Keyframe
from wbl_mujoco.world.admissible import env_violations
from wbl_mujoco.world.parse import MAX_TREADS, fail
from wbl_mujoco.world.steps import choose_keyframe

MODERATE_RISES = (0.02, 0.08)  # [m], |rise| drawn uniformly, rounded to 1 cm
HUGE_RISES = (0.12, 0.18)  # [m]
HUMAN_SECONDS = (1.5, 4.0)  # [s], rounded to 0.5 s

RANDOM_DEFAULTS: dict[str, float] = {
    "p_huge": 0.2,
    "p_crack": 0.06,
    "p_human": 0.06,
    "p_down": 0.5,
    "p_flat": 0.3,
    "p_length": 0.3,
}


@dataclass(frozen=True)
class RandomParams:
    """The ``[random]`` table.

    Attributes:
        treads: number of treads to generate (the start tread included).
        seed: generator seed (defaults to the file's ``seed``).
        p_huge, p_crack, p_human: probabilities of a huge rise, a crack, a human per step.
        p_down: share of downward rises; p_flat: share of flat treads among moderate ups;
        p_length: probability of changing the step-length level when allowed.
    """

    treads: int
    seed: int
    p_huge: float
    p_crack: float
    p_human: float
    p_down: float
    p_flat: float
    p_length: float


def parse_random(source: str, table: dict[str, Any], default_seed: int) -> RandomParams:
    """Check a ``[random]`` table and fill in the defaults."""
    allowed = ("treads", "seed", *RANDOM_DEFAULTS)
    for key in table:
        if key not in allowed:
            raise fail(source, "random", "format",
                       f"unknown key {key!r}; allowed: {', '.join(allowed)}")
    values: dict[str, Any] = {}
    for key in ("treads", "seed"):
        v = table.get(key, 50 if key == "treads" else default_seed)
        if not isinstance(v, int) or isinstance(v, bool):
            raise fail(source, f"random.{key}", "format",
                       f"{key} must be an integer, got {type(v).__name__} {v!r}")
        values[key] = v
    if not 2 <= values["treads"] <= MAX_TREADS:
        raise fail(source, "random.treads", "range",
                   f"treads must be in 2..{MAX_TREADS}, got {values['treads']}")
    if values["seed"] < 0:
        raise fail(source, "random.seed", "range", f"seed must be >= 0, got {values['seed']}")
    for key, default in RANDOM_DEFAULTS.items():
        v = table.get(key, default)
        if isinstance(v, bool) or not isinstance(v, int | float):
            raise fail(source, f"random.{key}", "format",
                       f"{key} must be a number, got {type(v).__name__} {v!r}")
        if not 0.0 <= v <= 1.0:
            raise fail(source, f"random.{key}", "range", f"{key} must be in [0, 1], got {v:g}")
        values[key] = float(v)
    events = values["p_huge"] + values["p_crack"] + values["p_human"]
    if events > 1.0:
        raise fail(source, "random", "range",
                   f"p_huge + p_crack + p_human must be <= 1, got {events:g}")
    return RandomParams(**values)


def _weight(e: EnvAction, p: RandomParams) -> float:
    p_mod = 1.0 - p.p_huge - p.p_crack - p.p_human
    return {
        EnvAction.MD: p_mod * p.p_down,
        EnvAction.MU: p_mod * (1.0 - p.p_down),
        EnvAction.HD: p.p_huge * p.p_down,
        EnvAction.HU: p.p_huge * (1.0 - p.p_down),
        EnvAction.SC: p.p_crack,
        EnvAction.HA: p.p_human,
    }[e]


def _rise(e: EnvAction, p: RandomParams, rng: np.random.Generator) -> float:
    if e is EnvAction.MU and rng.random() < p.p_flat:
        return 0.0
    lo, hi = HUGE_RISES if e.is_huge else MODERATE_RISES
    r = round(float(rng.uniform(lo, hi)), 2)
    return r if e in (EnvAction.MU, EnvAction.HU) else -r


def generate_treads(
    params: RandomParams, grid: KeyframeGrid, tread_length: float
) -> list[dict[str, Any]]:
    """Tread tables of an admissible random sequence of ``params.treads`` treads."""
    rng = np.random.default_rng(params.seed)
    n = grid.n
    nominal = grid.nominal
    treads: list[dict[str, Any]] = [{"length": tread_length}]
    prev: tuple[EnvAction, Keyframe] | None = None
    v_prev, l_prev = nominal.v or 0, nominal.l or 0
    human_pending: float | None = None  # human_s for the next landing tread
    while len(treads) < params.treads:
        left = params.treads - len(treads)
        moves: list[tuple[EnvAction, Keyframe]] = []
        weights: list[float] = []
        for e in EnvAction:
            if e is EnvAction.SC:
                if left < 2:
                    continue
                options = [Keyframe(special=SWING)]
            elif e is EnvAction.HA:
                if human_pending is not None:
                    continue
                options = [Keyframe(special=STOP)]
            else:
                found = (choose_keyframe(prev, e, lv, v_prev, n) for lv in range(n))
                options = [q for q in found if q is not None]
            for q in options:
                if env_violations(prev, (e, q), n):
                    continue
                w = _weight(e, params)
                if e in NORMAL_ENV_ACTIONS:
                    others = max(n - 1, 1)
                    w *= (1.0 - params.p_length) if q.l == l_prev else params.p_length / others
                moves.append((e, q))
                weights.append(w)
        if not moves:  # cannot happen for the WBL spec; a bug if it does
            raise RuntimeError(f"no admissible environment move after {prev}")
        w = np.asarray(weights, dtype=float)
        w = w / w.sum() if w.sum() > 0 else np.full(len(moves), 1.0 / len(moves))
        e, q = moves[int(rng.choice(len(moves), p=w))]
        if e is EnvAction.HA:
            human_pending = round(float(rng.uniform(*HUMAN_SECONDS)) * 2.0) / 2.0
        elif e is EnvAction.SC:
            nominal_length = float(grid.step_lengths[nominal.l or 0])
            treads.append({"crack": True, "length": nominal_length})
            after: dict[str, Any] = {"rise": _rise(EnvAction.MU, params, rng),
                                     "length": nominal_length}
            if human_pending is not None:
                after["human_s"] = human_pending
                human_pending = None
            treads.append(after)
        else:
            tread: dict[str, Any] = {"rise": _rise(e, params, rng),
                                     "length": float(grid.step_lengths[q.l or 0])}
            if human_pending is not None:
                tread["human_s"] = human_pending
                human_pending = None
            treads.append(tread)
            v_prev, l_prev = q.v or 0, q.l or 0
        if not q.is_normal:
            l_prev = nominal.l or 0
        prev = (e, q)
    return treads
