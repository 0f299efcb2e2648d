"""Scenario files (DESIGN.md section 5): TOML text -> a validated :class:`Scenario`.

The file is read with :mod:`tomllib` and checked in three passes, each failing with one
:class:`~wbl_mujoco.exceptions.ScenarioError` line ``FILE: WHERE: CLAUSE: message``:

1. format ("toml", "format"): TOML syntax, unknown keys, wrong types, missing values;
2. physical ranges and geometry ("range", "geometry"): |rise| <= 0.20 m, human_s > 0, tread
   lengths inside the step-length cells T^-1 of the keyframe grid, no crack on the first or the
   last tread, no two adjacent cracks, ...;
3. environment assumptions: the discrete step sequence of :mod:`wbl_mujoco.world.steps` is
   checked against the WBL spec's own environment clauses (labels "env_init", "S0", "S5", ...).

Tread geometry (world frame, x forward, z up, [m]): tread 0 starts at x = -length/2 so that a
robot at the origin stands on its centre, at height 0. A cracked tread is a gap with no surface;
its ``height`` is that of the tread before it (where the handle and rails are measured from) and
the rise of the tread after a crack is measured from the tread before the gap.
"""

from __future__ import annotations

import tomllib
from pathlib import Path
from typing import Any

from wbl_mujoco.exceptions import ScenarioError
from wbl_mujoco.phase_space.keyframes import KeyframeGrid
from wbl_mujoco.world.scenario import HUGE_RISE, Scenario, Tread

DEFAULT_TREAD_LENGTH = 0.6  # [m], [world] tread_length when absent
MAX_RISE = 0.20  # [m], |rise| above this is outside every environment action
AMBIGUITY_BAND = 0.002  # [m], values this close to a class or cell boundary are rejected
MAX_TREADS = 1000
MAX_HUMAN_S = 120.0  # [s]

TOP_KEYS = ("name", "description", "seed", "world", "tread", "random")
WORLD_KEYS = ("tread_length",)
TREAD_KEYS = ("rise", "length", "crack", "human_s")


def fail(source: str, where: str, clause: str, message: str) -> ScenarioError:
    """The one-line error ``source: where: clause: message``."""
    return ScenarioError(f"{source}: {where}: {clause}: {message}")


def load_scenario(path: str | Path, levels: int = 3, seed: int | None = None) -> Scenario:
    """Read and validate the scenario file at ``path`` for an N = ``levels`` keyframe grid;
    ``seed`` replaces the file's seed (it draws a ``[random]`` file's sequence)."""
    p = Path(path)
    try:
        text = p.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise ScenarioError(f"{p}: file: no such file") from None
    except (OSError, UnicodeDecodeError) as exc:
        raise ScenarioError(f"{p}: file: cannot read: {exc}") from None
    default_name = p.stem
    return parse_scenario(text, str(p), levels=levels, default_name=default_name, seed=seed)


def parse_scenario(
    text: str, source: str = "<string>", levels: int = 3, default_name: str = "scenario",
    seed: int | None = None,
) -> Scenario:
    """Parse and validate scenario TOML ``text``; ``source`` names it in errors; ``seed``
    replaces the file's ``seed``."""
    try:
        doc = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise fail(source, "file", "toml", f"malformed TOML: {exc}") from None
    grid = KeyframeGrid(levels)
    _check_keys(source, "file", doc, TOP_KEYS)
    name = _get(source, "name", doc, "name", str, default_name)
    description = _get(source, "description", doc, "description", str, "")
    seed = _get(source, "seed", doc, "seed", int, 0) if seed is None else seed
    if seed < 0:
        raise fail(source, "seed", "range", f"seed must be >= 0, got {seed}")
    world = _get(source, "world", doc, "world", dict, {})
    _check_keys(source, "world", world, WORLD_KEYS)
    tread_length = _get(source, "world.tread_length", world, "tread_length", float,
                        DEFAULT_TREAD_LENGTH)
    _check_length(source, "world.tread_length", tread_length, grid)

    has_treads, has_random = "tread" in doc, "random" in doc
    if has_treads == has_random:
        raise fail(source, "file", "format",
                   "give either [[tread]] tables or one [random] table, not "
                   + ("both" if has_treads else "neither"))
    if has_random:
        from wbl_mujoco.world.random_scenario import generate_treads, parse_random

        params = parse_random(source, _get(source, "random", doc, "random", dict, {}), seed)
        raw = generate_treads(params, grid, tread_length)
    else:
        raw = doc["tread"]
        if not isinstance(raw, list) or not all(isinstance(t, dict) for t in raw):
            raise fail(source, "tread", "format", "tread must be an array of tables [[tread]]")
    treads = build_treads(source, raw, tread_length, grid)
    scenario = Scenario(name=name, description=description, seed=seed, treads=treads,
                        source=source)
    from wbl_mujoco.world.steps import intended_steps

    intended_steps(scenario, grid)  # raises ScenarioError naming the violated env clause
    return scenario


