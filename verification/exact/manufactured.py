"""Manufactured solution of the 2D gas-dynamic equations (the MMS case, verification/mms).

The solution is a Lagrangian map from the label X (the position at t = 0) to the position x:

    x = X + s(t) phi(X),      s(t) = A (1 - cos omega t),
    phi(X) = (sin kX cos kY, cos kX sin kY).

- Mass needs no source: a particle keeps its mass and rho = rho0 / J, J = det(dx/dX) in planar
  geometry and J = det(dx/dX) * y / Y in axisymmetric geometry (x along the axis, y = radius:
  a torus of radius Y becomes one of radius y).
- The gas is isentropic, p = K rho^gamma with K = p0 / rho0^gamma, so the energy equation
  De/Dt = -p div u / rho holds without a source (e = p / ((gamma - 1) rho)).
- The momentum equation needs the body acceleration g = Du/Dt + grad p / rho, which the
  solver applies at each particle's label ([body_force] type = "manufactured_wave",
  solver/sources/manufactured_wave.cpp): g = s''(t) phi(X) - c^2 F^{-T} grad_X ln J.
- phi . n = 0 on the lines X = m pi / k, Y = m pi / k: walls there (and the axis Y = 0) are
  exact boundary conditions; s(0) = s'(0) = 0, so the start is a uniform gas at rest.

Parameters (internal units cm, g, us): ``amplitude`` A, ``angular_frequency`` omega,
``wavenumber`` k, ``gamma``, ``density`` rho0, ``pressure`` p0, ``geometry`` ("planar" or
"axisymmetric"). Unknown parameters are rejected (see base.py).

Interface: :meth:`lagrangian` (exact state of labels at t), :meth:`acceleration` (the source),
:meth:`label_of` (Newton inversion of the map), :meth:`evaluate` (the Eulerian fields at points,
the ExactSolution interface: ``x`` is an (N, 2) array of positions), and the integrals
:meth:`kinetic_energy`, :meth:`internal_energy` over a box of labels.

No published values exist for a manufactured solution; the closed forms here are checked in
test_manufactured.py against finite differences of the map itself (mass, momentum with the
source, energy), which is what makes them independent of the solver's C++ twin.
"""

from __future__ import annotations

from typing import Dict, Tuple

import numpy as np

from .base import ExactSolution

_GEOMETRIES = ("planar", "axisymmetric")


def _sinc_and_derivative(b: np.ndarray) -> Tuple[np.ndarray, np.ndarray]:
    """sigma(b) = sin(b)/b and sigma'(b), with a series near 0 (the axis) against cancellation."""
    b = np.asarray(b, dtype=float)
    small = np.abs(b) < 0.05
    b2 = b * b
    series_s = 1.0 - b2 / 6.0 * (1.0 - b2 / 20.0 * (1.0 - b2 / 42.0 * (1.0 - b2 / 72.0)))
    series_d = -b / 3.0 * (1.0 - b2 / 10.0 * (1.0 - b2 / 28.0 * (1.0 - b2 / 54.0)))
    safe = np.where(small, 1.0, b)
    direct_s = np.sin(safe) / safe
    direct_d = (safe * np.cos(safe) - np.sin(safe)) / (safe * safe)
    return np.where(small, series_s, direct_s), np.where(small, series_d, direct_d)


