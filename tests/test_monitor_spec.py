"""The specification monitor on discrete traces: silent on the strategy's own runs, and
naming guarantee and assumption clauses apart when a trace breaks them."""

from __future__ import annotations

import numpy as np

from wbl_mujoco.monitor import Kind, SpecMonitor
from wbl_mujoco.spec.wbl import wbl_spec
from wbl_mujoco.synth import Strategy, extract, solve


def _random_env_trace(strategy, seed: int, length: int):
    """Drive the strategy with random admissible env moves taken from its own transitions."""
    rng = np.random.default_rng(seed)
    aut = strategy.automaton
    state = aut.states[int(rng.choice(aut.initial))]
    trace = [state.valuation]
    for _ in range(length):
        succ = aut.successors[state.id]
        state = aut.states[int(rng.choice(succ))]
        trace.append(state.valuation)
    return trace


def test_silent_on_strategy_runs() -> None:
    spec = wbl_spec(3)
    aut, _ = extract(solve(spec))
    strat = Strategy(aut, spec)
    for seed in range(5):
        mon = SpecMonitor(spec)
        for k, val in enumerate(_random_env_trace(strat, seed, 60)):
            assert mon.observe(k, val) == []


def test_names_guarantees_and_assumptions_apart() -> None:
    spec = wbl_spec(3)
    mon = SpecMonitor(spec)
    assert mon.observe(0, {"e": "hu", "q": "q1_1", "s": "lh_ah", "p": "MMCM"}) == []
    # Environment repeats a huge rise (S0) and the planner answers with the wrong contact (S1).
    v = mon.observe(1, {"e": "hu", "q": "q0_1", "s": "lh_an", "p": "PIPM"})
    kinds = {(x.kind, x.clause) for x in v}
    assert (Kind.ASSUMPTION, "S0") in kinds
    assert (Kind.GUARANTEE, "S1") in kinds
    assert all(x.step == 1 for x in v)
    # A wrong mode for the contact action.
    v = mon.observe(2, {"e": "sc", "q": "swing", "s": "ln_af", "p": "PIPM"})
    assert {x.clause for x in v if x.kind is Kind.GUARANTEE} == {"modes"}
