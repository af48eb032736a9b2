"""Mixed cells by the concentration method (M10): three two-material Riemann problems run with
and without `[mixed_cells] method = "concentrations"`, against the exact two-material solution
(verification/exact/riemann2.py). See README.md in this folder for the numbers and the choice
of the default.

Cases: a two-gamma shock tube (Sod's states, gamma 1.4 | 1.6; 128 and 256 cells); a heavy/light
interface with a density ratio of 1000 both ways: stiffened "water" at 1 GPa expanding into "air"
at 1 bar (200 and 400 cells), and air at 1 GPa driving a shock into water (360 cells).
Measured per run: L1 errors of density, velocity and pressure over all particles; at the
interface (particles within 2 cells of the exact contact) the mean pressure and velocity against
p*, u*, the largest |p - p*| / p* (the spurious spike or undershoot), the lighter material's mean
density there against its exact star density; the solver's wall time (work-precision).
"""

import numpy as np
import pytest

from verification import runs
from verification.exact.riemann2 import TwoGammaRiemann, stiffened_from_mie_gruneisen
from verification.inchm_io import (VERIFICATION_DIR, mass_bound, read_snapshot, read_summary, run_inchm,
                                   snapshot_files)
from verification.vv import record

pytestmark = pytest.mark.quick
CASE = record.case("mixed_cells")

WATER_GAMMA, WATER_PINF = stiffened_from_mie_gruneisen(1.0, 0.1625, 3.4)  # the scenes' water
WATER = dict(gamma=WATER_GAMMA, p_inf=WATER_PINF)

# name -> scene, exact problem, the lighter material's index in the scene, [(cells, sets)].
PROBLEMS = {
    "two_gamma": ("mixed_cells/two_gamma.toml",
                  TwoGammaRiemann(rho_l=1.0, u_l=0.0, p_l=1.0, gamma_l=1.4, rho_r=0.125, u_r=0.0, p_r=0.1,
                                  gamma_r=1.6), 1, 1.0, [128, 256], 0.03125 / 4),
    "water_air": ("mixed_cells/water_air.toml",
                  TwoGammaRiemann(rho_l=1.0, u_l=0.0, p_l=0.01, gamma_l=WATER["gamma"], p_inf_l=WATER["p_inf"],
                                  rho_r=1e-3, u_r=0.0, p_r=1e-6, gamma_r=1.4), 1, 1.0, [200, 400], 0.02 / 4),
    "air_water": ("mixed_cells/air_water.toml",
                  TwoGammaRiemann(rho_l=1e-3, u_l=0.0, p_l=0.01, gamma_l=1.4, rho_r=1.0, u_r=0.0, p_r=1e-6,
                                  gamma_r=WATER["gamma"], p_inf_r=WATER["p_inf"]), 1, 1.8, [360], 0.02 / 4),
}
METHODS = ("none", "concentrations")


def _sets(problem, cells, method):
    _, _, _, length, ladder, _ = PROBLEMS[problem]
    sets = [f"mixed_cells.method={method}"]
    if cells != ladder[0]:
        h = length / cells
        strip = 4 * h
        sets += [f"grid.cell={h!r}", f"grid.y_max={strip!r}", f"bodies.0.shape.y_max={strip!r}",
                 f"bodies.1.shape.y_max={strip!r}"]
    return sets


def _name(problem, cells, method):
    return f"mixed_{problem}_{cells}_{'on' if method == 'concentrations' else 'off'}"


for _p, (_scene, _, _, _, _ladder, _) in PROBLEMS.items():
    for _n in _ladder:
        for _m in METHODS:
            runs.register(_name(_p, _n, _m), _scene, sets=_sets(_p, _n, _m), threads=1)


