"""Detonation at constant velocity (M17, issue 20): a planar CJ detonation of an ideal-gas
(gamma = 3) product lit at a rigid wall, against the exact CJ state and Taylor wave
(verification/exact/detonation.py). See README.md in this folder.

Measured at 100 / 200 / 400 / 800 cells (2026-12-24, the first programmed burn): L1 pressure
7.66e-3 / 4.07e-3 / 2.12e-3 / 1.29e-3 (orders 0.91, 0.94, 0.72), L1 density 2.50e-2 / 1.37e-2 /
7.42e-3 / 3.95e-3; the peak pressure behind the front 0.2328 / 0.2417 / 0.2471 / 0.2507 Mbar
against P_CJ = 0.256 (the ramp and the stencil smear the spike: 9.1, 5.6, 3.5, 2.0 % short);
the plateau at rest 0.07623 / 0.07594 / 0.07588 / 0.07586 against 0.075852; energy balanced
with the ledger's release to 3e-15.
"""

import numpy as np
import pytest

from verification import runs
from verification.exact.detonation import PlanarDetonation
from verification.inchm_io import read_snapshot, read_summary, snapshot_files
from verification.vv import record

pytestmark = pytest.mark.quick
CASE = record.case("detonation")

EXACT = PlanarDetonation(gamma=3.0, rho0=1.6, D=0.8)
LENGTH = 4.0
LADDER = {"quick": [100, 200, 400], "full": [100, 200, 400, 800]}


def _sets(cells):
    h = LENGTH / cells
    strip = 4 * h
    return [f"grid.cell={h!r}", f"grid.y_max={strip!r}", f"bodies.0.shape.y_max={strip!r}",
            f"detonation.segments=[0.0, 0.0, 0.0, {strip!r}]"]


def _name(cells):
    return f"detonation_planar_{cells}"


for _tier, _cells in LADDER.items():
    for _n in _cells:
        if _tier == "full" and _n in LADDER["quick"]:
            continue
        runs.register(_name(_n), "detonation/planar_gamma3.toml", sets=_sets(_n), threads=1, tier=_tier)


def _last(cells):
    run = runs.get(_name(cells)).check_ok()
    return run, read_snapshot(snapshot_files(run.out)[-1])


def _errors(snap):
    t, x = snap["time"], snap["position"][:, 0]
    e = EXACT(x, t)
    return {"pressure": float(np.mean(np.abs(snap["pressure"] - e["pressure"]))),
            "density": float(np.mean(np.abs(snap["density"] - e["density"]))),
            "velocity": float(np.mean(np.abs(snap["velocity"][:, 0] - e["velocity"])))}


def test_taylor_wave_converges():
    """L1 errors of pressure, density and velocity over the whole strip (front, Taylor wave,
    plateau, unburnt explosive) at t = 4 us fall at about first order (a front carries a jump);
    gate: order >= 0.6 on every pair, the 200-cell errors within 1.3x of those measured."""
    errs, wall, h = {"pressure": [], "density": [], "velocity": []}, [], []
    for n in LADDER["quick"]:
        run, snap = _last(n)
        CASE.run_info(run)
        for k, v in _errors(snap).items():
            errs[k].append(v)
        wall.append(read_summary(run.out)["wall_seconds"])
        h.append(LENGTH / n)
    ok = []
    for k, v in errs.items():
        CASE.series(f"convergence_{k}", h, v, "cell size h", f"L1 error of {k}", "convergence", label=f"L1 {k}")
        CASE.series(f"work_precision_{k}", wall, v, "solver wall seconds", f"L1 error of {k}", "work_precision",
                    label=f"L1 {k}")
        orders = [float(np.log2(a / b)) for a, b in zip(v, v[1:])]
        print(f"detonation L1 {k}: {['%.3e' % x for x in v]}, orders {['%.2f' % o for o in orders]}")
        for o, n in zip(orders, LADDER["quick"][1:]):
            ok.append(CASE.gate(f"L1({k}) order {n // 2}->{n}", o, ">=", 0.6,
                                "about first order expected behind a front (0.9 measured)"))
    bounds = {"pressure": 1.3 * 4.07e-3, "density": 1.3 * 1.37e-2, "velocity": 1.3 * 3.46e-3}
    for k, bound in bounds.items():
        CASE.metric(f"l1_{k}_200", errs[k][1], rtol=1e-6, doc=f"L1 {k} at 200 cells, t = 4 us")
        ok.append(CASE.gate(f"L1({k}) at 200 cells", errs[k][1], "<=", bound, "regression bound 1.3x measured"))
    assert all(ok), errs


