"""The stiff and extreme suite: runs that must complete without NaN, negative density or
negative internal energy (or with every floor counted and reported), conserve, and stay
within a bounded error of the exact solution; a CFL sweep per scheme variant; unstable
settings must fail loudly (exit 3) or stay bounded. See README.md in this folder.

Measured values quoted in the comments are from revision 0db3384 (1 thread).
"""

import numpy as np
import pytest

from verification import runs
from verification.exact.noh import Noh
from verification.exact.riemann import leblanc
from verification.inchm_io import mass_bound, mass_constant
from verification.inchm_io import (last_snapshot, read_history, read_snapshot,
                                   read_summary, snapshot_files)
from verification.stiff import cfl_sweep as cs
from verification.toro.cases import CASES as TORO, INTERVAL
from verification.toro.strip import FIELDS, l1_errors, observed_orders, refine_sets
from verification.vv import record

pytestmark = pytest.mark.quick
CASE = record.case("stiff")
SHORT = {"density": "rho", "velocity": "u", "pressure": "p",
         "specific_internal_energy": "e"}

# --- runs -------------------------------------------------------------------------------
TORO_STIFF, TORO_CELLS = (2, 3, 4), 400          # the same runs as verification/toro's
for _n in TORO_STIFF:
    TORO[_n].register(TORO_CELLS)

LEBLANC_LENGTH, LEBLANC_BASE = 9.0, 450          # leblanc.toml: 450 cells over [0, 9]
LEBLANC_LADDER = {"quick": [450], "full": [450, 900, 1800]}
for _k in LEBLANC_LADDER["full"]:
    runs.register(f"leblanc_{_k}", "stiff/leblanc.toml",
                  sets=[] if _k == LEBLANC_BASE else refine_sets(LEBLANC_LENGTH, _k, 2),
                  tier="quick" if _k in LEBLANC_LADDER["quick"] else "full")

NOH = {  # run: (scene, geometry, sampled radius)
    "noh_cold_planar": ("stiff/noh_cold_planar.toml", "planar", 0.35),
    "noh_cold_cylindrical": ("stiff/noh_cold_cylindrical.toml", "cylindrical", 0.5),
}
for _name, (_scene, _, _) in NOH.items():
    runs.register(_name, _scene)
runs.register("contact_rest", "stiff/contact_rest.toml")
runs.register("contact_moving", "stiff/contact_moving.toml")
runs.register("noisy_box", "stiff/noisy_box.toml")
runs.register("cfl_above_one", "toro/toro1.toml", sets=["run.cfl=1.5"])
runs.register("toro5_pic_200", TORO[5].scene, sets=TORO[5].sets(200) + ["numerics.flip=0.95"])

# --- gates (measured at 0db3384; README.md has the tables) ------------------------------
# L1 errors relative to the largest exact density / |velocity| / pressure over the sampled
# interval: regression bounds ~1.3x measured. They bound the error of runs whose point is
# robustness; the accuracy study of Toro's tests is verification/toro.
REL_L1_GATES = {
    # measured: toro2 rho 1.11e-2 u 4.78e-2 p 7.10e-3; toro3 rho 4.36e-3 u 8.03e-3
    # p 4.53e-3; toro4 rho 7.49e-3 u 7.28e-3 p 1.49e-2; leblanc (450) rho 1.01e-2
    # u 4.00e-2 p 4.13e-3
    "toro2": {"density": 1.45e-2, "velocity": 6.2e-2, "pressure": 9.2e-3},
    "toro3": {"density": 5.7e-3, "velocity": 1.05e-2, "pressure": 5.9e-3},
    "toro4": {"density": 9.7e-3, "velocity": 9.5e-3, "pressure": 1.95e-2},
    "leblanc": {"density": 1.3e-2, "velocity": 5.2e-2, "pressure": 5.4e-3},
}
# No wild values: max |u| and max p of the run over the largest exact ones (overshoot).
# measured: toro2 u 1.000 p 1.000; toro3 u 1.091 p 1.000; toro4 u 1.000 p 1.359;
# leblanc u 3.328 (a few particles at the contact, see README) p 1.000 -> ~1.3x measured
OVERSHOOT_GATES = {"toro2": (1.3, 1.3), "toro3": (1.4, 1.3), "toro4": (1.3, 1.8),
                   "leblanc": (4.4, 1.3)}
