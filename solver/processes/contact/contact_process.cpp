// The contact process: settings from [contact], one velocity field per body, its stages and
// ledger terms, and the dataset that says which body each particle moves with.
#include "processes/contact/contact_process.hpp"

#include <array>

#include "scene/scene.hpp"
#include "sim/simulation.hpp"
#include "stages/parallel.hpp"
#include "stages/stages.hpp"
#include "stages/stencil.hpp"

namespace inchm {
namespace {

class ContactProcess final : public Process {
 public:
  explicit ContactProcess(Simulation& sim) {
    const auto& scene = sim.scene();
    const auto& block = *scene.contact;
    auto& s = sim.settings;
    s.contact = true;
    s.contact_friction = block.real("friction");
    s.contact_gap_check = block.flag("gap_check");
    s.contact_gap_tolerance = block.real("gap_tolerance");
    s.contact_heat_to_internal = block.text("heat") == "internal";
    // One velocity field (a layer of every node array) per body.
    sim.grid.set_fields(static_cast<int>(scene.bodies.size()));
    sim.particles.has_fields = true;
  }

  std::vector<PlacedStage> stages(const Simulation& sim) override {
    std::vector<PlacedStage> out{
        {{"project_with_mass_gradient",
          "the nodes each velocity field's particles reach this step (the node loops skip the rest), then node "
          "mass and momentum, v_i^n, and each body's mass gradient sum_p m_p grad S_ip (its interface normal), per "
          "body's velocity field",
          &project_with_mass_gradient,
          {{"shape", "particles.mass", "particles.velocity"},
           {"grid.mass", "grid.velocity_n", "grid.mass_gradient"},
           {}}},
         {Placement::Where::Replace, {"project_to_grid"}}},
        {{"resolve_contact",
          std::string(sim.settings.contact_gap_check ? "bodies whose particle domains touch at a node (gap check): "
                                                     : "bodies sharing a node: ") +
              "approaching normal velocities equalised along the mass-gradient normal "
              "(momentum-conserving), Coulomb friction; bodies separate freely",
          &resolve_contact,
          {{"shape", "particles.position@n", "particles.domain@n", "particles.velocity_field", "grid.mass",
            "grid.mass_gradient", "grid.velocity_n", "grid.force", "grid.half_velocity", "grid.velocity_delta",
            "grid.held"},
           {"grid.half_velocity", "grid.velocity_delta", "grid.contact"},
           {}}},
         {Placement::Where::After, {"advance_nodes"}}},
    };
    if (sim.settings.contact_heat_to_internal)
      out.push_back({{"contact_heating",
                      "the kinetic energy the contact removed, into the particles' internal energy",
                      &contact_heating,
                      {{"shape", "grid.contact", "particles.mass", "particles.energy"}, {"particles.energy"}, {}}},
                     {Placement::Where::After, {"update_particles"}}});
    return out;
  }

  std::vector<std::string> carried() const override { return {"particles.velocity_field"}; }

  void seeded(Simulation& sim, const std::vector<std::int32_t>& body_of) const override {
    sim.particles.field = body_of;  // each body its own velocity field
  }

  void write_fields(const Simulation& sim, SnapshotFields& out) const override {
    const auto& ps = sim.particles;
    out.ints.push_back({"velocity_field", ps.field.data(), ps.size()});
  }