def measure(problem, cells, method):
    """The run's errors against the exact solution (see the module's doc)."""
    run = runs.get(_name(problem, cells, method)).check_ok()
    CASE.run_info(run)
    _, exact, light, length, _, _ = PROBLEMS[problem]
    s = read_snapshot(snapshot_files(run.out)[-1])
    t, x = s["time"], s["position"][:, 0]
    e = exact.evaluate(x, t)
    st = exact.star_state()
    h = length / cells
    near = np.abs(x - (exact.x0 + st.u * t)) < 2.0 * h
    lighter = near & (s["material"] == light)
    rho_light = st.rho_r if exact.rho_r < exact.rho_l else st.rho_l
    summary = read_summary(run.out)
    return {
        "l1_density": float(np.mean(np.abs(s["density"] - e["density"]))),
        "l1_velocity": float(np.mean(np.abs(s["velocity"][:, 0] - e["velocity"]))),
        "l1_pressure": float(np.mean(np.abs(s["pressure"] - e["pressure"]))),
        "interface_pressure": float(s["pressure"][near].mean() / st.p - 1.0),
        "interface_velocity": float(s["velocity"][near, 0].mean() / st.u - 1.0),
        "interface_spike": float(np.max(np.abs(s["pressure"][near] - st.p)) / st.p),
        "light_density": float(s["density"][lighter].mean() / rho_light - 1.0),
        "wall_seconds": float(summary["wall_seconds"]),
        "summary": summary,
    }


def _all():
    return {(p, n, m): measure(p, n, m) for p, v in PROBLEMS.items() for n in v[4] for m in METHODS}


QUANTITIES = ("l1_density", "l1_velocity", "l1_pressure", "interface_pressure", "interface_velocity",
              "interface_spike", "light_density")

# Measured at the first version of the option (rev. 8d253b7, 2026-12-24, 1 thread): the L1
# errors (density, velocity, pressure) of every run; the regression bounds are 1.3x these.
MEASURED_L1 = {
    ("two_gamma", 128, "none"): (5.549e-03, 1.716e-02, 7.749e-03),
    ("two_gamma", 128, "concentrations"): (6.091e-03, 1.631e-02, 8.301e-03),
    ("two_gamma", 256, "none"): (2.888e-03, 8.415e-03, 4.110e-03),
    ("two_gamma", 256, "concentrations"): (2.869e-03, 8.328e-03, 4.181e-03),
    ("water_air", 200, "none"): (1.673e-03, 5.863e-03, 5.872e-05),
    ("water_air", 200, "concentrations"): (1.682e-03, 5.920e-03, 5.920e-05),
    ("water_air", 400, "none"): (8.550e-04, 3.033e-03, 2.919e-05),
    ("water_air", 400, "concentrations"): (8.628e-04, 3.120e-03, 2.944e-05),
    ("air_water", 360, "none"): (1.023e-03, 4.417e-03, 5.296e-05),
    ("air_water", 360, "concentrations"): (1.023e-03, 4.537e-03, 5.477e-05),
}
# The option counts as better where it lowers an L1 error by more than this fraction (the
# run-to-run change of a scheme tweak; 5 %).
BETTER = 0.05


def test_with_and_without_the_option_table():
    """Every run's figures into the report's table and as metrics (regression baselines)."""
    results = _all()
    rows = []
    for (p, n, m), r in results.items():
        rows.append([p, n, m] + ["%.3e" % r[q] for q in QUANTITIES] + ["%.3f" % r["wall_seconds"],
                                                                          int(r["summary"]["ledger"]["mixed_cell_steps"])])
        for q in QUANTITIES:
            CASE.metric(f"{p}_{n}_{m}_{q}", r[q], rtol=1e-6, doc=f"{q} ({p}, {n} cells, method {m})")
        print(p, n, m, {q: "%.3e" % r[q] for q in QUANTITIES}, "wall %.3f" % r["wall_seconds"])
    CASE.table("with_and_without", ["problem", "cells", "method"] + list(QUANTITIES) + ["wall s", "mixed cell-steps"],
               rows, "the option on and off; interface quantities relative to the exact star state")
    for p, v in PROBLEMS.items():
        for m in METHODS:
            CASE.series(f"work_precision_{p}_{m}", [results[(p, n, m)]["wall_seconds"] for n in v[4]],
                        [results[(p, n, m)]["l1_density"] for n in v[4]], "solver wall seconds", "L1 density",
                        "work_precision", fit=False, label=f"{p} {m}")


