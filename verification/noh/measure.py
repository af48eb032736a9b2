"""What the Noh tests measure on a snapshot, each with its definition.

Shared by test_noh.py (the implosions at t = 0.6 and their ladders) and its
peer comparison (the Athena++ set-up at t = 2).  All profiles are medians of
the particle density in radial bins one cell wide (``binned_median``): the
median keeps the particle-level FLIP noise from moving the profile.

Definitions (r is x in planar geometry, else the distance from (0, 0)):

- shock radius: the outermost crossing of the level half-way between the
  exact pre-shock density just ahead of the shock and the post-shock density
  as the run represents it (:func:`mid_level`), by the binned profile;
- plateau: median particle density over 0.3 r_s < r < 0.8 r_s (r_s exact);
- wall heating: the density deficit next to the origin.  depth = 1 -
  rho_0 / plateau, rho_0 the binned median over the innermost cell
  (r < h); width = the number of cells from the origin before the binned
  profile first reaches 90 % of the plateau.  The plateau, not the exact
  density, is the reference so that the deficit of the wall-heating layer
  is told apart from the plateau's own deficit (large in 2D, see README);
- L1(density) over a region: volume-weighted mean of |rho_p - rho_exact(r_p)|
  over the particles in it, sum V_p |..| / sum V_p (the integral mean a
  cell code reports as the mean over its cells; in axisymmetric geometry V_p
  is the volume of the particle's ring, so it is the 3D volume mean);
- L1 of the cell density: the mass of the particles in each cell of a
  uniform grid (cell h) over the region divided by the cell's volume,
  against the exact density at the cell centre, averaged over the cells --
  literally what a finite-volume code reports; it averages out the particle
  noise that the particle density carries, and it does not see particle
  volumes at all (robust where they run away, as in the Sedov core);
- symmetry: shock radius in 8 angular sectors of the quarter plane, spread =
  max - min.
"""

from __future__ import annotations

from typing import Dict, Tuple

import numpy as np

from verification.analysis import (binned_median, outer_crossing, polar,
                                   sector_shock_radii)

#: fraction of the plateau that ends the wall-heating layer
WALL_LEVEL = 0.9


def radius(snap, geometry: str) -> Tuple[np.ndarray, np.ndarray]:
    """(r, angle) of every particle; planar Noh: (x, 0)."""
    if geometry == "planar":
        r = np.asarray(snap["position"])[:, 0]
        return r, np.zeros_like(r)
    return polar(snap)


def mid_level(exact, t: float, centres: np.ndarray, prof: np.ndarray) -> float:
    """Density level that marks the shock.

    Half-way between the pre-shock density just ahead of the shock (1,
    1 + t/r_s = 4, (1 + t/r_s)^2 = 16) and the post-shock density as the run
    represents it: the peak of the binned profile over 0.5 r_s .. 2 r_s,
    capped at the exact 4 / 16 / 64 (the spherical run peaks well below 64,
    so the exact half-way level would not be crossed at all)."""
    rs = float(exact.shock_radius(t))
    pre = float(exact.evaluate(rs * (1 + 1e-12), t)["density"])
    near = (centres > 0.5 * rs) & (centres < 2.0 * rs) & np.isfinite(prof)
    post = min(float(np.max(prof[near])), exact.post_shock_density)
    return 0.5 * (pre + post)


def implosion(snap, exact, geometry: str, h: float) -> Dict[str, float]:
    """Shock, plateau, wall heating, L1 and symmetry of one Noh snapshot."""
    t = float(snap["time"])
    rs = float(exact.shock_radius(t))
    r, theta = radius(snap, geometry)
    rho = np.asarray(snap["density"])
    centres, prof = binned_median(r, rho, h, r_max=2.5 * rs)
    level = mid_level(exact, t, centres, prof)
    r_shock = outer_crossing(centres, prof, level)

    sel = (r > 0.3 * rs) & (r < 0.8 * rs)
    plateau = float(np.median(rho[sel]))
    out = {
        "time": t, "exact_shock_radius": rs, "shock_radius": r_shock,
        "shock_error_cells": (r_shock - rs) / h, "shock_error_abs": abs(r_shock - rs),
        "plateau": plateau, "plateau_particles": int(sel.sum()),
        "plateau_rel": plateau / exact.post_shock_density - 1.0,
    }
    out.update(wall_heating(r, snap, exact, plateau, h))
    inner = r < 2.0 * rs
    out["l1_density"] = l1_volume(snap, exact, r, inner)
    if geometry == "planar":  # the strip: x < 2 r_s, all of its cells across
        width = float(np.max(np.asarray(snap["position"])[:, 1]))
        out["l1_cells"] = l1_cells(snap, exact, h, 2.0 * rs, h * np.ceil(width / h),
                                   radial=False)[0]
    else:
        out["l1_cells"] = l1_cells(snap, exact, h, 2.0 * rs, 2.0 * rs,
                                   axisymmetric=geometry == "spherical", r_max=2.0 * rs)[0]
    if geometry != "planar":
        radii = sector_shock_radii(r, theta, rho, level, h, sectors=8)
        out["spread_cells"] = float((radii.max() - radii.min()) / h)
        out["sector_radii"] = radii
    return out


