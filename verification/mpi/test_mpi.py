"""MPI runs against serial ones (issue 19, docs/mpi.md): `mpirun -np 2` and an oversubscribed
`-np 4` of the build with -DINCHM_MPI=ON give the serial answer to round-off on every scene
class here, repeat bit for bit, restart across rank counts, and stop together on a failure.

Needs build-mpi/bin/inchm (scripts/setup builds it) and mpirun. Without them the tests skip,
unless $INCHM_REQUIRE_MPI is set (scripts/test sets it: CI must not skip them).

Measured (2026-12-24, 2 ranks x 1 thread, the steps below): the largest difference of any
particle field from serial, relative to the field's or the flow's scale (compare_ranks.
flow_scales), is 1e-12 or less on every scene (pulled bar 1.3e-15, closed box 1.0e-13, Noh
1.1e-14, EFP 6e-32). The gate, 1e-9, leaves that round-off room to grow with the steps and is
still many orders below what a missed sum over ranks gives (a node sum of one rank's particles
only: O(1) at the rank boundary).
"""

from __future__ import annotations

import csv
import os
import shutil
from pathlib import Path

import numpy as np
import pytest

from verification.inchm_io import read_snapshot
from verification.mpi import compare_ranks as cr
from verification.vv import record

pytestmark = pytest.mark.quick
CASE = record.case("mpi")

AGREEMENT_GATE = 1e-9
ENERGY_GATE = 1e-12  # |energy_error_rel(MPI) - energy_error_rel(serial)|

if not (cr.mpi_binary().is_file() and shutil.which("mpirun")):
    if os.environ.get("INCHM_REQUIRE_MPI"):
        raise RuntimeError(f"the MPI build {cr.mpi_binary()} or mpirun is missing (scripts/setup builds it)")
    pytest.skip("no MPI build (build-mpi/bin/inchm) or no mpirun", allow_module_level=True)

VERIFICATION = Path(__file__).resolve().parent.parent
VALIDATION = VERIFICATION.parent / "validation"

# (label, scene, steps): one scene per class of the V&V suite.
SCENES = [
    ("sod", VERIFICATION / "sod/sod_x.toml", 150),                              # planar gas, shock tube
    ("noh_cylindrical", VERIFICATION / "noh/noh_cylindrical.toml", 100),        # axisymmetric gas, shock smoothing
    ("closed_box", VERIFICATION / "conservation/closed_box.toml", 100),         # walls, conservation ledger
    ("taylor_copper", VALIDATION / "taylor_bar/taylor_copper.toml", 60),        # strength, hardening
    ("pulled_separated", VERIFICATION / "fracture/pulled_separated.toml", 100), # fracture, fragments, fields
    ("bar_rebound", VERIFICATION / "contact/bar_rebound.toml", 100),            # contact of two bodies
    ("elastic_mms", VERIFICATION / "elastic_mms/elastic_mms.toml", 60),         # body force (manufactured)
    ("efp", VALIDATION / "efp/efp_4.0.toml", 25),                               # the EFP with its monitor
    ("detonation", VERIFICATION / "detonation/planar_gamma3.toml", 300),        # programmed burn, release
]


# Scenes whose grid is large beside the halo margin: the largest rank's window must be well under
# the whole grid (measured when the windows came: EFP 0.30, Taylor 0.19, Sod 0.65, the halo
# margin and slack being a larger part of a small grid; the bound leaves room for the blocks and
# windows to move, not for a grid stored whole).
WINDOWED = {"efp": 0.6, "taylor_copper": 0.75, "sod": 0.75}


def _compare(label, scene, steps, ranks, work: Path, sets=()):
    sets = [f"run.max_steps={steps}", *sets]
    s_out, m_out = work / "serial", work / f"np{ranks}"
    rs = cr.run_serial(scene, s_out, 1, sets)
    assert rs.returncode == 0, rs.stderr[-3000:]
    rm = cr.run_mpi(scene, m_out, ranks, 1, sets)
    assert rm.returncode == 0, rm.stderr[-3000:]
    d = cr.field_differences(cr.last_snapshot_path(s_out), cr.last_snapshot_path(m_out))
    t = cr.totals_difference(s_out, m_out)
    assert d["same_ids"], "the MPI run's particles are not the serial run's"
    assert t["steps"][0] == t["steps"][1]
    worst = max(d["fields"].values())
    field = max(d["fields"], key=d["fields"].get)
    metrics_worst, mismatched = cr.metrics_difference(s_out, m_out)
    assert not mismatched, f"monitor metrics differ in kind: {mismatched}"
    assert metrics_worst <= AGREEMENT_GATE, f"monitor metrics differ by {metrics_worst:.2e}"
    return worst, field, t, cr.summary(m_out)