@pytest.mark.parametrize("key", sorted(MEASURED_L1), ids=lambda k: f"{k[0]}_{k[1]}_{k[2]}")
def test_l1_errors(key):
    """L1 errors of density, velocity and pressure against the exact two-material solution:
    regression bounds 1.3x the values measured (with and without the option)."""
    r = measure(*key)
    ok = []
    for q, measured in zip(("l1_density", "l1_velocity", "l1_pressure"), MEASURED_L1[key]):
        ok.append(CASE.gate(f"{key[0]} {key[1]} cells, {key[2]}: {q}", r[q], "<=", 1.3 * measured,
                            "regression bound 1.3x measured", headline=key == ("water_air", 200, "concentrations")
                            and q == "l1_density"))
    assert all(ok), r


@pytest.mark.parametrize("problem", ["two_gamma", "water_air"])
@pytest.mark.parametrize("method", METHODS)
def test_errors_fall_under_refinement(problem, method):
    """Every L1 error falls from the coarse to the fine run (order >= 0.5: a shock and a contact
    give about 1 and 1/2 to 2/3; measured 0.9-1.1)."""
    coarse, fine = PROBLEMS[problem][4]
    a, b = measure(problem, coarse, method), measure(problem, fine, method)
    ok = []
    for q in ("l1_density", "l1_velocity", "l1_pressure"):
        order = float(np.log2(a[q] / b[q]) / np.log2(fine / coarse))
        CASE.metric(f"{problem}_{method}_order_{q}", order, doc=f"observed order of {q}, {coarse}->{fine} cells")
        ok.append(CASE.gate(f"{problem} {method}: order of {q} {coarse}->{fine}", order, ">=", 0.5,
                            "the error falls under refinement"))
    assert all(ok)


@pytest.mark.parametrize("problem", sorted(PROBLEMS))
def test_conservation_with_the_option(problem):
    """With the option on: mass exact (to the bound of its summation), total energy from the
    run's ledger to round-off (<= 1e-12 of the total; closed tubes), the option acted (mixed
    cells on most steps) and never fell back, and the history's energy row by row."""
    from verification.inchm_io import read_history
    n = PROBLEMS[problem][4][-1]
    run = runs.get(_name(problem, n, "concentrations")).check_ok()
    summary = read_summary(run.out)
    ok = [CASE.gate(f"{problem} on: mass error", abs(summary["mass_error_rel"]), "<=", mass_bound(summary),
                    "particles carry fixed mass"),
          CASE.gate(f"{problem} on: energy error", abs(summary["energy_error_rel"]), "<=", 1e-12,
                    "node work = particles' work in mixed cells (P_eff)"),
          CASE.gate(f"{problem} on: mixed cell-steps per step", summary["ledger"]["mixed_cell_steps"] / summary["steps"],
                    ">=", 0.5, "the closure acted"),
          CASE.gate(f"{problem} on: fallbacks", summary["ledger"]["mixed_cell_fallbacks"], "<=", 0,
                    "no cell kept the core update")]
    history = read_history(run.out)
    worst = float(np.max(np.abs(history["energy_imbalance"])) / abs(history["total_energy"][0]))
    ok.append(CASE.gate(f"{problem} on: worst history row |energy_imbalance| / E0", worst, "<=", 1e-12,
                        "every history row"))
    assert all(ok), summary


def test_the_option_changes_the_answer():
    """Each problem's fields differ with the option (it acts where materials share a cell)."""
    for p, v in PROBLEMS.items():
        n = v[4][0]
        a = read_snapshot(snapshot_files(runs.get(_name(p, n, "none")).check_ok().out)[-1])
        b = read_snapshot(snapshot_files(runs.get(_name(p, n, "concentrations")).check_ok().out)[-1])
        assert not np.array_equal(a["density"], b["density"]), p
        assert CASE.gate(f"{p}: max relative density change with the option",
                         float(np.max(np.abs(b["density"] / a["density"] - 1))), ">", 1e-3, "the option acts")


