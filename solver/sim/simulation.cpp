#include "sim/simulation.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <span>

#include "core/errors.hpp"
#include "stages/stages.hpp"

namespace inchm {
namespace {

/// The processes that run on a spherical grid (M9).
bool runs_on_spherical_grid(const std::string& process) {
  for (const char* name :
       {"strength", "fracture", "particle_splitting", "shock_smoothing", "stability_audit", "volume_audit"})
    if (process == name) return true;
  return false;
}

}  // namespace

Simulation::Simulation(const scene::Scene& scene, const ProcessRegistry& registry, GridStorage storage)
    : geometry(scene.geometry),
      grid(scene.x_min, scene.y_min, scene.cell, scene.cells_x, scene.cells_y),
      boundaries(scene.sides),
      scene_(&scene) {
  // One node until the first step places the window (the processes below may add fields).
  if (storage == GridStorage::Window) grid.set_window({0, 0, 0, 0});
  settings.shape = scene.shape;
  if (geometry.spherical() && settings.shape != ShapeKind::Gimp)
    throw InputError(SourceLocation{scene.file, 0, 0},
                     "a spherical grid takes numerics.shape = \"gimp\" (its weights are volume averages)");
  settings.flip = scene.numerics.real("flip");
  settings.flip_in_shocks = scene.numerics.real("flip_in_shocks");
  settings.shock_share = scene.numerics.real("shock_share");
  settings.shock_wake_steps = scene.numerics.real("shock_wake_steps");
  settings.noise_smoothing = scene.numerics.real("noise_smoothing");
  settings.noise_level = scene.numerics.real("noise_level");
  settings.state_smoothing = scene.numerics.real("state_smoothing");
  settings.state_spread_limit = scene.numerics.real("state_spread_limit");
  settings.front_energy_smoothing = scene.numerics.real("front_energy_smoothing");
  settings.smoothing_to_internal = scene.numerics.text("smoothing_energy") == "internal";
  settings.time_centred_pressure = scene.numerics.flag("time_centred_pressure");
  settings.reprojected_half_step = scene.numerics.text("half_step_velocity") == "reprojected";
  settings.max_half_width = scene.numerics.real("max_domain_stretch") * scene.cell;
  settings.sort_interval = scene.numerics.integer("sort_interval");
  settings.c_linear = scene.viscosity.real("linear");
  settings.c_quadratic = scene.viscosity.real("quadratic");
  settings.viscosity_limited = scene.viscosity.text("limiter") == "uniform_compression";
  settings.cfl = scene.run.real("cfl");
  settings.max_dt = scene.run.real("max_dt");
  settings.max_volume_change = scene.run.real("max_volume_change");

  // The models were built (and validated) once by the scene loader; every Simulation shares them.
  for (std::size_t k = 0; k < scene.material_names.size(); ++k) {
    const auto& models = scene.material_models[k];
    materials.push_back({scene.material_names[k], models.eos, {}, models.strength, models.fracture});
  }
  for (const auto& t : core_ledger_terms()) ledger.add(t);
  for (const auto& spec : registry) {
    for (const auto& t : spec.ledger_terms) ledger.add(t);
    if (!spec.enabled(scene)) continue;
    // The spherical grid (M9) runs the core stages, the particle physics (strength, fracture,
    // the stability audit) and the processes that know its logical coordinates or its local
    // components (splitting, the velocity smoothing, the volume audit); those that work on node
    // fields or cell volumes in rectangular terms do not.
    if (geometry.spherical() && !runs_on_spherical_grid(spec.name))
      throw InputError(
          SourceLocation{scene.file, 0, 0},
          "the scene switches on the process '" + spec.name +
              "', which a spherical grid (grid.geometry = \"spherical\") does not support; it runs "
              "strength, fracture, particle splitting, the velocity smoothing and the stability and volume audits");
    processes.push_back(spec.make(*this));
    process_names.push_back(spec.name);
  }
  plan = build_step_plan(*this);
}

void Simulation::spread_over(const Communicator& comm) {
  if (geometry.spherical() && comm.distributed())
    throw InputError(SourceLocation{scene_->file, 0, 0},
                     "a spherical grid (grid.geometry = \"spherical\") runs on one rank: its blocks are not "
                     "decomposed across ranks yet");
  comm_ = comm;
  grid.set_communicator(comm);
  ledger_summed_ = ledger.values();
}

void Simulation::settle_ledger() {
  if (!comm_.distributed()) return;
  std::vector<double>& values = ledger.values();
  if (!comm_.is_root()) std::fill(values.begin(), values.end(), -0.0);
  comm_.sum(std::span<double>(values));  // the root's values plus -0.0: its bits, signed zeros too
  ledger_summed_ = values;
}

double Simulation::ledger_total(std::string_view name) const {
  if (!comm_.distributed()) return ledger[name];
  const std::size_t k = ledger.slot(name);
  return ledger_summed_[k] + comm_.sum(ledger.values()[k] - ledger_summed_[k]);
}

void Simulation::sum_ledger_over_ranks() {
  if (!comm_.distributed()) return;
  std::vector<double>& values = ledger.values();
  std::vector<double> increments(values.size());
  for (std::size_t k = 0; k < values.size(); ++k) increments[k] = values[k] - ledger_summed_[k];
  comm_.sum(std::span<double>(increments));
  for (std::size_t k = 0; k < values.size(); ++k) values[k] = ledger_summed_[k] + increments[k];
  ledger_summed_ = values;
}

void Simulation::index_materials() {
  for (auto& m : materials) m.particles.clear();
  for (std::size_t p = 0; p < particles.size(); ++p)
    materials[static_cast<std::size_t>(particles.material[p])].particles.push_back(static_cast<std::int32_t>(p));
}

void Simulation::evaluate_material_eos() {
  auto& ps = particles;
  for (const auto& m : materials)
    m.eos->evaluate({&m.particles, ps.density.data(), ps.energy.data(), ps.pressure.data(), ps.sound_speed.data()});
}

void Simulation::evaluate_eos() {
  evaluate_material_eos();
  for (const auto& p : processes) p->after_eos(*this);
}

void for_each_seed(const Simulation& sim,
                   const std::function<void(std::size_t body, double x, double y, double spacing)>& visit) {
  const auto& scene = sim.scene();
  const Grid& g = sim.grid;
  const double h = g.h();
  const auto& bodies = scene.bodies;
  for (std::size_t b = 0; b < bodies.size(); ++b) {
    const auto& body = bodies[b];
    const int n = body.particles_per_cell;
    const double spacing = h / n;
    const auto box = body.region.bounds();
    // Clamped before the cast: a body's extent may lie far outside the grid (a shape of
    // 5e88 cm cast to int was undefined behaviour; found by fuzz_scene).
    auto cell = [](double c, int cells) { return !(c > 0.0) ? 0 : c >= cells ? cells : static_cast<int>(c); };
    // A spherical grid's cells are logical (r, R0 theta): every cell is tried.
    const bool spherical = sim.geometry.spherical();
    const int i0 = spherical ? 0 : cell(std::floor((box[0] - g.x_min()) / h), g.cells_x());
    const int i1 = spherical ? g.cells_x() : cell(std::ceil((box[1] - g.x_min()) / h), g.cells_x());
    const int j0 = spherical ? 0 : cell(std::floor((box[2] - g.y_min()) / h), g.cells_y());
    const int j1 = spherical ? g.cells_y() : cell(std::ceil((box[3] - g.y_min()) / h), g.cells_y());
    std::mt19937_64 rng(static_cast<std::uint64_t>(body.seed));
    std::uniform_real_distribution<double> jitter(-body.perturbation * spacing, body.perturbation * spacing);
    auto replaced = [&](double x, double y) {  // by a later body
      for (std::size_t later = b + 1; later < bodies.size(); ++later)
        if (bodies[later].region.contains(x, y)) return true;
      return false;
    };
    for (int j = j0; j < j1; ++j)
      for (int i = i0; i < i1; ++i)
        for (int b2 = 0; b2 < n; ++b2)
          for (int a = 0; a < n; ++a) {
            // Symmetric layout: particles at the centres of an n x n split of the cell (the
            // quarter points for n = 2), so they sit symmetrically about the grid nodes.
            double x = g.node_x(i) + (a + 0.5) * spacing;
            double y = g.node_y(j) + (b2 + 0.5) * spacing;
            if (body.perturbation > 0) {  // drawn for every lattice point: the same jitter on every rank
              x += jitter(rng);
              y += jitter(rng);
            }
            if (spherical) sim.geometry.physical(x, y, x, y);  // the lattice point (xi, eta) in the plane
            if (body.region.contains(x, y) && !replaced(x, y)) visit(b, x, y, spacing);
          }
  }
}

void seed_particles(Simulation& sim, const std::function<bool(double x, double y)>& keep) {
  const auto& scene = sim.scene();
  ParticleStore& ps = sim.particles;
  ps.resize(0);
  std::vector<std::int32_t> body_of;
  // Per body, over every particle seeded (stored here or not): the count and the mass, summed
  // in seeding order (the serial bits on every rank).
  std::vector<std::size_t> seeded(scene.bodies.size(), 0);
  std::vector<double> body_mass(scene.bodies.size(), 0.0);
  std::int64_t next_id = 0;
  constexpr std::int64_t kMostIds = std::numeric_limits<std::int32_t>::max();
  for_each_seed(sim, [&](std::size_t b, double x, double y, double spacing) {
    const auto& body = scene.bodies[b];
    double volume = 0.0;
    if (sim.geometry.spherical()) {
      double xi = 0, eta = 0;
      sim.geometry.logical(x, y, xi, eta);
      volume = sim.geometry.spherical_volume(xi, eta, 0.5 * spacing, 0.5 * spacing);
    } else {
      volume = spacing * spacing * sim.geometry.volume_weight(y);
    }
    const double mass = body.density * volume;
    ++seeded[b];
    body_mass[b] += mass;
    const std::int64_t id = next_id++;
    if (id > kMostIds)
      throw InputError(SourceLocation{scene.file, 0, 0},
                       "the bodies seed more than 2^31 particles: particle ids are 32-bit; use a coarser grid or "
                       "fewer particles per cell");
    if (keep && !keep(x, y)) return;
    const std::size_t p = ps.size();
    ps.resize(p + 1);
    body_of.push_back(static_cast<std::int32_t>(b));
    ps.id[p] = static_cast<std::int32_t>(id);
    ps.x[p] = x;
    ps.y[p] = y;
    ps.half_x[p] = ps.half_y[p] = 0.5 * spacing;
    ps.material[p] = body.material_index;
    ps.density[p] = body.density;
    ps.volume[p] = volume;
    ps.mass[p] = mass;
    double u = body.velocity_x, w = body.velocity_y;
    const double rx = x - body.centre_x, ry = y - body.centre_y, r = std::hypot(rx, ry);
    if (body.radial_velocity != 0.0 && r > 0.0) {
      u += body.radial_velocity * rx / r;
      w += body.radial_velocity * ry / r;
    }
    ps.u[p] = u;
    ps.w[p] = w;
  });
  if (next_id == 0)
    throw InputError(SourceLocation{scene.file, 0, 0}, "the bodies produced no particles inside the grid");
  // The loader refuses a body with no particle position in the grid; one can still lose all of
  // them to later bodies, which replace earlier ones where they overlap.
  for (std::size_t b = 0; b < scene.bodies.size(); ++b)
    if (seeded[b] == 0)
      throw InputError(scene.body_blocks[b].location(),
                       "body " + std::to_string(b) + " (material '" + scene.bodies[b].material +
                           "') has no particles: later bodies, which replace earlier ones where they overlap, "
                           "cover all of it");
  for (const auto& p : sim.processes) p->seeded(sim, body_of);

  // Internal energy from what each body gave.
  for (std::size_t p = 0; p < ps.size(); ++p) {
    const auto& body = scene.bodies[body_of[p]];
    const auto& eos = *sim.materials[body.material_index].eos;
    switch (body.energy_given) {
      case scene::BodySetting::EnergyGiven::None:
        ps.energy[p] = 0.0;
        break;
      case scene::BodySetting::EnergyGiven::Pressure:
        try {
          ps.energy[p] = eos.energy_from_pressure(body.density, body.energy_value);
        } catch (const std::domain_error& e) {  // e.g. a Mie-Grueneisen state with no solution
          scene.body_blocks[body_of[p]].fail("pressure", e.what());
        }
        break;
      case scene::BodySetting::EnergyGiven::Specific:
        ps.energy[p] = body.energy_value;
        break;
      case scene::BodySetting::EnergyGiven::Total:
        ps.energy[p] = body.energy_value / body_mass[body_of[p]];
        break;
    }
  }
  sim.index_materials();
  sim.evaluate_eos();
}

}  // namespace inchm