def build_treads(
    source: str, raw: list[dict[str, Any]], tread_length: float, grid: KeyframeGrid
) -> tuple[Tread, ...]:
    """Check the [[tread]] tables (format, range, geometry) and place them in the world."""
    if len(raw) < 2:
        raise fail(source, "tread", "geometry", f"need at least 2 treads, got {len(raw)}")
    if len(raw) > MAX_TREADS:
        raise fail(source, "tread", "range", f"at most {MAX_TREADS} treads, got {len(raw)}")
    out: list[Tread] = []
    n = len(raw)
    x = 0.0
    height = 0.0  # height of the last tread with a surface
    for i, t in enumerate(raw):
        where = f"tread {i}"
        _check_keys(source, where, t, TREAD_KEYS)
        crack = _get(source, f"{where}.crack", t, "crack", bool, False)
        length = _get(source, f"{where}.length", t, "length", float, tread_length)
        _check_length(source, f"{where}.length", length, grid)
        human_s = _get(source, f"{where}.human_s", t, "human_s", float, None)
        if human_s is not None and not 0.0 < human_s <= MAX_HUMAN_S:
            raise fail(source, f"{where}.human_s", "range",
                       f"human_s must be in (0, {MAX_HUMAN_S:g}] s, got {human_s:g}")
        if crack and "rise" in t:
            raise fail(source, f"{where}.rise", "geometry",
                       "a cracked tread has no surface and no rise; give the rise of the "
                       "tread after it, measured from the tread before the gap")
        rise = _get(source, f"{where}.rise", t, "rise", float, 0.0)
        _check_rise(source, f"{where}.rise", rise)
        if i == 0:
            if rise != 0.0:
                raise fail(source, f"{where}.rise", "geometry",
                           f"the start tread has rise 0 (height 0), got {rise:g}")
            if crack or human_s is not None:
                raise fail(source, where, "geometry",
                           "the start tread (where the robot stands) cannot be cracked or "
                           "hold a human")
            x = -length / 2.0
        if crack:
            if i == n - 1:
                raise fail(source, where, "geometry",
                           "the last tread cannot be cracked (no tread to swing onto)")
            if raw[i - 1].get("crack") is True:
                raise fail(source, where, "geometry",
                           "two adjacent cracked treads (one swing crosses one gap)")
            if human_s is not None:
                raise fail(source, f"{where}.human_s", "geometry",
                           "a human cannot stand on a cracked tread")
        else:
            height += rise
        out.append(Tread(index=i, rise=rise, length=length, crack=crack, human_s=human_s,
                         x_start=x, height=height))
        x += length
    return tuple(out)


def _check_keys(source: str, where: str, table: dict[str, Any], allowed: tuple[str, ...]) -> None:
    for key in table:
        if key not in allowed:
            raise fail(source, where, "format",
                       f"unknown key {key!r}; allowed: {', '.join(allowed)}")


_TYPE_NAMES = {str: "a string", int: "an integer", float: "a number", bool: "true or false",
               dict: "a table"}


def _get(source: str, where: str, table: dict[str, Any], key: str, kind: type, default: Any) -> Any:
    """table[key] checked against ``kind`` (int accepted for float, bool never for numbers)."""
    if key not in table:
        return default
    value = table[key]
    ok = isinstance(value, kind)
    if kind in (int, float) and isinstance(value, bool):
        ok = False
    if kind is float and isinstance(value, int) and not isinstance(value, bool):
        value, ok = float(value), True
    if not ok:
        raise fail(source, where, "format",
                   f"{key} must be {_TYPE_NAMES[kind]}, got {type(value).__name__} {value!r}")
    if kind is float and value != value:  # NaN
        raise fail(source, where, "format", f"{key} must be a finite number, got nan")
    return value


def _check_rise(source: str, where: str, rise: float) -> None:
    if abs(rise) > MAX_RISE:
        raise fail(source, where, "range",
                   f"|rise| must be <= {MAX_RISE:.2f} m (huge is 0.10..0.20 m), got {rise:g}")
    if abs(abs(rise) - HUGE_RISE) < AMBIGUITY_BAND or -AMBIGUITY_BAND < rise < 0.0:
        raise fail(source, where, "range",
                   f"rise {rise:g} m lies within {AMBIGUITY_BAND * 1000:g} mm of a class "
                   f"boundary (0 or +-{HUGE_RISE:.2f} m): its environment action is ambiguous")


def _check_length(source: str, where: str, length: float, grid: KeyframeGrid) -> None:
    cells = [grid.cell(q) for q in grid.keyframes if q.is_normal and q.v == 0]
    lo, hi = cells[0].l_lo, cells[-1].l_hi
    if not lo + AMBIGUITY_BAND <= length <= hi - AMBIGUITY_BAND:
        raise fail(source, where, "range",
                   f"length must lie in the step-length cells [{lo:.3f}, {hi:.3f}] m, "
                   f"got {length:g}")
    for c in cells[1:]:
        if abs(length - c.l_lo) < AMBIGUITY_BAND:
            raise fail(source, where, "range",
                       f"length {length:g} m lies within {AMBIGUITY_BAND * 1000:g} mm of the "
                       f"cell edge {c.l_lo:.3f} m: its step-length level is ambiguous")
