"""Manufactured solution (M2, M3): observed orders of the gas-dynamic scheme on a smooth,
nonlinear solution with a momentum source applied at the particles, planar and axisymmetric.

See README.md for the solution, the source, the expected orders and where the claim stops.
Gates (the issue's): observed order >= 1.8 on the two finest pairs for particle velocity and
node quantities (node velocity, node density), viscosity off, quarter-point layout, small
amplitude; time order >= 1.8 at a fixed grid. Reported and not gated to pass: particle
density and energy (first order at quarter points, as the spec says), the default viscosity,
large amplitude (particles cross cells), a long run, a perturbed layout. The axisymmetric gates
hold in L1 since the radial GIMP weights became volume averages (the axis defect this case found,
README); L2/Linf still stall in the first cell next to the axis and the time order there is
low: those are strict xfails, so a fix turns them into passes that must be acknowledged.
"""

from __future__ import annotations

import numpy as np
import pytest

from verification import runs
from verification.inchm_io import last_snapshot
from verification.mms import mms
from verification.mms.grid_ops import NodeGrid
from verification.vv import record

CASE = record.case("mms")
AMPLITUDE = 1e-4  # the scenes' value: the largest displacement 1.71 A is 0.09 of h/4 at 128 cells
GEOMETRIES = ("planar", "axisymmetric")
LADDER = {"quick": (16, 32, 64, 128), "full": (16, 32, 64, 128, 256)}
# Variants reported beside the gated study (planar unless noted; cells 16..128, quick tier).
VARIANTS = {
    "viscosity": (["viscosity.linear=0.2", "viscosity.quadratic=2.0"], GEOMETRIES,
                  "the scenes' default artificial viscosity (linear 0.2, quadratic 2)"),
    "large_amplitude": (["body_force.amplitude=0.02"], ("planar",),
                        "A = 0.02: the particles move 0.034 cm, 2.2 to 4.4 cells at 64..128 cells"),
    "long_time": (["body_force.amplitude=0.02", "run.end_time=1.375"], ("planar",),
                  "A = 0.02 for 1.375 us (1.4 periods): cells crossed back and forth"),
    "perturbed": (["bodies.0.perturbation=0.1"], ("planar",),
                  "initial positions jittered by up to 10 % of the particle spacing"),
}
VARIANT_LADDER = (16, 32, 64, 128)
# Time study at a fixed grid (64 cells): cfl ladder against a tiny-step reference.
TIME_CELLS, TIME_CFL, TIME_REF_CFL = 64, (0.8, 0.4, 0.2, 0.1), 0.0125

# Gates. Measured at revisions 7a58605 and 94f3b1f (+ this change, identical), planar, 16..128 cells (see README):
# particle velocity L1/L2/Linf orders 1.98/1.98/1.97 and node velocity 1.98/1.97/1.96, node
# density 1.99 on the finest pair; the gate is 1.8 (aim 1.95), kept as is.
ORDER_GATE = 1.8
GATED_FIELDS = ("velocity", "node_velocity", "node_density")
# Time orders measured at 64 cells, planar: velocity 2.24, 2.38, 2.97; density 2.08, 2.05, 2.06.
TIME_ORDER_GATE = 1.8
AXIS_DEFECT = ("axisymmetric L2/Linf stall in the first cell next to the axis (velocity Linf "
               "0.027, 0.019, 0.015 of the amplitude at 32, 64, 128 cells) although L1 is second "
               "order since the volume-averaged radial weights (README, 'Where the claim stops')")


def _scene(geometry):
    return f"mms/mms_{geometry}.toml"


def _name(geometry, cells, variant="base", extra=""):
    return f"mms_{geometry}_{variant}_{cells}{extra}"


def _cell_set(cells):
    return [f"grid.cell={1.0 / cells!r}"]


for _tier, _ladder in LADDER.items():
    for _g in GEOMETRIES:
        for _n in _ladder:
            if _tier == "full" and _n in LADDER["quick"]:
                continue
            runs.register(_name(_g, _n), _scene(_g), sets=_cell_set(_n), tier=_tier)
for _v, (_sets, _geoms, _doc) in VARIANTS.items():
    for _g in _geoms:
        for _n in VARIANT_LADDER:
            runs.register(_name(_g, _n, _v), _scene(_g), sets=_cell_set(_n) + _sets)
