"""The option on MPI ranks: a cell's particles can sit on two ranks, and the closure's cell sums
(node-indexed) are completed by the halo sums of every other scatter. Serial against 2 ranks
(1 thread each), particles matched by id (verification/mpi/compare_ranks.py): the fields to
round-off, the same energy balance, the same count of mixed cells.

Needs build-mpi/bin/inchm and mpirun; without them the tests skip, unless $INCHM_REQUIRE_MPI is set.
Measured (2026-12-24): the disc box (1000 steps, 67 905 mixed cell-steps, the disc crossing the
rank edge) worst field 1.4e-11; water/air (285 steps) 2.8e-11; two-gamma tube 2.2e-13; the mixed
cell counts equal.
"""

import os
import shutil

import pytest

from verification.inchm_io import VERIFICATION_DIR
from verification.mpi import compare_ranks as cr
from verification.vv import record

pytestmark = pytest.mark.quick
CASE = record.case("mixed_cells")

if not (cr.mpi_binary().is_file() and shutil.which("mpirun")):
    if os.environ.get("INCHM_REQUIRE_MPI"):
        raise RuntimeError(f"the MPI build {cr.mpi_binary()} or mpirun is missing (scripts/setup builds it)")
    pytest.skip("no MPI build (build-mpi/bin/inchm) or no mpirun", allow_module_level=True)

AGREEMENT_GATE = 1e-9  # as verification/mpi
SCENES = [("disc_box", "mixed_cells/disc_box.toml", 400), ("water_air", "mixed_cells/water_air.toml", 285)]


@pytest.mark.parametrize("label,scene,steps", SCENES, ids=[s[0] for s in SCENES])
def test_two_ranks_agree_with_serial(label, scene, steps, tmp_path):
    sets = ["mixed_cells.method=concentrations", f"run.max_steps={steps}"]
    s_out, m_out = tmp_path / "serial", tmp_path / "np2"
    rs = cr.run_serial(VERIFICATION_DIR / scene, s_out, 1, sets)
    assert rs.returncode == 0, rs.stderr[-3000:]
    rm = cr.run_mpi(VERIFICATION_DIR / scene, m_out, 2, 1, sets)
    assert rm.returncode == 0, rm.stderr[-3000:]
    d = cr.field_differences(cr.last_snapshot_path(s_out), cr.last_snapshot_path(m_out))
    t = cr.totals_difference(s_out, m_out)
    assert d["same_ids"]
    assert t["steps"][0] == t["steps"][1]
    worst = max(d["fields"].values())
    field = max(d["fields"], key=d["fields"].get)
    serial, ranks = cr.summary(s_out), cr.summary(m_out)
    assert ranks["ranks"] == 2
    ok = [CASE.gate(f"{label} on, 2 ranks: worst field difference from serial", worst, "<=", AGREEMENT_GATE,
                    f"worst field {field}"),
          CASE.gate(f"{label} on, 2 ranks: energy balance against serial's",
                    abs(t["energy_error_rel"][1] - t["energy_error_rel"][0]), "<=", 1e-12, "round-off"),
          CASE.gate(f"{label} on, 2 ranks: mixed cell-steps - serial's",
                    abs(ranks["ledger"]["mixed_cell_steps"] - serial["ledger"]["mixed_cell_steps"]), "<=", 0,
                    "every cell counted once, the same cells mixed")]
    assert serial["ledger"]["mixed_cell_steps"] > 0
    assert all(ok), (worst, field, t)
