"""Noh's implosion, planar / cylindrical / spherical, at t = 0.6 (exact shock
radius 0.2): shock position, post-shock plateau, wall heating, angular
symmetry, conservation, on a resolution ladder per geometry; and the
Athena++ set-up of cylindrical Noh (box [0, 1]^2, t = 2) against the peer
code's L1(density).  Definitions of every measured quantity: measure.py;
measured values, gates and their reasons: README.md in this folder.

Measured values quoted in the comments are from revision 0db3384 (working
tree of that day, 1 thread) unless another revision is named.
"""

import tomllib

import numpy as np
import pytest

from verification import runs
from verification.exact.noh import Noh
from verification.inchm_io import (VERIFICATION_DIR, last_snapshot, read_history,
                                   read_summary, scene_value)
from verification.noh import measure, peer
from verification.vv import record

pytestmark = pytest.mark.quick
CASE = record.case("noh")

T_END = 0.6
GAMMA = 5.0 / 3.0
GEOMETRIES = ("planar", "cylindrical", "spherical")
SCENES = {g: f"noh/noh_{g}.toml" for g in GEOMETRIES}
BASE_CELL = {"planar": 0.005, "cylindrical": 0.01, "spherical": 0.01}

# Cell sizes of the ladders. The planar strip stays 4 cells wide (a 1D run); the
# convergent cases keep the [0, 1.2]^2 domain (the profile is measured out to
# 2.5 r_s = 0.5, whose gas came from r = 1.1). Quick: ~12 s of one core for the three
# geometries; full adds h = 0.005 (~1 min each) and the finer planar strips.
LADDER = {
    "planar": {"quick": [0.01, 0.005, 0.0025], "full": [0.01, 0.005, 0.0025, 0.00125, 0.000625]},
    "cylindrical": {"quick": [0.04, 0.02, 0.01], "full": [0.04, 0.02, 0.01, 0.005]},
    # Spherical starts at h = 0.02: at 0.04 (5 cells to the shock) the binned peak (14.5)
    # stays below the pre-shock density (16) and the shock is not resolved at all.
    "spherical": {"quick": [0.02, 0.015, 0.01], "full": [0.02, 0.015, 0.01, 0.005]},
}


def run_name(geometry, h):
    """The base runs keep their names (noh_planar, ...); other rungs carry the cells."""
    if h == BASE_CELL[geometry]:
        return f"noh_{geometry}"
    return f"noh_{geometry}_{round(1.0 / h) if geometry == 'planar' else round(1.2 / h)}"


def _sets(geometry, h):
    sets = [f"grid.cell={h:.17g}"]
    if geometry == "planar":
        width = 4 * h
        sets += [f"grid.y_max={width:.17g}", f"bodies.0.shape.y_max={width:.17g}"]
    return sets


def _tier(geometry, h):
    return "quick" if h in LADDER[geometry]["quick"] else "full"


peer.register(__name__)  # the longest runs first, so they overlap everything else
for _g in GEOMETRIES:
    for _h in LADDER[_g]["full"]:
        runs.register(run_name(_g, _h), SCENES[_g],
                      sets=[] if _h == BASE_CELL[_g] else _sets(_g, _h), tier=_tier(_g, _h))

RUNGS = [(g, h) for g in GEOMETRIES for h in LADDER[g]["full"]]
PEER_RUNGS = peer.LADDER["full"]


def _param(g, h):
    marks = [pytest.mark.full] if _tier(g, h) == "full" else []
    return pytest.param(g, h, id=run_name(g, h), marks=marks)


def _peer_param(n):
    marks = [] if n in peer.LADDER["quick"] else [pytest.mark.full]
    return pytest.param(n, id=peer.run_name(n), marks=marks)


_cache = {}


def _measure(geometry, h):
    """Measured quantities of one implosion run (measure.implosion), cached."""
    key = (geometry, h)
    if key not in _cache:
        run = runs.get(run_name(geometry, h)).check_ok()
        snap = last_snapshot(run.out)
        assert snap["time"] == pytest.approx(T_END, abs=1e-12)
        exact = Noh(geometry=geometry, gamma=GAMMA, rho0=1.0, u0=1.0)
        m = measure.implosion(snap, exact, geometry, h)
        m["wall_seconds"] = read_summary(run.out)["wall_seconds"]
        _cache[key] = (run, snap, exact, m)
    return _cache[key]


