"""The discrete vocabulary of the WBL game (paper Section IV-A, DESIGN.md section 2).

One definition, imported by every layer: the environment actions ``e``, the contact actions
``s`` with the limbs each one puts in contact, the locomotion modes ``p``, the discrete
keyframes ``q`` of an N x N grid, and the keyframe moves ``moves(v, l, x)`` that clause S5
allows. The continuous meaning of a keyframe (apex velocity in [m/s], step length in [m]) lives
in :mod:`wbl_mujoco.phase_space.keyframes`.
"""

from __future__ import annotations

import enum
from dataclasses import dataclass
from types import MappingProxyType


class EnvAction(enum.StrEnum):
    """Environment action e (paper Eq. (5)): the terrain of the next step or an event."""

    MD = "md"  # moderateDownward
    HD = "hd"  # hugeDownward
    MU = "mu"  # moderateUpward
    HU = "hu"  # hugeUpward
    SC = "sc"  # stairCrack
    HA = "ha"  # humanAppear

    @property
    def is_normal(self) -> bool:
        """True for the four terrain actions, False for the two unexpected events."""
        return self in NORMAL_ENV_ACTIONS

    @property
    def is_huge(self) -> bool:
        return self in (EnvAction.HD, EnvAction.HU)

    @property
    def long_name(self) -> str:
        return _ENV_LONG[self]


_ENV_LONG = {
    EnvAction.MD: "moderateDownward",
    EnvAction.HD: "hugeDownward",
    EnvAction.MU: "moderateUpward",
    EnvAction.HU: "hugeUpward",
    EnvAction.SC: "stairCrack",
    EnvAction.HA: "humanAppear",
}

NORMAL_ENV_ACTIONS: frozenset[EnvAction] = frozenset(
    {EnvAction.MD, EnvAction.HD, EnvAction.MU, EnvAction.HU}
)


class Limb(enum.StrEnum):
    """Contact roles of a limb within one step; the mapping to left/right is the planner's."""

    NONE = "n"
    HIND = "h"  # the rear limb (stance leg / arm behind the CoM)
    FORE = "f"  # the front limb
    DUAL = "d"  # both legs


class SysAction(enum.StrEnum):
    """Contact action s (paper Eq. (6)): ``l<i>_a<j>`` = leg contact i, arm contact j."""

    LH_AN = "lh_an"  # legHind armNo: single support walking
    LH_AH = "lh_ah"  # legHind armHind: hind arm pushes (huge rise)
    LH_AF = "lh_af"  # legHind armFore: fore arm braces (huge drop)
    LN_AF = "ln_af"  # legNo armFore: hanging from the ceiling handle
    LD_AH = "ld_ah"  # legDual armHind: stop in double support
    LD_AF = "ld_af"  # legDual armFore: stop in double support

    @property
    def legs(self) -> Limb:
        return Limb(self.value[1])

    @property
    def arm(self) -> Limb:
        return Limb(self.value[4])

    @property
    def contact_set(self) -> ContactSet:
        return ContactSet(legs=self.legs, arm=self.arm)


@dataclass(frozen=True)
class ContactSet:
    """Which limbs are in contact with the world during a step of action s.

    ``legs``: HIND one stance foot, DUAL both feet, NONE no foot. ``arm``: NONE, HIND or FORE
    one hand. For the stop actions (``ld_*``) the arm letter is the paper's label; the stop is
    a double-support stance and the hand stays free.
    """

    legs: Limb
    arm: Limb

    @property
    def n_feet(self) -> int:
        return {Limb.NONE: 0, Limb.HIND: 1, Limb.DUAL: 2}[self.legs]

    @property
    def hand_in_contact(self) -> bool:
        """True when a hand carries load (MMCM pushes/braces, PM hangs)."""
        return self.arm is not Limb.NONE and self.legs is not Limb.DUAL


class Mode(enum.StrEnum):
    """Locomotion mode p (paper Definition 5)."""

    PIPM = "PIPM"  # prismatic inverted pendulum, single foot
    PM = "PM"  # pendulum, hanging from the ceiling handle
    SLM = "SLM"  # stop-launch, double support
    MMCM = "MMCM"  # modified multi-contact, leg + arm


MODE_OF_ACTION: MappingProxyType[SysAction, Mode] = MappingProxyType(
    {
        SysAction.LH_AN: Mode.PIPM,
        SysAction.LN_AF: Mode.PM,
        SysAction.LD_AH: Mode.SLM,
        SysAction.LD_AF: Mode.SLM,
        SysAction.LH_AH: Mode.MMCM,
        SysAction.LH_AF: Mode.MMCM,
    }
)

