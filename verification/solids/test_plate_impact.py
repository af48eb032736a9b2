"""Plate impact in uniaxial strain (1D, planar): elastic wave speed and the elastic-plastic
two-wave structure of the paper's steel, against the exact solution of exact.py.

- Elastic (v0 = 20 m/s, below the HEL): the wave runs at sqrt((K + 4/3 G)/rho0) with K =
  rho0 c0^2 of the Mie-Grueneisen EOS and G from nu (issue 4 gate: error < 2 %).
- Elastic-plastic (v0 = 400 m/s): an elastic precursor at the Hugoniot elastic limit and a
  slower plastic wave; precursor and plastic wave speeds, the HEL and the plastic state
  (compressive stress, density, velocity) against the Rankine-Hugoniot solution.

Fronts are where the velocity crosses half-way between the plateaus on either side; speeds are
front displacements between the snapshots at 2 and 4 us (a constant start-up offset
cancels). Plateau values are means over whole cells (the two particles of a cell carry an
intra-cell difference mode of ~4 % in stress that no node force sees: it is not averaged
away by the median of single particles).
"""
import numpy as np
import pytest

from verification import runs
from verification.inchm_io import read_snapshot, read_summary, snapshot_files
from verification.solids.exact import STEEL, elastic_impact, elastic_state_at_yield, symmetric_impact
from verification.vv import record

pytestmark = pytest.mark.quick
CASE = record.case("solids")
SCENE = "solids/plate_impact.toml"
CELL, INTERFACE = 0.01, 3.0  # cm
V_ELASTIC, V_PLASTIC = 0.002, 0.04  # cm/us (20 and 400 m/s)
runs.register("solids_elastic", SCENE)
runs.register("solids_plastic", SCENE, sets=['bodies.0.velocity=["400 m/s", 0]'])


def profile(path):
    s = read_snapshot(path)
    order = np.argsort(s["position"][:, 0])
    sigma = s["pressure"] - s["stress_deviator"][:, 0]  # compressive normal stress P - S_xx
    return {"t": float(s["time"]), "x": s["position"][order, 0], "u": s["velocity"][order, 0],
            "sigma": sigma[order], "rho": s["density"][order], "e": s["specific_internal_energy"][order],
            "s_xx": s["stress_deviator"][order, 0]}


def front(p, level):
    """Rightmost position in the target where the velocity rises through `level`."""
    k = np.where((p["x"] > INTERFACE) & (p["u"] > level))[0][-1]
    x1, x2, u1, u2 = p["x"][k], p["x"][k + 1], p["u"][k], p["u"][k + 1]
    return x1 + (level - u1) * (x2 - x1) / (u2 - u1)


def snapshots(name):
    run = runs.get(name).check_ok()
    CASE.run_info(run)
    summary = read_summary(run.out)
    assert abs(summary["energy_error_rel"]) <= 1e-12, summary["energy_error_rel"]
    files = snapshot_files(run.out)
    assert len(files) == 3, files  # start, 2 us, 4 us
    return profile(files[1]), profile(files[2])


def test_elastic_wave_runs_at_the_longitudinal_speed():
    """Measured (rev. 94f3b1f + the solids work): +0.23 % against the small-strain c_L = 6.067 km/s
    (the exact finite-amplitude jump of 0.1 cm/us runs +0.24 % faster than c_L, so the
    scheme's own error is -0.03 %). Gate: the issue's 2 %. The plateau stress against the
    exact jump: measured -3.6e-4, gate 1 % (plateau noise ~1e-4)."""
    a, b = snapshots("solids_elastic")
    behind, speed_exact = elastic_impact(STEEL, V_ELASTIC)
    level = 0.25 * V_ELASTIC  # half of the plateau velocity v0 / 2
    speed = (front(b, level) - front(a, level)) / (b["t"] - a["t"])
    c_l = STEEL.longitudinal_speed
    err = speed / c_l - 1
    CASE.metric("elastic_speed_error", err, doc="elastic wave speed / sqrt((K + 4/3 G)/rho0) - 1", atol=2e-3)
    CASE.metric("elastic_speed_vs_exact_shock", speed / speed_exact - 1, doc="against the finite-amplitude jump")
    plateau = (b["x"] > INTERFACE + 20 * CELL) & (b["x"] < front(b, level) - 20 * CELL)
    sigma_err = np.mean(b["sigma"][plateau]) / behind.sigma - 1
    CASE.metric("elastic_plateau_stress_error", sigma_err, atol=2e-3)
    print(f"elastic: speed {speed:.5f} cm/us, c_L {c_l:.5f} ({err:+.3%}); plateau stress {sigma_err:+.2e}")
    assert CASE.gate("|elastic wave speed / c_L - 1|", abs(err), "<=", 0.02, "issue 4: < 2 %")
    assert CASE.gate("|elastic plateau stress / exact - 1|", abs(sigma_err), "<=", 0.01)


