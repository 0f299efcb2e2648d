"""``wbl run`` and ``wbl bench``: bad input (one line, exit 2, no output files) and the CI gate
(short closed-loop runs through the command line, marker ``sim``).

The gate runs one short scenario per event kind with the synthesized automaton: flat, moderate
stairs (mu/md), a human stepping in (ha), a stair crack (sc). What the controller cannot do
yet is an xfail carrying the measured failure (not strict: an XPASS shows in the report).
"""

from __future__ import annotations

import json
import os
from pathlib import Path

import pytest

from wbl_mujoco.cli import main
from wbl_mujoco.record.mcap_log import read_log
from wbl_mujoco.spec.gr1c import write_gr1c
from wbl_mujoco.spec.wbl import wbl_spec

ROOT = Path(__file__).resolve().parent.parent
GATE = ROOT / "tests" / "gate"
SCENARIOS = ROOT / "scenarios"
BAD = ROOT / "tests" / "bad_scenarios"


def _outputs(tmp_path: Path) -> list[str]:
    return ["--mcap", str(tmp_path / "run.mcap"), "--video", str(tmp_path / "run.mp4"),
            "--json", str(tmp_path / "run.json")]


def _one_line_exit_2(argv: list[str], capsys, *needles: str) -> str:
    assert main(argv) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1, err
    for n in needles:
        assert n in err, err
    return err


def _no_files(tmp_path: Path) -> None:
    assert sorted(p.name for p in tmp_path.iterdir() if p.is_file()
                  and not p.name.endswith((".spc", ".json.in"))) == []


def test_missing_file(tmp_path, capsys) -> None:
    missing = tmp_path / "nope.toml"
    _one_line_exit_2(["run", str(missing), *_outputs(tmp_path)], capsys, "nope.toml",
                     "no such file")
    _no_files(tmp_path)


def test_malformed_toml(tmp_path, capsys) -> None:
    _one_line_exit_2(["run", str(BAD / "malformed.toml"), *_outputs(tmp_path)], capsys,
                     "malformed.toml", "toml")
    _no_files(tmp_path)


@pytest.mark.parametrize("name,clause", [("two_huge_in_a_row", "S0"),
                                         ("step_length_jump", "S5"),
                                         ("human_first_step", "env_init")])
def test_inadmissible_sequence(name, clause, tmp_path, capsys) -> None:
    _one_line_exit_2(["run", str(BAD / f"{name}.toml"), *_outputs(tmp_path)], capsys,
                     f"{name}.toml", clause)
    _no_files(tmp_path)


def test_unrealizable_spec(tmp_path, capsys) -> None:
    spc = tmp_path / "sys_keyframes.spc"  # the WBL spec with q owned by the system
    spc.write_text(write_gr1c(wbl_spec(3, "sys")))
    _one_line_exit_2(["run", str(GATE / "flat.toml"), "--spec", str(spc), *_outputs(tmp_path)],
                     capsys, "unrealizable")
    _no_files(tmp_path)


def test_spec_without_robot_variables(tmp_path, capsys) -> None:
    spc = tmp_path / "toy.spc"
    spc.write_text("ENV: x;\nSYS: y;\nENVINIT: x;\nSYSINIT: y;\n"
                   "SYSTRANS: [](y');\nENVGOAL: []<>x;\nSYSGOAL: []<>y;\n")
    _one_line_exit_2(["run", str(GATE / "flat.toml"), "--spec", str(spc)], capsys,
                     "needs the variables e, q, s, p")


def test_malformed_automaton(tmp_path, capsys) -> None:
    bad = tmp_path / "automaton.json"
    bad.write_text("{not json")
    _one_line_exit_2(["run", str(GATE / "flat.toml"), "--automaton", str(bad)], capsys,
                     "automaton.json")


def test_unwritable_mcap(tmp_path, capsys) -> None:
    target = tmp_path / "missing_folder" / "run.mcap"
    _one_line_exit_2(["run", str(GATE / "flat.toml"), "--mcap", str(target)], capsys,
                     "--mcap", "does not exist")
    assert not target.parent.exists()
    locked = tmp_path / "locked"
    locked.mkdir()
    locked.chmod(0o500)
    try:
        if os.access(locked, os.W_OK):  # root ignores the mode bits
            pytest.skip("running as root: folder permissions are not enforced")
        _one_line_exit_2(["run", str(GATE / "flat.toml"), "--mcap", str(locked / "r.mcap")],
                         capsys, "not writable")
        assert list(locked.iterdir()) == []
    finally:
        locked.chmod(0o700)


def test_bench_bad_planner(capsys) -> None:
    _one_line_exit_2(["bench", str(GATE / "flat.toml"), "--planners", "automaton,magic"],
                     capsys, "magic")


# -- the CI gate: closed-loop runs through the command line -------------------------------------

