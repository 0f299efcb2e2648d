"""Read a run's MCAP log (channels of :data:`wbl_mujoco.record.mcap_log.CHANNELS`) into typed
data: the CoM samples as arrays, the discrete execution as :class:`DiscreteStep` s with their
start times, the measured keyframes and the monitor events.

Everything is in the world frame, positions in [m], velocities in [m/s], times in [s] of
simulation time. A log whose writer was killed (no footer) is read up to its last complete
chunk. Any defect of the file is a :class:`~wbl_mujoco.exceptions.WblError` whose one-line
message names the file and what is wrong.
"""

from __future__ import annotations

import json
import math
import struct
from collections.abc import Callable, Iterator, Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
from mcap.exceptions import McapError
from mcap.records import Channel, Message
from mcap.stream_reader import StreamReader
from mcap.writer import MCAP0_MAGIC

from wbl_mujoco.exceptions import WblError
from wbl_mujoco.record.mcap_log import read_log
from wbl_mujoco.run.trace import DiscreteStep
from wbl_mujoco.spec.vocabulary import EnvAction, Keyframe, Mode, SysAction


@dataclass(frozen=True)
class ComTrace:
    """The decimated ``/com`` samples, sorted by time.

    Attributes:
        t: sample times [s], shape (n,).
        com, com_ref: measured and reference CoM position [m], world frame, shape (n, 3).
        vcom, vcom_ref: measured and reference CoM velocity [m/s], world frame, shape (n, 3).
    Missing or null values are NaN.
    """

    t: np.ndarray
    com: np.ndarray
    com_ref: np.ndarray
    vcom: np.ndarray
    vcom_ref: np.ndarray

    def __len__(self) -> int:
        return int(self.t.shape[0])

    def window(self, t0: float, t1: float) -> np.ndarray:
        """Indices of the samples with t0 <= t <= t1."""
        return np.flatnonzero((self.t >= t0) & (self.t <= t1))


@dataclass(frozen=True)
class MeasuredKeyframe:
    """``/keyframe`` of step k, logged at the step's end: the keyframe q commanded for the step,
    its measured apex velocity [m/s] and step length [m] (NaN when not measured, e.g. after a
    fall), and the cell T^-1(q) as (lo, hi) bounds (None when not logged)."""

    k: int
    t: float
    q: str
    apex_velocity: float
    step_length: float
    v_cell: tuple[float, float] | None
    l_cell: tuple[float, float] | None


@dataclass(frozen=True)
class MonitorEvent:
    """One ``/monitor`` event: which monitor, the spec clause, the kind of event, the step."""

    t: float
    monitor: str
    clause: str
    kind: str
    step: int | None
    message: str


@dataclass(frozen=True)
class RunLog:
    """A run's log as typed data.

    Attributes:
        path: the file read.
        com: the CoM samples.
        steps: the discrete execution gamma, one entry per ``/automaton`` message, by k.
        step_start: start time [s] of each step, shape (len(steps),).
        automaton_states: the automaton state each step started in (None if not logged).
        keyframes: measured keyframes by step k (steps without one are absent).
        events: monitor events by time.
        t_end: time [s] of the last message in the log.
        truncated: True when the file had no footer and was read up to its last full chunk.
    """

    path: Path
    com: ComTrace
    steps: tuple[DiscreteStep, ...]
    step_start: np.ndarray
    automaton_states: tuple[int | None, ...]
    keyframes: Mapping[int, MeasuredKeyframe]
    events: tuple[MonitorEvent, ...]
    t_end: float
    truncated: bool = False

    def step_interval(self, i: int) -> tuple[float, float]:
        """[t_start, t_end] [s] of the i-th step: from its ``/automaton`` message to the next
        one; the last step ends at its ``/keyframe`` message or, without one, at the log's
        last message."""
        t0 = float(self.step_start[i])
        if i + 1 < len(self.steps):
            return t0, float(self.step_start[i + 1])
        kf = self.keyframes.get(self.steps[i].k)
        return t0, (kf.t if kf is not None and kf.t > t0 else max(self.t_end, t0))


