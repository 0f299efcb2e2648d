"""Render the controller's stand + push trial (or the single step) to an MP4 for a person to watch.

The robot stands on flat ground under the whole-body controller and takes 150 N pelvis pushes
for 0.1 s forward (t = 1 s), backward (3 s), to the left (5 s) and to the right (7 s); a red
arrow shows each push while it acts. ``--scene step`` renders the single step instead.
Offscreen rendering (MUJOCO_GL=egl by default), H.264 through imageio-ffmpeg; ``--stills DIR``
also writes a PNG every ``--still-every`` seconds.

Usage: MUJOCO_GL=egl .venv/bin/python scripts/render_control.py --out control.mp4 [--stills DIR]
"""

from __future__ import annotations

import os

os.environ.setdefault("MUJOCO_GL", "egl")

import argparse  # noqa: E402
from pathlib import Path  # noqa: E402

import imageio.v2 as imageio  # noqa: E402
import mujoco  # noqa: E402
import numpy as np  # noqa: E402

from wbl_mujoco.control.controller import ControlInfo  # noqa: E402
from wbl_mujoco.control.step_plan import SingleStep  # noqa: E402
from wbl_mujoco.control.trial import PREFIX, Push, Trial, stand_plan  # noqa: E402
from wbl_mujoco.robot.model import TRACK_CAMERA  # noqa: E402

PUSHES = [
    Push(1.0, 0.1, (150.0, 0.0, 0.0)),
    Push(3.0, 0.1, (-150.0, 0.0, 0.0)),
    Push(5.0, 0.1, (0.0, 150.0, 0.0)),
    Push(7.0, 0.1, (0.0, -150.0, 0.0)),
]


def add_arrow(scene: mujoco.MjvScene, start: np.ndarray, force: np.ndarray) -> None:
    """Append a red arrow from ``start`` along ``force`` (1 m per 300 N) to the scene."""
    if scene.ngeom >= scene.maxgeom or not np.any(force):
        return
    geom = scene.geoms[scene.ngeom]
    mujoco.mjv_initGeom(geom, mujoco.mjtGeom.mjGEOM_ARROW, np.zeros(3), np.zeros(3),
                        np.zeros(9), np.array([1.0, 0.1, 0.1, 1.0], dtype=np.float32))
    tail = start - force / 300.0
    mujoco.mjv_connector(geom, mujoco.mjtGeom.mjGEOM_ARROW, 0.02, tail, start)
    scene.ngeom += 1


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, default=Path("control.mp4"))
    parser.add_argument("--scene", choices=("push", "step"), default="push")
    parser.add_argument("--camera", choices=("oblique", "track"), default="oblique",
                        help="oblique: free camera 3.2 m away following the "
                        "pelvis; track: the model's side-view tracking camera")
    parser.add_argument("--azimuth", type=float, default=None,
                        help="[deg] of the oblique camera (default 120 push, 60 step)")
    parser.add_argument("--fps", type=int, default=30)
    parser.add_argument("--width", type=int, default=640)
    parser.add_argument("--height", type=int, default=480)
    parser.add_argument("--stills", type=Path, default=None, help="folder for PNG stills")
    parser.add_argument("--still-every", type=float, default=1.0, help="[s] between stills")
    args = parser.parse_args()

    trial = Trial()
    model, data = trial.model, trial.data
    if args.scene == "push":
        plan, pushes, duration = stand_plan, PUSHES, 9.0
    else:
        kin = trial.controller.kin
        feet = np.array([kin.frame_pose(c.frame).translation
                         for c in trial.controller.foot_contacts])
        plan, pushes, duration = SingleStep(feet), [], 5.0
    renderer = mujoco.Renderer(model, args.height, args.width)
    if args.camera == "track":
        camera: str | mujoco.MjvCamera = PREFIX + TRACK_CAMERA
    else:
        camera = mujoco.MjvCamera()
        camera.type = mujoco.mjtCamera.mjCAMERA_FREE
        azimuth = args.azimuth if args.azimuth is not None else (120.0 if args.scene == "push"
                                                                  else 60.0)
        camera.azimuth, camera.elevation, camera.distance = azimuth, -12.0, 3.2
    root = trial.controller.index.root_body
    frame_every = max(1, int(round(1.0 / (args.fps * model.opt.timestep))))
    still_every = int(round(args.still_every / model.opt.timestep))
    if args.stills is not None:
        args.stills.mkdir(parents=True, exist_ok=True)
    writer = imageio.get_writer(str(args.out), fps=args.fps, codec="libx264", quality=8,
                                macro_block_size=8)
    tick = [0]

    def on_tick(t: float, info: ControlInfo) -> None:
        k = tick[0]
        tick[0] += 1
        if k % frame_every and (args.stills is None or k % still_every):
            return
        if isinstance(camera, mujoco.MjvCamera):
            camera.lookat[:] = data.xpos[root] - np.array([0.0, 0.0, 0.1])
        renderer.update_scene(data, camera=camera)
        renderer.scene.flags[mujoco.mjtRndFlag.mjRND_SHADOW] = 0  # shadow acne on the big plane
        add_arrow(renderer.scene, data.xipos[root].copy(), data.xfrc_applied[root, 0:3].copy())
        pixels = renderer.render()
        if k % frame_every == 0:
            writer.append_data(pixels)
        if args.stills is not None and k % still_every == 0:
            imageio.imwrite(str(args.stills / f"t{t:05.2f}.png"), pixels)

    result = trial.run(duration, plan, pushes, on_tick)
    writer.close()
    renderer.close()
    print(f"wrote {args.out} ({duration:g} s, {args.fps} fps): {result.summary()}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
