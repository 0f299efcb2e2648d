"""The WBL spec of DESIGN.md section 2: clauses, labels, realizability, verified strategy."""

from __future__ import annotations

import pytest
from _modelcheck import check_strategy

from wbl_mujoco.exceptions import SpecError
from wbl_mujoco.spec.vocabulary import EnvAction, Keyframe, moves
from wbl_mujoco.spec.wbl import wbl_spec
from wbl_mujoco.synth import diagnose, extract, solve

MD = EnvAction.MD


def test_paper_md_moves_and_special_cases() -> None:
    # S5 as printed: q_s-s -> {s-s, s-n, n-s}; the three special cases at the large levels.
    assert moves(Keyframe(0, 0), MD, 3) == {Keyframe(0, 0), Keyframe(0, 1), Keyframe(1, 0)}
    assert moves(Keyframe(2, 1), MD, 3) == {Keyframe(2, 1), Keyframe(2, 2)}
    assert moves(Keyframe(1, 2), MD, 3) == {Keyframe(1, 2), Keyframe(2, 2)}
    assert moves(Keyframe(2, 2), MD, 3) == {Keyframe(2, 2)}
    # After a swing or stop: the normal step length, any velocity (S5').
    resume = {Keyframe(v, 1) for v in range(3)}
    assert moves(Keyframe(special="swing"), MD, 3) == resume


def test_every_paper_label_is_present() -> None:
    spec = wbl_spec(3)
    labels = {c.label for _, c in spec.clauses()}
    for lab in ("S0", "S1", "S2", "S3", "S4", "S5", "S5'", "S6", "S7", "phi_q", "modes"):
        assert lab in labels, lab
    assert spec.sys_liveness == []  # the paper's goal is trivial
    assert len([c for c in spec.env_liveness if c.label == "phi_q"]) == 11


def test_env_violations_name_the_clause() -> None:
    spec = wbl_spec(3)
    assert spec.env_violations(None, {"e": "mu", "q": "q1_1"}) == []
    assert "env_init" in spec.env_violations(None, {"e": "sc", "q": "swing"})
    assert spec.env_violations({"e": "hu", "q": "q1_1"}, {"e": "hu", "q": "q0_1"}) == ["S0"]
    assert spec.env_violations({"e": "mu", "q": "q1_1"}, {"e": "md", "q": "q0_1"}) == ["S5"]
    assert spec.env_violations({"e": "mu", "q": "q1_1"}, {"e": "sc", "q": "q1_1"}) == ["S6"]
    assert spec.env_violations({"e": "sc", "q": "swing"}, {"e": "mu", "q": "q0_0"}) == ["S5'"]


@pytest.mark.parametrize("n", [1, 2, 3, 5])
def test_paper_spec_is_realizable_and_model_checks(n: int) -> None:
    spec = wbl_spec(n)
    sol = solve(spec)
    assert sol.realizable
    aut, stats = extract(sol)
    assert check_strategy(spec, aut) == []
    # One initial state per admissible initial (e, q): 4 normal actions x N^2 keyframes.
    assert len(aut.initial) == 4 * n * n
    # Every state answers with the mode of its contact action.
    for s in aut.states:
        assert s.valuation["e"] != "sc" or s.valuation["s"] == "ln_af"
        assert s.valuation["e"] != "ha" or s.valuation["p"] == "SLM"


def test_paper_spec_counts_at_n3() -> None:
    aut, stats = extract(solve(wbl_spec(3)))
    # 36 normal (e, q) pairs + (sc, swing) + (ha, stop); the strategy fixes s per state.
    assert stats.states == 38
    assert stats.transitions == 392


def test_system_owned_keyframes_is_unrealizable_with_a_named_diagnosis() -> None:
    sol = solve(wbl_spec(3, "sys"))
    assert not sol.realizable
    text = diagnose(sol)
    assert "goal" in text and "GF(q = q1_1)" in text
    assert "e=md" in text


def test_bad_levels_rejected() -> None:
    with pytest.raises(SpecError, match="levels"):
        wbl_spec(0)
