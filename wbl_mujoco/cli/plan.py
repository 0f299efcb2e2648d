"""``wbl plan FILE --out DIR``: plan a scenario's phase-space references without physics.

Writes DIR/phase_portrait.png (sagittal phase portraits per mode and of the whole plan, the
paper's Fig. 6) and DIR/contact_schedule.png, and prints one line per step.
"""

from __future__ import annotations

import argparse

from wbl_mujoco.cli.args import levels


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("file", help="scenario TOML file")
    parser.add_argument("--out", required=True, help="folder for the PNG figures")
    parser.add_argument("--levels", type=levels, default=3, help="keyframe levels N (default 3)")
    parser.add_argument("--com-height", type=float, default=None,
                        help="nominal CoM height above the stance foot [m] (default 0.88)")


def run(args: argparse.Namespace) -> int:
    from pathlib import Path

    from wbl_mujoco.exceptions import OutputError
    from wbl_mujoco.phase_space.commands import commands_from_steps
    from wbl_mujoco.phase_space.figures import plot_contact_schedule, plot_phase_portraits
    from wbl_mujoco.phase_space.keyframes import KeyframeGrid
    from wbl_mujoco.phase_space.params import PlannerParams
    from wbl_mujoco.phase_space.planner import plan_steps
    from wbl_mujoco.world.parse import load_scenario
    from wbl_mujoco.world.steps import intended_steps

    grid = KeyframeGrid(args.levels)
    scenario = load_scenario(args.file, levels=args.levels)
    commands = commands_from_steps(intended_steps(scenario, grid))
    params = PlannerParams() if args.com_height is None else PlannerParams(
        com_height=args.com_height)
    plan = plan_steps(commands, scenario.treads, grid, params)
    out = Path(args.out)
    try:
        out.mkdir(parents=True, exist_ok=True)
        plot_phase_portraits(plan, out / "phase_portrait.png", scenario.name)
        plot_contact_schedule(plan, out / "contact_schedule.png", scenario.name)
    except OSError as exc:
        raise OutputError(f"{out}: cannot write the figures: {exc.strerror or exc}") from None
    print(f"{scenario.name}: {len(plan.steps)} steps, {plan.t_end:.2f} s")
    print(" k  e   q      s      p     t_start  t_end  apex[m/s] length[m]  in T^-1(q)")
    for st in plan.steps:
        c = st.command
        ok = grid.cell(c.q).contains(st.apex_velocity, st.step_length)
        print(f"{c.k:2d} {c.e!s:3} {c.q!s:6} {c.s!s:6} {c.p!s:5} {st.t_start:7.3f} "
              f"{st.t_end:6.3f} {st.apex_velocity:9.3f} {st.step_length:9.3f}  {ok}")
    print(f"wrote {out / 'phase_portrait.png'} and {out / 'contact_schedule.png'}")
    return 0
