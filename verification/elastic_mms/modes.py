"""Standing elastic modes in the unit box with free-slip walls: exact linear elastodynamics.

Linear elastodynamics (small strain, plane strain, no body force), rho0 u_tt = div sigma,
sigma = lambda tr(eps) I + 2 G eps, lambda = K - 2 G / 3, eps = (grad u + grad u^T) / 2, i.e.

    rho0 u_tt = (K + 4 G / 3) grad div u - G curl curl u.

On [0, 1]^2 with k, l multiples of pi, displacement fields of the form

    U(x, y) = (a sin kx cos ly, b cos kx sin ly)

have U . n = 0 and sigma_xy = -G (a l + b k) sin kx sin ly = 0 on all four sides, i.e. they
satisfy the free-slip wall conditions (no normal displacement, no shear traction) exactly.
Two such families are eigenmodes:

- P mode, U = grad phi / |k|, phi = cos kx cos ly: (a, b) = -(k, l) / sqrt(k^2 + l^2);
  curl U = 0, so rho0 U_tt = (K + 4G/3) grad div U = -(K + 4G/3)(k^2 + l^2) U:
  omega_P = c_L sqrt(k^2 + l^2), c_L^2 = (K + 4 G / 3) / rho0.
- S mode, U = curl(psi e_z) / |k|, psi = sin kx sin ly: (a, b) = (l, -k) / sqrt(k^2 + l^2);
  div U = 0, so rho0 U_tt = -G curl curl U = G lap U = -G (k^2 + l^2) U:
  omega_S = c_S sqrt(k^2 + l^2), c_S^2 = G / rho0.

Each mode is started with zero displacement and its velocity: u = (V / omega) U sin(omega t),
v = V U cos(omega t), and a superposition of modes is exact by linearity. The normalisation
makes max |U| = 1 per component pair, so V is the velocity amplitude of the mode.

Stress in the solver's convention (tension positive): sigma = -P I + S, P = -K tr eps, S =
2 G (eps - tr(eps) I / 3) with S_tt = -(S_xx + S_yy) (plane strain: eps_zz = 0).

The difference between this linear solution and the solver's equations (finite strain,
Jaumann rate, the Mie-Grueneisen n = 1 pressure K (rho / rho0 - 1)) is of relative size O(strain
amplitude), i.e. O(V / c): the amplitude of the gated study is chosen so that it is far below
the discretisation error (README.md).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Dict, List, Tuple

import numpy as np

PI = math.pi


@dataclass(frozen=True)
class Mode:
    kind: str        # "P" (longitudinal) or "S" (shear)
    k: float         # wavenumber along x (multiple of pi)
    l: float         # wavenumber along y (multiple of pi)
    velocity: float  # velocity amplitude V [cm/us]

    def coefficients(self) -> Tuple[float, float]:
        """(a, b) of U = (a sin kx cos ly, b cos kx sin ly)."""
        norm = math.hypot(self.k, self.l)
        if self.kind == "P":
            return -self.k / norm, -self.l / norm
        if self.kind == "S":
            return self.l / norm, -self.k / norm
        raise ValueError(f"mode kind must be 'P' or 'S', not {self.kind!r}")


@dataclass
class ElasticModes:
    """A superposition of standing P and S modes of a linear elastic solid in the unit box."""

    density: float = 1.0        # rho0 [g/cm^3]
    bulk_modulus: float = 1.0   # K = rho0 c0^2 of the EOS
    shear_modulus: float = 0.6  # G
    modes: List[Mode] = field(default_factory=list)

    @property
    def c_longitudinal(self) -> float:
        return math.sqrt((self.bulk_modulus + 4.0 * self.shear_modulus / 3.0) / self.density)

    @property
    def c_shear(self) -> float:
        return math.sqrt(self.shear_modulus / self.density)

    def omega(self, mode: Mode) -> float:
        c = self.c_longitudinal if mode.kind == "P" else self.c_shear
        return c * math.hypot(mode.k, mode.l)

    # -- fields ---------------------------------------------------------------------------
    def displacement(self, x, y, t) -> np.ndarray:
        """u(x, t), shape x.shape + (2,)."""
        x, y = np.asarray(x, float), np.asarray(y, float)
        out = np.zeros(x.shape + (2,))
        for m in self.modes:
            a, b = m.coefficients()
            s = m.velocity / self.omega(m) * math.sin(self.omega(m) * t)
            out[..., 0] += s * a * np.sin(m.k * x) * np.cos(m.l * y)
            out[..., 1] += s * b * np.cos(m.k * x) * np.sin(m.l * y)
        return out

    def velocity(self, x, y, t) -> np.ndarray:
        """v = du/dt, shape x.shape + (2,)."""
        x, y = np.asarray(x, float), np.asarray(y, float)
        out = np.zeros(x.shape + (2,))
        for m in self.modes:
            a, b = m.coefficients()
            c = m.velocity * math.cos(self.omega(m) * t)
            out[..., 0] += c * a * np.sin(m.k * x) * np.cos(m.l * y)
            out[..., 1] += c * b * np.cos(m.k * x) * np.sin(m.l * y)
        return out

    def strain(self, x, y, t) -> Dict[str, np.ndarray]:
        """Small strain (xx, yy, xy) of the displacement."""
        x, y = np.asarray(x, float), np.asarray(y, float)
        exx, eyy, exy = np.zeros(x.shape), np.zeros(x.shape), np.zeros(x.shape)
        for m in self.modes:
            a, b = m.coefficients()
            s = m.velocity / self.omega(m) * math.sin(self.omega(m) * t)
            cc = np.cos(m.k * x) * np.cos(m.l * y)
            ss = np.sin(m.k * x) * np.sin(m.l * y)
            exx += s * a * m.k * cc
            eyy += s * b * m.l * cc
            exy += -0.5 * s * (a * m.l + b * m.k) * ss
        return {"xx": exx, "yy": eyy, "xy": exy}

    def stress(self, x, y, t) -> Dict[str, np.ndarray]:
        """pressure P, deviator S (xx, yy, xy, tt) and sigma = -P I + S (xx, yy, xy)."""
        e = self.strain(x, y, t)
        tr = e["xx"] + e["yy"]
        g2 = 2.0 * self.shear_modulus
        p = -self.bulk_modulus * tr
        sxx, syy, sxy = g2 * (e["xx"] - tr / 3.0), g2 * (e["yy"] - tr / 3.0), g2 * e["xy"]
        return {"pressure": p, "s_xx": sxx, "s_yy": syy, "s_xy": sxy, "s_tt": -(sxx + syy),
                "sigma_xx": sxx - p, "sigma_yy": syy - p, "sigma_xy": sxy}

    def density_at(self, x, y, t) -> np.ndarray:
        """Linearised density rho0 (1 - div u)."""
        e = self.strain(x, y, t)
        return self.density * (1.0 - e["xx"] - e["yy"])

    def kinetic_energy(self, t: float) -> float:
        """Integral of rho0 |v|^2 / 2 over the box (the modes are orthogonal unless equal)."""
        # Midpoint rule on a fine grid is exact to round-off for these trigonometric products.
        n = 256
        s = (np.arange(n) + 0.5) / n
        X, Y = np.meshgrid(s, s, indexing="ij")
        v = self.velocity(X, Y, t)
        return float(0.5 * self.density * np.sum(v ** 2) / n ** 2)

    def elastic_energy(self, t: float) -> float:
        """Integral of sigma : eps / 2 over the box."""
        n = 256
        s = (np.arange(n) + 0.5) / n
        X, Y = np.meshgrid(s, s, indexing="ij")
        e, st = self.strain(X, Y, t), self.stress(X, Y, t)
        w = st["sigma_xx"] * e["xx"] + st["sigma_yy"] * e["yy"] + 2.0 * st["sigma_xy"] * e["xy"]
        return float(0.5 * np.sum(w) / n ** 2)


# The case's solution: one P mode (k = l = pi) and one S mode (k = pi, l = 2 pi), equal velocity
# amplitudes; both give the deviator a shear and a normal part, the S mode a rotation.
MODE_SHAPES = (("P", PI, PI), ("S", PI, 2.0 * PI))


def case_modes(amplitude: float, density=1.0, bulk=1.0, shear=0.6) -> ElasticModes:
    """The case's two modes, each with velocity amplitude ``amplitude * c_L``."""
    base = ElasticModes(density, bulk, shear)
    v = amplitude * base.c_longitudinal
    return ElasticModes(density, bulk, shear, [Mode(kind, k, l, v) for kind, k, l in MODE_SHAPES])