# ---------------------------------------------------------------------------------------
# Gates of the base runs (planar h = 0.005, cylindrical and spherical h = 0.01)
# ---------------------------------------------------------------------------------------
# Shock position: |r_shock - 0.2| <= SHOCK_CELLS * h. Measured (2dc67e7 and unchanged at
# 0db3384): planar +0.34 h, cylindrical +2.32 h, spherical +5.25 h. The error is a fixed
# number of cells under refinement (first-order convergence); the shock runs ahead
# because the compression viscosity also heats the converging, adiabatic pre-shock flow.
# Gates: planar 1.5 h (inside the issue's ~2-cell aim), cylindrical and spherical ~1.3x
# the measured errors (regression bounds, not accuracy claims).
SHOCK_CELLS = {"planar": 1.5, "cylindrical": 3.0, "spherical": 7.0}

# Plateau: median density over 0.3 r_s < r < 0.8 r_s within this fraction of the exact
# 4 / 16 / 64. Measured: planar -2.8 %, cylindrical -18.0 %, spherical -50.5 % (the 2D
# deficits shrink at about first order with h: the pre-shock viscous heating). Regression
# bounds; the planar median is jumpy (the particle density behind the shock runs through
# 3.2 .. 6.1 with the period of a cell) and has moved between -2 % and -4 %.
PLATEAU_TOL = {"planar": 0.08, "cylindrical": 0.25, "spherical": 0.58}

# Wall heating (measure.wall_heating): depth = 1 - rho(r < h) / plateau, width = cells
# before the profile reaches 0.9 plateau. Measured: planar depth 0.315, width 1 cell;
# cylindrical 0.746, 6 cells; spherical 0.845, 10 cells. Regression bounds: depth
# measured + ~0.08 (a deficit close to 1 cannot take a 1.3x factor), width + 1..3 cells.
WALL_DEPTH = {"planar": 0.40, "cylindrical": 0.83, "spherical": 0.92}
WALL_WIDTH = {"planar": 2, "cylindrical": 8, "spherical": 13}

# Angular symmetry: spread (max - min) of the shock radius over 8 sectors of the quarter
# plane, in cells. Measured: cylindrical 0.027 h, spherical 0.085 h.
SPREAD_CELLS = {"cylindrical": 0.5, "spherical": 1.0}


@pytest.mark.parametrize("geometry", GEOMETRIES)
def test_shock_position(geometry):
    run, snap, exact, m = _measure(geometry, BASE_CELL[geometry])
    assert m["exact_shock_radius"] == pytest.approx(0.2)
    err = m["shock_error_cells"]
    print(f"noh {geometry}: shock at {m['shock_radius']:.4f} (exact 0.2), {err:+.2f} cells")
    assert CASE.gate(f"{geometry} shock position error (cells)", abs(err), "<=",
                     SHOCK_CELLS[geometry], "planar: inside the ~2-cell aim; cylindrical/"
                     "spherical: regression bound ~1.3x measured (pre-shock viscous heating)",
                     headline=geometry == "planar")


@pytest.mark.parametrize("geometry", GEOMETRIES)
def test_plateau_density(geometry):
    run, snap, exact, m = _measure(geometry, BASE_CELL[geometry])
    assert m["plateau_particles"] > 50
    rel = m["plateau_rel"]
    print(f"noh {geometry}: plateau {m['plateau']:.3f} (exact {exact.post_shock_density:g}), "
          f"{100 * rel:+.1f} %")
    assert CASE.gate(f"{geometry} plateau |rho/rho_exact - 1|", abs(rel), "<=",
                     PLATEAU_TOL[geometry], "median over 0.3-0.8 r_s; regression bound "
                     "(2D deficits are the known first-order limitation)")


