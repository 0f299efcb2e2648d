"""``wbl plot``: Figs. 6 and 7 from a synthetic MCAP log (no MuJoCo run)."""

from __future__ import annotations

import math
import shutil
from pathlib import Path

import imageio.v3 as iio
import numpy as np
import pytest

from wbl_mujoco.cli import main
from wbl_mujoco.cli.plot import flagged_steps, portrait_steps
from wbl_mujoco.phase_space.keyframes import KeyframeGrid
from wbl_mujoco.record.log_reader import read_run_log
from wbl_mujoco.record.mcap_log import McapLog
from wbl_mujoco.record.portrait import apex_index
from wbl_mujoco.spec.vocabulary import Keyframe, Mode

OMEGA = math.sqrt(9.81 / 0.88)  # PIPM natural frequency [1/s] at CoM height 0.88 m
DT = 0.01  # /com period [s]
# (e, q, s, p) per step: PIPM walking, a stair crack (PM), a human (SLM), a huge rise (MMCM)
WALK = [("mu", "q1_1", "lh_an", "PIPM"), ("md", "q1_1", "lh_an", "PIPM"),
        ("sc", "swing", "ln_af", "PM"), ("mu", "q1_1", "lh_an", "PIPM"),
        ("ha", "stop", "ld_ah", "SLM"), ("md", "q1_1", "lh_an", "PIPM"),
        ("hu", "q0_1", "lh_ah", "MMCM"), ("mu", "q1_1", "lh_an", "PIPM")]
FLAT = [("mu", "q1_1", "lh_an", "PIPM")] * 4
TAB_RED = (214, 39, 40)  # matplotlib tab:red, the PM colour of the figures


V_SWITCH = 1.1  # sagittal CoM velocity [m/s] at every step switch, so the curves join


def _xdot_ref(p: str, v_apex: float, tau: np.ndarray, T: float) -> np.ndarray:
    """Reference sagittal CoM velocity [m/s] over a step of duration T [s]."""
    if p in ("PIPM", "MMCM"):  # apex in the middle: xdot = v cosh(w (tau - T/2))
        return v_apex * np.cosh(OMEGA * (tau - T / 2))
    if p == "PM":  # swing under the handle: fastest at the bottom
        return V_SWITCH + (1.7 - V_SWITCH) * np.sin(np.pi * tau / T)
    return V_SWITCH * np.abs(1.0 - 2.0 * tau / T)  # SLM: stop to rest, then launch