def test_cj_state_and_plateau():
    """Behind the front the CJ state: the peak pressure tends to P_CJ = rho0 D^2 / (gamma + 1) as
    h -> 0 (its deficit falls at order >= 0.4 and is under 5 % at 400 cells); the front, where the
    pressure crosses P_CJ / 2, within 2 cells of D t; the products at rest near the wall at the
    Taylor wave's plateau pressure to 1 %."""
    cj = EXACT.cj()
    deficits, ok = [], []
    for n in LADDER["quick"]:
        _, snap = _last(n)
        t, x, p = snap["time"], snap["position"][:, 0], snap["pressure"]
        deficits.append(1.0 - p.max() / cj["pressure"])
        h = LENGTH / n
        front = x[p > 0.5 * cj["pressure"]].max()
        ok.append(CASE.gate(f"front offset in cells, {n} cells", abs(front - EXACT.D * t) / h, "<=", 2.0,
                            "the front runs at D"))
        plateau = x < 0.4 * EXACT.D * t
        exact_plateau = float(EXACT(x[plateau], t)["pressure"].mean())
        ok.append(CASE.gate(f"plateau pressure error, {n} cells", abs(p[plateau].mean() / exact_plateau - 1), "<=",
                            0.01, "the Taylor wave brings the products to rest"))
        if n == 200:
            e = EXACT(x, t)
            order = np.argsort(x)
            CASE.profile("pressure", x[order], p[order], e["pressure"][order], "x [cm]", "pressure [Mbar]")
    print("detonation: peak pressure deficit against P_CJ:", ["%.4f" % d for d in deficits])
    for n, d in zip(LADDER["quick"], deficits):
        CASE.metric(f"cj_deficit_{n}", d, rtol=1e-6, doc=f"1 - max P / P_CJ at {n} cells")
    for n, a, b in zip(LADDER["quick"][1:], deficits, deficits[1:]):
        ok.append(CASE.gate(f"P_CJ deficit order {n // 2}->{n}", float(np.log2(a / b)), ">=", 0.4,
                            "the spike converges to the CJ pressure (0.7 measured)"))
    ok.append(CASE.gate("P_CJ deficit at 400 cells", deficits[-1], "<=", 0.05, "3.5 % measured", headline=True))
    assert all(ok), deficits


def test_energy_released_is_booked():
    """Total energy = initial + the chemical energy released (the ledger's detonation_energy) to
    round-off, and the release equals q times the burnt mass, sum m F q, from the snapshot (an
    independent count); the lighting times are x / D."""
    run, snap = _last(200)
    summary = read_summary(run.out)
    assert CASE.gate("energy balance with the release", abs(summary["energy_error_rel"]), "<=", 1e-12,
                     "ledger-corrected energy error")
    released = summary["ledger"]["detonation_energy"]
    burnt = float(np.sum(snap["mass"] * snap["burn_fraction"])) * EXACT.q
    assert CASE.gate("release / (q sum m F) - 1", abs(released / burnt - 1), "<=", 1e-12, "booked as released")
    first = read_snapshot(snapshot_files(run.out)[0])
    assert first["time"] == 0.0
    lit = first["lighting_time"]
    assert np.allclose(lit, first["position"][:, 0] / EXACT.D, rtol=0, atol=1e-12)


def test_restart_continues_bit_for_bit(tmp_path):
    """The burn's state (lighting_time, burn_fraction) is in the snapshots: a run restarted from
    its 2 us snapshot ends with the uninterrupted run's fields, bit for bit."""
    from verification.inchm_io import VERIFICATION_DIR, run_inchm
    run, whole = _last(100)
    mid = next(f for f in snapshot_files(run.out) if read_snapshot(f)["time"] == 2.0)
    out = tmp_path / "restarted"
    proc = run_inchm(VERIFICATION_DIR / "detonation" / "planar_gamma3.toml", out, sets=_sets(100),
                     extra_args=["--restart", str(mid)])
    assert proc.returncode == 0, proc.stderr
    again = read_snapshot(snapshot_files(out)[-1])
    assert again["time"] == whole["time"]
    for k in ("position", "velocity", "density", "specific_internal_energy", "pressure", "burn_fraction",
              "lighting_time"):
        assert np.array_equal(again[k], whole[k]), k