for _g in GEOMETRIES:
    for _c in TIME_CFL + (TIME_REF_CFL,):
        runs.register(_name(_g, TIME_CELLS, "time", f"_cfl{_c}"), _scene(_g),
                      sets=_cell_set(TIME_CELLS) + [f"run.cfl={_c}"])
# The axisymmetric time study again with numerics.half_step_velocity = "reprojected" (docs/scheme.md).
REPROJECTED = ["numerics.half_step_velocity=reprojected"]
for _c in TIME_CFL + (TIME_REF_CFL,):
    runs.register(_name("axisymmetric", TIME_CELLS, "time_reprojected", f"_cfl{_c}"), _scene("axisymmetric"),
                  sets=_cell_set(TIME_CELLS) + [f"run.cfl={_c}"] + REPROJECTED)


def _amplitude(sets):
    for s in sets:
        if s.startswith("body_force.amplitude="):
            return float(s.split("=", 1)[1])
    return AMPLITUDE


_measured = {}


def _measure(geometry, cells, variant="base"):
    key = (geometry, cells, variant)
    if key not in _measured:
        name = _name(geometry, cells, variant)
        run = runs.get(name).check_ok()
        CASE.run_info(run)
        sets = VARIANTS[variant][0] if variant in VARIANTS else []
        _measured[key] = mms.measure(run.out, mms.exact_for(_amplitude(sets), geometry), cells)
    return _measured[key]


def _ladder_study(geometry, ladder, variant, tier):
    """Errors and orders of every field and norm over a ladder; recorded; returns orders."""
    res = [_measure(geometry, n, variant) for n in ladder]
    h = [1.0 / n for n in ladder]
    tag = f"{geometry}_{variant}_{tier}"
    found = {}
    for field in res[0]["errors"]:
        for norm in mms.NORMS:
            errs = [r["errors"][field][norm] for r in res]
            orders = mms.orders(errs)
            found[(field, norm)] = orders
            print(f"{tag} {field:13s} {norm:4s} " + " ".join(f"{e:.3e}" for e in errs) +
                  "  orders " + " ".join(f"{o:.2f}" for o in orders))
            for n, e in zip(ladder, errs):
                # Regression baseline (rtol 1e-6: the runs are bitwise reproducible for one
                # thread) on the two finest grids of the gated ladders and on the finest grid's
                # velocity and density L1 of the variants; the rest is reported only.
                baseline = (n in ladder[-2:]) if variant == "base" else (
                    n == ladder[-1] and norm == "L1" and field in ("velocity", "density"))
                CASE.metric(f"{tag}_{field}_{norm}_{n}", e, doc=f"{norm} error of {field} at {n} "
                            f"cells ({geometry}, {variant}), relative to the exact perturbation",
                            rtol=1e-6 if baseline else None)
            for n, o in zip(ladder[1:], orders):
                CASE.metric(f"{tag}_{field}_{norm}_order_{n}", o,
                            doc=f"observed {norm} order of {field}, {n // 2} -> {n} cells")
            if norm != "L2":
                CASE.series(f"convergence_{tag}_{field}_{norm}", h, errs, "cell size h",
                            f"{norm} error / max exact perturbation", "convergence",
                            label=f"{field} {norm}")
    wall = [r["wall_seconds"] for r in res]
    CASE.series(f"work_precision_{tag}_velocity", wall, [r["errors"]["velocity"]["L1"] for r in res],
                "solver wall seconds", "L1 velocity error", "work_precision", label=f"{geometry} velocity L1")
    finest = res[-1]
    CASE.metric(f"{tag}_ns_per_particle_step_{ladder[-1]}", 1e9 * finest["seconds_per_particle_step"],
                unit="ns", doc=f"cost per particle-step at {ladder[-1]} cells, 1 thread")
    for r, n in zip(res, ladder):
        # The ledger closes with the body-force work booked (energy_imbalance to round-off).
        assert abs(r["energy_error_rel"]) < 1e-12, (n, r["energy_error_rel"])
        assert r["body_force_work"] != 0.0
    return found, res


def _check(name, value, op, limit, doc, as_gate=True):
    """A gate (recorded for the report and the bless check) or, in a test that is an expected
    failure, the same comparison recorded as a metric only (as the other cases do: a blessed
    baseline must not hold failed gates; the report lists the xfail with its reason)."""
    if as_gate:
        return CASE.gate(name, value, op, limit, doc)
    CASE.metric(name + " [xfail]", value, doc=f"{doc} (gate {op} {limit} not met: expected failure)")
    return {">=": value >= limit, "<=": value <= limit}[op]