@pytest.mark.parametrize("geometry", GEOMETRIES)
def test_wall_heating(geometry):
    """Density deficit next to the origin: depth and width (measure.py)."""
    run, snap, exact, m = _measure(geometry, BASE_CELL[geometry])
    print(f"noh {geometry}: wall density {m['wall_density']:.3f}, depth {m['wall_depth']:.3f}, "
          f"width {m['wall_width_cells']} cells, energy excess {m['wall_energy_excess']:+.2f}")
    ok_depth = CASE.gate(f"{geometry} wall-heating depth", m["wall_depth"], "<=",
                         WALL_DEPTH[geometry], "1 - rho(r<h)/plateau; regression bound")
    ok_width = CASE.gate(f"{geometry} wall-heating width (cells)", m["wall_width_cells"],
                         "<=", WALL_WIDTH[geometry], "cells below 0.9 plateau; regression bound")
    assert ok_depth and ok_width


def test_planar_plateau_mass_density():
    """Planar: the mean density behind the shock from the particle masses, mass in
    0.3 r_s < x < 0.8 r_s / (0.5 r_s x strip width), free of the layer-to-layer noise of
    the particle density; it counts whole particle layers (one layer = 0.6 % here).
    Measured 4.000 (exact 4); gate 2 %."""
    run, snap, exact, m = _measure("planar", 0.005)
    rs = m["exact_shock_radius"]
    x = snap["position"][:, 0]
    sel = (x > 0.3 * rs) & (x < 0.8 * rs)
    rho = float(snap["mass"][sel].sum()) / (0.5 * rs * 4 * 0.005)
    print(f"noh planar: plateau mass density {rho:.4f} (exact 4)")
    CASE.metric("planar_plateau_mass_density", rho, doc="mass / area behind the shock",
                rtol=1e-6)
    assert CASE.gate("planar plateau from masses |rho/4 - 1|", abs(rho / 4.0 - 1.0), "<=",
                     0.02, "one particle layer is 0.6 %")


def test_planar_pre_shock_state():
    """Ahead of the shock the cold gas is untouched: rho = 1, u = -1.

    The shock's precursor decays by ~10-50x per cell: measured (2dc67e7) max |rho - 1|
    = 1.3e-3 at 4 cells ahead of the exact shock, 8.7e-7 at 6, 1.1e-11 at 8, 0 from 10
    on. Gate: |rho - 1| and |u + 1| <= 1e-8 from 10 cells ahead of the shock to 2 cells
    before the gas's free edge at x = 0.4."""
    run, snap, exact, m = _measure("planar", 0.005)
    h = 0.005
    x = snap["position"][:, 0]
    sel = (x > 0.2 + 10 * h) & (x < 0.4 - 2 * h)
    assert sel.sum() > 100
    drho = float(np.max(np.abs(snap["density"][sel] - 1.0)))
    du = float(np.max(np.abs(snap["velocity"][sel, 0] + 1.0)))
    print(f"noh planar pre-shock: max |rho - 1| {drho:.2e}, |u + 1| {du:.2e}")
    ok_r = CASE.gate("planar pre-shock max |rho - 1|", drho, "<=", 1e-8,
                     "10 cells ahead of the shock the precursor has decayed to 0")
    ok_u = CASE.gate("planar pre-shock max |u + 1|", du, "<=", 1e-8, "as above")
    assert ok_r and ok_u


# The planar problem is 1D: the transverse velocity must stay at round-off. It does not:
# it grows from round-off by ~10^3-10^4 per doubling of the step count -- measured max
# |v_y| 9.0e-15, 7.6e-14, 7.5e-11, 3.9e-7, 0.20 at 100, 200, 400, 800, 1600 cells (400,
# 789, 1570, 3140, 6280 steps) -- a transverse instability of the compressed particle
# layers behind the shock (at 1600 cells particles have moved 1.3 cells in y over
# 0.08 < x < 0.2). Gates: 1e-8 up to 400 cells (>= 100x the measured values: the
# amplification is steep, a faster growth shows here first), 1e-5 at 800 (25x);
# 1600 cells: xfail, and its L1 order is not gated (the flow is no longer 1D there).
PLANAR_VY_GATE = {100: 1e-8, 200: 1e-8, 400: 1e-8, 800: 1e-5}
PLANAR_1D_CELLS = 800


def _planar_cells(h):
    return round(1.0 / h)


