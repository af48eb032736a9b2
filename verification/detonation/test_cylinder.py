"""A cylinder test (M17, a plausibility check as the issue asks): TNT (JWL, programmed burn) in a
copper tube, inner radius 1.27 cm, wall 0.26 cm; the wall's radial velocity against the Gurney
estimate for a cylinder, V = sqrt(2 E_G) / sqrt(M/C + 1/2), with TNT's Gurney constant
sqrt(2 E_G) = 2.44 km/s (J. E. Kennedy, 1970) and M/C the wall's mass per charge mass.

Measured at 0.05 cm (2026-12-24), 14.7 us: the wall's mass-weighted radial velocity at x = 4 cm
(8.9 us after the front passed, wall radius 1.62 x its initial one) 1.244 km/s, 0.88 x Gurney's
1.415; at 0.025 cm 1.251 (the grid's share: 0.5 %). Stations 7, 6, 5, 4 cm (4.6 to 8.9 us
after the front) 1.134, 1.200, 1.237, 1.244 km/s: still accelerating, as a wall at r/r0 ~1.6 is
(Gurney's value is the terminal one, approached at expansions of 2-3); stations nearer the open
rear end slow in the rarefaction from it.
"""

import numpy as np
import pytest

from verification import runs
from verification.inchm_io import read_snapshot, read_summary, snapshot_files
from verification.vv import record

pytestmark = pytest.mark.quick
CASE = record.case("detonation")

runs.register("detonation_cylinder", "detonation/cylinder_copper.toml", threads=1)
runs.register("detonation_cylinder_fine", "detonation/cylinder_copper.toml", sets=['grid.cell="0.025 cm"'],
              threads=2, tier="full")

R_IN, R_OUT, RHO_TNT, RHO_CU, D = 1.27, 1.53, 1.63, 8.93, 0.693
GURNEY_KM_S = 2.44 / np.sqrt(RHO_CU * (R_OUT ** 2 - R_IN ** 2) / (RHO_TNT * R_IN ** 2) + 0.5)


def _stations(run):
    s = read_snapshot(snapshot_files(run.out)[-1])
    x, y = s["position"][:, 0], s["position"][:, 1]
    wall = s["material"] == 1
    out = {}
    for station in (4.0, 5.0, 6.0, 7.0):
        at = wall & (np.abs(x - station) < 0.2)
        m = s["mass"][at]
        out[station] = (10.0 * float(np.sum(m * s["velocity"][at, 1]) / np.sum(m)),
                        float(np.sum(m * y[at]) / np.sum(m)), s["time"] - station / D)
    return out


def test_wall_velocity_against_gurney():
    run = runs.get("detonation_cylinder").check_ok()
    CASE.run_info(run)
    st = _stations(run)
    for x, (w, r, after) in st.items():
        print(f"cylinder: x = {x} cm, {after:.2f} us after the front: wall {w:.4f} km/s, radius {r:.3f} cm")
    w4 = st[4.0][0]
    ratio = w4 / GURNEY_KM_S
    CASE.metric("cylinder_wall_velocity_km_s", w4, "km/s", rtol=1e-6,
                doc="wall radial velocity at x = 4 cm, 8.9 us after the front (0.05 cm)")
    CASE.metric("cylinder_gurney_km_s", GURNEY_KM_S, "km/s", doc="Gurney estimate, TNT sqrt(2E) = 2.44 km/s")
    ok = [CASE.gate("cylinder wall velocity / Gurney (plausibility)", ratio, ">=", 0.75,
                    "0.88 measured at r/r0 = 1.6; Gurney's is the terminal velocity", headline=True),
          CASE.gate("cylinder wall velocity / Gurney, upper", ratio, "<=", 1.05, "no more than the terminal estimate")]
    speeds = [st[x][0] for x in (7.0, 6.0, 5.0, 4.0)]  # later after the front: faster
    ok.append(CASE.gate("wall accelerates with time after the front (stations 7 -> 4 cm)",
                        float(np.min(np.diff(speeds))), ">", 0.0, "the products keep pushing"))
    assert abs(read_summary(run.out)["energy_error_rel"]) <= 1e-12
    assert all(ok), (speeds, ratio)


@pytest.mark.full
def test_wall_velocity_converged_in_h():
    coarse = _stations(runs.get("detonation_cylinder").check_ok())[4.0][0]
    fine = _stations(runs.get("detonation_cylinder_fine").check_ok())[4.0][0]
    assert CASE.gate("cylinder wall velocity 0.05 against 0.025 cm", abs(coarse / fine - 1), "<=", 0.03,
                     "0.5 % measured")
