"""Piston-driven shock (prescribed-velocity boundary and the boundary-work ledger).

Gas at rest (rho 1, p 1, gamma 1.4) is pushed by a piston at x_min moving in at u_p = 0.5. In
the piston's frame this is the right half of the symmetric collision of two streams at +-u_p
(`RiemannProblem`), so the exact lab solution is that one shifted by u_p t. Measured at 128 cells
(rev. in README): post-shock L1 errors away from the piston face, shock position, the work the
piston did against the exact p* u_p t A, and the ledger-closed energy balance.
"""
import numpy as np
import pytest

from verification.exact.riemann import RiemannProblem
from verification.inchm_io import VERIFICATION_DIR, last_snapshot, read_history, read_summary, run_inchm

from verification import runs
from verification.vv import record

pytestmark = pytest.mark.quick
CASE = record.case("piston")

# Resolution ladder for the error-against-resolution and error-against-run-time plots
# (strip 4 cells wide at every resolution, as at 128 cells).
LADDER = (64, 128, 256, 512)
for _n in LADDER:
    _h = 1.0 / _n
    runs.register(f"piston_{_n}", "piston/piston.toml",
                  sets=[f"grid.cell={_h!r}", f"grid.y_max={4 * _h!r}",
                        f"bodies.0.shape.y_max={4 * _h!r}"])
UP, CELL, HEIGHT = 0.5, 1.0 / 128, 0.03125
EXACT = RiemannProblem(rho_l=1, u_l=UP, p_l=1, rho_r=1, u_r=-UP, p_r=1, gamma=1.4, x0=0.0)


@pytest.fixture(scope="module")
def run(tmp_path_factory):
    out = tmp_path_factory.mktemp("piston") / "out"
    proc = run_inchm(VERIFICATION_DIR / "piston" / "piston.toml", out, timeout=120)
    assert proc.returncode == 0, proc.stderr
    return out, last_snapshot(out)


def exact_lab(x, t):
    e = EXACT.evaluate(x - UP * t, t)  # frame of the piston face, which started at x = 0
    e["velocity"] = e["velocity"] + UP
    return e


def test_post_shock_state_away_from_the_face(run):
    """Away from the piston face (the first 4 cells carry the start-up transient, like wall
    heating) the L1 errors are those of a captured shock plus the shock's lag (next test);
    measured 2.20e-2 / 1.82e-2 / 3.59e-2 (density / velocity / pressure), gates ~1.3x measured
    (regression bounds, not accuracy claims)."""
    out, snap = run
    t, x = snap["time"], snap["position"][:, 0]
    e = exact_lab(x, t)
    far = x > UP * t + 4 * CELL
    l1 = {k: float(np.mean(np.abs(snap[k][far] - e[k][far]))) for k in ("density", "pressure")}
    l1["velocity"] = float(np.mean(np.abs(snap["velocity"][far, 0] - e["velocity"][far])))
    print("piston L1 away from the face:", l1)
    bounds = {"density": 2.9e-2, "velocity": 2.4e-2, "pressure": 4.7e-2}
    ok = []
    for k, bound in bounds.items():
        CASE.metric(f"l1_{k}", l1[k], rtol=1e-6, doc=f"L1 {k} away from the face, 128 cells")
        ok.append(CASE.gate(f"L1({k}) away from the face", l1[k], "<=", bound,
                            "regression bound ~1.3x measured"))
    CASE.profile("density", x, snap["density"], e["density"], "x", "density")
    assert all(ok), l1


def test_shock_position(run):
    """Shock where the density crosses half-way between 1 and rho*. Measured 1.76 cells behind
    the exact position: the particles at the piston face are over-compressed at start-up
    (density ~2.2 against rho* = 1.49, a wall-heating-like transient) and the mass they hold
    keeps the shock back. Gate 2.5 cells (regression bound); the start-up error is a known
    limitation (README)."""
    out, snap = run
    t, x, rho = snap["time"], snap["position"][:, 0], snap["density"]
    star = EXACT.star_state()
    # Right shock of the collision (Toro 4.59), moving into gas at -u_p in the piston frame.
    g, c = 1.4, np.sqrt(1.4)
    speed = -UP + c * np.sqrt((g + 1) / (2 * g) * star.p + (g - 1) / (2 * g))
    shock_exact = (speed + UP) * t
    order = np.argsort(x)
    xs, rs = x[order], rho[order]
    level = 0.5 * (1 + star.rho_r)
    shock = xs[np.where(rs > level)[0].max()]
    print(f"piston: shock at {shock:.4f}, exact {shock_exact:.4f}, {(shock - shock_exact) / CELL:+.2f} cells")
    CASE.metric("shock_offset_cells", (shock - shock_exact) / CELL, rtol=1e-6,
                doc="shock position - exact, in cells")
    assert CASE.gate("|shock offset| in cells", abs(shock - shock_exact) / CELL, "<=", 2.5,
                     "regression bound (start-up transient keeps it 1.8 cells behind)")