def test_default_follows_the_numbers():
    """The default method is the one the numbers favour: "concentrations" only if it lowers an L1
    error by more than BETTER in some run while raising none by more than BETTER; otherwise
    "none". Measured: it is not better (README.md), so the default is "none". The test reads the
    default from the solver's own key table and fails if the numbers and the default disagree."""
    import subprocess
    from verification.inchm_io import solver_binary
    better = worse = 0
    for p, v in PROBLEMS.items():
        for n in v[4]:
            off, on = measure(p, n, "none"), measure(p, n, "concentrations")
            for q in ("l1_density", "l1_velocity", "l1_pressure"):
                ratio = on[q] / off[q]
                CASE.metric(f"{p}_{n}_{q}_on_over_off", ratio, doc=f"{q} with / without the option")
                better += ratio < 1 - BETTER
                worse += ratio > 1 + BETTER
    favoured = "concentrations" if better > 0 and worse == 0 else "none"
    print(f"L1 ratios: {better} better, {worse} worse by more than {BETTER:.0%}: favoured {favoured}")
    keys = subprocess.run([str(solver_binary()), "keys"], capture_output=True, text=True, check=True).stdout
    block = keys[keys.index("### `[mixed_cells]`"):]
    line = next(l for l in block.splitlines() if l.startswith("| `method` |"))
    default = line.split("|")[3].strip()  # the key table's default column, e.g. `"none"`
    assert CASE.gate("default method is the favoured one", 1.0 if default == f'`"{favoured}"`' else 0.0, ">=", 1.0,
                     f"favoured by the numbers: {favoured}; the key table: {line.strip()}", headline=True)


def test_same_thread_count_same_bits(tmp_path):
    """With the option on, two runs on 2 threads give the same bits (the cell sums are per-thread
    node buffers summed in thread order)."""
    scene = VERIFICATION_DIR / "mixed_cells" / "water_air.toml"
    sets = ["mixed_cells.method=concentrations", "run.max_steps=120"]
    fields = []
    for k in range(2):
        proc = run_inchm(scene, tmp_path / f"r{k}", sets=sets, threads=2)
        assert proc.returncode == 0, proc.stderr
        fields.append(read_snapshot(snapshot_files(tmp_path / f"r{k}")[-1]))
    for f in ("position", "velocity", "density", "specific_internal_energy", "pressure", "volume"):
        assert np.array_equal(fields[0][f], fields[1][f]), f


@pytest.mark.parametrize("set_,says", [
    ('mixed_cells.method="youngs"', "expects one of"),
    ("mixed_cells.min_fraction=0.7", "min_fraction"),
    ("mixed_cells.methods=1", "methods"),
])
def test_bad_input_exits_2(set_, says, tmp_path):
    proc = run_inchm(VERIFICATION_DIR / "mixed_cells" / "water_air.toml", tmp_path / "out", sets=[set_])
    assert proc.returncode == 2, proc.stderr
    assert "mixed_cells" in proc.stderr and says in proc.stderr, proc.stderr


def test_bad_input_in_the_file_names_file_line_and_key(tmp_path):
    text = (VERIFICATION_DIR / "mixed_cells" / "water_air.toml").read_text().replace(
        'method = "none"', 'method = "concentration"')
    scene = tmp_path / "bad.toml"
    scene.write_text(text)
    line = next(k + 1 for k, l in enumerate(text.splitlines()) if l.startswith("method = "))
    proc = run_inchm(scene, tmp_path / "out")
    assert proc.returncode == 2, proc.stderr
    assert f"bad.toml:{line}:" in proc.stderr and "mixed_cells.method" in proc.stderr, proc.stderr


def test_restart_continues_bit_for_bit(tmp_path):
    """The option carries no state from step to step (its cell sums are rebuilt every step and
    the time step sees its rates through div_n, which the dump holds): a run restarted from its
    0.75 us snapshot ends with the uninterrupted run's fields, bit for bit."""
    scene = VERIFICATION_DIR / "mixed_cells" / "water_air.toml"
    sets = ["mixed_cells.method=concentrations", 'output.times=["0.75 us", "1.5 us"]']
    proc = run_inchm(scene, tmp_path / "whole", sets=sets)
    assert proc.returncode == 0, proc.stderr
    mid = next(f for f in snapshot_files(tmp_path / "whole") if read_snapshot(f)["time"] == 0.75)
    proc = run_inchm(scene, tmp_path / "restarted", sets=sets, extra_args=["--restart", str(mid)])
    assert proc.returncode == 0, proc.stderr
    a = read_snapshot(snapshot_files(tmp_path / "whole")[-1])
    b = read_snapshot(snapshot_files(tmp_path / "restarted")[-1])
    assert a["time"] == b["time"] == 1.5
    for f in ("position", "velocity", "density", "specific_internal_energy", "pressure", "volume"):
        assert np.array_equal(a[f], b[f]), f