# Noh into p = 0: volume-weighted L1(density) over the sampled region / post-shock
# density; measured planar 0.106, cylindrical 0.105 (the wall-heating dip and the smeared
# shock) -> ~1.3x.
NOH_L1_GATES = {"noh_cold_planar": 0.14, "noh_cold_cylindrical": 0.14}
# Heavy/light interface on the regular lattice: every force at an interior node cancels
# (GIMP patch test), so the state stays exact to round-off; measured max |u| 1.8e-13 (at
# rest), |u - 0.1| 1.1e-13 (moving), |p - 1| <= 6.7e-13. Gate 1e-10.
ROUND_OFF = 1e-10


def _robust(run, label, open_problem=False, floors_expected=False):
    """Completed, finite, positive, conservative; floors counted (and gated to 0 unless
    ``floors_expected``). Returns the summary and the last snapshot."""
    run.check_ok()
    CASE.run_info(run)
    s = read_summary(run.out)
    snap = last_snapshot(run.out)
    assert s["status"] == "ok"
    for f in ("position", "velocity", "density", "pressure", "specific_internal_energy"):
        assert np.all(np.isfinite(snap[f])), f"{label}: non-finite {f}"
    floors = s["ledger"]["energy_floor_count"]
    e0 = s["ledger"]["initial_total_energy"]
    CASE.metric(f"{label}_floor_count", floors, doc=f"{label}: energy floors applied",
                rtol=0.0)
    CASE.metric(f"{label}_floor_energy_rel", s["ledger"]["energy_floor_added"] / e0,
                doc=f"{label}: energy added by floors / E0")
    CASE.metric(f"{label}_steps", s["steps"], doc=f"{label}: time steps", rtol=0.0)
    CASE.metric(f"{label}_min_density", float(np.min(snap["density"])),
                doc=f"{label}: smallest particle density")
    if floors_expected:
        ok = CASE.gate(f"{label} energy floors counted", floors, ">", 0,
                       "the floors this run needs are counted")
        ok &= s["ledger"]["energy_floor_added"] >= 0.0
    else:
        ok = CASE.gate(f"{label} energy floors", floors, "<=", 0,
                       "no E >= 0 floor needed (measured 0)")
    ok &= CASE.gate(f"{label} min density", float(np.min(snap["density"])), ">", 0.0,
                    "positive density")
    ok &= CASE.gate(f"{label} min internal energy",
                    float(np.min(snap["specific_internal_energy"])), ">=", 0.0,
                    "non-negative internal energy")
    hist = read_history(run.out)
    if open_problem:  # outflow: the ledger books what left
        ok &= CASE.gate(f"{label} mass balance", abs(s["mass_error_rel"]), "<=", 1e-14,
                        "mass + outflow mass = initial mass (round-off)")
        limit = 1e-10
    else:
        ok &= CASE.gate(f"{label} mass error", abs(s["mass_error_rel"]), "<=", mass_bound(s),
                        "closed: particles carry fixed mass (split children share theirs: round-off)")
        ok &= mass_constant(hist, s)
        limit = 1e-12
    ok &= CASE.gate(f"{label} energy balance", abs(s["energy_error_rel"]), "<=", limit,
                    "total energy with the ledger (floors included) to round-off")
    drift = CASE.drift_from_history(run, name=f"energy_drift_{label}")
    ok &= CASE.gate(f"{label} worst ledger row", drift, "<=", limit,
                    "energy imbalance of every history row / E0")
    assert ok, label
    return s, snap


