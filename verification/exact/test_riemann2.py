"""Tests of the two-material exact Riemann solver (verification/exact/riemann2.py).

Checks: with one gamma and no stiffening it is the single-gamma solver of
riemann.py (Sod and Toro's tests 1, 3, 4, 5: star states and sampled fields);
for two gammas and a stiffened side, the star states satisfy each side's own
Rankine-Hugoniot or isentropic relation, pressure and velocity are continuous
at the contact, the pressure function vanishes at p*, and mass, momentum and
energy are conserved by the sampled solution (integrals over a box the waves
stay inside against the boundary fluxes).
"""

import numpy as np
import pytest

from .riemann import RiemannProblem, toro
from .riemann2 import TwoGammaRiemann, stiffened_from_mie_gruneisen

# The cases of verification/mixed_cells: a two-gamma shock tube and a stiffened
# "water" at 1000x the density of an ideal "air" (see that folder's README).
TWO_GAMMA = dict(rho_l=1.0, u_l=0.0, p_l=1.0, gamma_l=1.4, rho_r=0.125, u_r=0.0, p_r=0.1, gamma_r=1.6)
WATER_GAMMA, WATER_PINF = stiffened_from_mie_gruneisen(1.0, 0.1625, 3.4)
WATER_AIR = dict(rho_l=1.0, u_l=0.0, p_l=0.01, gamma_l=WATER_GAMMA, p_inf_l=WATER_PINF,
                 rho_r=1e-3, u_r=0.0, p_r=1e-6, gamma_r=1.4)
CASES = {"two_gamma": TWO_GAMMA, "water_air": WATER_AIR,
         "air_water": dict(rho_l=1e-3, u_l=0.0, p_l=0.01, gamma_l=1.4, rho_r=1.0, u_r=0.0, p_r=1e-6,
                           gamma_r=WATER_GAMMA, p_inf_r=WATER_PINF)}


@pytest.mark.parametrize("n", [1, 3, 4, 5])
def test_one_gamma_is_the_single_gamma_solver(n):
    ref = toro(n)
    p = ref.params
    two = TwoGammaRiemann(rho_l=p["rho_l"], u_l=p["u_l"], p_l=p["p_l"], gamma_l=p["gamma"],
                          rho_r=p["rho_r"], u_r=p["u_r"], p_r=p["p_r"], gamma_r=p["gamma"], x0=p["x0"])
    np.testing.assert_allclose(two.star_state(), ref.star_state(), rtol=1e-12)
    x = np.linspace(0.0, 1.0, 2001)
    a, b = two.evaluate(x, 0.1), ref.evaluate(x, 0.1)
    for f in ("density", "velocity", "pressure", "specific_internal_energy"):
        np.testing.assert_allclose(a[f], b[f], rtol=1e-10, atol=1e-12, err_msg=f)


def test_sod_default():
    two, ref = TwoGammaRiemann(), RiemannProblem()
    np.testing.assert_allclose(two.star_state(), ref.star_state(), rtol=1e-12)


def _hugoniot_or_isentrope(side, rho_star, p_star, g, pinf):
    """The residual of side's relation between (rho, p) and (rho*, p*) (0 when it holds)."""
    rho, p = side["rho"], side["p"]
    pb, psb = p + pinf, p_star + pinf
    if p_star > p:  # Rankine-Hugoniot for the stiffened gas: Hugoniot of the ideal gas in p + p_inf
        c = (g - 1.0) / (g + 1.0)
        return rho_star / (rho * (psb / pb + c) / (c * psb / pb + 1.0)) - 1.0
    return rho_star / (rho * (psb / pb) ** (1.0 / g)) - 1.0


