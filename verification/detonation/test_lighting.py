"""Lighting times around an inert obstacle (M17, `[detonation] lighting = "around_obstacles"`):
the first arrival of the front through the explosive only, against the exact geodesic distance
/ D (geodesic.py: the visibility graph of the source and the obstacle's corners). Scene
obstacle.toml: a 4 x 4 cm explosive lit at (1, 1) cm, a void wall x = 2.0 .. 2.4 cm standing on
the bottom edge up to y = 3 cm; D = 8 km/s.

Measured at 0.1 / 0.05 / 0.025 cm (2026-12-24): the largest error of a particle's lighting time
0.201 / 0.124 / 0.074 us (orders 0.70, 0.74), the mean 0.089 / 0.056 / 0.034 us (0.67, 0.72),
against arrival times up to 7.1 us: first order in h up to the point source's logarithm, as fast
marching gives. Straight-line lighting (the default) is 2.54 us early on average behind the wall.
"""

import numpy as np
import pytest

from verification import runs
from verification.detonation.geodesic import geodesic_distance
from verification.inchm_io import read_snapshot, snapshot_files
from verification.vv import record

pytestmark = pytest.mark.quick
CASE = record.case("detonation")

D, SOURCE, WALL, DOMAIN = 0.8, (1.0, 1.0), (2.0, 2.4, -1.0, 3.0), (0.0, 4.0, 0.0, 4.0)
CELLS = [0.1, 0.05, 0.025]
for _h in CELLS:
    runs.register(f"detonation_obstacle_{_h}", "detonation/obstacle.toml", sets=[f"grid.cell={_h!r}"])
runs.register("detonation_obstacle_straight", "detonation/obstacle.toml", sets=['detonation.lighting="straight"'])


def _errors(name):
    run = runs.get(name).check_ok()
    s = read_snapshot(snapshot_files(run.out)[0])
    assert s["time"] == 0.0
    x, y = s["position"][:, 0], s["position"][:, 1]
    exact = geodesic_distance(SOURCE, WALL, x, y, domain=DOMAIN) / D
    shadow = (x > WALL[1]) & (y < WALL[3])
    return run, s["lighting_time"] - exact, shadow


def test_lighting_times_go_around_the_obstacle():
    largest, mean, h = [], [], []
    for c in CELLS:
        run, d, _ = _errors(f"detonation_obstacle_{c}")
        CASE.run_info(run)
        largest.append(float(np.abs(d).max()))
        mean.append(float(np.abs(d).mean()))
        h.append(c)
    CASE.series("lighting_convergence_max", h, largest, "cell size h [cm]", "largest lighting-time error [us]",
                "convergence", label="max |t_L - geodesic / D|")
    CASE.series("lighting_convergence_mean", h, mean, "cell size h [cm]", "mean lighting-time error [us]",
                "convergence", label="mean |t_L - geodesic / D|")
    print("lighting: largest", largest, "mean", mean)
    ok = []
    for name, v in (("largest", largest), ("mean", mean)):
        for c, a, b in zip(CELLS[1:], v, v[1:]):
            ok.append(CASE.gate(f"lighting {name} error order -> {c} cm", float(np.log2(a / b)), ">=", 0.5,
                                "first-order fast marching (0.7 measured: the point source's logarithm)"))
    CASE.metric("lighting_max_error_0.025", largest[-1], "us", rtol=1e-6, doc="largest error at 0.025 cm")
    ok.append(CASE.gate("largest lighting-time error at 0.025 cm [us]", largest[-1], "<=", 1.3 * 0.0744,
                        "regression bound 1.3x measured (arrivals up to 7.1 us)"))
    assert all(ok), (largest, mean)


def test_straight_lighting_would_shine_through_the_wall():
    """The contrast that makes the case a test: straight-line times are far too early behind the
    wall, the around-obstacles ones are not."""
    _, straight, shadow = _errors("detonation_obstacle_straight")
    _, around, shadow_a = _errors("detonation_obstacle_0.1")
    early = float(-straight[shadow].mean())
    CASE.metric("straight_shadow_early", early, "us", rtol=1e-6, doc="straight lighting: mean earliness behind the wall")
    assert CASE.gate("straight lighting's earliness behind the wall [us]", early, ">=", 1.0, "2.54 us measured")
    assert float(np.abs(around[shadow_a]).mean()) < 0.1 * early
