"""Contact between bodies (M6): bodies on their own velocity fields meet, slide and separate.
See README.md; the algorithm is in solver/processes/contact/contact_stages.cpp.

- bar_rebound.toml: two identical elastic bars meet head on at +-v. Linear elastic theory
  (uniaxial strain): the contact force is constant for 2 L / c_L, so each bar's momentum falls
  linearly from +m v to -m v, crossing zero at L / c_L, and the bars leave with their velocities
  reversed. Measured: the rebound momentum ratio (exact -1) and the zero crossing against
  L / c_L, on a ladder of cells; the same scene without [contact] (one shared velocity field)
  is the control: the bars stay stuck.
- sliding_block.toml: a block slides on a base under a body force g with Coulomb friction mu:
  its velocity falls at mu g (exact); frictionless, it keeps its velocity; x momentum of the
  two bodies together is conserved (free-slip floor), energy to round-off.
"""
import re
import tempfile
from pathlib import Path

import numpy as np
import pytest

from verification import runs
from verification.inchm_io import inchm_results, read_history, read_summary
from verification.vv import record

CASE = record.case("contact")
HERE = Path(__file__).resolve().parent
BAR = HERE / "bar_rebound.toml"
SLIDE = HERE / "sliding_block.toml"

# Paper's steel: K = rho0 c0^2, G from nu = 0.28; c_L = sqrt((K + 4/3 G) / rho0).
RHO0, C0, NU = 7.85, 0.467, 0.28
K = RHO0 * C0 ** 2
G = 3 * K * (1 - 2 * NU) / (2 * (1 + NU))
C_L = np.sqrt((K + 4 * G / 3) / RHO0)
BAR_LENGTH = 2.0                 # cm, each bar
V_BAR = 0.001                    # cm/us (10 m/s)
GRAVITY = 1e-4                   # cm/us^2 (the scene's 1e6 m/s^2)
M_BLOCK, M_BASE = 7.85 * 1.0 * 0.5, 7.85 * 5.0 * 0.5   # g per cm of depth

QUICK_CELLS, FULL_CELLS = (0.04, 0.02, 0.01), (0.04, 0.02, 0.01, 0.005)
FRICTIONS = (0.0, 0.1, 0.3)

# Control: the same bars with no [contact] block (one shared velocity field).
_control_dir = Path(tempfile.mkdtemp(prefix="inchm_contact_"))
CONTROL = _control_dir / "bar_stuck.toml"
CONTROL.write_text(re.sub(r"^\[contact\]\s*$", "", BAR.read_text(encoding="utf-8"), flags=re.M),
                   encoding="utf-8")

for _c in FULL_CELLS:
    runs.register(f"contact_bar_h{_c:g}", str(BAR), sets=[f"grid.cell={_c!r}"],
                  tier="quick" if _c in QUICK_CELLS else "full")
runs.register("contact_bar_stuck", str(CONTROL), tier="quick")
# Gapped bars: the right bar starts GAP to the right, so the bars meet at GAP / (2 v) = 10 us and
# then rebound as the touching pair does. GAP is a whole number of particle spacings on every
# cell of the ladder (the seeding fills whole sub-cells) and 2 cells at the finest: without the
# gap check the bars share nodes from the start.
GAP = 0.02                        # cm
GAP_TOLERANCE = 0.01              # cells: the [contact] default (solver/processes/contact/contact_stages.cpp)
_gapped = [f"bodies.1.shape.x_min={3.0 + GAP!r}", f"bodies.1.shape.x_max={5.0 + GAP!r}", "run.end_time=20.0"]
for _c in QUICK_CELLS:
    runs.register(f"contact_gap_h{_c:g}", str(BAR), sets=[f"grid.cell={_c!r}"] + _gapped, tier="quick")
runs.register("contact_gap_nocheck", str(BAR), sets=["grid.cell=0.02", "contact.gap_check=false"] + _gapped,
              tier="quick")
for _mu in FRICTIONS:
    runs.register(f"contact_slide_mu{_mu:g}", str(SLIDE), sets=[f"contact.friction={_mu!r}"], tier="quick")


def materials(out):
    """materials.csv -> {material: {column: array}}."""
    table = inchm_results.Run(out).materials()
    return {name: table.select(material=name) for name in sorted(set(table["material"]))}


def audited(name):
    """A finished run with its energy and momentum audit checked."""
    run = runs.get(name).check_ok()
    CASE.run_info(run)
    s = read_summary(run.out)
    h = read_history(run.out)
    energy = float(np.max(np.abs(h["energy_imbalance"]))) / abs(h["total_energy"][0])
    CASE.metric(f"{name}_energy_balance", energy, doc="max |E(t) - E0 - ledger| / E0")
    assert CASE.gate(f"{name}: energy balance / E0", energy, "<=", 1e-12, "contact heat returned to E")
    CASE.drift_from_history(run, name)
    return run, s, h


