"""Taylor bar on a rigid wall: final length against the experiments of the paper's tables 1
(steel, 6 velocities) and 2 (copper, 4 velocities); see README.md.

Scenes: taylor_steel.toml / taylor_copper.toml (axisymmetric, 10 cm x 2 cm bar touching the
free-slip wall x = 0, two grooves at the spec's default placement, the paper's constants,
ideal elastoplastic + Mie-Grueneisen). The rod_impact monitor measures the rod and ends the run
once it is at rest or has left the wall (criterion in solver/monitors/rod_impact.cpp; the final
length is the time average over one period of the elastic ringing after arrest, at least 20 us,
gated to have closed). Only the velocity and
the grid change from run to run; the material constants are never tuned.

Tiers
- quick: every row at cell 0.1 cm (2 x 2 particles per cell), a 0.2/0.1/0.05 ladder for one
  steel and one copper row, and the groove sensitivities at 0.1 cm. The coarse grid cannot
  promise the paper's 1 %: it is gated at a bound stated from its measured errors (QUICK_BOUND)
  and on converging (the ladder's differences shrink).
- full: every row at the paper's grid 0.02 cm, 4 particles per cell, gated at 1 % of the
  experiment; every row also at 0.08 and 0.04 for the grid study (Roache's GCI); groove
  sensitivities at 0.04 cm.

Reuse of finished run folders (report regeneration after the full tier has run once):
with INCHM_TAYLOR_REUSE=1 a run whose folder under $INCHM_VV_OUT already holds an "ok"
summary.json made with exactly this run's overrides is read instead of rerun; the test output
says which. The binary revision is recorded either way (metric runs, README). With
INCHM_TAYLOR_REUSE=only, full-tier runs without a finished folder are not started: the rows
that exist are checked and gated, and a test that lacks rows ends as an expected failure that
names them ("not run"), never as a pass.
"""

from __future__ import annotations

import math
import os
from pathlib import Path

import numpy as np
import pytest

from verification import runs
from verification.inchm_io import inchm_results, read_history, read_summary
from verification.mms.mms import gci
from verification.vv import record

CASE = record.case("taylor_bar")
HERE = Path(__file__).resolve().parent
SCENES = {"steel": HERE / "taylor_steel.toml", "copper": HERE / "taylor_copper.toml"}

# (v0 km/s, experiment L_k cm, the paper's INCH-M L_k cm): ../shared/spec/INCHM.md, tables 1, 2.
ROWS = {
    "steel": [(0.120, 9.35, 9.37), (0.140, 9.1, 9.13), (0.170, 8.8, 8.83), (0.185, 8.7, 8.64),
              (0.235, 8.0, 7.94), (0.310, 7.0, 6.91)],
    "copper": [(0.110, 9.0, 9.0), (0.158, 8.2, 8.17), (0.205, 7.2, 7.21), (0.250, 6.2, 6.21)],
}
# The velocities of the paper's figures 2 (steel) and 3 (copper): final shapes drawn.
FIGURES = {"steel": (0.120, 0.170, 0.235, 0.310), "copper": (0.110, 0.158, 0.205, 0.250)}

QUICK_CELL, FULL_CELL = 0.1, 0.02
QUICK_LADDER, FULL_LADDER = (0.2, 0.1, 0.05), (0.08, 0.04, 0.02)
QUICK_LADDER_ROWS = (("steel", 0.120), ("copper", 0.205))
SENSITIVITY_CELL = {"quick": 0.1, "full": 0.04}
SENSITIVITY_ROWS = {"quick": (("steel", 0.120), ("copper", 0.205)),
                    "full": (("steel", 0.120), ("steel", 0.310), ("copper", 0.110), ("copper", 0.250))}
# Alternative groove placement (stated in README): the default mirrored, i.e. the grooves
# nearer the impact end, first groove's near edge 0.5 cm from the impact face, then a 0.5 cm
# land: grooves over 0.5-1.0 cm and 1.5-2.0 cm from the wall (inside the plastic zone).
# Wall friction (the spec's default and our scenes: free slip; the paper says only "rigid wall"):
# Coulomb coefficients 0.1 and 0.3 and a sticking wall (mu = 10: the Coulomb limit never binds
# there; mu = 100 moved steel 0.310 at 0.1 cm by 3e-4 cm), to show how much the wall condition
# moves each row. The quick tier runs every row, so the report shows whether any one wall
# condition meets 1 % on all of them. A study of the boundary condition, never used to tune a row.
FRICTION_ROWS = {"quick": tuple((m, v) for m, rows in ROWS.items() for v, _, _ in rows),
                 "full": (("steel", 0.310), ("copper", 0.250))}