def _messages(path: Path) -> tuple[list[tuple[str, float, dict[str, Any]]], bool]:
    """(topic, t [s], message) in log order, and whether the file was truncated."""
    with open(path, "rb") as f:
        head = f.read(len(MCAP0_MAGIC))
    if head != MCAP0_MAGIC:
        raise WblError(f"{path}: not an MCAP file (" + ("it is empty)" if not head else
                       "it does not start with the MCAP magic bytes)"))
    try:
        return list(read_log(path)), False
    except json.JSONDecodeError as exc:
        raise WblError(f"{path}: a message is not JSON ({exc.msg})") from None
    except (McapError, OSError, struct.error):
        pass  # no footer or summary: a killed writer; stream the complete chunks instead
    out: list[tuple[str, float, dict[str, Any]]] = []
    channels: dict[int, str] = {}
    with open(path, "rb") as f:
        records: Iterator[Any] = iter(StreamReader(f).records)
        while (rec := _next_record(records)) is not None:
            if isinstance(rec, Channel):
                channels[rec.id] = rec.topic
            elif isinstance(rec, Message) and rec.channel_id in channels:
                try:
                    msg = json.loads(rec.data)
                except json.JSONDecodeError as exc:
                    raise WblError(f"{path}: a message on {channels[rec.channel_id]} is not "
                                   f"JSON ({exc.msg})") from None
                out.append((channels[rec.channel_id], rec.log_time * 1e-9, msg))
    if not out:
        raise WblError(f"{path}: MCAP file cut short before its first complete chunk")
    out.sort(key=lambda m: m[1])
    return out, True


def _next_record(records: Iterator[Any]) -> Any:
    """The next record, or None at the end of the file or at its torn tail."""
    try:
        return next(records)
    except Exception:  # noqa: BLE001 - StopIteration, or a torn tail (zstd, struct, ...)
        return None


def _num(value: Any) -> float:
    if value is None:
        return math.nan
    if isinstance(value, bool) or not isinstance(value, int | float):
        raise TypeError(f"expected a number, got {value!r}")
    return float(value)


def _vec(value: Any, n: int) -> list[float]:
    if value is None:
        return [math.nan] * n
    if not isinstance(value, list) or len(value) != n:
        raise TypeError(f"expected a list of {n} numbers, got {value!r}")
    return [_num(v) for v in value]


def _cell(value: Any) -> tuple[float, float] | None:
    if value is None:
        return None
    lo, hi = _vec(value, 2)
    return None if math.isnan(lo) or math.isnan(hi) else (lo, hi)


class _Field:
    """Reads fields of one message and names the file, topic and time on any defect."""

    def __init__(self, path: Path, topic: str, t: float, msg: Any) -> None:
        self.where = f"{path}: {topic} message at t={t:.3f} s"
        if not isinstance(msg, dict):
            raise WblError(f"{self.where} is not a JSON object")
        self.msg = msg
        self.log_time = t

    def time(self) -> float:
        """The message's own ``t`` [s], or its log time when it has none."""
        t = self.get("t", _num)
        return self.log_time if math.isnan(t) else t

    def get(self, name: str, parse: Any, *, required: bool = False) -> Any:
        """``parse`` of field ``name`` (of None when the field is absent and not required)."""
        if name not in self.msg and required:
            raise WblError(f"{self.where} has no field {name!r}")
        try:
            return parse(self.msg.get(name))
        except (TypeError, ValueError) as exc:
            raise WblError(f"{self.where}: field {name!r}: {exc}") from None


def _int(value: Any) -> int:
    x = _num(value)
    if math.isnan(x) or x != int(x):
        raise ValueError(f"expected an integer, got {value!r}")
    return int(x)


def _opt_int(value: Any) -> int | None:
    return None if value is None else _int(value)