def bar_measure(name):
    run, s, h = audited(name)
    m = materials(run.out)
    left = m["left_bar"]
    t, p = left["time"], left["momentum_x"]
    p0 = p[0]
    ratio = p[-1] / p0
    k = int(np.argmax(p < 0))  # first row after the zero crossing
    crossing = t[k - 1] + (t[k] - t[k - 1]) * p[k - 1] / (p[k - 1] - p[k])
    total = h["momentum_x"]
    mom = float(np.max(np.abs(total - total[0]))) / abs(p0)
    return {"ratio": ratio, "crossing": crossing, "momentum": mom, "contact_heat": s["ledger"]["contact_heat"],
            "e0": s["ledger"]["initial_total_energy"], "wall": s["wall_seconds"]}


def bar_ladder(cells):
    exact_crossing = BAR_LENGTH / C_L
    errs, times, walls = [], [], []
    for c in cells:
        r = bar_measure(f"contact_bar_h{c:g}")
        err = abs(1 + r["ratio"])
        terr = r["crossing"] / exact_crossing - 1
        errs.append(err), times.append(abs(terr)), walls.append(r["wall"])
        print(f"contact bar cell {c}: rebound momentum ratio {r['ratio']:.5f} (exact -1), zero crossing "
              f"{r['crossing']:.4f} us vs L/c_L {exact_crossing:.4f} ({terr:+.3%}), momentum drift {r['momentum']:.1e}, "
              f"contact heat {r['contact_heat'] / r['e0']:.2e} E0")
        CASE.metric(f"rebound_ratio_h{c:g}", r["ratio"], rtol=1e-6, doc="left bar's final / initial momentum (exact -1)")
        CASE.metric(f"crossing_error_h{c:g}", terr, atol=1e-6, doc="momentum zero crossing / (L / c_L) - 1")
        CASE.metric(f"contact_heat_fraction_h{c:g}", r["contact_heat"] / r["e0"], doc="kinetic energy the contact turned into heat / E0")
        assert CASE.gate(f"bar h {c:g}: total momentum drift / m v", r["momentum"], "<=", 1e-12,
                         "the contact's corrections cancel")
        assert CASE.gate(f"bar h {c:g}: bars rebound (ratio <= -0.8)", r["ratio"], "<=", -0.8,
                         "they separate with reversed velocity")
    CASE.series("bar_rebound_error", [1 / c for c in cells], errs, "1/h [1/cm]", "|1 + p_end / p_0|",
                "convergence", label="rebound momentum")
    CASE.series("bar_crossing_error", [1 / c for c in cells], times, "1/h [1/cm]", "|t_0 / (L/c_L) - 1|",
                "convergence", label="zero crossing")
    CASE.series("bar_rebound_work_precision", walls, errs, "wall time [s]", "|1 + p_end / p_0|", "work_precision")
    return errs, times


@pytest.mark.quick
def test_bar_rebound_quick():
    errs, times = bar_ladder(QUICK_CELLS)
    # Gates: at the finest quick cell within 5 % of a perfect rebound and 2 % of L / c_L, and
    # the rebound error falls with the cell.
    assert CASE.gate("bar finest: |1 + rebound ratio|", errs[-1], "<=", 0.05, "elastic theory: -1")
    assert CASE.gate("bar finest: |zero crossing / (L/c_L) - 1|", times[-1], "<=", 0.02, "elastic theory")
    assert CASE.gate("bar: rebound error falls (finest / coarsest)", errs[-1] / errs[0], "<=", 0.8, "converges")


@pytest.mark.full
def test_bar_rebound_full():
    errs, _ = bar_ladder(FULL_CELLS)
    assert CASE.gate("bar full finest: |1 + rebound ratio|", errs[-1], "<=", 0.03, "elastic theory: -1")


def first_touch(name):
    """(time of the first history row where the left bar's momentum moved, largest dt, history rows)."""
    run, s, h = audited(name)
    left = materials(run.out)["left_bar"]
    t, p = left["time"], left["momentum_x"]
    moved = np.abs(p / p[0] - 1) > 1e-9
    t_first = float(t[np.argmax(moved)]) if moved.any() else float("inf")
    return run, t_first, float(np.max(h["dt"])), t, p


