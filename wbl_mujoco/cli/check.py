"""``wbl check FILE...``: validate scenario files.

Prints one line per file: ``FILE: ok: N treads, K steps (events)`` on stdout, or for an invalid
file its :class:`~wbl_mujoco.exceptions.ScenarioError` line (file, tread or field, clause) on
stderr. Every file is checked; the exit code is 0 when all are valid, else 2.
"""

from __future__ import annotations

import argparse
import sys
from collections import Counter

from wbl_mujoco.cli.args import levels


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("files", nargs="+", metavar="FILE", help="scenario TOML files")
    parser.add_argument("--levels", type=levels, default=3,
                        help="keyframe levels per axis N (default 3, the paper's)")


def run(args: argparse.Namespace) -> int:
    from wbl_mujoco.exceptions import ScenarioError
    from wbl_mujoco.phase_space.keyframes import KeyframeGrid
    from wbl_mujoco.world.parse import load_scenario
    from wbl_mujoco.world.steps import intended_steps

    grid = KeyframeGrid(args.levels)
    failed = 0
    for path in args.files:
        try:
            scenario = load_scenario(path, levels=args.levels)
        except ScenarioError as exc:
            print(f"wbl check: error: {exc}", file=sys.stderr)
            failed += 1
            continue
        steps = intended_steps(scenario, grid)
        counts = Counter(s.e.value for s in steps)
        events = ", ".join(f"{e} {counts[e]}" for e in ("mu", "md", "hu", "hd", "sc", "ha")
                           if counts[e])
        print(f"{path}: ok: {len(scenario.treads)} treads, {len(steps)} steps ({events})")
    return 2 if failed else 0