_VOCABULARY: dict[str, Callable[[str], object]] = {"e": EnvAction, "q": Keyframe.parse,
                                                    "s": SysAction, "p": Mode}


def _checked(parse: Callable[[str], object]) -> Callable[[Any], str]:
    """A field parser: the value must be a string that ``parse`` accepts."""
    def check(value: Any) -> str:
        parse(_text(value))
        return _text(value)
    return check


def _text(value: Any) -> str:
    if value is not None and not isinstance(value, str):
        raise TypeError(f"expected a string, got {value!r}")
    return value or ""


def read_run_log(path: str | Path) -> RunLog:
    """Read ``path`` into a :class:`RunLog`.

    Raises:
        WblError: the file is missing, not MCAP, has a malformed message on a channel read
            here, or has no ``/automaton`` message (then there are no steps to plot).
    """
    p = Path(path)
    if not p.is_file():
        raise WblError(f"{p}: {'not a file' if p.exists() else 'no such file'}")
    try:
        messages, truncated = _messages(p)
    except OSError as exc:
        raise WblError(f"{p}: cannot read: {exc.strerror or exc}") from None
    com_rows: list[list[float]] = []
    autos: list[tuple[float, int, int | None, DiscreteStep]] = []
    keyframes: dict[int, MeasuredKeyframe] = {}
    events: list[MonitorEvent] = []
    for topic, t, msg in messages:
        if topic == "/com":
            f = _Field(p, topic, t, msg)
            com_rows.append([f.time(), *(x for name in ("com", "com_ref", "vcom", "vcom_ref")
                                         for x in f.get(name, lambda v: _vec(v, 3)))])
        elif topic == "/automaton":
            f = _Field(p, topic, t, msg)
            k = f.get("k", _int, required=True)
            val = {name: f.get(name, _checked(parse), required=True)
                   for name, parse in _VOCABULARY.items()}
            autos.append((f.time(), k, f.get("state", _opt_int),
                          DiscreteStep.from_valuation(k, val)))
        elif topic == "/keyframe":
            f = _Field(p, topic, t, msg)
            k = f.get("k", _int, required=True)
            keyframes[k] = MeasuredKeyframe(
                k, f.time(), f.get("q", _text), f.get("apex_velocity", _num),
                f.get("step_length", _num), f.get("v_cell", _cell), f.get("l_cell", _cell))
        elif topic == "/monitor":
            f = _Field(p, topic, t, msg)
            events.append(MonitorEvent(
                f.time(), *(f.get(name, _text) for name in ("monitor", "clause", "kind")),
                f.get("step", _opt_int), f.get("message", _text)))
    if not autos:
        raise WblError(f"{p}: no /automaton messages, so no steps to plot")
    autos.sort(key=lambda a: (a[1], a[0]))
    for a, b in zip(autos, autos[1:], strict=False):
        if a[1] == b[1]:
            raise WblError(f"{p}: /automaton step k={a[1]} is logged twice")
        if b[0] < a[0]:
            raise WblError(f"{p}: /automaton step k={b[1]} starts at t={b[0]:.3f} s, before "
                           f"step k={a[1]} at t={a[0]:.3f} s")
    com_rows.sort(key=lambda r: r[0])
    arr = np.array(com_rows, dtype=float).reshape(-1, 13)
    arr.setflags(write=False)
    com = ComTrace(t=arr[:, 0], com=arr[:, 1:4], com_ref=arr[:, 4:7], vcom=arr[:, 7:10],
                   vcom_ref=arr[:, 10:13])
    start = np.array([a[0] for a in autos], dtype=float)
    start.setflags(write=False)
    return RunLog(path=p, com=com, steps=tuple(a[3] for a in autos), step_start=start,
                  automaton_states=tuple(a[2] for a in autos), keyframes=keyframes,
                  events=tuple(sorted(events, key=lambda e: e.t)),
                  t_end=max(m[1] for m in messages), truncated=truncated)
