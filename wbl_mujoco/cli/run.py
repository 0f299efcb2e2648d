"""``wbl run [FILE]``: one scenario in closed loop in MuJoCo (default scenarios/paper_fig6.toml).

The synthesized automaton (made at start, from ``--spec`` or loaded from ``--automaton``)
decides every step; the executive senses, the planner and the whole-body controller move the
robot; the monitors judge. Prints the per-step table (k, e, q, s, p, measured apex velocity and
step length, verdict) and a summary. Exit 0: every monitor holds and the goal is reached;
1: a monitor failed (named with its step and time); 2: invalid input (one line, no output
files written).
"""

from __future__ import annotations

import argparse
import json
import os
import sys
from pathlib import Path

from wbl_mujoco.cli.args import levels

DEFAULT_SCENARIO = Path(__file__).resolve().parents[2] / "scenarios" / "paper_fig6.toml"


def add_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("file", nargs="?", type=Path, default=None, metavar="FILE",
                   help=f"scenario TOML (default {DEFAULT_SCENARIO.name})")
    p.add_argument("--video", type=Path, default=None, help="write an H.264 MP4 of the run")
    p.add_argument("--mcap", type=Path, default=None, help="write an MCAP log of the run")
    p.add_argument("--json", type=Path, default=None, help="write the run report as JSON")
    p.add_argument("--seed", type=int, default=None,
                   help="replace the scenario's seed (draws a [random] file's sequence)")
    p.add_argument("--planner", choices=("automaton", "greedy", "open-loop"),
                   default="automaton", help="who decides the steps (default the automaton)")
    p.add_argument("--spec", type=Path, default=None,
                   help="synthesize the planner from this gr1c .spc file (default: WBL spec)")
    p.add_argument("--automaton", type=Path, default=None,
                   help="load the automaton from a `wbl synth` automaton.json")
    p.add_argument("--levels", type=levels, default=3, help="keyframe levels N (default 3)")
    p.add_argument("--quiet", action="store_true", help="print only the verdict line")


def _check_output(path: Path | None, what: str) -> None:
    from wbl_mujoco.exceptions import OutputError

    if path is None:
        return
    if path.is_dir():
        raise OutputError(f"{what} {path}: is a folder")
    if not path.parent.is_dir():
        raise OutputError(f"{what} {path}: folder {path.parent} does not exist")
    if not os.access(path.parent, os.W_OK):
        raise OutputError(f"{what} {path}: folder {path.parent} is not writable")


def _progress(t: float, t_end: float, k: int, n: int) -> None:
    width = 30
    frac = min(t / t_end, 1.0) if t_end > 0 else 1.0
    bar = "#" * int(frac * width)
    print(f"\r  [{bar:<{width}}] t {t:6.2f}/{t_end:.2f} s  step {min(k, n)}/{n}", end="",
          file=sys.stderr, flush=True)


def run(args: argparse.Namespace) -> int:
    if args.video is not None:  # MuJoCo picks its GL backend when first imported
        os.environ.setdefault("MUJOCO_GL", "egl")
        os.environ.setdefault("PYOPENGL_PLATFORM", os.environ["MUJOCO_GL"])
    from wbl_mujoco.exceptions import SpecError
    from wbl_mujoco.phase_space import KeyframeGrid
    from wbl_mujoco.record.atomic import write_text_atomic
    from wbl_mujoco.run.closed_loop import make_strategy, run_scenario
    from wbl_mujoco.spec.gr1c import read_gr1c
    from wbl_mujoco.spec.wbl import wbl_spec
    from wbl_mujoco.synth.automaton import Automaton
    from wbl_mujoco.world.parse import load_scenario

    path = args.file if args.file is not None else DEFAULT_SCENARIO
    for out, what in ((args.video, "--video"), (args.mcap, "--mcap"), (args.json, "--json")):
        _check_output(out, what)
    scenario = load_scenario(path, levels=args.levels, seed=args.seed)
    spec = read_gr1c(args.spec) if args.spec is not None else wbl_spec(args.levels, "env")
    automaton = None
    if args.automaton is not None:
        try:
            data = json.loads(args.automaton.read_text(encoding="utf-8"))
        except FileNotFoundError:
            raise SpecError(f"{args.automaton}: no such file") from None
        except (OSError, UnicodeDecodeError, json.JSONDecodeError) as exc:
            raise SpecError(f"{args.automaton}: not a readable automaton JSON: {exc}") from None
        if not isinstance(data, dict):
            raise SpecError(f"{args.automaton}: not a wbl-automaton/1 file")
        automaton = Automaton.from_json(data, str(args.automaton))
    if args.planner == "automaton":
        # an unrealizable or unfit spec is invalid input: exit 2 before anything is written
        automaton = make_strategy(automaton, spec).automaton
    show = not args.quiet and sys.stderr.isatty()
    report = run_scenario(scenario, args.planner, spec=spec, automaton=automaton,
                          grid=KeyframeGrid(args.levels), video=args.video, mcap=args.mcap,
                          progress=_progress if show else None)
    if show:
        print(file=sys.stderr)
    if not args.quiet:
        print(report.table())
    print(report.summary() if not args.quiet else report.summary().splitlines()[0])
    if args.quiet and report.violations:
        print(f"first violation: {report.violations[0]}")
    if args.json is not None:
        write_text_atomic(args.json, json.dumps(report.to_json(), indent=1) + "\n")
    for out in (args.video, args.mcap, args.json):
        if out is not None and out.exists() and not args.quiet:
            print(f"wrote {out}")
    return report.exit_code
