// The volume-consistency audit. Each particle carries its own volume V_p = m_p / rho_p, and a
// consistent scheme keeps the volumes of the particles inside a grid cell summing to the cell's
// volume: fill = sum_{p in cell} V_p / V_cell ~ 1 in the bulk of the material, whatever the flow
// does to the density. Particle-scale noise scatters it cell by cell, so the audit takes the
// median over the interior cells (a cell with particles whose eight neighbours all have some, or
// lie beyond the grid's edge): free surfaces, cracks and a near-vacuum core are a minority of
// the cells and leave the median alone.
//
// Measured (median fill at the end of every quick-tier V&V run, 150 runs): 0.94 (Toro 5) to
// 1.13 (the closed box), Sedov's near-vacuum core included (1.000); the noisy box under pure FLIP
// 2.09; the standing wave on point linear hats 1.01 at t = 2, 1.62 at t = 4 and 4.14 at t = 8
// (GIMP: 1.000 at every output). The run stops when the median departs from its value at the
// first check by more than a factor 1 + run.volume_tolerance (default 0.5) either way.
#include "processes/volume_audit/volume_audit_process.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <span>
#include <sstream>

#include "core/errors.hpp"
#include "scene/scene.hpp"
#include "sim/simulation.hpp"

namespace inchm {
namespace {

using W = Placement::Where;

class VolumeAuditProcess final : public Process {
 public:
  explicit VolumeAuditProcess(const Simulation& sim)
      : tolerance_(sim.scene().run.real("volume_tolerance")),
        interval_(sim.scene().run.integer("volume_check_interval")) {}

  bool can_pause() const override { return true; }  // reads only

  std::vector<PlacedStage> stages(const Simulation&) override {
    return {{{"audit_volume",
              "volume audit: every run.volume_check_interval steps, the median over interior cells of the "
              "particles' volume per cell volume; exit 3 when it departs from its first value by more than "
              "run.volume_tolerance",
              [this](Simulation& s) { check(s); },
              {{"particles.position", "particles.volume"}, {}, {}}},
             {W::Before, {"choose_time_step"}}}};
  }

 private:
  void check(Simulation& sim) {
    // The first value is kept in the ledger (and so in restart dumps): a restart compares with it.
    double& reference = sim.ledger["volume_fill_start"];
    if (sim.step % interval_ != 0 && reference > 0.0) return;
    const double fill = median_fill(sim);
    if (!(fill > 0.0)) return;  // no interior cell (a lone particle layer): nothing to compare
    // Every rank finds the same median; one books it (the driver sums the ledger over ranks).
    if (sim.books_node_terms()) sim.ledger["volume_fill"] = fill;
    if (!(reference > 0.0)) {
      if (sim.books_node_terms()) reference = fill;
      return;
    }
    const double ratio = fill / reference;
    if (ratio <= 1.0 + tolerance_ && ratio * (1.0 + tolerance_) >= 1.0) return;
    std::ostringstream os;
    os << "instability: the particles' volumes no longer fill the space they occupy (a scheme that fails the "
          "patch test, e.g. numerics.shape = linear, or particle-scale noise growing): the median over "
       << interior_total_ << " interior cells of (particle volume in the cell / cell volume) is " << fill
       << ", against " << reference << " at the first check, beyond the factor 1 + " << tolerance_
       << " (run.volume_tolerance), at t = " << sim.time << " us, step " << sim.step << "; the fullest cell ("
       << worst_i_ << ", " << worst_j_ << ") at x = " << sim.grid.x_min() + (worst_i_ + 0.5) * sim.grid.h()
       << " cm, y = " << sim.grid.y_min() + (worst_j_ + 0.5) * sim.grid.h() << " cm holds " << worst_fill_
       << " x its volume";
    throw NumericalFailure(os.str());
  }

  /// A box of cells [i0, i1) x [j0, j1).
  struct CellBox {
    int i0 = 0, i1 = 0, j0 = 0, j1 = 0;
    bool empty() const { return i0 >= i1 || j0 >= j1; }
  };