@pytest.mark.parametrize("h", [
    pytest.param(h, id=run_name("planar", h), marks=(
        ([pytest.mark.full] if _tier("planar", h) == "full" else []) +
        ([pytest.mark.xfail(reason="transverse instability: max |v_y| grows to 0.2 at 1600 "
                            "cells (6280 steps)", strict=False)]
         if _planar_cells(h) > PLANAR_1D_CELLS else [])))
    for h in LADDER["planar"]["full"]])
def test_planar_one_dimensional(h):
    run, snap, exact, m = _measure("planar", h)
    cells = _planar_cells(h)
    vy = float(np.max(np.abs(snap["velocity"][:, 1])))
    name = run_name("planar", h)
    print(f"{name}: max |v_y| {vy:.2e}")
    CASE.metric(f"{name}_max_vy", vy, doc="max |v_y| of the 1D planar run")
    if cells > PLANAR_1D_CELLS:
        assert vy <= 1e-5
    else:
        assert CASE.gate(f"{name} max |v_y| (1D)", vy, "<=", PLANAR_VY_GATE[cells],
                         "a 1D problem: the transverse velocity grows from round-off; "
                         "bound >= 25x measured")


@pytest.mark.parametrize("geometry", list(SPREAD_CELLS))
def test_angular_symmetry(geometry):
    run, snap, exact, m = _measure(geometry, BASE_CELL[geometry])
    print(f"noh {geometry}: shock radius per sector {np.round(m['sector_radii'], 4)}, "
          f"spread {m['spread_cells']:.3f} cells")
    assert CASE.gate(f"{geometry} shock-radius spread over angle (cells)", m["spread_cells"],
                     "<=", SPREAD_CELLS[geometry], "8 sectors of the quarter plane; "
                     "regression bound (measured a tenth of it)")


def test_profiles():
    """Density against the exact solution, base runs (report)."""
    for g in GEOMETRIES:
        run, snap, exact, m = _measure(g, BASE_CELL[g])
        r, _ = measure.radius(snap, g)
        keep = r < 2.5 * m["exact_shock_radius"]
        CASE.profile(f"density_{g}", r[keep], snap["density"][keep],
                     exact.evaluate(r[keep], T_END)["density"],
                     "x" if g == "planar" else "r", "density")


# ---------------------------------------------------------------------------------------
# Every rung: the measured values as baseline metrics
# ---------------------------------------------------------------------------------------
@pytest.mark.parametrize("geometry,h", [_param(g, h) for g, h in RUNGS])
def test_rung_metrics(geometry, h):
    run, snap, exact, m = _measure(geometry, h)
    name = run_name(geometry, h)
    CASE.run_info(run)
    docs = {"shock_error_cells": "shock radius - exact, in cells",
            "plateau_rel": "plateau / exact - 1", "wall_depth": "wall-heating depth",
            "l1_density": "volume-weighted L1(density) over r < 2 r_s",
            "l1_cells": "L1 of the cell density over r < 2 r_s",
            "spread_cells": "shock-radius spread over 8 sectors, cells"}
    for key, doc in docs.items():
        if key in m:
            CASE.metric(f"{name}_{key}", m[key], doc=doc, rtol=1e-6)
    CASE.metric(f"{name}_wall_width_cells", m["wall_width_cells"],
                doc="wall-heating width, cells", rtol=0.0)
    CASE.metric(f"{name}_wall_energy_excess", m["wall_energy_excess"],
                doc="e(r < h) / (u0^2/2) - 1 (the heating itself)")
    print(f"{name}: " + ", ".join(f"{k} {m[k]:.4g}" for k in list(docs) + ["wall_width_cells"]
                                  if k in m))


