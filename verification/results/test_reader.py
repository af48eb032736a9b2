"""The results package (python/inchm_results) on a synthetic run folder, whose every number is
known, and on a real tiny run."""

import json

import h5py
import numpy as np
import pytest

from verification.inchm_io import VERIFICATION_DIR, inchm_results, read_history, run_inchm

pytestmark = pytest.mark.quick

Run = inchm_results.Run


def _snapshot(path, time, step, n, shift):
    with h5py.File(path, "w") as f:
        f.attrs["time"] = time
        f.attrs["step"] = step
        f.attrs["unit_system"] = "cm-g-us"
        f.attrs["materials"] = "steel,air"
        pos = np.column_stack([np.arange(n) + shift, np.zeros(n)])
        for name, data, unit in (("position", pos, "cm"),
                                 ("velocity", np.tile([3.0, 4.0], (n, 1)), "cm/us"),
                                 ("pressure", np.full(n, 2.0 + shift), "100 GPa"),
                                 ("stress_deviator", np.tile([1.0, -0.5, 0.25], (n, 1)), "100 GPa"),
                                 ("stress_deviator_tt", np.full(n, -0.5), "100 GPa"),
                                 ("material", np.arange(n, dtype=np.int32) % 2, "1")):
            f.create_dataset(name, data=data).attrs["unit"] = unit


@pytest.fixture
def folder(tmp_path):
    (tmp_path / "fields").mkdir()
    # numbered 0, 2, 10: the order is numeric, not lexicographic
    for k, (t, step) in enumerate(((0.0, 0), (0.5, 7), (1.25, 19))):
        _snapshot(tmp_path / "fields" / f"snapshot_{[0, 2, 10][k]}.h5", t, step, 4, k)
    _snapshot(tmp_path / "fields" / "failure_00020.h5", 1.3, 20, 4, 9)
    (tmp_path / "fields" / "polyvertex_4.h5").write_bytes(b"")  # not a snapshot
    (tmp_path / "history.csv").write_text(
        "step,time,dt,mass,momentum_x,momentum_y,kinetic_energy,internal_energy,total_energy,"
        "energy_imbalance,particles,boundary_work,energy_floor_count\n"
        "0,0,0.1,2,0,0,1,3,4,0,4,0,0\n19,1.25,0.1,2,0.5,0,1.5,2.5,4,1e-12,4,0.25,3\n")
    (tmp_path / "materials.csv").write_text(
        "step,time,material,mass,momentum_x,momentum_y,kinetic_energy,internal_energy,x_min,x_max,y_min,"
        "y_max,particles\n0,0,steel,1,0,0,1,1,0,1,0,1,2\n0,0,air,1,0,0,0,2,1,2,0,1,2\n"
        "19,1.25,steel,1,0.5,0,1.5,1,0,1.5,0,1,2\n19,1.25,air,1,0,0,0,1.5,1.5,2,0,1,2\n")
    (tmp_path / "rod_profile.csv").write_text("# a comment\n# another\nheight_cm,radius_cm\n0.5,1\n1.5,0.75\n")
    (tmp_path / "summary.json").write_text(json.dumps({"status": "ok", "metrics": {"taylor": {"a": 1}}}))
    return tmp_path


def test_snapshots_in_number_order_with_times(folder):
    run = Run(folder)
    assert [s.index for s in run.snapshots] == [0, 2, 10]
    np.testing.assert_array_equal(run.times, [0.0, 0.5, 1.25])
    assert [s.step for s in run] == [0, 7, 19]
    assert run.last().index == 10 and run[1].time == 0.5
    assert run.at(0.6).index == 2 and run.at(5).index == 10 and run.at(-1).index == 0
    assert [s.index for s in run.failures()] == [20]
    assert run.last().materials == ["steel", "air"]


