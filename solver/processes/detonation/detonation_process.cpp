// Detonation at constant velocity, a programmed burn (processes/detonation/detonation_process.hpp).
#include "processes/detonation/detonation_process.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <span>

#include "core/communicator.hpp"
#include "processes/detonation/lighting.hpp"
#include "scene/scene.hpp"
#include "sim/simulation.hpp"

namespace inchm {
namespace {

using W = Placement::Where;

/// The lighting time of explosive the front never reaches (cut off by inert material) [us].
constexpr double kNever = 1e30;

/// The explosive's EOS while it burns: F times the products' pressure, the products' sound
/// speed (the signal the time step must see once it has burnt).
class ProgrammedBurnEos final : public Eos {
 public:
  ProgrammedBurnEos(std::shared_ptr<const Eos> products, const std::vector<double>& burn)
      : products_(std::move(products)), burn_(burn) {}
  void evaluate(const EosBatch& b) const override {
    products_->evaluate(b);
    const auto& idx = *b.particles;
    for (const auto p : idx) b.pressure[p] *= burn_[static_cast<std::size_t>(p)];
  }
  double energy_from_pressure(double rho, double p) const override { return products_->energy_from_pressure(rho, p); }
  std::string name() const override { return products_->name() + " (programmed burn)"; }
  double reference_density() const override { return products_->reference_density(); }
  double reference_bulk_modulus() const override { return products_->reference_bulk_modulus(); }

 private:
  std::shared_ptr<const Eos> products_;
  const std::vector<double>& burn_;  ///< the process field burn_fraction, by particle
};

class DetonationProcess final : public Process {
 public:
  explicit DetonationProcess(Simulation& sim)
      : lighting_(sim.particles.add_process_field("lighting_time")),
        burn_(sim.particles.add_process_field("burn_fraction")) {
    const scene::Block& b = *sim.scene().detonation;
    const auto& names = sim.scene().material_names;
    material_ = static_cast<std::size_t>(std::find(names.begin(), names.end(), b.text("material")) - names.begin());
    speed_ = b.real("speed");
    energy_ = b.real("energy");
    points_ = b.reals("points");
    segments_ = b.reals("segments");
    start_ = b.real("time");
    ramp_ = b.real("ramp_cells") * sim.grid.h();
    around_obstacles_ = b.text("lighting") == "around_obstacles";
    Material& m = sim.materials[material_];
    m.eos = std::make_shared<ProgrammedBurnEos>(m.eos, burn_);
  }

  std::vector<PlacedStage> stages(const Simulation&) override {
    Stage limit{"detonation_time_step",
                "the front crosses at most cfl of a cell a step: dt <= cfl h / D",
                [this](Simulation& s) { s.dt_stable = std::min(s.dt_stable, s.settings.cfl * s.grid.h() / speed_); },
                {{"dt_stable"}, {"dt_stable"}, {}}};
    limit.limits_time_step = true;
    return {{{"burn",
              "programmed burn: F = clamp((t^{n+1} - t_L) D / ramp, 0, 1); E += q dF, booked as detonation_energy; P^n "
              "= F P(rho, E)",
              [this](Simulation& s) { burn(s); },
              {{"particles.lighting_time", "particles.burn_fraction", "particles.mass", "particles.energy",
                "particles.density"},
               {"particles.burn_fraction", "particles.energy", "particles.pressure", "particles.sound_speed"},
               {}}},
             {W::Before, {"pressure_at_n"}}},
            {std::move(limit), {W::After, {"choose_time_step"}}}};
  }

  std::vector<std::string> carried() const override { return {"particles.lighting_time", "particles.burn_fraction"}; }

  void seeded(Simulation& sim, const std::vector<std::int32_t>&) const override {
    light(sim);
    sim.evaluate_material_eos();  // F = 0: the unburnt explosive at zero pressure
  }

  void write_fields(const Simulation& sim, SnapshotFields& out) const override {
    const std::size_t n = sim.particles.size();
    out.reals.push_back({"lighting_time", lighting_.data(), n, 1, "us"});
    out.reals.push_back({"burn_fraction", burn_.data(), n, 1, "1"});
  }

  void read_fields(Simulation& sim, const DumpReader& dump) const override {
    if (dump.has("lighting_time") && dump.has("burn_fraction")) {
      lighting_ = dump.reals("lighting_time", 1);
      burn_ = dump.reals("burn_fraction", 1);
      for (std::size_t p = 0; p < burn_.size(); ++p)
        if (!(burn_[p] >= 0.0 && burn_[p] <= 1.0))
          dump.fail("dataset 'burn_fraction' has " + std::to_string(burn_[p]) + " at particle " +
                    std::to_string(dump.row(p)) + "; expected a fraction in [0, 1]");
    } else if (!dump.restart() && dump.time() <= start_) {
      light(sim);  // an initial state before the initiation: its positions light it
    } else {
      dump.fail(
          "dump has no datasets 'lighting_time' and 'burn_fraction' ([detonation]; an initial state without "
          "them must be from before the initiation time)");
    }
    sim.evaluate_material_eos();  // the pressures with the burn fractions read (or F = 0)
  }

