#include "sim/decomposition.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <span>
#include <string>

#include "core/errors.hpp"
#include "sim/simulation.hpp"

namespace inchm {
namespace {

int cell_of(double v, double lo, double h, int cells) {
  const double c = std::floor((v - lo) / h);
  if (!(c >= 0.0)) return 0;  // below the grid, or NaN (a failing run: any owner will do)
  return c >= cells ? cells - 1 : static_cast<int>(c);
}

/// The block of cell index c under `cuts` (cuts[0] = 0 <= c < cuts.back()).
int block_of(const std::vector<int>& cuts, int c) {
  const auto at = std::upper_bound(cuts.begin(), cuts.end(), c);
  const int b = static_cast<int>(at - cuts.begin()) - 1;
  return std::clamp(b, 0, static_cast<int>(cuts.size()) - 2);
}

/// `parts` cuts of a histogram into runs of about equal sums, each at least one bin wide
/// where the bins allow.
std::vector<int> even_cuts(const std::vector<double>& counts, int parts) {
  const int bins = static_cast<int>(counts.size());
  std::vector<int> cuts{0};
  const double total = std::accumulate(counts.begin(), counts.end(), 0.0);
  double run = 0.0;
  int b = 0;
  for (int k = 1; k < parts; ++k) {
    const double target = total * k / parts;
    while (b < bins && run + counts[static_cast<std::size_t>(b)] <= target)
      run += counts[static_cast<std::size_t>(b++)];
    // Cut at b or b + 1, whichever lands nearer the target.
    if (b < bins && target - run > run + counts[static_cast<std::size_t>(b)] - target)
      run += counts[static_cast<std::size_t>(b++)];
    b = std::clamp(b, cuts.back() + 1, bins - (parts - k));  // every block keeps a column
    cuts.push_back(b);
    run = 0.0;
    for (int c = 0; c < b; ++c) run += counts[static_cast<std::size_t>(c)];
  }
  cuts.push_back(bins);
  return cuts;
}

}  // namespace

int Decomposition::owner(const Simulation& sim, double x, double y) const {
  const Grid& g = sim.grid;
  const int bx = block_of(x_cuts, cell_of(x, g.x_min(), g.h(), g.cells_x()));
  const int by = block_of(y_cuts, cell_of(y, g.y_min(), g.h(), g.cells_y()));
  return bx + px * by;
}

double Decomposition::imbalance(const std::vector<long>& counts) {
  if (counts.empty()) return 1.0;
  const double total = static_cast<double>(std::accumulate(counts.begin(), counts.end(), 0L));
  const double most = static_cast<double>(*std::max_element(counts.begin(), counts.end()));
  return total > 0.0 ? most * static_cast<double>(counts.size()) / total : 1.0;
}

namespace {

/// Blocks for `ranks` ranks cut where the particle counts per cell column and per cell row
/// (summed over every rank already) split evenly.
Decomposition blocks_from_counts(const Grid& g, int ranks, const std::vector<double>& columns,
                                 const std::vector<double>& rows) {
  Decomposition d;
  // px x py = ranks with the blocks closest to square (in cells).
  double best = 1e300;
  for (int px = 1; px <= ranks; ++px) {
    if (ranks % px != 0) continue;
    const int py = ranks / px;
    if (px > g.cells_x() || py > g.cells_y()) continue;
    const double shape =
        std::abs(std::log((static_cast<double>(g.cells_x()) / px) / (static_cast<double>(g.cells_y()) / py)));
    if (shape < best) best = shape, d.px = px, d.py = py;
  }
  if (d.px * d.py != ranks)
    throw InputError(SourceLocation{"command line", 0, 0},
                     std::to_string(ranks) + " MPI ranks cannot share a grid of " + std::to_string(g.cells_x()) +
                         " x " + std::to_string(g.cells_y()) +
                         " cells: every block needs a cell column and row; use fewer ranks");
  d.x_cuts = even_cuts(columns, d.px);
  d.y_cuts = even_cuts(rows, d.py);
  return d;
}

}  // namespace

/// Particles per cell column and per cell row, of the positions `each_position` visits.
void count_cells(const Grid& g, const PositionWalk& each_position, std::vector<double>& columns,
                 std::vector<double>& rows) {
  columns.assign(static_cast<std::size_t>(g.cells_x()), 0.0);
  rows.assign(static_cast<std::size_t>(g.cells_y()), 0.0);
  each_position([&](double x, double y) {
    columns[static_cast<std::size_t>(cell_of(x, g.x_min(), g.h(), g.cells_x()))] += 1.0;
    rows[static_cast<std::size_t>(cell_of(y, g.y_min(), g.h(), g.cells_y()))] += 1.0;
  });
}

Decomposition balanced_blocks(const Simulation& sim, int ranks) {
  const auto& ps = sim.particles;
  std::vector<double> columns, rows;
  count_cells(
      sim.grid,
      [&](const std::function<void(double, double)>& visit) {
        for (std::size_t p = 0; p < ps.size(); ++p) visit(ps.x[p], ps.y[p]);
      },
      columns, rows);
  sim.comm().sum(std::span<double>(columns));
  sim.comm().sum(std::span<double>(rows));
  return blocks_from_counts(sim.grid, ranks, columns, rows);
}

Decomposition blocks_for_positions(const Simulation& sim, int ranks, const PositionWalk& each_position) {
  std::vector<double> columns, rows;
  count_cells(sim.grid, each_position, columns, rows);
  return blocks_from_counts(sim.grid, ranks, columns, rows);
}

void keep_own_particles(Simulation& sim, const Decomposition& blocks, int rank) {
  auto& ps = sim.particles;
  std::vector<std::uint8_t> keep(ps.size());
  for (std::size_t p = 0; p < ps.size(); ++p) keep[p] = blocks.owner(sim, ps.x[p], ps.y[p]) == rank;
  ps.compact(keep);
  sim.index_materials();
}

long migrate_particles(Simulation& sim, const Decomposition& blocks) {
  const Communicator& comm = sim.comm();
  if (!comm.distributed()) return 0;
  auto& ps = sim.particles;
  const std::size_t n = ps.size();
  const auto ranks = static_cast<std::size_t>(comm.size());
  std::vector<std::uint8_t> keep(n, 1);
  std::vector<std::vector<std::size_t>> leaving(ranks);
  for (std::size_t p = 0; p < n; ++p) {
    const int r = blocks.owner(sim, ps.x[p], ps.y[p]);
    if (r == comm.rank()) continue;
    keep[p] = 0;
    leaving[static_cast<std::size_t>(r)].push_back(p);
  }
  // Every field of a leaving particle, in the store's field order (the same on every rank: the
  // same scene allocates the same fields).
  std::vector<std::vector<double>> reals(ranks);
  std::vector<std::vector<std::int32_t>> ints(ranks);
  std::size_t real_fields = 0;
  ps.for_each_real_field([&](std::vector<double>&) { ++real_fields; });
  const std::size_t int_fields = ps.has_fields ? 3 : 2;
  long sent = 0;
  for (std::size_t r = 0; r < ranks; ++r) {
    sent += static_cast<long>(leaving[r].size());
    reals[r].reserve(leaving[r].size() * real_fields);
    for (std::size_t p : leaving[r]) {
      ps.for_each_real_field([&](std::vector<double>& f) { reals[r].push_back(f[p]); });
      ints[r].push_back(ps.material[p]);
      ints[r].push_back(ps.id[p]);
      if (ps.has_fields) ints[r].push_back(ps.field[p]);
    }
  }
  const std::vector<double> got_reals = comm.exchange(reals);
  const std::vector<std::int32_t> got_ints = comm.exchange(ints);
  if (sent > 0) ps.compact(keep);
  const std::size_t arrived = real_fields ? got_reals.size() / real_fields : 0;
  const std::size_t stay = ps.size();
  if (arrived > 0) {
    std::size_t k = 0;
    ps.for_each_real_field([&](std::vector<double>& f) {
      f.resize(stay + arrived);
      for (std::size_t a = 0; a < arrived; ++a) f[stay + a] = got_reals[a * real_fields + k];
      ++k;
    });
    ps.material.resize(stay + arrived);
    ps.id.resize(stay + arrived);
    if (ps.has_fields) ps.field.resize(stay + arrived);
    for (std::size_t a = 0; a < arrived; ++a) {
      ps.material[stay + a] = got_ints[a * int_fields];
      ps.id[stay + a] = got_ints[a * int_fields + 1];
      if (ps.has_fields) ps.field[stay + a] = got_ints[a * int_fields + 2];
    }
  }
  if (sent > 0 || arrived > 0) sim.index_materials();
  return sent;
}

std::vector<long> particle_counts(const Simulation& sim) {
  const auto counts =
      sim.comm().all_gather(std::span<const double>(std::vector<double>{static_cast<double>(sim.particles.size())}));
  return {counts.begin(), counts.end()};
}

}  // namespace inchm