def _riemann_bounded(label, snap, exact, interval, t):
    """Relative L1 errors and overshoot ratios against the exact Riemann solution."""
    x = np.linspace(interval[0], interval[1], 20001)
    ref = exact.evaluate(x, t)
    scale = {"density": np.max(ref["density"]), "velocity": np.max(np.abs(ref["velocity"])),
             "pressure": np.max(ref["pressure"])}
    errs = l1_errors(snap, exact, interval)
    ok = True
    for f, gate in REL_L1_GATES[label].items():
        rel = errs[f] / scale[f]
        CASE.metric(f"{label}_l1_{SHORT[f]}", errs[f], doc=f"{label}: L1 {f}", rtol=1e-6)
        ok &= CASE.gate(f"{label} L1({f}) / max exact", rel, "<=", gate,
                        "bounded error (regression bound ~1.3x measured)")
        print(f"{label}: L1 {f} = {errs[f]:.3e} ({rel:.3e} of the scale)")
    inside = (snap["position"][:, 0] >= interval[0]) & (snap["position"][:, 0] <= interval[1])
    u_ratio = np.max(np.abs(snap["velocity"][inside, 0])) / scale["velocity"]
    p_ratio = np.max(snap["pressure"][inside]) / scale["pressure"]
    print(f"{label}: max|u| / exact {u_ratio:.3f}, max p / exact {p_ratio:.3f}")
    ok &= CASE.gate(f"{label} max |u| / exact max", u_ratio, "<=",
                    OVERSHOOT_GATES[label][0], "no wild velocities")
    ok &= CASE.gate(f"{label} max p / exact max", p_ratio, "<=", OVERSHOOT_GATES[label][1],
                    "no wild pressures")
    return ok, errs


# --- Riemann problems ---------------------------------------------------------------------
@pytest.mark.parametrize("n", TORO_STIFF, ids=[f"toro{n}" for n in TORO_STIFF])
def test_toro_stiff(n):
    """Toro 2 (near vacuum, p* = 0.0019), 3 (pressure ratio 1e5), 4 (shock collision) at
    400 cells: robust, conservative, bounded error."""
    c = TORO[n]
    label = f"toro{n}"
    _, snap = _robust(runs.get(c.run_name(TORO_CELLS)), label)
    ok, _ = _riemann_bounded(label, snap, c.exact, INTERVAL, c.t_end)
    if n == 2:  # how close to vacuum the particles get, against the exact star density
        x = snap["position"][:, 0]
        CASE.metric("toro2_min_density_over_exact",
                    float(np.min(snap["density"][(x >= 0) & (x <= 1)])
                          / c.exact.star_state().rho_l),
                    doc="Toro 2: smallest particle density / exact rho* (0.0219)")
    assert ok


def test_leblanc():
    """LeBlanc (density ratio 1e3, pressure ratio 1e9, gamma 5/3) at 450 cells over [0, 9]."""
    _, snap = _robust(runs.get("leblanc_450"), "leblanc")
    ok, _ = _riemann_bounded("leblanc", snap, leblanc(), (0.0, 9.0), 6.0)
    assert ok


_leblanc_full = {}


def _leblanc_ladder():
    """L1 errors, wall seconds and transverse velocity of the full LeBlanc ladder."""
    if not _leblanc_full:
        exact = leblanc()
        errs, wall, vy = {f: [] for f in FIELDS}, [], []
        for k in LEBLANC_LADDER["full"]:
            s, snap = _robust(runs.get(f"leblanc_{k}"), f"leblanc_{k}")
            e = l1_errors(snap, exact, (0.0, 9.0))
            for f in FIELDS:
                errs[f].append(e[f])
            wall.append(s["wall_seconds"])
            vy.append(float(np.max(np.abs(snap["velocity"][:, 1]))))
        _leblanc_full.update(errs=errs, wall=wall, transverse=vy)
    return LEBLANC_LADDER["full"], _leblanc_full