FRICTION_VARIANTS = ("friction0.1", "friction0.3", "stick")
VARIANTS = {
    "": [],
    "friction0.1": ["boundaries.x_min_friction=0.1"],
    "friction0.3": ["boundaries.x_min_friction=0.3"],
    "stick": ["boundaries.x_min_friction=10"],
    "plain": ["bodies.0.shape.subtract=[]"],
    "altgroove": ["bodies.0.shape.subtract.0.x_min=0.5", "bodies.0.shape.subtract.0.x_max=1.0",
                  "bodies.0.shape.subtract.1.x_min=1.5", "bodies.0.shape.subtract.1.x_max=2.0"],
}

# Validation target of the issue at the paper's resolution: |L / L_exp - 1| <= 1 % per row.
FULL_BOUND = 0.01
# Quick tier (cell 0.1 cm, 5 cells across the radius, 10 across the bar): measured at rev.
# af6d6f9 + the solids work in the tree (binary of 03:31 UTC, 2026-12-14): |error| 0.03-0.97 %
# on nine rows, steel 0.310 km/s -3.13 % (the largest deformation: face radius 2.5 cm, peak
# plastic strain 4.1). Gate 4 %: the worst coarse row plus ~0.9 points, what this grid can
# promise; not the validation claim (that is FULL_BOUND at the paper's 0.02 cm). The baselines
# (rtol 1e-6) catch any change of the coarse results.
QUICK_BOUND = 0.04
# Energy balance of this open problem (outflow sides, wall): |E(t) - E(0) - ledger| / E0.
LEDGER_BOUND = 1e-10


def tag(material, v0, cell, variant=""):
    return f"{material}_{round(1000 * v0):03d}_h{cell:g}" + (f"_{variant}" if variant else "")


def run_name(material, v0, cell, variant=""):
    return "taylor_" + tag(material, v0, cell, variant)


def sets_for(v0, cell, variant=""):
    # The scenes' own grid is the paper's (FULL_CELL): no override then.
    grid = [] if cell == FULL_CELL else [f"grid.cell={cell!r}"]
    return grid + [f'bodies.0.velocity=["{-v0:g} km/s", "0 km/s"]'] + VARIANTS[variant]


# -- the runs -----------------------------------------------------------------------------------
_declared = {}   # name -> (scene, sets, tier)
_reused = {}     # name -> runs.Run read from an existing folder


def _reusable(name, sets):
    """A finished folder of this run (INCHM_TAYLOR_REUSE=1): same overrides, status ok."""
    base = os.environ.get("INCHM_VV_OUT")
    if os.environ.get("INCHM_TAYLOR_REUSE") not in ("1", "only") or not base:
        return None
    return runs.finished_run(name, Path(base) / name, sets)


def declare(material, v0, cell, variant, tier):
    name = run_name(material, v0, cell, variant)
    if name in _declared:
        # A run both tiers use belongs to the cheaper one.
        if tier == "quick" and _declared[name][2] == "full":
            _declared[name] = (SCENES[material], sets_for(v0, cell, variant), "quick")
        return
    _declared[name] = (SCENES[material], sets_for(v0, cell, variant), tier)


# In the order the runs should start: a full-tier session that is cut short has the paper's
# grid rows first.
for _m, _rows in ROWS.items():
    for _v, _, _ in _rows:
        declare(_m, _v, QUICK_CELL, "", "quick")
for _m, _v in QUICK_LADDER_ROWS:
    for _h in QUICK_LADDER:
        declare(_m, _v, _h, "", "quick")
for _h in FULL_LADDER[::-1]:
    for _m, _rows in ROWS.items():
        for _v, _, _ in _rows:
            declare(_m, _v, _h, "", "full")
for _tier, _list in SENSITIVITY_ROWS.items():
    for _m, _v in _list:
        for _var in ("", "plain", "altgroove"):
            declare(_m, _v, SENSITIVITY_CELL[_tier], _var, _tier)
