"""The solver's particle-to-node operator, in numpy, for node quantities of a snapshot.

The solver writes particles only; the node velocity of the scheme is the mass-weighted
projection v_i = sum_p S_ip m_p v_p / sum_p S_ip m_p with GIMP weights S_ip = the node hat
averaged over the particle's domain (solver/shape/shape_functions.hpp, stages/transfer.cpp).
This module recomputes exactly that from a snapshot (position, domain_half_width, mass,
velocity), so the node quantities of the MMS case can be compared with the exact Eulerian
field at the nodes. test_mms.py checks it against the properties the solver's operator has
(partition of unity, linear reproduction), not against the solver's own numbers.
"""

from __future__ import annotations

from typing import Dict, Tuple

import numpy as np

MAX_NODES = 4  # nodes per direction a particle of half-width <= h can touch


def _hat(xi):
    return np.maximum(0.0, 1.0 - np.abs(xi))


def _hat_integral(xi):
    """Antiderivative of the hat from -1 (0 below -1, 1 above 1)."""
    xi = np.clip(xi, -1.0, 1.0)
    return np.where(xi <= 0.0, 0.5 * (1.0 + xi) ** 2, 1.0 - 0.5 * (1.0 - xi) ** 2)


def gimp_weights_1d(xp, half, x0: float, h: float) -> Tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(first node index, weights (N, 4), derivatives (N, 4) [1/cm]) of the GIMP weights of
    particles at ``xp`` with domain half-widths ``half`` on nodes x0 + k h."""
    xp, half = np.asarray(xp, float), np.asarray(half, float)
    left = (xp - half - x0) / h
    right = (xp + half - x0) / h
    first = np.floor(left).astype(np.int64)
    nodes = first[:, None] + np.arange(MAX_NODES)[None, :]
    w = h / (2.0 * half[:, None]) * (_hat_integral(right[:, None] - nodes) - _hat_integral(left[:, None] - nodes))
    dw = (_hat(right[:, None] - nodes) - _hat(left[:, None] - nodes)) / (2.0 * half[:, None])
    return first, w, dw


class NodeGrid:
    """Nodes i = 0..nx, j = 0..ny of the grid [x_min, x_max] x [y_min, y_max] of cell h, with
    ``ghost`` extra layers so that every particle weight lands somewhere."""

    def __init__(self, x_min: float, y_min: float, h: float, nx: int, ny: int, ghost: int = 3):
        self.x_min, self.y_min, self.h, self.nx, self.ny, self.ghost = x_min, y_min, h, nx, ny, ghost
        self.shape = (nx + 1 + 2 * ghost, ny + 1 + 2 * ghost)

    def coordinates(self) -> Tuple[np.ndarray, np.ndarray]:
        """Node coordinates (x, y), arrays of self.shape."""
        i = np.arange(self.shape[0]) - self.ghost
        j = np.arange(self.shape[1]) - self.ghost
        return np.meshgrid(self.x_min + i * self.h, self.y_min + j * self.h, indexing="ij")

    def physical(self) -> Tuple[slice, slice]:
        """Index of the nodes inside [x_min, x_max] x [y_min, y_max]."""
        g = self.ghost
        return slice(g, g + self.nx + 1), slice(g, g + self.ny + 1)

    def scatter(self, position, half, values: Dict[str, np.ndarray]) -> Dict[str, np.ndarray]:
        """sum_p S_ip q_p for each array q in ``values`` (one node array per key)."""
        fi, wx, _ = gimp_weights_1d(position[:, 0], half[:, 0], self.x_min, self.h)
        fj, wy, _ = gimp_weights_1d(position[:, 1], half[:, 1], self.y_min, self.h)
        out = {k: np.zeros(self.shape) for k in values}
        for a in range(MAX_NODES):
            for b in range(MAX_NODES):
                s = wx[:, a] * wy[:, b]
                ii, jj = fi + a + self.ghost, fj + b + self.ghost
                for key, q in values.items():
                    np.add.at(out[key], (ii, jj), s * q)
        return out

    def project_velocity(self, snap) -> Tuple[np.ndarray, np.ndarray]:
        """Node mass m_i and node velocity v_i = sum S m v / m_i (N x 2 zeros where m_i = 0),
        as the solver's project_to_grid computes them."""
        m, v = snap["mass"], snap["velocity"]
        sums = self.scatter(snap["position"], snap["domain_half_width"],
                            {"m": m, "mu": m * v[:, 0], "mw": m * v[:, 1]})
        mass = sums["m"]
        safe = np.where(mass > 0, mass, 1.0)
        vel = np.stack([np.where(mass > 0, sums["mu"] / safe, 0.0),
                        np.where(mass > 0, sums["mw"] / safe, 0.0)], axis=-1)
        return mass, vel