def test_elastic_plastic_two_wave_structure():
    """Measured (rev. 94f3b1f + the solids work; 400 m/s, 100 cells/cm, fronts from 2 to 4 us):
    precursor speed -0.11 %, plastic wave speed -0.42 %, HEL 1.1571 GPa against the exact
    1.1568 GPa (+0.03 %; the small-strain (1 - nu)/(1 - 2 nu) Y is 1.145 GPa); plastic state:
    stress -0.36 %, density +0.02 %, velocity -0.06 %. Gates 3-10x measured: front detection
    moves by a fraction of a cell per snapshot and the plateaus ring behind the fronts."""
    a, b = snapshots("solids_plastic")
    exact = symmetric_impact(STEEL, V_PLASTIC)
    one, two = exact.elastic, exact.plastic
    dt = b["t"] - a["t"]
    lev_e, lev_p = 0.5 * one.u, 0.5 * (one.u + two.u)
    xe, xp = front(b, lev_e), front(b, lev_p)
    u1 = (xe - front(a, lev_e)) / dt
    u2 = (xp - front(a, lev_p)) / dt
    # HEL: the stress at which the material ahead of the plastic wave reaches the yield
    # surface (the rightmost particle on it; the mean over the particles of its cell and the
    # next one behind).
    on_yield = np.where((b["x"] > INTERFACE) & (np.abs(b["s_xx"]) >= (1 - 1e-3) * abs(one.s_xx)))[0]
    x_yield = b["x"][on_yield[-1]]
    elastic = (b["x"] > x_yield - 2 * CELL) & (b["x"] <= x_yield)
    plastic = (b["x"] > INTERFACE + 10 * CELL) & (b["x"] < xp - 10 * CELL)
    hel = float(np.mean(b["sigma"][elastic]))
    errs = {
        "precursor_speed": u1 / exact.precursor_speed - 1,
        "plastic_speed": u2 / exact.plastic_speed - 1,
        "hel": hel / one.sigma - 1,
        "plastic_stress": np.mean(b["sigma"][plastic]) / two.sigma - 1,
        "plastic_density": np.mean(b["rho"][plastic]) / two.rho - 1,
        "plastic_velocity": np.mean(b["u"][plastic]) / two.u - 1,
    }
    gates = {"precursor_speed": 0.005, "plastic_speed": 0.015, "hel": 0.01, "plastic_stress": 0.015,
             "plastic_density": 0.002, "plastic_velocity": 0.003}
    CASE.metric("hel_gpa", hel * 100, unit="GPa", doc="measured Hugoniot elastic limit", rtol=0.01)
    CASE.metric("hel_exact_gpa", one.sigma * 100, unit="GPa", doc="exact (finite strain) HEL")
    nu_formula = (1 - 0.28) / (1 - 2 * 0.28) * 0.7
    CASE.metric("hel_small_strain_gpa", nu_formula, unit="GPa", doc="(1 - nu)/(1 - 2 nu) Y")
    # Reported, not gated: behind the plastic front the deviator sits below the yield surface
    # (the numerical shock overshoots in density, then unloads elastically).
    CASE.metric("plastic_s_xx_over_yield", float(np.mean(b["s_xx"][plastic]) / two.s_xx),
                doc="mean S_xx behind the plastic wave / (-2/3 Y)")
    ok = []
    for k, v in errs.items():
        CASE.metric(f"{k}_error", v, atol=gates[k] / 3)
        ok.append(CASE.gate(f"|{k} / exact - 1|", abs(v), "<=", gates[k]))
    print("two-wave errors:", {k: f"{v:+.2e}" for k, v in errs.items()}, f"HEL {hel * 100:.4f} GPa")
    CASE.profile("plastic_velocity", b["x"], b["u"],
                 np.where(b["x"] < INTERFACE, np.nan,
                          np.where(b["x"] < INTERFACE + exact.plastic_speed * b["t"], two.u,
                                   np.where(b["x"] < INTERFACE + exact.precursor_speed * b["t"], one.u, 0.0))),
                 "x [cm]", "velocity [cm/us]")
    assert all(ok), errs
    assert exact.plastic_speed < exact.precursor_speed and xp < xe  # two separate waves


def test_exact_solution_small_strain_limits():
    """The exact solution's own check: as Y -> 0 the precursor runs at c_L and the HEL tends to
    (1 - nu)/(1 - 2 nu) Y (the linear uniaxial-strain result)."""
    from verification.solids.exact import Material
    m = Material.from_poisson(7.85, 0.467, 5.0, 2.0, 1e-7, 0.28)
    one, speed = elastic_state_at_yield(m)
    assert abs(speed / m.longitudinal_speed - 1) < 1e-6
    assert abs(one.sigma / ((1 - 0.28) / (1 - 0.56) * 1e-7) - 1) < 1e-5
    # The paper's steel: HEL 1.15 GPa in the small-strain formula, 1.157 GPa at finite strain.
    one, _ = elastic_state_at_yield(STEEL)
    assert abs(one.sigma * 100 - 1.157) < 1e-3


def test_baseline():
    record.check_baseline("solids")
