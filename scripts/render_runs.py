"""Render every closed-loop run of the test suite to MP4s in one folder, for a person to watch.

- the stand + 150 N pushes and the single step (``scripts/render_control.py``);
- the scripted handle swing over ``stair_crack`` and its no-grasp control
  (``scripts/render_grasp.py``);
- each scenario run in closed loop by ``wbl run --video`` (the automaton deciding; the CI
  gate files in ``tests/gate`` and the shipped scenarios), and the open-loop baseline on
  ``stair_crack``.

Each entry is its own process (a crash or a fall in one does not stop the others); prints one
line per video with the run's exit status.

Usage: MUJOCO_GL=egl .venv/bin/python scripts/render_runs.py --out runs/videos [--only NAME...]
"""

from __future__ import annotations

import argparse
import os
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
PY = sys.executable
WBL = [PY, "-m", "wbl_mujoco"]


def entries(out: Path) -> dict[str, list[str]]:
    e = {
        "stand_push": [PY, str(ROOT / "scripts/render_control.py"), "--out",
                       str(out / "stand_push.mp4")],
        "single_step": [PY, str(ROOT / "scripts/render_control.py"), "--scene", "step",
                        "--out", str(out / "single_step.mp4")],
        "swing": [PY, str(ROOT / "scripts/render_grasp.py"), "--out", str(out / "swing.mp4")],
        "swing_no_grasp": [PY, str(ROOT / "scripts/render_grasp.py"), "--no-grasp", "--out",
                           str(out / "swing_no_grasp.mp4")],
        "open_loop_stair_crack": [*WBL, "run", str(ROOT / "scenarios/stair_crack.toml"),
                                  "--planner", "open-loop", "--quiet", "--video",
                                  str(out / "open_loop_stair_crack.mp4")],
    }
    files = sorted((ROOT / "tests/gate").glob("*.toml")) + [
        ROOT / "scenarios" / f"{n}.toml" for n in
        ("flat_walk", "stairs_moderate", "stairs_huge", "stair_crack", "human_appears",
         "paper_fig6")]
    for f in files:
        name = f"run_{f.stem}"
        e[name] = [*WBL, "run", str(f), "--quiet", "--video", str(out / f"{name}.mp4")]
    return e


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", type=Path, default=ROOT / "runs" / "videos")
    ap.add_argument("--only", nargs="*", default=None, help="names to render (default all)")
    args = ap.parse_args()
    args.out.mkdir(parents=True, exist_ok=True)
    env = dict(os.environ, MUJOCO_GL=os.environ.get("MUJOCO_GL", "egl"))
    todo = entries(args.out)
    unknown = set(args.only or ()) - set(todo)
    if unknown:
        sys.exit(f"render_runs: unknown names {sorted(unknown)}; known: {sorted(todo)}")
    for name, cmd in todo.items():
        if args.only and name not in args.only:
            continue
        proc = subprocess.run(cmd, env=env, capture_output=True, text=True, cwd=ROOT)
        last = (proc.stdout.strip().splitlines() or [""])[-1]
        print(f"{name:<28} exit {proc.returncode}  {last[:110]}", flush=True)


if __name__ == "__main__":
    main()
