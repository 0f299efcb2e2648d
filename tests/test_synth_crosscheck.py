"""The BDD solver against gr1py (an independent enumerative GR(1) solver) and against an
explicit-state model check of every extracted strategy."""

from __future__ import annotations

import pytest
from _modelcheck import check_strategy
from _random_specs import arbiter_spc, cross_check_specs, lift_spc

from wbl_mujoco.spec.gr1c import parse_gr1c, write_gr1c
from wbl_mujoco.synth import extract, solve

gr1py_cli = pytest.importorskip("gr1py.cli")
gr1py_solve = pytest.importorskip("gr1py.solve")

N_RANDOM = 220
SPECS = cross_check_specs(N_RANDOM)


def gr1py_realizable(text: str) -> bool:
    tsys, exprtab = gr1py_cli.loads(text)
    return bool(gr1py_solve.check_realizable(tsys, exprtab))


@pytest.mark.parametrize("chunk", range(11))
def test_random_specs_agree_with_gr1py(chunk: int) -> None:
    n = N_RANDOM // 11
    for spec in SPECS[chunk * n : (chunk + 1) * n]:
        ours = solve(spec, layers=False).realizable
        theirs = gr1py_realizable(write_gr1c(spec))
        assert ours == theirs, f"{spec.name}: ours {ours}, gr1py {theirs}\n{write_gr1c(spec)}"


def test_random_specs_are_a_mix() -> None:
    realizable = sum(solve(s, layers=False).realizable for s in SPECS)
    assert 0.1 * N_RANDOM < realizable < 0.9 * N_RANDOM


@pytest.mark.parametrize("make", [arbiter_spc, lift_spc], ids=["arbiter", "lift"])
@pytest.mark.parametrize("n", [2, 3])
def test_public_examples_agree_with_gr1py(make, n: int) -> None:
    text = make(n)
    spec = parse_gr1c(text)
    sol = solve(spec)
    assert sol.realizable == gr1py_realizable(text)
    assert sol.realizable
    aut, _ = extract(sol)
    assert check_strategy(spec, aut) == []


def test_unrealizable_arbiter_variant_agrees() -> None:
    # Grants must never be given: requests cannot all be served.
    text = arbiter_spc(2).replace("SYSTRANS: ", "SYSTRANS: [](!g1') & ")
    assert solve(parse_gr1c(text)).realizable is False
    assert gr1py_realizable(text) is False


def test_every_random_strategy_model_checks() -> None:
    checked = 0
    for spec in SPECS:
        sol = solve(spec)
        if not sol.realizable:
            continue
        aut, stats = extract(sol)
        assert stats.states == len(aut.states)
        assert check_strategy(spec, aut) == [], spec.name
        checked += 1
    assert checked > 20
