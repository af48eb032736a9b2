"""Errors of one MMS run against the manufactured solution, observed orders and Roache's GCI.

What is compared (see README.md for why):
- particles, at their labels X (the dataset ``initial_position``): velocity (the vector
  difference), density and specific internal energy against the exact Lagrangian state
  (verification/exact/manufactured.py); also the position (the map itself);
- density of cell aggregates: the particles that started in one cell, sum of masses over sum
  of volumes, against the same sum with the exact volumes m / rho(X); the first-order particle
  density errors alternate inside a cell, and this shows whether they cancel;
- nodes: the node velocity of the scheme, v_i = sum S_ip m_p v_p / m_i (grid_ops.py, the
  solver's own operator), and the node density m_i / (h^2 * volume weight), at the interior
  nodes (walls and axis excluded: there the one-sided projection of a field with a non-zero
  normal derivative is first order by construction), against the exact Eulerian field at the
  node, found by Newton inversion of the map.
Norms over particles (or nodes) with equal weights, i.e. over the meridional plane: L1 = mean
|e|, L2 = sqrt(mean e^2), Linf = max |e|; each divided by the largest exact perturbation
(max |u|, max |rho - rho0|, max |e - e0|) so that they are relative and independent of A.
"""

from __future__ import annotations

import math
from typing import Dict, Sequence

import numpy as np

from verification.exact.manufactured import ManufacturedWave
from verification.inchm_io import last_snapshot, read_summary
from verification.mms.grid_ops import NodeGrid

NORMS = ("L1", "L2", "Linf")
PARTICLE_FIELDS = ("velocity", "density", "energy", "position")
NODE_FIELDS = ("node_velocity", "node_density")
GCI_SAFETY = 1.25  # Roache's factor for a three-grid study


def norms(err: np.ndarray) -> Dict[str, float]:
    err = np.abs(np.asarray(err, float))
    return {"L1": float(err.mean()), "L2": float(np.sqrt(np.mean(err ** 2))), "Linf": float(err.max())}


def exact_for(amplitude: float, geometry: str) -> ManufacturedWave:
    """The solution the scenes of this folder drive (their other keys are the defaults)."""
    return ManufacturedWave(amplitude=amplitude, geometry=geometry)


