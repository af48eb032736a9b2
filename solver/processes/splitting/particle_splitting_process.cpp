// Particle splitting for near-vacuum regions. A particle carries a fixed mass; where the gas
// expands by a large factor (the core of a blast wave, a rarefaction into near vacuum) its
// volume grows while its neighbours move apart, until a few particles sit in cells the grid
// sees as empty. The grid then extrapolates a large divergence into them, their volumes run
// away (Sedov's cylindrical core at t = 0.5: 63 particles in the 600 cells inside 0.4 R, volumes
// up to 1e27 cells) and their PdV work drains the core's internal energy into the shell (core
// pressure -99.6 %).
//
// The cure keeps the particles at about four per cell: once a fluid particle's volume exceeds
// split_volume cells it becomes four children at the centres of its domain's quarters, each with
// the parent's velocity, density, specific energy, stress-free state and process fields, a
// quarter of its domain, and the share of its mass that keeps the density (planar: a quarter;
// axisymmetric: in proportion to the children's radii, a torus's volume growing with y). So
// mass, momentum and kinetic and internal energy are the parent's to round-off; nothing is booked
// but the count. The parent's slot holds the first child, the others are appended in the
// parents' order with new ids above the largest (deterministic for a thread count; a restart
// finds the same largest id).
//
// A particle is split only if its domain still describes its volume (the domain area is not
// capped below the volume), so a volume that has already run away is not multiplied into more
// particles of the same runaway volume; and only if the children's centres lie inside the grid.
#include "processes/splitting/particle_splitting_process.hpp"

#include <algorithm>
#include <cstdint>
#include <limits>
#include <span>
#include <string>

#include "core/errors.hpp"
#include "scene/scene.hpp"
#include "sim/simulation.hpp"

namespace inchm {
namespace {

using W = Placement::Where;

class ParticleSplittingProcess final : public Process {
 public:
  explicit ParticleSplittingProcess(const Simulation& sim) : split_cells_(sim.scene().numerics.real("split_volume")) {}

  bool can_pause() const override { return true; }  // adds particles between steps, replaces no stage

  std::vector<PlacedStage> stages(const Simulation&) override {
    return {{{"split_particles",
              "fluid particles of more than numerics.split_volume cells split into four (mass, momentum and energy "
              "kept)",
              [this](Simulation& s) { split(s); },
              {{"particles.position", "particles.volume", "particles.domain", "particles.mass"}, {}, {"shape"}}},
             {W::Before, {"choose_time_step"}}}};
  }