def wall_heating(r, snap, exact, plateau: float, h: float) -> Dict[str, float]:
    """Depth and width of the density deficit next to the origin (module doc)."""
    centres, prof = binned_median(r, np.asarray(snap["density"]), h,
                                  r_max=float(exact.shock_radius(snap["time"])))
    _, energy = binned_median(r, np.asarray(snap["specific_internal_energy"]), h,
                              r_max=h)
    reached = np.nonzero(np.isfinite(prof) & (prof >= WALL_LEVEL * plateau))[0]
    width = int(reached[0]) if reached.size else len(prof)
    return {
        "wall_density": float(prof[0]),
        "wall_depth": 1.0 - float(prof[0]) / plateau,
        "wall_width_cells": width,
        # the heating itself: internal energy next to the origin over the exact u0^2 / 2
        "wall_energy_excess": float(energy[0]) / exact.post_shock_energy - 1.0,
    }


def l1_volume(snap, exact, r, sel) -> float:
    """Volume-weighted L1(density) over the particles ``sel`` (module doc)."""
    vol = np.asarray(snap["volume"])[sel]
    err = np.abs(np.asarray(snap["density"])[sel]
                 - exact.evaluate(r[sel], float(snap["time"]))["density"])
    return float(np.sum(vol * err) / np.sum(vol))


def l1_cells(snap, exact, h: float, x_max: float, y_max: float,
             axisymmetric: bool = False, radial: bool = True,
             r_max: float = None) -> Tuple[float, int]:
    """L1 of the cell density over the cells of [0, x_max] x [0, y_max] (module doc).

    Cells of size h; cell density = mass of the particles in the cell / the cell's
    volume (h^2, or 2 pi y_c h^2 in axisymmetric geometry); the exact density is taken
    at the cell centre, at radius |x_c| (``radial``) or at x_c (planar Noh). With
    ``r_max`` only the cells whose centre lies at r < r_max count. The mean over the
    cells is volume-weighted (a plain mean over equal planar cells). Returns (L1,
    number of counted cells that hold no particle)."""
    pos = np.asarray(snap["position"])
    nx, ny = int(round(x_max / h)), int(round(y_max / h))
    inside = (pos[:, 0] >= 0.0) & (pos[:, 0] < nx * h) & (pos[:, 1] >= 0.0) & \
        (pos[:, 1] < ny * h)
    ix = np.floor(pos[inside, 0] / h).astype(np.int64)
    iy = np.floor(pos[inside, 1] / h).astype(np.int64)
    mass = np.zeros((nx, ny))
    np.add.at(mass, (ix, iy), np.asarray(snap["mass"])[inside])
    xc, yc = np.meshgrid((np.arange(nx) + 0.5) * h, (np.arange(ny) + 0.5) * h, indexing="ij")
    vol = h * h * (2.0 * np.pi * yc if axisymmetric else np.ones_like(yc))
    r = np.hypot(xc, yc) if radial else xc
    sel = np.ones_like(r, dtype=bool) if r_max is None else r < r_max
    rho_exact = exact.evaluate(r[sel], float(snap["time"]))["density"]
    err = np.abs(mass[sel] / vol[sel] - rho_exact)
    return float(np.sum(vol[sel] * err) / np.sum(vol[sel])), int(np.count_nonzero(mass[sel] == 0.0))


def box_edge_radius(theta) -> np.ndarray:
    """Distance from (0, 0) to the edge of the box [0, 1]^2 along angle theta."""
    theta = np.asarray(theta, dtype=float)
    return 1.0 / np.maximum(np.cos(theta), np.sin(theta))


def peer_box(snap, exact, h: float) -> Dict[str, float]:
    """The Athena++ comparison quantities over the box [0, 1]^2 at t = 2."""
    t = float(snap["time"])
    rs = float(exact.shock_radius(t))
    r, theta = polar(snap)
    pos = np.asarray(snap["position"])
    box = (pos[:, 0] < 1.0) & (pos[:, 1] < 1.0)
    rho = np.asarray(snap["density"])
    centres, prof = binned_median(r, rho, h, r_max=1.4)
    level = mid_level(exact, t, centres, prof)
    l1_cell, empty = l1_cells(snap, exact, h, 1.0, 1.0)
    radii = sector_shock_radii(r, theta, rho, level, h, sectors=8)
    # How far the free outer edge of the gas lies beyond the box, the least over 16
    # sectors (> 0: the box was full of gas from the seeded inflow region).
    edges = np.linspace(0.0, 0.5 * np.pi, 17)
    clear = min(float(np.max(r[(theta >= a) & (theta <= b)]
                             - box_edge_radius(theta[(theta >= a) & (theta <= b)])))
                for a, b in zip(edges, edges[1:]))
    # Split of the particle-density L1 over the box: the binned median profile against the
    # exact density (wall hole, plateau, shock position) and the particles' scatter about
    # their bin's median (the FLIP noise of the particle density).
    bins = np.minimum(np.floor(r / h).astype(np.int64), len(prof) - 1)
    vol = np.asarray(snap["volume"])[box]
    rho_exact = exact.evaluate(r[box], t)["density"]
    return {
        "l1_box_profile": float(np.sum(vol * np.abs(prof[bins][box] - rho_exact)) / vol.sum()),
        "l1_box_scatter": float(np.sum(vol * np.abs(rho[box] - prof[bins][box])) / vol.sum()),
        "l1_box": l1_volume(snap, exact, r, box),
        "l1_box_cells": l1_cell,
        "empty_cells": empty,
        "l1_core": l1_volume(snap, exact, r, r < 0.9 * rs),
        "shock_radius": outer_crossing(centres, prof, level),
        "centre_density": float(prof[0]),
        "spread_cells": float((radii.max() - radii.min()) / h),
        "box_volume": float(np.sum(np.asarray(snap["volume"])[box])),
        "edge_clearance": clear,
    }
