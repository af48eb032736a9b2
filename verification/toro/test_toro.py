"""Toro's Riemann tests 1-5 in a strip: L1 errors against the exact solution on a
resolution ladder, observed orders, x/y symmetry, conservation, 1D-ness.
See README.md in this folder for the measured values and the reasons of every gate.

Measured values quoted in the comments are from revision 0db3384 (1 thread; the same
values at 7a58605).
"""

import tomllib

import numpy as np
import pytest

from verification import runs
from verification.analysis import match_by_initial_position, max_relative_difference
from verification.exact.riemann import RiemannProblem
from verification.inchm_io import mass_bound, mass_constant
from verification.inchm_io import (VERIFICATION_DIR, last_snapshot, read_history,
                                   read_snapshot, read_summary, scene_value, snapshot_files)
from verification.toro.cases import CASES, INTERVAL
from verification.toro.strip import FIELDS, l1_errors, observed_orders
from verification.vv import record

pytestmark = pytest.mark.quick
CASE = record.case("toro")

# Cells over [0, 1]. Quick: ~17 s of solver time on one core; full: 6-10 min more (load).
LADDER = {"quick": [100, 200, 400], "full": [100, 200, 400, 800, 1600]}
for _c in CASES.values():
    for _cells in LADDER["full"]:
        _c.register(_cells, tier="quick" if _cells in LADDER["quick"] else "full")
runs.register("toro1_y", "toro/toro1_y.toml")  # toro1_100 with x and y swapped

SHORT = {"density": "rho", "velocity": "u", "pressure": "p",
         "specific_internal_energy": "e"}

# ---------------------------------------------------------------------------------------
# Gates (measurements at 0db3384 in the comments; README.md has the full tables)
# ---------------------------------------------------------------------------------------
# L1 errors at 400 cells: regression bounds ~1.3x measured (the particle noise moves them
# by ~10 % under small scheme changes; a real loss of accuracy is larger).
# measured: 1: rho 4.04e-3 u 8.36e-3 p 6.33e-3 e 1.30e-2
#           2: rho 1.11e-2 u 9.56e-2 p 2.84e-3 e 1.77e-2
#           3: rho 2.61e-2 u 1.57e-1 p 4.53    e 4.23
#           4: rho 2.33e-1 u 1.43e-1 p 25.3    e 1.67
#           5: rho 7.35e-2 u 1.60e-1 p 12.3    e 6.84
L1_GATES_400 = {
    1: {"density": 5.3e-3, "velocity": 1.1e-2, "pressure": 8.2e-3,
        "specific_internal_energy": 1.7e-2},
    2: {"density": 1.45e-2, "velocity": 0.125, "pressure": 3.7e-3,
        "specific_internal_energy": 2.3e-2},
    3: {"density": 3.4e-2, "velocity": 0.205, "pressure": 5.9,
        "specific_internal_energy": 5.5},
    4: {"density": 0.30, "velocity": 0.185, "pressure": 33.0,
        "specific_internal_energy": 2.2},
    5: {"density": 9.6e-2, "velocity": 0.21, "pressure": 16.0,
        "specific_internal_energy": 8.9},
}

# Bounds the gas defaults of issue 18 (M7 state smoothing, quiet FLIP, splitting) miss, kept
# as they were and reported failing (the test then xfails with the reason).
KNOWN_MISSES = {
    (2, "specific_internal_energy"): (
        "Toro 2 L1(e) at 400 cells: 1.77e-2 before the gas defaults of issue 18, 6.2e-2 .. 8.7e-2 "
        "with them (quiet FLIP alone: 6.2e-2): its relaxation heats the near-vacuum centre, where the "
        "sound speed, and with it the noise switch's threshold, vanishes; the density improves "
        "(1.11e-2 -> 0.98e-2)"),
}

