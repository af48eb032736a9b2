"""Errors of one elastic-modes run against the exact solution (modes.py), at nodes and particles.

- Nodes: the scheme's node velocity v_i = sum_p S_ip m_p v_p / m_i (the solver's GIMP operator,
  verification/mms/grid_ops.py) and the node stress projected the same mass-weighted way,
  sigma_i = sum_p S_ip m_p sigma_p / m_i with sigma_p = -P_p I + S_p (snapshot datasets
  ``pressure``, ``stress_deviator`` (xx, yy, xy) and ``stress_deviator_tt``), compared with the
  exact fields at the node positions. Interior nodes only (the wall nodes are excluded, as in
  verification/mms: there the one-sided projection of a component that is odd about the wall,
  the normal velocity and sigma_xy, is first order by construction; the solver itself
  prescribes the normal velocity there). The all-nodes numbers are reported beside them.
- Particles, at their labels (the initial positions): velocity and stress.
- Cell aggregates: the mass-weighted mean stress of the particles that started in one cell
  against the same mean of the exact stress at their labels (do the first-order particle
  stress errors alternate inside a cell, as the density errors of verification/mms do?).
Vector errors are Euclidean norms of the difference, tensor errors Frobenius norms of the full
plane-strain tensor (xx, yy, xy twice, tt); each is divided by the largest exact magnitude
over the same points (relative, independent of the amplitude). Norms with equal weights per
node or particle: L1 = mean, L2 = rms, Linf = max.
"""

from __future__ import annotations

import math
from typing import Dict, Sequence

import numpy as np

from verification.elastic_mms.modes import ElasticModes, labels
from verification.inchm_io import last_snapshot, read_summary
from verification.mms.grid_ops import NodeGrid

NORMS = ("L1", "L2", "Linf")
TENSOR = ("xx", "yy", "xy", "tt")


def norms(err) -> Dict[str, float]:
    err = np.abs(np.asarray(err, float)).ravel()
    return {"L1": float(err.mean()), "L2": float(np.sqrt(np.mean(err ** 2))), "Linf": float(err.max())}


def frobenius(t: Dict[str, np.ndarray]) -> np.ndarray:
    return np.sqrt(t["xx"] ** 2 + t["yy"] ** 2 + 2.0 * t["xy"] ** 2 + t["tt"] ** 2)


def particle_stress(snap) -> Dict[str, np.ndarray]:
    """sigma = -P I + S of each particle (tension positive), components xx, yy, xy, tt."""
    p, s = snap["pressure"], snap["stress_deviator"]
    s_tt = snap["stress_deviator_tt"] if "stress_deviator_tt" in snap else -(s[:, 0] + s[:, 1])
    return {"xx": s[:, 0] - p, "yy": s[:, 1] - p, "xy": s[:, 2], "tt": s_tt - p}


def exact_stress(exact: ElasticModes, x, y, t) -> Dict[str, np.ndarray]:
    st = exact.stress(x, y, t)
    return {"xx": st["sigma_xx"], "yy": st["sigma_yy"], "xy": st["sigma_xy"], "tt": st["s_tt"] - st["pressure"]}


def node_fields(snap, cells: int):
    """(grid, node mass, node velocity (.., 2), node stress {component: array}) of a snapshot
    of the unit box with ``cells``^2 cells, projected with the solver's weights."""
    grid = NodeGrid(0.0, 0.0, 1.0 / cells, cells, cells)
    m = snap["mass"]
    sig = particle_stress(snap)
    values = {"m": m, "mu": m * snap["velocity"][:, 0], "mw": m * snap["velocity"][:, 1]}
    values.update({c: m * sig[c] for c in TENSOR})
    sums = grid.scatter(snap["position"], snap["domain_half_width"], values)
    mass = sums["m"]
    safe = np.where(mass > 0, mass, 1.0)
    vel = np.stack([sums["mu"] / safe, sums["mw"] / safe], axis=-1)
    stress = {c: sums[c] / safe for c in TENSOR}
    return grid, mass, vel, stress


def interior(grid: NodeGrid):
    g, n = grid.ghost, grid.nx
    return slice(g + 1, g + n), slice(g + 1, g + grid.ny)


def _tensor_error(num, ex) -> np.ndarray:
    return frobenius({c: num[c] - ex[c] for c in TENSOR}) / np.max(frobenius(ex))


def _vector_error(num, ex) -> np.ndarray:
    return np.linalg.norm(num - ex, axis=-1) / np.max(np.linalg.norm(ex, axis=-1))


