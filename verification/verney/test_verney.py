"""Verney collapse of an elastic-plastic cylindrical shell: the smallest inner radius against
the rigid-plastic energy balance (verification/exact/verney.py). See README.md."""

import numpy as np
import pytest

from verification.exact.verney import VerneyCylinder
from verification.inchm_io import read_history, read_summary
from verification.verney import collapse
from verification.vv import record

CASE = record.case("verney")
EXACT = VerneyCylinder(rho=7.85, yield_stress=0.007, inner_radius=collapse.R_IN,
                       outer_radius=collapse.R_OUT, inner_velocity=collapse.V_IN)
# |r_min / r_exact - 1|: the exact answer neglects the elastic energy and compressibility
# (a few 0.1 %); the gate allows 3 % (measured at the quick grids: see README).
RADIUS_TOL = 0.03
QUICK, FULL = (0.1, 0.05), (0.1, 0.05, 0.025)
_results = {}


def _run(tmp_path_factory, cell):
    if cell not in _results:
        out, radii = collapse.run(tmp_path_factory.mktemp(f"verney_{cell}"), cell)
        _results[cell] = (out, radii)
    return _results[cell]


def _check(tmp_path_factory, cells, tier):
    r_exact = EXACT.final_inner_radius()
    errs, wall, ok = [], [], []
    for cell in cells:
        out, radii = _run(tmp_path_factory, cell)
        summary, hist = read_summary(out), read_history(out)
        r_min = min(r for _, r in radii)
        err = r_min / r_exact - 1.0
        print(f"verney cell {cell}: r_min {r_min:.5f} (exact {r_exact:.5f}, {100 * err:+.2f} %), "
              f"{summary['steps']} steps, floors {summary['ledger']['energy_floor_count']}")
        CASE.metric(f"r_min_{cell}", r_min, unit="cm", rtol=1e-6,
                    doc=f"smallest inner radius, cell {cell} cm")
        ok.append(CASE.gate(f"|r_min / r_exact - 1| at cell {cell}", abs(err), "<=", RADIUS_TOL,
                            "rigid-plastic energy balance (elastic energy neglected)"))
        imbalance = float(np.max(np.abs(hist["energy_imbalance"]))) / abs(hist["total_energy"][0])
        ok.append(CASE.gate(f"ledger balance at cell {cell}", imbalance, "<=", 1e-10,
                            "total energy + ledger constant (open sides)"))
        ok.append(CASE.gate(f"mass error at cell {cell}", abs(summary["mass_error_rel"]), "<=", 0.0,
                            "mass exact"))
        CASE.metric(f"energy_floor_count_{cell}", summary["ledger"]["energy_floor_count"],
                    doc="internal-energy floors applied (counted, booked)")
        errs.append(abs(err))
        wall.append(summary["wall_seconds"])
        t, r = zip(*radii)
        CASE.profile(f"inner_radius_{cell}", t, r, np.full(len(t), r_exact), "time [us]",
                     "inner radius [cm] (exact: final)")
    CASE.series(f"convergence_{tier}", list(cells), errs, "cell size [cm]", "|r_min / r_exact - 1|",
                "convergence", label="collapse radius")
    CASE.series(f"work_precision_{tier}", wall, errs, "solver wall seconds",
                "|r_min / r_exact - 1|", "work_precision", label="collapse radius")
    assert all(ok)


@pytest.mark.quick
def test_collapse_radius(tmp_path_factory):
    _check(tmp_path_factory, QUICK, "quick")


@pytest.mark.full
def test_collapse_radius_full(tmp_path_factory):
    _check(tmp_path_factory, FULL, "full")


def test_baseline():
    record.check_baseline("verney")