# Observed L1 order on every pair of the ladder: the CI gate is that the error keeps
# falling (order >= 0.2, as for Sod). Exceptions, where the measured order is lower:
# Toro 5 density 0.27, 0.14 (quick pairs; the dense shocked slab next to the stationary
# contact carries particle densities of 4 .. 11.5 against 6 that barely improve with h):
# >= 0.05.
# Toro 2 velocity falls from 3.0e-2 to 1.40e-1 between 100 and 200 cells (order -2.21):
# xfail, see REASON_123 below.
CONVERGES = 0.2
ORDER_GATE_EXCEPTIONS = {(5, "density"): 0.05}

# What a scheme that is first order at discontinuities should show (L1): order 1 at a
# shock and across rarefaction kinks, 1/2 where a contact is smeared (a Lagrangian
# particle carries the contact unsmeared, so >= 1/2 is a modest aim there). Velocity
# and pressure are continuous across a contact, so only shocks and kinks limit them.
# Toro 2 has no shock and no contact: ~1 for every field.
EXPECTED = {n: {"density": 0.5, "velocity": 0.8, "pressure": 0.8,
                "specific_internal_energy": 0.5} for n in (1, 3, 4, 5)}
EXPECTED[2] = {f: 0.8 for f in FIELDS}

REASON_123 = (
    "Toro 2 (123, near vacuum): the low-density fan breaks up in 2D -- transverse velocity "
    "0.30 (15 % of |u|max) from 200 cells on, noise in u of +-0.3; L1(u) 3.0e-2 at 100 "
    "cells, 1.40e-1 at 200; beyond 400 cells every error grows (rho 1.11e-2, 1.28e-2, "
    "2.05e-2 at 400, 800, 1600). Reproduce: inchm run verification/toro/toro2.toml "
    "--set grid.cell=0.005 --set grid.y_max=0.02 --set bodies.0.shape.y_max=0.02 "
    "--set bodies.1.shape.y_max=0.02 (0.4 s), max |v_y| in 0.37 < x < 0.63")
REASON_T5_FINE = (
    "Toro 5 at 800 and 1600 cells: the nearly stationary contact (x = 0.8) breaks up in 2D "
    "-- transverse velocity grows from round-off (1.7e-8 at 400 cells) to 4.3e-2 (800) and "
    "40 (1600, twice |u*|), the two gases interpenetrate, L1(u) rises from 8.7e-2 (800) to "
    "1.23 (1600). Shortest reproducer (28 s): toro5.toml with grid.cell=0.000625, "
    "grid.y_max=bodies.0.shape.y_max=bodies.1.shape.y_max=0.0025, grid.x_min="
    "bodies.0.shape.x_min=0.5, grid.x_max=bodies.1.shape.x_max=1.1, output.times="
    "[0.004,0.008]: max |v_y| 7e-6 at t = 0.004, 13 at t = 0.008")

# 1D-ness: the exact discrete solution of a y-uniform strip between walls stays
# y-uniform; max |v_y| over the sampled interval must stay at round-off. Gate 1e-6 of the
# velocity scale; measured (0db3384) up to 1600 cells: Toro 1 1.2e-11 (scale 1.36),
# Toro 3 2.2e-10 (19.6), Toro 4 2.6e-10 (19.6); Toro 5 1.7e-8 at 400 (then see above).
TRANSVERSE_GATE = 1e-6


# ---------------------------------------------------------------------------------------
# measurements
# ---------------------------------------------------------------------------------------
_cache = {}


def measure(n, cells):
    """Errors, cost and the final snapshot of Toro test n at ``cells`` over [0, 1]."""
    key = (n, cells)
    if key not in _cache:
        c = CASES[n]
        run = runs.get(c.run_name(cells)).check_ok()
        CASE.run_info(run)
        snap = last_snapshot(run.out)
        assert snap["time"] == pytest.approx(c.t_end, abs=1e-12)
        summary = read_summary(run.out)
        x = snap["position"][:, 0]
        inside = (x >= INTERVAL[0]) & (x <= INTERVAL[1])
        _cache[key] = {
            "run": run, "snap": snap, "summary": summary,
            "errors": l1_errors(snap, c.exact, INTERVAL),
            "transverse": float(np.max(np.abs(snap["velocity"][inside, 1]))),
        }
    return _cache[key]