def measure(out, exact: ElasticModes, cells: int) -> Dict[str, object]:
    """Errors (field -> norm -> value), cost and conservation of the run written to ``out``."""
    snap = last_snapshot(out)
    summary = read_summary(out)
    t = snap["time"]
    grid, mass, vel, stress = node_fields(snap, cells)
    xs, ys = grid.coordinates()
    errors = {}
    for tag, where in (("node", interior(grid)), ("all_nodes", grid.physical())):
        x, y = xs[where], ys[where]
        errors[f"{tag}_velocity"] = norms(_vector_error(vel[where], exact.velocity(x, y, t)))
        ex = exact_stress(exact, x, y, t)
        num = {c: stress[c][where] for c in TENSOR}
        errors[f"{tag}_stress"] = norms(_tensor_error(num, ex))
        if tag == "node":
            # The two parts of the stress, each relative to its own largest exact value.
            p_num = -(num["xx"] + num["yy"] + num["tt"]) / 3.0
            p_ex = -(ex["xx"] + ex["yy"] + ex["tt"]) / 3.0
            errors["node_pressure"] = norms((p_num - p_ex) / np.max(np.abs(p_ex)))
            errors["node_deviator"] = norms(_tensor_error({c: num[c] + (p_num if c != "xy" else 0.0) for c in TENSOR},
                                                          {c: ex[c] + (p_ex if c != "xy" else 0.0) for c in TENSOR}))

    X = labels(cells, snap["id"])
    errors["velocity"] = norms(_vector_error(snap["velocity"], exact.velocity(X[:, 0], X[:, 1], t)))
    sig = particle_stress(snap)
    sig_ex = exact_stress(exact, X[:, 0], X[:, 1], t)
    errors["stress"] = norms(_tensor_error(sig, sig_ex))

    # Cell aggregates: mass-weighted mean stress of the particles that started in one cell.
    h = 1.0 / cells
    cell = np.floor(X[:, 0] / h).astype(np.int64) * cells + np.floor(X[:, 1] / h).astype(np.int64)
    m = snap["mass"]
    m_c = np.bincount(cell, m, minlength=cells * cells)
    agg = {c: np.bincount(cell, m * sig[c], minlength=cells * cells) / m_c for c in TENSOR}
    agg_ex = {c: np.bincount(cell, m * sig_ex[c], minlength=cells * cells) / m_c for c in TENSOR}
    errors["cell_stress"] = norms(_tensor_error(agg, agg_ex))

    displacement = np.linalg.norm(snap["position"] - X, axis=1)
    steps, particles = summary["steps"], summary["particles"]
    return {"errors": errors, "time": t, "steps": steps, "particles": particles,
            "wall_seconds": summary["wall_seconds"],
            "seconds_per_particle_step": summary["wall_seconds"] / max(1, steps * particles),
            "energy_error_rel": summary["energy_error_rel"],
            "max_displacement_cells": float(displacement.max() / h),
            "velocity_scale": float(np.max(np.linalg.norm(vel[interior(grid)], axis=-1)))}


def coarse_node_fields(snap, cells: int, coarse: int):
    """Node velocity and stress of a run of ``cells`` at the interior nodes of the grid of
    ``coarse`` cells (every (cells / coarse)-th node), for grid-to-grid differences."""
    grid, _, vel, stress = node_fields(snap, cells)
    r = cells // coarse
    assert r * coarse == cells
    g = grid.ghost
    idx = slice(g + r, g + cells - r + 1, r)
    return vel[idx, idx], {c: stress[c][idx, idx] for c in TENSOR}


def self_difference(fine_snap, fine: int, coarse_snap, coarse: int) -> Dict[str, Dict[str, float]]:
    """Norms of the difference between two runs at the coarse grid's interior nodes, relative
    to the largest magnitude of the finer run there."""
    vf, sf = coarse_node_fields(fine_snap, fine, coarse)
    vc, sc = coarse_node_fields(coarse_snap, coarse, coarse)
    return {"node_velocity": norms(_vector_error(vc, vf)), "node_stress": norms(_tensor_error(sc, sf))}


def orders(errors: Sequence[float], ratio: float = 2.0):
    """Observed orders log(e_coarse / e_fine) / log(ratio) of consecutive pairs."""
    return [math.log(a / b) / math.log(ratio) for a, b in zip(errors, errors[1:])]