  void read_fields(Simulation& sim, const DumpReader& dump) const override {
    // Which body's velocity field each particle moves on: a dump must say (it cannot be
    // recovered from the particles).
    const auto* field = dump.ints("velocity_field");
    if (!field) dump.fail("dump has no dataset 'velocity_field' (the scene has [contact]: each particle's body)");
    for (auto f : *field)
      if (f < 0 || f >= sim.grid.fields())
        dump.fail("dump's velocity_field refers to body " + std::to_string(f) + " but the scene has " +
                  std::to_string(sim.grid.fields()));
    sim.particles.field = *field;
  }
};

/// The grid's active nodes this step: per field, the index range from the first node of its
/// particles' stencils to the last of their zero-padded 3 x 3 blocks (or larger stencils), so
/// the node loops of the step skip the empty rows of every layer (grid/grid.hpp). Cost: one
/// pass over the shape cache.
void find_active_nodes(Simulation& sim) {
  Grid& g = sim.grid;
  const auto& sc = sim.shape;
  const std::size_t n = sim.particles.size(), layer = g.layer_size();
  const auto fields = static_cast<std::size_t>(g.fields());
  // Fixed-size scratch (fields <= Grid::kMaxFields): no allocation inside the step.
  std::array<std::size_t, Grid::kMaxFields> lo, hi;
  lo.fill(g.node_count()), hi.fill(0);
  if (g.communicator().distributed()) {
    // Every node of this rank's need box that any rank's particles reach (its own included):
    // the halo sums may make them nonzero here (grid/node_windows.hpp).
    const NodeBox& w = g.window();
    const auto columns = static_cast<std::size_t>(g.stride());
    for (std::size_t f = 0; f < fields; ++f) {
      const NodeBox b = g.windows.reached(static_cast<int>(f));
      if (b.empty()) {
        lo[f] = hi[f] = 0;
        continue;
      }
      lo[f] = f * layer + static_cast<std::size_t>(b.r0 - w.r0) * columns + static_cast<std::size_t>(b.c0 - w.c0);
      hi[f] = f * layer + static_cast<std::size_t>(b.r1 - w.r0) * columns + static_cast<std::size_t>(b.c1 - w.c0) + 1;
    }
  } else {
#pragma omp parallel
    {
      std::array<std::size_t, Grid::kMaxFields> my_lo, my_hi;
      my_lo.fill(g.node_count()), my_hi.fill(0);
#pragma omp for schedule(static)
      for (std::size_t p = 0; p < n; ++p) {
        const ShapeWeights c = weights_of(sc, p);
        const std::size_t first = g.index(c.first_i, c.first_j);
        const std::size_t last =
            g.index(c.first_i + std::max(c.count_i, 3) - 1, c.first_j + std::max(c.count_j, 3) - 1);
        const std::size_t f = first / layer;
        my_lo[f] = std::min(my_lo[f], first);
        my_hi[f] = std::max(my_hi[f], last + 1);
      }
#pragma omp critical
      for (std::size_t f = 0; f < fields; ++f) {
        lo[f] = std::min(lo[f], my_lo[f]);
        hi[f] = std::max(hi[f], my_hi[f]);
      }
    }
  }
  std::array<NodeRange, Grid::kMaxFields> active;
  std::size_t ranges = 0;
  for (std::size_t f = 0; f < fields; ++f)
    if (lo[f] < hi[f]) active[ranges++] = {lo[f], hi[f]};
  g.set_active(std::span<const NodeRange>(active.data(), ranges));
}

}  // namespace

void project_with_mass_gradient(Simulation& sim) {
  const auto& ps = sim.particles;
  Grid& g = sim.grid;
  find_active_nodes(sim);
  // One pass for the projection and the mass gradient (a second stencil walk cost 1.6 % of a
  // contact step, callgrind). The gradient, which only gives the interface normal, weighs each
  // particle by its cross-section mass m_p / (2 pi y_p) in axisymmetric geometry: a torus's mass
  // grows with the radius, so sum_p m_p grad S_ip has a spurious radial part rho A that tilts
  // the normal of a face across the axis by atan(h / y), 45 degrees one cell off the axis
  // (measured on the EFP case: the penetrator's axis row pushed into the plate ahead of its
  // nose). In planar geometry the weight is 1, so the same bits.
  scatter_to_nodes<5>(
      ps.size(), g,
      {g.mass.data(), g.velocity_x.data(), g.velocity_y.data(), g.mass_gradient_x.data(), g.mass_gradient_y.data()},
      sim.scatter_buffer, [&](std::size_t p, std::array<double*, 5>& out) {
        const double m = ps.mass[p], mu = m * ps.u[p], mw = m * ps.w[p];
        const double m_section = m / sim.geometry.volume_weight(ps.y[p]);
        for_each_node<Walk::Padded>(g, sim.shape, p, [&](std::size_t i, double s, double dx, double dy) {
          out[0][i] += s * m;
          out[1][i] += s * mu;
          out[2][i] += s * mw;
          out[3][i] += m_section * dx;
          out[4][i] += m_section * dy;
        });
      });
  node_velocities_from_momentum(g);
}

ProcessSpec contact_process() {
  return {"contact",
          "[contact]: one velocity field per body; approaching bodies meet, separate freely (M6)",
          {{"contact_work", "g cm^2/us^2",
            "kinetic energy the contact corrections added to the grid (< 0: removed); in the balance with heat = "
            "\"internal\" it is cancelled by contact_heat",
            Budget::Energy, +1, false, "contact"},
           {"contact_heat", "g cm^2/us^2", "internal energy given to particles by the contact", Budget::Energy, +1,
            false, "contact"},
           {"contact_impulse_residual", "g cm/us", "|sum of the contact's momentum changes| (round-off scale)",
            Budget::None, 0, false, "contact"}},
          [](const scene::Scene& s) { return s.contact.has_value(); },
          [](Simulation& sim) -> std::unique_ptr<Process> { return std::make_unique<ContactProcess>(sim); }};
}

}  // namespace inchm