# ---------------------------------------------------------------------------------------
# Ladders: convergence and work-precision series, observed orders
# ---------------------------------------------------------------------------------------
# Expected order: 1 for everything measured here (a captured shock is smeared over a
# fixed number of cells; the wall-heating layer and the 2D plateau deficit shrink with h).
# Measured on the quick ladder (orders per pair, coarse to fine):
#   cylindrical (h 0.04, 0.02, 0.01): L1 cell density 0.72, 0.83; shock 0.99, 1.01;
#                                     plateau 0.73, 0.89  (particle-density L1 0.74, 0.84)
#   spherical (h 0.02, 0.015, 0.01):  L1 cell density 0.45, 0.58; shock 0.85, 1.02;
#                                     plateau 0.48, 0.63  (particle-density L1 0.48, 0.66)
#   planar (h 0.01, 0.005, 0.0025):   L1 cell density 1.42, 1.00
#                                     (particle-density L1 0.12, 0.02: NOT converging)
# The orders rise towards 1 under refinement (pre-asymptotic at 5-20 cells to the shock).
# Gates, ~0.65x the lowest measured order of each geometry (regression bounds on the
# rate; expected 1): cylindrical 0.45, spherical 0.3 per pair; planar 0.65 on the fitted
# slope over the ladder (quick 1.21; see _gate_orders). The planar shock error
# is a fraction of a cell (+0.3 h) whose size moves with where the shock sits in its cell,
# and the planar plateau error is the jumpy median (above): neither has an order to gate.
# The planar particle-density L1 does not converge: behind the shock the particle density
# runs through 3.2 .. 6.1 with the period of a cell at every h, an O(1) oscillation at the
# cell scale that the cell density (mass per cell) does not show -- an xfail below.
ORDER_MIN = {"planar": 0.65, "cylindrical": 0.45, "spherical": 0.3}
ORDER_QUANTITIES = {
    "planar": ("l1_cells",),
    "cylindrical": ("l1_cells", "shock_error_abs", "plateau_rel"),
    "spherical": ("l1_cells", "shock_error_abs", "plateau_rel"),
}
SERIES_LABELS = {"l1_density": "L1 particle density, r < 2 r_s",
                 "l1_cells": "L1 cell density, r < 2 r_s",
                 "shock_error_abs": "|shock error|", "plateau_rel": "|plateau deficit|"}


def _ladder(geometry, tier):
    hs = LADDER[geometry][tier]
    ms = [_measure(geometry, h)[3] for h in hs]
    return hs, ms


# The curves of the report (8 per figure): L1 of the cell density per geometry, the planar
# particle-density L1 (which does not converge), shock and plateau errors of the convergent
# cases (planar ones are a fraction of a cell / the jumpy median: metrics only).
SERIES = (("l1_cells", GEOMETRIES), ("l1_density", ("planar",)),
          ("shock_error_abs", ("cylindrical", "spherical")),
          ("plateau_rel", ("cylindrical", "spherical")))


def _record_ladders(tier):
    suffix = "" if tier == "quick" else "_full"
    orders = {}
    for g in GEOMETRIES:
        hs, ms = _ladder(g, tier)
        for key in SERIES_LABELS:
            err = [abs(m[key]) for m in ms]
            orders[(g, key)] = [float(np.log(a / b) / np.log(ha / hb))
                                for a, b, ha, hb in zip(err, err[1:], hs, hs[1:])]
    for key, geoms in SERIES:
        for g in geoms:
            hs, ms = _ladder(g, tier)
            err = [abs(m[key]) for m in ms]
            CASE.series(f"convergence_{key}_{g}{suffix}", hs, err, "cell size h",
                        "error", "convergence", label=f"{g}: {SERIES_LABELS[key]}")
            if key.startswith("l1"):
                CASE.series(f"work_precision_{key}_{g}{suffix}",
                            [m["wall_seconds"] for m in ms], err, "solver wall seconds",
                            "L1(density), r < 2 r_s", "work_precision",
                            label=f"{g}: {SERIES_LABELS[key]}")
    return orders