@pytest.mark.parametrize("label,scene,steps", SCENES, ids=[s[0] for s in SCENES])
def test_two_ranks_agree_with_serial(label, scene, steps, tmp_path):
    worst, field, t, summary = _compare(label, scene, steps, 2, tmp_path)
    CASE.metric(f"{label}_np2_difference", worst, "1",
                f"largest difference of a particle field ({field}) from serial after {steps} steps, 2 ranks")
    assert CASE.gate(f"{label}_np2_agrees", worst, "<=", AGREEMENT_GATE,
                     f"{label}: 2 ranks against serial, worst field {field}")
    energy = abs(t["energy_error_rel"][1] - t["energy_error_rel"][0])
    assert CASE.gate(f"{label}_np2_energy", energy, "<=", ENERGY_GATE,
                     f"{label}: the energy balance of 2 ranks against serial's")
    assert summary["ranks"] == 2 and summary["decomposition"]["ranks"] == 2
    assert sum(summary["decomposition"]["particles_per_rank"]) == summary["particles"]
    # Each rank stores its window of the grid only (grid/grid.hpp, Grid::window).
    nodes = summary["decomposition"]["grid_nodes_per_rank"]
    share = max(nodes) / summary["decomposition"]["grid_nodes_whole"]
    CASE.metric(f"{label}_np2_grid_share", share, "1",
                f"{label}: the most grid nodes a rank stores, over the whole grid's, 2 ranks")
    if label in WINDOWED:
        assert CASE.gate(f"{label}_np2_grid_divided", share, "<=", WINDOWED[label],
                         f"{label}: the largest rank's grid window against the whole grid")


@pytest.mark.parametrize("label,scene,steps", [SCENES[0], SCENES[4], SCENES[5]],
                         ids=[SCENES[0][0], SCENES[4][0], SCENES[5][0]])
def test_four_oversubscribed_ranks_agree_with_serial(label, scene, steps, tmp_path):
    worst, field, _, summary = _compare(label, scene, steps, 4, tmp_path)
    CASE.metric(f"{label}_np4_difference", worst, "1",
                f"largest difference of a particle field ({field}) from serial after {steps} steps, 4 ranks")
    assert CASE.gate(f"{label}_np4_agrees", worst, "<=", AGREEMENT_GATE, f"{label}: 4 ranks against serial")
    assert summary["decomposition"]["ranks"] == 4


@pytest.mark.parametrize("label,scene,steps", [SCENES[0], SCENES[3]], ids=[SCENES[0][0], SCENES[3][0]])
def test_two_ranks_of_two_threads_agree_with_serial_on_two_threads(label, scene, steps, tmp_path):
    """OpenMP inside each rank: 2 ranks x 2 threads against the serial run on 2 threads (the grid
    window changes the node loops' thread partition, not their sums' bits beyond round-off)."""
    sets = [f"run.max_steps={steps}"]
    s_out, m_out = tmp_path / "serial_t2", tmp_path / "np2_t2"
    rs = cr.run_serial(scene, s_out, 2, sets)
    assert rs.returncode == 0, rs.stderr[-3000:]
    rm = cr.run_mpi(scene, m_out, 2, 2, sets)
    assert rm.returncode == 0, rm.stderr[-3000:]
    d = cr.field_differences(cr.last_snapshot_path(s_out), cr.last_snapshot_path(m_out))
    assert d["same_ids"]
    worst = max(d["fields"].values())
    CASE.metric(f"{label}_np2_t2_difference", worst, "1", f"{label}: 2 ranks x 2 threads against serial 2 threads")
    assert CASE.gate(f"{label}_np2_t2_agrees", worst, "<=", AGREEMENT_GATE, f"{label}: 2 ranks x 2 threads")


def _fragment_rows(out: Path) -> list:
    """fragments.csv's rows: (time, fragment, material, particles, failed, dust) exactly, and the mass."""
    with open(Path(out) / "fragments.csv") as f:
        return [((r["time_us"], r["fragment"], r["material"], r["particles"], r["failed"], r["dust"]),
                 float(r["mass_g"])) for r in csv.DictReader(f)]


