"""Instant spall (M16, the paper's pressure_cutoff fracture) in a symmetric square-pulse plate
impact (1D strip, planar): a steel flyer of thickness DELTA at v hits a steel target of
thickness H at rest (spall.toml). Acoustic theory (gas dynamics, c0 the bulk sound speed):

- impact pressure P0 = rho0 c0 v / 2; the tension where the two release waves meet is -P0, so
  the target spalls iff v >= V_TH = 2 |P_sp| / (rho0 c0);
- the spall plane is at DELTA from the target's rear free surface, reached at
  t = (H + DELTA) / c0 after impact;
- the spalled layer (mass rho0 DELTA) carries the flyer's momentum: it leaves at v.

Measured from the outputs: the spall time is the first history row (one per step) with
fracture_failures > 0; the spall plane is the mean initial (Lagrangian) position of the failed
particles (damage = 1 in the final snapshot); the layer velocity is the momentum over the mass
of everything beyond that plane at the end (t = 6 us; the layer's momentum no longer changes
once the void is open). Three grids in the quick tier (0.02, 0.01, 0.005 cm: 25, 50, 100 cells
across the flyer), 0.0025 cm in the full tier. The numerical fronts are spread by the scheme
(the release fronts by dispersion, the shock by the viscosity), so the tension ramps up over a
few cells instead of jumping: the failure comes late by a few cells' transit and the layer
loses the impulse that the ramp transmits before it fails; both errors converge with the grid.
"""
import numpy as np
import pytest

from verification import runs
from verification.inchm_io import read_history, read_snapshot, read_summary, snapshot_files
from verification.vv import record

CASE = record.case("fracture")
SCENE = "fracture/spall.toml"
RHO0, C0, P_SP = 7.85, 0.55, -0.011  # g/cm3, cm/us, 100 GPa (-1.1 GPa)
DELTA, H, X_IMPACT = 0.5, 1.5, 1.5  # cm
REAR = X_IMPACT + H
V_TH = 2 * abs(P_SP) / (RHO0 * C0)  # 0.0050955 cm/us = 50.95 m/s
T_SPALL = (H + DELTA) / C0  # 3.636 us
QUICK_CELLS, FULL_CELLS = (0.02, 0.01, 0.005), (0.0025, 0.00125)


def sets(cell, factor):
    """The overrides of one run: the cell (the strip two cells thick) and v = factor V_TH."""
    y = f"{2 * cell!r}"
    return [f"grid.cell={cell!r}", f"grid.y_max={y}", f"bodies.0.shape.y_max={y}", f"bodies.1.shape.y_max={y}",
            f"bodies.0.velocity=[{factor * V_TH!r}, 0]"]


def name(cell, factor):
    return f"fracture_spall_h{cell:g}_x{factor:g}"


for _c in QUICK_CELLS + FULL_CELLS:
    runs.register(name(_c, 1.25), SCENE, sets=sets(_c, 1.25), tier="quick" if _c in QUICK_CELLS else "full")
for _c in (0.02, 0.005):
    runs.register(name(_c, 0.75), SCENE, sets=sets(_c, 0.75), tier="quick")


def measure(cell, factor):
    run = runs.get(name(cell, factor)).check_ok()
    CASE.run_info(run)
    summary = read_summary(run.out)
    assert abs(summary["energy_error_rel"]) <= 1e-12, summary["energy_error_rel"]
    files = snapshot_files(run.out)
    first, last = read_snapshot(files[0]), read_snapshot(files[-1])
    x0 = dict(zip(first["id"].tolist(), first["position"][:, 0]))
    lagrangian = np.array([x0[i] for i in last["id"].tolist()])
    damage = last["damage"]
    hist = read_history(run.out)
    failed = hist["fracture_failures"] > 0
    out = {"failures": float(hist["fracture_failures"][-1]), "cell": cell}
    # A failed particle carries no tension: its pressure is >= 0 in every snapshot.
    out["failed_min_pressure"] = min(
        float(np.min(s["pressure"][s["damage"] == 1], initial=0.0)) for s in map(read_snapshot, files))
    if not failed.any():
        return out
    plane = float(np.mean(lagrangian[damage == 1]))
    beyond = lagrangian > plane
    m, u = last["mass"], last["velocity"][:, 0]
    out.update(time=float(hist["time"][np.argmax(failed)]), plane=plane, depth=REAR - plane,
               width=float(np.ptp(lagrangian[damage == 1])),
               layer_velocity=float(np.sum(m[beyond] * u[beyond]) / np.sum(m[beyond])))
    return out


