"""Automaton export (JSON, DOT) and the runtime Strategy."""

from __future__ import annotations

import json

import pytest

from wbl_mujoco.exceptions import AssumptionViolated, SpecError, WblError
from wbl_mujoco.spec.wbl import wbl_spec
from wbl_mujoco.synth import Automaton, Strategy, extract, solve


@pytest.fixture(scope="module")
def paper():
    spec = wbl_spec(3)
    aut, _ = extract(solve(spec))
    return spec, aut


def test_json_round_trip(paper, tmp_path) -> None:
    _, aut = paper
    path = tmp_path / "a.json"
    aut.dump(path)
    data = json.loads(path.read_text())
    assert data["format"] == "wbl-automaton/1"
    assert {t["from"] for t in data["transitions"]} <= {s["id"] for s in data["states"]}
    again = Automaton.load(path)
    assert again.states == aut.states
    assert again.successors == aut.successors
    assert again.initial == aut.initial
    assert [v.name for v in again.variables] == ["e", "q", "s", "p"]


def test_malformed_json_is_one_line_error(tmp_path) -> None:
    bad = tmp_path / "bad.json"
    bad.write_text("{not json")
    with pytest.raises(SpecError, match="bad.json:1:2: invalid JSON"):
        Automaton.load(bad)
    bad.write_text(json.dumps({"format": "wbl-automaton/1", "variables": []}))
    with pytest.raises(SpecError, match="malformed automaton"):
        Automaton.load(bad)


def test_dot_lists_every_state_and_edge(paper) -> None:
    _, aut = paper
    dot = aut.to_dot()
    assert dot.count("->") == aut.n_transitions
    assert "peripheries=2" in dot


def test_reaction_follows_the_spec(paper) -> None:
    spec, aut = paper
    strat = Strategy(aut, spec)
    trace = [("mu", "q1_1"), ("hu", "q0_1"), ("md", "q0_1"), ("sc", "swing"), ("mu", "q1_1"),
             ("ha", "stop"), ("md", "q2_1"), ("hd", "q2_2")]
    expect_mode = {"hu": "MMCM", "hd": "MMCM", "sc": "PM", "ha": "SLM"}
    for e, q in trace:
        out = strat.reaction({"e": e, "q": q})
        assert set(out) == {"s", "p"}
        if e in expect_mode:
            assert out["p"] == expect_mode[e]
        if e == "hu":
            assert out["s"] == "lh_ah"
        if e == "hd":
            assert out["s"] == "lh_af"
    assert strat.steps == len(trace)


def test_broken_assumptions_are_named(paper) -> None:
    spec, aut = paper
    strat = Strategy(aut, spec)
    with pytest.raises(AssumptionViolated, match="env_init") as info:
        strat.reaction({"e": "sc", "q": "swing"})
    assert info.value.clause == "env_init"
    strat.reaction({"e": "hu", "q": "q1_1"})
    with pytest.raises(AssumptionViolated, match="S0"):
        strat.reaction({"e": "hu", "q": "q0_1"})
    with pytest.raises(AssumptionViolated, match="S5"):
        strat.reaction({"e": "md", "q": "q0_0"})  # from q1_1 md never lowers a level
    with pytest.raises(WblError, match="missing"):
        strat.reaction({"e": "md"})
    with pytest.raises(WblError, match="not in"):
        strat.reaction({"e": "zz", "q": "q1_1"})