 private:
  void split(Simulation& sim) {
    auto& ps = sim.particles;
    const Grid& g = sim.grid;
    const double h = g.h();
    const std::size_t n = ps.size();
    parents_.clear();
    for (std::size_t p = 0; p < n; ++p) {
      if (!sim.is_fluid(p)) continue;
      const double weight = sim.geometry.volume_weight(ps.y[p]);
      const double v = ps.volume[p];
      if (!(v > split_cells_ * h * h * weight)) continue;
      const double hx = ps.half_x[p], hy = ps.half_y[p];
      if (4.0 * hx * hy * weight < kConsistent * v) continue;  // capped domain: the volume ran away already
      if (!(ps.x[p] - 0.5 * hx > g.x_min() && ps.x[p] + 0.5 * hx < g.x_max() && ps.y[p] - 0.5 * hy > g.y_min() &&
            ps.y[p] + 0.5 * hy < g.y_max()))
        continue;
      parents_.push_back(p);
    }
    const Communicator& comm = sim.comm();
    // Across ranks every rank takes part, and the new ids follow the largest id of all ranks in
    // the order of the parents' ids: the ids a serial run gives whenever its store is in id
    // order (no numerics.sort_interval), whatever the rank count.
    const long splits = static_cast<long>(parents_.size());
    const long all_splits = comm.distributed() ? comm.sum(splits) : splits;
    if (all_splits == 0) return;  // the usual step: nothing allocated
    std::int32_t largest_id = 0;
    for (std::size_t p = 0; p < n; ++p) largest_id = std::max(largest_id, ps.id[p]);
    const long largest = comm.max(static_cast<long>(largest_id));
    // Ids are 32-bit: a run whose children would pass the largest stops (every rank alike: the
    // same totals), with its last dump, rather than wrap round to ids already taken.
    if (largest + 3 * all_splits > std::numeric_limits<std::int32_t>::max())
      throw NumericalFailure("particle splitting: " + std::to_string(3 * all_splits) + " new particle ids after id " +
                             std::to_string(largest) + " would pass 2^31 - 1 (ids are 32-bit; docs/mpi.md)");
    auto next_id = static_cast<std::int32_t>(largest + 1);
    child_ids_.clear();
    if (comm.distributed()) {
      std::vector<std::int32_t> mine(parents_.size());
      for (std::size_t k = 0; k < parents_.size(); ++k) mine[k] = ps.id[parents_[k]];
      std::vector<std::int32_t> all = comm.all_gather(std::span<const std::int32_t>(mine));
      std::sort(all.begin(), all.end());
      for (std::int32_t id : mine)
        child_ids_.push_back(next_id +
                             3 * static_cast<std::int32_t>(std::lower_bound(all.begin(), all.end(), id) - all.begin()));
    }
    if (parents_.empty()) return;
    const std::size_t added = 3 * parents_.size();
    // Copy every field of each parent into three new slots, then place the four children.
    ps.for_each_real_field([&](std::vector<double>& f) {
      f.resize(n + added);
      for (std::size_t k = 0; k < parents_.size(); ++k)
        for (std::size_t c = 0; c < 3; ++c) f[n + 3 * k + c] = f[parents_[k]];
    });
    ps.material.resize(n + added);
    ps.id.resize(n + added);
    if (ps.has_fields) ps.field.resize(n + added);
    for (std::size_t k = 0; k < parents_.size(); ++k) {
      const std::size_t p = parents_[k];
      const double x = ps.x[p], y = ps.y[p], hx = ps.half_x[p], hy = ps.half_y[p], m = ps.mass[p], v = ps.volume[p];
      const std::size_t slots[4] = {p, n + 3 * k, n + 3 * k + 1, n + 3 * k + 2};
      const double dx[4] = {-0.5, 0.5, -0.5, 0.5}, dy[4] = {-0.5, -0.5, 0.5, 0.5};
      const double weight = sim.geometry.volume_weight(y);
      for (int c = 0; c < 4; ++c) {
        const std::size_t q = slots[c];
        ps.material[q] = ps.material[p];
        if (c > 0) ps.id[q] = child_ids_.empty() ? next_id++ : child_ids_[k] + (c - 1);
        if (ps.has_fields) ps.field[q] = ps.field[p];
        const double yc = y + dy[c] * hy;
        const double share = 0.25 * sim.geometry.volume_weight(yc) / weight;  // planar: 1/4
        ps.x[q] = x + dx[c] * hx;
        ps.y[q] = yc;
        ps.half_x[q] = 0.5 * hx;
        ps.half_y[q] = 0.5 * hy;
        ps.mass[q] = share * m;
        ps.volume[q] = share * v;
      }
    }
    sim.ledger["split_particles"] += static_cast<double>(parents_.size());
    sim.index_materials();
  }

  /// A domain whose area is below this share of the volume was capped (max_domain_stretch).
  static constexpr double kConsistent = 0.99;
  double split_cells_;
  std::vector<std::int32_t> child_ids_;  ///< across ranks: the first child id of each parent
  std::vector<std::size_t> parents_;
};

}  // namespace

ProcessSpec particle_splitting_process() {
  return {"particle_splitting",
          "numerics.split_volume > 0: fluid particles grown past that many cells split into four",
          {{"split_particles", "1", "particles split into four (near-vacuum continuity; each adds three)", Budget::None,
            0, true, "particle_splitting"}},
          [](const scene::Scene& s) {
            // Not on a spherical grid (its children are placed in rectangular terms).
            return !s.geometry.spherical() && s.numerics.real("split_volume") > 0.0 && scene::has_fluid(s);
          },
          [](Simulation& sim) -> std::unique_ptr<Process> { return std::make_unique<ParticleSplittingProcess>(sim); }};
}

}  // namespace inchm
