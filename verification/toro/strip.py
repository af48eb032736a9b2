"""Riemann problems in a 1D-like strip: scene refinement and errors.

Shared by verification/toro and verification/stiff.  A strip scene runs a
Riemann problem along x (or y) on a grid a few cells wide with walls on the
long sides; its base file is written at one cell size and a resolution
ladder is made with ``--set`` overrides (:func:`refine_sets`): the cell, the
strip width and the width of every body scale together, so the strip keeps
the same number of cells across (``STRIP_CELLS``).

Errors (:func:`l1_errors`) are volume-weighted L1 norms over a sampled
interval [a, b] of the tube axis,

    L1(q) = sum_p V_p |q_p - q_exact(x_p, t)| / sum_p V_p   (particles in [a, b]),

i.e. the mean of |q - q_exact| over the interval, the norm a cell code
reports as (1/N) sum_i |q_i - q_exact| on a uniform grid.  (The Sod folder
uses the plain mean over particles, which weighs compressed regions more.)
"""

from __future__ import annotations

from typing import Dict, List, Sequence, Tuple

import numpy as np

#: cells across the strip in every scene of the ladder
STRIP_CELLS = 4

#: fields whose L1 errors are reported (keys of the snapshot and of the
#: exact solution; velocity is the component along the tube)
FIELDS = ("density", "velocity", "pressure", "specific_internal_energy")


def refine_sets(length: float, cells: int, bodies: int,
                axis: int = 0) -> List[str]:
    """``--set`` overrides for ``cells`` cells over a length ``length``.

    ``axis`` 0: the tube is along x and the strip width is y_max (y_min = 0);
    axis 1: along y, width x_max (x_min = 0).  Every body's shape gets the
    same width.  The cell is written with 17 significant digits so that the
    grid extents stay whole multiples of it.
    """
    h = length / cells
    width = STRIP_CELLS * h
    side = "y_max" if axis == 0 else "x_max"
    sets = [f"grid.cell={h:.17g}", f"grid.{side}={width:.17g}"]
    sets += [f"bodies.{k}.shape.{side}={width:.17g}" for k in range(bodies)]
    return sets


def l1_errors(snap, exact, interval: Tuple[float, float], axis: int = 0,
              fields: Sequence[str] = FIELDS) -> Dict[str, float]:
    """Volume-weighted L1 errors over ``interval`` of the tube axis.

    ``exact`` is a :class:`verification.exact.riemann.RiemannProblem` (or
    anything with ``evaluate(x, t)``); the snapshot is sampled at its time.
    """
    x = np.asarray(snap["position"])[:, axis]
    sel = (x >= interval[0]) & (x <= interval[1])
    if not np.any(sel):
        raise ValueError(f"no particle in the sampled interval {interval}")
    ref = exact.evaluate(x[sel], snap["time"])
    vol = np.asarray(snap["volume"])[sel]
    out = {}
    for f in fields:
        q = np.asarray(snap[f])
        q = q[:, axis] if q.ndim == 2 else q
        out[f] = float(np.sum(vol * np.abs(q[sel] - ref[f])) / np.sum(vol))
    return out


def observed_orders(cells: Sequence[int], errors: Sequence[float]) -> List[float]:
    """log(e_k / e_{k+1}) / log(h_k / h_{k+1}) for successive pairs."""
    c = np.asarray(cells, dtype=float)
    e = np.asarray(errors, dtype=float)
    return [float(np.log(e[k] / e[k + 1]) / np.log(c[k + 1] / c[k]))
            for k in range(len(c) - 1)]


def profile(snap, axis: int = 0, fields: Sequence[str] = FIELDS):
    """(x, {field: values}) of every particle, sorted along the tube."""
    x = np.asarray(snap["position"])[:, axis]
    order = np.argsort(x, kind="stable")
    vals = {}
    for f in fields:
        q = np.asarray(snap[f])
        q = q[:, axis] if q.ndim == 2 else q
        vals[f] = q[order]
    return x[order], vals
