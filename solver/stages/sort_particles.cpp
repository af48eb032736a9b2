// Locality: the particles reordered by the cell they sit in (numerics.sort_interval), so that
// neighbours in memory share nodes and the gathers and scatters of a block of particles hit
// the same cache lines.
#include <algorithm>

#include "sim/simulation.hpp"
#include "stages/stages.hpp"

namespace inchm {
namespace {

/// Row-major cell index of a centre, per velocity field (a field is a layer of its own). Row-
/// major, as the seeded lattice is: on a fresh layout the sort changes nothing measurable (Noh
/// 480^2, 922 k particles: 10.65 against 10.69 M particle-steps/s), while strips of 4 cell rows
/// walked column by column were 4 % slower.
/// The cells a sort key counts: those of the grid window (grid.hpp), the whole grid on one
/// rank. A distributed rank's particles all sit in its window.
struct KeyCells {
  int i0, j0;
  std::size_t nx, ny;
};

KeyCells key_cells(const Grid& g) {
  const NodeBox& w = g.window();
  const int i0 = std::clamp(w.c0 - Grid::kGhost, 0, g.cells_x() - 1),
            i1 = std::clamp(w.c1 - Grid::kGhost, 1, g.cells_x());
  const int j0 = std::clamp(w.r0 - Grid::kGhost, 0, g.cells_y() - 1),
            j1 = std::clamp(w.r1 - Grid::kGhost, 1, g.cells_y());
  return {i0, j0, static_cast<std::size_t>(std::max(i1 - i0, 1)), static_cast<std::size_t>(std::max(j1 - j0, 1))};
}

std::size_t cell_key(const Grid& g, const KeyCells& k, double x, double y, int field) {
  auto cell = [](double f, std::size_t n) {  // clamped: a centre on or past the edge (or NaN) goes to an end
    if (!(f > 0.0)) return std::size_t{0};
    return std::min(static_cast<std::size_t>(f), n - 1);
  };
  const std::size_t i = cell((x - g.x_min()) / g.h() - k.i0, k.nx), j = cell((y - g.y_min()) / g.h() - k.j0, k.ny);
  return (static_cast<std::size_t>(field) * k.ny + j) * k.nx + i;
}

}  // namespace

void sort_particles(Simulation& sim) {
  const long every = sim.settings.sort_interval;
  if (every <= 0 || sim.step % every != 0) return;  // the first step too: an initial state may come in any order
  auto& ps = sim.particles;
  const Grid& g = sim.grid;
  auto& s = sim.sort_scratch;
  const std::size_t n = ps.size();
  const KeyCells cells = key_cells(g);
  const std::size_t keys = static_cast<std::size_t>(g.fields()) * cells.nx * cells.ny;
  s.key.resize(n);
  bool sorted = true;
  for (std::size_t p = 0; p < n; ++p) {
    s.key[p] = cell_key(g, cells, ps.x[p], ps.y[p], ps.has_fields ? ps.field[p] : 0);
    sorted = sorted && (p == 0 || s.key[p - 1] <= s.key[p]);
  }
  if (sorted) return;  // in order already (a layout that has not moved much): nothing to do
  // Counting sort, stable: particles of a cell keep their order, so the result depends only on
  // the order before and the positions (reproducible for any thread count).
  s.start.assign(keys + 1, 0);
  for (std::size_t p = 0; p < n; ++p) ++s.start[s.key[p] + 1];
  for (std::size_t k = 0; k < keys; ++k) s.start[k + 1] += s.start[k];
  s.order.resize(n);
  for (std::size_t p = 0; p < n; ++p) s.order[s.start[s.key[p]]++] = static_cast<std::uint32_t>(p);
  ps.permute(s.order, s.reals, s.ints);
  sim.index_materials();
}

}  // namespace inchm