def velocity_scale(n):
    """max |u| of the exact solution over the sampled interval (for relative measures)."""
    c = CASES[n]
    x = np.linspace(*INTERVAL, 20001)
    return float(np.max(np.abs(c.exact.evaluate(x, c.t_end)["velocity"])))


def ladder(n, tier):
    cells = LADDER[tier]
    data = [measure(n, k) for k in cells]
    errs = {f: [d["errors"][f] for d in data] for f in FIELDS}
    wall = [d["summary"]["wall_seconds"] for d in data]
    return cells, errs, wall


def record_ladder(n, tier):
    cells, errs, wall = ladder(n, tier)
    h = [1.0 / k for k in cells]
    for f in FIELDS:
        CASE.series(f"toro{n}_convergence_{SHORT[f]}_{tier}", h, errs[f], "cell size h",
                    f"L1 {f} over [0, 1]", "convergence", label=f"Toro {n} L1 {f}")
        CASE.series(f"toro{n}_work_precision_{SHORT[f]}_{tier}", wall, errs[f],
                    "solver wall seconds (1 thread)", f"L1 {f} over [0, 1]",
                    "work_precision", label=f"Toro {n} L1 {f}")
        for k, e in zip(cells, errs[f]):
            CASE.metric(f"toro{n}_l1_{SHORT[f]}_{k}", e,
                        doc=f"Toro {n}: L1 {f} over [0, 1] at {k} cells", rtol=1e-6)
        for o, k in zip(observed_orders(cells, errs[f]), cells[1:]):
            CASE.metric(f"toro{n}_order_{SHORT[f]}_{k}", o,
                        doc=f"Toro {n}: observed L1 order of {f}, {k // 2} -> {k} cells")
    for k in cells:
        s = measure(n, k)["summary"]
        CASE.metric(f"toro{n}_steps_{k}", s["steps"], doc=f"Toro {n}: steps at {k} cells",
                    rtol=0.0)
    return cells, errs


#: Known failures, by tier: test number -> reason (the tests are xfail, strict).
KNOWN = {"quick": {2: REASON_123}, "full": {2: REASON_123, 5: REASON_T5_FINE}}


def _params(tier):
    """Test numbers, xfail (strict) where a known failure of the solver shows."""
    out = []
    for n in sorted(CASES):
        reason = KNOWN[tier].get(n)
        marks = [pytest.mark.xfail(strict=True, reason=reason)] if reason else []
        out.append(pytest.param(n, marks=marks, id=f"toro{n}"))
    return out


def check(n, tier, name, value, op, limit, doc):
    """A gate for the report, or (in a known failure, which must not block blessing the
    passing gates) the bare comparison."""
    if n in KNOWN[tier]:
        return {"<=": value <= limit, ">=": value >= limit}[op]
    return CASE.gate(name, value, op, limit, doc)


# ---------------------------------------------------------------------------------------
# set-up check: the ends of the grid stay out of the sampled interval
# ---------------------------------------------------------------------------------------
def _bodies_along_x(data):
    """(x_min, x_max, rho, u, p) of the bodies, left to right."""
    out = []
    for b in data["bodies"]:
        s = b["shape"]
        out.append((scene_value(s["x_min"]), scene_value(s["x_max"]), scene_value(b["density"]),
                    scene_value(b.get("velocity", [0, 0]))[0], scene_value(b["pressure"])))
    return sorted(out)