@pytest.mark.full
def test_leblanc_ladder():
    """LeBlanc at 450, 900, 1800 cells: robust at every resolution; convergence and
    work-precision series for the report."""
    cells, data = _leblanc_ladder()
    errs, wall = data["errs"], data["wall"]
    for k, v in zip(cells, data["transverse"]):
        CASE.metric(f"leblanc_transverse_velocity_{k}", v,
                    doc=f"LeBlanc: max |v_y| at {k} cells (exact 0; |u*| = 0.62)")
    h = [LEBLANC_LENGTH / k for k in cells]
    for f in FIELDS:
        CASE.series(f"leblanc_convergence_{SHORT[f]}", h, errs[f], "cell size h",
                    f"L1 {f} over [0, 9]", "convergence", label=f"LeBlanc L1 {f}")
        CASE.series(f"leblanc_work_precision_{SHORT[f]}", wall, errs[f],
                    "solver wall seconds (1 thread)", f"L1 {f} over [0, 9]",
                    "work_precision", label=f"LeBlanc L1 {f}")
        orders = observed_orders(cells, errs[f])
        print(f"LeBlanc L1 {f}: {['%.3e' % e for e in errs[f]]}, orders "
              f"{['%.2f' % o for o in orders]}")
        for o, k in zip(orders, cells[1:]):
            CASE.metric(f"leblanc_order_{SHORT[f]}_{k}", o,
                        doc=f"LeBlanc: observed L1 order of {f}, {k // 2} -> {k} cells")


LEBLANC_REASON = (
    "LeBlanc does not converge: L1 density 1.01e-2, 1.22e-2, 1.82e-2 at 450, 900, 1800 cells "
    "(orders -0.27, -0.58; velocity 0.37, -0.05; pressure 0.11, -0.43). The low-density end "
    "of the fan (4 < x < 6.7, rho 0.2 .. 0.05) turns into a particle cloud whose density "
    "scatter (a decade) widens with refinement, and the flow leaves 1D next to the contact: "
    "max |v_y| 0.56 (900), 1.29 (1800; |u*| = 0.62). Exit 0, no floor, energy to 1e-13. "
    "Reproduce: inchm run verification/stiff/leblanc.toml --set grid.cell=0.005 --set "
    "grid.y_max=0.02 --set bodies.0.shape.y_max=0.02 --set bodies.1.shape.y_max=0.02")


@pytest.mark.full
@pytest.mark.xfail(strict=True, reason=LEBLANC_REASON)
def test_leblanc_errors_fall():
    """Every L1 error falls on every pair of the ladder (order >= 0.2)."""
    cells, data = _leblanc_ladder()
    assert all(o >= 0.2 for f in FIELDS for o in observed_orders(cells, data["errs"][f]))


# Toro 5 with the PIC blend (numerics.flip = 0.95), 200 cells: the blend pulls the cold gas
# next to the piston face towards node velocities and pays the kinetic energy it adds out of
# an internal energy of only 0.025: E >= 0 floors are applied there (8344 times in 518 steps,
# 3.1e-4 = 4.5e-6 E0 added, measured at 0db3384). The test checks they are counted and booked:
# the balance with energy_floor_added closes to round-off; L1 errors bounded (~1.3x measured:
# rho 7.68e-2, u 2.69e-1, p 14.5; the default scheme at 200 cells: 8.08e-2, 3.01e-1, 15.6).
PIC_L1_GATES = {"density": 0.10, "velocity": 0.35, "pressure": 19.0}


def test_floors_counted_and_booked():
    run = runs.get("toro5_pic_200")
    s, snap = _robust(run, "toro5_pic", floors_expected=True)
    hist = read_history(run.out)
    assert hist["energy_floor_count"][-1] == s["ledger"]["energy_floor_count"]
    assert hist["energy_floor_added"][-1] == pytest.approx(s["ledger"]["energy_floor_added"])
    errs = l1_errors(snap, TORO[5].exact, INTERVAL)
    print(f"toro5 + PIC blend: {s['ledger']['energy_floor_count']} floors, "
          f"{s['ledger']['energy_floor_added']:.3e} added; L1 {errs}")
    ok = True
    for f, gate in PIC_L1_GATES.items():
        ok &= CASE.gate(f"toro5_pic L1({f})", errs[f], "<=", gate,
                        "bounded error (regression bound ~1.3x measured)")
    assert ok