@pytest.mark.sim
def test_gate_flat_passes_and_logs(tmp_path, capsys) -> None:
    mcap = tmp_path / "flat.mcap"
    report = tmp_path / "flat.json"
    assert main(["run", str(GATE / "flat.toml"), "--quiet", "--mcap", str(mcap),
                 "--json", str(report)]) == 0, capsys.readouterr().out
    data = json.loads(report.read_text())
    assert data["passed"] and data["violations"] == [] and data["qp_failures"] == 0
    assert [s["e"] for s in data["steps"]] == ["mu"] * 4
    topics = {}
    for topic, _, msg in read_log(mcap):
        topics.setdefault(topic, []).append(msg)
    assert [m["k"] for m in topics["/automaton"]] == [0, 1, 2, 3]
    assert all(m["state"] >= 0 for m in topics["/automaton"])  # automaton states logged
    assert len(topics["/keyframe"]) == 4 and "/monitor" not in topics
    assert len(topics["/com"]) > 100 and len(topics["/tf"]) > 100
    out = tmp_path / "plots"
    assert main(["plot", str(mcap), "--out", str(out)]) == 0
    assert (out / "fig6_portrait.png").stat().st_size > 0
    assert (out / "fig7_timeline.png").stat().st_size > 0


@pytest.mark.sim
def test_open_loop_on_stair_crack_fails_in_relation_or_gap(tmp_path, capsys) -> None:
    report = tmp_path / "ol.json"
    code = main(["run", str(SCENARIOS / "stair_crack.toml"), "--planner", "open-loop",
                 "--quiet", "--json", str(report)])
    assert code == 1
    data = json.loads(report.read_text())
    named = {(v["monitor"], v["clause"]) for v in data["violations"]}
    assert ("relation", "sensing") in named or ("contact", "gap") in named, named
    # it walked the nominal sequence: a normal step where the automaton swings
    assert "sc" not in [s["e"] for s in data["steps"]]


@pytest.mark.sim
def test_bench_runs_baselines_in_parallel(tmp_path, capsys) -> None:
    out = tmp_path / "bench.json"
    code = main(["bench", str(GATE / "flat.toml"), "--planners", "automaton,open-loop",
                 "--workers", "2", "--out", str(out)])
    text = capsys.readouterr().out
    assert code == 0, text
    data = json.loads(out.read_text())
    assert data["totals"]["automaton"]["passed"] == 1
    assert {r["planner"] for r in data["runs"]} == {"automaton", "open-loop"}
    assert "automaton  1/1 passed" in text


@pytest.mark.sim
def test_gate_human_stop_and_relaunch(tmp_path) -> None:
    """The human is sensed while walking in; the automaton stops the robot on the tread before
    it (SLM), the stop holds until the sensor sees the tread clear, then the robot walks on."""
    report = tmp_path / "h.json"
    assert main(["run", str(GATE / "human_flat.toml"), "--quiet", "--json",
                 str(report)]) == 0
    data = json.loads(report.read_text())
    steps = [(s["e"], s["p"]) for s in data["steps"]]
    assert steps.count(("ha", "SLM")) == 1 and len(steps) == 6, steps
    assert data["violations"] == [] and data["qp_failures"] == 0


@pytest.mark.sim
def test_gate_crack_swing(tmp_path) -> None:
    """The crack is sensed walking in; the automaton answers a swing (sc -> ln_af, PM): the
    walk ends at the gap's edge, the hand grasps the handle, the robot hangs on it, lands on
    the far tread and walks on; the PM step's measured keyframe lies in T^-1(swing)."""
    report = tmp_path / "c.json"
    assert main(["run", str(SCENARIOS / "stair_crack.toml"), "--quiet", "--json",
                 str(report)]) == 0
    data = json.loads(report.read_text())
    swings = [s for s in data["steps"] if (s["e"], s["p"]) == ("sc", "PM")]
    assert len(swings) == 1 and swings[0]["verdict"] == "ok", swings
    assert data["violations"] == [] and data["qp_failures"] == 0


@pytest.mark.sim
def test_gate_huge_drop(tmp_path) -> None:
    """The huge drop is sensed; the automaton answers lh_af (MMCM): the fore hand braces on
    the upper tread's rail while the stance foot, its heel lifted at the dorsiflexion limit,
    lowers the CoM 0.15 m; the hand lets go, the foot lands on the lower tread, and the robot
    walks on to the end."""
    report = tmp_path / "d.json"
    assert main(["run", str(GATE / "huge_drop.toml"), "--quiet", "--json",
                 str(report)]) == 0
    data = json.loads(report.read_text())
    drops = [s for s in data["steps"] if (s["e"], s["s"], s["p"]) == ("hd", "lh_af", "MMCM")]
    assert len(drops) == 1 and drops[0]["verdict"] == "ok", drops
    assert data["violations"] == [] and data["qp_failures"] == 0