for _tier, _list in FRICTION_ROWS.items():
    for _m, _v in _list:
        for _var in ("",) + FRICTION_VARIANTS:
            declare(_m, _v, SENSITIVITY_CELL[_tier], _var, _tier)
_not_run = set()  # full-tier runs left out under INCHM_TAYLOR_REUSE=only
for _name, (_scene, _sets, _tier) in _declared.items():
    _run = _reusable(_name, _sets)
    if _run is not None:
        _reused[_name] = _run
    elif _tier == "full" and os.environ.get("INCHM_TAYLOR_REUSE") == "only":
        _not_run.add(_name)
    else:
        # 0.02 cm: ~1e5 particles, ~1.2e4 steps: 10-15 min on one loaded core.
        runs.register(_name, _scene, sets=_sets, tier=_tier,
                      timeout=900.0 if _tier == "quick" else 7200.0)


def available(material, v0, cell, variant=""):
    return run_name(material, v0, cell, variant) not in _not_run


def get(material, v0, cell, variant=""):
    name = run_name(material, v0, cell, variant)
    if name in _reused:
        print(f"taylor: {name}: reused the finished folder {_reused[name].out}")
        return _reused[name]
    return runs.get(name).check_ok()


# -- measurements -------------------------------------------------------------------------------
_cache = {}


def measure(material, v0, cell, variant=""):
    """The monitor's numbers and the ledger of one run (cached per session)."""
    key = (material, v0, cell, variant)
    if key in _cache:
        return _cache[key]
    run = get(material, v0, cell, variant)
    summary, hist = read_summary(run.out), read_history(run.out)
    m = summary["metrics"]["taylor"]
    e0 = abs(hist["total_energy"][0])
    table = inchm_results.Run(run.out).table("rod_profile.csv")
    prof = np.column_stack([table["height_cm"], table["radius_cm"]])
    res = {
        "run": run, "summary": summary, "monitor": m,
        "length": m["final_length_cm"],
        "imbalance": float(np.max(np.abs(hist["energy_imbalance"]))) / e0,
        "mass_drift": float(np.max(np.abs(hist["mass"] - hist["mass"][0]))) / hist["mass"][0],
        "floor_fraction": summary["ledger"]["energy_floor_added"] / e0,
        "floor_count": summary["ledger"]["energy_floor_count"],
        "profile": prof.reshape(-1, 2),
    }
    _cache[key] = res
    CASE.run_info(run)
    return res


def experiment(material, v0):
    for v, exp, paper in ROWS[material]:
        if math.isclose(v, v0):
            return exp, paper
    raise KeyError((material, v0))