# --- Noh into a zero-pressure background --------------------------------------------------
@pytest.mark.parametrize("name", sorted(NOH))
def test_noh_cold(name):
    """Noh with e = p = 0 exactly ahead of the shock: no negative energy, no floor, the
    ledger balances (outflow), the density error is bounded."""
    scene, geometry, r_max = NOH[name]
    _, snap = _robust(runs.get(name), name, open_problem=True)
    exact = Noh(geometry=geometry, gamma=5.0 / 3.0, rho0=1.0, u0=1.0)
    pos = snap["position"]
    r = pos[:, 0] if geometry == "planar" else np.hypot(pos[:, 0], pos[:, 1])
    sel = r <= r_max
    ref = exact.evaluate(r[sel], snap["time"])
    vol = snap["volume"][sel]
    l1 = float(np.sum(vol * np.abs(snap["density"][sel] - ref["density"])) / np.sum(vol))
    rel = l1 / exact.post_shock_density
    print(f"{name}: L1 density over r <= {r_max}: {l1:.3e} ({rel:.3e} of rho_post)")
    CASE.metric(f"{name}_l1_rho", l1, doc=f"{name}: L1 density, r <= {r_max}", rtol=1e-6)
    assert CASE.gate(f"{name} L1(density) / post-shock density", rel, "<=",
                     NOH_L1_GATES[name], "bounded error (regression bound ~1.3x measured)")


# --- heavy/light interface ----------------------------------------------------------------
def _heavy_light(name, u0, interval):
    _, snap = _robust(runs.get(name), name)
    first = read_snapshot(snapshot_files(runs.get(name).out)[0])
    x = snap["position"][:, 0]
    sel = (x >= interval[0]) & (x <= interval[1])
    du = float(np.max(np.abs(snap["velocity"][sel, 0] - u0)))
    dv = float(np.max(np.abs(snap["velocity"][sel, 1])))
    dp = float(np.max(np.abs(snap["pressure"][sel] - 1.0)))
    # the interface moves with the flow: last heavy particle, then and now
    heavy0 = np.max(first["position"][first["density"] > 10.0, 0])
    heavy = np.max(x[snap["density"] > 10.0])
    shift = abs(heavy - heavy0 - u0 * snap["time"])
    print(f"{name}: max|u - u0| {du:.2e}, max|v| {dv:.2e}, max|p - 1| {dp:.2e}, "
          f"interface shift error {shift:.2e}")
    ok = True
    for what, value in (("velocity error", du), ("transverse velocity", dv),
                        ("pressure error", dp), ("interface position error", shift)):
        CASE.metric(f"{name}_{what.replace(' ', '_')}", value, doc=f"{name}: max {what}")
        ok &= CASE.gate(f"{name} {what}", value, "<=", ROUND_OFF,
                        "exact to round-off on the regular lattice")
    assert ok


def test_heavy_light_interface_at_rest():
    """Density ratio 1e3 at rest in pressure equilibrium (t = 1): nothing moves."""
    _heavy_light("contact_rest", 0.0, (0.0, 1.0))


def test_heavy_light_interface_moving():
    """The same interface carried at u = 0.1 across the grid (heavy side Mach 2.7).

    Sampled on 0.25 < x < 1: the compression from the wall at x = 2 has its exact head at
    1.46, but the scheme's precursor runs ahead of it, decaying over ~0.3 (|u - 0.1| 3e-6 at
    1.2, 7e-8 at 1.15, 2e-11 at 1.05)."""
    _heavy_light("contact_moving", 0.1, (0.25, 1.0))


