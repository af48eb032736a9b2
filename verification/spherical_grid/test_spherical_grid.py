"""The spherical (r, theta) grid (M9, issue 20): the patch test, spherical symmetry, Noh's
problem against the exact solution and the axisymmetric rectangular grid, the Verney
collapse of a spherical shell against its energy balance, conservation. See README.md.

Measured (2026-12-24, the first spherical grid, 2 threads):
- uniform pressure at rest in a shell over theta 0..180: |v| <= 1.0e-14 cm/us, pressure
  within 4e-14 after 42 steps;
- spherical Riemann problem in that shell: the angular spread of every ring's radius,
  pressure and velocity 3e-15 / 1.1e-13 / 1.3e-13 (relative), |u_theta| / |u_r| 4.7e-14;
- Noh, spherical grid (14 400 particles): shock +5.34 cells, plateau -53.5 %, the angular
  spread of the shock over 8 sectors 0.0 cells (rectangular axisymmetric grid, 57 600
  particles: +5.23 cells, -49.6 %, 0.085 cells); ring spread 1.8e-10 (radius);
- Verney sphere (final inner radius 1.500 cm by the energy balance): spherical grid 1.4970
  (-0.20 %), angular spread of the inner radius 1.4e-8 cm; rectangular 1.4961 (-0.26 %),
  spread 2.7e-3 cm (0.05 cells);
- energy to 2e-15 on every run; axial momentum: 3.3e-4 of its scale on the Verney shell (4.7e-7
  before the angular ramp of stop 33, stages/spherical.cpp), 4 %
  on Noh (the rotating basis conserves it to O(dtheta^2) per transfer, and Noh stops all of
  its inflow at the centre);
- particle splitting on it (Sedov, 300 steps): 520 splits, whole rings, |u_theta| / |u_r| 2.2e-14;
- Sedov on the spherical grid at t = 0.5: shock +1.33 cells, its spread over 8 sectors 1.1e-8
  cells (rectangular grid at h = 0.02: 0.95), core pressure -8 %; the near-empty core's
  u_theta is not round-off by then (|u_theta| / |u_r| 0.08).
"""

import numpy as np
import pytest

from verification import runs
from verification.analysis import binned_median, outer_crossing, polar, sector_shock_radii
from verification.exact.noh import Noh
from verification.exact.sedov import Sedov
from verification.exact.verney import VerneySphere
from verification.inchm_io import last_snapshot, mass_bound, read_summary
from verification.noh import measure
from verification.spherical_grid import verney_sphere
from verification.vv import record

pytestmark = pytest.mark.quick
CASE = record.case("spherical_grid")

runs.register("spherical_grid_rest", "spherical_grid/rest_shell.toml", threads=2)
runs.register("spherical_grid_riemann", "spherical_grid/riemann_shell.toml", threads=2)
runs.register("spherical_grid_noh", "spherical_grid/noh_spherical_grid.toml", threads=2)
# Sedov to t = 0.5 us (about 15 000 steps)
runs.register("spherical_grid_sedov", "spherical_grid/sedov_spherical_grid.toml", threads=2)
# Sedov's first 300 steps with particle splitting alone (no velocity smoothing): the core's
# particles split along r, ring by ring (test_splitting_keeps_the_rings below)
runs.register("spherical_grid_sedov_split", "spherical_grid/sedov_spherical_grid.toml",
              sets=["run.max_steps=300", "output.times=[]", "numerics.noise_smoothing=0"], threads=2)
# the rectangular axisymmetric grid's spherical Noh (verification/noh registers the same run)
runs.register("noh_spherical", "noh/noh_spherical.toml")

NOH_CELL = 0.01


def _polar(snap):
    x, y = np.asarray(snap["position"]).T
    u, w = np.asarray(snap["velocity"]).T
    r = np.hypot(x, y)
    return r, np.arctan2(y, x), (u * x + w * y) / r, (-u * y + w * x) / r


def ring_spread(snap, columns: int, theta_max: float):
    """Relative spread over the angle of radius, pressure and u_r, ring by ring.

    The particles were seeded on a lattice of the logical grid, `columns` to the range
    [0, theta_max]; a spherically symmetric run keeps every particle on its ray. Each ray's
    particles are sorted by radius, and the k-th of every ray are one ring: (max - min) over
    the ring, the largest over the rings, over the field's largest magnitude."""
    r, theta, ur, ut = _polar(snap)
    ray = np.minimum((theta / (theta_max / columns)).astype(int), columns - 1)
    members = [np.where(ray == c)[0] for c in range(columns)]
    members = [m[np.argsort(r[m])] for m in members]
    n = min(len(m) for m in members)
    assert n == max(len(m) for m in members), "rays of unequal length: not the seeded lattice"
    out = {}
    for name, field in (("radius", r), ("pressure", np.asarray(snap["pressure"])), ("u_r", ur)):
        rings = np.array([field[m[:n]] for m in members])
        out[name] = float((rings.max(0) - rings.min(0)).max() / np.abs(field).max())
    out["u_theta_over_u_r"] = float(np.abs(ut).max() / max(np.abs(ur).max(), 1e-300))
    return out