 private:
  /// Lighting times from the particles' positions now (the run's start), nothing burnt.
  void light(Simulation& sim) const {
    const auto& ps = sim.particles;
    lighting_.assign(ps.size(), -1.0);
    burn_.assign(ps.size(), 0.0);
    auto explosive = [&](std::size_t p) { return static_cast<std::size_t>(ps.material[p]) == material_; };
    if (!around_obstacles_) {
      for (std::size_t p = 0; p < ps.size(); ++p)  // the material lists may not be built yet
        if (explosive(p)) lighting_[p] = start_ + distance_to_initiation(ps.x[p], ps.y[p], points_, segments_) / speed_;
    } else {
      const Grid& g = sim.grid;
      const LightingGrid lg{g.x_min(), g.y_min(), g.h(), static_cast<std::size_t>(g.cells_x()),
                            static_cast<std::size_t>(g.cells_y())};
      // The explosive's cells, from every rank's particles (once, at the start).
      std::vector<double> cell(lg.nx * lg.ny, 0.0);
      for (std::size_t p = 0; p < ps.size(); ++p) {
        if (!explosive(p)) continue;
        const double fx = (ps.x[p] - lg.x0) / lg.h, fy = (ps.y[p] - lg.y0) / lg.h;
        if (!(fx >= 0 && fy >= 0 && fx < static_cast<double>(lg.nx) && fy < static_cast<double>(lg.ny))) continue;
        cell[static_cast<std::size_t>(fy) * lg.nx + static_cast<std::size_t>(fx)] = 1.0;
      }
      sim.comm().max(std::span<double>(cell));
      std::vector<unsigned char> flags(cell.size());
      for (std::size_t k = 0; k < cell.size(); ++k) flags[k] = cell[k] > 0 ? 1 : 0;
      const std::vector<double> nodes = march_lighting_times(lg, flags, points_, segments_, speed_, start_);
      for (std::size_t p = 0; p < ps.size(); ++p)
        if (explosive(p)) {
          const double t = lighting_time_at(lg, nodes, ps.x[p], ps.y[p], speed_);
          lighting_[p] = std::isfinite(t) ? t : kNever;
        }
    }
  }

  void burn(Simulation& sim) const {
    auto& ps = sim.particles;
    const double t1 = sim.time + sim.dt;
    const auto& explosive = sim.materials[material_].particles;
    double released = 0.0;
    bool burnt = false;
    for (const auto p : explosive) {
      const auto q = static_cast<std::size_t>(p);
      const double f = std::clamp((t1 - lighting_[q]) * speed_ / ramp_, 0.0, 1.0);
      if (!(f > burn_[q])) continue;
      burnt = true;
      const double de = energy_ * (f - burn_[q]);
      ps.energy[q] += de;
      released += ps.mass[q] * de;
      burn_[q] = f;
    }
    sim.ledger["detonation_energy"] += released;
    if (!burnt) return;  // no F or E changed: P^n is the last EOS evaluation's
    // P^n and c^n again with the new F and E: the step's predictor and the stability audit's
    // work (P^n + P^{n+1}) / 2 dV then see the pressure the burn gives (with the old F, the
    // audit read the front's work as heat drawn from nowhere).
    const Material& m = sim.materials[material_];
    m.eos->evaluate({&explosive, ps.density.data(), ps.energy.data(), ps.pressure.data(), ps.sound_speed.data()});
  }

  std::vector<double>& lighting_;
  std::vector<double>& burn_;
  std::size_t material_ = 0;
  double speed_ = 1, energy_ = 0, start_ = 0, ramp_ = 1;
  bool around_obstacles_ = false;
  std::vector<double> points_, segments_;
};

}  // namespace

double distance_to_initiation(double x, double y, const std::vector<double>& points,
                              const std::vector<double>& segments) {
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k + 1 < points.size(); k += 2)
    best = std::min(best, std::hypot(x - points[k], y - points[k + 1]));
  for (std::size_t k = 0; k + 3 < segments.size(); k += 4) {
    const double ax = segments[k], ay = segments[k + 1], bx = segments[k + 2], by = segments[k + 3];
    const double dx = bx - ax, dy = by - ay, len2 = dx * dx + dy * dy;
    const double s = len2 > 0 ? std::clamp(((x - ax) * dx + (y - ay) * dy) / len2, 0.0, 1.0) : 0.0;
    best = std::min(best, std::hypot(x - (ax + s * dx), y - (ay + s * dy)));
  }
  return best;
}

ProcessSpec detonation_process() {
  return {"detonation",
          "[detonation]: a programmed burn at the detonation speed; pressure F P_products, chemical energy released "
          "into E (M17)",
          {{"detonation_energy", "g cm^2/us^2", "chemical energy the burn released into the explosive, sum m q dF",
            Budget::Energy, +1, false, "detonation"}},
          [](const scene::Scene& s) { return s.detonation.has_value(); },
          [](Simulation& sim) -> std::unique_ptr<Process> { return std::make_unique<DetonationProcess>(sim); }};
}

}  // namespace inchm