@pytest.mark.parametrize("set_,says", [
    ('detonation.material="nitro"', "no material named 'nitro'"),
    ("detonation.points=[0.1, 0.2, 0.3]", "pairs"),
    ("detonation.segments=[]", "give the initiation"),
    ('detonation.speed="-1 km/s"', "speed"),
])
def test_bad_detonation_input_exits_2(set_, says, tmp_path):
    from verification.inchm_io import VERIFICATION_DIR, run_inchm
    proc = run_inchm(VERIFICATION_DIR / "detonation" / "planar_gamma3.toml", tmp_path / "out", sets=[set_])
    assert proc.returncode == 2, proc.stderr
    assert "detonation" in proc.stderr and says in proc.stderr, proc.stderr


# TNT with JWL products (planar_tnt_jwl.toml; Dobratz and Crawford 1985).
TNT = dict(rho0=1.63, a=3.712, b=0.03231, r1=4.15, r2=0.95, omega=0.30, q=0.07 / 1.63)
TNT_D = 0.693
for _n in (100, 200, 400):
    runs.register(f"detonation_tnt_{_n}", "detonation/planar_tnt_jwl.toml", sets=_sets(_n), threads=1)


def test_jwl_cj_state_converges():
    """TNT (JWL products): the peak pressure and density behind the front tend to the CJ state of
    the JWL/CJ relations (JwlCj: 21.0 GPa, 2.228 g/cm3 at D_CJ = 6.929 km/s, the handbook's D
    to 0.01 %) as h -> 0. Measured at 100 / 200 / 400 cells: pressure 11.8 / 7.5 / 4.3 % short
    (orders 0.65, 0.8), density 4.4 / 2.7 / 1.6 % short; the front (P = P_CJ / 2) 1.4-1.7 cells
    behind D t (the 2-cell ramp); energy with the release to 3e-15."""
    from verification.exact.detonation import JwlCj
    cj = JwlCj(**TNT)
    print(f"TNT JWL CJ: D {cj.D:.5f} cm/us, P {cj.pressure:.5f} Mbar, rho {cj.density:.4f}, u {cj.velocity:.4f}")
    ok = [CASE.gate("D_CJ of the JWL data / the scene's D - 1", abs(cj.D / TNT_D - 1), "<=", 1e-3,
                    "the handbook's D is the JWL's CJ speed (so the burn carries the CJ state)")]
    p_def, rho_def = [], []
    for n in (100, 200, 400):
        run = runs.get(f"detonation_tnt_{n}").check_ok()
        CASE.run_info(run)
        s = read_snapshot(snapshot_files(run.out)[-1])
        x, p = s["position"][:, 0], s["pressure"]
        p_def.append(1 - p.max() / cj.pressure)
        rho_def.append(1 - s["density"].max() / cj.density)
        h = LENGTH / n
        ok.append(CASE.gate(f"TNT front offset in cells, {n} cells", abs(x[p > 0.5 * cj.pressure].max() - TNT_D * s["time"]) / h,
                            "<=", 2.0, "the front runs at D (1.4-1.7 cells behind: the ramp)"))
        assert abs(read_summary(run.out)["energy_error_rel"]) <= 1e-12
    print("TNT deficits: pressure", ["%.4f" % d for d in p_def], "density", ["%.4f" % d for d in rho_def])
    CASE.series("tnt_cj_pressure_deficit", [LENGTH / n for n in (100, 200, 400)], p_def, "cell size h",
                "1 - max P / P_CJ", "convergence", label="TNT (JWL) CJ pressure deficit")
    for n, a, b in zip((200, 400), p_def, p_def[1:]):
        ok.append(CASE.gate(f"TNT P_CJ deficit order {n // 2}->{n}", float(np.log2(a / b)), ">=", 0.4,
                            "converging to the JWL CJ pressure (0.65-0.8 measured)"))
    ok.append(CASE.gate("TNT P_CJ deficit at 400 cells", p_def[-1], "<=", 0.06, "4.3 % measured"))
    ok.append(CASE.gate("TNT rho_CJ deficit at 400 cells", rho_def[-1], "<=", 0.03, "1.6 % measured"))
    assert all(ok), (p_def, rho_def)
