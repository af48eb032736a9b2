"""Elastodynamic manufactured solution (issue 4): observed orders of the Wilkins strength stages
on two standing elastic modes (one P, one S) in the unit box with free-slip walls.

See README.md for the solution, why it is exact, what is measured and where the claim stops.
Gates (the issue's): observed order >= 1.8 on the two finest pairs for the node velocity and
the node stress, L1, L2 and Linf in both tiers, viscosity off, quarter-point layout, small
amplitude; energy conserved to 1e-12 in every run; the amplitude dependence of the scaled
answer below 5 % of the discretisation error; the answer continuous in the amplitude; the
time-centred predictor (pressure and deviator) cuts the time error at least tenfold against
the first-order variant. The continuity and the full-tier node stress Linf order (0.81 at
128 -> 256) failed until the weights on ghost nodes behind a wall were folded onto the wall
node (round-off decided whether a wall particle's domain touched one); both hold now. Strict xfail (solver
finding, README): the time order at a fixed grid (below 2). Reported, not gated to pass:
particle velocity and stress, cell aggregates, all nodes including walls, the default
viscosity, particles crossing cells.

The runs start from an initial-state file (the modes' velocity on the quarter-point layout,
written by modes.py) with --initial-state, so they are run here in order, one at a time, and
cached for the session (as verification/verney does), not registered with verification.runs.
"""

from __future__ import annotations

import atexit
import os
import shutil
import tempfile
import time
from pathlib import Path

import numpy as np
import pytest

from verification import runs
from verification.elastic_mms import measure as em
from verification.elastic_mms import modes
from verification.inchm_io import last_snapshot, run_inchm
from verification.vv import record

CASE = record.case("elastic_mms")
SCENE = Path(__file__).resolve().parent / "elastic_mms.toml"
# Velocity amplitude of each mode / c_L: the largest strain is 1.3e-6, so the finite-strain
# part of the answer is ~1e-6 of the solution (test_amplitude_dependence_is_small, README).
AMPLITUDE = 1e-6
LADDER = {"quick": (16, 32, 64, 128), "full": (16, 32, 64, 128, 256)}
ORDER_GATE = 1.8  # the (aim 1.95)
GATED_FIELDS = ("node_velocity", "node_stress")
# Particles crossing cells: each mode's velocity amplitude 0.03 c_L, the largest displacement
# over the run 0.0114 cm = 0.73 cells at 64, 1.45 at 128 (largest strain 3.8 %: the linear
# solution is no longer the answer, so the orders are grid-to-grid orders; see README).
CROSSING_AMPLITUDE = 0.03
VARIANT_LADDER = {"quick": (16, 32, 64), "full": (16, 32, 64, 128)}
VISCOSITY = ["viscosity.linear=0.2", "viscosity.quadratic=2.0"]
# Time study: cfl ladder at a fixed grid against a tiny-step reference on the same grid.
TIME = {"quick": (16, (0.8, 0.4, 0.2, 0.1), 0.0125), "full": (64, (0.8, 0.4, 0.2, 0.1), 0.025)}
TIME_ORDER_GATE = 1.8
FIRST_ORDER = ["numerics.time_centred_pressure=false"]
REPROJECTED = ["numerics.half_step_velocity=reprojected"]

_root = {}
_cache = {}


def _out_root() -> Path:
    if "path" not in _root:
        env = os.environ.get("INCHM_VV_OUT")
        if env:
            path = Path(env)
            path.mkdir(parents=True, exist_ok=True)
        else:
            path = Path(tempfile.mkdtemp(prefix="inchm_elastic_mms_"))
            atexit.register(shutil.rmtree, path, True)
        _root["path"] = path
    return _root["path"]


def _run(cells: int, amplitude: float = AMPLITUDE, sets=(), tag: str = "base", shrink: float = 0.0) -> runs.Run:
    """The run of ``cells``^2 cells from the modes at ``amplitude`` (cached per session)."""
    name = f"elastic_mms_{tag}_{cells}"
    if name not in _cache:
        out = _out_root() / name
        if out.exists():
            shutil.rmtree(out)
        out.mkdir(parents=True)
        state = out / "initial_state.h5"
        modes.write_initial_state(state, modes.case_modes(amplitude), cells, shrink=shrink)
        sets = [f"grid.cell={1.0 / cells!r}", *sets]
        start = time.monotonic()
        proc = run_inchm(SCENE, out / "run", sets=sets, extra_args=["--initial-state", str(state)],
                         timeout=1800)
        _cache[name] = runs.Run(name, out / "run", proc.returncode, proc.stdout, proc.stderr,
                                time.monotonic() - start, sets).check_ok()
        CASE.run_info(_cache[name])
    return _cache[name]


