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
#include <cmath>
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
       << interior_.size() << " interior cells of (particle volume in the cell / cell volume) is " << fill
       << ", against " << reference << " at the first check, beyond the factor 1 + " << tolerance_
       << " (run.volume_tolerance), at t = " << sim.time << " us, step " << sim.step << "; the fullest cell ("
       << worst_i_ << ", " << worst_j_ << ") at x = " << sim.grid.x_min() + (worst_i_ + 0.5) * sim.grid.h()
       << " cm, y = " << sim.grid.y_min() + (worst_j_ + 0.5) * sim.grid.h() << " cm holds " << worst_fill_
       << " x its volume";
    throw NumericalFailure(os.str());
  }

  /// Median fill over the interior cells (0 when there is none). One serial pass over the
  /// particles: the sums' order is the store's, so the result is the same for any thread count.
  double median_fill(const Simulation& sim) {
    const Grid& g = sim.grid;
    const auto& ps = sim.particles;
    const int nx = g.cells_x(), ny = g.cells_y();
    const std::size_t cells = static_cast<std::size_t>(nx) * static_cast<std::size_t>(ny);
    volume_.assign(cells, 0.0);
    count_.assign(cells, 0);
    const double h = g.h();
    for (std::size_t p = 0; p < ps.size(); ++p) {
      const double fi = std::floor((ps.x[p] - g.x_min()) / h), fj = std::floor((ps.y[p] - g.y_min()) / h);
      if (!(fi >= 0.0 && fi < nx && fj >= 0.0 && fj < ny)) continue;  // outside (leaving through an outflow)
      const std::size_t c = static_cast<std::size_t>(fi) * ny + static_cast<std::size_t>(fj);
      volume_[c] += ps.volume[p];
      ++count_[c];
    }
    sim.comm().sum(std::span<double>(volume_));  // the whole grid's cells on every rank
    sim.comm().sum(std::span<double>(count_));
    auto filled = [&](int i, int j) {
      if (i < 0 || i >= nx || j < 0 || j >= ny) return true;  // beyond the edge: not a free surface
      return count_[static_cast<std::size_t>(i) * ny + j] > 0;
    };
    interior_.clear();
    worst_fill_ = 0.0;
    for (int i = 0; i < nx; ++i)
      for (int j = 0; j < ny; ++j) {
        const std::size_t c = static_cast<std::size_t>(i) * ny + j;
        if (count_[c] == 0) continue;
        bool inside = true;
        for (int di = -1; di <= 1 && inside; ++di)
          for (int dj = -1; dj <= 1 && inside; ++dj) inside = filled(i + di, j + dj);
        if (!inside) continue;
        const double cell_volume = h * h * sim.geometry.volume_weight(g.y_min() + (j + 0.5) * h);
        const double fill = volume_[c] / cell_volume;
        interior_.push_back(fill);
        if (fill > worst_fill_) worst_fill_ = fill, worst_i_ = i, worst_j_ = j;
      }
    if (interior_.empty()) return 0.0;
    const auto mid = interior_.begin() + static_cast<std::ptrdiff_t>(interior_.size() / 2);
    std::nth_element(interior_.begin(), mid, interior_.end());
    return *mid;
  }

  double tolerance_;
  long long interval_;
  std::vector<double> volume_, interior_;  // kept from check to check: no allocation once sized
  std::vector<double> count_;              // particles per cell (a double: summed over ranks with the volumes)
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