@pytest.mark.quick
def test_gapped_bars_meet_on_time():
    """The gap check: bars GAP apart keep their momentum until they meet, then rebound."""
    t_meet = GAP / (2 * V_BAR)
    exact_crossing = t_meet + BAR_LENGTH / C_L
    errs = []
    for c in QUICK_CELLS:
        name = f"contact_gap_h{c:g}"
        run, t_first, dt, t, p = first_touch(name)
        # Earliest allowed: the tolerance's stand-off (closing speed 2 v) and one step of the
        # predicted gap; latest: the step after the meeting plus the history stride.
        early = GAP_TOLERANCE * c / (2 * V_BAR) + dt
        stride = 5 * dt + dt  # bar_rebound.toml: history every 5 steps
        k = int(np.argmax(p < 0))
        crossing = t[k - 1] + (t[k] - t[k - 1]) * p[k - 1] / (p[k - 1] - p[k])
        err = crossing / exact_crossing - 1
        ratio = p[-1] / p[0]
        errs.append(abs(err))
        print(f"contact gapped bars cell {c}: first momentum change at {t_first:.3f} us (meet {t_meet:.3f}, allowed "
              f"[{t_meet - early:.3f}, {t_meet + stride:.3f}]), zero crossing {crossing:.4f} vs {exact_crossing:.4f} "
              f"({err:+.3%}), rebound ratio {ratio:.5f}")
        CASE.metric(f"gap_first_touch_h{c:g}", t_first, "us", rtol=1e-6, doc=f"first change of the left bar's momentum (bars meet at {t_meet:g} us)")
        CASE.metric(f"gap_crossing_error_h{c:g}", err, atol=1e-6, doc="momentum zero crossing / (t_meet + L / c_L) - 1")
        CASE.metric(f"gap_rebound_ratio_h{c:g}", ratio, rtol=1e-6, doc="left bar's final / initial momentum (exact -1)")
        assert CASE.gate(f"gapped bars h {c:g}: no contact before they meet (first change - t_meet) [us]",
                         t_first - t_meet, ">=", -early, "tolerance stand-off + one step")
        assert CASE.gate(f"gapped bars h {c:g}: contact once they meet (first change - t_meet) [us]",
                         t_first - t_meet, "<=", stride, "one step + the history stride")
        assert CASE.gate(f"gapped bars h {c:g}: bars rebound (ratio <= -0.8)", ratio, "<=", -0.8, "they separate")
    assert CASE.gate("gapped bars finest: |zero crossing / (t_meet + L/c_L) - 1|", errs[-1], "<=", 0.02,
                     "elastic theory after the meeting")
    assert CASE.gate("gapped bars: crossing error falls (finest / coarsest)", errs[-1] / errs[0], "<=", 0.5,
                     "the stand-off is a fraction of a cell")


@pytest.mark.quick
def test_without_gap_check_gapped_bars_touch_at_once():
    """The control: with gap_check = false the bars, 1 cell apart, interact from the first steps."""
    run, t_first, dt, t, p = first_touch("contact_gap_nocheck")
    print(f"contact gapped bars without the gap check (cell 0.02): first momentum change at {t_first:.3f} us "
          f"(they meet at {GAP / (2 * V_BAR):.3f})")
    CASE.metric("gap_nocheck_first_touch", t_first, "us", rtol=1e-6, doc="the same with contact.gap_check = false")
    assert CASE.gate("control: without the gap check the bars feel each other before 1 us", t_first, "<", 1.0,
                     "the test can tell the gap check from none")


@pytest.mark.quick
def test_without_contact_the_bars_stick():
    """The control: one shared velocity field cannot let go (the face carries tension)."""
    run, s, h = audited("contact_bar_stuck")
    left = materials(run.out)["left_bar"]
    ratio = left["momentum_x"][-1] / left["momentum_x"][0]
    gap = materials(run.out)["right_bar"]["x_min"][-1] - left["x_max"][-1]
    print(f"contact control (no [contact]): left bar momentum ratio {ratio:.4f}, gap between particle centres {gap:.4f} cm")
    CASE.metric("stuck_ratio", ratio, rtol=1e-6, doc="left bar's final / initial momentum without contact")
    assert CASE.gate("control: no rebound without [contact] (ratio > -0.5)", ratio, ">", -0.5,
                     "the test can tell contact from no contact")


@pytest.mark.quick
@pytest.mark.parametrize("mu", FRICTIONS)
def test_sliding_block(mu):
    run, s, h = audited(f"contact_slide_mu{mu:g}")
    m = materials(run.out)
    t = m["block"]["time"]
    v = m["block"]["momentum_x"] / m["block"]["mass"]
    sel = t >= 10.0  # after the first ringing of the block's weight coming on
    slope = float(np.polyfit(t[sel], v[sel], 1)[0])
    exact = -mu * GRAVITY
    total = m["block"]["momentum_x"] + m["base"]["momentum_x"]
    drift = float(np.max(np.abs(total - total[0]))) / abs(total[0])
    print(f"contact sliding mu {mu}: block dv/dt {slope:.6e} cm/us^2 vs -mu g {exact:.6e}; "
          f"v_end / v0 {v[-1] / v[0]:.5f}; x momentum drift {drift:.1e}")
    CASE.metric(f"slide_deceleration_mu{mu:g}", slope, "cm/us^2", rtol=1e-6, doc="fitted dv/dt of the block, t >= 10 us")
    assert CASE.gate(f"slide mu {mu:g}: x momentum of block + base / p0", drift, "<=", 1e-12,
                     "free-slip floor: no x force from outside")
    if mu == 0.0:
        loss = 1 - v[-1] / v[0]
        CASE.metric("slide_frictionless_velocity_loss", loss, doc="1 - v_end / v0 over 100 us")
        assert CASE.gate("slide frictionless: |velocity loss| over 100 us", abs(loss), "<=", 0.005,
                         "free slip: the block keeps its velocity")
    else:
        err = slope / exact - 1
        CASE.metric(f"slide_deceleration_error_mu{mu:g}", err, doc="dv/dt / (-mu g) - 1")
        assert CASE.gate(f"slide mu {mu:g}: |dv/dt / (-mu g) - 1|", abs(err), "<=", 0.02, "Coulomb friction")


def test_baseline():
    record.check_baseline("contact")
