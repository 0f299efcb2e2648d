"""The GR(1) game solver (Piterman, Pnueli & Sa'ar 2006; Bloem et al., JCSS 2012, Sec. 3).

The system wins from

    Z = nu Z. AND_j mu Y. OR_i nu X. (J^s_j & cpre(Z)) | cpre(Y) | (!J^e_i & cpre(X))

The spec is realizable when every environment initial state has a system initial state in Z
(``forall x. theta_e -> exists y. theta_s & Z``). For strategy extraction the last pass at the
fixpoint keeps the layers Y_j[r] (the r-th iterate of the mu Y) and X_j[r][i].
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field
from typing import Any

from wbl_mujoco.spec.gr1 import GR1Spec
from wbl_mujoco.synth.encoding import BDDManager
from wbl_mujoco.synth.fixpoint import cpre
from wbl_mujoco.synth.game import Game


@dataclass
class Solution:
    """Result of :func:`solve`.

    Attributes:
        game: the compiled game.
        winning: Z, the system's winning states.
        realizable: every env initial state has a sys initial state in Z.
        losing_init: env initial states (over x) with no sys initial state in Z.
        y_layers: y_layers[j][r], the r-th iterate of mu Y for sys goal j at Z.
        x_layers: x_layers[j][r][i], the nu X for env goal i within it.
        seconds: wall time of the fixpoint [s].
    """

    game: Game
    winning: Any
    realizable: bool
    losing_init: Any
    y_layers: list[list[Any]] = field(default_factory=list)
    x_layers: list[list[list[Any]]] = field(default_factory=list)
    seconds: float = 0.0


def _mu_y(game: Game, z: Any, j: int, record: bool) -> tuple[Any, list[Any], list[list[Any]]]:
    """mu Y. OR_i nu X. (J^s_j & cpre(Z)) | cpre(Y) | (!J^e_i & cpre(X)), restricted to Z."""
    y = game.bdd.false
    start_j = game.sys_goals[j] & cpre(game, z)
    ys: list[Any] = []
    xs: list[list[Any]] = []
    while True:
        start = start_j | cpre(game, y)
        y_new = game.bdd.false
        x_row: list[Any] = []
        for je in game.env_goals:
            x = z
            while True:
                x_new = z & (start | (~je & cpre(game, x)))
                if x_new == x:
                    break
                x = x_new
            y_new = y_new | x
            if record:
                x_row.append(x)
        if record:
            ys.append(y_new)
            xs.append(x_row)
        if y_new == y:
            return y, ys, xs
        y = y_new


def solve(spec: GR1Spec | Game, bdd: BDDManager | None = None, layers: bool = True) -> Solution:
    """Solve the GR(1) game of ``spec``; keep the strategy layers when ``layers``."""
    t0 = time.perf_counter()
    game = spec if isinstance(spec, Game) else Game.from_spec(spec, bdd)
    z = game.states
    while True:
        z_old = z
        for j in range(len(game.sys_goals)):
            z, _, _ = _mu_y(game, z, j, record=False)
        if z == z_old:
            break
    enc = game.enc
    has_sys_init = enc.bdd.exist(enc.sys_bits, game.theta_s & z)
    losing_init = game.theta_e & ~has_sys_init
    sol = Solution(game, z, losing_init == enc.bdd.false, losing_init)
    if layers and sol.realizable:
        for j in range(len(game.sys_goals)):
            _, ys, xs = _mu_y(game, z, j, record=True)
            sol.y_layers.append(ys)
            sol.x_layers.append(xs)
    sol.seconds = time.perf_counter() - t0
    return sol
