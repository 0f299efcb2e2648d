"""Controllable predecessors, attractor and trap: the building blocks of the GR(1) fixpoint.

For a set Z of states (a BDD over unprimed variables), with Mealy semantics (the system moves
after seeing the environment's move)::

    cpre(Z)     = forall x'. rho_e -> exists y'. rho_s & Z'        (system forces Z)
    cpre_env(Z) = exists x'. rho_e & forall y'. rho_s -> Z'         (environment forces Z)
    attractor(T) = mu Y. T | cpre(Y)           attractor_env: with cpre_env
    trap(S)      = nu X. S & cpre(X)           trap_env: with cpre_env
"""

from __future__ import annotations

from typing import Any

from wbl_mujoco.synth.game import Game


def cpre(game: Game, z: Any) -> Any:
    """States from which the system can force the next state into z."""
    enc = game.enc
    ok = game.exists_sys_move(enc.primed(z))
    return enc.bdd.forall(enc.env_next, ~game.rho_e | ok) & game.states


def cpre_env(game: Game, z: Any) -> Any:
    """States from which the environment can force the next state into z (or leave the
    system without a legal move)."""
    enc = game.enc
    bdd = enc.bdd
    sys_escapes = game.exists_sys_move(enc.primed(~z & game.states))
    return bdd.exist(enc.env_next, game.rho_e & ~sys_escapes) & game.states


def _least(game: Game, target: Any, pre: Any) -> Any:
    """mu Y. target | pre(game, Y), iterated up from the empty set."""
    y = game.bdd.false
    while True:
        y_new = (target | pre(game, y)) & game.states
        if y_new == y:
            return y
        y = y_new


def attractor(game: Game, target: Any) -> Any:
    """mu Y. target | cpre(Y): states from which the system can force a visit to target."""
    return _least(game, target, cpre)


def attractor_env(game: Game, target: Any) -> Any:
    """mu Y. target | cpre_env(Y): states from which the environment can force a visit."""
    return _least(game, target, cpre_env)


def _greatest(game: Game, safe: Any, pre: Any) -> Any:
    """nu X. safe & pre(game, X), iterated down from all states."""
    x = game.states
    while True:
        x_new = safe & pre(game, x)
        if x_new == x:
            return x
        x = x_new


def trap(game: Game, safe: Any) -> Any:
    """nu X. safe & cpre(X): states from which the system can stay in safe forever."""
    return _greatest(game, safe, cpre)


def trap_env(game: Game, safe: Any) -> Any:
    """nu X. safe & cpre_env(X): states from which the environment can keep the play in safe."""
    return _greatest(game, safe, cpre_env)
