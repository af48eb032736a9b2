"""Interrupted runs lose nothing (issue 16): SIGINT, SIGTERM and run.wall_time_limit stop the run
between steps with a restartable snapshot, status "interrupted" and exit code 4; continuing from
that snapshot ends bit for bit where an uninterrupted run ends. SIGKILL at random moments leaves
only complete, readable files and a summary that says the run did not finish."""

import csv
import json
import random
import signal
import subprocess
import time
import tomllib
import xml.etree.ElementTree as ET
from pathlib import Path

import h5py
import numpy as np
import pytest

from verification.inchm_io import read_summary, run_inchm, solver_binary

pytestmark = pytest.mark.quick

VERIFICATION = Path(__file__).resolve().parent.parent
SCENE = VERIFICATION / "sod" / "sod_x.toml"
INTERRUPTED = 4
# Sod at 256 cells with a snapshot every 0.005 us and a history row every step: about 1 s on one
# thread, writing all the time (50 snapshots, ~600 rows), so that a kill lands mid-write often.
BUSY = ["grid.cell=0.00390625", "output.interval=0.005", "output.history_interval=1"]


def _command(out, sets, extra=()):
    cmd = [str(solver_binary()), "run", str(SCENE), "--out", str(out), "--threads", "1", "--quiet"]
    for s in sets:
        cmd += ["--set", s]
    return cmd + list(extra)


def _final_fields(out):
    with h5py.File(Path(out) / read_summary(out)["last_snapshot"], "r") as f:
        return {k: f[k][()] for k in f.keys()}, dict(f.attrs)


def _assert_same_state(a, b):
    fa, aa = a
    fb, ab = b
    assert sorted(fa) == sorted(fb)
    for k in fa:
        assert np.array_equal(fa[k], fb[k]), f"dataset {k} differs"
    assert aa["time"] == ab["time"] and aa["step"] == ab["step"]


def _continue(interrupted, out2):
    snap = interrupted / read_summary(interrupted)["last_snapshot"]
    proc = run_inchm(SCENE, out2, sets=BUSY, extra_args=["--restart", str(snap)], timeout=120)
    assert proc.returncode == 0, proc.stderr
    return out2


def test_wall_time_limit_interrupts_and_the_restart_ends_bit_for_bit(tmp_path):
    whole = tmp_path / "whole"
    assert run_inchm(SCENE, whole, sets=BUSY, timeout=120).returncode == 0
    cut = tmp_path / "cut"
    proc = run_inchm(SCENE, cut, sets=BUSY + ["run.wall_time_limit=0.2 s"], timeout=120)
    assert proc.returncode == INTERRUPTED, proc.stderr
    s = read_summary(cut)
    assert s["status"] == "interrupted"
    assert "wall_time_limit" in s["message"] and "--restart" in s["message"]
    assert 0 < s["time"] < s["end_time"]
    assert (cut / s["last_snapshot"]).is_file()
    with h5py.File(cut / s["last_snapshot"], "r") as f:
        assert f.attrs["step"] == s["steps"]
    _assert_same_state(_final_fields(whole), _final_fields(_continue(cut, tmp_path / "continued")))


