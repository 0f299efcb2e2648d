"""Render a scenario walked by the scenario driver (MuJoCo physics at 1 kHz) to an MP4.

The scenario's intended steps (``commands_from_steps``) are planned and walked closed loop by
:class:`wbl_mujoco.control.driver.ScenarioDriver`; a tracking camera follows the pelvis and the
caption shows time, step k, (e, q, s, p) and the latest monitor violation. ``--stills DIR``
also writes a PNG at each given time. Prints the drive's summary at the end.

Usage: MUJOCO_GL=egl .venv/bin/python scripts/render_walk.py flat_walk --out walk.mp4
       [--stills DIR --still-times 1.0 2.0 ...] [--azimuth 120] [--duration S]
"""

from __future__ import annotations

import os

os.environ.setdefault("MUJOCO_GL", "egl")

import argparse  # noqa: E402
from pathlib import Path  # noqa: E402

import imageio.v2 as imageio  # noqa: E402
import mujoco  # noqa: E402

from wbl_mujoco.control.driver import ScenarioDriver  # noqa: E402
from wbl_mujoco.phase_space import KeyframeGrid, commands_from_steps  # noqa: E402
from wbl_mujoco.record.video import VideoRecorder, tracking_camera  # noqa: E402
from wbl_mujoco.world.parse import load_scenario  # noqa: E402
from wbl_mujoco.world.scene import build_scene  # noqa: E402
from wbl_mujoco.world.steps import intended_steps  # noqa: E402

SCENARIOS = Path(__file__).resolve().parent.parent / "scenarios"


def scenario_path(name: str) -> Path:
    path = Path(name)
    return path if path.suffix == ".toml" else SCENARIOS / f"{name}.toml"


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("scenario", help="scenario name (scenarios/NAME.toml) or a .toml path")
    parser.add_argument("--out", type=Path, required=True)
    parser.add_argument("--azimuth", type=float, default=120.0, help="camera azimuth [deg]")
    parser.add_argument("--distance", type=float, default=3.4, help="camera distance [m]")
    parser.add_argument("--fps", type=int, default=30)
    parser.add_argument("--width", type=int, default=640)
    parser.add_argument("--height", type=int, default=360)
    parser.add_argument("--duration", type=float, default=None, help="simulated seconds")
    parser.add_argument("--stills", type=Path, default=None, help="folder for PNG stills")
    parser.add_argument("--still-times", type=float, nargs="*", default=[],
                        help="simulation times [s] of the stills")
    args = parser.parse_args()

    grid = KeyframeGrid(3)
    scenario = load_scenario(scenario_path(args.scenario))
    commands = commands_from_steps(intended_steps(scenario, grid))
    scene = build_scene(scenario)
    driver = ScenarioDriver(scene, commands, grid)
    model = scene.model
    pelvis = driver.controller.index.root_body
    camera = tracking_camera(pelvis, distance=args.distance, azimuth=args.azimuth)
    if args.stills is not None:
        args.stills.mkdir(parents=True, exist_ok=True)
    stills = sorted(args.still_times)
    still_renderer = (mujoco.Renderer(model, height=args.height, width=args.width)
                      if stills else None)
    plan = driver.plan

    with VideoRecorder(args.out, model, camera, fps=args.fps, width=args.width,
                       height=args.height) as video:

        def on_tick(data: mujoco.MjData, tau: float) -> None:
            t = float(data.time)
            if video.due(t):
                ref = plan.sample(tau)
                k = ref.k
                if k < len(commands):
                    c = commands[k]
                    what = f"k={k} e={c.e.value} q={c.q.name} s={c.s.value} p={c.p.value}"
                else:
                    what = "final stop"
                video.capture(data, f"{scenario.name}  t={t:5.2f}s  {what}")
            while stills and t + 1e-9 >= stills[0] and still_renderer is not None:
                still_renderer.update_scene(data, camera=camera)
                name = args.stills / f"{scenario.name}_{stills.pop(0):05.2f}s.png"
                imageio.imwrite(name, still_renderer.render())

        result = driver.run(duration=args.duration, stop_on_fall=False, on_tick=on_tick)
    print(result.summary())
    print(f"wrote {args.out} ({video.frames} frames)")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