_measured = {}


def _measure(cells, amplitude=AMPLITUDE, sets=(), tag="base"):
    key = (tag, cells)
    if key not in _measured:
        run = _run(cells, amplitude, sets, tag)
        _measured[key] = em.measure(run.out, modes.case_modes(amplitude), cells)
    return _measured[key]


def _ladder(ladder, tier, tag="base", amplitude=AMPLITUDE, sets=(), baseline=True):
    """Errors and orders of every field and norm over a ladder; recorded; returns them."""
    res = [_measure(n, amplitude, sets, tag) for n in ladder]
    h = [1.0 / n for n in ladder]
    found = {}
    for field in res[0]["errors"]:
        for norm in em.NORMS:
            errs = [r["errors"][field][norm] for r in res]
            orders = em.orders(errs)
            found[(field, norm)] = orders
            print(f"{tag}_{tier} {field:18s} {norm:4s} " + " ".join(f"{e:.3e}" for e in errs) +
                  "  orders " + " ".join(f"{o:.2f}" for o in orders))
            for n, e in zip(ladder, errs):
                # Regression baseline (rtol 1e-6: bitwise reproducible for one thread) on the
                # two finest grids of the gated fields; the rest is reported.
                keep = baseline and n in ladder[-2:] and field in GATED_FIELDS + ("velocity", "stress")
                CASE.metric(f"{tag}_{tier}_{field}_{norm}_{n}", e, rtol=1e-6 if keep else None,
                            doc=f"{norm} error of {field} at {n} cells ({tag}), relative to the "
                            "largest exact magnitude")
            for n, o in zip(ladder[1:], orders):
                CASE.metric(f"{tag}_{tier}_{field}_{norm}_order_{n}", o,
                            doc=f"observed {norm} order of {field}, {n // 2} -> {n} cells ({tag})")
            if norm != "L2" and field in GATED_FIELDS + ("velocity", "stress"):
                CASE.series(f"convergence_{tag}_{tier}_{field}_{norm}", h, errs, "cell size h",
                            f"{norm} error / max exact magnitude", "convergence", label=f"{field} {norm}")
    CASE.series(f"work_precision_{tag}_{tier}_node_stress", [r["wall_seconds"] for r in res],
                [r["errors"]["node_stress"]["L1"] for r in res], "solver wall seconds",
                "L1 node stress error", "work_precision", label=f"{tag} node stress L1")
    for n, r in zip(ladder, res):
        # Kinetic plus internal energy is conserved to round-off by construction (closed box).
        assert CASE.gate(f"energy conservation, {tag} {n} cells ({tier})", abs(r["energy_error_rel"]),
                         "<=", 1e-12, "summary.json energy_error_rel (closed box, no ledger terms)"), r
    return found, res


@pytest.mark.parametrize("tier", [pytest.param("quick", marks=pytest.mark.quick),
                                  pytest.param("full", marks=pytest.mark.full)])
def test_node_velocity_and_stress_orders(tier):
    ladder = LADDER[tier]
    found, res = _ladder(ladder, tier)
    finest = res[-1]
    CASE.metric(f"ns_per_particle_step_{ladder[-1]}", 1e9 * finest["seconds_per_particle_step"], unit="ns",
                doc=f"cost per particle-step at {ladder[-1]} cells, 1 thread")
    CASE.metric(f"max_displacement_cells_{ladder[-1]}", finest["max_displacement_cells"],
                doc="largest particle displacement at the end, in cells of the finest grid")
    ok = True
    for field in GATED_FIELDS:
        for norm in em.NORMS:
            for o, n in zip(found[(field, norm)][-2:], ladder[-2:]):
                ok &= CASE.gate(f"{field} {norm} order {n // 2}->{n} ({tier})", o, ">=", ORDER_GATE,
                                "issue 4 (aim 1.95); measured 1.90-2.00 (README)")
    assert ok, "elastic MMS order gates failed (see the printed orders)"


# The node stress Linf order 128 -> 256 (full tier) was 0.81 before the ghost-node fix (see
# test_answer_is_continuous_in_the_amplitude; the maximum sat under one wall-row particle whose
# stress error was 11x its row's median); after it 2.00 (errors 2.127e-3, 5.321e-4), so every
# norm is gated in both tiers.