  /// Median fill over the interior cells (0 when there is none). One serial pass over the
  /// particles: the sums' order is the store's, so the result is the same for any thread count.
  /// A distributed run: each rank sums the cells of its particles and the ring around them,
  /// adds the other ranks' partial sums there (complete_ring: particles live in the block of
  /// their cell, so that is a block edge's worth, more only where a stage moved particles
  /// across it before the end-of-step migration, e.g. splitting's children), counts the cells
  /// no lower rank also holds, and the median is selected across the ranks without gathering
  /// the fills (select_across_ranks).
  double median_fill(const Simulation& sim) {
    const Grid& g = sim.grid;
    const auto& ps = sim.particles;
    const int nx = g.cells_x(), ny = g.cells_y();
    const double h = g.h();
    const Geometry& geo = sim.geometry;
    auto cell_of = [&](std::size_t p, int& i, int& j) {
      double x = ps.x[p], y = ps.y[p];
      if (geo.spherical()) geo.logical(ps.x[p], ps.y[p], x, y);  // the logical cell (r, R0 theta)
      const double fi = std::floor((x - g.x_min()) / h), fj = std::floor((y - g.y_min()) / h);
      if (!(fi >= 0.0 && fi < nx && fj >= 0.0 && fj < ny)) return false;  // outside (leaving through an outflow)
      i = static_cast<int>(fi), j = static_cast<int>(fj);
      return true;
    };
    // This rank's cells, and the arrays over them and the ring of cells around them.
    CellBox mine{nx, 0, ny, 0};
    for (std::size_t p = 0; p < ps.size(); ++p) {
      int i = 0, j = 0;
      if (!cell_of(p, i, j)) continue;
      mine = {std::min(mine.i0, i), std::max(mine.i1, i + 1), std::min(mine.j0, j), std::max(mine.j1, j + 1)};
    }
    if (mine.empty()) mine = {};
    const CellBox ring{mine.i0 - 1, mine.i1 + 1, mine.j0 - 1, mine.j1 + 1};
    const int rows = ring.j1 - ring.j0;
    auto at = [&](int i, int j) {
      return static_cast<std::size_t>(i - ring.i0) * rows + static_cast<std::size_t>(j - ring.j0);
    };
    const std::size_t cells = static_cast<std::size_t>(ring.i1 - ring.i0) * static_cast<std::size_t>(rows);
    volume_.assign(cells, 0.0);
    count_.assign(cells, 0);
    for (std::size_t p = 0; p < ps.size(); ++p) {
      int i = 0, j = 0;
      if (!cell_of(p, i, j)) continue;
      volume_[at(i, j)] += ps.volume[p];
      ++count_[at(i, j)];
    }
    if (sim.comm().distributed()) complete_ring(sim.comm(), mine, ring, at);
    auto filled = [&](int i, int j) {
      if (i < 0 || i >= nx || j < 0 || j >= ny) return true;  // beyond the edge: not a free surface
      return count_[at(i, j)] > 0;
    };
    interior_.clear();
    worst_fill_ = 0.0;
    for (int i = mine.i0; i < mine.i1; ++i)
      for (int j = mine.j0; j < mine.j1; ++j) {
        if (count_[at(i, j)] == 0 || held_lower(sim.comm(), i, j)) continue;
        bool inside = true;
        for (int di = -1; di <= 1 && inside; ++di)
          for (int dj = -1; dj <= 1 && inside; ++dj) inside = filled(i + di, j + dj);
        if (!inside) continue;
        const double cell_volume = geo.spherical() ? geo.spherical_volume(g.x_min() + (i + 0.5) * h,
                                                                          g.y_min() + (j + 0.5) * h, 0.5 * h, 0.5 * h)
                                                   : h * h * geo.volume_weight(g.y_min() + (j + 0.5) * h);
        const double fill = volume_[at(i, j)] / cell_volume;
        interior_.push_back(fill);
        if (fill > worst_fill_) worst_fill_ = fill, worst_i_ = i, worst_j_ = j;
      }
    if (sim.comm().distributed()) return select_across_ranks(sim.comm());
    interior_total_ = static_cast<long>(interior_.size());
    if (interior_.empty()) return 0.0;
    const auto mid = interior_.begin() + static_cast<std::ptrdiff_t>(interior_.size() / 2);
    std::nth_element(interior_.begin(), mid, interior_.end());
    return *mid;
  }