# Whole fracture runs whose pieces span the ranks' blocks (the pulled bar's two halves cover two
# blocks each on 4 ranks; the coarse EFP's plate and channel cover all three): the search across
# ranks (fracture/fragments_across_ranks.hpp) must give the serial pieces, labels and colours.
# A piece cut at a block edge would put its two parts on different fields (they share nodes):
# the velocity-field dataset and every field after it would differ from serial.
FRACTURE_RUNS = [
    ("pulled_separated", VERIFICATION / "fracture/pulled_separated.toml", 4, []),
    ("efp_coarse", VALIDATION / "efp/efp_4.0.toml", 3, ['grid.cell="0.1 cm"', 'run.end_time="50 us"']),
]


@pytest.mark.parametrize("label,scene,ranks,sets", FRACTURE_RUNS, ids=[r[0] for r in FRACTURE_RUNS])
def test_fragments_across_ranks_are_the_serial_pieces(label, scene, ranks, sets, tmp_path):
    s_out, m_out = tmp_path / "serial", tmp_path / f"np{ranks}"
    rs = cr.run_serial(scene, s_out, 1, sets)
    assert rs.returncode == 0, rs.stderr[-3000:]
    rm = cr.run_mpi(scene, m_out, ranks, 1, sets)
    assert rm.returncode == 0, rm.stderr[-3000:]
    serial, mpi = cr.summary(s_out), cr.summary(m_out)
    assert serial["steps"] == mpi["steps"]
    for term in ("separation_fragments", "separation_searches", "separation_shared"):
        assert mpi["ledger"][term] == serial["ledger"][term], term
    assert serial["ledger"]["separation_fragments"] >= 2, "the run must break into pieces to test their search"
    d = cr.field_differences(cr.last_snapshot_path(s_out), cr.last_snapshot_path(m_out))
    assert d["same_ids"]
    worst = max(d["fields"].values())
    CASE.metric(f"{label}_np{ranks}_fragments_difference", worst, "1",
                f"{label}: whole fracture run on {ranks} ranks, largest field difference from serial")
    assert CASE.gate(f"{label}_np{ranks}_fragments_agree", worst, "<=", AGREEMENT_GATE,
                     f"{label}: the pieces found across {ranks} ranks, fields against serial")
    metrics_worst, mismatched = cr.metrics_difference(s_out, m_out)
    assert not mismatched and metrics_worst <= AGREEMENT_GATE, (metrics_worst, mismatched)
    if (s_out / "fragments.csv").exists():
        a, b = _fragment_rows(s_out), _fragment_rows(m_out)
        assert [k for k, _ in a] == [k for k, _ in b], "the monitor's fragments differ from serial"
        assert all(abs(x - y) <= AGREEMENT_GATE * max(abs(x), 1e-30) for (_, x), (_, y) in zip(a, b))


def _datasets_equal(a: Path, b: Path) -> bool:
    A, B = read_snapshot(a), read_snapshot(b)
    skip = ("time", "attrs", "path")  # the reader's additions
    keys = [k for k in A if k not in skip]
    return set(keys) == {k for k in B if k not in skip} and all(
        np.array_equal(np.asarray(A[k]), np.asarray(B[k])) for k in keys)


def test_repeats_bit_for_bit(tmp_path):
    scene = VERIFICATION / "fracture/pulled_separated.toml"
    sets = ["run.max_steps=100"]
    for k in ("a", "b"):
        r = cr.run_mpi(scene, tmp_path / k, 2, 1, sets)
        assert r.returncode == 0, r.stderr[-3000:]
    assert _datasets_equal(cr.last_snapshot_path(tmp_path / "a"), cr.last_snapshot_path(tmp_path / "b"))