def test_particle_fields_reported():
    """Particle velocity converges at second order; the particle stress does not (it is the
    analogue of the particle density of verification/mms: the velocity gradient is constant
    over the part of a cell a particle sees); reported, and asserted to stay what the README
    says so that a change is noticed: velocity L1 order >= 1.8, stress L1 order < 1.8."""
    found, _ = _ladder(LADDER["quick"], "quick")
    v, s = found[("velocity", "L1")], found[("stress", "L1")]
    print("particle velocity L1 orders", v, "particle stress L1 orders", s)
    assert v[-1] >= ORDER_GATE, v
    assert s[-1] < ORDER_GATE, s


def _scaled_last(cells, amplitude, tag, shrink=0.0):
    """The final snapshot with velocity and stresses divided by the amplitude."""
    s = dict(last_snapshot(_run(cells, amplitude, tag=tag, shrink=shrink).out))
    for key in ("velocity", "pressure", "stress_deviator", "stress_deviator_tt"):
        s[key] = s[key] / amplitude
    return s


@pytest.mark.parametrize("cells", [32, 64])
def test_amplitude_dependence_is_small(cells):
    """The linear solution is exact only as A -> 0. The node fields of runs at A = 1e-7 and
    1e-5, divided by A, against those at A = 1e-6 (the study's), at 32 and 64 cells: the
    difference must stay below 5 % of the same grid's L1 discretisation error, so that it
    cannot move an observed order by more than ~0.07. Measured 1.6-3.2 %, the same at 16, 32
    and 64 cells and for either ratio of amplitudes: it is not the finite-strain term (which
    is ~1e-6 of the solution here) but the round-off-triggered wall effect of
    test_answer_is_continuous_in_the_amplitude, which falls like h^2.2."""
    base = _scaled_last(cells, AMPLITUDE, "base")
    own = _measure(cells)["errors"]
    ok = True
    for a in (1e-7, 1e-5):
        d = em.self_difference(base, cells, _scaled_last(cells, a, f"amplitude_{a:g}"), cells)
        for field in GATED_FIELDS:
            rel = d[field]["L1"] / own[field]["L1"]
            print(f"{cells} cells, A = {a:g} vs {AMPLITUDE:g}: {field} L1 difference {d[field]['L1']:.3e}, "
                  f"{rel:.3f} of the grid's error")
            CASE.metric(f"amplitude_{cells}_{field}_L1_{a:g}", d[field]["L1"], rtol=1e-6,
                        doc=f"L1 node difference of the runs at A = {a:g} and {AMPLITUDE:g} (scaled by A)")
            ok &= CASE.gate(f"amplitude dependence {field}, {cells} cells, A = {a:g} vs {AMPLITUDE:g}", rel,
                            "<=", 0.05, "difference / the grid's L1 error; measured 0.016-0.032")
    assert ok


# Fixed (solver/stages/transfer.cpp, fold_onto_faces: a particle's weights on nodes behind a
# fixed side are added to the node on the face):
# before, A = 1e-6 and A (1 + 1e-6) differed by 4.4e-4 (node velocity) and 6.9e-4 (node stress)
# at 16 cells. The domains of the particles next to a wall keep their edge on the wall to
# round-off, so round-off decided whether an edge poked beyond it; the ghost node behind the wall
# then got a mass ~ poke^2 and a tangential force ~ poke (sigma_xy), an increment ~ 1/poke and a
# finite share of the particle's shear rate. Now 4.9e-11 / 1.6e-10, the same as with every domain
# 1e-12 inside the walls (test_wall_effect_goes_with_domains_inside_the_walls).
CONTINUITY_BOUND = 1e-8


def _continuity(shrink):
    n, a = 16, AMPLITUDE
    tag = "continuity" + ("_inside" if shrink else "")
    one = _scaled_last(n, a, tag + "_a", shrink)
    two = _scaled_last(n, a * (1.0 + 1e-6), tag + "_b", shrink)
    d = em.self_difference(one, n, two, n)
    for field in GATED_FIELDS:
        print(f"{tag}: {field} L1 difference, A vs A (1 + 1e-6): {d[field]['L1']:.3e}")
        CASE.metric(f"{tag}_{field}_L1", d[field]["L1"], doc="L1 node difference of runs at A and A (1 + 1e-6), "
                    "16 cells, scaled by A" + (f" (domains {shrink:g} inside the walls)" if shrink else ""))
    return d