@pytest.mark.parametrize("n", sorted(CASES))
def test_ends_do_not_reach_sampled_interval(n):
    """Independent of the solver: from the exact solution, whatever a wall or piston at an
    end of the grid sends into the gas stays outside [0, 1] (with 3 cells of the coarsest
    grid to spare) until t_end, and the Riemann fan does not reach the ends.

    A wall next to a state moving at u sends the wave of the mirror Riemann problem
    (rho, -u, p | rho, u, p); its leading edge is a shock or a rarefaction head. A piston
    must move with the gas next to it (a wave of zero strength), and its start-up
    transient leaves at the characteristic speed u -+ a, which is then the front."""
    c = CASES[n]
    with open(VERIFICATION_DIR / c.scene, "rb") as f:
        data = tomllib.load(f)
    bounds, bodies = data["boundaries"], _bodies_along_x(data)
    margin = 3.0 / LADDER["quick"][0]
    t, fan = c.t_end, c.exact.wave_speeds()
    x0 = c.exact.x0
    assert bodies[0][0] == c.grid[0] and bodies[-1][1] == c.grid[1]
    for side, (edge, (_, _, rho, u, p)) in (("x_min", (c.grid[0], bodies[0])),
                                           ("x_max", (c.grid[1], bodies[-1]))):
        low = side == "x_min"
        kind = bounds[side]
        if kind == "wall":
            if low:
                mirror = RiemannProblem(rho_l=rho, u_l=-u, p_l=p, rho_r=rho, u_r=u, p_r=p,
                                        gamma=1.4, x0=edge)
                front = edge + mirror.wave_speeds()["right_head"] * t if u != 0 else edge
            else:
                mirror = RiemannProblem(rho_l=rho, u_l=u, p_l=p, rho_r=rho, u_r=-u, p_r=p,
                                        gamma=1.4, x0=edge)
                front = edge + mirror.wave_speeds()["left_head"] * t if u != 0 else edge
        elif kind == "piston":
            v = scene_value(bounds[f"{side}_velocity"]) * (1.0 if low else -1.0)  # + = into the domain
            assert v == pytest.approx(u, rel=1e-12), f"{side}: piston must move with the gas"
            a = np.sqrt(1.4 * p / rho)
            front = edge + (u + a if low else u - a) * t
        else:
            pytest.fail(f"{side}: unexpected boundary {kind}")
        fan_edge = x0 + (fan["left_head"] if low else fan["right_head"]) * t
        print(f"Toro {n} {side} ({kind}): front at t_end {front:.4f}, fan edge {fan_edge:.4f}")
        # a wall next to gas at rest sends nothing (front = the wall itself) until the fan
        # arrives; it only has to bound the sampled interval
        spare = margin if front != edge else 0.0
        if low:
            assert front <= INTERVAL[0] - spare and front < fan_edge
            assert fan_edge > edge + margin
        else:
            assert front >= INTERVAL[1] + spare and front > fan_edge
            assert fan_edge < edge - margin


# ---------------------------------------------------------------------------------------
# accuracy
# ---------------------------------------------------------------------------------------
@pytest.mark.parametrize("n", sorted(CASES))
def test_l1_errors_quick(n):
    """L1 errors at 400 cells within their regression bounds (ladder recorded)."""
    cells, errs = record_ladder(n, "quick")
    k = cells.index(400)
    for f in FIELDS:
        print(f"Toro {n} L1 {f}: " + ", ".join(f"{e:.3e}" for e in errs[f])
              + f" at {cells}; orders " + ", ".join(
                  f"{o:.2f}" for o in observed_orders(cells, errs[f])))
    missed = []
    for f in FIELDS:
        if (n, f) in KNOWN_MISSES and errs[f][k] > L1_GATES_400[n][f]:
            missed.append(f)  # the bound stays as it was; the miss is an xfail with its reason
            continue
        assert CASE.gate(f"Toro {n} L1({f}) at 400 cells", errs[f][k], "<=",
                         L1_GATES_400[n][f], "regression bound ~1.3x the value measured "
                         "at 0db3384"), f
    if missed:
        pytest.xfail("; ".join(KNOWN_MISSES[(n, f)] for f in missed))


def _order_gate(n, f):
    return ORDER_GATE_EXCEPTIONS.get((n, f), CONVERGES)


@pytest.mark.parametrize("n", _params("quick"))
def test_errors_fall_quick(n):
    """Every L1 error falls on every pair of the quick ladder (order >= 0.2; see above)."""
    cells, errs, _ = ladder(n, "quick")
    ok = True
    for f in FIELDS:
        for o, k in zip(observed_orders(cells, errs[f]), cells[1:]):
            ok &= check(n, "quick", f"Toro {n} L1({f}) order {k // 2}->{k}", o, ">=",
                        _order_gate(n, f), "the error keeps falling under refinement")
    assert ok