def _gate_orders(geometry, found, tier, as_gate=True, norms=None, expected_misses=()):
    """``expected_misses``: (field, norm, pair) recorded as metrics only (their strict xfail
    test asserts them)."""
    ok = True
    for field in GATED_FIELDS:
        for norm in (norms or mms.NORMS):
            for o, pair in zip(found[(field, norm)][-2:], ("second finest", "finest")):
                miss = (field, norm, pair) in expected_misses
                held = _check(f"{geometry} {field} {norm} order, {pair} pair ({tier})", o, ">=",
                              ORDER_GATE, "issue gate (aim 1.95); planar measured 1.94-2.00", as_gate and not miss)
                ok &= held or miss
    return ok


def _gci_study(geometry, res, ladder, tier):
    """Roache's GCI on the three finest grids, for two functionals; recorded."""
    out = {}
    for fn in res[0]["functionals"]:
        vals = [r["functionals"][fn][0] for r in res[-3:]]
        exact = res[-1]["functionals"][fn][1]
        g = mms.gci(*vals)
        true_err = abs(vals[-1] - exact) / abs(vals[-1])
        tag = f"{geometry}_{tier}_{fn}"
        CASE.metric(f"gci_{tag}_order", g["order"], doc=f"order of {fn} from the three finest grids")
        CASE.metric(f"gci_{tag}_fine", g["gci_fine"], doc=f"GCI (Fs 1.25) of {fn} on the finest grid",
                    rtol=1e-6)
        CASE.metric(f"gci_{tag}_asymptotic_ratio", g["asymptotic_ratio"],
                    doc="GCI_coarse / (r^p GCI_fine): 1 in the asymptotic range")
        CASE.metric(f"gci_{tag}_true_error", true_err, doc=f"|{fn} - exact| / |{fn}| on the finest grid")
        print(f"GCI {tag}: values {vals}, exact {exact:.10g}, p {g['order']:.3f}, GCI_fine "
              f"{g['gci_fine']:.3e}, ratio {g['asymptotic_ratio']:.4f}, true error {true_err:.3e}")
        out[fn] = (g, true_err)
    return out


@pytest.mark.parametrize("tier", [pytest.param("quick", marks=pytest.mark.quick),
                                  pytest.param("full", marks=pytest.mark.full)])
def test_planar_orders_and_gci(tier):
    ladder = LADDER[tier]
    found, res = _ladder_study("planar", ladder, "base", tier)
    ok = _gate_orders("planar", found, tier)
    for fn, (g, true_err) in _gci_study("planar", res, ladder, tier).items():
        # Asymptotic range: measured 0.998 (kinetic energy) and 0.999 (node value) at 128.
        ok &= CASE.gate(f"planar GCI asymptotic ratio {fn} ({tier})", abs(g["asymptotic_ratio"] - 1.0),
                        "<=", 0.05, "|GCI_23 / (r^p GCI_12) - 1|; measured <= 2e-3")
        # The GCI band must contain the exact value (that is what it claims).
        ok &= CASE.gate(f"planar exact {fn} inside the GCI band ({tier})", true_err / g["gci_fine"],
                        "<=", 1.0, "true relative error / GCI_fine; measured 0.79 (kinetic energy)"
                        ", 0.78 (node value)")
    assert ok, "planar MMS gates failed (see the printed orders)"


@pytest.mark.parametrize("tier", [pytest.param("quick", marks=pytest.mark.quick),
                                  pytest.param("full", marks=pytest.mark.full)])
def test_axisymmetric_l1_orders_and_gci(tier):
    """L1 orders >= 1.8 (velocity, node velocity, node density) and the GCI band. Measured
    with the volume-averaged radial weights, 32->64->128: velocity 1.89, 1.86; node velocity
    1.96, 1.97; node density 1.94, 1.91 (before: velocity 1.28, 1.08)."""
    ladder = LADDER[tier]
    found, res = _ladder_study("axisymmetric", ladder, "base", tier)
    gcis = _gci_study("axisymmetric", res, ladder, tier)
    # Full tier: the particle velocity's 128 -> 256 pair is test_axisymmetric_velocity_l1_to_256's.
    misses = (("velocity", "L1", "finest"),) if tier == "full" else ()
    ok = _gate_orders("axisymmetric", found, tier, norms=("L1",), expected_misses=misses)
    for fn, (g, true_err) in gcis.items():
        ok &= CASE.gate(f"axisymmetric exact {fn} inside the GCI band ({tier})", true_err / g["gci_fine"],
                        "<=", 1.0, "true relative error / GCI_fine; measured 0.80 (kinetic energy), "
                        "0.77 (node value)")
    assert ok, "axisymmetric L1 gates failed"