def test_restarts_across_rank_counts(tmp_path):
    """Serial 80 steps against: 2 ranks 40 steps then serial 40 from their dump, and serial 40
    then 3 ranks 40 (a restart on several ranks reads its block's particles only)."""
    scene = VERIFICATION / "fracture/pulled_separated.toml"
    whole = tmp_path / "whole"
    assert cr.run_serial(scene, whole, 1, ["run.max_steps=80"]).returncode == 0
    first_mpi, first_serial = tmp_path / "first_np2", tmp_path / "first_serial"
    assert cr.run_mpi(scene, first_mpi, 2, 1, ["run.max_steps=40"]).returncode == 0
    assert cr.run_serial(scene, first_serial, 1, ["run.max_steps=40"]).returncode == 0
    then_serial, then_mpi = tmp_path / "then_serial", tmp_path / "then_np3"
    r = cr.run_serial(scene, then_serial, 1, ["run.max_steps=40"],
                      ["--restart", str(cr.last_snapshot_path(first_mpi))])
    assert r.returncode == 0, r.stderr[-3000:]
    r = cr.run_mpi(scene, then_mpi, 3, 1, ["run.max_steps=40"], ["--restart", str(cr.last_snapshot_path(first_serial))])
    assert r.returncode == 0, r.stderr[-3000:]
    for label, out in (("np2_then_serial", then_serial), ("serial_then_np3", then_mpi)):
        d = cr.field_differences(cr.last_snapshot_path(whole), cr.last_snapshot_path(out))
        assert d["same_ids"]
        worst = max(d["fields"].values())
        CASE.metric(f"restart_{label}_difference", worst, "1", f"restart {label} against 80 serial steps")
        assert CASE.gate(f"restart_{label}_agrees", worst, "<=", AGREEMENT_GATE, f"restart {label}")
        assert cr.summary(out)["steps"] == 80


def test_an_initial_state_read_by_block_agrees_with_serial(tmp_path):
    """--initial-state on 2 ranks: each reads its block's rows of the dump (the rest only for the
    checks and the checksum); 40 steps from it against serial from the same dump."""
    scene = VERIFICATION / "sod/sod_x.toml"
    first = tmp_path / "first"
    assert cr.run_serial(scene, first, 1, ["run.max_steps=30"]).returncode == 0
    dump = ["--initial-state", str(cr.last_snapshot_path(first))]
    serial, mpi = tmp_path / "serial", tmp_path / "np2"
    assert cr.run_serial(scene, serial, 1, ["run.max_steps=40"], dump).returncode == 0
    r = cr.run_mpi(scene, mpi, 2, 1, ["run.max_steps=40"], dump)
    assert r.returncode == 0, r.stderr[-3000:]
    d = cr.field_differences(cr.last_snapshot_path(serial), cr.last_snapshot_path(mpi))
    assert d["same_ids"]
    worst = max(d["fields"].values())
    CASE.metric("initial_state_np2_difference", worst, "1", "an initial state read by block, 2 ranks, 40 steps")
    assert CASE.gate("initial_state_np2_agrees", worst, "<=", AGREEMENT_GATE, "initial state read by block")
    assert min(cr.summary(mpi)["decomposition"]["particles_per_rank"]) > 0


def test_a_bad_particle_in_one_block_is_bad_input_on_every_rank(tmp_path):
    """A dump read by block: the rank whose block holds the bad particle finds it; every rank
    stops with exit 2, and the error (naming the dump's row) is said once."""
    import h5py
    scene = VERIFICATION / "sod/sod_x.toml"
    first = tmp_path / "first"
    assert cr.run_serial(scene, first, 1, ["run.max_steps=10"]).returncode == 0
    bad = tmp_path / "bad.h5"
    shutil.copy(cr.last_snapshot_path(first), bad)
    with h5py.File(bad, "r+") as f:
        del f.attrs["checksum"]  # an edited dump, as another tool would leave it
        x = f["position"][:, 0]
        row = int(np.argmax(x))  # in the last block along x
        mass = f["mass"][...]
        mass[row] = -1.0
        f["mass"][...] = mass
    r = cr.run_mpi(scene, tmp_path / "out", 2, 1, [], ["--initial-state", str(bad)])
    assert r.returncode == 2, r.stderr[-3000:]
    message = f"particle {row} has a non-positive mass"
    assert r.stderr.count(message) == 1, r.stderr


def test_a_spherical_grid_on_two_ranks_is_bad_input_said_once(tmp_path):
    """The spherical grid (M9) runs on one rank: on two, every rank stops with exit 2 before
    writing anything, and the error is said once."""
    scene = VERIFICATION / "spherical_grid/noh_spherical_grid.toml"
    r = cr.run_mpi(scene, tmp_path / "out", 2, 1, ["run.max_steps=5"])
    assert r.returncode == 2, r.stderr[-3000:]
    assert r.stderr.count("a spherical grid (grid.geometry = \"spherical\") runs on one rank") == 1, r.stderr
    assert not (tmp_path / "out" / "summary.json").exists()


