// Particle <-> grid transfer: locating particles and projecting mass and momentum to nodes.
#include <algorithm>
#include <cmath>
#include <sstream>

#include "core/errors.hpp"
#include "core/fail_together.hpp"
#include "shape/weights_lanes.hpp"
#include "sim/simulation.hpp"
#include "stages/fold_sides.hpp"
#include "stages/parallel.hpp"
#include "stages/spherical.hpp"
#include "stages/stages.hpp"
#include "stages/stencil.hpp"

namespace inchm {
namespace {

/// The shape cache's arrays of particle p, one direction, as the fold works on them.
struct CacheRow {
  std::int32_t* first;
  std::uint8_t* count;
  double *w, *dw, *wa;
};

/// Folds a stencil computed by the lane kernels into the cache entries it was stored in
/// (rare: only particles whose stencil reaches behind a fixed side), and says whether the
/// unfolded stencil reached past the ghost layers.
inline bool finish_stencil(const FoldSides& f, int cells, CacheRow r) {
  int first = *r.first, count = std::min<int>(*r.count, kMaxNodes1d);  // always <= 4; says so to the compiler
  const bool bad = first < -Grid::kGhost || first + std::max(count, 3) - 1 > cells + Grid::kGhost;
  const bool folds =
      (f.low && first < 0 && first + count > 0) || (f.high && first + count - 1 > f.last && f.last >= first);
  if (folds) {
    std::array<double, kMaxNodes1d> w, dw, wa;
    std::copy_n(r.w, kMaxNodes1d, w.begin());
    std::copy_n(r.dw, kMaxNodes1d, dw.begin());
    if (r.wa) std::copy_n(r.wa, kMaxNodes1d, wa.begin());
    fold_onto_faces(f, first, count, w, dw, r.wa ? &wa : nullptr);
    std::copy_n(w.begin(), kMaxNodes1d, r.w);
    std::copy_n(dw.begin(), kMaxNodes1d, r.dw);
    if (r.wa) std::copy_n(wa.begin(), kMaxNodes1d, r.wa);
    *r.first = first;
    *r.count = static_cast<std::uint8_t>(count);
  }
  return bad;
}

}  // namespace

namespace {

/// A distributed run: the box of node columns and rows each field's stencils cover on this
/// rank (padded to 3 nodes, as the walks pad them), in the whole grid's storage coordinates.
/// The stencils are not yet moved to their field's layer.
std::vector<NodeBox> touched_boxes(const Simulation& sim) {
  const Grid& g = sim.grid;
  const auto& sc = sim.shape;
  const auto& ps = sim.particles;
  const std::size_t n = ps.size();
  const bool layered = g.fields() > 1;
  std::vector<NodeBox> boxes(static_cast<std::size_t>(g.fields()));
#pragma omp parallel
  {
    std::vector<NodeBox> mine(boxes.size());
#pragma omp for schedule(static)
    for (std::size_t p = 0; p < n; ++p) {
      const int c0 = sc.first_i[p] + Grid::kGhost, r0 = sc.first_j[p] + Grid::kGhost;
      auto& box = mine[layered ? static_cast<std::size_t>(ps.field[p]) : 0];
      box = box.join({c0, c0 + std::max<int>(sc.count_i[p], 3) - 1, r0, r0 + std::max<int>(sc.count_j[p], 3) - 1});
    }
#pragma omp critical
    for (std::size_t f = 0; f < boxes.size(); ++f) boxes[f] = boxes[f].join(mine[f]);
  }
  return boxes;
}

/// Nodes a rank's window keeps beyond its need box, so that it moves only after its particles
/// have moved a few cells (each move reallocates and zeroes the window's node arrays).
constexpr int kWindowSlack = 8;

/// A distributed run: keep this rank's grid window around the nodes it needs this step (its
/// stencils and the halo margin), moving it when they leave it or when it has grown to more
/// than four times what they need (the blocks moved), and share the touched boxes with every
/// rank (grid/node_windows.hpp). Then the stencils move to their field's layer of the window.
void note_windows(Simulation& sim) {
  Grid& g = sim.grid;
  const std::vector<NodeBox> boxes = touched_boxes(sim);
  NodeBox reach;
  for (const auto& b : boxes) reach = reach.join(b);
  const int columns = g.whole_columns(), rows = g.whole_rows();
  const NodeBox need = reach.grown(NodeWindows::kMargin, columns, rows);
  if (!need.empty()) {
    const NodeBox w = g.window();
    const bool outside = w.meet(need).size() != need.size();
    const NodeBox wanted = need.grown(kWindowSlack, columns, rows);
    if (outside || w.size() > 4 * wanted.size()) g.set_window(wanted);
  }
  g.windows.update(g.communicator(), boxes, columns, rows, g.window());
  if (g.fields() > 1) {
    auto& first_j = sim.shape.first_j;
    const auto& field = sim.particles.field;
    const int stored_rows = g.rows();
#pragma omp parallel for schedule(static)
    for (std::size_t p = 0; p < first_j.size(); ++p) first_j[p] += field[p] * stored_rows;
  }
}

}  // namespace

void locate_particles(Simulation& sim) {
  if (sim.geometry.spherical()) return spherical::locate_particles(sim);
  auto& ps = sim.particles;
  auto& sc = sim.shape;
  const Grid& g = sim.grid;
  const std::size_t n = ps.size();
  const ShapeKind kind = sim.settings.shape;
  // Solids: free surfaces carry stress, so the node weights at domain edges must not cancel
  // (shape_functions.hpp); gas scenes keep the original arithmetic.
  const bool exact_edges = sim.settings.exact_edges;
  // Contact: a particle's stencil lives in its body's layer of the node arrays; adding
  // field * rows to the first row makes grid.index() land there (grid.hpp). A distributed run
  // adds it once its window is set (note_windows).
  const bool distributed = g.communicator().distributed();
  const bool fields = g.fields() > 1 && !distributed;
  const int rows = g.rows();
  // Solids only (their free and walled surfaces carry stress); gas scenes keep their bits.
  const FoldSides fold_x = exact_edges ? fold_sides(sim, 0) : FoldSides{};
  const FoldSides fold_y = exact_edges ? fold_sides(sim, 1) : FoldSides{};
  const bool radial = sim.geometry.axisymmetric() && kind == ShapeKind::Gimp;
  sc.resize(n, radial);
  // GIMP weights come from the lane kernels (weights_lanes.hpp: the scalar code's bits on every
  // SIMD target) a chunk at a time; folds, checks and the field offset follow per particle.
  constexpr std::size_t kChunk = 256;
  const std::size_t chunks = (n + kChunk - 1) / kChunk;
  long outside = -1;
#pragma omp parallel for schedule(static) reduction(max : outside)
  for (std::size_t c = 0; c < chunks; ++c) {
    const std::size_t p0 = c * kChunk, m = std::min(kChunk, n - p0), o0 = p0 * kMaxNodes1d;
    if (kind == ShapeKind::Gimp) {
      gimp_weights_lanes(&ps.x[p0], &ps.half_x[p0], m, g.x_min(), g.h(), exact_edges, &sc.first_i[p0], &sc.count_i[p0],
                         &sc.wx[o0], &sc.dwx[o0]);
      if (radial)
        radial_weights_lanes(&ps.y[p0], &ps.half_y[p0], m, g.y_min(), g.h(), &sc.first_j[p0], &sc.count_j[p0],
                             &sc.wy[o0], &sc.dwy[o0], &sc.wy_area[o0]);
      else
        gimp_weights_lanes(&ps.y[p0], &ps.half_y[p0], m, g.y_min(), g.h(), exact_edges, &sc.first_j[p0],
                           &sc.count_j[p0], &sc.wy[o0], &sc.dwy[o0]);
    }
    for (std::size_t p = p0; p < p0 + m; ++p) {
      const std::size_t o = p * kMaxNodes1d;
      if (kind != ShapeKind::Gimp) {  // point-value hats: scalar
        std::array<double, kMaxNodes1d> w, dw;
        int first = 0;
        int count = shape_weights_1d(kind, ps.x[p], ps.half_x[p], g.x_min(), g.h(), first, w, dw, exact_edges);
        sc.first_i[p] = first;
        sc.count_i[p] = static_cast<std::uint8_t>(count);
        for (int k = 0; k < kMaxNodes1d; ++k) sc.wx[o + k] = w[k], sc.dwx[o + k] = dw[k];
        count = shape_weights_1d(kind, ps.y[p], ps.half_y[p], g.y_min(), g.h(), first, w, dw, exact_edges);
        sc.first_j[p] = first;
        sc.count_j[p] = static_cast<std::uint8_t>(count);
        for (int k = 0; k < kMaxNodes1d; ++k) sc.wy[o + k] = w[k], sc.dwy[o + k] = dw[k];
      }
      const bool bad_x =
          finish_stencil(fold_x, g.cells_x(), {&sc.first_i[p], &sc.count_i[p], &sc.wx[o], &sc.dwx[o], nullptr});
      const bool bad_y =
          finish_stencil(fold_y, g.cells_y(),
                         {&sc.first_j[p], &sc.count_j[p], &sc.wy[o], &sc.dwy[o], radial ? &sc.wy_area[o] : nullptr});
      if (fields) sc.first_j[p] += ps.field[p] * rows;
      if (bad_x || bad_y || !std::isfinite(ps.x[p]) || !std::isfinite(ps.y[p]))
        outside = std::max(outside, static_cast<long>(p));
    }
  }
  fail_together(sim.comm(), outside >= 0, [&] { return left_the_grid(sim, static_cast<std::size_t>(outside)); });
  if (distributed) note_windows(sim);
}

void project_to_grid(Simulation& sim) {
  if (sim.geometry.spherical()) return spherical::project_to_grid(sim);
  auto& ps = sim.particles;
  Grid& g = sim.grid;
  scatter_to_nodes<3>(ps.size(), g, {g.mass.data(), g.velocity_x.data(), g.velocity_y.data()}, sim.scatter_buffer,
                      [&](std::size_t p, std::array<double*, 3>& out) {
                        const double m = ps.mass[p], mu = m * ps.u[p], mw = m * ps.w[p];
                        for_each_node<Walk::Padded>(g, sim.shape, p, [&](std::size_t i, double s, double, double) {
                          out[0][i] += s * m;
                          out[1][i] += s * mu;
                          out[2][i] += s * mw;
                        });
                      });
  node_velocities_from_momentum(g);
}

void node_velocities_from_momentum(Grid& g) {
  for_active_nodes(g, [&](std::size_t i) {
    if (g.mass[i] > 0.0) {
      g.velocity_x[i] /= g.mass[i];
      g.velocity_y[i] /= g.mass[i];
    } else {
      g.velocity_x[i] = g.velocity_y[i] = 0.0;
    }
  });
}

}  // namespace inchm
