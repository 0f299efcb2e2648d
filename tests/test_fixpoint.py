"""cpre, attractor and trap on a four-state game, state by state.

Env bool x (a brake), sys y in 0..3. The system moves y by at most one per step, but when the
environment raises x the system must keep y: the environment can block it forever.
"""

from __future__ import annotations

import pytest

from wbl_mujoco.spec.gr1c import parse_gr1c
from wbl_mujoco.synth.fixpoint import attractor, attractor_env, cpre, trap, trap_env
from wbl_mujoco.synth.game import Game


@pytest.fixture()
def game() -> Game:
    text = """ENV: x;
SYS: y [0,3];
SYSTRANS: []((y = 0 -> y' <= 1) & (y = 1 -> y' <= 2) & (y = 2 -> y' >= 1) & (y = 3 -> y' >= 2))
  & []((x' & y = 0) -> y' = 0) & []((x' & y = 1) -> y' = 1)
  & []((x' & y = 2) -> y' = 2) & []((x' & y = 3) -> y' = 3);
"""
    return Game.from_spec(parse_gr1c(text))


def ys(game: Game, u) -> set[int]:
    """The y values of a set of states (each y once whatever x is)."""
    enc = game.enc
    out = set()
    for b in game.bdd.pick_iter(u, care_vars=set(enc.all_bits)):
        out.add(enc.decode(b, ["y"])["y"])
    return out


def y_is(game: Game, *values: int):
    u = game.bdd.false
    for v in values:
        u = u | game.enc.value_cube("y", v)
    return u


def test_cpre(game: Game) -> None:
    # Into {0}: only from 0 (the brake can hold y at 1).
    assert ys(game, cpre(game, y_is(game, 0))) == {0}
    # Into {0, 1}: from 0 and 1 (staying is allowed either way), not from 2.
    assert ys(game, cpre(game, y_is(game, 0, 1))) == {0, 1}


def test_attractors(game: Game) -> None:
    # The system cannot force y = 0 from elsewhere: the environment may brake forever.
    assert ys(game, attractor(game, y_is(game, 0))) == {0}
    # The environment cannot force y = 3 either: the system never has to move up.
    assert ys(game, attractor_env(game, y_is(game, 3))) == {3}


def test_traps(game: Game) -> None:
    # The system can stay in {0, 1, 2} forever (never step to 3), from those states.
    assert ys(game, trap(game, y_is(game, 0, 1, 2))) == {0, 1, 2}
    # The environment can keep the play in {1, 2, 3} (brake whenever y would reach 0)...
    assert ys(game, trap_env(game, y_is(game, 1, 2, 3))) == {1, 2, 3}
    # ...and even in {3}: braking every step holds y = 3 forever.
    assert ys(game, trap_env(game, y_is(game, 3))) == {3}
    # The system can keep y in {3} only if it may stay there, which it may.
    assert ys(game, trap(game, y_is(game, 3))) == {3}
    assert ys(game, trap(game, game.bdd.false)) == set()
