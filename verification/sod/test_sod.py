"""Sod's shock tube at 128 cells: L1 errors against the exact Riemann
solution, x/y symmetry, conservation.  See README.md in this folder."""

import numpy as np
import pytest

from verification import runs
from verification.analysis import (l1_error, match_by_initial_position,
                                   max_relative_difference)
from verification.exact.riemann import RiemannProblem
from verification.inchm_io import mass_bound, mass_constant
from verification.inchm_io import (read_history, read_snapshot, read_summary,
                                   snapshot_files)
from verification.vv import record

pytestmark = pytest.mark.quick
CASE = record.case("sod")

runs.register("sod_x", "sod/sod_x.toml")
runs.register("sod_y", "sod/sod_y.toml")

# Resolution ladder along x (the strip stays 4 cells wide, so the cost is that of a
# 1D run): quick tier 64..512 cells (128 is sod_x itself), full tier up to 2048.
LADDER = {"quick": [64, 128, 256, 512], "full": [64, 128, 256, 512, 1024, 2048]}


def _ladder_sets(cells):
    h = 1.0 / cells
    strip = 4 * h
    return [f"grid.cell={h!r}", f"grid.y_max={strip!r}",
            f"bodies.0.shape.y_max={strip!r}", f"bodies.1.shape.y_max={strip!r}"]


def _ladder_name(cells):
    return "sod_x" if cells == 128 else f"sod_x_{cells}"


for _tier, _cells in LADDER.items():
    for _n in _cells:
        if _n != 128:
            runs.register(_ladder_name(_n), "sod/sod_x.toml", sets=_ladder_sets(_n),
                          tier="quick" if _n in LADDER["quick"] else "full")

# Athena++ (HLLC, PLM, VL2, CFL 0.8) on this problem, measured on a 2-core Debian 12
# machine (shared/reference/peer_baselines.md): cells -> (L1 density, velocity, pressure,
# CPU seconds, middle of the measured range).
ATHENA = {128: (3.948e-3, 6.853e-3, 2.663e-3, 0.003), 256: (2.141e-3, 3.246e-3, 1.271e-3, 0.0075),
          512: (1.213e-3, 1.493e-3, 5.933e-4, 0.027), 1024: (6.621e-4, 6.727e-4, 2.719e-4, 0.09)}

T_END = 0.25
CELL = 0.0078125  # 1/128, the cell of both scenes
EXACT = RiemannProblem(rho_l=1.0, u_l=0.0, p_l=1.0, rho_r=0.125, u_r=0.0,
                       p_r=0.1, gamma=1.4, x0=0.0)

# Peer-code line: Athena++ (2nd-order Godunov, HLLC + PLM) measured
# L1(density) = 3.95e-3 on this problem at 128 cells.
ATHENA_L1_DENSITY = 3.95e-3
# The aim of the issue: within 2x Athena.  NOT met yet (we measure 9.19e-3,
# 2.3x Athena, rev. 2dc67e7; the excess is FLIP particle noise on the
# plateaus; see README.md for the smoothing variants).
AIM_L1_DENSITY = 2.0 * ATHENA_L1_DENSITY

# CI gates: honest regression bounds, ~1.3x the values measured at
# revision 2dc67e7 (density 9.19e-3, velocity 3.38e-2, pressure 1.33e-2);
# they catch a real loss of accuracy, not round-off or small scheme tweaks.
L1_GATES = {"density": 1.2e-2, "velocity": 4.5e-2, "pressure": 1.7e-2}


def _l1_errors(name, axis):
    run = runs.get(name).check_ok()
    CASE.run_info(run)
    snap = read_snapshot(snapshot_files(run.out)[-1])
    assert snap["time"] == pytest.approx(T_END, abs=1e-12)
    x = snap["position"][:, axis]
    exact = EXACT.evaluate(x, snap["time"])
    return {
        "density": l1_error(snap["density"], exact["density"]),
        "velocity": l1_error(snap["velocity"][:, axis], exact["velocity"]),
        "pressure": l1_error(snap["pressure"], exact["pressure"]),
    }


@pytest.mark.parametrize("name,axis", [("sod_x", 0), ("sod_y", 1)])
@pytest.mark.parametrize("field", ["density", "velocity", "pressure"])
def test_l1_error(name, axis, field):
    err = _l1_errors(name, axis)[field]
    print(f"{name}: L1({field}) = {err:.4e} (gate {L1_GATES[field]:.2e})")
    CASE.metric(f"{name}_l1_{field}", err, doc=f"L1 {field} error at 128 cells",
                rtol=1e-6)
    assert CASE.gate(f"{name} L1({field}) at 128 cells", err, "<=", L1_GATES[field],
                     "regression bound ~1.3x the value measured at 2dc67e7",
                     headline=name == "sod_x" and field == "density")