def ladder(cells):
    rows = [measure(c, 1.25) for c in cells]
    v = 1.25 * V_TH
    for r in rows:
        assert r["failures"] > 0, f"no spall at 1.25 x threshold, cell {r['cell']}"
        r["time_error"] = r["time"] / T_SPALL - 1
        r["depth_error_cells"] = (r["depth"] - DELTA) / r["cell"]
        r["velocity_error"] = r["layer_velocity"] / v - 1
        tag = f"h{r['cell']:g}"
        CASE.metric(f"spall_time_error_{tag}", r["time_error"], doc="first failure time / ((H + delta)/c0) - 1",
                    atol=1e-3)
        CASE.metric(f"spall_depth_error_cells_{tag}", r["depth_error_cells"],
                    doc="(rear - mean Lagrangian x of failed particles - delta) / cell", atol=0.05)
        CASE.metric(f"layer_velocity_error_{tag}", r["velocity_error"], doc="layer momentum / mass / v - 1", atol=1e-3)
        CASE.metric(f"damage_width_cells_{tag}", r["width"] / r["cell"], doc="extent of the failed zone / cell")
        print(f"h {r['cell']:g}: spall at {r['time']:.4f} us ({r['time_error']:+.2%}), depth {r['depth']:.4f} cm "
              f"({r['depth_error_cells']:+.2f} cells), failed zone {r['width'] / r['cell']:.1f} cells, "
              f"layer {r['layer_velocity'] / v:.4f} v, failed particles {r['failures']:g}")
    return rows


def gates(rows, time_limits, velocity_limits):
    ok = []
    for r, tl, vl in zip(rows, time_limits, velocity_limits):
        tag = f"h = {r['cell']:g} cm"
        ok.append(CASE.gate(f"failed particles carry no tension ({tag})", r["failed_min_pressure"], ">=", 0.0))
        ok.append(CASE.gate(f"|spall depth - delta| / cell ({tag})", abs(r["depth_error_cells"]), "<=", 2.0,
                            "within 2 cells of delta from the rear free surface"))
        ok.append(CASE.gate(f"|spall time / ((H + delta)/c0) - 1| ({tag})", abs(r["time_error"]), "<=", tl,
                            headline=r is rows[-1]))
        ok.append(CASE.gate(f"|layer velocity / v - 1| ({tag})", abs(r["velocity_error"]), "<=", vl))
    return ok


@pytest.mark.quick
def test_spall_threshold():
    """v = 1.25 V_TH spalls, 0.75 V_TH does not (at the coarsest and the finest quick grid).
    Measured (without fracture, v = V_TH, h = 0.02): the scheme's largest tension is 1.195 P0
    (FLIP overshoot where the release waves cross; the shock overshoots by 1.14), so the
    numerical threshold sits between 0.75 and 0.9 V_TH (0.9 V_TH spalls at h = 0.02)."""
    ok = []
    for cell in (0.02, 0.005):
        above, below = measure(cell, 1.25), measure(cell, 0.75)
        CASE.metric(f"failures_above_h{cell:g}", above["failures"], doc="failed particles at 1.25 V_TH")
        ok.append(CASE.gate(f"failed particles at 1.25 V_TH (h = {cell:g} cm)", above["failures"], ">", 0))
        ok.append(CASE.gate(f"failed particles at 0.75 V_TH (h = {cell:g} cm)", below["failures"], "<=", 0))
    assert all(ok)


@pytest.mark.quick
def test_spall_plane_time_and_layer_velocity_quick():
    """Measured (rev. of this case; h = 0.02 / 0.01 / 0.005 cm): spall time +4.23 / +2.52 / +1.45 %,
    depth - delta +0.75 / +0.05 / +1.52 cells (0.015 / 0.0005 / 0.0076 cm), layer velocity
    -10.0 / -6.9 / -5.2 %. Gates about 1.4x the measured errors on each grid (the errors are
    deterministic; the margin is for compiler and thread-count round-off moving a failure by a
    step), the depth within the 2 cells of the issue, and both errors must fall with the grid.
    The issue's ~5 % on the layer velocity holds from h = 0.0025 cm (full tier)."""
    rows = ladder(QUICK_CELLS)
    ok = gates(rows, (0.06, 0.035, 0.02), (0.13, 0.10, 0.07))
    cells = [r["cell"] for r in rows]
    CASE.series("spall_time_error", cells, [abs(r["time_error"]) for r in rows], "cell [cm]",
                "|t_spall / ((H + delta)/c0) - 1|", kind="convergence")
    CASE.series("layer_velocity_error", cells, [abs(r["velocity_error"]) for r in rows], "cell [cm]",
                "|layer velocity / v - 1|", kind="convergence")
    ok.append(CASE.gate("spall time error falls with the grid",
                        float(np.all(np.diff([abs(r["time_error"]) for r in rows]) < 0)), ">=", 1.0))
    ok.append(CASE.gate("layer velocity error falls with the grid",
                        float(np.all(np.diff([abs(r["velocity_error"]) for r in rows]) < 0)), ">=", 1.0))
    assert all(ok)


@pytest.mark.full
def test_spall_plane_time_and_layer_velocity_full():
    rows = ladder(FULL_CELLS)
    assert all(gates(rows, (0.012, 0.008), (0.05, 0.04)))
