"""Smooth-flow order of the scheme (M2, M3) on a standing acoustic wave between two walls.

Gates (the issue's): observed order >= 1.8 for particle velocity on the two finest pairs of a
four-grid ladder (16..128 cells, quarter-point layout, viscosity off), and >= 1.8 in time at a
fixed grid with the half-step predictor. Reported and asserted as the method's known limits,
not hidden: particle density converges at first order; without the predictor the time order is
about 1; point-value linear hats do not converge at all (spurious force of the background
pressure once particle volumes change); the default linear viscosity lowers the order.
"""

import numpy as np
import pytest

from verification.acoustic import standing_wave as sw
from verification.inchm_io import last_snapshot, read_summary, solver_binary
from verification.vv import record

pytestmark = pytest.mark.quick
CASE = record.case("acoustic")
LADDER = (16, 32, 64, 128)


def ladder(tmp_path, sets=()):
    binary = str(solver_binary())
    errs = []
    for n in LADDER:
        out = tmp_path / f"n{n}"
        e = sw.run(n, str(out), binary, sets)
        e["wall_seconds"] = read_summary(out)["wall_seconds"]
        errs.append(e)
    return errs


def _record_ladder(errs, tag, label):
    h = [1.0 / e["cells"] for e in errs]
    wall = [e["wall_seconds"] for e in errs]
    for key in ("L1_velocity", "Linf_velocity", "L1_density"):
        y = [e[key] for e in errs]
        CASE.series(f"convergence_{key}_{tag}", h, y, "cell size h",
                    "error / (eps c) (velocity), / eps (density)", "convergence",
                    label=f"{key} {label}")
        CASE.series(f"work_precision_{key}_{tag}", wall, y, "solver wall seconds",
                    "error / (eps c) (velocity), / eps (density)", "work_precision",
                    label=f"{key} {label}")


def final_velocity(out):
    return last_snapshot(out)["velocity"][:, 0].copy()


def test_space_order_velocity_two_and_density_one(tmp_path):
    errs = ladder(tmp_path)
    _record_ladder(errs, "inviscid", "viscosity off")
    v_l1, v_inf, rho = sw.orders(errs, "L1_velocity"), sw.orders(errs, "Linf_velocity"), sw.orders(errs, "L1_density")
    print("velocity L1 orders", v_l1, "Linf", v_inf, "density L1", rho)
    for e in errs:
        CASE.metric(f"L1_velocity_{e['cells']}", e["L1_velocity"], rtol=1e-6,
                    doc="L1 particle-velocity error / (eps c), viscosity off")
    for k, n in enumerate(LADDER[1:]):
        CASE.metric(f"order_L1_velocity_{n}", v_l1[k], doc=f"observed order {n // 2}->{n}")
        CASE.metric(f"order_L1_density_{n}", rho[k], doc=f"observed order {n // 2}->{n} "
                    "(particle density: first order expected)")
    ok = [CASE.gate(f"velocity L1 order {n // 2}->{n}", o, ">=", 1.8, "second order (M2, M3)")
          for o, n in zip(v_l1[-2:], LADDER[-2:])]
    ok += [CASE.gate(f"velocity Linf order {n // 2}->{n}", o, ">=", 1.8, "second order")
           for o, n in zip(v_inf[-2:], LADDER[-2:])]
    assert all(ok), (v_l1, v_inf)
    # The particle density from the cell-average gradient is first order (known, see README).
    assert CASE.gate("particle density L1 order 64->128 (known first order)", rho[-1], ">=", 0.8,
                     "first order from the cell-average gradient; in [0.8, 1.3]"), rho
    assert rho[-1] <= 1.3, rho
    assert CASE.gate("velocity L1 error at 128 cells", errs[-1]["L1_velocity"], "<", 2e-4,
                     "absolute accuracy bound (regression)")


def test_time_order_with_and_without_predictor(tmp_path):
    binary = str(solver_binary())

    def time_errors(extra):
        def u(cfl):
            out = str(tmp_path / f"cfl{cfl}_{len(extra)}")
            sw.run(32, out, binary, [f"run.cfl={cfl}", *extra])
            return final_velocity(out)
        ref = u(0.0125)  # same grid, tiny step: isolates the time error
        errs = [np.mean(np.abs(u(c) - ref)) for c in (0.4, 0.2, 0.1)]
        return [float(np.log2(errs[k] / errs[k + 1])) for k in range(2)]

    with_predictor = time_errors([])
    without = time_errors(["numerics.time_centred_pressure=false"])
    print("time orders: predictor", with_predictor, "pressure at n", without)
    ok = [CASE.gate(f"time order with predictor, pair {k + 1}", o, ">=", 1.8,
                    "second order in time at fixed grid (32 cells, cfl 0.4/0.2/0.1)")
          for k, o in enumerate(with_predictor)]
    assert all(ok), with_predictor
    for k, o in enumerate(without):
        CASE.metric(f"time_order_pressure_at_n_{k + 1}", o, doc="first-order variant, reported")
    # forward Euler in the pressure-velocity coupling
    assert CASE.gate("time order, pressure at n (expected ~1)", max(without), "<", 1.5,
                     "the first-order variant stays visibly first order"), without


def test_linear_hats_do_not_converge(tmp_path):
    # Documented weakness kept as an option for comparison: it must stay visibly worse.
    binary = str(solver_binary())
    errs = [sw.run(n, str(tmp_path / f"lin{n}"), binary, ["numerics.shape=linear"]) for n in (16, 32)]
    assert CASE.gate("linear hats: L1 velocity error stays large", min(e["L1_velocity"] for e in errs),
                     ">", 0.1, "documented weakness: point-value hats fail the patch test"), errs


def test_default_linear_viscosity_lowers_the_order(tmp_path):
    errs = ladder(tmp_path, ["viscosity.linear=0.2", "viscosity.quadratic=2.0"])
    _record_ladder(errs, "default_viscosity", "default viscosity")
    v = sw.orders(errs, "L1_velocity")
    print("velocity orders with the default viscosity", v)
    CASE.metric("order_L1_velocity_128_default_viscosity", v[-1],
                doc="order with the scene's default viscosity (reported: ~1)")
    assert v[-1] < 1.8, v


def test_baseline():
    record.check_baseline("acoustic")
