"""The simulation relation (paper Definition 6) per step interval H_k.

For the continuous run delta to implement the discrete execution gamma, on every step interval
H_k = [t_start, t_end) of step k:

* keyframe: the measured (apex velocity, step length) lies in T^-1(q_k), the cell of
  :class:`~wbl_mujoco.phase_space.keyframes.KeyframeGrid` (the one abstraction map);
* sensing: the environment action sensed from the scene equals e_k;
* contact_set: the contacts MuJoCo reports match s_k outside short switching windows;
* mode: the controller's active mode equals p_k;
* zeno: the interval lasts at least a minimum time (step times do not accumulate).
"""

from __future__ import annotations

from dataclasses import dataclass, field

from wbl_mujoco.monitor.base import Kind, Monitor, Violation
from wbl_mujoco.monitor.contacts import ContactState
from wbl_mujoco.phase_space.keyframes import KeyframeGrid
from wbl_mujoco.run.trace import DiscreteStep
from wbl_mujoco.spec.vocabulary import EnvAction, Mode, SysAction

MIN_STEP_DURATION = 0.2  # [s]; a walking step at the fastest keyframe lasts about 0.6 s
CONTACT_TOLERANCE = 0.05  # [s] of mismatch allowed per step outside the switching windows


def expected_contacts(s: SysAction) -> tuple[int, int]:
    """(feet, hands) in contact with the world during the body of a step of action s."""
    cs = s.contact_set
    return cs.n_feet, int(cs.hand_in_contact)


def contact_set_matches(s: SysAction, contacts: ContactState, grasping: bool) -> bool:
    """True when MuJoCo's contacts (plus an active grasp, which is an equality, not a contact)
    realize the contact set of s."""
    feet, hands = expected_contacts(s)
    return contacts.feet == feet and contacts.hands + int(grasping) == hands


@dataclass(frozen=True)
class StepMeasurement:
    """What the run measured over one step interval.

    Attributes:
        k: step index.
        t_start, t_end: the interval H_k [s].
        e_sensed: environment action sensed from the scene at the step's start.
        apex_velocity: measured apex velocity [m/s] (None when not measured).
        step_length: measured step length [m] (None when not measured).
        contact_mismatch: time [s] outside switching windows when contacts did not match s_k.
        contact_seen: an example of a mismatching contact set (limb names).
        modes: the controller modes active during the interval.
    """

    k: int
    t_start: float
    t_end: float
    e_sensed: EnvAction
    apex_velocity: float | None
    step_length: float | None
    contact_mismatch: float = 0.0
    contact_seen: frozenset[str] = field(default_factory=frozenset)
    modes: frozenset[Mode] = field(default_factory=frozenset)


class RelationMonitor(Monitor):
    """Checks each finished step interval against its discrete step."""

    name = "relation"

    def __init__(self, grid: KeyframeGrid, min_duration: float = MIN_STEP_DURATION,
                 contact_tolerance: float = CONTACT_TOLERANCE) -> None:
        self.grid = grid
        self.min_duration = min_duration
        self.contact_tolerance = contact_tolerance

    def observe(self, step: DiscreteStep, m: StepMeasurement) -> list[Violation]:
        out: list[Violation] = []

        def add(clause: str, values: dict, message: str) -> None:
            out.append(Violation(self.name, clause, Kind.RELATION, step.k, m.t_end, values,
                                 message))

        cell = self.grid.cell(step.q)
        if m.apex_velocity is None or m.step_length is None:
            add("keyframe", {"q": step.q.name}, f"step {step.k}: keyframe not measured")
        elif not cell.contains(m.apex_velocity, m.step_length):
            add("keyframe",
                {"q": step.q.name, "apex_velocity": m.apex_velocity,
                 "step_length": m.step_length, "cell": [cell.v_lo, cell.v_hi, cell.l_lo,
                                                        cell.l_hi]},
                f"measured ({m.apex_velocity:.3f} m/s, {m.step_length:.3f} m) outside "
                f"T^-1({step.q}) = [{cell.v_lo:.2f}, {cell.v_hi:.2f}] m/s x "
                f"[{cell.l_lo:.2f}, {cell.l_hi:.2f}] m")
        if m.e_sensed is not step.e:
            add("sensing", {"e": step.e.value, "sensed": m.e_sensed.value},
                f"sensed {m.e_sensed} but the step is e = {step.e}")
        if m.contact_mismatch > self.contact_tolerance:
            add("contact_set", {"s": step.s.value, "seen": sorted(m.contact_seen),
                                "mismatch_s": m.contact_mismatch},
                f"contacts {sorted(m.contact_seen)} do not realize {step.s} for "
                f"{m.contact_mismatch:.3f} s")
        if m.modes and m.modes != {step.p}:
            add("mode", {"p": step.p.value, "seen": sorted(x.value for x in m.modes)},
                f"controller ran {sorted(x.value for x in m.modes)} but p = {step.p}")
        if m.t_end - m.t_start < self.min_duration:
            add("zeno", {"duration": m.t_end - m.t_start},
                f"step lasted {m.t_end - m.t_start:.3f} s (< {self.min_duration} s)")
        return out
