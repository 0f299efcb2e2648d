"""Render the closed-loop PM swing over the stair_crack gap (issue #5) to an MP4.

The robot stands on the tread before the gap, reaches the ceiling handle with its right hand,
the grasp closes within 3 cm (a ``connect`` equality), the feet leave the tread and the body
swings across on the arm's torques, the feet land on the far tread, the hand lets go and the
robot stands (:class:`wbl_mujoco.control.grasp.HandleSwing`). ``--no-grasp`` renders the
control experiment (the grasp never closes). Offscreen rendering (MUJOCO_GL=egl by default)
through :class:`wbl_mujoco.record.video.VideoRecorder` and its tracking camera; ``--stills DIR``
also writes PNGs at ``--still-times``.

Usage: MUJOCO_GL=egl .venv/bin/python scripts/render_grasp.py --out grasp.mp4 [--stills DIR]
"""

from __future__ import annotations

import os

os.environ.setdefault("MUJOCO_GL", "egl")

import argparse  # noqa: E402
from pathlib import Path  # noqa: E402

import mujoco  # noqa: E402
from PIL import Image  # noqa: E402

from wbl_mujoco.control.handle_swing import HandleSwing  # noqa: E402
from wbl_mujoco.record.video import VideoRecorder, tracking_camera  # noqa: E402
from wbl_mujoco.world.parse import load_scenario  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, default=Path("grasp.mp4"))
    parser.add_argument("--scenario", type=Path, default=ROOT / "scenarios" / "stair_crack.toml")
    parser.add_argument("--duration", type=float, default=4.0, help="[s] simulated")
    parser.add_argument("--no-grasp", action="store_true", help="the grasp never closes")
    parser.add_argument("--azimuth", type=float, default=90.0,
                        help="[deg] tracking camera (90: from the -y side, the open one)")
    parser.add_argument("--distance", type=float, default=3.4)
    parser.add_argument("--fps", type=int, default=30)
    parser.add_argument("--width", type=int, default=960)
    parser.add_argument("--height", type=int, default=540)
    parser.add_argument("--stills", type=Path, default=None, help="folder for PNG stills")
    parser.add_argument("--still-times", type=str, default="0.3,0.6,1.0,1.35,1.8,2.3,3.5",
                        help="[s] comma-separated instants of the stills")
    args = parser.parse_args()

    swing = HandleSwing(load_scenario(args.scenario))
    camera = tracking_camera(swing.index.root_body, args.distance, args.azimuth, -8.0)
    stills = sorted(float(x) for x in args.still_times.split(",")) if args.stills else []
    with VideoRecorder(args.out, swing.model, camera, args.fps, args.width,
                       args.height) as video:  # it sizes the model's offscreen buffer
        still_renderer = None
        if args.stills is not None:
            args.stills.mkdir(parents=True, exist_ok=True)
            still_renderer = mujoco.Renderer(swing.model, args.height, args.width)

        def on_tick(t: float, data: mujoco.MjData, phase: str) -> None:
            if video.due(t):
                video.capture(data, f"t = {t:5.2f} s   phase: {phase}")
            while stills and t + 1e-9 >= stills[0] and still_renderer is not None:
                still_renderer.update_scene(data, camera=camera)
                Image.fromarray(still_renderer.render()).save(
                    args.stills / f"t{stills.pop(0):05.2f}_{phase}.png")

        result = swing.run(args.duration, grasp_enabled=not args.no_grasp,
                           stop_on_fall=False, on_tick=on_tick)
    if still_renderer is not None:
        still_renderer.close()
    print(f"wrote {args.out} ({result.sim_s:.2f} s, {args.fps} fps): {result.summary()}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