def write_log(path: Path, plan=WALK, *, fall: bool = False, events: bool = True,
              automaton: bool = True, finish: bool = True) -> McapLog:
    """A log of ``plan`` as `wbl run` writes it: /automaton at each step's start, /com at
    100 Hz (measured = a slightly slow, noisy copy of the reference), /keyframe at the end."""
    grid = KeyframeGrid(3)
    rng = np.random.default_rng(0)
    log = McapLog(path, chunk_size=4096)
    t, x = 0.0, 0.0
    for k, (e, q, s, p) in enumerate(plan):
        v_apex, length = grid.value(Keyframe.parse(q))
        T = 0.9  # PM and SLM
        if p in ("PIPM", "MMCM"):  # x - x_foot from -d to d, xdot = V_SWITCH at both ends
            d = math.sqrt(V_SWITCH**2 - v_apex**2) / OMEGA
            T = 2 * math.asinh(d * OMEGA / v_apex) / OMEGA
        if automaton:
            log.write("/automaton", t, {"k": k, "t": t, "state": 10 + k, "e": e, "q": q, "s": s,
                                        "p": p})
        n = int(round(T / DT))
        tau = np.arange(n) * DT
        vref = _xdot_ref(p, v_apex, tau, T)
        v = 0.98 * vref + 0.008 * rng.standard_normal(n)
        last = fall and k == len(plan) - 1
        for j in range(n if not last else n // 2):
            log.write("/com", t + tau[j], {"t": t + tau[j], "com": [x - 0.01, 0.0, 0.88],
                                           "com_ref": [x, 0.0, 0.88],
                                           "vcom": [v[j], 0.0, 0.0],
                                           "vcom_ref": [vref[j], 0.0, 0.0]})
            x += vref[j] * DT
        if events and k == 4:
            log.write("/monitor", t + 0.3, {"t": t + 0.3, "monitor": "contacts", "clause": "S2",
                                            "kind": "violation", "step": k,
                                            "message": "left hand in contact"})
        t += T
        if last:
            break  # fell: no /keyframe for this step
        cell = grid.cell(Keyframe.parse(q))
        apex = float(v.max() if p == "PM" else v.min())
        log.write("/keyframe", t, {"k": k, "t": t, "q": q, "apex_velocity": apex,
                                   "step_length": length, "v_cell": [cell.v_lo, cell.v_hi],
                                   "l_cell": [cell.l_lo, cell.l_hi]})
    if finish:
        log.close()
    return log


def _pngs(folder: Path) -> list[Path]:
    return sorted(folder.rglob("*.png")) if folder.exists() else []


def _red_pixels(png: Path) -> int:
    img = iio.imread(png)[..., :3].astype(int)
    return int((np.abs(img - TAB_RED).sum(axis=-1) < 30).sum())


def test_plot_writes_both_figures(tmp_path, capsys) -> None:
    write_log(tmp_path / "run.mcap")
    out = tmp_path / "figs"
    assert main(["plot", str(tmp_path / "run.mcap"), "--out", str(out)]) == 0
    printed = capsys.readouterr().out.splitlines()
    for name in ("fig6_portrait.png", "fig7_timeline.png"):
        assert str(out / name) in printed
        img = iio.imread(out / name)
        assert img.ndim == 3 and img.shape[0] > 300 and img.shape[1] > 600
        assert img[..., :3].std() > 10  # not a blank canvas
    assert "8 steps" in printed[0] and "1 monitor events" in printed[0]
    assert _pngs(out) == [out / "fig6_portrait.png", out / "fig7_timeline.png"]


def test_portrait_shows_the_modes_that_ran(tmp_path) -> None:
    write_log(tmp_path / "walk.mcap")
    write_log(tmp_path / "flat.mcap", FLAT)
    for name in ("walk", "flat"):
        assert main(["plot", str(tmp_path / f"{name}.mcap"), "--out", str(tmp_path / name)]) == 0
    # the PM step is drawn in PM's colour; a walk without PM has only the PM panel's title
    walk, flat = (_red_pixels(tmp_path / n / "fig6_portrait.png") for n in ("walk", "flat"))
    assert walk > flat + 1000, (walk, flat)


def test_reader_types_the_log(tmp_path) -> None:
    write_log(tmp_path / "run.mcap")
    log = read_run_log(tmp_path / "run.mcap")
    assert [s.p for s in log.steps] == [Mode(p) for *_, p in WALK]
    assert [s.q.name for s in log.steps] == [q for _, q, *_ in WALK]
    assert log.automaton_states == tuple(range(10, 18))
    assert np.all(np.diff(log.step_start) > 0) and log.step_start[0] == 0.0
    assert log.com.com.shape == (len(log.com), 3) and len(log.com) > 300
    assert np.all(np.diff(log.com.t) > 0)
    assert set(log.keyframes) == set(range(8)) and log.keyframes[2].v_cell is not None
    assert flagged_steps(log) == (4,) and log.events[0].clause == "S2"
    t0, t1 = log.step_interval(2)
    assert t0 == log.step_start[2] and t1 == log.step_start[3]
    assert not log.truncated


def test_unmeasured_values_are_nan_and_cells_fall_back_to_the_grid(tmp_path) -> None:
    with McapLog(tmp_path / "run.mcap") as log:
        log.write("/automaton", 0.0, {"k": 0, "t": 0.0, "e": "sc", "q": "swing", "s": "ln_af",
                                      "p": "PM"})
        for i in range(5):
            log.write("/com", 0.1 * i, {"t": 0.1 * i, "com": [0.1 * i, 0, 0.9],
                                        "vcom": [1.0, 0, 0]})  # no reference logged
        log.write("/keyframe", 0.5, {"k": 0, "t": 0.5, "q": "swing", "apex_velocity": None,
                                     "v_cell": None})
        log.write("/monitor", 0.25, {"t": 0.25, "monitor": "physical", "kind": "fall"})
    run = read_run_log(tmp_path / "run.mcap")
    assert np.isnan(run.com.com_ref).all() and run.automaton_states == (None,)
    assert math.isnan(run.keyframes[0].apex_velocity) and run.keyframes[0].v_cell is None
    (step,) = portrait_steps(run, KeyframeGrid(3))
    cell = KeyframeGrid(3).cell(Keyframe.parse("swing"))
    assert step.v_cell == (cell.v_lo, cell.v_hi) and len(step.x) == 5
    assert flagged_steps(run) == (0,) and run.events[0].step is None  # by its time
    assert main(["plot", str(tmp_path / "run.mcap"), "--out", str(tmp_path / "o")]) == 0


def test_apex_is_the_velocity_extremum_of_the_mode() -> None:
    v = np.array([1.0, 0.6, 0.4, 0.7, np.nan])
    assert apex_index(Mode.PIPM, v) == 2 and apex_index(Mode.PM, v) == 0
    assert apex_index(Mode.SLM, np.full(3, np.nan)) is None


def test_fall_and_killed_writer_still_plot(tmp_path, capsys) -> None:
    log = write_log(tmp_path / "fell.mcap", fall=True, finish=False)
    log._file.flush()  # killed: no footer
    shutil.copy(tmp_path / "fell.mcap", tmp_path / "cut.mcap")
    log.close()
    assert read_run_log(tmp_path / "cut.mcap").truncated
    assert main(["plot", str(tmp_path / "cut.mcap"), "--out", str(tmp_path / "o")]) == 0
    assert "no footer" in capsys.readouterr().err
    assert len(_pngs(tmp_path / "o")) == 2
    full = read_run_log(tmp_path / "fell.mcap")
    assert len(full.steps) == 8 and 7 not in full.keyframes  # the fall's step has none


@pytest.mark.parametrize("case", ["missing", "not_mcap", "no_automaton", "bad_field",
                                  "off_grid", "unwritable"])
def test_bad_input_is_one_line_exit_2(case: str, tmp_path, capsys) -> None:
    path = tmp_path / "run.mcap"
    out = tmp_path / "figs"
    if case == "not_mcap":
        path.write_text("t,com_x\n0.0,0.1\n")
    elif case == "no_automaton":
        write_log(path, automaton=False)
    elif case == "bad_field":
        with McapLog(path) as log:
            log.write("/automaton", 0.0, {"k": 0, "t": 0.0, "e": "xx", "q": "q1_1",
                                          "s": "lh_an", "p": "PIPM"})
    elif case == "off_grid":
        write_log(path, FLAT)  # q1_1 is not on a 1 x 1 grid
    elif case == "unwritable":
        write_log(path)
        (tmp_path / "afile").write_text("")
        out = tmp_path / "afile" / "figs"  # a folder under a regular file
    argv = ["plot", str(path), "--out", str(out)] + (["--levels", "1"] if case == "off_grid"
                                                      else [])
    assert main(argv) == 2
    err = capsys.readouterr().err
    lines = [ln for ln in err.splitlines() if ln.strip()]
    assert len(lines) == 1 and lines[0].startswith("wbl plot: error: "), err
    named = out if case == "unwritable" else path
    assert str(named) in lines[0]
    expected = {"missing": "no such file", "not_mcap": "not an MCAP file",
                "no_automaton": "no /automaton", "bad_field": "'e'", "off_grid": "--levels",
                "unwritable": "cannot create output folder"}[case]
    assert expected in lines[0]
    assert _pngs(tmp_path) == [] and not (case != "unwritable" and out.exists())
