"""Tile frames of a run's MP4 at given simulation times into one PNG (README stills).

The video of ``wbl run --video`` is 30 fps from t = 0, so the frame of time t is round(30 t).
Each tile gets its time in the corner; the captions burned into the video stay readable.

Usage: .venv/bin/python scripts/video_stills.py runs/crack.mp4 --times 4 5.5 6.2 6.6 7 9 \
           --out docs/crack_stills.png [--cols 3] [--scale 0.5]
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import imageio.v2 as imageio
from PIL import Image, ImageDraw

FPS = 30.0  # the VideoRecorder's frame rate


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("video", type=Path)
    ap.add_argument("--times", type=float, nargs="+", required=True, help="[s] simulated")
    ap.add_argument("--out", type=Path, required=True)
    ap.add_argument("--cols", type=int, default=3)
    ap.add_argument("--scale", type=float, default=0.5)
    args = ap.parse_args()
    wanted = {round(FPS * t): t for t in args.times}
    frames: dict[int, Image.Image] = {}
    with imageio.get_reader(args.video) as reader:
        for i, frame in enumerate(reader):
            if i in wanted:
                frames[i] = Image.fromarray(frame)
            if len(frames) == len(wanted):
                break
    missing = sorted(t for i, t in wanted.items() if i not in frames)
    if missing:
        print(f"{args.video}: no frame at t = {missing} s (the video is shorter)",
              file=sys.stderr)
        return 2
    tiles = []
    for i in sorted(frames):
        im = frames[i]
        im = im.resize((int(im.width * args.scale), int(im.height * args.scale)))
        ImageDraw.Draw(im).text((8, 6), f"t = {wanted[i]:.1f} s", fill=(0, 0, 0))
        tiles.append(im)
    w, h = tiles[0].size
    rows = -(-len(tiles) // args.cols)
    sheet = Image.new("RGB", (args.cols * w, rows * h), "white")
    for n, im in enumerate(tiles):
        sheet.paste(im, ((n % args.cols) * w, (n // args.cols) * h))
    args.out.parent.mkdir(parents=True, exist_ok=True)
    sheet.save(args.out)
    print(f"wrote {args.out} ({len(tiles)} stills)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