# A uniform gas at rest in a closed 16x16-cell box with a 5 % perturbed layout
# (verification/stiff/noisy_box.toml). Pure FLIP (numerics.noise_smoothing = 0) lets the noise
# grow: rms |u| / c = 0.015 at t = 0.5, 0.029 at 1, 0.100 at 2, 0.47 at 4 (max |u| 1.4 c, density
# 0.009 .. 5.4), energy conserved to 3e-15 (the kinetic energy comes out of the internal
# energy); the volume audit stops it at t = 3.5. Quiet FLIP, a gas default since issue 18, holds
# it at 0.0087, 0.0073, 0.0082, 0.0069 at t = 0.5, 1, 2, 4 (about 1900 steps).
def test_perturbed_layout_noise_does_not_grow():
    """A gas at rest on a perturbed layout stays at rest: rms |u| / c at t = 4 <= 0.05 (the
    issue's aim) and <= 2x that at 0.5."""
    run = runs.get("noisy_box").check_ok()
    rms = {}
    for f in snapshot_files(run.out):
        s = read_snapshot(f)
        rms[round(s["time"], 6)] = float(np.sqrt(np.mean(np.sum(s["velocity"] ** 2, axis=1)))
                                         / np.sqrt(1.4))
    print("noisy box rms |u| / c:", rms)
    CASE.metric("noisy_box_rms_u_over_c_t4", rms[4.0], doc="rms |u| / c at t = 4")
    CASE.metric("noisy_box_growth_t0.5_to_t4", rms[4.0] / rms[0.5],
                doc="growth of the rms particle velocity from t = 0.5 to 4")
    ok = CASE.gate("noisy box rms |u| / c at t = 4", rms[4.0], "<=", 0.05,
                   "a gas at rest stays at rest (issue 18's aim)")
    ok &= CASE.gate("noisy box growth t = 0.5 -> 4", rms[4.0] / rms[0.5], "<=", 2.0, "noise does not grow")
    assert ok


# --- CFL sweep ----------------------------------------------------------------------------
_sweep = {}


@pytest.fixture(scope="module")
def sweep(tmp_path_factory):
    """Every (case, variant, CFL) of the ladder, run once per session."""
    if not _sweep:
        root = tmp_path_factory.mktemp("cfl_sweep")
        specs = [(c, v, cfl) for c in cs.CASE_NAMES for v in cs.VARIANTS for cfl in cs.LADDER]
        for p in cs.run_points(specs, root):
            _sweep[(p["case"], p["variant"], p["cfl"])] = p
        _sweep["root"] = root
    return _sweep


def _bound(sweep, case):
    return cs.BOUND_FACTOR * sweep[(case, "default", cs.REFERENCE_CFL)]["error"]


# Gate on the limits: the default scheme and the PIC blend are stable up to the largest
# accepted CFL (1.0) on both cases (measured at 0db3384); the gate >= 0.8 leaves two ladder
# steps of margin before a loss of stability range fails CI. The other two variants are
# reported, not gated (see the xfail tests below).
LIMIT_GATES = {"default": 0.8, "pic_blend_0.95": 0.8}


def test_cfl_sweep(sweep):
    ok = True
    for case in cs.CASE_NAMES:
        bound = _bound(sweep, case)
        CASE.metric(f"cfl_bound_{case}", bound, doc=f"error bound of the {case} case "
                    f"({cs.BOUND_FACTOR} x default at CFL {cs.REFERENCE_CFL})")
        for v in cs.VARIANTS:
            pts = [sweep[(case, v, c)] for c in cs.LADDER]
            limit = cs.limit_of(pts, bound)
            row = " ".join(f"{p['cfl']:.1f}:{p['error']:.2e}"
                           + ("" if p["returncode"] == 0 else f"(rc {p['returncode']})")
                           + (f"(F{p['floors']})" if p["floors"] else "") for p in pts)
            print(f"CFL sweep {case} {v}: limit {limit:.1f}; {row}")
            CASE.metric(f"cfl_limit_{v}_{case}", limit, doc=f"largest stable CFL, {v}, "
                        f"{case} case (ladder 0.1..1.0; 1.0 = the largest accepted)",
                        rtol=0.0)
            finished = [p for p in pts if p["returncode"] == 0]
            CASE.series(f"cfl_{case}_{v}", [p["wall_seconds"] for p in finished],
                        [p["error"] for p in finished], "solver wall seconds",
                        "L1 error (u / (eps c): smooth; density: shock)", "work_precision",
                        fit=False, label=f"{case} {v}, CFL 0.1..1.0")
            # never a hang or a crash: every run ends with 0 (ok) or 3 (numerical failure)
            codes = {p["returncode"] for p in pts}
            ok &= CASE.gate(f"CFL sweep {case} {v}: exit codes other than 0/3",
                            len(codes - {0, 3}), "<=", 0, "no hang, crash or bad input")
            if v in LIMIT_GATES:
                ok &= CASE.gate(f"CFL limit {v} ({case})", limit, ">=", LIMIT_GATES[v],
                                "stable up to the largest accepted CFL (measured 1.0)")
    assert ok