def test_answer_is_continuous_in_the_amplitude():
    """A linear scheme answers A (1 + 1e-6) with the same scaled fields to ~1e-10; the wall
    round-off switch (fixed, above) broke this by 4e-4."""
    d = _continuity(0.0)
    ok = [CASE.gate(f"continuity in A, {f}", d[f]["L1"], "<=", CONTINUITY_BOUND,
                    "A vs A (1 + 1e-6), 16 cells; measured 4.9e-11 (velocity), 1.6e-10 (stress); "
                    "4.4e-4 / 6.9e-4 before the ghost-node fix")
          for f in GATED_FIELDS]
    assert all(ok), d


def test_wall_effect_goes_with_domains_inside_the_walls():
    """The cross-check of the fix above: the same pair of runs with every particle domain (and
    volume) shrunk by 1e-12, so that the domains next to the walls stay inside them, differ by
    round-off only (measured 5e-11 velocity, 1.6e-10 stress), as the unshrunk pair now does."""
    d = _continuity(1e-12)
    ok = [CASE.gate(f"continuity in A with domains inside the walls, {f}", d[f]["L1"], "<=", 1e-8,
                    "A vs A (1 + 1e-6), 16 cells; measured 5e-11 (velocity), 1.6e-10 (stress)")
          for f in GATED_FIELDS]
    assert all(ok), d


def _time_errors(tier, sets=(), cells=None, tag=None):
    cells = cells or TIME[tier][0]
    _, cfls, ref_cfl = TIME[tier]
    tag = (tag or "time" + ("_first_order" if sets else "")) + ("" if cells == TIME[tier][0] else f"_{cells}")

    def fields(c):
        run = _run(cells, sets=[f"run.cfl={c}", *sets], tag=f"{tag}_{tier}_cfl{c}")
        grid, _, vel, stress = em.node_fields(last_snapshot(run.out), cells)
        w = em.interior(grid)
        return vel[w], {k: v[w] for k, v in stress.items()}

    ref_v, ref_s = fields(ref_cfl)
    errs = {"node_velocity": [], "node_stress": []}
    for c in cfls:
        v, s = fields(c)
        errs["node_velocity"].append(em.norms(em._vector_error(v, ref_v))["L1"])
        errs["node_stress"].append(em.norms(em._tensor_error(s, ref_s))["L1"])
    for field, e in errs.items():
        orders = em.orders(e)
        print(f"{tag} ({cells} cells) {field}: " + " ".join(f"{x:.3e}" for x in e) + "  orders " +
              " ".join(f"{o:.2f}" for o in orders))
        CASE.series(f"{tag}_{tier}_{field}", list(cfls), e, "cfl (dt / dt_cfl=1)",
                    f"L1 difference from cfl {ref_cfl}", "convergence", label=field)
        for c, x in zip(cfls, e):
            CASE.metric(f"{tag}_{tier}_{field}_L1_cfl{c}", x, rtol=1e-6 if tier == "quick" else None,
                        doc=f"L1 node difference from cfl {ref_cfl} at {cells} cells, cfl {c}")
        for c, o in zip(cfls[1:], orders):
            CASE.metric(f"{tag}_{tier}_{field}_order_cfl{c}", o, doc=f"time order, cfl {2 * c} -> {c}")
    return errs


TIME_ORDER_REASON = (
    "an O(dt h^2) term (test_time_error_first_order_part_is_dt_h2; the half-step velocity of the "
    "stress update is not the midpoint of the re-projected grid velocities, README) keeps the "
    "time order at a fixed grid below 2 (16 cells, cfl 0.8->0.4->0.2->0.1: node velocity 1.47, "
    "1.25, 1.19; node stress 1.64, 0.85, 0.92; at 32 cells, measured with the domains inside the "
    "walls, 1.72, 1.52, 1.34 / 2.13, 1.13, 0.86): a low-order time error that shrinks with h "
    "faster than dt^2 does (so the fixed-cfl ladder stays second order; at cfl 0.4 the time "
    "difference is 2-11 % of the space error at 16 and 64 cells). Before the ghost-node fix a "
    "run-to-run floor of the wall effect came on top (16 cells: 1.30, 1.19, 1.35 / 0.84, 0.86, 1.25)")