def check_row(material, v0, cell, bound, why):
    """Record one row (metrics, conservation gates, stop criterion, the error against the
    experiment against `bound`); the list of gate results."""
    r = measure(material, v0, cell)
    m, t = r["monitor"], tag(material, v0, cell)
    exp, paper = experiment(material, v0)
    err = r["length"] / exp - 1.0
    print(f"taylor {t}: L {r['length']:.4f} cm (experiment {exp}, paper {paper}), error "
          f"{100 * err:+.2f} %, face radius {m['final_face_radius_cm']:.4f} cm, arrest "
          f"{m['time_of_arrest_us']:.1f} us, peak plastic strain {m.get('peak_plastic_strain', -1):.3f}, "
          f"stop: {m['stop_reason']}; {r['summary']['steps']} steps, {r['summary']['particles']} "
          f"particles, {r['summary']['wall_seconds']:.1f} s; ledger {r['imbalance']:.2e}, floors "
          f"{r['floor_count']} adding {r['floor_fraction']:.2e} E0")
    CASE.metric(f"final_length_{t}", r["length"], "cm", rtol=1e-6,
                doc=f"{material} {v0} km/s, cell {cell} cm: final length (average over one ringing period after arrest)")
    CASE.metric(f"error_pct_{t}", 100 * err, "%", doc=f"L / L_exp - 1, experiment {exp} cm")
    CASE.metric(f"paper_error_pct_{t}", 100 * (paper / exp - 1), "%", doc=f"the paper's INCH-M {paper} cm vs experiment")
    CASE.metric(f"length_ringing_{t}", m["final_length_window_max_cm"] - m["final_length_window_min_cm"], "cm",
                doc="max - min of the length over the averaging window (elastic ringing)")
    CASE.metric(f"face_radius_{t}", m["final_face_radius_cm"], "cm", doc="final impact-face radius")
    CASE.metric(f"arrest_time_{t}", m["time_of_arrest_us"], "us", doc="momentum towards the wall no longer positive")
    CASE.metric(f"peak_plastic_strain_{t}", m.get("peak_plastic_strain", float("nan")),
                doc="largest equivalent plastic strain at the end (the corner of the impact face at the axis)")
    if "peak_plastic_strain_at_stop" in m:  # binaries before it have the end value only
        CASE.metric(f"peak_plastic_strain_at_stop_{t}", m["peak_plastic_strain_at_stop"],
                    doc="the same when the stop criterion was met (before the ringing)")
    CASE.metric(f"energy_floor_fraction_{t}", r["floor_fraction"],
                doc=f"internal energy added by the E >= 0 floor / E0 ({r['floor_count']} floors)")
    CASE.metric(f"wall_seconds_{t}", r["summary"]["wall_seconds"], "s", doc="solver wall time, 1 thread")
    ok = [
        CASE.gate(f"{t}: stop criterion met", 1.0 if m["criterion_met"] else 0.0, ">=", 1.0,
                  f"rest or rebound before the end of the run ({m['stop_reason']})"),
        CASE.gate(f"{t}: ledger energy balance / E0", r["imbalance"], "<=", LEDGER_BOUND,
                  "E(t) - E(0) - boundary work + outflow - floors, worst history row (open problem)"),
        CASE.gate(f"{t}: mass drift", r["mass_drift"], "<=", 0.0, "mass exact (no particle leaves)"),
        CASE.gate(f"{t}: |L / L_exp - 1|", abs(err), "<=", bound, why, headline=True),
    ]
    if m.get("average_over") == "ringing_period":
        ok.append(CASE.gate(f"{t}: averaging window spans one ringing period",
                            1.0 if m["ringing_period_complete"] else 0.0, ">=", 1.0,
                            "the window closed before the end of the run (else the length is averaged "
                            "over a partial period)"))
    return ok


def check_profiles(material, cell):
    for v0 in FIGURES[material]:
        prof = measure(material, v0, cell)["profile"]
        CASE.profile(f"shape_{tag(material, v0, cell)}", prof[:, 0], prof[:, 1], None,
                     "height above the wall [cm]", f"radius [cm], {material} {v0} km/s")


# -- quick tier ---------------------------------------------------------------------------------
@pytest.mark.quick
@pytest.mark.parametrize("material", list(ROWS))
def test_rows_quick(material):
    """Every row at 0.1 cm: conservation, stop criterion, |error| <= QUICK_BOUND (what the
    coarse grid can promise; the validation claim is the full tier's)."""
    ok = []
    for v0, _, _ in ROWS[material]:
        ok += check_row(material, v0, QUICK_CELL, QUICK_BOUND,
                        "coarse grid (5 cells across the radius): bound stated from the measured "
                        "coarse errors, not the 1 % validation target")
    check_profiles(material, QUICK_CELL)
    assert all(ok)


