"""MCAP run logs with JSON-schema channels (DESIGN.md section 7).

Every topic has a JSON schema registered once; messages are JSON objects. Body poses go on
``/tf`` as ``foxglove.FrameTransform``-shaped messages so Foxglove's 3-D panel can show a run.
Chunks are small and the writer is finished on any exit path (exceptions, Ctrl-C), so a run
that fails still leaves a complete file; a process killed outright leaves every complete chunk
readable by a streaming reader.
"""

from __future__ import annotations

import json
from collections.abc import Iterator, Mapping
from pathlib import Path
from types import TracebackType
from typing import Any

from mcap.reader import make_reader
from mcap.writer import CompressionType, Writer

from wbl_mujoco.exceptions import OutputError

_NUM = {"type": "number"}
_VEC = {"type": "array", "items": _NUM}
_STR = {"type": "string"}


def _obj(**props: Any) -> dict[str, Any]:
    return {"type": "object", "properties": props}


# topic -> (schema name, JSON schema). One place defines what each channel carries.
CHANNELS: dict[str, tuple[str, dict[str, Any]]] = {
    "/robot/state": ("wbl.RobotState", _obj(t=_NUM, qpos=_VEC, qvel=_VEC, ctrl=_VEC)),
    "/com": ("wbl.CoM", _obj(t=_NUM, com=_VEC, com_ref=_VEC, vcom=_VEC, vcom_ref=_VEC)),
    "/automaton": ("wbl.AutomatonStep", _obj(k=_NUM, t=_NUM, state=_NUM, e=_STR, q=_STR,
                                             s=_STR, p=_STR)),
    "/keyframe": ("wbl.Keyframe", _obj(k=_NUM, t=_NUM, q=_STR, apex_velocity=_NUM,
                                       step_length=_NUM, v_cell=_VEC, l_cell=_VEC)),
    "/contacts": ("wbl.Contacts", _obj(t=_NUM, limbs={"type": "array", "items": _STR},
                                       world={"type": "array", "items": _STR})),
    "/qp": ("wbl.QPStatus", _obj(t=_NUM, status=_STR, solve_us=_NUM, build_us=_NUM,
                                 iterations=_NUM, fallback={"type": "boolean"})),
    "/monitor": ("wbl.MonitorEvent", _obj(t=_NUM, monitor=_STR, clause=_STR, kind=_STR,
                                          step=_NUM, message=_STR, values={"type": "object"})),
    "/tf": ("foxglove.FrameTransform", _obj(
        timestamp=_obj(sec=_NUM, nsec=_NUM), parent_frame_id=_STR, child_frame_id=_STR,
        translation=_obj(x=_NUM, y=_NUM, z=_NUM), rotation=_obj(x=_NUM, y=_NUM, z=_NUM, w=_NUM),
    )),
}


def check_writable(path: str | Path) -> Path:
    """Fail with one line, before a run starts, when ``path`` cannot be created."""
    p = Path(path)
    if not p.parent.is_dir():
        raise OutputError(f"cannot write {p}: folder {p.parent} does not exist")
    if p.is_dir():
        raise OutputError(f"cannot write {p}: it is a folder")
    try:
        with open(p, "ab"):
            pass
    except OSError as exc:
        raise OutputError(f"cannot write {p}: {exc.strerror}") from None
    return p


class McapLog:
    """A writer for one run; use as a context manager.

    Args:
        path: the .mcap file to write (created or truncated).
        chunk_size: bytes per chunk; small so that little is lost if the process dies.
    """

    def __init__(self, path: str | Path, chunk_size: int = 64 * 1024) -> None:
        self.path = check_writable(path)
        self._file = open(self.path, "wb")  # noqa: SIM115 - closed in close()
        self._writer = Writer(self._file, chunk_size=chunk_size,
                              compression=CompressionType.ZSTD)
        self._writer.start(profile="", library="wbl_mujoco")
        self._channels: dict[str, int] = {}
        self._seq = 0
        self.closed = False

    def _channel(self, topic: str) -> int:
        cid = self._channels.get(topic)
        if cid is None:
            name, schema = CHANNELS[topic]
            sid = self._writer.register_schema(name=name, encoding="jsonschema",
                                               data=json.dumps(schema).encode())
            cid = self._writer.register_channel(topic=topic, message_encoding="json",
                                                schema_id=sid)
            self._channels[topic] = cid
        return cid

    def write(self, topic: str, t: float, message: Mapping[str, Any]) -> None:
        """Log ``message`` on ``topic`` at simulation time ``t`` [s]."""
        ns = int(round(t * 1e9))
        self._seq += 1
        self._writer.add_message(self._channel(topic), log_time=ns, publish_time=ns,
                                 data=json.dumps(message, separators=(",", ":")).encode(),
                                 sequence=self._seq)

    def frame_transform(self, t: float, parent: str, child: str, pos: Any, quat_wxyz: Any) -> None:
        """A body pose on /tf (MuJoCo's w-first quaternion, Foxglove's x, y, z, w fields)."""
        ns = int(round(t * 1e9))
        self.write("/tf", t, {
            "timestamp": {"sec": ns // 1_000_000_000, "nsec": ns % 1_000_000_000},
            "parent_frame_id": parent, "child_frame_id": child,
            "translation": {"x": float(pos[0]), "y": float(pos[1]), "z": float(pos[2])},
            "rotation": {"x": float(quat_wxyz[1]), "y": float(quat_wxyz[2]),
                         "z": float(quat_wxyz[3]), "w": float(quat_wxyz[0])},
        })

    def close(self) -> None:
        if not self.closed:
            self.closed = True
            try:
                self._writer.finish()
            finally:
                self._file.close()

    def __enter__(self) -> McapLog:
        return self

    def __exit__(self, exc_type: type[BaseException] | None, exc: BaseException | None,
                 tb: TracebackType | None) -> None:
        self.close()  # on KeyboardInterrupt and errors too: the file stays complete


def read_log(path: str | Path) -> Iterator[tuple[str, float, dict[str, Any]]]:
    """(topic, time [s], message) of every message in log order."""
    with open(path, "rb") as f:
        reader = make_reader(f)
        for _schema, channel, message in reader.iter_messages(log_time_order=True):
            yield channel.topic, message.log_time * 1e-9, json.loads(message.data)