def test_the_ranks_write_one_snapshot_whose_checksum_guards_it(tmp_path):
    """With parallel HDF5 every rank writes its rows of one file (format version 3, a checksum
    combined over the ranks): the file reads back verified, in id order, and a value changed in
    it afterwards is refused on a restart."""
    import h5py
    scene = VERIFICATION / "sod/sod_x.toml"
    out = tmp_path / "np2"
    assert cr.run_mpi(scene, out, 2, 1, ["run.max_steps=20"]).returncode == 0
    dump = cr.last_snapshot_path(out)
    with h5py.File(dump, "r") as f:
        version, checksum, ids = int(f.attrs["format_version"]), f.attrs["checksum"], f["id"][...]
    if isinstance(checksum, bytes):
        checksum = checksum.decode()
    assert np.all(np.diff(ids) > 0), "the rows are not in id order"
    if version == 2:  # scripts/setup installs libhdf5-openmpi-dev: CI requires the parallel writer
        assert not os.environ.get("INCHM_REQUIRE_MPI"), "the MPI build has no parallel HDF5 (libhdf5-openmpi-dev)"
        pytest.skip("this MPI build has no parallel HDF5: the root wrote the file")
    assert version == 3 and checksum.startswith("v3:")
    again = tmp_path / "again"
    r = cr.run_serial(scene, again, 1, ["run.max_steps=25"], ["--restart", str(dump)])
    assert r.returncode == 0, r.stderr[-3000:]
    changed = tmp_path / "changed.h5"
    shutil.copy(dump, changed)
    with h5py.File(changed, "r+") as f:
        d = f["density"][...]
        d[len(d) // 3] = np.nextafter(d[len(d) // 3], np.inf)
        f["density"][...] = d
    r = cr.run_serial(scene, tmp_path / "refused", 1, ["run.max_steps=25"], ["--restart", str(changed)])
    assert r.returncode == 2 and "checksum mismatch" in r.stderr, r.stderr[-3000:]


@pytest.mark.parametrize("scene,steps", [(VERIFICATION / "conservation/closed_box.toml", 60),
                                         (VERIFICATION / "noh/noh_cylindrical.toml", 40)],
                         ids=["closed_box", "noh_cylindrical"])
def test_the_volume_audit_finds_the_serial_median_on_three_ranks(scene, steps, tmp_path):
    """Each rank sums its cells and the ring around them (no whole-grid sums): the median fill of
    the last audit on 3 ranks equals the serial one to round-off (the cell sums' order)."""
    serial, mpi = tmp_path / "serial", tmp_path / "np3"
    assert cr.run_serial(scene, serial, 1, [f"run.max_steps={steps}"]).returncode == 0
    r = cr.run_mpi(scene, mpi, 3, 1, [f"run.max_steps={steps}"])
    assert r.returncode == 0, r.stderr[-3000:]
    a, b = cr.summary(serial)["ledger"], cr.summary(mpi)["ledger"]
    assert a["volume_fill_start"] > 0 and a["volume_fill"] != a["volume_fill_start"], "the audit did not run"
    for key in ("volume_fill", "volume_fill_start"):
        difference = abs(b[key] - a[key]) / a[key]
        CASE.metric(f"{scene.stem}_np3_{key}_difference", difference, "1", f"{key}: 3 ranks against serial")
        assert CASE.gate(f"{scene.stem}_np3_{key}_agrees", difference, "<=", 1e-12, f"{scene.stem}: {key} on 3 ranks")


def test_a_failure_stops_every_rank_with_a_dump(tmp_path):
    """A numerical failure (here the step budget: the run cannot finish) ends every rank with exit
    3, one message, the failure dump of every particle and summary.json status "failed"."""
    out = tmp_path / "fail"
    r = cr.run_mpi(VERIFICATION / "sod/sod_x.toml", out, 2, 1, ["run.step_budget=10"])
    assert r.returncode == 3, r.stderr[-3000:]
    assert r.stderr.count("numerical failure") == 1, r.stderr
    s = cr.summary(out)
    assert s["status"] == "failed"
    dumps = list((out / "fields").glob("failure_*.h5"))
    assert len(dumps) == 1
    assert len(read_snapshot(dumps[0])["id"]) == s["particles"]


def test_bad_input_says_so_once(tmp_path):
    r = cr.run_mpi(VERIFICATION / "bad_input/unknown_key.toml", tmp_path / "bad", 2, 1)
    assert r.returncode == 2, r.stderr[-3000:]
    assert r.stderr.count("unknown_key.toml") >= 1
    first = r.stderr.strip().splitlines()[0]
    assert r.stderr.count(first) == 1, "every rank printed the error"
