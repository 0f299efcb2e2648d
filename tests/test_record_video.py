"""Video recorder: a playable H.264 file at the requested rate, nothing left on errors."""

from __future__ import annotations

import imageio.v2 as imageio
import mujoco
import pytest

from wbl_mujoco.exceptions import OutputError
from wbl_mujoco.record.video import VideoRecorder, tracking_camera

XML = """<mujoco><worldbody><light pos="0 0 3"/><geom type="plane" size="2 2 .1"/>
<body name="ball" pos="0 0 1"><freejoint/><geom type="sphere" size=".1" rgba="1 0 0 1"/>
</body></worldbody></mujoco>"""


def test_writes_frames_at_fps(tmp_path) -> None:
    model = mujoco.MjModel.from_xml_string(XML)
    data = mujoco.MjData(model)
    out = tmp_path / "ball.mp4"
    with VideoRecorder(out, model, tracking_camera(1), fps=30, width=160, height=120) as rec:
        while data.time < 1.0:
            if rec.due(data.time):
                rec.capture(data, f"t={data.time:.2f}")
            mujoco.mj_step(model, data)
    assert rec.frames == 30
    reader = imageio.get_reader(str(out), format="FFMPEG")
    assert reader.count_frames() == 30
    assert reader.get_data(0).shape == (120, 160, 3)
    assert reader.get_meta_data()["codec"] == "h264"
    assert not [p for p in tmp_path.iterdir() if p.name.startswith(".")]


def test_interrupted_run_leaves_a_complete_file(tmp_path) -> None:
    model = mujoco.MjModel.from_xml_string(XML)
    data = mujoco.MjData(model)
    out = tmp_path / "ball.mp4"
    with pytest.raises(KeyboardInterrupt):
        with VideoRecorder(out, model, tracking_camera(1), width=160, height=120) as rec:
            for _ in range(5):
                rec.capture(data, "x")
            raise KeyboardInterrupt
    assert imageio.get_reader(str(out), format="FFMPEG").count_frames() == 5


def test_missing_folder_is_one_line(tmp_path) -> None:
    model = mujoco.MjModel.from_xml_string(XML)
    with pytest.raises(OutputError, match="does not exist"):
        VideoRecorder(tmp_path / "no" / "x.mp4", model, tracking_camera(1))
