"""Exact 1D (uniaxial strain) solution of the symmetric impact of two identical
elastic-perfectly-plastic plates, for the model the solver implements:

- EOS: Mie-Grueneisen in the paper's form, P = rho0 c0^2 / n ((rho/rho0)^n - 1) + Gamma rho E;
- deviator: hypoelastic (Hooke in rate form) with von Mises yield: in uniaxial strain from rest
  S_xx = -(4/3) G ln(rho/rho0) (compression), capped at -2/3 Y;
- compressive normal stress Sigma = P - S_xx.

A flyer at v0 hits a target at rest; by symmetry the interface moves at u2 = v0 / 2. If the
final stress exceeds the Hugoniot elastic limit, two waves run into the target: an elastic
precursor (0 -> 1, state 1 on the yield surface, Sigma_1 = HEL) and a slower plastic wave
(1 -> 2). Both are shocks (the elastic and plastic branches of Sigma(rho) are convex here), so
each satisfies the Rankine-Hugoniot relations in the lab frame:

    rho_a (U - u_a) = rho_b (U - u_b)
    Sigma_b - Sigma_a = rho_a (U - u_a) (u_b - u_a)
    E_b - E_a = (Sigma_a + Sigma_b) / 2 (1/rho_a - 1/rho_b)

(E includes the stored elastic and the plastic work, as in the solver). Small-strain limits,
checked in test_plate_impact.py: U1 -> c_L = sqrt((K + 4/3 G)/rho0), K = rho0 c0^2, and
Sigma_1 -> (1 - nu)/(1 - 2 nu) Y.

Internal units: cm, g, us; pressure in 100 GPa.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

from scipy.optimize import brentq


@dataclass(frozen=True)
class Material:
    rho0: float   # g/cm^3
    c0: float     # cm/us
    n: float
    gamma: float
    yield_strength: float  # Y [100 GPa]
    shear_modulus: float   # G [100 GPa]

    @staticmethod
    def from_poisson(rho0, c0, n, gamma, yield_strength, nu):
        k = rho0 * c0 * c0
        return Material(rho0, c0, n, gamma, yield_strength, 3 * k * (1 - 2 * nu) / (2 * (1 + nu)))

    @property
    def bulk_modulus(self):
        return self.rho0 * self.c0 ** 2

    @property
    def longitudinal_speed(self):
        return math.sqrt((self.bulk_modulus + 4.0 / 3.0 * self.shear_modulus) / self.rho0)

    def cold(self, rho):
        return self.rho0 * self.c0 ** 2 / self.n * ((rho / self.rho0) ** self.n - 1.0)


@dataclass(frozen=True)
class State:
    rho: float
    u: float      # particle velocity [cm/us]
    e: float      # specific internal energy [cm^2/us^2]
    sigma: float  # compressive normal stress P - S_xx [100 GPa]
    s_xx: float   # deviator [100 GPa]

    @property
    def pressure(self):
        return self.sigma + self.s_xx


@dataclass(frozen=True)
class TwoWaveSolution:
    rest: State
    elastic: State       # state 1, behind the precursor (on the yield surface)
    plastic: State       # state 2, behind the plastic wave
    precursor_speed: float  # U1, lab frame [cm/us]
    plastic_speed: float    # U2, lab frame [cm/us]


def _jump_energy(a: State, sigma_b: float, rho_b: float) -> float:
    return a.e + 0.5 * (a.sigma + sigma_b) * (1.0 / a.rho - 1.0 / rho_b)


def _sigma_on_hugoniot(m: Material, a: State, rho_b: float, s_xx_b: float) -> float:
    """Sigma_b = P(rho_b, E_b) - S_xx_b with E_b from the energy jump (linear in Sigma_b)."""
    dv = 1.0 / a.rho - 1.0 / rho_b
    g = m.gamma * rho_b
    return (m.cold(rho_b) + g * (a.e + 0.5 * a.sigma * dv) - s_xx_b) / (1.0 - 0.5 * g * dv)


def elastic_state_at_yield(m: Material) -> tuple:
    """State 1 (on the yield surface) and the precursor speed U1."""
    rest = State(m.rho0, 0.0, 0.0, 0.0, 0.0)
    s_xx = -2.0 / 3.0 * m.yield_strength
    rho1 = m.rho0 * math.exp(m.yield_strength / (2.0 * m.shear_modulus))  # -(4/3) G ln(rho/rho0) = -2/3 Y
    sigma1 = _sigma_on_hugoniot(m, rest, rho1, s_xx)
    u_over_speed = 1.0 - m.rho0 / rho1
    speed = math.sqrt(sigma1 / (m.rho0 * u_over_speed))
    u1 = speed * u_over_speed
    return State(rho1, u1, _jump_energy(rest, sigma1, rho1), sigma1, s_xx), speed


def symmetric_impact(m: Material, v0: float) -> TwoWaveSolution:
    """Two-wave solution of a flyer at v0 into a target at rest (u2 = v0 / 2)."""
    rest = State(m.rho0, 0.0, 0.0, 0.0, 0.0)
    one, u1_speed = elastic_state_at_yield(m)
    u2 = 0.5 * v0
    if u2 <= one.u:
        raise ValueError(f"u2 = {u2} is below the HEL particle velocity {one.u}: elastic only")
    s_xx = -2.0 / 3.0 * m.yield_strength

    def mismatch(rho2):  # (u2 - u1)^2 = (Sigma2 - Sigma1)(V1 - V2) from mass and momentum
        sigma2 = _sigma_on_hugoniot(m, one, rho2, s_xx)
        return (sigma2 - one.sigma) * (1.0 / one.rho - 1.0 / rho2) - (u2 - one.u) ** 2

    rho2 = brentq(mismatch, one.rho * (1 + 1e-12), one.rho * 2.0, xtol=1e-15, rtol=1e-15)
    sigma2 = _sigma_on_hugoniot(m, one, rho2, s_xx)
    two = State(rho2, u2, _jump_energy(one, sigma2, rho2), sigma2, s_xx)
    u2_speed = (rho2 * u2 - one.rho * one.u) / (rho2 - one.rho)
    if u2_speed >= u1_speed:
        raise ValueError("overdriven: the plastic wave outruns the elastic precursor")
    return TwoWaveSolution(rest, one, two, u1_speed, u2_speed)


def elastic_impact(m: Material, v0: float) -> tuple:
    """Below the HEL: one elastic shock; returns (state behind it, its lab speed)."""
    rest = State(m.rho0, 0.0, 0.0, 0.0, 0.0)
    u = 0.5 * v0

    def mismatch(rho):
        s_xx = -4.0 / 3.0 * m.shear_modulus * math.log(rho / m.rho0)
        sigma = _sigma_on_hugoniot(m, rest, rho, s_xx)
        return sigma * (1.0 / m.rho0 - 1.0 / rho) - u * u

    rho = brentq(mismatch, m.rho0 * (1 + 1e-14), m.rho0 * 1.5, xtol=1e-15, rtol=1e-15)
    s_xx = -4.0 / 3.0 * m.shear_modulus * math.log(rho / m.rho0)
    if -s_xx > 2.0 / 3.0 * m.yield_strength:
        raise ValueError("above the HEL: use symmetric_impact")
    sigma = _sigma_on_hugoniot(m, rest, rho, s_xx)
    speed = u * rho / (rho - m.rho0)
    return State(rho, u, _jump_energy(rest, sigma, rho), sigma, s_xx), speed


#: The paper's steel (INCH-M Taylor-bar table): 7.85 g/cm3, 4.67 km/s, n 5, Gamma 2,
#: Y0 0.7 GPa, nu 0.28.
STEEL = Material.from_poisson(7.85, 0.467, 5.0, 2.0, 0.007, 0.28)