def measure(out, exact: ManufacturedWave, cells: int) -> Dict[str, object]:
    """Errors, functionals and cost of the run written to ``out`` (a unit box of ``cells``^2)."""
    snap = last_snapshot(out)
    summary = read_summary(out)
    t = snap["time"]
    X, Y = snap["initial_position"].T
    ex = exact.lagrangian(X, Y, t)
    rho0, e0 = exact.density, exact.pressure / ((exact.gamma - 1.0) * exact.density)

    def scaled(diff, perturbation):
        return diff / np.max(np.abs(perturbation))

    errors = {
        "velocity": norms(scaled(np.linalg.norm(snap["velocity"] - ex["velocity"], axis=1),
                                 np.linalg.norm(ex["velocity"], axis=1))),
        "density": norms(scaled(snap["density"] - ex["density"], ex["density"] - rho0)),
        "energy": norms(scaled(snap["specific_internal_energy"] - ex["specific_internal_energy"],
                               ex["specific_internal_energy"] - e0)),
        # The position error is relative to the largest displacement.
        "position": norms(scaled(np.linalg.norm(snap["position"] - ex["position"], axis=1),
                                 np.linalg.norm(ex["position"] - snap["initial_position"], axis=1))),
    }

    # Cell aggregates: the particles that started in the same cell.
    h = 1.0 / cells
    cell = np.floor(X / h).astype(np.int64) * cells + np.floor(Y / h).astype(np.int64)
    mass, vol = snap["mass"], snap["volume"]
    m_c = np.bincount(cell, mass)
    ok = m_c > 0
    rho_c = m_c[ok] / np.bincount(cell, vol)[ok]
    rho_c_exact = m_c[ok] / np.bincount(cell, mass / ex["density"])[ok]
    errors["cell_density"] = norms(scaled(rho_c - rho_c_exact, ex["density"] - rho0))

    # Nodes, with the solver's projection operator.
    grid = NodeGrid(0.0, 0.0, h, cells, cells)
    m_i, v_i = grid.project_velocity(snap)
    xs, ys = grid.coordinates()
    inner = (slice(grid.ghost + 1, grid.ghost + cells), slice(grid.ghost + 1, grid.ghost + cells))
    Xn, Yn = exact.label_of(xs[inner], ys[inner], t)
    node_exact = exact.lagrangian(Xn, Yn, t)
    weight = 2.0 * np.pi * ys[inner] if exact.axisymmetric else 1.0
    rho_i = m_i[inner] / (h * h * weight)
    u_scale = np.max(np.linalg.norm(node_exact["velocity"], axis=-1))
    errors["node_velocity"] = norms(np.linalg.norm(v_i[inner] - node_exact["velocity"], axis=-1).ravel() / u_scale)
    errors["node_density"] = norms(scaled((rho_i - node_exact["density"]).ravel(),
                                          (node_exact["density"] - rho0).ravel()))

    # Functionals for the GCI: total kinetic energy, and u_x at the node (1/4, 1/4) (a node of
    # every grid of the ladder).
    kinetic = float(np.sum(0.5 * mass * np.sum(snap["velocity"] ** 2, axis=1)))
    q = (grid.ghost + cells // 4, grid.ghost + cells // 4)
    assert abs(xs[q] - 0.25) < 1e-12 and abs(ys[q] - 0.25) < 1e-12
    Xq, Yq = exact.label_of(np.array([0.25]), np.array([0.25]), t)
    functionals = {
        "kinetic_energy": (kinetic, exact.kinetic_energy(t)),
        "node_u_quarter": (float(v_i[q][0]), float(exact.lagrangian(Xq, Yq, t)["velocity"][0, 0])),
    }
    steps, particles = summary["steps"], summary["particles"]
    return {"errors": errors, "functionals": functionals, "time": t,
            "wall_seconds": summary["wall_seconds"], "steps": steps, "particles": particles,
            "seconds_per_particle_step": summary["wall_seconds"] / max(1, steps * particles),
            "energy_error_rel": summary["energy_error_rel"],
            "body_force_work": summary["ledger"]["body_force_work"]}


def orders(errors: Sequence[float], ratio: float = 2.0):
    """Observed orders log(e_coarse / e_fine) / log(ratio) of consecutive pairs."""
    return [math.log(a / b) / math.log(ratio) for a, b in zip(errors, errors[1:])]


def gci(coarse: float, medium: float, fine: float, ratio: float = 2.0) -> Dict[str, float]:
    """Roache's grid convergence index from three grids refined by a constant ``ratio``.

    p from the three solutions (no exact value used); GCI_fine = Fs |(f2 - f1) / f1| / (r^p - 1),
    GCI_coarse = Fs |(f3 - f2) / f2| / (r^p - 1); asymptotic-range indicator
    GCI_coarse / (r^p GCI_fine), 1 in the asymptotic range; Richardson extrapolation
    f_ext = (r^p f1 - f2) / (r^p - 1)."""
    e21, e32 = medium - fine, coarse - medium
    if e21 == 0.0 or e32 == 0.0 or e32 / e21 <= 0.0:
        return {"order": float("nan"), "gci_fine": float("nan"), "gci_coarse": float("nan"),
                "asymptotic_ratio": float("nan"), "extrapolated": float("nan")}
    p = math.log(abs(e32 / e21)) / math.log(ratio)
    rp = ratio ** p
    g12 = GCI_SAFETY * abs(e21 / fine) / (rp - 1.0)
    g23 = GCI_SAFETY * abs(e32 / medium) / (rp - 1.0)
    return {"order": p, "gci_fine": g12, "gci_coarse": g23, "asymptotic_ratio": g23 / (rp * g12),
            "extrapolated": (rp * fine - medium) / (rp - 1.0)}
