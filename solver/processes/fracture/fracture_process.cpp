// The fracture process: the failure test after the EOS, and the failed particles' stress
// release before the node forces (processes/fracture/fracture_process.hpp).
#include "processes/fracture/fracture_process.hpp"

#include <algorithm>

#include "fracture/fracture.hpp"
#include "scene/scene.hpp"
#include "sim/simulation.hpp"

namespace inchm {
namespace {

using W = Placement::Where;

class FractureProcess final : public Process {
 public:
  explicit FractureProcess(Simulation& sim)
      : damage_(sim.particles.add_process_field("damage")),
        solid_volume_(sim.particles.add_process_field("solid_volume")) {}

  std::vector<PlacedStage> stages(const Simulation& sim) override {
    const bool solid = sim.particles.has_strength;
    std::vector<std::string> test_reads{"particles.pressure", "particles.volume", "particles.damage",
                                        "particles.solid_volume", "particles.energy"};
    std::vector<std::string> test_writes{"particles.pressure", "particles.damage", "particles.solid_volume"};
    std::vector<std::string> release_reads{"particles.damage", "particles.stress_half", "particles.visc_q"};
    std::vector<std::string> release_writes{"particles.stress_half"};
    if (solid) {
      test_reads.insert(test_reads.end(),
                        {"particles.deviator", "particles.shear_modulus", "particles.plastic_strain_rate"});
      test_writes.insert(test_writes.end(),
                         {"particles.deviator", "particles.shear_modulus", "particles.yield_stress"});
      release_reads.push_back("particles.deviator_half");
      release_writes.push_back("particles.deviator_half");
    }
    // Where a model softens Y and G by damage, the test runs before strength_state, so that Y, G
    // at n+1 see D^{n+1} (as a restart, which evaluates them from the dumped D, does).
    const bool softens = solid && std::any_of(sim.materials.begin(), sim.materials.end(),
                                              [](const Material& m) { return m.fracture && m.fracture->softens(); });
    std::vector<PlacedStage> out;
    if (!softens) {
      out.push_back({{"fracture_test",
                      "damage and failure on the new state; failed particles: P >= 0 (no tension), S = 0 while open",
                      [this](Simulation& s) {
                        test(s);
                        respond(s);
                      },
                      {test_reads, test_writes, {}}},
                     {W::After, {"strength_state", "equation_of_state"}}});
    } else {
      // The failed particles' response must follow strength_state (which gives every particle
      // its Y, G): a stage of its own after it, as after_eos runs it after the strength's.
      out.push_back({{"fracture_test",
                      "damage and failure on the new state (before Y, G, which damage softens)",
                      [this](Simulation& s) { test(s); },
                      {test_reads, {"particles.damage"}, {}}},
                     {W::Before, {"strength_state"}}});
      out.push_back({{"fracture_respond",
                      "failed particles: P >= 0 (no tension); while open S = 0, G = Y = 0, void volume",
                      [this](Simulation& s) { respond(s); },
                      {test_reads, test_writes, {}}},
                     {W::After, {"strength_state"}}});
    }
    out.push_back({{"fracture_release",
                    "failed particles open at the half step carry no tension and no shear in the force and the work: "
                    "P* >= 0, S* = 0",
                    [this](Simulation& s) { release(s); },
                    {release_reads, release_writes, {}}},
                   {W::After, {"pressure_at_half_step", "deviator_at_n", "pressure_at_n"}}});
    return out;
  }

  std::vector<std::string> carried() const override { return {"particles.damage", "particles.solid_volume"}; }

  void after_eos(Simulation& sim) const override { respond(sim); }

  void write_fields(const Simulation& sim, SnapshotFields& out) const override {
    const auto& ps = sim.particles;
    out.reals.push_back({"damage", damage_.data(), ps.size(), 1, "1"});
    out.reals.push_back({"solid_volume", solid_volume_.data(), ps.size(), 1, "cm^3"});
    auto& open = out.keep.emplace_back(ps.size(), 0.0);
    for (std::size_t p = 0; p < ps.size(); ++p)
      if (damage_[p] >= 1.0) open[p] = std::max(ps.volume[p] - solid_volume_[p], 0.0);  // derived; not read back
    out.reals.push_back({"void_volume", open.data(), ps.size(), 1, "cm^3"});
  }

  void read_fields(Simulation&, const DumpReader& dump) const override {
    // A restart needs the damage state; an initial state may omit it (intact).
    for (auto [name, target] : {std::pair{"damage", &damage_}, std::pair{"solid_volume", &solid_volume_}}) {
      if (dump.has(name)) *target = dump.reals(name, 1);
      else if (dump.restart())
        dump.fail(std::string("restart dump has no dataset '") + name + "' (the scene has a fracture model)");
    }
  }

 private:
  /// Damage of the intact particles (D < 1) advanced over the step on the state the EOS (and
  /// strength) just gave, new failures (D = 1), then the response of every failed particle.
  void test(Simulation& sim) const {
    auto& ps = sim.particles;
    const bool solid = ps.has_strength;
    double failures = 0.0;
    // Capacity for every particle once, so the lists never grow inside a step.
    intact_.reserve(ps.size()), failed_.reserve(ps.size());
    for (const auto& m : sim.materials) {
      if (!m.fracture) continue;
      intact_.clear();
      failed_.clear();
      for (const auto p : m.particles)
        if (damage_[p] < 1.0) intact_.push_back(p);
      m.fracture->advance({&intact_, sim.dt, ps.pressure.data(), solid ? ps.dev_xx.data() : nullptr,
                           solid ? ps.dev_yy.data() : nullptr, solid ? ps.dev_xy.data() : nullptr,
                           solid ? ps.plastic_strain_rate.data() : nullptr, ps.energy.data(), damage_.data(),
                           &failed_});
      for (const auto p : failed_) damage_[p] = 1.0;  // respond() gives V_s
      failures += static_cast<double>(failed_.size());
    }
    sim.ledger["fracture_failures"] += failures;
  }