def ladder(material, v0, cells, tier):
    """Grid study of final_length_cm: Roache's GCI from three grids (ratio 2); gate: the
    differences shrink (the length converges as the grid is refined)."""
    res = [measure(material, v0, h) for h in cells]
    lengths = [r["length"] for r in res]
    exp, _ = experiment(material, v0)
    g = gci(lengths[0], lengths[1], lengths[2], ratio=cells[0] / cells[1])
    t = f"{material}_{round(1000 * v0):03d}_{tier}"
    d_coarse, d_fine = abs(lengths[0] - lengths[1]), abs(lengths[1] - lengths[2])
    print(f"taylor grid study {t}: cells {cells}: L {['%.4f' % x for x in lengths]}, order "
          f"{g['order']:.2f}, GCI_fine {100 * g['gci_fine']:.3f} %, extrapolated "
          f"{g['extrapolated']:.4f} ({100 * (g['extrapolated'] / exp - 1):+.2f} % vs experiment), "
          f"asymptotic ratio {g['asymptotic_ratio']:.3f}")
    CASE.metric(f"gci_order_{t}", g["order"], doc=f"observed order of L from cells {cells}")
    CASE.metric(f"gci_fine_pct_{t}", 100 * g["gci_fine"], "%", doc="GCI (Fs 1.25) on the finest grid")
    CASE.metric(f"gci_extrapolated_{t}", g["extrapolated"], "cm", doc="Richardson-extrapolated L")
    CASE.metric(f"gci_asymptotic_ratio_{t}", g["asymptotic_ratio"], doc="1 in the asymptotic range")
    errs = [abs(x / exp - 1) for x in lengths]
    CASE.series(f"grid_{t}", list(cells), errs, "cell size [cm]", "|L / L_exp - 1|", "convergence",
                fit=False, label=f"{material} {v0} km/s")
    CASE.series(f"work_precision_{t}", [r["summary"]["wall_seconds"] for r in res], errs,
                "solver wall seconds", "|L / L_exp - 1|", "work_precision", fit=False,
                label=f"{material} {v0} km/s")
    return CASE.gate(f"{t}: grid differences shrink |L2-L3| / |L1-L2|",
                     d_fine / d_coarse if d_coarse > 0 else float("inf"), "<", 1.0,
                     f"cells {cells}: the length converges under refinement")


@pytest.mark.quick
def test_grid_study_quick():
    ok = [ladder(m, v, QUICK_LADDER, "quick") for m, v in QUICK_LADDER_ROWS]
    assert all(ok)


def sensitivity(tier):
    """Plain cylinder and the alternative groove placement beside the default, and wall
    friction beside free slip, on the same grid."""
    cell = SENSITIVITY_CELL[tier]
    cases = [(m, v, var) for m, v in SENSITIVITY_ROWS[tier] for var in ("plain", "altgroove")]
    cases += [(m, v, var) for m, v in FRICTION_ROWS[tier] for var in FRICTION_VARIANTS]
    for material, v0, variant in cases:
        base = measure(material, v0, cell)["length"]
        exp, _ = experiment(material, v0)
        r = measure(material, v0, cell, variant)
        t = tag(material, v0, cell, variant)
        print(f"taylor sensitivity {t}: L {r['length']:.4f} cm against {base:.4f} with the default "
              f"scene ({r['length'] - base:+.4f} cm, {100 * (r['length'] / exp - 1):+.2f} % vs experiment)")
        CASE.metric(f"final_length_{t}", r["length"], "cm", rtol=1e-6, doc=f"{variant}, cell {cell} cm")
        CASE.metric(f"sensitivity_cm_{t}", r["length"] - base, "cm", doc="L(variant) - L(default scene: grooves as the spec, free slip)")
        assert CASE.gate(f"{t}: stop criterion met", 1.0 if r["monitor"]["criterion_met"] else 0.0,
                         ">=", 1.0, r["monitor"]["stop_reason"])
        assert CASE.gate(f"{t}: ledger energy balance / E0", r["imbalance"], "<=", LEDGER_BOUND,
                         "open problem")


@pytest.mark.quick
def test_sensitivity_quick():
    sensitivity("quick")


