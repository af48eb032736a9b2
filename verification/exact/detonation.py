"""A planar Chapman-Jouguet detonation of an ideal-gas (gamma-law) product, lit at a rigid wall.

An explosive of density rho0 at rest and zero pressure is lit along the wall x = 0 at t = 0;
the front runs at the CJ speed D. With q the chemical energy per mass, a gamma-law product
and zero initial pressure, the CJ relations give (e.g. Fickett and Davis, "Detonation", 1979,
ch. 2; Zel'dovich and Raizer):

    D^2 = 2 (gamma^2 - 1) q,
    P_CJ = rho0 D^2 / (gamma + 1),   u_CJ = D / (gamma + 1),
    rho_CJ = rho0 (gamma + 1) / gamma,   c_CJ = gamma D / (gamma + 1).

Behind the front the products must come to rest at the wall: the Taylor wave, a centred
rarefaction of the C+ family from the origin. Along it the C- invariant is that of the CJ state,
u - 2 c / (gamma - 1) = -D / (gamma - 1), and x / t = u + c, so for xi = x / t:

    D / 2 <= xi <= D:  u = (2 xi - D) / (gamma + 1),  c = ((gamma - 1) u + D) / 2,
    0 <= xi <= D / 2:  u = 0,  c = D / 2                        (the products at rest),
    xi > D:            the unburnt explosive (rho0, 0, 0),

isentropic from the CJ state: P = P_CJ (c / c_CJ)^(2 gamma / (gamma - 1)),
rho = rho_CJ (c / c_CJ)^(2 / (gamma - 1)). The specific internal energy returned is the
products', P / ((gamma - 1) rho) (the explosive's 0 ahead of the front).

Parameters of :class:`PlanarDetonation`: gamma (> 1, default 3), rho0 (default 1.6), D (the
detonation speed, default 0.8, i.e. 8 km/s in cm/us). ``cj()`` gives the CJ state.
"""

from __future__ import annotations

from typing import Dict

import numpy as np

from .base import ExactSolution


class PlanarDetonation(ExactSolution):
    """CJ detonation from a rigid wall with its Taylor wave; see the module docstring."""

    parameters = {"gamma": 3.0, "rho0": 1.6, "D": 0.8}

    def _setup(self) -> None:
        if not self.gamma > 1.0 or not self.rho0 > 0.0 or not self.D > 0.0:
            raise ValueError(f"PlanarDetonation: need gamma > 1, rho0 > 0, D > 0, got {self.params}")

    @property
    def q(self) -> float:
        """The chemical energy per mass of a CJ detonation at D."""
        return self.D ** 2 / (2.0 * (self.gamma ** 2 - 1.0))

    def cj(self) -> Dict[str, float]:
        g, d = self.gamma, self.D
        return {"pressure": self.rho0 * d * d / (g + 1.0), "velocity": d / (g + 1.0),
                "density": self.rho0 * (g + 1.0) / g, "sound_speed": g * d / (g + 1.0)}

    def evaluate(self, x, t) -> Dict[str, np.ndarray]:
        x, t = self._positions(x), self._time(t)
        g, d = self.gamma, self.D
        cj = self.cj()
        xi = x / t if t > 0 else np.full_like(x, np.inf)
        u = np.clip((2.0 * xi - d) / (g + 1.0), 0.0, None)
        c = ((g - 1.0) * u + d) / 2.0
        ratio = c / cj["sound_speed"]
        p = cj["pressure"] * ratio ** (2.0 * g / (g - 1.0))
        rho = cj["density"] * ratio ** (2.0 / (g - 1.0))
        ahead = xi > d
        u = np.where(ahead, 0.0, u)
        p = np.where(ahead, 0.0, p)
        rho = np.where(ahead, self.rho0, rho)
        e = np.where(ahead, 0.0, p / ((g - 1.0) * rho))
        return self._fields(rho, u, p, e)


class JwlCj:
    """The Chapman-Jouguet state of JWL products (Lee, Hornig and Kury 1968) detonating an
    explosive at rest (rho0, P = 0, E = 0) with the release q per mass: on the products'
    Hugoniot E = q + P (v0 - v) / 2 (v = 1 / rho), with P = P_cold(v) + omega E / v,

        P_H(v) = (P_cold(v) + omega q / v) / (1 - omega (v0 - v) / (2 v)),

    the CJ point is where the Rayleigh line P = rho0^2 D^2 (v0 - v) touches it: D_CJ^2 is the
    least P_H / (rho0^2 (v0 - v)) over v < v0 (found by bounded minimisation), and
    u_CJ = D_CJ (1 - v / v0)."""

    def __init__(self, rho0, a, b, r1, r2, omega, q):
        from scipy.optimize import minimize_scalar
        self.rho0, self.q = rho0, q
        v0 = 1.0 / rho0

        def cold(v):
            rel = v / v0
            return (a * (1 - omega / (r1 * rel)) * np.exp(-r1 * rel)
                    + b * (1 - omega / (r2 * rel)) * np.exp(-r2 * rel))

        def hugoniot(v):
            return (cold(v) + omega * q / v) / (1 - omega * (v0 - v) / (2 * v))

        res = minimize_scalar(lambda v: hugoniot(v) / (rho0 ** 2 * (v0 - v)), bounds=(0.3 * v0, 0.999 * v0),
                              method="bounded", options={"xatol": 1e-12})
        v = float(res.x)
        self.D = float(np.sqrt(hugoniot(v) / (rho0 ** 2 * (v0 - v))))
        self.pressure = float(hugoniot(v))
        self.density = 1.0 / v
        self.velocity = self.D * (1 - v / v0)