# A 2D case with many mixed cells and a large stiffness contrast, but no exact solution: the cylinder
# test of verification/detonation (TNT products, JWL, driving a copper tube; axisymmetric), the
# wall's radial velocity at the stations of test_cylinder.py, with and without the option, at
# 0.05 cm (quick) and 0.025 cm (full). Measured (2026-12-24) at x = 4 / 5 / 6 / 7 cm [km/s]:
#   0.05 cm  none 1.2440 1.2370 1.2000 1.1339   concentrations 1.2524 1.2447 1.2061 1.1387
#   0.025 cm none 1.2506 1.2451 1.2105 1.1458   concentrations 1.2542 1.2488 1.2138 1.1485
# With the option the coarse grid's answer moves toward the fine grid's: the change under
# refinement falls from 0.53 / 0.65 / 0.87 / 1.05 % to 0.14 / 0.33 / 0.64 / 0.86 %.
CYLINDER = "detonation/cylinder_copper.toml"
CYLINDER_RUNS = {("none", "quick"): ("detonation_cylinder", []),
                 ("concentrations", "quick"): ("mixed_cylinder_on", ["mixed_cells.method=concentrations"]),
                 ("none", "full"): ("mixed_cylinder_fine_off", ['grid.cell="0.025 cm"']),
                 ("concentrations", "full"): ("mixed_cylinder_fine_on",
                                              ['grid.cell="0.025 cm"', "mixed_cells.method=concentrations"])}
for (_m, _tier), (_name_, _sets) in CYLINDER_RUNS.items():
    runs.register(_name_, CYLINDER, sets=_sets, threads=1 if _tier == "quick" else 2, tier=_tier)


def _cylinder(method, tier):
    from verification.detonation.test_cylinder import _stations
    run = runs.get(CYLINDER_RUNS[(method, tier)][0]).check_ok()
    CASE.run_info(run)
    summary = read_summary(run.out)
    assert abs(summary["energy_error_rel"]) <= 1e-12
    return {x: w for x, (w, _, _) in _stations(run).items()}, summary


def test_cylinder_wall_with_and_without():
    """The option in the cylinder test: energy with the release to 1e-12, the option acting
    (>= 50 mixed cells a step: the wall's inner surface), and the wall velocities recorded."""
    from verification.detonation.test_cylinder import GURNEY_KM_S
    off, _ = _cylinder("none", "quick")
    on, summary = _cylinder("concentrations", "quick")
    for x in off:
        CASE.metric(f"cylinder_wall_{x:g}cm_on", on[x], "km/s", rtol=1e-6, doc=f"wall velocity at x = {x} cm, option on")
        CASE.metric(f"cylinder_wall_{x:g}cm_on_minus_off", on[x] - off[x], "km/s", doc="with - without the option")
    print("cylinder wall [km/s] off", off, "on", on)
    ok = [CASE.gate("cylinder on: mixed cells per step", summary["ledger"]["mixed_cell_steps"] / summary["steps"], ">=",
                    50.0, "the products against the copper"),
          CASE.gate("cylinder on: wall velocity / Gurney (plausibility)", on[4.0] / GURNEY_KM_S, ">=", 0.75,
                    "as test_cylinder.py")]
    assert all(ok)


@pytest.mark.full
def test_cylinder_grid_dependence_is_smaller_with_the_option():
    """0.05 -> 0.025 cm: the wall velocity changes less with the option at every station
    (measured 0.14-0.86 % against 0.53-1.05 % without)."""
    ok = []
    for method in METHODS:
        coarse, _ = _cylinder(method, "quick")
        fine, _ = _cylinder(method, "full")
        for x in coarse:
            CASE.metric(f"cylinder_{method}_{x:g}cm_refinement_change", fine[x] / coarse[x] - 1, doc="0.05 -> 0.025 cm")
    for x in (4.0, 5.0, 6.0, 7.0):
        c_off, f_off = _cylinder("none", "quick")[0][x], _cylinder("none", "full")[0][x]
        c_on, f_on = _cylinder("concentrations", "quick")[0][x], _cylinder("concentrations", "full")[0][x]
        ok.append(CASE.gate(f"cylinder x = {x} cm: |change under refinement| on / off", abs(f_on - c_on) / abs(f_off - c_off),
                            "<", 1.0, "the option's coarse answer nearer the fine one"))
    assert all(ok)