def _conservation(name, out, momentum_tol=None):
    s = read_summary(out)
    ok = [CASE.gate(f"{name}: energy error", abs(s["energy_error_rel"]), "<=", 1e-12,
                    "total energy + ledger, relative (the work identity)"),
          CASE.gate(f"{name}: mass error", abs(s["mass_error_rel"]), "<=", mass_bound(s),
                    "mass exact; once particles split, the sum's last bits: (n - 1) eps")]
    rel = s["momentum_error"] / s["momentum_scale"]
    CASE.metric(f"{name}_momentum_error", rel, doc="axial momentum error over its scale")
    if momentum_tol is not None:
        ok.append(CASE.gate(f"{name}: axial momentum error", rel, "<=", momentum_tol,
                            "over the momentum scale (the rotating basis: O(dtheta^2) a transfer)"))
    return ok


def test_uniform_pressure_stays_at_rest():
    run = runs.get("spherical_grid_rest").check_ok()
    snap = last_snapshot(run.out)
    speed = float(np.max(np.hypot(*np.asarray(snap["velocity"]).T)))
    p = np.asarray(snap["pressure"])
    ok = [CASE.gate("rest: largest speed [cm/us]", speed, "<=", 1e-12,
                    "uniform pressure, shell over theta 0..180: exact force balance (sound speed 1.18)",
                    headline=True),
          CASE.gate("rest: pressure spread", float(p.max() - p.min()) / float(p.mean()), "<=", 1e-12,
                    "relative")]
    assert all(ok + _conservation("rest", run.out, momentum_tol=1e-12))


def test_spherical_riemann_problem_keeps_symmetry():
    run = runs.get("spherical_grid_riemann").check_ok()
    snap = last_snapshot(run.out)
    spread = ring_spread(snap, 80, np.pi)
    ok = [CASE.gate(f"riemann: ring spread of {k}", v, "<=", 1e-11, "relative, over theta 0..180")
          for k, v in spread.items()]
    assert all(ok + _conservation("riemann", run.out, momentum_tol=1e-12))


def _noh(name):
    run = runs.get(name).check_ok()
    snap = last_snapshot(run.out)
    exact = Noh(geometry="spherical", gamma=5.0 / 3.0, rho0=1.0, u0=1.0)
    m = measure.implosion(snap, exact, "spherical", NOH_CELL)
    m["wall_seconds"] = read_summary(run.out)["wall_seconds"]
    m["particles"] = read_summary(run.out)["particles"]
    return run, snap, m


def test_noh_on_the_spherical_grid():
    run, snap, m = _noh("spherical_grid_noh")
    _, _, rect = _noh("noh_spherical")
    for label, mm in (("spherical grid", m), ("rectangular grid", rect)):
        key = label.split()[0]
        CASE.metric(f"noh_{key}_shock_cells", mm["shock_error_cells"], doc=f"{label}: shock radius error [cells]",
                    rtol=0.05)
        CASE.metric(f"noh_{key}_plateau_rel", mm["plateau_rel"], doc=f"{label}: plateau density error", rtol=0.05)
        CASE.metric(f"noh_{key}_spread_cells", mm["spread_cells"], doc=f"{label}: shock radius spread, 8 sectors")
        CASE.metric(f"noh_{key}_l1_density", mm["l1_density"], doc=f"{label}: L1 density r < 2 r_s")
        CASE.metric(f"noh_{key}_wall_seconds", mm["wall_seconds"], unit="s", doc=f"{label}: solver wall seconds")
        CASE.metric(f"noh_{key}_particles", mm["particles"], doc=f"{label}: particles")
    CASE.series("noh_work_precision", [m["wall_seconds"], rect["wall_seconds"]],
                [m["l1_density"], rect["l1_density"]], "solver wall seconds", "L1 density (r < 2 r_s)",
                "work_precision", fit=False, label="spherical grid, rectangular grid")
    spread = ring_spread(snap, 60, 0.5 * np.pi)
    ok = [CASE.gate("noh: shock spread over 8 sectors [cells]", m["spread_cells"], "<=", 1e-3,
                    "spherical grid (rectangular axisymmetric: 0.085)", headline=True),
          CASE.gate("noh: ring spread of the radius", spread["radius"], "<=", 1e-8,
                    "relative; measured 1.8e-10 (round-off grown over 1218 steps)"),
          CASE.gate("noh: shock radius error [cells]", abs(m["shock_error_cells"]), "<=", 7.0,
                    "the rectangular grid's bound (measured there +5.23)"),
          CASE.gate("noh: plateau density error", abs(m["plateau_rel"]), "<=", 0.58,
                    "the rectangular grid's bound (measured there -49.6 %)")]
    assert all(ok + _conservation("noh", run.out))


