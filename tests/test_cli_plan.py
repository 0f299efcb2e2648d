"""``wbl plan``: the walks between swings planned, their figures written and their steps
printed with global step indices (no physics)."""

from __future__ import annotations

import re
from pathlib import Path

import imageio.v3 as iio

from wbl_mujoco.cli import main
from wbl_mujoco.cli.plan import SWING_NOTE
from wbl_mujoco.phase_space import KeyframeGrid, commands_from_steps
from wbl_mujoco.phase_space.walks import plan_walks
from wbl_mujoco.spec.vocabulary import Mode
from wbl_mujoco.world.parse import load_scenario
from wbl_mujoco.world.steps import intended_steps

SCENARIOS = Path(__file__).resolve().parents[1] / "scenarios"
ROW = re.compile(r"^\s*(\d+) (\w+)\s+(\w+)\s+(\w+)\s+(PIPM|MMCM|SLM|PM)\s+(.*)$")


def _rows(text: str) -> list[tuple[int, str, str]]:
    """(k, p, rest of the line) of every step line printed."""
    return [(int(m[1]), m[5], m[6]) for m in map(ROW.match, text.splitlines()) if m]


def _png_ok(path: Path) -> None:
    img = iio.imread(path)
    assert img.ndim == 3 and img.shape[0] > 400 and img.shape[1] > 600
    assert img[..., :3].std() > 5.0  # something is drawn


def test_one_walk_writes_the_two_figures_and_one_table(tmp_path, capsys) -> None:
    out = tmp_path / "o"
    assert main(["plan", str(SCENARIOS / "flat_walk.toml"), "--out", str(out)]) == 0
    text = capsys.readouterr().out
    assert sorted(p.name for p in out.iterdir()) == ["contact_schedule.png",
                                                      "phase_portrait.png"]
    for p in out.iterdir():
        _png_ok(p)
    rows = _rows(text)
    assert [k for k, _, _ in rows] == list(range(7))
    assert all(p == "PIPM" and rest.endswith("True") for _, p, rest in rows)
    assert text.count(" k  e   q") == 1 and "walk 0" not in text


def test_a_cracked_scenario_writes_one_figure_pair_per_walk_with_global_steps(
        tmp_path, capsys) -> None:
    path = SCENARIOS / "stair_crack.toml"
    grid = KeyframeGrid(3)
    sc = load_scenario(path)
    cmds = commands_from_steps(intended_steps(sc, grid))
    walks = plan_walks(cmds, sc.treads, grid)
    k_pm = [c.k for c in cmds if c.p is Mode.PM]
    assert len(walks) == 2 and len(k_pm) == 1 and k_pm[0] > 0

    out = tmp_path / "o"
    assert main(["plan", str(path), "--out", str(out)]) == 0
    text = capsys.readouterr().out
    names = sorted(p.name for p in out.iterdir())
    assert names == ["contact_schedule_0.png", "contact_schedule_1.png",
                     "phase_portrait_0.png", "phase_portrait_1.png"]
    for p in out.iterdir():
        _png_ok(p)
    rows = _rows(text)
    # every step once, in order, with its global index: the walks' steps and the swing
    assert [k for k, _, _ in rows] == list(range(len(cmds)))
    assert [p for _, p, _ in rows] == [str(c.p) for c in cmds]
    for k, p, rest in rows:
        if k in k_pm:
            assert p == "PM" and rest == SWING_NOTE
        else:
            assert rest.endswith("True"), (k, rest)  # inside its keyframe cell
    # the walk after the swing: its first step is global k_pm + 1, printed with its own
    # plan's times (the walk starts at rest at t = 0)
    span1, plan1 = walks[1]
    assert span1.k0 == k_pm[0] + 1
    first = next(rest for k, _, rest in rows if k == span1.k0)
    assert first.split()[:2] == ["0.000", f"{plan1.steps[0].t_end:.3f}"]
    assert f"walk 1: steps {span1.k0}..{span1.k1 - 1}" in text