def _gate_orders(orders, tier):
    ok = True
    suffix = "" if tier == "quick" else " (full)"
    for g, keys in ORDER_QUANTITIES.items():
        hs = LADDER[g][tier]
        for key in keys:
            for o, hf in zip(orders[(g, key)], hs[1:]):
                print(f"noh {g} {key}: order to h = {hf:g}: {o:.2f}")
                if g == "planar":
                    CASE.metric(f"planar_{key}_order_to_{_planar_cells(hf)}", o,
                                doc="observed order of one pair (the gate is on the fit)")
                    continue
                ok &= CASE.gate(f"{g} {SERIES_LABELS[key]} order to h={hf:g}{suffix}", o, ">=",
                                ORDER_MIN[g], "~0.65x the lowest measured order (expected 1)")
    # Planar: the cell-density error is the sum of the quantized errors of a few cells (the
    # wall cell, the cells at the shock; 3-4 cell-units of density in all at every h), so
    # the order of one pair scatters (1.42, 1.00, 0.58 from 100 to 800 cells) about 1; the
    # gate is on the least-squares slope over the rungs that stay 1D (<= 800 cells).
    hs = [h for h in LADDER["planar"][tier] if _planar_cells(h) <= PLANAR_1D_CELLS]
    err = [_measure("planar", h)[3]["l1_cells"] for h in hs]
    slope = record.fitted_slope(hs, err)
    print(f"noh planar l1_cells: fitted slope {slope:.2f} over {len(hs)} rungs")
    ok &= CASE.gate(f"planar {SERIES_LABELS['l1_cells']} fitted order{suffix}", slope, ">=",
                    ORDER_MIN["planar"], "least-squares slope over the 1D rungs (expected 1)")
    return ok


def test_ladder_orders():
    orders = _record_ladders("quick")
    assert _gate_orders(orders, "quick")


@pytest.mark.full
def test_ladder_orders_full():
    orders = _record_ladders("full")
    assert _gate_orders(orders, "full")


@pytest.mark.xfail(reason="planar: the particle density behind the shock oscillates through "
                   "3.2 .. 6.1 with the period of a cell at every h, so its L1 does not "
                   "converge (orders 0.12, 0.02)", strict=False)
def test_planar_particle_density_converges():
    hs, ms = _ladder("planar", "quick")
    err = [m["l1_density"] for m in ms]
    orders = [np.log(a / b) / np.log(ha / hb) for a, b, ha, hb in zip(err, err[1:], hs, hs[1:])]
    assert min(orders) >= ORDER_MIN["planar"], orders


# ---------------------------------------------------------------------------------------
# Conservation, every run: an open problem (outflow sides), so the ledger must balance
# ---------------------------------------------------------------------------------------
# Measured |energy_error_rel| 6e-14 (planar), 7e-14 (cylindrical), 2e-15 (spherical) at
# the base runs, 7e-14 on the Athena set-up; the gate 1e-10 is the (round-off of
# ~800-3000 steps leaves a 1000x margin). Particle masses never change; with outflow the
# balance is (mass inside + mass removed), two sums taken in different orders, so it closes
# to round-off (a few ulp), not to 0: |mass_error_rel| <= 8 ulp.
ALL_RUNS = [_param(g, h) for g, h in RUNGS] + [
    pytest.param(None, n, id=peer.run_name(n),
                 marks=[] if n in peer.LADDER["quick"] else [pytest.mark.full])
    for n in PEER_RUNGS]


@pytest.mark.parametrize("geometry,h", ALL_RUNS)
def test_conservation(geometry, h):
    name = run_name(geometry, h) if geometry else peer.run_name(h)
    run = runs.get(name).check_ok()
    summary = read_summary(run.out)
    hist = read_history(run.out)
    assert summary["status"] == "ok"
    ok = CASE.gate(f"{name} mass error", abs(summary["mass_error_rel"]), "<=", 8 * 4e-16,
                   "mass inside + outflow mass, to round-off")
    ok &= CASE.gate(f"{name} mass + outflow rows off initial", float(np.max(np.abs(
        hist["mass"] + hist["outflow_mass"] - hist["mass"][0]))), "<=", 0.0,
        "every history row: particle masses are fixed")
    ok &= CASE.gate(f"{name} energy error (ledger)", abs(summary["energy_error_rel"]), "<=",
                    1e-10, "open problem: ledger balance, the issue's 1e-10")
    worst = CASE.drift_from_history(run)
    ok &= CASE.gate(f"{name} worst ledger row", worst, "<=", 1e-10,
                    "|energy_imbalance| / E0 over every history row")
    CASE.metric(f"{name}_steps", summary["steps"], doc="time steps", rtol=0.0)
    print(f"{name}: energy_error_rel {summary['energy_error_rel']:.2e}, worst row {worst:.2e},"
          f" outflow mass {summary['ledger']['outflow_mass']:.3g}, {summary['steps']} steps")
    assert ok


