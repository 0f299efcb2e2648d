"""``wbl plan FILE --out DIR``: plan a scenario's phase-space references without physics.

The scenario's steps are planned as the walks between its swings
(:func:`~wbl_mujoco.phase_space.walks.plan_walks`); a swing (PM) is run by its mode controller
in the closed loop and is not planned here. With one walk this writes DIR/phase_portrait.png
(sagittal phase portraits per mode and of the whole plan, the paper's Fig. 6) and
DIR/contact_schedule.png; with several, DIR/phase_portrait_<i>.png and
DIR/contact_schedule_<i>.png for walk i = 0, 1, ... It prints one line per step with its global
index k (times are the walk's own plan time) and one line per swing between two walks.
"""

from __future__ import annotations

import argparse

from wbl_mujoco.cli.args import levels

SWING_NOTE = "swing on the handle (run by the PM mode controller, not planned here)"


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("file", help="scenario TOML file")
    parser.add_argument("--out", required=True, help="folder for the PNG figures")
    parser.add_argument("--levels", type=levels, default=3, help="keyframe levels N (default 3)")
    parser.add_argument("--com-height", type=float, default=None,
                        help="nominal CoM height above the stance foot [m] (default 0.88)")


def figure_names(n_walks: int, i: int) -> tuple[str, str]:
    """(phase portrait, contact schedule) file names of walk i of ``n_walks``."""
    if n_walks == 1:
        return "phase_portrait.png", "contact_schedule.png"
    return f"phase_portrait_{i}.png", f"contact_schedule_{i}.png"


def run(args: argparse.Namespace) -> int:
    from pathlib import Path

    from wbl_mujoco.exceptions import OutputError
    from wbl_mujoco.phase_space.commands import commands_from_steps
    from wbl_mujoco.phase_space.figures import plot_contact_schedule, plot_phase_portraits
    from wbl_mujoco.phase_space.keyframes import KeyframeGrid
    from wbl_mujoco.phase_space.params import PlannerParams
    from wbl_mujoco.phase_space.walks import plan_walks
    from wbl_mujoco.world.parse import load_scenario
    from wbl_mujoco.world.steps import intended_steps

    grid = KeyframeGrid(args.levels)
    scenario = load_scenario(args.file, levels=args.levels)
    commands = commands_from_steps(intended_steps(scenario, grid))
    params = PlannerParams() if args.com_height is None else PlannerParams(
        com_height=args.com_height)
    walks = plan_walks(commands, scenario.treads, grid, params)  # all planned before writing
    out = Path(args.out)
    written: list[Path] = []
    try:
        out.mkdir(parents=True, exist_ok=True)
        for i, (_, plan) in enumerate(walks):
            title = scenario.name if len(walks) == 1 else f"{scenario.name}, walk {i}"
            portrait, schedule = (out / n for n in figure_names(len(walks), i))
            plot_phase_portraits(plan, portrait, title)
            plot_contact_schedule(plan, schedule, title)
            written += [portrait, schedule]
    except OSError as exc:
        raise OutputError(f"{out}: cannot write the figures: {exc.strerror or exc}") from None
    if len(walks) == 1:
        print(f"{scenario.name}: {len(walks[0][1].steps)} steps, {walks[0][1].t_end:.2f} s")
    else:
        swings = sum(span.swing_after for span, _ in walks)
        print(f"{scenario.name}: {len(commands)} steps in {len(walks)} walks and {swings} "
              f"swing(s), {sum(plan.t_end for _, plan in walks):.2f} s of walks")
    for i, (span, plan) in enumerate(walks):
        if len(walks) > 1:
            print(f"walk {i}: steps {span.k0}..{span.k1 - 1}, {plan.t_end:.2f} s")
        print(" k  e   q      s      p     t_start  t_end  apex[m/s] length[m]  in T^-1(q)")
        for st in plan.steps:
            c = st.command
            ok = grid.cell(c.q).contains(st.apex_velocity, st.step_length)
            print(f"{span.k0 + c.k:2d} {c.e!s:3} {c.q!s:6} {c.s!s:6} {c.p!s:5} "
                  f"{st.t_start:7.3f} {st.t_end:6.3f} {st.apex_velocity:9.3f} "
                  f"{st.step_length:9.3f}  {ok}")
        if span.swing_after:
            c = commands[span.k1]
            print(f"{c.k:2d} {c.e!s:3} {c.q!s:6} {c.s!s:6} {c.p!s:5} {SWING_NOTE}")
    print(f"wrote {written[0]} and {written[1]}" if len(written) == 2
          else "wrote " + ", ".join(str(p) for p in written))
    return 0