@pytest.mark.full
@pytest.mark.xfail(strict=True, reason="particle velocity L1 order 128 -> 256 is 1.79 (orders 1.87, 1.89, "
                   "1.86, 1.79 from 16 cells): the axis layer's error falls at ~0.5 "
                   "(test_axis_layer_is_what_the_readme_says) and is a growing share of L1 at 256 cells; "
                   "node velocity 1.92 and node density 1.85 hold (gated)")
def test_axisymmetric_velocity_l1_to_256():
    found, _ = _ladder_study("axisymmetric", LADDER["full"], "base", "full")
    o = found[("velocity", "L1")][-1]
    assert _check("axisymmetric velocity L1 order, finest pair (full)", o, ">=", ORDER_GATE,
                  "issue gate; the axis layer's share", as_gate=False)


@pytest.mark.xfail(strict=True, reason=AXIS_DEFECT)
def test_axisymmetric_l2_linf_orders():
    found, _ = _ladder_study("axisymmetric", LADDER["quick"], "base", "quick")
    ok = _gate_orders("axisymmetric", found, "quick", as_gate=False, norms=("L2", "Linf"))
    assert ok, AXIS_DEFECT


def test_axis_layer_is_what_the_readme_says():
    """The axisymmetric shortfall, measured so that it cannot drift silently: the velocity
    error of the particles in the first cell next to the axis. With area-averaged radial
    weights it did not converge (0.134, 0.140, 0.142 of the amplitude at 32, 64, 128 cells);
    with volume-averaged weights it is 0.027, 0.019, 0.015: ten times smaller and falling,
    but at order ~0.5, so it still dominates L2/Linf. Gates: below 0.05 at every grid and
    falling with h; the rest of the domain below the layer's level at 128 cells."""
    worst = {}
    for n in (32, 64, 128):
        r = _measure("axisymmetric", n)
        snap = last_snapshot(runs.get(_name("axisymmetric", n)).out)
        X, Y = snap["initial_position"].T
        ex = mms.exact_for(AMPLITUDE, "axisymmetric").lagrangian(X, Y, snap["time"])
        err = np.linalg.norm(snap["velocity"] - ex["velocity"], axis=1) / np.max(
            np.linalg.norm(ex["velocity"], axis=1))
        near = Y < 1.0 / n
        worst[n] = (float(err[near].max()), float(err[~near].max()))
        CASE.metric(f"axis_layer_velocity_Linf_{n}", worst[n][0], rtol=1e-6,
                    doc=f"max velocity error of the particles within one cell of the axis, {n} cells")
        CASE.metric(f"off_axis_velocity_Linf_{n}", worst[n][1], rtol=1e-6,
                    doc=f"max velocity error of the other particles, {n} cells")
        assert r["errors"]["velocity"]["Linf"] == pytest.approx(max(worst[n]), rel=1e-12)
    print("axis layer / rest, velocity Linf:", worst)
    ok = [CASE.gate(f"axis-layer velocity Linf at {n} cells", worst[n][0], "<=", 0.05,
                    "first cell next to the axis; was 0.14 with area-averaged weights") for n in worst]
    ok.append(CASE.gate("axis-layer velocity Linf falls 32 -> 128 cells", worst[128][0] / worst[32][0],
                        "<", 0.8, "measured 0.54"))
    ok.append(CASE.gate("off-axis velocity Linf at 128 cells below the layer's", worst[128][1] / worst[128][0],
                        "<", 1.0, "measured 0.52"))
    assert all(ok), worst