def test_boundary_work_and_energy_ledger(run):
    """The piston's work on the gas, booked in the ledger, against the exact p* u_p t A (the
    face pressure is p* once the start-up transient has passed: gate 3 %); the energy balance
    E(t) = E(0) + boundary_work closes to round-off (1e-12) on every history row."""
    out, snap = run
    summary = read_summary(out)
    hist = read_history(out)
    star = EXACT.star_state()
    exact_work = star.p * UP * snap["time"] * HEIGHT
    work = summary["ledger"]["boundary_work"]
    print(f"piston: boundary work {work:.6e}, exact {exact_work:.6e}, {100 * (work / exact_work - 1):+.2f} %")
    CASE.metric("work_error", work / exact_work - 1, rtol=1e-6, doc="piston work / exact - 1")
    assert CASE.gate("|piston work / exact p* u_p t A - 1|", abs(work / exact_work - 1), "<=",
                     0.03, "boundary work booked right (start-up transient allowed)")
    imbalance = np.max(np.abs(hist["energy_imbalance"])) / hist["total_energy"][0]
    assert CASE.gate("ledger balance (open problem): worst row / E0", imbalance, "<=", 1e-10,
                     "open problem: E(t) - E(0) - boundary work balances to 1e-10")
    assert imbalance <= 1e-12
    assert abs(summary["energy_error_rel"]) <= 1e-12
    # Momentum changes only by the reaction impulses of the piston and the walls.
    assert summary["momentum_error"] <= 1e-12 * summary["momentum_scale"]


def test_ladder():
    """L1 errors away from the face fall under refinement. A captured shock should converge at
    about first order in L1; measured at 7a58605: density 0.60/0.68/0.72, pressure
    0.59/0.67/0.71, velocity 0.70/0.79/0.48 (64..512 cells) -- below 1: the FLIP velocity
    noise behind the shock and the start-up over-compression at the face (whose mass keeps the
    shock ~1.8 cells back) do not shrink as fast as h. Gate: order >= 0.3 on every pair (the
    error keeps falling; a scheme that stops converging fails); the shortfall is in README."""
    errs, wall, h = {"density": [], "velocity": [], "pressure": []}, [], []
    for n in LADDER:
        run = runs.get(f"piston_{n}").check_ok()
        CASE.run_info(run)
        snap = last_snapshot(run.out)
        t, x = snap["time"], snap["position"][:, 0]
        e = exact_lab(x, t)
        far = x > UP * t + 4.0 / n
        for k in ("density", "pressure"):
            errs[k].append(float(np.mean(np.abs(snap[k][far] - e[k][far]))))
        errs["velocity"].append(float(np.mean(np.abs(snap["velocity"][far, 0] - e["velocity"][far]))))
        wall.append(read_summary(run.out)["wall_seconds"])
        h.append(1.0 / n)
    ok = []
    for k, v in errs.items():
        CASE.series(f"convergence_{k}", h, v, "cell size h", "L1 error (away from the face)",
                    "convergence", label=f"L1 {k}")
        CASE.series(f"work_precision_{k}", wall, v, "solver wall seconds", "L1 error",
                    "work_precision", label=f"L1 {k}")
        orders = [float(np.log2(a / b)) for a, b in zip(v, v[1:])]
        print(f"piston L1 {k}: {['%.3e' % x for x in v]}, orders {['%.2f' % o for o in orders]}")
        for o, n in zip(orders, LADDER[1:]):
            ok.append(CASE.gate(f"L1({k}) order {n // 2}->{n}", o, ">=", 0.3,
                                "keeps converging (about 1 expected for a captured shock; "
                                "0.5-0.8 measured)"))
    assert all(ok)


def test_baseline():
    record.check_baseline("piston")
