"""Treads -> discrete steps (DESIGN.md section 5) and the [random] generator."""

from __future__ import annotations

from pathlib import Path

import pytest

from wbl_mujoco.phase_space.keyframes import KeyframeGrid
from wbl_mujoco.spec.vocabulary import EnvAction, Keyframe
from wbl_mujoco.spec.wbl import wbl_spec
from wbl_mujoco.world.parse import load_scenario, parse_scenario
from wbl_mujoco.world.random_scenario import generate_treads, parse_random
from wbl_mujoco.world.steps import intended_steps, rise_class

ROOT = Path(__file__).resolve().parents[1]
GRID = KeyframeGrid(3)
E = EnvAction


def _steps(text: str) -> list[tuple[str, str, int, int]]:
    sc = parse_scenario(text, "t.toml")
    return [(s.e.value, s.q.name, s.from_tread, s.to_tread) for s in intended_steps(sc, GRID)]


@pytest.mark.parametrize(
    ("rise", "e"),
    [(0.0, E.MU), (0.05, E.MU), (0.0999, E.MU), (0.10, E.HU), (0.2, E.HU), (-0.01, E.MD),
     (-0.0999, E.MD), (-0.1, E.HD), (-0.2, E.HD)],
)
def test_rise_class(rise: float, e: EnvAction) -> None:
    assert rise_class(rise) is e


def test_flat_walk_is_moderate_upward_at_nominal() -> None:
    steps = _steps("[[tread]]\n[[tread]]\n[[tread]]\n")
    assert steps == [("mu", "q1_1", 0, 1), ("mu", "q1_1", 1, 2)]


def test_crack_is_one_swing_step_over_the_gap() -> None:
    text = ("[[tread]]\n[[tread]]\n[[tread]]\ncrack = true\n[[tread]]\nrise = 0.05\n"
            "[[tread]]\n")
    assert _steps(text) == [
        ("mu", "q1_1", 0, 1), ("sc", "swing", 1, 3), ("mu", "q1_1", 3, 4)]


def test_human_is_a_stop_then_the_step_onto_its_tread() -> None:
    text = "[[tread]]\n[[tread]]\n[[tread]]\nhuman_s = 2.0\n[[tread]]\n"
    assert _steps(text) == [
        ("mu", "q1_1", 0, 1), ("ha", "stop", 1, 1), ("mu", "q1_1", 1, 2), ("mu", "q1_1", 2, 3)]


def test_human_after_a_crack_stops_before_the_gap() -> None:
    text = ("[[tread]]\n[[tread]]\n[[tread]]\ncrack = true\n[[tread]]\nhuman_s = 2.0\n"
            "[[tread]]\n")
    assert _steps(text) == [
        ("mu", "q1_1", 0, 1), ("ha", "stop", 1, 1), ("sc", "swing", 1, 3), ("mu", "q1_1", 3, 4)]


def test_velocity_level_keeps_then_moves_as_s5_needs() -> None:
    # hu after q1_1 with the same step length must lower v (hu moves: (-1,0),(0,-1),(-1,-1));
    # md then keeps v; hd must raise v or l; the longer tread raises l with v kept.
    text = ("[[tread]]\n[[tread]]\n[[tread]]\nrise = 0.15\n[[tread]]\nrise = -0.05\n"
            "[[tread]]\nrise = -0.15\nlength = 0.7\n")
    assert [s[1] for s in _steps(text)] == ["q1_1", "q0_1", "q0_1", "q0_2"]


def test_step_length_levels_follow_tread_lengths() -> None:
    text = "[[tread]]\n[[tread]]\nrise = -0.03\nlength = 0.7\n[[tread]]\nlength = 0.6\n"
    assert [s[1] for s in _steps(text)] == ["q1_2", "q1_1"]


def test_every_shipped_sequence_satisfies_the_spec_env_clauses() -> None:
    spec = wbl_spec(levels=3)
    for path in sorted((ROOT / "scenarios").glob("*.toml")):
        steps = intended_steps(load_scenario(path), GRID)
        prev = None
        for s in steps:
            cur = {"e": s.e.value, "q": s.q.name}
            assert spec.env_violations(prev, cur) == [], (path, s)
            prev = cur
        assert [s.k for s in steps] == list(range(len(steps)))


def test_paper_fig6_shape() -> None:
    steps = intended_steps(load_scenario(ROOT / "scenarios/paper_fig6.toml"), GRID)
    es = [s.e for s in steps]
    assert es.count(E.SC) == 2 and es.count(E.HA) == 1
    assert len(steps) == 18


# -- [random] ---------------------------------------------------------------------------------

def _random(seed: int, **kw: float) -> list[dict]:
    params = parse_random("r.toml", {"treads": 40, "seed": seed, **kw}, 0)
    return generate_treads(params, GRID, 0.6)


@pytest.mark.parametrize("seed", [0, 1, 2, 3, 4, 5])
def test_random_sequences_are_admissible_and_sized(seed: int) -> None:
    text = f"seed = {seed}\n[random]\ntreads = 40\np_crack = 0.15\np_human = 0.15\n"
    sc = parse_scenario(text, "r.toml")  # validated by the same path as files
    assert len(sc.treads) == 40
    assert not sc.treads[-1].crack


def test_random_is_deterministic_given_the_seed() -> None:
    assert _random(3) == _random(3)
    assert _random(3) != _random(4)


def test_random_probabilities_steer_the_events() -> None:
    calm = _random(1, p_huge=0.0, p_crack=0.0, p_human=0.0, p_down=0.0, p_flat=1.0)
    assert all(t.get("rise", 0.0) == 0.0 and "crack" not in t and "human_s" not in t
               for t in calm)
    busy = _random(1, p_huge=0.3, p_crack=0.3, p_human=0.3)
    assert any(t.get("crack") for t in busy) and any("human_s" in t for t in busy)
    assert any(abs(t.get("rise", 0.0)) >= 0.1 for t in busy)


def test_random_default_seed_is_the_file_seed() -> None:
    a = parse_scenario("seed = 11\n[random]\ntreads = 30\n", "a.toml")
    b = parse_scenario("[random]\ntreads = 30\nseed = 11\n", "b.toml")
    assert a.treads == b.treads


def test_random_first_move_is_never_an_event() -> None:
    for seed in range(10):
        steps = intended_steps(
            parse_scenario(f"[random]\ntreads = 6\nseed = {seed}\np_crack = 0.4\n"
                           "p_human = 0.4\n", "r.toml"), GRID)
        assert steps[0].e.is_normal
        assert steps[0].q == Keyframe(1, steps[0].q.l)