  /// Every other rank's partial volumes and counts in this rank's cells and their ring, added
  /// in rank order: sums over every particle there.
  template <class At>
  void complete_ring(const Communicator& comm, const CellBox& mine, const CellBox& ring, At&& at) {
    const std::vector<std::int32_t> flat{mine.i0, mine.i1, mine.j0, mine.j1};
    const std::vector<std::int32_t> boxes = comm.all_gather(std::span<const std::int32_t>(flat));
    const auto ranks = static_cast<std::size_t>(comm.size());
    boxes_.resize(ranks);
    for (std::size_t q = 0; q < ranks; ++q)
      boxes_[q] = {boxes[4 * q], boxes[4 * q + 1], boxes[4 * q + 2], boxes[4 * q + 3]};
    auto meet = [](const CellBox& a, const CellBox& b) {
      return CellBox{std::max(a.i0, b.i0), std::min(a.i1, b.i1), std::max(a.j0, b.j0), std::min(a.j1, b.j1)};
    };
    auto grown = [](const CellBox& a) { return CellBox{a.i0 - 1, a.i1 + 1, a.j0 - 1, a.j1 + 1}; };
    auto others = [&](auto&& each) {
      for (std::size_t q = 0; q < ranks; ++q)
        if (static_cast<int>(q) != comm.rank() && !boxes_[q].empty() && !mine.empty()) each(q);
    };
    // To rank q: (volume, count) of my cells in its cells and their ring, cell by cell.
    std::vector<std::vector<double>> send(ranks);
    others([&](std::size_t q) {
      const CellBox shared = meet(mine, grown(boxes_[q]));
      for (int i = shared.i0; i < shared.i1; ++i)
        for (int j = shared.j0; j < shared.j1; ++j)
          send[q].insert(send[q].end(), {volume_[at(i, j)], count_[at(i, j)]});
    });
    const std::vector<double> got = comm.exchange(send);
    std::size_t k = 0;
    others([&](std::size_t q) {
      const CellBox shared = meet(boxes_[q], ring);
      for (int i = shared.i0; i < shared.i1; ++i)
        for (int j = shared.j0; j < shared.j1; ++j) {
          volume_[at(i, j)] += got[k++];
          count_[at(i, j)] += got[k++];
        }
    });
  }

  /// A distributed run: whether a lower rank's cells also hold cell (i, j) (it counts the cell).
  bool held_lower(const Communicator& comm, int i, int j) const {
    if (!comm.distributed()) return false;
    for (int q = 0; q < comm.rank(); ++q) {
      const CellBox& b = boxes_[static_cast<std::size_t>(q)];
      if (i >= b.i0 && i < b.i1 && j >= b.j0 && j < b.j1) return true;
    }
    return false;
  }

  /// The median of every rank's interior fills, exactly the value a sort of all of them would
  /// give (the element at index total / 2): positive doubles order as their bit patterns, which
  /// are selected a byte at a time from the top, each round one sum of 256 counts over the ranks.
  /// The fullest cell is the fullest rank's (ties to the lowest rank).
  double select_across_ranks(const Communicator& comm) {
    interior_total_ = comm.sum(static_cast<long>(interior_.size()));
    std::vector<double> worst{worst_fill_, static_cast<double>(worst_i_), static_cast<double>(worst_j_)};
    const std::vector<double> all = comm.all_gather(std::span<const double>(worst));
    for (std::size_t k = 0; k + 2 < all.size(); k += 3)
      if (all[k] > worst_fill_)
        worst_fill_ = all[k], worst_i_ = static_cast<int>(all[k + 1]), worst_j_ = static_cast<int>(all[k + 2]);
    if (interior_total_ == 0) return 0.0;
    long rank_in = interior_total_ / 2;  // the index sought among the candidates left
    std::uint64_t prefix = 0;
    std::array<long, 256> counts;
    for (int shift = 56; shift >= 0; shift -= 8) {
      counts.fill(0);
      for (const double v : interior_) {
        const auto bits = std::bit_cast<std::uint64_t>(v);
        if (shift < 56 && (bits >> (shift + 8)) != prefix) continue;
        ++counts[(bits >> shift) & 0xffu];
      }
      comm.sum(std::span<long>(counts));
      std::uint64_t byte = 0;
      while (rank_in >= counts[byte]) rank_in -= counts[byte++];
      prefix = (prefix << 8) | byte;
    }
    return std::bit_cast<double>(prefix);
  }

  double tolerance_;
  long long interval_;
  std::vector<double> volume_, interior_;  // kept from check to check: no allocation once sized
  std::vector<double> count_;              // particles per cell of this rank's cells and their ring
  long interior_total_ = 0;                // interior cells over every rank
  std::vector<CellBox> boxes_;             // a distributed run: every rank's cells
  double worst_fill_ = 0.0;
  int worst_i_ = 0, worst_j_ = 0;
};

}  // namespace

ProcessSpec volume_audit_process() {
  return {
      "volume_audit",
      "run.volume_check: the particles' volumes must keep filling the cells they occupy (exit 3 otherwise)",
      {{"volume_fill", "1",
        "median over interior cells of the particles' volume per cell volume at the last volume audit (~1 "
        "in a consistent scheme)",
        Budget::None, 0, false, "volume_audit"},
       {"volume_fill_start", "1", "volume_fill at the first volume audit, the value the later ones are compared with",
        Budget::None, 0, false, "volume_audit"}},
      [](const scene::Scene& s) { return s.run.flag("volume_check"); },
      [](Simulation& sim) -> std::unique_ptr<Process> { return std::make_unique<VolumeAuditProcess>(sim); }};
}

}  // namespace inchm