def _time_study(geometry, as_gate=True, variant="time"):
    ref = last_snapshot(runs.get(_name(geometry, TIME_CELLS, variant, f"_cfl{TIME_REF_CFL}")).check_ok().out)
    order = np.argsort(ref["id"])
    grid = NodeGrid(0.0, 0.0, 1.0 / TIME_CELLS, TIME_CELLS, TIME_CELLS)
    inner = (slice(grid.ghost + 1, grid.ghost + TIME_CELLS),) * 2
    ref_node = grid.project_velocity(ref)[1][inner]
    errs = {"velocity": [], "density": [], "energy": [], "node_velocity": []}
    for c in TIME_CFL:
        run = runs.get(_name(geometry, TIME_CELLS, variant, f"_cfl{c}")).check_ok()
        CASE.run_info(run)
        s = last_snapshot(run.out)
        o = np.argsort(s["id"])
        errs["velocity"].append(np.linalg.norm(s["velocity"][o] - ref["velocity"][order], axis=1).mean())
        errs["density"].append(np.abs(s["density"][o] - ref["density"][order]).mean())
        errs["energy"].append(np.abs(s["specific_internal_energy"][o] - ref["specific_internal_energy"][order]).mean())
        errs["node_velocity"].append(np.linalg.norm(grid.project_velocity(s)[1][inner] - ref_node, axis=-1).mean())
    ok = True
    for field, e in errs.items():
        orders = mms.orders(e)
        print(f"{variant} {geometry} {field}: " + " ".join(f"{v:.3e}" for v in e) + "  orders " +
              " ".join(f"{o:.2f}" for o in orders))
        CASE.series(f"{variant}_convergence_{geometry}_{field}", list(TIME_CFL), e, "cfl (dt / dt_cfl=1)",
                    f"L1 difference from cfl {TIME_REF_CFL}", "convergence", label=f"{field}")
        for c, o in zip(TIME_CFL[1:], orders):
            CASE.metric(f"{variant}_{geometry}_{field}_order_cfl{c}", o,
                        doc=f"time order of {field} at {TIME_CELLS} cells, cfl {2 * c} -> {c}")
            ok &= _check(f"{geometry} {variant} order {field}, cfl {2 * c} -> {c}", o, ">=", TIME_ORDER_GATE,
                         "issue gate; planar measured 2.05-2.97", as_gate)
    return ok


def test_time_order_planar():
    assert _time_study("planar"), "planar time order below the gate"


@pytest.mark.xfail(strict=True, reason="axisymmetric time order 1.78, 1.07, 0.77 at 64 cells: the time "
                   "error concentrates in the axis layer too")
def test_time_order_axisymmetric():
    assert _time_study("axisymmetric", as_gate=False)


def test_time_order_axisymmetric_with_the_reprojected_half_step():
    """The option numerics.half_step_velocity = "reprojected" takes away the O(dt h^2) term of the
    grid midpoint (docs/scheme.md): the axisymmetric time order reaches the gate (measured 2.09,
    1.92, 1.87 particle velocity; 2.10, 1.98, 1.93 node velocity), where the default does not."""
    assert _time_study("axisymmetric", variant="time_reprojected"), "reprojected axisymmetric time order below the gate"


def test_particle_density_and_energy_are_first_order_cell_aggregates_second():
    """Reported, and asserted as the known behaviour (spec, 'Measured on a 1D prototype'): the
    particle density and energy converge at first order at quarter points (the divergence is
    constant over a cell); the density of a cell's particles together is second order, i.e.
    the first-order errors alternate inside a cell. Measured (planar, 64 -> 128): density
    1.03, energy 1.03, cell aggregate 2.00."""
    found, _ = _ladder_study("planar", LADDER["quick"], "base", "quick")
    for field in ("density", "energy"):
        o = found[(field, "L1")][-1]
        assert 0.8 <= o <= 1.3, (field, o)
    assert found[("cell_density", "L1")][-1] >= 1.8, found[("cell_density", "L1")]


@pytest.mark.parametrize("variant", list(VARIANTS))
def test_variant_orders_reported(variant):
    """Where the claim stops: the orders of the variants, recorded for the report. Asserted only
    to be what the README says they are (so a change is noticed), never to look good."""
    sets, geoms, doc = VARIANTS[variant]
    for geometry in geoms:
        found, res = _ladder_study(geometry, VARIANT_LADDER, variant, "quick")
        v = found[("velocity", "L1")]
        print(f"{variant} ({doc}), {geometry}: velocity L1 orders {v}")
        CASE.metric(f"variant_{variant}_{geometry}_velocity_L1_order", v[-1],
                    doc=f"velocity L1 order, 64 -> 128 cells: {doc}")
        if variant == "viscosity":
            # The linear term is O(h) in smooth compression: first order (measured 1.0x).
            assert v[-1] < 1.5, v
        elif variant == "perturbed":
            # Domains that do not tile fail the patch test: no convergence (measured < 0.5).
            assert v[-1] < 1.0, v


def test_baseline():
    record.check_baseline("mms")
