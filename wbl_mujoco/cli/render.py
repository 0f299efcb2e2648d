"""``wbl render FILE --out scene.png``: offscreen picture of a scenario's world.

The robot stands at home on tread 0 and every human on its tread; the free camera frames the
stairs, the ceiling handles and the humans. MUJOCO_GL defaults to egl, falling back to osmesa.
"""

from __future__ import annotations

import argparse

from wbl_mujoco.cli.args import levels


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("file", metavar="FILE", help="scenario TOML file")
    parser.add_argument("--out", default="scene.png", help="PNG to write (default scene.png)")
    parser.add_argument("--width", type=int, default=1600, help="pixels (default 1600)")
    parser.add_argument("--height", type=int, default=900, help="pixels (default 900)")
    parser.add_argument("--levels", type=levels, default=3, help="keyframe levels N (default 3)")


def run(args: argparse.Namespace) -> int:
    from wbl_mujoco.exceptions import OutputError
    from wbl_mujoco.world.render import render_file

    if not (16 <= args.width <= 8192 and 16 <= args.height <= 8192):
        raise OutputError(f"--width/--height must be in 16..8192, got {args.width}x{args.height}")
    backend = render_file(args.file, args.out, args.width, args.height, args.levels)
    print(f"{args.out}: {args.width}x{args.height} ({backend})")
    return 0
