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
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <span>
#include <string>

#include "core/errors.hpp"
#include "scene/scene.hpp"
#include "sim/simulation.hpp"
#include "stages/spherical.hpp"

namespace inchm {
namespace {

using W = Placement::Where;

class ParticleSplittingProcess final : public Process {
 public:
  explicit ParticleSplittingProcess(const Simulation& sim) : split_cells_(sim.scene().numerics.real("split_volume")) {}

  bool can_pause() const override { return true; }  // adds particles between steps, replaces no stage

  std::vector<PlacedStage> stages(const Simulation&) override {
    return {{{"split_particles",
              "fluid particles of more than numerics.split_volume cells split into four (on a spherical grid in two "
              "along each stretched direction; mass, momentum and energy kept)",
              [this](Simulation& s) { split(s); },
              {{"particles.position", "particles.velocity", "particles.volume", "particles.domain", "particles.mass"},
               {},
               {"shape"}}},
             {W::Before, {"choose_time_step"}}}};
  }

 private:
  void split(Simulation& sim) {
    auto& ps = sim.particles;
    const std::size_t n = ps.size();
    parents_.clear();
    ways_.clear();
    const bool spherical = sim.geometry.spherical();
    std::size_t added = 0;
    for (std::size_t p = 0; p < n; ++p) {
      if (!sim.is_fluid(p)) continue;
      const Ways w = spherical ? splits_spherical(sim, p) : splits_rectangular(sim, p);
      if (w.children() == 1) continue;
      parents_.push_back(p);
      ways_.push_back(w);
      added += w.children() - 1;
    }
    const Communicator& comm = sim.comm();
    // Across ranks every rank takes part, and the new ids follow the largest id of all ranks in
    // the order of the parents' ids: the ids a serial run gives whenever its store is in id
    // order (no numerics.sort_interval), whatever the rank count. (Every parent there has
    // four children: a spherical grid runs on one rank.)
    const long splits = static_cast<long>(parents_.size());
    const long all_splits = comm.distributed() ? comm.sum(splits) : splits;
    if (all_splits == 0) return;  // the usual step: nothing allocated
    const long all_added = comm.distributed() ? 3 * all_splits : static_cast<long>(added);
    std::int32_t largest_id = 0;
    for (std::size_t p = 0; p < n; ++p) largest_id = std::max(largest_id, ps.id[p]);
    const long largest = comm.max(static_cast<long>(largest_id));
    // Ids are 32-bit: a run whose children would pass the largest stops (every rank alike: the
    // same totals), with its last dump, rather than wrap round to ids already taken.
    if (largest + all_added > std::numeric_limits<std::int32_t>::max())
      throw NumericalFailure("particle splitting: " + std::to_string(all_added) + " new particle ids after id " +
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
    // Copy every field of each parent into its new slots (appended in the parents' order), then
    // place the children; the parent's slot holds the first.
    first_slot_.resize(parents_.size());
    for (std::size_t k = 0, next = n; k < parents_.size(); next += ways_[k].children() - 1, ++k) first_slot_[k] = next;
    ps.for_each_real_field([&](std::vector<double>& f) {
      f.resize(n + added);
      for (std::size_t k = 0; k < parents_.size(); ++k)
        for (std::size_t c = 0; c + 1 < ways_[k].children(); ++c) f[first_slot_[k] + c] = f[parents_[k]];
    });
    ps.material.resize(n + added);
    ps.id.resize(n + added);
    if (ps.has_fields) ps.field.resize(n + added);
    for (std::size_t k = 0; k < parents_.size(); ++k) {
      const std::size_t p = parents_[k], more = ways_[k].children() - 1;
      std::array<std::size_t, 4> slots{p, 0, 0, 0};
      for (std::size_t c = 1; c <= more; ++c) {
        const std::size_t q = slots[c] = first_slot_[k] + c - 1;
        ps.material[q] = ps.material[p];
        ps.id[q] = child_ids_.empty() ? next_id++ : child_ids_[k] + static_cast<std::int32_t>(c - 1);
        if (ps.has_fields) ps.field[q] = ps.field[p];
      }
      if (spherical) place_children_spherical(sim, ways_[k], slots);
      else place_children_rectangular(sim, slots);
    }
    sim.ledger["split_particles"] += static_cast<double>(parents_.size());
    sim.index_materials();
  }

  /// How a parent splits: in two along each direction flagged (none: it does not split).
  struct Ways {
    bool x = false, y = false;
    std::size_t children() const { return (x ? 2u : 1u) * (y ? 2u : 1u); }
  };

  /// Rectangular grids: the volume in cells of h x h (times 2 pi y), the domain uncapped, the
  /// children's centres inside the grid.
  Ways splits_rectangular(const Simulation& sim, std::size_t p) const {
    const auto& ps = sim.particles;
    const Grid& g = sim.grid;
    const double h = g.h(), weight = sim.geometry.volume_weight(ps.y[p]), v = ps.volume[p];
    if (!(v > split_cells_ * h * h * weight)) return {};
    const double hx = ps.half_x[p], hy = ps.half_y[p];
    if (4.0 * hx * hy * weight < kConsistent * v) return {};  // capped domain: the volume ran away already
    const bool inside = ps.x[p] - 0.5 * hx > g.x_min() && ps.x[p] + 0.5 * hx < g.x_max() &&
                        ps.y[p] - 0.5 * hy > g.y_min() && ps.y[p] + 0.5 * hy < g.y_max();
    return {inside, inside};
  }

  /// Children at the centres of the domain's quarters, a quarter of its area each; the mass
  /// share keeps the density (planar: 1/4; axisymmetric: in proportion to the radius).
  static void place_children_rectangular(Simulation& sim, const std::array<std::size_t, 4>& slots) {
    auto& ps = sim.particles;
    const std::size_t p = slots[0];
    const double x = ps.x[p], y = ps.y[p], hx = ps.half_x[p], hy = ps.half_y[p], m = ps.mass[p], v = ps.volume[p];
    const double dx[4] = {-0.5, 0.5, -0.5, 0.5}, dy[4] = {-0.5, -0.5, 0.5, 0.5};
    const double weight = sim.geometry.volume_weight(y);
    for (int c = 0; c < 4; ++c) {
      const std::size_t q = slots[c];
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

  /// The spherical grid (M9), in logical coordinates (r, R0 theta). A spherically symmetric
  /// flow stretches the domains along r alone (their angular widths stay), so a domain reaches
  /// its cap (max_domain_stretch) as its volume reaches a cell and a test on the volume would
  /// come too late. A particle splits in two along each logical direction in which its domain
  /// is wider than a square one of split_volume cells (half-width 0.5 h sqrt(split_volume)):
  /// in two radially in a blast's core, in four where it expands both ways, as on a
  /// rectangular grid. Its domain must still describe its volume (not capped), and the
  /// children's centres must lie inside the grid.
  Ways splits_spherical(const Simulation& sim, std::size_t p) const {
    const auto& ps = sim.particles;
    const Grid& g = sim.grid;
    const Geometry& geo = sim.geometry;
    const double a = ps.half_x[p], b = ps.half_y[p], widest = 0.5 * g.h() * std::sqrt(split_cells_);
    if (!(a > widest || b > widest)) return {};
    double xi = 0, eta = 0;
    geo.logical(ps.x[p], ps.y[p], xi, eta);
    if (geo.ring_volume(xi, eta, a, b) < kConsistent * ps.volume[p]) return {};  // capped domain
    return {a > widest && xi - 0.5 * a > g.x_min() && xi + 0.5 * a<g.x_max(), b> widest && eta - 0.5 * b > g.y_min() &&
            eta + 0.5 * b < g.y_max()};
  }

  /// Children at the centres of the logical domain's halves (or quarters), each with the share
  /// of the mass and volume that its part has of the domain's volume of revolution (the density
  /// kept), and the parent's local velocity components (u_r, u_theta) at its own angle: a ring
  /// of equal particles splits into rings of equal particles, so the symmetry is kept. Mass and
  /// energy are the parent's to round-off; an angular split changes the axial momentum by
  /// O(dtheta^2) of it, as every transfer on this grid does (stages/spherical.cpp).
  static void place_children_spherical(Simulation& sim, Ways ways, const std::array<std::size_t, 4>& slots) {
    auto& ps = sim.particles;
    const Geometry& geo = sim.geometry;
    const std::size_t p = slots[0];
    double xi = 0, eta = 0;
    geo.logical(ps.x[p], ps.y[p], xi, eta);
    const double a = ways.x ? 0.5 * ps.half_x[p] : ps.half_x[p], b = ways.y ? 0.5 * ps.half_y[p] : ps.half_y[p];
    const double m = ps.mass[p], v = ps.volume[p];
    const double radius = std::hypot(ps.x[p], ps.y[p]);
    const double c0 = ps.x[p] / radius, s0 = ps.y[p] / radius;
    double ur = 0, ut = 0;
    spherical::to_local(c0, s0, ps.u[p], ps.w[p], ur, ut);
    const std::size_t count = ways.children();
    std::array<double, 4> dxi{}, deta{}, part{};
    for (std::size_t c = 0; c < count; ++c) {
      const std::size_t along_x = ways.x ? c % 2 : 0, along_y = ways.y ? (ways.x ? c / 2 : c) : 0;
      dxi[c] = ways.x ? (along_x ? a : -a) : 0.0;
      deta[c] = ways.y ? (along_y ? b : -b) : 0.0;
    }
    double total = 0.0;
    for (std::size_t c = 0; c < count; ++c) total += part[c] = geo.ring_volume(xi + dxi[c], eta + deta[c], a, b);
    for (std::size_t c = 0; c < count; ++c) {
      const std::size_t q = slots[c];
      const double share = part[c] / total;
      const double theta = (eta + deta[c]) / geo.logical_radius();
      geo.physical(xi + dxi[c], eta + deta[c], ps.x[q], ps.y[q]);
      spherical::to_cartesian(std::cos(theta), std::sin(theta), ur, ut, ps.u[q], ps.w[q]);
      ps.half_x[q] = a;
      ps.half_y[q] = b;
      ps.mass[q] = share * m;
      ps.volume[q] = share * v;
    }
  }

  /// A domain whose area is below this share of the volume was capped (max_domain_stretch).
  static constexpr double kConsistent = 0.99;
  double split_cells_;
  std::vector<std::int32_t> child_ids_;  ///< across ranks: the first child id of each parent
  std::vector<std::size_t> parents_;
  std::vector<Ways> ways_;               ///< how each parent splits
  std::vector<std::size_t> first_slot_;  ///< each parent's first appended slot
};

}  // namespace

ProcessSpec particle_splitting_process() {
  return {"particle_splitting",
          "numerics.split_volume > 0: fluid particles grown past that many cells split into four (on a spherical grid "
          "in two or four)",
          {{"split_particles", "1",
            "particles split (near-vacuum continuity; each adds three, or one on a spherical grid split along r)",
            Budget::None, 0, true, "particle_splitting"}},
          [](const scene::Scene& s) { return s.numerics.real("split_volume") > 0.0 && scene::has_fluid(s); },
          [](Simulation& sim) -> std::unique_ptr<Process> { return std::make_unique<ParticleSplittingProcess>(sim); }};
}

}  // namespace inchm
