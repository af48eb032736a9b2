"""The exact first-arrival distance around one axis-aligned rectangular obstacle, from a point
source in the plane: the shortest path that does not enter the obstacle's interior, found on
the visibility graph of the source and the obstacle's corners (a shortest path around convex
polygons bends only at their corners). Used by test_lighting.py."""

from __future__ import annotations

import heapq

import numpy as np


def _blocked(ax, ay, bx, by, box, eps=1e-12):
    """Whether the segments (a, b) (arrays) pass through the open rectangle box = (x0, x1, y0, y1)."""
    x0, x1, y0, y1 = box
    ax, ay, bx, by = (np.asarray(v, float) for v in (ax, ay, bx, by))
    dx, dy = bx - ax, by - ay
    lo, hi = np.zeros_like(ax), np.ones_like(ax)
    blocked = np.ones_like(ax, dtype=bool)
    for p, q in ((-dx, ax - (x0 + eps)), (dx, (x1 - eps) - ax), (-dy, ay - (y0 + eps)), (dy, (y1 - eps) - ay)):
        parallel = np.abs(p) < 1e-300
        blocked &= ~(parallel & (q < 0))
        with np.errstate(divide="ignore", invalid="ignore"):
            r = np.where(parallel, 0.0, q / np.where(parallel, 1.0, p))
        lo = np.where(~parallel & (p < 0), np.maximum(lo, r), lo)
        hi = np.where(~parallel & (p > 0), np.minimum(hi, r), hi)
    return blocked & (lo < hi)


def geodesic_distance(source, box, x, y, domain=None):
    """Distances from `source` (x, y) to the points (x, y) around the rectangle `box`, within the
    rectangle `domain` (x0, x1, y0, y1) if given: a corner of the box outside it is no way round
    (a box reaching past the domain's edge stands on that edge)."""
    x0, x1, y0, y1 = box
    corners = [(x0, y0), (x1, y0), (x0, y1), (x1, y1)]
    if domain is not None:
        corners = [(cx, cy) for cx, cy in corners
                   if domain[0] <= cx <= domain[1] and domain[2] <= cy <= domain[3]]
    nodes = [tuple(source)] + corners
    n = len(nodes)
    dist = [np.inf] * n
    dist[0] = 0.0
    heap = [(0.0, 0)]
    while heap:  # Dijkstra on the visibility graph of the source and the corners
        d, i = heapq.heappop(heap)
        if d > dist[i]:
            continue
        for j in range(n):
            if j == i or _blocked(*nodes[i], *nodes[j], box):
                continue
            nd = d + float(np.hypot(nodes[i][0] - nodes[j][0], nodes[i][1] - nodes[j][1]))
            if nd < dist[j]:
                dist[j] = nd
                heapq.heappush(heap, (nd, j))
    x, y = np.asarray(x, float), np.asarray(y, float)
    best = np.full(x.shape, np.inf)
    for (nx, ny), d in zip(nodes, dist):
        if not np.isfinite(d):
            continue
        seen = ~_blocked(np.full(x.shape, nx), np.full(x.shape, ny), x, y, box)
        best = np.where(seen, np.minimum(best, d + np.hypot(x - nx, y - ny)), best)
    return best