  /// The state of every failed particle after the EOS. Open (P_EOS(m/V, E) < 0): its solid
  /// part sits at zero pressure, V_s = m / rho_z(E) with P(rho_z, E) = 0, the rest of V is void
  /// (V_T = V - V_s); P = 0 and c is the solid's, c(rho_z, E) (what the time step and the
  /// viscosity see, not the sound speed of stretched metal). Closed (P_EOS >= 0): V_s = V, the
  /// EOS state as it is. P = max(P_EOS, 0) either way, so the force and the work are those of
  /// the clamp the scheme's energy identity was shown with. With strength S^{n+1} = 0 (its
  /// elastic shear energy stays in E; the amount is booked as a diagnostic). Particle order:
  /// deterministic sums.
  void respond(Simulation& sim) const {
    auto& ps = sim.particles;
    const bool solid = ps.has_strength;
    double released = 0.0;
    solid_density_.resize(ps.size());
    pressure_scratch_.resize(ps.size());  // here, not at the first opening: no allocation inside a later step
    is_open_.assign(ps.size(), 0);
    open_.reserve(ps.size());
    for (const auto& m : sim.materials) {
      if (!m.fracture) continue;
      open_.clear();
      for (const auto p : m.particles) {
        if (damage_[p] < 1.0) continue;
        solid_volume_[p] = ps.volume[p];
        if (!(ps.pressure[p] < 0.0)) continue;
        is_open_[p] = 1;
        ps.pressure[p] = 0.0;
        const double rho_z = m.eos->zero_pressure_density(ps.density[p], ps.energy[p]);
        if (!(rho_z > ps.density[p])) continue;  // no zero-pressure state: stress-free, V_s = V
        solid_density_[p] = rho_z;
        solid_volume_[p] = ps.mass[p] / rho_z;
        open_.push_back(p);
      }
      if (!open_.empty()) {
        m.eos->evaluate(
            {&open_, solid_density_.data(), ps.energy.data(), pressure_scratch_.data(), ps.sound_speed.data()});
      }
    }
    if (!solid) return;
    for (std::size_t p = 0; p < ps.size(); ++p) {
      if (!is_open_[p]) continue;  // intact, or closed: it shears again (compression holds the crack shut)
      const double sxx = ps.dev_xx[p], syy = ps.dev_yy[p], sxy = ps.dev_xy[p], stt = -(sxx + syy);
      const double g = ps.shear_modulus[p];
      if (g > 0.0) released += ps.volume[p] * (sxx * sxx + syy * syy + stt * stt + 2.0 * sxy * sxy) / (4.0 * g);
      ps.dev_xx[p] = ps.dev_yy[p] = ps.dev_xy[p] = 0.0;
      // No strength while open: no shear wave either. Without this the strength time step saw
      // sqrt(4/3 G0 / rho) at an opened particle's mean density m / V (down to 2e-3 of rho0 in
      // the EFP plate) and the step fell 20x, to 1.5e-4 us on the 0.1 cm grid.
      ps.shear_modulus[p] = ps.yield_stress[p] = 0.0;
    }
    sim.ledger["fracture_shear_release"] += released;
  }

  /// Failed particles open at the half step (P* < 0): sigma* = P* + q floored at max(q, 0) and S* = 0, the stress that
  /// node_forces and update_particles both use.
  void release(Simulation& sim) const {
    auto& ps = sim.particles;
    const bool solid = ps.has_strength;
    const std::size_t n = ps.size();
#pragma omp parallel for schedule(static)
    for (std::size_t p = 0; p < n; ++p) {
      if (damage_[p] < 1.0) continue;
      // Open at the half step (P* < 0, so P* + q < q): no tension, no shear. Closed: as intact.
      const double floor = std::max(ps.visc_q[p], 0.0);
      if (!(ps.stress_half[p] < floor)) continue;
      ps.stress_half[p] = floor;
      if (solid) ps.dev_half_xx[p] = ps.dev_half_yy[p] = ps.dev_half_xy[p] = 0.0;
    }
  }

  std::vector<double>& damage_;
  std::vector<double>& solid_volume_;
  mutable std::vector<std::int32_t> intact_, failed_;             ///< per-material scratch of the test
  mutable std::vector<std::int32_t> open_;                        ///< per-material scratch: failed, opened particles
  mutable std::vector<std::uint8_t> is_open_;                     ///< per particle: failed and open at the last respond
  mutable std::vector<double> solid_density_, pressure_scratch_;  ///< rho_z and the EOS's P there (unused)
};

}  // namespace

ProcessSpec fracture_process() {
  return {"fracture",
          "[materials.fracture]: damage and fracture (M16); failed particles carry no tension and no shear (M8)",
          {{"fracture_failures", "1", "particles that failed (damage reached 1)", Budget::None, 0, true, "fracture"},
           {"fracture_shear_release", "g cm^2/us^2",
            "elastic shear energy V S:S / (4 G) of failed particles' deviators when zeroed; it stays in their "
            "internal energy (part of it, not a balance term)",
            Budget::None, 0, false, "fracture"}},
          [](const scene::Scene& s) {
            return std::any_of(s.fracture_blocks.begin(), s.fracture_blocks.end(),
                               [](const auto& b) { return b.has_value(); });
          },
          [](Simulation& sim) -> std::unique_ptr<Process> { return std::make_unique<FractureProcess>(sim); }};
}

}  // namespace inchm