def write_initial_state(path, exact: ElasticModes, cells: int, per_cell: int = 2, shrink: float = 0.0) -> int:
    """Particles at the symmetric (quarter-point) layout of a unit box of ``cells``^2, at rest
    in position (zero displacement, stress and internal energy), with the modes' velocity at
    t = 0; ``id`` = the row index (the label is the written position). Returns the count.

    ``shrink`` (diagnostic only): domain half-widths and volumes scaled by (1 - shrink) and
    (1 - shrink)^2 (density m / V), so that the domains of the particles next to a wall stay
    inside it by shrink h / 4 instead of touching it (test_elastic_mms.py, the wall finding)."""
    import h5py

    s = 1.0 / (cells * per_cell)
    c = (np.arange(cells * per_cell) + 0.5) * s
    X, Y = np.meshgrid(c, c, indexing="ij")
    x, y = X.ravel(), Y.ravel()
    n = x.size
    vol = np.full(n, (s * (1.0 - shrink)) ** 2)
    mass = np.full(n, exact.density * s * s)
    with h5py.File(path, "w") as f:
        f.attrs["time"] = 0.0
        f.attrs["step"] = np.int64(0)
        f.attrs["unit_system"] = "cm-g-us"
        f.attrs["revision"] = "verification/elastic_mms/modes.py"
        f["position"] = np.column_stack([x, y])
        f["velocity"] = exact.velocity(x, y, 0.0)
        f["density"] = mass / vol
        f["specific_internal_energy"] = np.zeros(n)
        f["mass"] = mass
        f["volume"] = vol
        f["domain_half_width"] = np.full((n, 2), 0.5 * s * (1.0 - shrink))
        f["material"] = np.zeros(n, dtype=np.int32)
        f["id"] = np.arange(n, dtype=np.int32)
        f["stress_deviator"] = np.zeros((n, 3))
    return n


def labels(cells: int, ids, per_cell: int = 2) -> np.ndarray:
    """Initial positions of the particles ``ids`` written by write_initial_state."""
    m = cells * per_cell
    ids = np.asarray(ids, np.int64)
    s = 1.0 / m
    return np.column_stack([(ids // m + 0.5) * s, (ids % m + 0.5) * s])
