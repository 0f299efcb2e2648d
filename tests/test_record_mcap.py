"""MCAP logs: channels, Foxglove transforms, readability after an interrupted run."""

from __future__ import annotations

import pytest
from mcap.stream_reader import StreamReader

from wbl_mujoco.exceptions import OutputError
from wbl_mujoco.record.mcap_log import CHANNELS, McapLog, read_log


def test_round_trip(tmp_path) -> None:
    path = tmp_path / "run.mcap"
    with McapLog(path) as log:
        log.write("/automaton", 0.0, {"k": 0, "t": 0.0, "state": 3, "e": "mu", "q": "q1_1",
                                      "s": "lh_an", "p": "PIPM"})
        log.frame_transform(0.5, "world", "pelvis", [1, 2, 3], [1, 0, 0, 0])
    msgs = list(read_log(path))
    assert [m[0] for m in msgs] == ["/automaton", "/tf"]
    tf = msgs[1][2]
    assert tf["rotation"] == {"x": 0.0, "y": 0.0, "z": 0.0, "w": 1.0}
    assert tf["timestamp"] == {"sec": 0, "nsec": 500_000_000}
    assert "/tf" in CHANNELS and CHANNELS["/tf"][0] == "foxglove.FrameTransform"


def test_complete_after_an_exception(tmp_path) -> None:
    path = tmp_path / "run.mcap"
    with pytest.raises(KeyboardInterrupt):
        with McapLog(path) as log:
            for i in range(100):
                log.write("/qp", i * 1e-3, {"t": i * 1e-3, "status": "solved", "solve_us": 80})
            raise KeyboardInterrupt
    assert len(list(read_log(path))) == 100


def test_killed_writer_leaves_complete_chunks(tmp_path) -> None:
    path = tmp_path / "run.mcap"
    log = McapLog(path, chunk_size=1024)
    for i in range(2000):
        log.write("/qp", i * 1e-3, {"t": i * 1e-3, "status": "solved", "solve_us": 80})
    log._file.flush()  # the process dies here: no footer is written
    data = path.read_bytes()
    n = 0
    with open(path, "rb") as f:
        try:
            for record in StreamReader(f).records:
                n += type(record).__name__ == "Message"
        except Exception:  # noqa: BLE001 - the truncated tail
            pass
    assert n > 1000 and len(data) > 0


def test_unwritable_path_is_one_line(tmp_path) -> None:
    with pytest.raises(OutputError, match="does not exist"):
        McapLog(tmp_path / "missing" / "run.mcap")
    with pytest.raises(OutputError, match="is a folder"):
        McapLog(tmp_path)
