"""The explicit model checker used on extracted strategies catches broken strategies."""

from __future__ import annotations

import dataclasses

from _modelcheck import check_strategy
from _random_specs import arbiter_spc

from wbl_mujoco.spec.gr1c import parse_gr1c
from wbl_mujoco.synth import Automaton, State, extract, solve


def _arbiter():
    spec = parse_gr1c(arbiter_spc(2))
    aut, _ = extract(solve(spec))
    return spec, aut


def test_catches_a_safety_violation() -> None:
    spec, aut = _arbiter()
    states = list(aut.states)
    # Grant both clients at once in some state: breaks mutual exclusion.
    bad = dataclasses.replace(states[0], valuation={**states[0].valuation, "g1": True,
                                                     "g2": True})
    states[0] = bad
    problems = check_strategy(spec, dataclasses.replace(aut, states=states))
    assert any("SYSTRANS" in p for p in problems)


def test_catches_a_missing_answer() -> None:
    spec, aut = _arbiter()
    succ = [list(s) for s in aut.successors]
    succ[0] = succ[0][:-1]
    problems = check_strategy(spec, dataclasses.replace(aut, successors=succ))
    assert any("no answer" in p for p in problems)


def test_catches_a_missing_initial_state() -> None:
    spec, aut = _arbiter()
    problems = check_strategy(spec, dataclasses.replace(aut, initial=[]))
    assert any("no initial state" in p for p in problems)


def test_catches_a_liveness_violation() -> None:
    spec = parse_gr1c("ENV: x; SYS: y; ENVGOAL: []<>x; SYSGOAL: []<>y;")
    sol = solve(spec)
    aut, _ = extract(sol)
    assert check_strategy(spec, aut) == []
    # A machine that never raises y, answering both env moves: fair cycles avoid the goal.
    lazy = Automaton(
        "lazy", aut.variables,
        [State(0, {"x": False, "y": False}, 0), State(1, {"x": True, "y": False}, 0)],
        [0, 1], [[0, 1], [0, 1]], ["SYSGOAL"],
    )
    problems = check_strategy(spec, lazy)
    assert any("never visits sys goal" in p for p in problems)
