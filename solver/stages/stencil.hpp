#pragma once
/// @file stencil.hpp
/// @brief Visit the nodes that touch particle p with their weight and gradient.

#include "grid/grid.hpp"
#include "shape/shape_functions.hpp"

namespace inchm {

/// How a stage walks a stencil. Both give the same sums (the padding adds exact zeros);
/// which is faster was measured per use on the Taylor bar (interleaved runs, one thread):
/// gathers gain from the exact counts (fewer node reads and multiplications), scatters lose
/// (the 4-way dispatch on the counts mispredicts for about every other particle, and the
/// padded block's stores are straight-line code): projection 25 -> 34 ns per particle with
/// exact counts.
enum class Walk { Exact, Padded };

namespace detail {

/// g(node, a, b) for the nodes (first_i + a, first_j + b), a < ni, b < nj, row by row.
template <int NI, int NJ, class G>
inline void visit_rows(const Grid& grid, const ShapeWeights& c, int ni, int nj, G&& g) {
  const int na = NI > 0 ? NI : ni, nb = NJ > 0 ? NJ : nj;
  for (int b = 0; b < nb; ++b) {
    const std::size_t row = grid.index(c.first_i, c.first_j + b);
    for (int a = 0; a < na; ++a) g(row + a, a, b);
  }
}

/// The stencil's nodes with compile-time trip counts for the usual sizes. A GIMP domain of at
/// most one cell's width touches 2 or 3 nodes per direction, about half the particles each once
/// they move off their start positions (measured on the Taylor bar: 2.5 per direction on
/// average); visiting the 3 x 3 zero-padded block for all of them did 44 % more node work.
/// The sums are those of the padded loop (its extra terms are exact zeros).
template <class G>
inline void visit_stencil(const Grid& grid, const ShapeWeights& c, G&& g) {
  const int ni = c.count_i, nj = c.count_j;
  if (ni == 3 && nj == 3) return visit_rows<3, 3>(grid, c, ni, nj, g);
  if (ni == 2 && nj == 3) return visit_rows<2, 3>(grid, c, ni, nj, g);
  if (ni == 3 && nj == 2) return visit_rows<3, 2>(grid, c, ni, nj, g);
  if (ni == 2 && nj == 2) return visit_rows<2, 2>(grid, c, ni, nj, g);
  visit_rows<0, 0>(grid, c, ni, nj, g);  // folded at a face (1) or a stretched domain (4)
}

/// The zero-padded 3 x 3 block for every stencil that fits in it (the cache stores zeros past
/// each count, and the grid keeps enough ghost layers for the padded index): straight-line code
/// with no dispatch on the counts.
template <class G>
inline void visit_padded(const Grid& grid, const ShapeWeights& c, G&& g) {
  const int ni = c.count_i, nj = c.count_j;
  if (ni <= 3 && nj <= 3) return visit_rows<3, 3>(grid, c, 3, 3, g);
  visit_rows<0, 0>(grid, c, ni, nj, g);
}

/// g(node, a, b) over particle p's stencil, walked the W way.
template <Walk W, class G>
inline void walk(const Grid& grid, const ShapeWeights& c, G&& g) {
  if constexpr (W == Walk::Exact) visit_stencil(grid, c, g);
  else visit_padded(grid, c, g);
}

}  // namespace detail

/// f(node, S_ip, dS_ip/dx, dS_ip/dy) for every node of particle p's stencil.
template <Walk W = Walk::Exact, class F>
inline void for_each_node(const Grid& grid, const ShapeCache& sc, std::size_t p, F&& f) {
  const ShapeWeights c = weights_of(sc, p);
  detail::walk<W>(
      grid, c, [&](std::size_t i, int a, int b) { f(i, c.wx[a] * c.wy[b], c.dwx[a] * c.wy[b], c.wx[a] * c.dwy[b]); });
}

/// f(node, S_ip, dS/dx, dS/dy, A_ip): A_ip the area-averaged weight, for hoop terms (= S_ip when planar).
template <Walk W = Walk::Exact, class F>
inline void for_each_node_hoop(const Grid& grid, const ShapeCache& sc, std::size_t p, F&& f) {
  const ShapeWeights c = weights_of(sc, p);
  detail::walk<W>(grid, c, [&](std::size_t i, int a, int b) {
    f(i, c.wx[a] * c.wy[b], c.dwx[a] * c.wy[b], c.wx[a] * c.dwy[b], c.wx[a] * c.wy_area[b]);
  });
}

}  // namespace inchm
