#pragma once
/// @file stencil.hpp
/// @brief Visit the nodes that touch particle p with their weight and gradient.

#include "grid/grid.hpp"
#include "shape/shape_functions.hpp"

namespace inchm {

/// f(node, S_ip, dS_ip/dx, dS_ip/dy) for every node of particle p's stencil.
/// Fast path: nearly every particle touches at most 3 x 3 nodes; a fixed-size loop over zero-
/// padded weights (the cache stores zeros past each count, and the grid keeps enough ghost
/// layers for the padded index) lets the compiler unroll it.
template <class F>
inline void for_each_node(const Grid& grid, const ShapeCache& sc, std::size_t p, F&& f) {
  const std::size_t o = p * kMaxNodes1d;
  const int i0 = sc.first_i[p], j0 = sc.first_j[p];
  const int ni = sc.count_i[p], nj = sc.count_j[p];
  if (ni <= 3 && nj <= 3) {
    for (int b = 0; b < 3; ++b) {
      const double wy = sc.wy[o + b], dwy = sc.dwy[o + b];
      const std::size_t row = grid.index(i0, j0 + b);
      for (int a = 0; a < 3; ++a) {
        const double wx = sc.wx[o + a], dwx = sc.dwx[o + a];
        f(row + a, wx * wy, dwx * wy, wx * dwy);
      }
    }
    return;
  }
  for (int b = 0; b < nj; ++b) {
    const double wy = sc.wy[o + b], dwy = sc.dwy[o + b];
    const std::size_t row = grid.index(i0, j0 + b);
    for (int a = 0; a < ni; ++a) {
      const double wx = sc.wx[o + a], dwx = sc.dwx[o + a];
      f(row + a, wx * wy, dwx * wy, wx * dwy);
    }
  }
}

/// f(node, S_ip, dS/dx, dS/dy, A_ip): A_ip the area-averaged weight, for hoop terms (= S_ip when planar).
template <class F>
inline void for_each_node_hoop(const Grid& grid, const ShapeCache& sc, std::size_t p, F&& f) {
  const std::size_t o = p * kMaxNodes1d;
  const int i0 = sc.first_i[p], j0 = sc.first_j[p];
  const int ni = sc.count_i[p], nj = sc.count_j[p];
  if (ni <= 3 && nj <= 3) {  // fast path, as in for_each_node
    for (int b = 0; b < 3; ++b) {
      const double wy = sc.wy[o + b], dwy = sc.dwy[o + b], wa = sc.wy_area[o + b];
      const std::size_t row = grid.index(i0, j0 + b);
      for (int a = 0; a < 3; ++a) {
        const double wx = sc.wx[o + a], dwx = sc.dwx[o + a];
        f(row + a, wx * wy, dwx * wy, wx * dwy, wx * wa);
      }
    }
    return;
  }
  for (int b = 0; b < nj; ++b) {
    const double wy = sc.wy[o + b], dwy = sc.dwy[o + b], wa = sc.wy_area[o + b];
    const std::size_t row = grid.index(i0, j0 + b);
    for (int a = 0; a < ni; ++a) {
      const double wx = sc.wx[o + a], dwx = sc.dwx[o + a];
      f(row + a, wx * wy, dwx * wy, wx * dwy, wx * wa);
    }
  }
}

}  // namespace inchm
