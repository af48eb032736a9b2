"""Conservation in a closed box of walls with colliding gas regions: mass,
total energy, momentum vs boundary impulse; and the PIC-smoothing energy
ledger (flip < 1, smoothing_energy = "ledger").  See README.md here."""

import numpy as np
import pytest

from verification import runs
from verification.inchm_io import mass_bound, mass_constant
from verification.inchm_io import read_history, read_summary
from verification.vv import record

pytestmark = pytest.mark.quick
CASE = record.case("conservation")

runs.register("closed_box", "conservation/closed_box.toml")
runs.register("closed_box_ledger", "conservation/closed_box.toml",
              sets=["numerics.flip=0.95", "numerics.smoothing_energy=ledger"])

VARIANTS = ["closed_box", "closed_box_ledger"]

# Round-off gates.  Measured (rev. 2dc67e7), 1048 / 868 steps, 10 000
# particles: max |total energy imbalance| / E0 4.3e-14 / 4.3e-14, momentum
# error / momentum scale 1.2e-11 / 1.1e-11.
# The gates (1e-12 energy, as the issue asks, and 1e-10 momentum) leave a
# 8-20x margin for round-off growth, and are many orders below any real leak (one step's smoothing
# dissipation is ~1e-4 of E0).
ENERGY_GATE = 1e-12
MOMENTUM_GATE = 1e-10


def _load(name):
    run = runs.get(name).check_ok()
    return run, read_summary(run.out), read_history(run.out)


@pytest.mark.parametrize("name", VARIANTS)
def test_ran_about_1000_steps(name):
    run, summary, hist = _load(name)
    assert summary["status"] == "ok"
    assert 700 <= summary["steps"] <= 1500
    assert len(hist["step"]) == summary["steps"] + 1  # history_interval = 1


@pytest.mark.parametrize("name", VARIANTS)
def test_mass_exact(name):
    run, summary, hist = _load(name)
    assert CASE.gate(f"{name}: mass error", abs(summary["mass_error_rel"]), "<=", mass_bound(summary),
                     "mass exact (constant particle masses; split children share theirs: round-off)")
    assert mass_constant(hist, summary)
    # the particle count changes only by splitting: each split adds three
    split = summary["ledger"].get("split_particles", 0)
    assert hist["particles"][-1] == hist["particles"][0] + 3 * split
    assert np.all(np.diff(hist["particles"]) >= 0)


@pytest.mark.parametrize("name", VARIANTS)
def test_energy_balance(name):
    """Total energy (+ ledger terms) constant over every step of the run."""
    run, summary, hist = _load(name)
    led = summary["ledger"]
    e0 = hist["total_energy"][0]
    assert led["outflow_energy"] == 0.0
    assert abs(led["boundary_work"]) <= 1e-14 * e0  # walls do no work
    drift = np.max(np.abs(hist["energy_imbalance"])) / e0
    print(f"{name}: max |energy imbalance|/E0 {drift:.2e}, summary "
          f"energy_error_rel {summary['energy_error_rel']:.2e}, "
          f"smoothing_to_ledger {led['smoothing_to_ledger']:.4g}")
    CASE.drift_from_history(run)
    CASE.run_info(run)
    CASE.metric(f"{name}_steps", summary["steps"], rtol=0.0, doc="time steps")
    CASE.metric(f"{name}_transfer_mismatch", led["transfer_mismatch"], rtol=1e-6,
                doc="FLIP transfer mismatch returned to internal energy")
    per_1000 = drift * 1000.0 / summary["steps"]
    assert CASE.gate(f"{name}: worst |energy imbalance| / E0 per 1000 steps", per_1000, "<=",
                     ENERGY_GATE, "closed problem: total energy to 1e-12 per 1000 steps", headline=True)
    assert abs(summary["energy_error_rel"]) <= ENERGY_GATE


def test_energy_without_smoothing_is_total_energy():
    """flip = 1 (pure FLIP): nothing goes to the ledger, so the plain total
    energy itself is constant (same gate)."""
    run, summary, hist = _load("closed_box")
    assert summary["ledger"]["smoothing_to_ledger"] == 0.0
    e0 = hist["total_energy"][0]
    assert np.max(np.abs(hist["total_energy"] - e0)) / e0 <= ENERGY_GATE


def test_smoothing_ledger_is_used():
    """flip = 0.95 with smoothing_energy = "ledger": kinetic energy removed by
    the PIC part is booked (smoothing_to_ledger > 0, equal to the
    dissipation) and the total energy really falls by that amount; the
    balance total + ledger is what holds (test_energy_balance)."""
    run, summary, hist = _load("closed_box_ledger")
    led = summary["ledger"]
    e0 = hist["total_energy"][0]
    assert led["smoothing_to_ledger"] > 1e-3 * e0
    assert led["smoothing_to_ledger"] == pytest.approx(
        led["smoothing_dissipation"], rel=1e-12)
    fall = e0 - hist["total_energy"][-1]
    assert fall == pytest.approx(led["smoothing_to_ledger"], rel=1e-10)
    # booked monotonically, step by step
    assert np.all(np.diff(hist["smoothing_to_ledger"]) >= 0.0)


@pytest.mark.parametrize("name", VARIANTS)
def test_momentum_equals_boundary_impulse(name):
    """p(t) - p(0) = impulse of the walls (ledger), every history row."""
    run, summary, hist = _load(name)
    scale = summary["momentum_scale"]
    ex = hist["momentum_x"] - hist["momentum_x"][0] - hist["boundary_impulse_x"]
    ey = hist["momentum_y"] - hist["momentum_y"][0] - hist["boundary_impulse_y"]
    worst = float(np.max(np.hypot(ex, ey))) / scale
    print(f"{name}: momentum error / scale: summary "
          f"{summary['momentum_error'] / scale:.2e}, worst row {worst:.2e}; "
          f"wall impulse ({summary['ledger']['boundary_impulse_x']:.4g}, "
          f"{summary['ledger']['boundary_impulse_y']:.4g})")
    # the walls really push: the impulse is far above round-off
    assert np.hypot(summary["ledger"]["boundary_impulse_x"],
                    summary["ledger"]["boundary_impulse_y"]) > 1e-4 * scale
    assert summary["momentum_error"] / scale <= MOMENTUM_GATE
    assert CASE.gate(f"{name}: worst momentum error / scale", worst, "<=", MOMENTUM_GATE,
                     "momentum change = wall impulse, every history row")


def test_baseline():
    record.check_baseline("conservation")