def wall_condition_study(tier):
    """Every FRICTION_ROWS row under each wall condition: friction opposes the radial flow of the
    impact face, so the final length may not fall and the face radius may not grow as the
    coefficient rises (gated per row, with a 1e-4 cm / 1e-3 cm allowance for the ringing
    average); and per wall condition, how many rows land within FULL_BOUND of the experiment
    (a finding on this grid, reported, not gated)."""
    cell = SENSITIVITY_CELL[tier]
    ok = []
    within = {var: 0 for var in ("",) + FRICTION_VARIANTS}
    for material, v0 in FRICTION_ROWS[tier]:
        exp, _ = experiment(material, v0)
        res = [measure(material, v0, cell, var) for var in ("",) + FRICTION_VARIANTS]
        lengths = [r["length"] for r in res]
        faces = [r["monitor"]["final_face_radius_cm"] for r in res]
        for var, L in zip(within, lengths):
            within[var] += abs(L / exp - 1) <= FULL_BOUND
        t = tag(material, v0, cell)
        print(f"taylor wall condition {t}: L free slip / mu 0.1 / mu 0.3 / stick "
              f"{' / '.join('%.4f' % L for L in lengths)} cm "
              f"({' / '.join('%+.2f' % (100 * (L / exp - 1)) for L in lengths)} % vs {exp}), face radius "
              f"{' / '.join('%.3f' % f for f in faces)} cm")
        ok.append(CASE.gate(f"{t}: length does not fall with wall friction",
                            min(b - a for a, b in zip(lengths, lengths[1:])), ">=", -1e-4,
                            "min over steps free slip -> 0.1 -> 0.3 -> stick of L(next) - L [cm]"))
        ok.append(CASE.gate(f"{t}: face radius does not grow with wall friction",
                            max(b - a for a, b in zip(faces, faces[1:])), "<=", 1e-3,
                            "max over the same steps of R_face(next) - R_face [cm]"))
    for var, n in within.items():
        CASE.metric(f"rows_within_1pct_{var or 'freeslip'}_h{cell:g}", n,
                    doc=f"rows (of {len(FRICTION_ROWS[tier])}) with |L / L_exp - 1| <= 1 % at cell {cell} cm, "
                        f"wall {var or 'free slip'}")
    print("taylor wall condition: rows within 1 %: " +
          ", ".join(f"{var or 'free slip'} {n}/{len(FRICTION_ROWS[tier])}" for var, n in within.items()))
    return ok


@pytest.mark.quick
def test_wall_condition_quick():
    assert all(wall_condition_study("quick"))


# -- full tier ----------------------------------------------------------------------------------
@pytest.mark.full
@pytest.mark.parametrize("material", list(ROWS))
def test_rows_full(material):
    """Every row at the paper's grid (0.02 cm, 4 particles per cell): the validation target
    |L / L_exp - 1| <= 1 %; a row that misses fails here (README says why)."""
    ok, missing = [], []
    for v0, _, _ in ROWS[material]:
        if not available(material, v0, FULL_CELL):
            missing.append(v0)
            continue
        ok += check_row(material, v0, FULL_CELL, FULL_BOUND,
                        "the issue's validation target at the paper's resolution")
    for v0 in FIGURES[material]:
        if available(material, v0, FULL_CELL):
            prof = measure(material, v0, FULL_CELL)["profile"]
            CASE.profile(f"shape_{tag(material, v0, FULL_CELL)}", prof[:, 0], prof[:, 1], None,
                         "height above the wall [cm]", f"radius [cm], {material} {v0} km/s")
    CASE.metric(f"rows_measured_full_{material}", len(ROWS[material]) - len(missing),
                doc=f"rows at 0.02 cm measured (of {len(ROWS[material])})")
    assert all(ok)
    if missing:
        pytest.xfail(f"{material}: rows at v0 = {missing} km/s not run at 0.02 cm (INCHM_TAYLOR_REUSE=only)")


@pytest.mark.full
@pytest.mark.parametrize("material", list(ROWS))
def test_grid_study_full(material):
    done = [v0 for v0, _, _ in ROWS[material] if all(available(material, v0, h) for h in FULL_LADDER)]
    lacking = [v0 for v0, _, _ in ROWS[material] if v0 not in done]
    ok = [ladder(material, v0, FULL_LADDER, "full") for v0 in done]
    assert all(ok)
    if lacking:
        pytest.xfail(f"{material}: grid study of v0 = {lacking} km/s not run (INCHM_TAYLOR_REUSE=only)")


@pytest.mark.full
def test_sensitivity_full():
    if _not_run:
        cell = SENSITIVITY_CELL["full"]
        lacking = [n for n in _not_run if f"_h{cell:g}" in n]
        if lacking:
            pytest.xfail(f"sensitivity runs not run (INCHM_TAYLOR_REUSE=only): {sorted(lacking)}")
    sensitivity("full")


@pytest.mark.full
def test_wall_condition_full():
    cell = SENSITIVITY_CELL["full"]
    lacking = [n for n in _not_run if f"_h{cell:g}" in n]
    if lacking:
        pytest.xfail(f"wall-condition runs not run (INCHM_TAYLOR_REUSE=only): {sorted(lacking)}")
    assert all(wall_condition_study("full"))


def test_baseline():
    record.check_baseline("taylor_bar")