@pytest.mark.full
@pytest.mark.parametrize("n", _params("full"))
def test_errors_fall_full(n):
    cells, errs = record_ladder(n, "full")
    ok = True
    for f in FIELDS:
        orders = observed_orders(cells, errs[f])
        print(f"Toro {n} L1 {f}: " + ", ".join(f"{e:.3e}" for e in errs[f])
              + "; orders " + ", ".join(f"{o:.2f}" for o in orders))
        for o, k in zip(orders, cells[1:]):
            ok &= check(n, "full", f"Toro {n} L1({f}) order {k // 2}->{k} (full)", o, ">=",
                        _order_gate(n, f), "the error keeps falling under refinement")
    assert ok


def _expected_params():
    """(n, field) pairs, xfail (not strict: an aim) where the order on the finest quick
    pair (200 -> 400) is below the expectation (measured at 0db3384)."""
    short = {  # measured order 200 -> 400 where below EXPECTED
        (1, "pressure"): 0.60, (2, "density"): 0.52, (2, "velocity"): 0.55,
        (2, "pressure"): 0.59, (2, "specific_internal_energy"): 0.59,
        (4, "velocity"): 0.74, (4, "pressure"): 0.45, (5, "density"): 0.14,
        (5, "pressure"): 0.34}
    out = []
    for n in sorted(CASES):
        for f in FIELDS:
            marks = []
            if (n, f) in short:
                marks.append(pytest.mark.xfail(strict=False, reason=(
                    f"order {short[(n, f)]:.2f} measured at 0db3384, expected "
                    f">= {EXPECTED[n][f]}: particle noise behind shocks and in the "
                    "low-density fan does not shrink with h")))
            out.append(pytest.param(n, f, marks=marks, id=f"toro{n}-{SHORT[f]}"))
    return out


@pytest.mark.parametrize("n,field", _expected_params())
def test_expected_order(n, field):
    """The observed order on the finest quick pair reaches the expectation for the test."""
    cells, errs, _ = ladder(n, "quick")
    order = observed_orders(cells, errs[field])[-1]
    assert order >= EXPECTED[n][field], f"{order:.2f}"


@pytest.mark.parametrize("n", _params("quick"))
def test_stays_one_dimensional_quick(n):
    scale = velocity_scale(n)
    ok = True
    for k in LADDER["quick"]:
        v = measure(n, k)["transverse"] / scale
        CASE.metric(f"toro{n}_transverse_velocity_{k}", v,
                    doc=f"Toro {n}: max |v_y| / max |u_exact| over [0, 1] at {k} cells")
        ok &= check(n, "quick", f"Toro {n} transverse velocity at {k} cells", v, "<=",
                    TRANSVERSE_GATE, "a y-uniform strip stays y-uniform (round-off)")
    assert ok


@pytest.mark.full
@pytest.mark.parametrize("n", _params("full"))
def test_stays_one_dimensional_full(n):
    scale = velocity_scale(n)
    ok = True
    for k in LADDER["full"]:
        v = measure(n, k)["transverse"] / scale
        CASE.metric(f"toro{n}_transverse_velocity_{k}", v,
                    doc=f"Toro {n}: max |v_y| / max |u_exact| over [0, 1] at {k} cells")
        ok &= check(n, "full", f"Toro {n} transverse velocity at {k} cells (full)", v,
                    "<=", TRANSVERSE_GATE, "a y-uniform strip stays y-uniform (round-off)")
    assert ok


