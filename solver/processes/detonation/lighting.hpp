#pragma once
/// @file lighting.hpp
/// @brief Lighting times of a programmed burn around inert obstacles (M17): the first arrival of
/// a front that runs at D through the explosive only (Huygens' construction), by the fast
/// marching method on the nodes of the grid.
///
/// The eikonal |grad T| = 1 / D is solved on the nodes that touch an explosive cell (a cell
/// holding an explosive particle's centre), first-order upwind (Sethian's fast marching: each
/// node accepted in order of its time, its neighbours updated from the accepted ones). Nodes
/// within two cells of an initiation point or segment start at their exact straight-line time.
/// A particle's lighting time is the bilinear interpolation of its cell's four nodes, or, where
/// some of them are off the explosive, the earliest of T_node + |x - x_node| / D over those on
/// it. Error O(h) against the geodesic distance (verification/detonation/test_lighting.py);
/// an inert layer must be at least two cells thick to stop the front (a node touching explosive
/// cells on both sides passes it).

#include <cstddef>
#include <vector>

namespace inchm {

/// The grid the times are marched on: nodes (i, j), i = 0..nx, j = 0..ny, at x0 + i h, y0 + j h.
struct LightingGrid {
  double x0 = 0, y0 = 0, h = 1;
  std::size_t nx = 1, ny = 1;  ///< cells
};

/// Node times [us] (row-major, (nx + 1) (ny + 1); +inf where the front never arrives) of a front
/// at `speed` started at `start` from the points and segments (flat lists as in
/// distance_to_initiation), through the cells flagged in `explosive_cell` (nx ny, row-major).
std::vector<double> march_lighting_times(const LightingGrid& g, const std::vector<unsigned char>& explosive_cell,
                                         const std::vector<double>& points, const std::vector<double>& segments,
                                         double speed, double start);

/// A particle's lighting time at (x, y) from the node times (see above); +inf where none of its
/// cell's nodes is reached.
double lighting_time_at(const LightingGrid& g, const std::vector<double>& node_times, double x, double y, double speed);

}  // namespace inchm
