"""Scenario data types (DESIGN.md section 5): the treads of a staircase world.

World frame: x forward (walking direction), y left, z up, [m]. Tread 0 is where the robot
starts; tread i occupies x in [x_start, x_start + length] with its top surface at z = height.
Parsing and validation of the TOML files live in :mod:`wbl_mujoco.world.parse`.
"""

from __future__ import annotations

from dataclasses import dataclass

HUGE_RISE = 0.10
"""[m] A rise with |rise| >= this is huge, a smaller one moderate (DESIGN.md section 5)."""


@dataclass(frozen=True)
class Tread:
    """One tread of the staircase.

    Attributes:
        index: position in walking order, 0 = start tread.
        rise: height of this tread minus the previous one [m] (+ up, - down); 0 for tread 0.
            For the tread after a crack it is measured from the tread before the gap.
        length: extent along x [m]; sets the step-length level of the step onto it.
        crack: True when the tread is broken (a gap with a ceiling handle above it).
        human_s: seconds a human stands on this tread once the robot is one tread away, or
            None when no human comes.
        x_start: world x of the tread's rear edge [m].
        height: world z of the tread's top surface [m].
    """

    index: int
    rise: float
    length: float
    crack: bool
    human_s: float | None
    x_start: float
    height: float

    @property
    def x_center(self) -> float:
        return self.x_start + self.length / 2.0

    @property
    def x_end(self) -> float:
        return self.x_start + self.length


@dataclass(frozen=True)
class Scenario:
    """A parsed, validated scenario.

    Attributes:
        name: scenario name.
        description: what the run shows.
        seed: seed for everything random in the run (deterministic given file and seed).
        treads: the treads in walking order.
        source: the file the scenario was read from ("<string>" otherwise).
    """

    name: str
    description: str
    seed: int
    treads: tuple[Tread, ...]
    source: str = "<string>"