def _ladder(tier):
    cells = [n for n in LADDER[tier]]
    errs = {f: [] for f in ("density", "velocity", "pressure")}
    wall = []
    for n in cells:
        e = _l1_errors(_ladder_name(n), 0)
        for f in errs:
            errs[f].append(e[f])
        wall.append(read_summary(runs.get(_ladder_name(n)).out)["wall_seconds"])
    return cells, errs, wall


def _record_ladder(tier):
    cells, errs, wall = _ladder(tier)
    h = [1.0 / n for n in cells]
    peer_cells = [n for n in sorted(ATHENA)]
    for k, f in enumerate(("density", "velocity", "pressure")):
        peer_h = {"label": f"Athena++ HLLC/PLM L1 {f}", "x": [1.0 / n for n in peer_cells],
                  "y": [ATHENA[n][k] for n in peer_cells]}
        peer_t = {"label": f"Athena++ L1 {f} (CPU s)", "x": [ATHENA[n][3] for n in peer_cells],
                  "y": [ATHENA[n][k] for n in peer_cells]}
        CASE.series(f"convergence_{f}_{tier}", h, errs[f], "cell size h", "L1 error",
                    "convergence", peer=peer_h, label=f"L1 {f}")
        CASE.series(f"work_precision_{f}_{tier}", wall, errs[f], "solver wall seconds",
                    "L1 error", "work_precision", peer=peer_t, label=f"L1 {f}")
        for a, b, n in zip(errs[f], errs[f][1:], cells[1:]):
            CASE.metric(f"order_{f}_{n}", np.log2(a / b), doc=f"observed L1 order of {f} "
                        f"from {n // 2} to {n} cells")
    return cells, errs


# Observed L1 orders on the ladder. For a solution with a shock and a contact the expected
# L1 order is about 1 at the shock and 1/2 (first-order smearing) to 2/3 at the contact, so
# the density error, dominated by the contact, should converge at >= 0.5. Measured at
# 7a58605 (quick ladder 64..512): density 0.77, 0.62, 0.45 -- the last pair is BELOW 0.5:
# the FLIP particle noise on the plateaus next to the contact does not shrink with h as fast
# as the smearing does. The hard CI gate is that every error keeps falling (order >= 0.2
# on every pair: a scheme that stops converging fails); the 0.5 expectation is kept as an
# xfail test so it shows XPASS once reached.
CONVERGES = 0.2
EXPECTED_DENSITY_ORDER = 0.5


def _orders(errs):
    return {f: [float(np.log2(a / b)) for a, b in zip(e, e[1:])] for f, e in errs.items()}


def test_ladder_orders():
    """Every L1 error falls under refinement (order >= 0.2 on every pair of the ladder)."""
    cells, errs = _record_ladder("quick")
    for f, orders in _orders(errs).items():
        print(f"L1 {f}: {['%.3e' % e for e in errs[f]]}, orders {['%.2f' % o for o in orders]}")
        for o, n in zip(orders, cells[1:]):
            assert CASE.gate(f"L1({f}) order {n // 2}->{n} cells", o, ">=", CONVERGES,
                             "the error keeps falling under refinement"), f"{f} {n}: {o:.2f}"
    ratio = errs["density"][cells.index(512)] / ATHENA[512][0]
    CASE.metric("density_l1_512_over_athena", ratio, doc="L1(density) / Athena++ at 512 cells")


@pytest.mark.xfail(reason="density L1 order 256->512 is 0.45 (FLIP plateau noise), below the "
                   "0.5 expected at a contact", strict=False)
def test_density_order_at_contact_expectation():
    cells, errs = _ladder("quick")
    order = _orders(errs)["density"][-1]
    assert order >= EXPECTED_DENSITY_ORDER


# Full tier, 1024 -> 2048 cells: L1 density 3.65e-3 -> 3.33e-3 (order 0.13; the orders fall
# 0.77, 0.62, 0.45, 0.26, 0.13 from 64 cells) and pressure 5.66e-3 -> 5.24e-3 (0.11): both sit
# on a floor (FLIP noise, the smeared contact), first measured this stop; the velocity keeps
# falling (0.79). That pair of density and pressure is a strict xfail below; the rest is gated.
FLOOR_PAIR, FLOOR_FIELDS = 2048, ("density", "pressure")


@pytest.mark.full
def test_ladder_orders_full():
    cells, errs = _record_ladder("full")
    for f in ("density", "velocity", "pressure"):
        orders = [np.log2(a / b) for a, b in zip(errs[f], errs[f][1:])]
        for o, n in zip(orders, cells[1:]):
            if f in FLOOR_FIELDS and n == FLOOR_PAIR:
                CASE.metric(f"L1({f}) order {n // 2}->{n} cells (full) [xfail]", o,
                            doc=f"gate >= {CONVERGES} not met: expected failure")
                continue
            assert CASE.gate(f"L1({f}) order {n // 2}->{n} cells (full)", o, ">=", CONVERGES,
                             "the error keeps falling under refinement")
    for n in (128, 256, 512, 1024):
        CASE.metric(f"density_l1_over_athena_{n}", errs["density"][cells.index(n)] /
                    ATHENA[n][0], doc=f"L1(density) / Athena++ at {n} cells (aim <= 2)")


