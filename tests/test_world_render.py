"""`wbl render`: an offscreen PNG of the composed world; no half-written output on error."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from wbl_mujoco.cli import main

ROOT = Path(__file__).resolve().parents[1]


def test_render_writes_a_png(tmp_path, capsys) -> None:
    import imageio.v3 as iio

    out = tmp_path / "scene.png"
    rc = main(["render", str(ROOT / "scenarios/stair_crack.toml"), "--out", str(out),
               "--width", "320", "--height", "180"])
    assert rc == 0, capsys.readouterr().err
    img = iio.imread(out)
    assert img.shape == (180, 320, 3)
    assert img.std() > 10  # a picture, not a blank frame
    assert [p.name for p in tmp_path.iterdir()] == ["scene.png"]  # no temporary left


def test_bad_scenario_exits_2_and_writes_nothing(tmp_path, capsys) -> None:
    out = tmp_path / "scene.png"
    rc = main(["render", str(ROOT / "tests/bad_scenarios/rise_035.toml"), "--out", str(out)])
    assert rc == 2
    assert "range" in capsys.readouterr().err
    assert list(tmp_path.iterdir()) == []


def test_missing_output_folder_exits_2(tmp_path, capsys) -> None:
    out = tmp_path / "no" / "scene.png"
    assert main(["render", str(ROOT / "scenarios/flat_walk.toml"), "--out", str(out)]) == 2
    assert "does not exist" in capsys.readouterr().err


def test_camera_frames_the_whole_staircase() -> None:
    import mujoco

    from wbl_mujoco.world.parse import load_scenario
    from wbl_mujoco.world.render import camera_for
    from wbl_mujoco.world.scene import build_scene

    scene = build_scene(load_scenario(ROOT / "scenarios/paper_fig6.toml"))
    cam = camera_for(scene)
    assert cam.type == mujoco.mjtCamera.mjCAMERA_FREE
    t = scene.scenario.treads
    assert t[0].x_start < cam.lookat[0] < t[-1].x_end
    assert -90 < cam.elevation < 0
    assert np.isfinite(cam.distance) and cam.distance > 0
    with pytest.raises(AttributeError):
        camera_for(object())


def test_falls_back_to_another_backend(tmp_path, monkeypatch) -> None:
    from wbl_mujoco.world.render import render_file

    monkeypatch.setenv("MUJOCO_GL", "no-such-backend")
    out = tmp_path / "s.png"
    backend = render_file(ROOT / "scenarios/flat_walk.toml", out, 64, 48)
    assert backend in ("egl", "osmesa") and out.is_file()
