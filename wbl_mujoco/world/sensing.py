"""Sensing the environment action of the next step from the compiled MuJoCo scene.

Nothing here reads the scenario file: the terrain ahead is measured with :func:`mujoco.mj_ray`
on the model and data, as a depth sensor would, with the robot's and the humans' geoms seen
through (a hit on them is skipped and the ray cast on).

1. Stance: the robot's foremost sole site gives the stance x and height z_s (or the caller
   gives them).
2. Profile: vertical rays every :data:`SCAN_DX` from the stance x to :data:`SCAN_RANGE` ahead,
   at y = 0, from z_s + :data:`RAY_START` down, give the first surface z(x) and its geom. Runs of
   samples on one geom at one height are surfaces; a *tread* is a surface at least
   :data:`MIN_TREAD` long no lower than z_s - :data:`GAP_DROP` (narrower pieces are debris).
3. Next step: the first tread after the stance tread is the landing tread, unless samples in
   between lie below z_s - GAP_DROP over at least :data:`MIN_GAP`: that is a gap (a crack) and
   the tread after it is the landing tread of the swing. Edges are refined by bisection to
   :data:`EDGE_TOL`.
4. Human: a grid of vertical rays over the landing tread (|y| <= :data:`HUMAN_Y`) from
   :data:`HUMAN_RAY_START` above it; a first hit on a human geom (body tree of a ``human_*``
   mocap body) means humanAppear.

e = ha if a human is on the landing tread, else sc if a gap lies before it, else the rise class
of rise = z_landing - z_s (|rise| < 0.10 m moderate, rise >= 0 up). The step length is the
landing tread's length along x [m]. About 300-400 ray casts, a few ms.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import mujoco
import numpy as np

from wbl_mujoco.spec.vocabulary import EnvAction
from wbl_mujoco.world.steps import rise_class

SCAN_DX = 0.01  # [m]
SCAN_RANGE = 2.6  # [m] ahead of the stance x: stance tread + gap + landing tread
RAY_START = 1.0  # [m] above the stance height (below every ceiling handle)
MIN_TREAD = 0.2  # [m]
GAP_DROP = 0.3  # [m], surfaces lower than this below the stance are the pit of a gap
MIN_GAP = 0.05
"""[m] The narrowest gap: a ray that falls exactly on the shared face of two abutting treads
passes between their boxes to the floor (measured on ``random_50.toml`` draw 5: from tread
13's centre the sample at x = 8.2 m hit the floor 1.4 m down, and the look-ahead sensed a
swing onto tread 14; with the real crack before it that broke assumption S0 and ended the
run). Cracks are whole treads (0.5-0.7 m)."""
EDGE_TOL = 1e-4  # [m]
SAME_Z = 1e-3  # [m]
FLAT_TOL = 1e-3  # [m], a rise in (-FLAT_TOL, 0) is flat (numerical noise)
HUMAN_Y = 0.3  # [m]
HUMAN_DX = 0.05  # [m]
HUMAN_RAY_START = 2.2  # [m] above the landing tread
ROBOT_SOLES = ("robot/left_sole", "robot/right_sole")
HUMAN_BODY_PREFIX = "human_"
ROBOT_ROOT = "robot/pelvis"

_DOWN = np.array([0.0, 0.0, -1.0])


@dataclass(frozen=True)
class SensedStep:
    """What the robot senses ahead of its stance tread.

    Attributes:
        e: environment action of the next step.
        terrain_e: the action the terrain alone asks for (e with a human ignored).
        rise: landing tread height minus stance height [m] (+ up).
        step_length: landing tread length along x [m].
        stance_height: z of the stance tread [m].
        stance_x_end: front edge of the stance tread [m].
        landing_x_start, landing_x_end: rear and front edges of the landing tread [m].
        landing_height: z of the landing tread [m].
        gap: (x_start, x_end) of a gap before the landing tread [m], or None.
        human: True when a human body is over the landing tread.
    """

    e: EnvAction
    terrain_e: EnvAction
    rise: float
    step_length: float
    stance_height: float
    stance_x_end: float
    landing_x_start: float
    landing_x_end: float
    landing_height: float
    gap: tuple[float, float] | None
    human: bool


class TerrainSensor:
    """Ray-cast sensing on one compiled scene; build once per model, call :meth:`sense`."""

    def __init__(self, model: mujoco.MjModel) -> None:
        self.model = model
        robot_root = model.body(ROBOT_ROOT).id
        roots = model.body_rootid[model.geom_bodyid]
        self._robot = roots == robot_root
        human_roots = [b for b in range(model.nbody)
                       if model.body(b).name.startswith(HUMAN_BODY_PREFIX)
                       and model.body_parentid[b] == 0]
        self._human = np.isin(roots, human_roots)
        self._see_through = self._robot | self._human
        self._soles = [model.site(s).id for s in ROBOT_SOLES]
        self._gid = np.zeros(1, dtype=np.int32)

    def __repr__(self) -> str:
        return (f"TerrainSensor(ngeom={self.model.ngeom}, robot={int(self._robot.sum())}, "
                f"human={int(self._human.sum())})")

    # -- rays ----------------------------------------------------------------------------------
    def _cast(self, data: mujoco.MjData, pnt: np.ndarray,
              skip: Callable[[int, float], bool]) -> tuple[float, int] | None:
        """First hit (z, geom) of a downward ray from pnt whose geom ``skip`` does not pass."""
        p = np.array(pnt, dtype=float)
        for _ in range(64):
            d = mujoco.mj_ray(self.model, data, p, _DOWN, None, 1, -1, self._gid)
            if d < 0.0:
                return None
            g = int(self._gid[0])
            z = float(p[2] - d)
            if not skip(g, z):
                return z, g
            p[2] = z - 1e-6
        return None

    def _terrain(self, data: mujoco.MjData, x: float, z0: float) -> tuple[float, int] | None:
        return self._cast(data, np.array([x, 0.0, z0]), lambda g, z: bool(self._see_through[g]))

    # -- sensing -------------------------------------------------------------------------------
    def stance(self, data: mujoco.MjData) -> tuple[float, float]:
        """(x, z) [m] of the robot's stance: its foremost sole site. Sensed at the start of a
        step that is the foot that has just landed (or, in double support, the one ahead)."""
        p = max((data.site_xpos[s] for s in self._soles), key=lambda v: float(v[0]))
        return float(p[0]), float(p[2])

    def sense(self, data: mujoco.MjData, x_stance: float | None = None,
              z_stance: float | None = None) -> SensedStep | None:
        """The next step's environment action and geometry; None past the last tread."""
        if x_stance is None or z_stance is None:
            xs, zs = self.stance(data)
            x_stance = xs if x_stance is None else x_stance
            z_stance = zs if z_stance is None else z_stance
        z0 = z_stance + RAY_START
        xs_ = x_stance + np.arange(0.0, SCAN_RANGE + 1e-9, SCAN_DX)
        hits = [self._terrain(data, float(x), z0) for x in xs_]
        first = hits[0]
        if first is None:
            return None
        floor = z_stance - GAP_DROP
        # runs of samples on one geom at one height: (i0, i1, z, geom)
        runs: list[tuple[int, int, float, int]] = []
        for i, h in enumerate(hits):
            key = (-np.inf, -1) if h is None else h
            if runs and runs[-1][3] == key[1] and abs(runs[-1][2] - key[0]) < SAME_Z:
                runs[-1] = (runs[-1][0], i, runs[-1][2], runs[-1][3])
            else:
                runs.append((i, i, key[0], key[1]))
        stance_z = first[0]

        def width(r: tuple[int, int, float, int]) -> float:
            return (r[1] - r[0] + 1) * SCAN_DX

        def is_tread(r: tuple[int, int, float, int]) -> bool:
            return r[2] >= floor and width(r) >= MIN_TREAD

        gap_lo = False
        landing = None
        for r in runs[1:]:
            if is_tread(r):
                landing = r
                break
            if r[2] < floor and width(r) >= MIN_GAP:
                gap_lo = True
        if landing is None:
            return None

        def on(run: tuple[int, int, float, int]) -> Callable[[float], bool]:
            def pred(x: float) -> bool:
                h = self._terrain(data, x, z0)
                return h is not None and h[1] == run[3] and abs(h[0] - run[2]) < SAME_Z
            return pred

        stance_end = self._edge(on(runs[0]), float(xs_[runs[0][1]]),
                                float(xs_[min(runs[0][1] + 1, len(xs_) - 1)]))
        l_start = self._edge(lambda x: not on(landing)(x), float(xs_[landing[0] - 1]),
                             float(xs_[landing[0]]))
        if landing[1] + 1 < len(xs_):
            l_end = self._edge(on(landing), float(xs_[landing[1]]), float(xs_[landing[1] + 1]))
        else:
            l_end = float(xs_[landing[1]])
        rise = landing[2] - stance_z
        gap = (stance_end, l_start) if gap_lo else None
        human = self._human_over(data, l_start, l_end, landing[2])
        if gap is not None:
            terrain = EnvAction.SC
        else:  # the files keep rises 2 mm clear of 0: sub-mm noise below 0 is flat
            terrain = rise_class(0.0 if -FLAT_TOL < rise < 0.0 else rise)
        e = EnvAction.HA if human else terrain
        return SensedStep(e=e, terrain_e=terrain, rise=rise, step_length=l_end - l_start,
                          stance_height=stance_z,
                          stance_x_end=stance_end, landing_x_start=l_start, landing_x_end=l_end,
                          landing_height=landing[2], gap=gap, human=human)

    @staticmethod
    def _edge(inside: Callable[[float], bool], a: float, b: float) -> float:
        """Bisection for the boundary between a (inside) and b (outside)."""
        while b - a > EDGE_TOL:
            m = 0.5 * (a + b)
            if inside(m):
                a = m
            else:
                b = m
        return 0.5 * (a + b)

    def _human_over(self, data: mujoco.MjData, x0: float, x1: float, z: float) -> bool:
        """True when a ray over the tread [x0, x1] at height z first meets a human geom."""
        top = z + HUMAN_RAY_START

        def skip(g: int, zh: float) -> bool:
            return bool(self._robot[g]) or (not self._human[g] and zh > z + 0.05)

        for x in np.arange(x0 + 0.02, x1 - 0.02 + 1e-9, HUMAN_DX):
            for y in np.linspace(-HUMAN_Y, HUMAN_Y, 5):
                h = self._cast(data, np.array([x, y, top]), skip)
                if h is not None and self._human[h[1]]:
                    return True
        return False


def sense(model: mujoco.MjModel, data: mujoco.MjData, x_stance: float | None = None,
          z_stance: float | None = None) -> SensedStep | None:
    """One-shot :meth:`TerrainSensor.sense` (build a :class:`TerrainSensor` to sense often)."""
    return TerrainSensor(model).sense(data, x_stance, z_stance)