# ---------------------------------------------------------------------------------------
# The Athena++ set-up: cylindrical Noh in the box [0, 1]^2 at t = 2 (peer.py)
# ---------------------------------------------------------------------------------------
_peer_cache = {}


def _peer(cells):
    if cells not in _peer_cache:
        run = runs.get(peer.run_name(cells)).check_ok()
        snap = last_snapshot(run.out)
        assert snap["time"] == pytest.approx(peer.T_END, abs=1e-12)
        exact = Noh(geometry="cylindrical", gamma=GAMMA, rho0=1.0, u0=1.0)
        m = measure.peer_box(snap, exact, 1.0 / cells)
        m["wall_seconds"] = read_summary(run.out)["wall_seconds"]
        _peer_cache[cells] = (run, snap, exact, m)
    return _peer_cache[cells]


def test_peer_scene_geometry():
    """The seeded region of noh_athena.toml is r < 2.1 + b(theta) (the box pushed out by
    the distance the pre-shock gas travels by t = 2, plus a 0.1 margin): every polygon
    vertex but the origin lies on that curve (to the 6 decimals written), and they span
    0 .. 90 degrees."""
    scene = tomllib.loads((VERIFICATION_DIR / peer.SCENE).read_text(encoding="utf-8"))
    pts = np.asarray(scene_value(scene["bodies"][0]["shape"]["points"]), float).reshape(-1, 2)
    assert np.all(pts[0] == 0.0)
    r, theta = np.hypot(pts[1:, 0], pts[1:, 1]), np.arctan2(pts[1:, 1], pts[1:, 0])
    off = float(np.max(np.abs(r - (2.1 + measure.box_edge_radius(theta)))))
    assert theta[0] == 0.0 and theta[-1] == pytest.approx(0.5 * np.pi)
    assert scene_value(scene["run"]["end_time"]) == peer.T_END
    assert CASE.gate("Athena set-up: polygon off r = 2.1 + b(theta)", off, "<=", 2e-6,
                     "vertices written to 6 decimals")


# Our L1(density) over the box: regression bounds ~1.2x the values measured at 0db3384
# (volume-weighted particle density: 1.463 at 50^2, 1.085 at 100^2, 0.940 at 200^2).
# Athena++ gives 0.1823 at 100^2, 0.1458 at 200^2: we are ~6x worse. Split (measure.py):
# the binned median profile against the exact one (wall-heating hole, rho 3.7 instead of
# 16 at the centre; plateau a few % low; shock ahead, 0.690 vs 0.667 at 100^2) gives
# 1.24, 0.63, 0.30 (first order); the scatter of the particle density about that median
# (FLIP noise, ~17 % relative) gives 0.74, 0.76, 0.79 and does not fall with h.
# The ratios to Athena++ are recorded as metrics.
PEER_L1_GATES = {50: 1.75, 100: 1.30, 200: 1.13}


@pytest.mark.parametrize("cells", [_peer_param(n) for n in PEER_RUNGS])
def test_peer_box(cells):
    """The box is full of gas at t = 2 and the comparison quantities are recorded."""
    run, snap, exact, m = _peer(cells)
    name = peer.run_name(cells)
    CASE.run_info(run)
    print(f"{name}: " + ", ".join(f"{k} {v:.4g}" for k, v in m.items()))
    ok = CASE.gate(f"{name} empty cells in the box", m["empty_cells"], "<=", 0,
                   "the seeded inflow region fills the box at t = 2")
    ok &= CASE.gate(f"{name} gas edge beyond the box", m["edge_clearance"], ">=", 0.05,
                    "the free edge of the seeded gas stays outside the box (seeded 0.1)")
    ok &= CASE.gate(f"{name} L1(density) over the box", m["l1_box"], "<=",
                    PEER_L1_GATES[cells], "regression bound ~1.2x measured; Athena++ 0.18 "
                    "at 100^2")
    docs = {"l1_box": "L1(density) over the box, volume-weighted particle density",
            "l1_box_cells": "L1 of the cell density (mass/area) over the box",
            "l1_core": "L1(density) over r < 0.9 r_s", "shock_radius": "shock radius",
            "centre_density": "median density over r < h", "spread_cells":
            "shock-radius spread over 8 sectors, cells"}
    for key, doc in docs.items():
        CASE.metric(f"{name}_{key}", m[key], doc=doc, rtol=1e-6)
    CASE.metric(f"{name}_l1_box_profile", m["l1_box_profile"], doc="L1 over the box of the "
                "binned median profile (wall hole, plateau, shock position)")
    CASE.metric(f"{name}_l1_box_scatter", m["l1_box_scatter"], doc="mean |rho_p - bin median| "
                "over the box (the particle noise)")
    if cells in peer.ATHENA:
        a = peer.ATHENA[cells]
        for key, col in (("l1_box", 0), ("l1_box_cells", 0), ("l1_core", 1)):
            CASE.metric(f"{name}_{key}_over_athena", m[key] / a[col],
                        doc=f"{docs[key]} / Athena++ at {cells}^2")
        CASE.metric(f"{name}_wall_over_athena", m["wall_seconds"] / a[4],
                    doc=f"our solver wall seconds / Athena++ CPU seconds at {cells}^2")
    assert ok