def test_default_at_cfl_one_is_bounded(sweep):
    """The largest accepted CFL (1.0) with the default scheme completes with bounded error."""
    ok = True
    for case in cs.CASE_NAMES:
        p = sweep[(case, "default", 1.0)]
        ok &= CASE.gate(f"default at CFL 1.0 ({case}): error / bound", p["error"] /
                        _bound(sweep, case), "<=", 1.0, "completes, bounded error")
        ok &= p["returncode"] == 0 and p["floors"] == 0
    assert ok


# Unstable settings that an audit stops with exit 3.
CAUGHT = {
    # numerics.time_centred_pressure = false at CFL 0.8 on the standing wave: was exit 0 with an
    # L1 velocity error 3.5e5 x the wave amplitude at t = 8; the pressure at time n makes the
    # scheme anti-dissipative (the fluid's irreversible heat falls as its kinetic energy grows),
    # and the instability audit (processes/stability_audit) stops it at step ~227 (t ~ 4.8),
    # before the error has left round-off by much.
    ("pressure_at_n", 0.8),
    # numerics.shape = linear at CFL 0.4: was exit 0 with an L1 velocity error 2.1e5 x the wave
    # amplitude at t = 8 (the point-value hats fail the patch test). The irreversible heat grows
    # there (+5.7e-2 of the internal energy by t = 8); what goes wrong is volume consistency: the
    # median over interior cells of particle volume per cell volume is 1.01 at t = 2, 1.62 at 4,
    # 4.14 at 8 (GIMP: 1.000 throughout). The volume audit (processes/volume_audit) stops it at
    # step 420 (t = 3.6, median 1.51).
    ("linear_hats", 0.4),
}


@pytest.mark.parametrize("variant,cfl", sorted(CAUGHT), ids=lambda v: str(v))
def test_unstable_setting_is_stopped(sweep, variant, cfl):
    """An unstable setting ends with exit 3 and an audit's message, not exit 0 with garbage."""
    p = sweep[("smooth", variant, cfl)]
    print(f"{variant} at CFL {cfl} (smooth): exit {p['returncode']}; {p['stderr'][-300:]}")
    ok = CASE.gate(f"{variant} at CFL {cfl}: stopped with exit 3", float(p["returncode"] == 3), ">=", 1.0,
                   "an audit stops it (numerical failure), exit code "
                   f"{p['returncode']}")
    assert ok and "instability" in p["stderr"]


def test_cfl_above_one_is_rejected():
    """The scene caps the CFL at 1: a larger value is bad input (exit 2) naming the key."""
    run = runs.get("cfl_above_one")
    assert run.returncode == 2, run.stderr
    assert "run.cfl" in run.stderr or "cfl" in run.stderr


@pytest.mark.full
def test_cfl_limits_bisected(sweep):
    """Narrow every limit below the top of the ladder to 0.0125 by bisection."""
    for case in cs.CASE_NAMES:
        bound = _bound(sweep, case)
        for v in cs.VARIANTS:
            limit = cs.limit_of([sweep[(case, v, c)] for c in cs.LADDER], bound)
            high = cs.next_value(limit)
            if high is None:
                value = limit
            else:
                value = cs.bisect(case, v, limit, high, bound, sweep["root"])
            print(f"CFL limit {v} ({case}), bisected: {value:.4f}")
            CASE.metric(f"cfl_limit_bisected_{v}_{case}", value,
                        doc=f"largest stable CFL to 0.0125, {v}, {case} case", rtol=0.0)


def test_baseline():
    record.check_baseline("stiff")
