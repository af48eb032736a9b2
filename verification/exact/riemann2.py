"""Exact solution of the Riemann problem for two materials, each an ideal or a
stiffened gas with its own gamma.

The left state (x < x0) is a stiffened gas p = (gamma_l - 1) rho e - gamma_l p_inf_l
(an ideal gas when p_inf_l = 0, the default), the right one the same with gamma_r,
p_inf_r; the two materials meet at the contact, across which pressure and
velocity are continuous, and never mix.  Toro's exact solver (chapter 4) carries
over unchanged with each side's own gamma in its wave relations: the star
pressure p* is the root of

    f(p) = f_L(p; gamma_l) + f_R(p; gamma_r) + (u_R - u_L),

with f_K the shock (Rankine-Hugoniot) branch for p > p_K and the rarefaction
(isentropic) branch for p <= p_K, each written with gamma_K; u* = (u_L + u_R)/2
+ (f_R - f_L)/2; the star densities, wave speeds and fans of side K use gamma_K.
This is the standard construction for a two-material contact (e.g. Toro 2009,
section 4.9 remarks; Ivings, Causon & Toro 1998).  A stiffened gas is an ideal
gas in p + p_inf (sound speed a^2 = gamma (p + p_inf) / rho, the same Hugoniot and
isentrope in p + p_inf), so side K's relations are the ideal gas's with p_K + p_inf_K
(Ivings et al. 1998, section 3).  inchm's Mie-Grueneisen EOS with n = 1 is a
stiffened gas: P = rho0 c0^2 (rho / rho0 - 1) + Gamma rho E gives gamma = Gamma + 1,
p_inf = rho0 c0^2 / gamma (E is shifted by c0^2 / Gamma from the stiffened gas's e;
:func:`stiffened_from_mie_gruneisen`).  With gamma_l = gamma_r it is
the single-gamma solver of :mod:`verification.exact.riemann` (checked in
test_riemann2.py).  No vacuum: both sides need rho, p > 0 and the
pressure-positivity condition must hold (a ValueError otherwise).

Parameters of :class:`TwoGammaRiemann`
--------------------------------------
rho_l, u_l, p_l, gamma_l, p_inf_l : left state and its material.
rho_r, u_r, p_r, gamma_r, p_inf_r : right state and its material.
x0                       : initial position of the contact.

Besides the fields, :meth:`TwoGammaRiemann.evaluate` returns ``material``:
0 left of the contact, 1 right of it.

Reference
---------
E. F. Toro, "Riemann Solvers and Numerical Methods for Fluid Dynamics", 3rd
ed., Springer, 2009, chapter 4.  M. J. Ivings, D. M. Causon, E. F. Toro, "On
Riemann solvers for compressible liquids", Int. J. Numer. Meth. Fluids 28
(1998) 395-418 (the exact solver with a different EOS on each side).
"""

from __future__ import annotations

from collections import namedtuple
from typing import Any, Dict

import numpy as np
from scipy.optimize import brentq

from .base import ExactSolution

StarState = namedtuple("StarState", ["p", "u", "rho_l", "rho_r"])


class _Side:
    """One side's gas and state; Toro's f_K and the star and wave relations."""

    def __init__(self, rho, u, p, gamma, p_inf=0.0):
        self.rho, self.u, self.p, self.g, self.pinf = rho, u, p, gamma, p_inf
        self.pb = p + p_inf  # the ideal-gas pressure of the stiffened gas
        self.a = np.sqrt(gamma * self.pb / rho)
        self.gm1, self.gp1 = gamma - 1.0, gamma + 1.0
        self.z = (gamma - 1.0) / (2.0 * gamma)

    def f(self, p):
        """f_K(p) and its derivative."""
        pb = p + self.pinf
        if p > self.p:  # shock
            a = 2.0 / (self.gp1 * self.rho)
            b = self.gm1 / self.gp1 * self.pb
            q = np.sqrt(a / (b + pb))
            return (p - self.p) * q, q * (1.0 - 0.5 * (p - self.p) / (b + pb))
        ratio = pb / self.pb
        f = 2.0 * self.a / self.gm1 * (ratio ** self.z - 1.0)
        df = ratio ** (-(self.g + 1.0) / (2.0 * self.g)) / (self.rho * self.a)
        return f, df

    def star_density(self, p_star):
        ratio = (p_star + self.pinf) / self.pb
        if p_star > self.p:
            c = self.gm1 / self.gp1
            return self.rho * (ratio + c) / (c * ratio + 1.0)
        return self.rho * ratio ** (1.0 / self.g)

    def shock_speed(self, p_star, sign):
        """Speed of this side's shock: sign -1 left, +1 right."""
        return self.u + sign * self.a * np.sqrt(
            (self.g + 1.0) / (2.0 * self.g) * (p_star + self.pinf) / self.pb + self.z)

    def fan(self, s, sign):
        """State inside this side's rarefaction fan at s = x / t (sign -1 left)."""
        c = 2.0 / self.gp1 - sign * self.gm1 / (self.gp1 * self.a) * (self.u - s)
        c = np.maximum(c, 0.0)
        rho = self.rho * c ** (2.0 / self.gm1)
        u = 2.0 / self.gp1 * (-sign * self.a + 0.5 * self.gm1 * self.u + s)
        p = self.pb * c ** (2.0 * self.g / self.gm1) - self.pinf
        return rho, u, p

    def energy(self, rho, p):
        """Specific internal energy of the stiffened gas, e = (p + gamma p_inf) / ((gamma - 1) rho)."""
        return (p + self.g * self.pinf) / (self.gm1 * rho)