def test_splitting_keeps_the_rings():
    """Particle splitting on the spherical grid (processes/splitting): a particle wider than a
    cell along r splits in two along r, in logical coordinates, its children on its ray with its
    local velocity. The decision uses one factor sin(theta) for a whole ring, so the 40
    particles of a ring split in the same step. Measured (Sedov, 300 steps, 2 threads): 520
    splits (13 rings), |u_theta| / |u_r| 2.2e-14, energy 2e-16."""
    run = runs.get("spherical_grid_sedov_split").check_ok()
    snap = last_snapshot(run.out)
    s = read_summary(run.out)
    splits = s["ledger"]["split_particles"]
    _, _, ur, ut = _polar(snap)
    ratio = float(np.abs(ut).max() / np.abs(ur).max())
    CASE.metric("sedov_split_300_steps_splits", splits, doc="particles split in Sedov's first 300 steps")
    ok = [CASE.gate("splitting: particles split in 300 steps", splits, ">=", 40, "at least one ring"),
          CASE.gate("splitting: splits not a whole number of rings (40 particles)", splits % 40, "<=", 0,
                    "a ring splits together"),
          CASE.gate("splitting: |u_theta| / |u_r| after 300 steps", ratio, "<=", 1e-11,
                    "measured 2.2e-14 (round-off)"),
          CASE.gate("splitting: particles added beyond the splits", abs(s["particles"] - 8000 - splits), "<=", 0,
                    "each split along r adds one particle to the 8000 seeded")]
    assert all(ok + _conservation("sedov split", run.out))


SEDOV_CELL = 0.01


def test_sedov_on_the_spherical_grid():
    """Sedov's point blast (E0 = 1, gamma 1.4, no background pressure) on the spherical grid at
    t = 0.5 us against the exact solution, measured as verification/sedov measures the
    rectangular grid's: the shock radius where the binned median density crosses half-way to
    its peak, overall and in 8 angular sectors; the peak over the exact 6; the core pressure
    (median over 0.1 R < r < 0.4 R); the mass-weighted L1 of the particle density (r < 1.2 R).
    Measured (1 thread, 23 235 steps, 11 380 particles): shock +1.33 cells, its spread over the
    8 sectors 1.1e-8 cells (the rectangular grid at h = 0.02: 0.95 cells), peak 0.711, core
    pressure -8 % (rectangular, h = 0.02: -30 %), energy 9e-15. The symmetry of the whole flow
    is not kept to round-off: |u_theta| / |u_r| 0.08 in the slow, near-empty core by the end
    (3.0e-7 at step 4000)."""
    run = runs.get("spherical_grid_sedov").check_ok()
    snap = last_snapshot(run.out)
    assert snap["time"] == pytest.approx(0.5, abs=1e-12)
    exact = Sedov(geometry="spherical", gamma=1.4, rho0=1.0, energy=1.0)
    radius_exact = float(exact.shock_radius(0.5))
    r, theta = polar(snap)
    rho = np.asarray(snap["density"])
    centres, prof = binned_median(r, rho, SEDOV_CELL, r_max=1.0)
    peak = float(np.nanmax(prof))
    level = 0.5 * (1.0 + peak)
    shock = outer_crossing(centres, prof, level)
    radii = sector_shock_radii(r, theta, rho, level, SEDOV_CELL, sectors=8)
    spread = float((radii.max() - radii.min()) / SEDOV_CELL)
    error_cells = (shock - radius_exact) / SEDOV_CELL
    core = (r > 0.1 * radius_exact) & (r < 0.4 * radius_exact)
    core_rel = float(np.median(snap["pressure"][core]) / np.median(exact.evaluate(r[core], 0.5)["pressure"]) - 1.0)
    near = r < 1.2 * radius_exact
    mass = np.asarray(snap["mass"])[near]
    l1 = float(np.sum(mass * np.abs(rho[near] - exact.evaluate(r[near], 0.5)["density"])) / np.sum(mass))
    _, _, ur, ut = _polar(snap)
    s = read_summary(run.out)
    for key, value, doc in (("sedov_shock_cells", error_cells, "shock radius error [cells]"),
                            ("sedov_peak_ratio", peak / exact.post_shock_state(0.5)["density"], "peak over 6"),
                            ("sedov_core_pressure_rel", core_rel, "core pressure (0.1-0.4 R) over exact, - 1"),
                            ("sedov_l1_density", l1, "L1 particle density, mass-weighted, r < 1.2 R"),
                            ("sedov_u_theta_over_u_r", float(np.abs(ut).max() / np.abs(ur).max()),
                             "largest |u_theta| / largest |u_r| at t = 0.5"),
                            ("sedov_particles", s["particles"], "particles at t = 0.5 (8000 seeded)"),
                            ("sedov_steps", s["steps"], "steps to t = 0.5")):
        CASE.metric(key, value, doc=doc)
    CASE.metric("sedov_wall_seconds", s["wall_seconds"], unit="s", doc="solver wall seconds, 2 threads")
    ok = [CASE.gate("sedov: shock spread over 8 sectors [cells]", spread, "<=", 1e-6,
                    "measured 1.1e-8 (rectangular grid at h = 0.02: 0.95)", headline=True),
          CASE.gate("sedov: shock radius error [cells]", abs(error_cells), "<=", 2.0,
                    "the rectangular grid's gate (measured +1.33)"),
          CASE.gate("sedov: peak density over 6", peak / exact.post_shock_state(0.5)["density"], ">=", 0.6,
                    "the rectangular grid's bound (measured 0.711)"),
          CASE.gate("sedov: core pressure error", abs(core_rel), "<=", 0.3,
                    "within 30 % (measured -8 %; the rectangular grid at h = 0.02: -30 %)")]
    assert all(ok + _conservation("sedov", run.out))