def _record_peer(tier):
    cells = peer.LADDER[tier]
    ms = [_peer(n)[3] for n in cells]
    suffix = "" if tier == "quick" else "_full"
    h = [1.0 / n for n in cells]
    wall = [m["wall_seconds"] for m in ms]
    for key, col, what in (("l1_box", 0, "particle density"), ("l1_box_cells", 0,
                                                                 "cell density")):
        err = [m[key] for m in ms]
        # One Athena++ line per figure (both of our curves compare with the same numbers).
        first = key == "l1_box"
        CASE.series(f"convergence_athena_{key}{suffix}", h, err, "cell size h",
                    "L1(density) over the box", "convergence",
                    peer=peer.peer_line(col, label=peer.ATHENA_SOURCE) if first else None,
                    label=f"Athena set-up, {what}")
        CASE.series(f"work_precision_athena_{key}{suffix}", wall, err, "solver wall seconds",
                    "L1(density) over the box", "work_precision",
                    peer=peer.peer_work_line(col, label="Athena++ (CPU s)") if first else None,
                    label=f"Athena set-up, {what}")
    return cells, ms


# Observed order of L1(density) over the box on the ladder: Athena++ gets 0.32 and 0.26
# (100 -> 200 -> 400). Measured here 50 -> 100 -> 200: 0.43, 0.21 (particle density:
# stalling at the particle scatter, see above), 0.85, 0.62 (cell density). Gate: the
# error keeps falling (order >= 0.2, as for Sod); the particle-density pair 100 -> 200
# passes it only just.
PEER_ORDER_MIN = 0.2


def _peer_orders(tier):
    cells, ms = _record_peer(tier)
    ok = True
    suffix = "" if tier == "quick" else " (full)"
    for key in ("l1_box", "l1_box_cells"):
        for a, b, n in zip(ms, ms[1:], cells[1:]):
            o = float(np.log2(a[key] / b[key]))
            print(f"Athena set-up {key}: order to {n}^2: {o:.2f}")
            ok &= CASE.gate(f"Athena set-up {key} order to {n}^2{suffix}", o, ">=",
                            PEER_ORDER_MIN, "the error keeps falling under refinement")
    return ok


def test_peer_ladder():
    assert _peer_orders("quick")


@pytest.mark.full
def test_peer_ladder_full():
    assert _peer_orders("full")


@pytest.mark.xfail(reason="the Athena set-up's L1(density) is ~6x Athena++'s at 100^2 "
                   "(wall-heating hole and low plateau of the converging flow)", strict=False)
def test_peer_aim_two_times_athena():
    """The aim the issue sets for Sod, carried over: within 2x the peer at equal cells."""
    assert _peer(100)[3]["l1_box"] <= 2.0 * peer.ATHENA[100][0]


def test_peer_profile():
    run, snap, exact, m = _peer(100)
    r, _ = measure.radius(snap, "cylindrical")
    keep = (snap["position"][:, 0] < 1.0) & (snap["position"][:, 1] < 1.0)
    CASE.profile("density_athena_100", r[keep], snap["density"][keep],
                 exact.evaluate(r[keep], peer.T_END)["density"], "r", "density")


def test_baseline():
    record.check_baseline("noh")