@pytest.mark.parametrize("sig", [signal.SIGINT, signal.SIGTERM], ids=["SIGINT", "SIGTERM"])
def test_a_signal_interrupts_with_a_restartable_snapshot(tmp_path, sig):
    out = tmp_path / "cut"
    proc = subprocess.Popen(_command(out, BUSY), stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    # Wait for the start snapshot so that the signal lands inside the time loop.
    for _ in range(400):
        if (out / "fields" / "snapshot_00001.h5").exists():
            break
        time.sleep(0.01)
    proc.send_signal(sig)
    _, err = proc.communicate(timeout=60)
    assert proc.returncode == INTERRUPTED, err
    s = read_summary(out)
    assert s["status"] == "interrupted" and signal.Signals(sig).name in s["message"]
    whole = tmp_path / "whole"
    assert run_inchm(SCENE, whole, sets=BUSY, timeout=120).returncode == 0
    _assert_same_state(_final_fields(whole), _final_fields(_continue(out, tmp_path / "continued")))


def test_a_restart_may_not_write_over_its_own_dump(tmp_path):
    out = tmp_path / "run"
    assert run_inchm(SCENE, out, timeout=60).returncode == 0
    snap = out / read_summary(out)["last_snapshot"]
    proc = run_inchm(SCENE, out, extra_args=["--restart", str(snap)], timeout=60)
    assert proc.returncode == 2, proc.stderr
    assert "own --out folder" in proc.stderr
    assert snap.is_file()


def _check_folder_is_readable(out):
    """Every file a killed run left is complete: the tables have whole rows, each snapshot opens
    with all datasets of one length, the XDMF index parses and names only existing files, and the
    summary (if any) parses; *.tmp files are the only incomplete ones and say so by their name."""
    assert (out / "summary.json").exists() or not (out / "history.csv").exists()
    if (out / "summary.json").exists():
        s = json.loads((out / "summary.json").read_text())
        assert s["status"] in ("running", "ok"), s["status"]
        if s["status"] == "running":
            assert "rewritten when the run ends" in s["message"]
    for table in ("history.csv", "materials.csv"):
        if (out / table).exists():
            rows = list(csv.reader((out / table).read_text().splitlines()))
            assert rows, f"{table} is empty"
            assert all(len(r) == len(rows[0]) for r in rows), f"{table} has a partial row"
            for r in rows[1:]:
                float(r[1])
    if (out / "effective_scene.toml").exists():
        tomllib.loads((out / "effective_scene.toml").read_text())
    for h5 in (out / "fields").glob("*.h5") if (out / "fields").exists() else []:
        with h5py.File(h5, "r") as f:
            lengths = {f[k].shape[0] for k in f.keys()}
            assert len(lengths) == 1, f"{h5.name}: datasets of lengths {lengths}"
    if (out / "fields.xdmf").exists():
        root = ET.fromstring((out / "fields.xdmf").read_text())
        for item in root.iter("DataItem"):
            name = item.text.strip().split(":")[0]
            assert (out / name).is_file(), f"fields.xdmf names missing {name}"


def test_sigkill_at_random_moments_leaves_only_complete_files(tmp_path):
    rng = random.Random(16)  # fixed: the same 24 kill points every time
    # The kill points span the whole run: start-up, the time loop, the final writes.
    start = time.monotonic()
    assert run_inchm(SCENE, tmp_path / "timing", sets=BUSY, timeout=120).returncode == 0
    duration = time.monotonic() - start
    caught_running = 0
    for k in range(24):
        out = tmp_path / f"kill_{k}"
        proc = subprocess.Popen(_command(out, BUSY), stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        time.sleep(rng.uniform(0.0, 1.1 * duration))
        proc.kill()
        proc.wait(timeout=30)
        if out.exists():
            _check_folder_is_readable(out)
            summary = out / "summary.json"
            if summary.exists() and json.loads(summary.read_text())["status"] == "running":
                caught_running += 1
    # Most kill points must land while the run is busy, or the test proves little.
    assert caught_running >= 12, caught_running


def _a_dump(tmp_path):
    out = tmp_path / "run"
    assert run_inchm(SCENE, out, timeout=60).returncode == 0
    return out / read_summary(out)["last_snapshot"]


@pytest.mark.parametrize("keep", [0.0, 0.01, 0.3, 0.7, 0.99])
def test_a_truncated_restart_dump_is_bad_input(tmp_path, keep):
    dump = _a_dump(tmp_path)
    data = dump.read_bytes()
    cut = tmp_path / "cut.h5"
    cut.write_bytes(data[: int(keep * len(data))])
    proc = run_inchm(SCENE, tmp_path / "again", extra_args=["--restart", str(cut)], timeout=60)
    assert proc.returncode == 2, proc.stderr
    assert str(cut) in proc.stderr
    assert not (tmp_path / "again" / "summary.json").exists()


def test_a_changed_restart_dump_is_refused_by_its_checksum(tmp_path):
    dump = _a_dump(tmp_path)
    with h5py.File(dump, "r+") as f:
        e = f["specific_internal_energy"][()]
        e[7] = np.nextafter(e[7], np.inf)
        f["specific_internal_energy"][...] = e
    proc = run_inchm(SCENE, tmp_path / "again", extra_args=["--restart", str(dump)], timeout=60)
    assert proc.returncode == 2, proc.stderr
    assert "checksum mismatch" in proc.stderr


def test_a_dump_without_checksum_restarts_only_as_an_initial_state(tmp_path):
    dump = _a_dump(tmp_path)
    with h5py.File(dump, "r+") as f:
        del f.attrs["checksum"]
    proc = run_inchm(SCENE, tmp_path / "again", extra_args=["--restart", str(dump)], timeout=60)
    assert proc.returncode == 2, proc.stderr
    assert "no checksum" in proc.stderr and "--initial-state" in proc.stderr
    proc = run_inchm(SCENE, tmp_path / "initial", extra_args=["--initial-state", str(dump)], timeout=60)
    assert proc.returncode == 0, proc.stderr


def test_a_restart_on_a_finer_grid_runs_and_says_what_changed(tmp_path):
    """M21: the particles carry all state, so the grid cell may change on a restart (no remap)."""
    dump = _a_dump(tmp_path)
    out = tmp_path / "finer"
    proc = run_inchm(SCENE, out, sets=["grid.cell=0.00390625", "run.end_time=0.3"],
                     extra_args=["--restart", str(dump)], timeout=120)
    assert proc.returncode == 0, proc.stderr
    warnings = read_summary(out)["warnings"]
    assert any(w.startswith("restart changes grid.cell: 0.0078125 -> 0.00390625") for w in warnings), warnings
    assert any(w.startswith("restart changes run.end_time") for w in warnings), warnings
    assert read_summary(out)["time"] == pytest.approx(0.3)


def test_a_restart_that_changes_the_problem_is_refused(tmp_path):
    dump = _a_dump(tmp_path)
    proc = run_inchm(SCENE, tmp_path / "other", sets=["materials.0.eos.gamma=1.6667", "boundaries.x_max=outflow"],
                     extra_args=["--restart", str(dump)], timeout=60)
    assert proc.returncode == 2, proc.stderr
    assert "materials[0].eos.gamma: 1.3999999999999999 -> 1.6667" in proc.stderr
    assert "boundaries.x_max" in proc.stderr
    assert not (tmp_path / "other" / "summary.json").exists()


def test_a_restart_with_another_thread_count_says_it_is_not_bit_for_bit(tmp_path):
    dump = _a_dump(tmp_path)
    proc = run_inchm(SCENE, tmp_path / "two", threads=2, quiet=False, extra_args=["--restart", str(dump)],
                     timeout=60)
    assert proc.returncode == 0, proc.stderr
    assert "restart with 2 thread(s), the dump was written with 1" in proc.stderr
    assert any("not bit for bit" in w for w in read_summary(tmp_path / "two")["warnings"])


@pytest.mark.parametrize("x_max", ["0.25", "0.4921875"], ids=["far", "just"])  # past the ghosts / one cell in
def test_a_restart_grid_that_leaves_particles_outside_is_refused(tmp_path, x_max):
    dump = _a_dump(tmp_path)
    proc = run_inchm(SCENE, tmp_path / "small", sets=[f"grid.x_max={x_max}"], extra_args=["--restart", str(dump)],
                     timeout=60)
    assert proc.returncode == 2, proc.stderr
    assert "particles lie outside the grid" in proc.stderr