class TwoGammaRiemann(ExactSolution):
    """Exact Riemann solution for two ideal gases (gamma_l | gamma_r)."""

    parameters = {
        "rho_l": 1.0, "u_l": 0.0, "p_l": 1.0, "gamma_l": 1.4, "p_inf_l": 0.0,
        "rho_r": 0.125, "u_r": 0.0, "p_r": 0.1, "gamma_r": 1.4, "p_inf_r": 0.0,
        "x0": 0.0,
    }

    tolerance = 1e-14

    def _setup(self) -> None:
        for name in self.parameters:
            value = float(getattr(self, name))
            if not np.isfinite(value):
                raise ValueError(f"{name} must be finite, got {value!r}")
            setattr(self, name, value)
        for side in ("l", "r"):
            if getattr(self, "gamma_" + side) <= 1.0:
                raise ValueError(f"gamma_{side} must be > 1")
            if getattr(self, "p_inf_" + side) < 0.0:
                raise ValueError(f"p_inf_{side} must be >= 0")
            if getattr(self, "rho_" + side) <= 0.0 or getattr(self, "p_" + side) <= 0.0:
                raise ValueError(f"rho_{side} and p_{side} must be > 0 (no vacuum here)")
        self.left = _Side(self.rho_l, self.u_l, self.p_l, self.gamma_l, self.p_inf_l)
        self.right = _Side(self.rho_r, self.u_r, self.p_r, self.gamma_r, self.p_inf_r)
        L, R = self.left, self.right
        if 2.0 * L.a / L.gm1 + 2.0 * R.a / R.gm1 <= R.u - L.u:
            raise ValueError("the data generate a vacuum (not handled by this solver)")
        p = self._solve_pressure()
        u = 0.5 * (L.u + R.u) + 0.5 * (R.f(p)[0] - L.f(p)[0])
        self._star = StarState(p, u, L.star_density(p), R.star_density(p))
        self.pattern = ("shock" if p > L.p else "rarefaction",
                        "shock" if p > R.p else "rarefaction")

    def pressure_function(self, p: float) -> float:
        return self.left.f(p)[0] + self.right.f(p)[0] + self.right.u - self.left.u

    def _solve_pressure(self) -> float:
        L, R = self.left, self.right
        p = max(0.5 * (L.p + R.p), 1e-300)
        for _ in range(200):
            fl, dfl = L.f(p)
            fr, dfr = R.f(p)
            p_new = max(p - (fl + fr + R.u - L.u) / (dfl + dfr), 1e-300)
            if not np.isfinite(p_new):
                break
            change = 2.0 * abs(p_new - p) / (p_new + p)
            p = p_new
            if change < self.tolerance:
                return p
        hi = max(p, L.p, R.p, 1.0)
        while self.pressure_function(hi) < 0.0:
            hi *= 2.0
        return brentq(self.pressure_function, 0.0, hi, xtol=1e-300,
                      rtol=4.0 * np.finfo(float).eps, maxiter=500)

    def star_state(self) -> StarState:
        return self._star

    def wave_speeds(self) -> Dict[str, float]:
        L, R = self.left, self.right
        p, u = self._star.p, self._star.u
        if p > L.p:
            s = L.shock_speed(p, -1.0)
            left = (s, s)
        else:
            left = (L.u - L.a, u - L.a * ((p + L.pinf) / L.pb) ** L.z)
        if p > R.p:
            s = R.shock_speed(p, +1.0)
            right = (s, s)
        else:
            right = (u + R.a * ((p + R.pinf) / R.pb) ** R.z, R.u + R.a)
        return dict(left_head=left[0], left_tail=left[1], contact=u,
                    right_tail=right[0], right_head=right[1])

    def sample(self, s: Any) -> Dict[str, np.ndarray]:
        s = np.array(s, dtype=float)
        rho, u, p = np.zeros_like(s), np.zeros_like(s), np.zeros_like(s)
        w = self.wave_speeds()
        L, R, st = self.left, self.right, self._star
        left = s <= w["contact"]

        def put(mask, r, v, q):
            rho[mask] = r if np.isscalar(r) else r[mask]
            u[mask] = v if np.isscalar(v) else v[mask]
            p[mask] = q if np.isscalar(q) else q[mask]

        put(left & (s < w["left_head"]), L.rho, L.u, L.p)
        m = left & (s >= w["left_head"]) & (s < w["left_tail"])
        if np.any(m):
            put(m, *L.fan(np.where(m, s, 0.0), -1.0))
        put(left & (s >= w["left_tail"]), st.rho_l, st.u, st.p)
        right = ~left
        put(right & (s > w["right_head"]), R.rho, R.u, R.p)
        m = right & (s <= w["right_head"]) & (s > w["right_tail"])
        if np.any(m):
            put(m, *R.fan(np.where(m, s, 0.0), +1.0))
        put(right & (s <= w["right_tail"]), st.rho_r, st.u, st.p)
        e = np.where(left, L.energy(rho, p), R.energy(rho, p))
        out = self._fields(rho, u, p, e)
        out["material"] = np.where(left, 0, 1)
        return out

    def evaluate(self, x: Any, t: float) -> Dict[str, np.ndarray]:
        x = self._positions(x)
        t = self._time(t)
        if t == 0.0:
            return self.sample(np.where(x < self.x0, -np.inf, np.inf))
        return self.sample((x - self.x0) / t)


def stiffened_from_mie_gruneisen(rho0: float, c0: float, gruneisen: float):
    """(gamma, p_inf) of inchm's Mie-Grueneisen EOS with n = 1 (a stiffened gas)."""
    gamma = gruneisen + 1.0
    return gamma, rho0 * c0 * c0 / gamma