class ManufacturedWave(ExactSolution):
    """The manufactured wave; see the module docstring."""

    parameters = {
        "amplitude": 1e-4,
        "angular_frequency": 2.0 * np.pi,
        "wavenumber": np.pi,
        "gamma": 1.4,
        "density": 1.0,
        "pressure": 1.0,
        "geometry": "planar",
    }

    def _setup(self) -> None:
        if self.geometry not in _GEOMETRIES:
            raise ValueError(f"geometry must be one of {_GEOMETRIES}, got {self.geometry!r}")
        for name in ("wavenumber", "density", "pressure"):
            if not float(getattr(self, name)) > 0.0:
                raise ValueError(f"{name} must be positive")
        if not float(self.gamma) > 1.0:
            raise ValueError("gamma must be greater than 1")
        if not float(self.amplitude) >= 0.0:
            raise ValueError("amplitude must be >= 0")
        self.entropy = self.pressure / self.density ** self.gamma
        self.axisymmetric = self.geometry == "axisymmetric"

    # -- the map and its derivatives ------------------------------------------------------
    def displacement_factor(self, t: float) -> Tuple[float, float, float]:
        """s(t), s'(t), s''(t)."""
        a, w = self.amplitude, self.angular_frequency
        return (a * (1.0 - np.cos(w * t)), a * w * np.sin(w * t), a * w * w * np.cos(w * t))

    def _trig(self, X, Y):
        k = self.wavenumber
        X, Y = np.asarray(X, float), np.asarray(Y, float)
        return np.sin(k * X), np.cos(k * X), np.sin(k * Y), np.cos(k * Y)

    def map(self, X, Y, t: float) -> Tuple[np.ndarray, np.ndarray]:
        """Position (x, y) at time t of the labels (X, Y)."""
        s = self.displacement_factor(t)[0]
        sa, ca, sb, cb = self._trig(X, Y)
        return np.asarray(X, float) + s * sa * cb, np.asarray(Y, float) + s * ca * sb

    def _gradient(self, X, Y, t):
        """d = F11 = F22, o = -F12 = -F21 and det F, with F = dx/dX (symmetric)."""
        k = self.wavenumber
        s = self.displacement_factor(t)[0]
        sa, ca, sb, cb = self._trig(X, Y)
        d = 1.0 + s * k * ca * cb
        o = s * k * sa * sb
        return d, o, d * d - o * o

    def jacobian(self, X, Y, t: float) -> np.ndarray:
        """J = rho0 / rho (with the torus-radius ratio y / Y in axisymmetric geometry)."""
        d, o, det = self._gradient(X, Y, t)
        if not self.axisymmetric:
            return det
        return det * self._radius_ratio(X, Y, t)[0]

    def _radius_ratio(self, X, Y, t):
        """q = y / Y = 1 + s k cos(kX) sigma(kY) and its X-gradient, regular at the axis."""
        k = self.wavenumber
        s = self.displacement_factor(t)[0]
        sa, ca, _, _ = self._trig(X, Y)
        sigma, dsigma = _sinc_and_derivative(k * np.asarray(Y, float))
        q = 1.0 + s * k * ca * sigma
        return q, -s * k * k * sa * sigma, s * k * k * ca * dsigma

    # -- the exact state ------------------------------------------------------------------
    def lagrangian(self, X, Y, t: float) -> Dict[str, np.ndarray]:
        """Exact state of the particles with labels (X, Y) at time t.

        Keys: position (N, 2), velocity (N, 2), density, pressure, specific_internal_energy,
        sound_speed, jacobian."""
        t = self._time(t)
        s, ds, _ = self.displacement_factor(t)
        sa, ca, sb, cb = self._trig(X, Y)
        x, y = self.map(X, Y, t)
        J = self.jacobian(X, Y, t)
        rho = self.density / J
        p = self.entropy * rho ** self.gamma
        return {
            "position": np.stack([x, y], axis=-1),
            "velocity": np.stack([ds * sa * cb, ds * ca * sb], axis=-1),
            "density": rho,
            "pressure": p,
            "specific_internal_energy": p / ((self.gamma - 1.0) * rho),
            "sound_speed": np.sqrt(self.gamma * p / rho),
            "jacobian": J,
        }

    def acceleration(self, X, Y, t: float) -> Tuple[np.ndarray, np.ndarray]:
        """The source g = Du/Dt + grad p / rho at labels (X, Y), time t [cm/us^2]."""
        k = self.wavenumber
        s, _, dds = self.displacement_factor(t)
        sa, ca, sb, cb = self._trig(X, Y)
        d, o, det = self._gradient(X, Y, t)
        # grad_X of C = ca cb and S = sa sb; grad_X ln det F.
        dCx, dCy = -k * sa * cb, -k * ca * sb
        dSx, dSy = k * ca * sb, k * sa * cb
        lx = 2.0 * s * k * (d * dCx - o * dSx) / det
        ly = 2.0 * s * k * (d * dCy - o * dSy) / det
        J = det
        if self.axisymmetric:
            q, qx, qy = self._radius_ratio(X, Y, t)
            lx, ly, J = lx + qx / q, ly + qy / q, det * q
        rho = self.density / J
        c2 = self.gamma * self.entropy * rho ** (self.gamma - 1.0)
        fx, fy = (d * lx + o * ly) / det, (o * lx + d * ly) / det  # F^{-T} grad_X ln J
        return dds * sa * cb - c2 * fx, dds * ca * sb - c2 * fy

    # -- Eulerian view --------------------------------------------------------------------
    def label_of(self, x, y, t: float, tol: float = 1e-15, max_iter: int = 60):
        """Labels (X, Y) of the points (x, y) at time t: Newton on x = X + s phi(X)."""
        x, y = np.asarray(x, float), np.asarray(y, float)
        X, Y = x.copy(), y.copy()
        for _ in range(max_iter):
            mx, my = self.map(X, Y, t)
            rx, ry = mx - x, my - y
            d, o, det = self._gradient(X, Y, t)
            dX, dY = (d * rx + o * ry) / det, (o * rx + d * ry) / det  # F^{-1} r
            X, Y = X - dX, Y - dY
            if np.all(np.abs(dX) + np.abs(dY) <= tol * (1.0 + np.abs(X) + np.abs(Y))):
                return X, Y
        raise RuntimeError("label_of: Newton did not converge (is the map still invertible?)")

    def evaluate(self, x, t: float) -> Dict[str, np.ndarray]:
        """Eulerian fields at points x (array (N, 2)) and time t (base-class interface)."""
        pts = np.asarray(x, float)
        X, Y = self.label_of(pts[..., 0], pts[..., 1], self._time(t))
        state = self.lagrangian(X, Y, t)
        return {key: state[key] for key in ("density", "velocity", "pressure",
                                             "specific_internal_energy")}

    # -- integrals over a box of labels ----------------------------------------------------
    def _box_quadrature(self, box, order):
        gx, gw = np.polynomial.legendre.leggauss(order)
        x0, x1, y0, y1 = box
        X = 0.5 * (x1 - x0) * (gx + 1.0) + x0
        Y = 0.5 * (y1 - y0) * (gx + 1.0) + y0
        wx, wy = 0.5 * (x1 - x0) * gw, 0.5 * (y1 - y0) * gw
        XX, YY = np.meshgrid(X, Y, indexing="ij")
        W = np.outer(wx, wy)
        if self.axisymmetric:
            W = W * 2.0 * np.pi * YY
        return XX, YY, W

    def kinetic_energy(self, t: float, box=(0.0, 1.0, 0.0, 1.0), order: int = 48) -> float:
        """Integral of rho |u|^2 / 2 over the material that started in ``box`` (mass-weighted
        in labels: rho dV = rho0 dV_X), by Gauss-Legendre quadrature."""
        XX, YY, W = self._box_quadrature(box, order)
        u = self.lagrangian(XX, YY, t)["velocity"]
        return float(np.sum(W * 0.5 * self.density * np.sum(u * u, axis=-1)))

    def internal_energy(self, t: float, box=(0.0, 1.0, 0.0, 1.0), order: int = 48) -> float:
        """Integral of rho e over the material that started in ``box``."""
        XX, YY, W = self._box_quadrature(box, order)
        e = self.lagrangian(XX, YY, t)["specific_internal_energy"]
        return float(np.sum(W * self.density * e))