# ---------------------------------------------------------------------------------------
# symmetry, conservation, positivity
# ---------------------------------------------------------------------------------------
def test_xy_symmetry():
    """toro1_y is toro1 (100 cells) with x and y swapped: the same particles to round-off
    (gate 1e-12 relative; measured values in the README)."""
    rx, ry = runs.get(CASES[1].run_name(100)).check_ok(), runs.get("toro1_y").check_ok()
    fx, fy = snapshot_files(rx.out), snapshot_files(ry.out)
    x0, x1 = read_snapshot(fx[0]), read_snapshot(fx[-1])
    y0, y1 = read_snapshot(fy[0]), read_snapshot(fy[-1])
    spacing = 0.01 / 4
    ix = match_by_initial_position(x0, x1, spacing)
    iy = match_by_initial_position(y0, y1, spacing, swap=True)
    assert len(ix) == len(iy) == len(x1["id"]) == len(y1["id"])
    px, py = x1["position"][ix], y1["position"][iy][:, ::-1]
    vx, vy = x1["velocity"][ix], y1["velocity"][iy][:, ::-1]
    diffs = {"position": max_relative_difference(px, py, scale=1.45),  # tube length
             "velocity": max_relative_difference(vx, vy, scale=np.abs(vx).max())}
    for f in ("density", "pressure", "specific_internal_energy"):
        diffs[f] = max_relative_difference(x1[f][ix], y1[f][iy])
    print("Toro 1 x/y symmetry, max relative differences:", diffs)
    ok = True
    for f, d in diffs.items():
        CASE.metric(f"toro1_xy_symmetry_{f}", d, doc="max relative x/y difference")
        ok &= CASE.gate(f"Toro 1 x/y symmetry {f}", d, "<=", 1e-12,
                        "x- and y-runs agree to round-off")
    assert ok


def _conservation(n, cells, tag=""):
    run = measure(n, cells)["run"]
    summary = measure(n, cells)["summary"]
    hist = read_history(run.out)
    assert summary["status"] == "ok"
    ok = CASE.gate(f"Toro {n} {cells} cells mass error{tag}", abs(summary["mass_error_rel"]),
                   "<=", mass_bound(summary), "particles carry fixed mass (split children: round-off)")
    ok &= mass_constant(hist, summary)
    # closed tube (Toro 5: a piston, whose work is in the ledger): energy to round-off
    ok &= CASE.gate(f"Toro {n} {cells} cells energy error{tag}",
                    abs(summary["energy_error_rel"]), "<=", 1e-12,
                    "total energy (ledger-corrected) to round-off")
    drift = CASE.drift_from_history(run)
    ok &= CASE.gate(f"Toro {n} {cells} cells worst ledger row{tag}", drift, "<=", 1e-12,
                    "energy imbalance of every history row / E0")
    ok &= CASE.gate(f"Toro {n} {cells} cells energy floors{tag}",
                    summary["ledger"]["energy_floor_count"], "<=", 0,
                    "no E >= 0 floor applied")
    snap = measure(n, cells)["snap"]
    for f in ("density", "specific_internal_energy", "pressure"):
        ok &= bool(np.all(np.isfinite(snap[f])) and np.min(snap[f]) > 0.0)
    return ok


@pytest.mark.parametrize("n", sorted(CASES))
def test_conservation_quick(n):
    """Mass exact, energy to 1e-12 (measured <= 7e-14), no floors, positive state."""
    assert all([_conservation(n, k) for k in LADDER["quick"]])


@pytest.mark.full
@pytest.mark.parametrize("n", sorted(CASES))
def test_conservation_full(n):
    assert all([_conservation(n, k, " (full)") for k in LADDER["full"][3:]])


def test_profiles():
    """Profiles at 200 cells against the exact solution, for the report (one particle row
    of the strip: all rows agree to round-off except where the flow breaks up in 2D)."""
    for n, c in CASES.items():
        snap = measure(n, 200)["snap"]
        x, y = snap["position"][:, 0], snap["position"][:, 1]
        row = (y < 0.5 / 200) & (x >= INTERVAL[0]) & (x <= INTERVAL[1])  # first row
        order = np.argsort(x[row])
        xs = x[row][order]
        exact = c.exact.evaluate(xs, c.t_end)
        for f in FIELDS:
            q = snap[f][:, 0] if snap[f].ndim == 2 else snap[f]
            CASE.profile(f"toro{n}_{SHORT[f]}_200", xs, q[row][order], exact[f], "x", f)


def test_baseline():
    record.check_baseline("toro")