VERNEY = VerneySphere(rho=7.85, yield_stress=0.007, inner_radius=verney_sphere.R_IN,
                      outer_radius=verney_sphere.R_OUT, inner_velocity=verney_sphere.V_IN)
_verney = {}


def _collapse(tmp_path_factory, geometry):
    if geometry not in _verney:
        _verney[geometry] = verney_sphere.run(tmp_path_factory.mktemp(f"verney_sphere_{geometry}"), geometry,
                                              threads=2)
    return _verney[geometry]


@pytest.mark.parametrize("geometry", ["spherical", "axisymmetric"])
def test_verney_sphere_collapse(tmp_path_factory, geometry):
    out, radii = _collapse(tmp_path_factory, geometry)
    r_exact = VERNEY.final_inner_radius()
    t_min, sectors = min(radii, key=lambda tr: tr[1].mean())
    r_min = float(sectors.mean())
    spread = float(sectors.max() - sectors.min())
    s = read_summary(out)
    CASE.metric(f"verney_{geometry}_r_min", r_min, unit="cm", rtol=1e-6, doc=f"{geometry} grid: smallest inner radius")
    CASE.metric(f"verney_{geometry}_spread", spread, unit="cm", doc=f"{geometry} grid: its spread over 8 sectors")
    CASE.metric(f"verney_{geometry}_wall_seconds", s["wall_seconds"], unit="s")
    ok = [CASE.gate(f"verney {geometry}: |r_min / r_exact - 1|", abs(r_min / r_exact - 1.0), "<=", 0.03,
                    "rigid-plastic energy balance, r_exact 1.500 cm (elastic energy neglected)")]
    if geometry == "spherical":
        ok.append(CASE.gate("verney spherical: inner radius spread over 8 sectors [cm]", spread, "<=", 1e-6,
                            "the rectangular grid's: 2.7e-3 cm"))
    t, r = zip(*[(tt, rr.mean()) for tt, rr in radii])
    CASE.profile(f"verney_{geometry}_inner_radius", t, r, np.full(len(t), r_exact), "time [us]",
                 "inner radius [cm] (exact: final)")
    # the spherical grid's axial momentum: 3.3e-4 of its scale, the shell collapsing into the
    # ramp r < R0 whose angular forces are cut (stages/spherical.cpp; 4.7e-7 before the ramp)
    assert all(ok + _conservation(f"verney {geometry}", out, momentum_tol=1e-3 if geometry == "spherical" else 1e-12))