def test_fields_with_units_and_derived_fields(folder):
    snap = Run(folder).last()
    p = snap.field("pressure")
    np.testing.assert_array_equal(p.values, 4.0)
    assert p.unit == "100 GPa" and p.label == "pressure [100 GPa]"
    v = snap.field("velocity")
    assert v.components == ["x", "y"] and v.values.shape == (4, 2)
    assert snap.field("stress_deviator").components == ["xx", "yy", "xy"]
    np.testing.assert_array_equal(snap["velocity_magnitude"], 5.0)
    assert snap.unit("velocity_magnitude") == "cm/us"
    np.testing.assert_array_equal(snap["x"], [2, 3, 4, 5])
    assert snap.unit("x") == "cm"
    np.testing.assert_array_equal(snap["stress_deviator_xy"], 0.25)
    # sqrt(3/2 (1 + 0.25 + 0.25 + 2 * 0.0625))
    np.testing.assert_allclose(snap["von_mises_stress"], np.sqrt(1.5 * 1.625))
    assert snap.field("material").values.dtype == np.int32 and snap.unit("material") == "1"
    assert snap.field("material").label == "material"
    assert "plastic_strain" not in snap and "von_mises_stress" in snap
    with pytest.raises(KeyError, match="no field 'plastic_strain'"):
        snap.field("plastic_strain")
    d = snap.as_dict()
    assert d["time"] == 1.25 and d["attrs"]["step"] == 19 and set(d) >= {"position", "material", "path"}


def test_tables_by_column_with_units(folder):
    run = Run(folder)
    h = run.history()
    assert h.columns[:3] == ["step", "time", "dt"] and h.rows == 2
    np.testing.assert_array_equal(h["total_energy"], [4, 4])
    assert h.unit("time") == "us" and h.unit("total_energy") == "g cm^2/us^2"
    with pytest.raises(KeyError, match="no column 'nope'"):
        h.unit("nope")
    assert run.ledger().columns == ["step", "time", "boundary_work", "energy_floor_count"]
    m = run.materials()
    assert list(m["material"]) == ["steel", "air", "steel", "air"]
    steel = run.materials("steel")
    np.testing.assert_array_equal(steel["x_max"], [1, 1.5])
    prof = run.table("rod_profile.csv")
    assert prof.comments == ["a comment", "another"]
    np.testing.assert_array_equal(prof["radius_cm"], [1, 0.75])
    assert prof.unit("height_cm") == "cm"
    assert run.monitor_files() == ["rod_profile.csv"]
    assert run.metrics() == {"taylor": {"a": 1}}
    # the V&V wrapper takes the folder or the file
    np.testing.assert_array_equal(read_history(folder)["step"], read_history(folder / "history.csv")["step"])


def test_missing_things_say_what_is_missing(tmp_path):
    with pytest.raises(FileNotFoundError, match="no run folder"):
        Run(tmp_path / "nothing")
    run = Run(tmp_path)
    with pytest.raises(FileNotFoundError, match="no fields/snapshot_"):
        run.last()
    with pytest.raises(FileNotFoundError, match="has no fragments.csv"):
        run.fragments()
    (tmp_path / "bad.csv").write_text("a,b\n1,2\n3\n")
    with pytest.raises(ValueError, match="bad.csv:3: 1 values for 2 columns"):
        run.table("bad.csv")


def test_a_real_run(tmp_path):
    out = tmp_path / "out"
    proc = run_inchm(VERIFICATION_DIR / "sod" / "sod_x.toml", out, sets=["run.end_time=0.1", "output.times=[0.05, 0.1]"])
    assert proc.returncode == 0, proc.stderr
    run = Run(out)
    s = run.summary()
    assert s["status"] == "ok"
    last = run.last()
    assert last.time == pytest.approx(0.1) and run.times[0] == 0
    assert last.unit("pressure") == "100 GPa" and last.unit("density") == "g/cm^3"
    assert last.particles == s["particles"]
    h = run.history()
    assert h["time"][-1] == pytest.approx(last.time)
    assert h["step"][-1] == last.step == s["steps"]
    np.testing.assert_allclose(run.times, [0, 0.05, 0.1])
    m = run.materials("gas")
    assert m.rows == h.rows and m["particles"][-1] == last.particles