@pytest.mark.parametrize("tier", [pytest.param("quick", marks=[pytest.mark.quick,
                                                               pytest.mark.xfail(strict=True, reason=TIME_ORDER_REASON)]),
                                  pytest.param("full", marks=[pytest.mark.full,
                                                              pytest.mark.xfail(strict=True, reason=TIME_ORDER_REASON)])])
def test_time_order(tier):
    errs = _time_errors(tier)
    ok = True
    for field, e in errs.items():
        for c, o in zip(TIME[tier][1][1:], em.orders(e)):
            # Recorded as a metric only (a blessed baseline holds no failed gates).
            CASE.metric(f"time order {field}, cfl {2 * c} -> {c} ({tier}) [xfail]", o,
                        doc=f"gate >= {TIME_ORDER_GATE} not met: expected failure")
            ok &= o >= TIME_ORDER_GATE
    assert ok, TIME_ORDER_REASON


def _fit_dt_parts(cfls, errors):
    """e(cfl) = a cfl^2 + b cfl by least squares relative to e: the dt^2 and the dt part."""
    c = np.asarray(cfls, dtype=float)
    e = np.asarray(errors, dtype=float)
    design = np.stack([c ** 2, c], axis=1) / e[:, None]
    a, b = np.linalg.lstsq(design, np.ones_like(e), rcond=None)[0]
    return float(a), float(b)


@pytest.mark.quick
def test_time_error_first_order_part_is_dt_h2():
    """What keeps the fixed-grid time order below 2 (test_time_order) is a term O(dt h^2): on the
    cfl ladder (dt = cfl h / c) the fitted first-order coefficient b must fall like h^(p+1)
    with p + 1 >= 2.5 from 16 to 32 cells (p = 2: dt h^2; measured 3.2 velocity, 3.3 stress),
    i.e. at a fixed cfl it vanishes faster than the h^2 space error. A first-order time error
    independent of h (p + 1 = 1) would fail. Its mechanism, measured (README): the stress
    update's half-step velocity v^n + dt a / 2 is not the midpoint of v^n and the next step's
    projection of the FLIP-updated particles, v^n + dt P I a (P I = M_lumped^-1 M_consistent)."""
    cfls = TIME["quick"][1]
    coarse = _time_errors("quick", cells=16)
    fine = _time_errors("quick", cells=32)
    ok = True
    for field in GATED_FIELDS:
        a16, b16 = _fit_dt_parts(cfls, coarse[field])
        a32, b32 = _fit_dt_parts(cfls, fine[field])
        slope = float(np.log2(b16 / b32)) if b16 > 0 and b32 > 0 else float("nan")
        print(f"time error {field}: e = a cfl^2 + b cfl, 16 cells a {a16:.3e} b {b16:.3e}, 32 cells a {a32:.3e} "
              f"b {b32:.3e}: b falls as h^{slope:.2f}, a as h^{np.log2(a16 / a32):.2f}")
        for cells, a, b in ((16, a16, b16), (32, a32, b32)):
            CASE.metric(f"time_fit_{field}_dt2_{cells}", a, rtol=1e-6, doc=f"dt^2 coefficient (per cfl^2), {cells} cells")
            CASE.metric(f"time_fit_{field}_dt1_{cells}", b, rtol=1e-6, doc=f"first-order coefficient (per cfl), {cells} cells")
        ok &= CASE.gate(f"time error's first-order part falls with h, 16 -> 32 cells, {field} (exponent)", slope,
                        ">=", 2.5, "O(dt h^2): vanishes at fixed cfl faster than the space error")
    assert ok


@pytest.mark.quick
def test_time_order_with_the_reprojected_half_step():
    """numerics.half_step_velocity = "reprojected" (processes/reprojection/reprojection_stage.cpp) takes the O(dt h^2)
    term away: the fixed-grid time order must reach the gate (measured 2.00, 1.98, 2.02 velocity,
    2.00, 2.02, 2.02 stress at 16 cells), with the energy still closed in every run (_run)."""
    errs = _time_errors("quick", REPROJECTED, tag="time_reprojected")
    ok = True
    for field, e in errs.items():
        for c, o in zip(TIME["quick"][1][1:], em.orders(e)):
            ok &= CASE.gate(f"reprojected half step: time order {field}, cfl {2 * c} -> {c}", o, ">=",
                            TIME_ORDER_GATE, "no O(dt h^2) term left")
    assert ok