@pytest.mark.parametrize("name", sorted(CASES))
def test_star_state_relations(name):
    c = {"p_inf_l": 0.0, "p_inf_r": 0.0, "x0": 0.0, **CASES[name]}
    s = TwoGammaRiemann(**c)
    st = s.star_state()
    assert abs(s.pressure_function(st.p)) <= 1e-12 * max(1.0, abs(st.u) + s.left.a + s.right.a)
    assert _hugoniot_or_isentrope({"rho": c["rho_l"], "p": c["p_l"]}, st.rho_l, st.p, c["gamma_l"],
                                  c["p_inf_l"]) == pytest.approx(0.0, abs=1e-12)
    assert _hugoniot_or_isentrope({"rho": c["rho_r"], "p": c["p_r"]}, st.rho_r, st.p, c["gamma_r"],
                                  c["p_inf_r"]) == pytest.approx(0.0, abs=1e-12)
    # Mass flux across each shock in its own frame: rho (u - S) = rho* (u* - S).
    w = s.wave_speeds()
    if s.pattern[1] == "shock":
        S = w["right_head"]
        assert c["rho_r"] * (c["u_r"] - S) == pytest.approx(st.rho_r * (st.u - S), rel=1e-12)
        m = c["rho_r"] * (c["u_r"] - S)  # momentum: p + m (u - S) continuous
        assert c["p_r"] + m * (c["u_r"] - S) == pytest.approx(st.p + m * (st.u - S), rel=1e-10)
    if s.pattern[0] == "shock":
        S = w["left_head"]
        assert c["rho_l"] * (c["u_l"] - S) == pytest.approx(st.rho_l * (st.u - S), rel=1e-12)


@pytest.mark.parametrize("name", sorted(CASES))
def test_conservation_of_the_sampled_solution(name):
    s = TwoGammaRiemann(**CASES[name])
    w = s.wave_speeds()
    t = 1.0
    lo, hi = 1.5 * min(w["left_head"], -1e-3) * t, 1.5 * max(w["right_head"], 1e-3) * t
    x = np.linspace(lo, hi, 400001)
    f0, f1 = s.evaluate(x, 0.0), s.evaluate(x, t)

    def conserved(f):
        rho, u, e = f["density"], f["velocity"], f["specific_internal_energy"]
        return np.array([rho, rho * u, rho * (e + 0.5 * u * u)])

    def flux(f, k):
        rho, u, p, e = (f[q][k] for q in ("density", "velocity", "pressure", "specific_internal_energy"))
        return np.array([rho * u, rho * u * u + p, u * (rho * (e + 0.5 * u * u) + p)])

    dx = x[1] - x[0]
    total0 = np.trapz(conserved(f0), dx=dx, axis=1)
    total1 = np.trapz(conserved(f1), dx=dx, axis=1)
    expected = total0 - t * (flux(f0, -1) - flux(f0, 0))
    # A discontinuity inside a trapezoid cell costs at most jump dx / 2 at each time; at most four
    # of them (shocks, contact, the fan's corners are continuous), each jump <= 2 max |U|.
    bound = 8.0 * dx * np.max(np.abs(np.concatenate([conserved(f0), conserved(f1)], axis=1)), axis=1)
    assert np.all(np.abs(total1 - expected) <= bound), (total1, expected, bound)
    # ...and the bound is small against the totals moved (a real error would show).
    assert np.all(bound <= 1e-3 * np.abs(t * (flux(f0, -1) - flux(f0, 0))) + 1e-3 * np.abs(total0))


def test_the_stiffened_side_is_mie_grueneisen_with_n_one():
    """inchm's Mie-Grueneisen, n = 1: P = rho0 c0^2 (rho/rho0 - 1) + Gamma rho E,
    c^2 = c0^2 + Gamma E + Gamma P / rho: the stiffened gas's pressure and sound speed."""
    rho0, c0, gr = 1.0, 0.1625, 3.4
    g, pinf = stiffened_from_mie_gruneisen(rho0, c0, gr)
    for rho, E in [(1.0, 0.003), (0.97, 0.0025), (1.1, 0.01)]:
        p = rho0 * c0 ** 2 * (rho / rho0 - 1.0) + gr * rho * E
        c2 = c0 ** 2 + gr * E + gr * p / rho
        e_sg = E + c0 ** 2 / gr
        assert p == pytest.approx((g - 1.0) * rho * e_sg - g * pinf, rel=1e-12)
        assert c2 == pytest.approx(g * (p + pinf) / rho, rel=1e-12)


def test_vacuum_and_bad_values_are_refused():
    with pytest.raises(ValueError):
        TwoGammaRiemann(rho_l=1.0, u_l=-10.0, p_l=0.1, rho_r=1.0, u_r=10.0, p_r=0.1)
    with pytest.raises(ValueError):
        TwoGammaRiemann(gamma_r=1.0)
    with pytest.raises(ValueError):
        TwoGammaRiemann(p_inf_l=-1.0)