@pytest.mark.full
@pytest.mark.xfail(strict=True, reason="L1 1024 -> 2048 cells: density order 0.13 (3.65e-3 -> 3.33e-3), "
                   "pressure 0.11 (5.66e-3 -> 5.24e-3): a floor; the velocity keeps falling (0.79)")
def test_density_and_pressure_keep_falling_to_2048_full():
    cells, errs = _record_ladder("full")
    k = cells.index(FLOOR_PAIR)
    assert all(np.log2(errs[f][k - 1] / errs[f][k]) >= CONVERGES for f in FLOOR_FIELDS)


def test_l1_density_aim_two_times_athena():
    """L1(density) <= 2x Athena++ (7.9e-3) at 128 cells. Pure FLIP gave 9.2e-3; the gas defaults
    of issue 18 (M7 state smoothing, quiet FLIP) 6.1e-3."""
    err = _l1_errors("sod_x", 0)["density"]
    assert CASE.gate("Sod L1(density) at 128 cells", err, "<=", AIM_L1_DENSITY, "2x Athena++ (aim)")


def test_xy_symmetry():
    """The y-run is the x-run with x and y swapped, to round-off.

    Particles are paired by their initial lattice position (swapped for the
    y-run).  The two runs do the same arithmetic on transposed data, only
    the order of some sums differs, so the differences are round-off:
    measured (rev. 2dc67e7) max relative 1.9e-13 (density), 2.7e-13
    (pressure), positions 1.9e-15 absolute.  Gate 1e-12 relative.
    """
    rx, ry = runs.get("sod_x").check_ok(), runs.get("sod_y").check_ok()
    fx, fy = snapshot_files(rx.out), snapshot_files(ry.out)
    x0, x1 = read_snapshot(fx[0]), read_snapshot(fx[-1])
    y0, y1 = read_snapshot(fy[0]), read_snapshot(fy[-1])
    ix = match_by_initial_position(x0, x1, CELL / 4)
    iy = match_by_initial_position(y0, y1, CELL / 4, swap=True)
    assert len(ix) == len(iy)
    px, py = x1["position"][ix], y1["position"][iy][:, ::-1]
    vx, vy = x1["velocity"][ix], y1["velocity"][iy][:, ::-1]
    diffs = {
        "position": max_relative_difference(px, py, scale=1.0),  # extent 1
        "velocity": max_relative_difference(vx, vy, scale=np.abs(vx).max()),
    }
    for f in ("density", "pressure", "specific_internal_energy"):
        diffs[f] = max_relative_difference(x1[f][ix], y1[f][iy])
    print("x/y symmetry, max relative differences:", diffs)
    for f, d in diffs.items():
        assert CASE.gate(f"x/y symmetry {f}", d, "<=", 1e-12,
                         "x- and y-runs agree to round-off"), f"{f}: {d:.3e}"


@pytest.mark.parametrize("name", ["sod_x", "sod_y"])
def test_conservation(name):
    """Closed tube (walls): mass exact, total energy to round-off.

    Measured (rev. 2dc67e7) energy_error_rel 3.9e-15 (x), 3.6e-15 (y); the
    gate 1e-12 allows the round-off of ~300 steps over 2048 particles with
    a wide margin."""
    run = runs.get(name).check_ok()
    summary = read_summary(run.out)
    hist = read_history(run.out)
    assert summary["status"] == "ok"
    assert CASE.gate(f"{name} mass error", abs(summary["mass_error_rel"]), "<=", mass_bound(summary),
                     "particles carry fixed mass (split children share theirs: round-off)")
    assert mass_constant(hist, summary)
    assert CASE.gate(f"{name} energy error", abs(summary["energy_error_rel"]), "<=", 1e-12,
                     "closed tube: total energy to round-off")
    drift = CASE.drift_from_history(run)
    assert CASE.gate(f"{name} worst ledger row", drift, "<=", 1e-12,
                     "energy imbalance of every history row / E0")
    CASE.metric(f"{name}_steps", summary["steps"], doc="time steps", rtol=0.0)


def test_profiles():
    """Density, velocity and pressure at 256 cells against the exact solution (report)."""
    run = runs.get(_ladder_name(256)).check_ok()
    snap = read_snapshot(snapshot_files(run.out)[-1])
    x = snap["position"][:, 0]
    exact = EXACT.evaluate(x, snap["time"])
    CASE.profile("density_256", x, snap["density"], exact["density"], "x", "density")
    CASE.profile("pressure_256", x, snap["pressure"], exact["pressure"], "x", "pressure")
    CASE.profile("velocity_256", x, snap["velocity"][:, 0], exact["velocity"], "x", "velocity")


def test_baseline():
    record.check_baseline("sod")