def test_time_centring_cuts_the_time_error():
    """numerics.time_centred_pressure = false (pressure and deviator at t^n in force and work)
    is first order in time; the default predictor must make the time error at the scene's
    cfl (0.4) at least ten times smaller (measured 21x velocity, 47x stress at 16 cells)."""
    centred = _time_errors("quick")
    first = _time_errors("quick", FIRST_ORDER)
    k = TIME["quick"][1].index(0.4)
    ok = True
    for field in GATED_FIELDS:
        o = em.orders(first[field])
        ok &= CASE.gate(f"first-order variant time order {field} stays below 1.5", max(o), "<", 1.5,
                        "pressure and deviator at n: forward Euler in the coupling (measured 1.09-1.21)")
        ok &= CASE.gate(f"time error at cfl 0.4, first-order / time-centred, {field}",
                        first[field][k] / centred[field][k], ">=", 10.0,
                        "the predictor's gain; measured 21 (velocity), 47 (stress)")
    assert ok


def test_default_viscosity_reported():
    """The scene default viscosity (linear 0.2, quadratic 2) on the same modes: the linear term
    is O(h) in smooth compression, so the orders fall towards 1 (reported; asserted < 1.6 at
    the finest pair so that it stays visibly below the inviscid study)."""
    found, _ = _ladder(VARIANT_LADDER["quick"], "quick", tag="viscosity", sets=VISCOSITY, baseline=False)
    for field in GATED_FIELDS:
        o = found[(field, "L1")]
        CASE.metric(f"viscosity_{field}_L1_order", o[-1], doc="L1 order 32 -> 64 cells, default viscosity")
        assert o[-1] < 1.6, (field, o)


@pytest.mark.parametrize("tier", [pytest.param("quick", marks=pytest.mark.quick),
                                  pytest.param("full", marks=pytest.mark.full)])
def test_particles_crossing_cells_reported(tier):
    """A = 0.03: particles move up to 0.73 cells at 64 cells, 1.45 at 128. The strain (3.8 %)
    makes the finite-strain answer differ from the linear modes by more than the scheme's
    error, so two measures are reported: the error against the linear modes (it levels off
    at the nonlinear difference), and the grid-to-grid orders of the node fields (the
    difference of consecutive grids at the coarser grid's nodes). Not gated to pass."""
    ladder = VARIANT_LADDER[tier]
    tag = "crossing"
    found, res = _ladder(ladder, tier, tag=tag, amplitude=CROSSING_AMPLITUDE, baseline=False)
    ex = modes.case_modes(CROSSING_AMPLITUDE)
    # Largest displacement over the run (exact, at the particle labels) in cells.
    s = (np.arange(256) + 0.5) / 256
    X, Y = np.meshgrid(s, s, indexing="ij")
    disp = max(float(np.max(np.linalg.norm(ex.displacement(X, Y, t), axis=-1)))
               for t in np.linspace(0.0, res[0]["time"], 125))
    for n in ladder:
        CASE.metric(f"crossing_max_displacement_cells_{n}", disp * n,
                    doc=f"largest displacement over the run, in cells of the {n}-cell grid")
    snaps = [last_snapshot(_run(n, CROSSING_AMPLITUDE, tag=tag).out) for n in ladder]
    diffs = [em.self_difference(snaps[i + 1], ladder[i + 1], snaps[i], ladder[i]) for i in range(len(ladder) - 1)]
    for field in GATED_FIELDS:
        for norm in em.NORMS:
            d = [x[field][norm] for x in diffs]
            o = em.orders(d)
            print(f"crossing ({tier}) grid-to-grid {field} {norm}: " + " ".join(f"{x:.3e}" for x in d) +
                  "  orders " + " ".join(f"{x:.2f}" for x in o))
            for n, x in zip(ladder[1:], d):
                CASE.metric(f"crossing_{tier}_self_{field}_{norm}_{n}", x,
                            doc=f"{norm} node difference {n // 2} vs {n} cells at the {n // 2}-cell nodes")
            for n, x in zip(ladder[2:], o):
                CASE.metric(f"crossing_{tier}_self_{field}_{norm}_order_{n}", x,
                            doc=f"grid-to-grid order from {n // 4}, {n // 2}, {n} cells")
    print(f"crossing: largest displacement {disp:.4f} cm = " +
          ", ".join(f"{disp * n:.2f} cells at {n}" for n in ladder))
    assert disp * ladder[-1] >= 0.5, disp  # the variant does what it claims


def test_baseline():
    record.check_baseline("elastic_mms")