# Clause S1-S3: the contact actions allowed for each environment action.
ALLOWED_ACTIONS: MappingProxyType[EnvAction, frozenset[SysAction]] = MappingProxyType(
    {
        EnvAction.MD: frozenset({SysAction.LH_AN, SysAction.LH_AH, SysAction.LH_AF}),
        EnvAction.MU: frozenset({SysAction.LH_AN, SysAction.LH_AH, SysAction.LH_AF}),
        EnvAction.HU: frozenset({SysAction.LH_AH}),
        EnvAction.HD: frozenset({SysAction.LH_AF}),
        EnvAction.SC: frozenset({SysAction.LN_AF}),
        EnvAction.HA: frozenset({SysAction.LD_AH, SysAction.LD_AF}),
    }
)

# Clause S5: level changes (d_velocity, d_step_length) allowed when the next action is x.
# The paper prints only md; mu, hd, hu are this project's reconstruction (DESIGN.md section 2).
LEVEL_MOVES: MappingProxyType[EnvAction, tuple[tuple[int, int], ...]] = MappingProxyType(
    {
        EnvAction.MD: ((0, 0), (1, 0), (0, 1)),
        EnvAction.MU: ((0, 0), (-1, 0), (0, -1)),
        EnvAction.HD: ((1, 0), (0, 1), (1, 1)),
        EnvAction.HU: ((-1, 0), (0, -1), (-1, -1)),
    }
)

SWING = "swing"
STOP = "stop"


@dataclass(frozen=True, order=True)
class Keyframe:
    """A discrete keyframe q: a normal grid cell (v, l) or one of ``swing``/``stop``.

    ``v`` is the apex-velocity level and ``l`` the step-length level, both in 0..N-1; for the
    special keyframes both are None and ``special`` names them.
    """

    v: int | None = None
    l: int | None = None
    special: str | None = None

    @property
    def is_normal(self) -> bool:
        return self.special is None

    @property
    def name(self) -> str:
        return self.special if self.special is not None else f"q{self.v}_{self.l}"

    def __str__(self) -> str:
        return self.name

    @staticmethod
    def parse(name: str) -> Keyframe:
        """Inverse of :attr:`name`: ``"q1_2"`` -> Keyframe(1, 2); ``"swing"``/``"stop"``."""
        if name in (SWING, STOP):
            return Keyframe(special=name)
        if name.startswith("q") and "_" in name:
            a, b = name[1:].split("_", 1)
            if a.isdigit() and b.isdigit():
                return Keyframe(int(a), int(b))
        raise ValueError(f"not a keyframe name: {name!r}")


def keyframes(n: int) -> tuple[Keyframe, ...]:
    """All keyframes of an N x N grid in domain order: q0_0 .. q{N-1}_{N-1}, swing, stop."""
    if n < 1:
        raise ValueError(f"number of levels must be >= 1, got {n}")
    normal = tuple(Keyframe(v, l) for v in range(n) for l in range(n))
    return normal + (Keyframe(special=SWING), Keyframe(special=STOP))


def nominal_keyframe(n: int) -> Keyframe:
    """The normal keyframe q{N//2}_{N//2}, where the walk resumes after a swing or a stop (S5')."""
    return Keyframe(n // 2, n // 2)


def moves(q: Keyframe, x: EnvAction, n: int) -> frozenset[Keyframe]:
    """Keyframes allowed next when the current keyframe is q and the next action is x (S5, S5').

    Normal q and normal x: the level changes of :data:`LEVEL_MOVES` clipped to 0..N-1.
    q in {swing, stop} and normal x: the nominal step length with any apex velocity (S5').
    x in {sc, ha}: the keyframe is fixed by S6/S7 (swing/stop) whatever q was.
    """
    if x is EnvAction.SC:
        return frozenset({Keyframe(special=SWING)})
    if x is EnvAction.HA:
        return frozenset({Keyframe(special=STOP)})
    if not q.is_normal:
        return frozenset(Keyframe(v, n // 2) for v in range(n))
    v, l = q.v or 0, q.l or 0
    out = set()
    for dv, dl in LEVEL_MOVES[x]:
        out.add(Keyframe(min(max(v + dv, 0), n - 1), min(max(l + dl, 0), n - 1)))
    return frozenset(out)