@pytest.mark.sim
def test_gate_long_drops(tmp_path) -> None:
    """paper_fig7's long steps down (0.7 m treads) at the fast keyframes with its huge drop
    (0.15 m, a 0.7 m step): the fore hand braced on the rail, and the steps after it (where the
    robot fell until session 15: the upper stance ankle at its limit,
    ``PlannerParams.drop_com_lift``)."""
    report = tmp_path / "l.json"
    assert main(["run", str(SCENARIOS / "long_drops.toml"), "--quiet", "--json",
                 str(report)]) == 0
    data = json.loads(report.read_text())
    assert [(s["e"], s["p"]) for s in data["steps"]].count(("hd", "MMCM")) == 1
    assert len(data["steps"]) == 7
    assert data["violations"] == [] and data["qp_failures"] == 0


@pytest.mark.sim
def test_gate_paper_fig6(tmp_path) -> None:
    """The main job's scenario (``make run``): every step of paper_fig6 in its keyframe cell
    with its contact set, both swings, the stop for the human, no fall, no QP failure."""
    report = tmp_path / "f6.json"
    assert main(["run", str(SCENARIOS / "paper_fig6.toml"), "--quiet", "--json",
                 str(report)]) == 0
    data = json.loads(report.read_text())
    assert data["passed"] and data["violations"] == [] and data["qp_failures"] == 0
    assert [s["p"] for s in data["steps"]].count("PM") == 2 and len(data["steps"]) == 18


@pytest.mark.sim
def test_gate_stairs(tmp_path) -> None:
    report = tmp_path / "s.json"
    assert main(["run", str(SCENARIOS / "stairs_moderate.toml"), "--quiet", "--json",
                 str(report)]) == 0
    data = json.loads(report.read_text())
    assert {s["e"] for s in data["steps"]} == {"mu", "md"} and data["qp_failures"] == 0


def test_bench_ray_without_ray_or_cluster_is_one_line(capsys) -> None:
    try:
        import ray  # noqa: F401
    except ImportError:
        needle = "`ray` extra"
    else:  # installed: nothing listens at this address
        needle = "cannot connect"
    _one_line_exit_2(["bench", str(GATE / "flat.toml"), "--planners", "automaton",
                      "--ray", "127.0.0.1:1"], capsys, needle)


def test_bench_totals_and_table() -> None:
    from wbl_mujoco.run.bench import format_table, totals

    rows = [
        {"label": "a", "planner": "automaton", "passed": True, "fell": False, "violations": [],
         "guarantee_violations": 0, "real_time_factor": 1.2, "error": None,
         "monitors_fired": []},
        {"label": "b", "planner": "automaton", "passed": False, "fell": True,
         "violations": [{}], "guarantee_violations": 0, "real_time_factor": 0.8,
         "error": None, "monitors_fired": ["fall"]},
        {"label": "b", "planner": "greedy", "passed": False, "fell": False,
         "violations": [{}, {}], "guarantee_violations": 2, "real_time_factor": None,
         "error": None, "monitors_fired": ["spec", "relation"]},
    ]
    t = totals(rows)
    assert t["automaton"]["runs"] == 2 and t["automaton"]["passed"] == 1
    assert t["automaton"]["success_rate"] == 0.5 and t["automaton"]["falls"] == 1
    assert t["greedy"]["guarantee_violations"] == 2 and t["greedy"]["median_rtf"] is None
    text = format_table(rows)
    assert "automaton  1/2 passed (50 %)" in text and "spec" in text


def test_a_broken_assumption_mid_run_is_reported_not_raised(tmp_path, monkeypatch) -> None:
    """A move no transition of the automaton answers (the driver's hook raises
    AssumptionViolated) ends the run with an assumption violation naming the clause, and the
    report and the MCAP log are still written (bench draw random_50#5 crashed on this path)."""
    from wbl_mujoco.control.driver import ScenarioDriver
    from wbl_mujoco.exceptions import AssumptionViolated
    from wbl_mujoco.monitor.base import Kind
    from wbl_mujoco.run.closed_loop import run_scenario
    from wbl_mujoco.world.parse import load_scenario

    def run(self, *args, **kwargs):
        raise AssumptionViolated("inputs e=sc after e=sc break environment assumption S0",
                                 clause="S0")

    monkeypatch.setattr(ScenarioDriver, "run", run)
    mcap = tmp_path / "a.mcap"
    report = run_scenario(load_scenario(GATE / "flat.toml"), "automaton", mcap=mcap)
    (v,) = [v for v in report.violations if v.kind is Kind.ASSUMPTION]
    assert v.monitor == "spec" and v.clause == "S0" and "S0" in v.message
    assert not report.passed and report.exit_code == 1
    assert json.dumps(report.to_json())
    assert read_log(mcap) is not None
