"""Offscreen picture of a scenario's world: robot at home, humans on their treads.

MuJoCo picks its OpenGL backend from ``MUJOCO_GL`` when it is first imported, so the fallback
from EGL to OSMesa cannot happen inside one process. :func:`render_file` therefore renders in a
child process (``python -m wbl_mujoco.world.render``) with ``MUJOCO_GL`` = the caller's value or
``egl``, and when that fails for lack of a GL context it retries once with ``osmesa``. The PNG is
written to a temporary file in the output's folder and renamed, so an error never leaves a
half-written picture.
"""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import numpy as np

from wbl_mujoco.exceptions import OutputError
from wbl_mujoco.record.atomic import write_bytes_atomic

GL_FAILURE = 3  # exit code of the child process when no OpenGL context can be made
FOVY = 45.0  # [deg], MuJoCo's default free-camera field of view


def camera_for(scene: object) -> object:
    """A free camera that frames all treads, the handles and the humans.

    Seen from the robot's right-hand side (-y), a little behind the start and above, looking at
    the middle of the staircase; the distance fits the staircase's length in the view.
    """
    import mujoco

    treads = scene.scenario.treads  # type: ignore[attr-defined]
    x0, x1 = treads[0].x_start, treads[-1].x_end
    z_mean = float(np.mean([t.height for t in treads]))
    cam = mujoco.MjvCamera()
    cam.type = mujoco.mjtCamera.mjCAMERA_FREE
    span = max(x1 - x0, 4.0)
    # between treads and handles; a little towards the start, which perspective makes larger
    cam.lookat[:] = [(x0 + x1) / 2.0 - 0.07 * span, 0.0, z_mean + 0.9]
    cam.azimuth = 58.0
    cam.elevation = -24.0
    # half the span across the horizontal half field of view (16:9), plus a margin
    cam.distance = 0.5 * span / np.tan(np.radians(FOVY) / 2.0) / (16.0 / 9.0) * 1.2 + 1.5
    return cam


def render_scene(scene: object, width: int = 1600, height: int = 900) -> np.ndarray:
    """RGB image (height, width, 3) uint8 of the scene: robot at home, humans standing."""
    import mujoco

    from wbl_mujoco.world.human import HumanScript

    model = scene.model  # type: ignore[attr-defined]
    model.vis.global_.offwidth = max(model.vis.global_.offwidth, width)
    model.vis.global_.offheight = max(model.vis.global_.offheight, height)
    data = mujoco.MjData(model)
    scene.reset(data)  # type: ignore[attr-defined]
    for h in scene.humans:  # type: ignore[attr-defined]
        pose = HumanScript(h).standing_pose()
        mid = scene.mocap_id(h)  # type: ignore[attr-defined]
        data.mocap_pos[mid] = pose.pos
        data.mocap_quat[mid] = pose.quat
    mujoco.mj_forward(model, data)
    with mujoco.Renderer(model, height=height, width=width) as renderer:
        renderer.update_scene(data, camera=camera_for(scene))
        return renderer.render().copy()


def write_png(image: np.ndarray, out: Path) -> None:
    """Write ``image`` to ``out`` atomically (temporary file in the same folder, then rename)."""
    import imageio.v3 as iio

    out = Path(out)
    if not out.parent.is_dir():
        raise OutputError(f"{out}: folder {out.parent} does not exist")
    write_bytes_atomic(out, iio.imwrite("<bytes>", image, extension=".png"))


def render_file(path: str | Path, out: str | Path, width: int = 1600, height: int = 900,
                levels: int = 3) -> str:
    """Render the scenario file ``path`` to the PNG ``out``; returns the GL backend used.

    The scenario is validated here first (a bad file raises its ScenarioError line); the
    picture is made in a child process, with the EGL -> OSMesa fallback (any failure of the
    child other than a project error moves on to the next backend).
    """
    from wbl_mujoco.world.parse import load_scenario

    load_scenario(path, levels=levels)
    out = Path(out)
    if not out.parent.is_dir():
        raise OutputError(f"{out}: folder {out.parent} does not exist")
    first = os.environ.get("MUJOCO_GL", "egl") or "egl"
    backends = [first] + [b for b in ("egl", "osmesa") if b != first]
    errors = []
    for backend in backends:
        env = dict(os.environ, MUJOCO_GL=backend, PYOPENGL_PLATFORM=backend)
        if backend not in ("egl", "osmesa"):
            env.pop("PYOPENGL_PLATFORM")
        proc = subprocess.run(
            [sys.executable, "-m", "wbl_mujoco.world.render", str(path), str(out), str(width),
             str(height), str(levels)],
            env=env, capture_output=True, text=True, check=False)
        if proc.returncode == 0:
            return backend
        last = (proc.stderr.strip().splitlines() or ["(no message)"])[-1]
        if proc.returncode == 2:  # a project error (output folder, scenario): no retry
            raise OutputError(last)
        errors.append(f"{backend}: {last}")  # GL_FAILURE or a crash of the backend: next one
    raise OutputError(f"{out}: no offscreen OpenGL context: " + "; ".join(errors))


def _main(argv: list[str]) -> int:
    from wbl_mujoco.exceptions import WblError
    from wbl_mujoco.world.parse import load_scenario
    from wbl_mujoco.world.scene import build_scene

    path, out, width, height, levels = argv[0], Path(argv[1]), int(argv[2]), int(argv[3]), \
        int(argv[4])
    try:
        scene = build_scene(load_scenario(path, levels=levels))
    except WblError as exc:
        print(exc, file=sys.stderr)
        return 2
    try:
        image = render_scene(scene, width, height)
    except Exception as exc:  # GL context creation: backend-specific exception types
        print(f"{type(exc).__name__}: {exc}", file=sys.stderr)
        return GL_FAILURE
    try:
        write_png(image, out)
    except WblError as exc:
        print(exc, file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(_main(sys.argv[1:]))
