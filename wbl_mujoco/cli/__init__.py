"""The ``wbl`` command line: ``wbl synth | check | render | plan | run | bench | plot``.

Each subcommand lives in its own module ``wbl_mujoco.cli.<name>`` exposing
``add_arguments(parser)`` and ``run(args) -> int``. Errors derived from
:class:`~wbl_mujoco.exceptions.WblError` are printed on one line to stderr with exit code 2;
any other exception is a bug and keeps its traceback.
"""

from __future__ import annotations

import argparse
import importlib
import importlib.util
import sys
from collections.abc import Sequence

from wbl_mujoco.exceptions import WblError

# (subcommand, one-line help). Modules are imported only when their command runs, so that
# `wbl synth` does not pay for importing MuJoCo and Pinocchio.
COMMANDS: tuple[tuple[str, str], ...] = (
    ("synth", "synthesize the WBL planner (GR(1) game) into an automaton"),
    ("check", "validate scenario files"),
    ("render", "render a scenario's world to a PNG"),
    ("plan", "plan a scenario's phase-space references without physics and plot them"),
    ("run", "run a scenario in closed loop in MuJoCo"),
    ("bench", "run a suite of scenarios in parallel and compare with baselines"),
    ("plot", "draw the paper's Figs. 6 and 7 from an MCAP log"),
)


def _available() -> list[tuple[str, str]]:
    found = []
    for name, help_ in COMMANDS:
        if importlib.util.find_spec(f"wbl_mujoco.cli.{name}") is not None:
            found.append((name, help_))
    return found


class _Parser(argparse.ArgumentParser):
    def error(self, message: str) -> None:  # one line and exit 2, argparse's convention
        self.exit(2, f"{self.prog}: error: {message}\n")


def build_parser() -> argparse.ArgumentParser:
    parser = _Parser(prog="wbl", description=__doc__.splitlines()[0])
    sub = parser.add_subparsers(dest="command", required=True, parser_class=_Parser)
    for name, help_ in _available():
        module = importlib.import_module(f"wbl_mujoco.cli.{name}")
        p = sub.add_parser(name, help=help_, description=help_)
        module.add_arguments(p)
        p.set_defaults(_module=module)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        return int(args._module.run(args))
    except WblError as exc:
        print(f"wbl {args.command}: error: {exc}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print(f"wbl {args.command}: interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":
    sys.exit(main())
