"""VerneyCylinder: energy balance by direct quadrature of the plastic power, limits."""

import math

import numpy as np
import pytest
from scipy.integrate import quad

from .base import UnknownParameterError
from .verney import VerneyCylinder


def test_work_equals_quadrature_of_the_power():
    v = VerneyCylinder()
    r_f = v.final_inner_radius()
    assert 0 < r_f < v.inner_radius

    # Integrate the power (4 pi / sqrt 3) Y |A| ln(r_o / r_i) dt with |A| dt = r_i dr_i
    # directly over r_i, independent of the closed form F.
    def integrand(ri):
        ro = math.sqrt(ri * ri + v.c)
        return 4 * math.pi / math.sqrt(3) * v.yield_stress * ri * math.log(ro / ri)

    work, _ = quad(integrand, r_f, v.inner_radius, epsabs=1e-14, epsrel=1e-12)
    assert work == pytest.approx(v.kinetic_energy(), rel=1e-10)


def test_kinetic_energy_by_quadrature():
    v = VerneyCylinder(inner_velocity=0.05)
    k, _ = quad(lambda r: 0.5 * v.rho * (v.a0 / r) ** 2 * 2 * math.pi * r,
                v.inner_radius, v.outer_radius, epsrel=1e-13)
    assert k == pytest.approx(v.kinetic_energy(), rel=1e-12)


def test_stronger_or_slower_shells_move_less():
    base = VerneyCylinder().final_inner_radius()
    assert VerneyCylinder(yield_stress=0.014).final_inner_radius() > base
    assert VerneyCylinder(inner_velocity=0.02).final_inner_radius() > base
    assert VerneyCylinder(inner_velocity=1.0).final_inner_radius() == 0.0  # collapses fully


def test_hand_value():
    # r_i 2 -> 1 for rho 7.85, Y 0.007, shell 2..3: K0 = W(1) fixes v_i0 = 0.033225... cm/us
    v = VerneyCylinder(inner_velocity=1.0)
    w = v.plastic_work(1.0)
    f = lambda q: q * math.log(1 + 5 / q) + 5 * math.log(q + 5)
    assert w == pytest.approx(math.pi / math.sqrt(3) * 0.007 * (f(4) - f(1)), rel=1e-14)
    k_per_v2 = 0.5 * math.pi * 7.85 * 4 * math.log(9 / 4)
    speed = math.sqrt(w / k_per_v2)
    assert VerneyCylinder(inner_velocity=speed).final_inner_radius() == pytest.approx(1.0, rel=1e-9)


def test_rejects_unknown_parameters():
    with pytest.raises(UnknownParameterError):
        VerneyCylinder(gamma=1.4)
    with pytest.raises(ValueError):
        VerneyCylinder(inner_radius=3.0, outer_radius=2.0)
