"""The interrupt table (M19): [[events]] by time or step act once, exactly there: an output, a
restart dump, a stop, a new counting parameter, a process switched off and on. Echoed in the
effective scene, listed in summary.json "events", re-applied on a restart."""

from pathlib import Path

import h5py
import numpy as np
import pytest

from verification.inchm_io import read_history, read_summary, run_inchm

pytestmark = pytest.mark.quick

VERIFICATION = Path(__file__).resolve().parent.parent
SOD = (VERIFICATION / "sod" / "sod_x.toml").read_text()
BLOCK = (VERIFICATION / "contact" / "sliding_block.toml").read_text()


def _scene(tmp_path, base, events, name="scene.toml"):
    path = tmp_path / name
    path.write_text(base + "\n" + events)
    return path


def test_set_cfl_halves_the_time_step_from_the_next_step(tmp_path):
    scene = _scene(tmp_path, SOD, '[[events]]\ntime = 0.1\naction = "set"\nkey = "run.cfl"\nvalue = 0.2\n')
    out = tmp_path / "out"
    # The smoothings relax a share per step, so a halved step smooths twice as fast in time and
    # the shock's viscous signal speed drops: with them on, the ratio is 0.519. This test is about
    # the event, so they are off.
    proc = run_inchm(scene, out, sets=["output.history_interval=1", "numerics.state_smoothing=0",
                                       "numerics.noise_smoothing=0"], timeout=60)
    assert proc.returncode == 0, proc.stderr
    h = read_history(out)
    t, dt = np.asarray(h["time"]), np.asarray(h["dt"])
    k = int(np.flatnonzero(np.isclose(t, 0.1, rtol=0, atol=1e-12))[0])  # the loop landed on 0.1 exactly
    # dt of the steps just before (cfl 0.4) and just after (0.2): the ratio is the CFL ratio
    # (the state changes little in a few steps)
    before, after = dt[k - 2], dt[k + 2]
    assert after / before == pytest.approx(0.5, rel=0.03)
    s = read_summary(out)
    assert any("set run.cfl = 0.2" in e for e in s["events"]), s["events"]
    assert "[[events]]" in (out / "effective_scene.toml").read_text()


def test_output_restart_dump_and_stop(tmp_path):
    scene = _scene(tmp_path, SOD, '[[events]]\ntime = 0.05\naction = "output"\n\n'
                   '[[events]]\nstep = 30\naction = "restart_dump"\n\n'
                   '[[events]]\ntime = 0.125\naction = "stop"\n')
    out = tmp_path / "out"
    proc = run_inchm(scene, out, timeout=60)
    assert proc.returncode == 0, proc.stderr
    s = read_summary(out)
    assert s["status"] == "ok" and "stopped by event" in s["message"]
    assert s["time"] == 0.125
    with h5py.File(out / "fields" / "snapshot_00001.h5", "r") as f:
        assert f.attrs["time"] == 0.05
    with h5py.File(out / "fields" / "restart_30.h5", "r") as f:
        assert f.attrs["step"] == 30
    assert "restart_30" not in (out / "fields.xdmf").read_text()  # not part of the series


def test_a_restart_after_a_set_event_continues_bit_for_bit(tmp_path):
    events = '[[events]]\ntime = 0.05\naction = "set"\nkey = "viscosity.quadratic"\nvalue = 1.0\n'
    scene = _scene(tmp_path, SOD, events)
    whole, first = tmp_path / "whole", tmp_path / "first"
    # Both land on t = 0.1 (an output time of the whole run, the end of the first part).
    assert run_inchm(scene, whole, sets=["output.times=[0.1, 0.25]"], timeout=60).returncode == 0
    assert run_inchm(scene, first, sets=["run.end_time=0.1"], timeout=60).returncode == 0
    dump = first / read_summary(first)["last_snapshot"]
    rest = tmp_path / "rest"
    proc = run_inchm(scene, rest, extra_args=["--restart", str(dump)], timeout=60)
    assert proc.returncode == 0, proc.stderr
    assert any(e.startswith("at the start") and "viscosity.quadratic" in e for e in read_summary(rest)["events"])
    with h5py.File(whole / read_summary(whole)["last_snapshot"], "r") as a, \
            h5py.File(rest / read_summary(rest)["last_snapshot"], "r") as b:
        for k in a.keys():
            assert np.array_equal(a[k][()], b[k][()]), k


def test_gravity_switched_off_and_on(tmp_path):
    scene = _scene(tmp_path, BLOCK, '[[events]]\ntime = 5.0\naction = "off"\nprocess = "body_force"\n\n'
                   '[[events]]\ntime = 10.0\naction = "on"\nprocess = "body_force"\n')
    out = tmp_path / "out"
    proc = run_inchm(scene, out, sets=["run.end_time=15", "output.history_interval=1"], timeout=120)
    assert proc.returncode == 0, proc.stderr
    h = read_history(out)
    t, impulse = np.asarray(h["time"]), np.asarray(h["body_force_impulse_y"])
    off = (t >= 5.0) & (t <= 10.0)
    assert np.all(impulse[off] == impulse[off][0])  # no body force while off
    assert impulse[t < 5.0][-1] < impulse[t < 5.0][0]  # it pulled down before (negative y)
    assert impulse[-1] < impulse[off][-1]  # and again after
    assert abs(read_summary(out)["energy_error_rel"]) < 1e-10  # the balance still closes


@pytest.mark.parametrize("events, where, words", [
    ('[[events]]\ntime = 0.1\naction = "set"\nkey = "grid.cell"\nvalue = 0.5\n', "key", "an event can set"),
    ('[[events]]\ntime = 0.1\naction = "set"\nkey = "run.cfl"\nvalue = 1.5\n', "value", "must be in"),
    ('[[events]]\ntime = 0.1\nstep = 3\naction = "stop"\n', "action", "exactly one of"),
    ('[[events]]\ntime = 0.1\naction = "off"\nprocess = "fracture"\n', "process", "not a process of this scene"),
], ids=["unsettable_key", "out_of_range", "time_and_step", "absent_process"])
def test_bad_events_are_bad_input_at_their_line(tmp_path, events, where, words):
    scene = _scene(tmp_path, SOD, events)
    out = tmp_path / "out"
    proc = run_inchm(scene, out, timeout=60)
    assert proc.returncode == 2, proc.stderr
    first_event_line = SOD.count("\n") + 2
    assert f"{scene}:" in proc.stderr and words in proc.stderr, proc.stderr
    line = int(proc.stderr.split(f"{scene}:")[1].split(":")[0])
    assert line >= first_event_line
    assert not (out / "summary.json").exists()


def test_a_process_that_cannot_pause_is_refused(tmp_path):
    scene = _scene(tmp_path, BLOCK, '[[events]]\ntime = 5.0\naction = "off"\nprocess = "contact"\n')
    proc = run_inchm(scene, tmp_path / "out", timeout=60)
    assert proc.returncode == 2, proc.stderr
    assert "cannot be switched off" in proc.stderr
