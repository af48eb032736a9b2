// The strength process: which stages a solid adds, where, with what contract, and its state in
// snapshots. The physics is processes/strength/strength_stages.cpp and the models solver/strength/.
#include "processes/strength/strength_process.hpp"

#include <algorithm>

#include "processes/strength/strength_stages.hpp"
#include "scene/scene.hpp"
#include "sim/simulation.hpp"

namespace inchm {
namespace {

using W = Placement::Where;

/// The elastic wave's limit on the step: dt <= cfl h / (fastest signal of the solids). The same
/// bits as folding it into choose_time_step's maximum: cfl h / max(a, b) = min(cfl h / a, cfl h / b)
/// exactly, since a correctly rounded division is monotonic.
void strength_time_step(Simulation& sim) {
  const double fastest = sim.comm().max(strength_signal_speed(sim));
  if (fastest > 0.0) sim.dt_stable = std::min(sim.dt_stable, sim.settings.cfl * sim.grid.h() / fastest);
}

class StrengthProcess final : public Process {
 public:
  explicit StrengthProcess(Simulation& sim) {
    sim.particles.has_strength = true;  // the deviator fields are allocated from here on
    // Free surfaces carry stress: node weights at domain edges must not cancel, and weights
    // behind fixed sides fold onto the face node (stages/transfer.cpp).
    sim.settings.exact_edges = true;
  }

  std::vector<PlacedStage> stages(const Simulation& sim) override {
    const std::vector<std::string> gradient_inputs{"shape", "particles.position"};
    auto with = [](std::vector<std::string> a, const std::vector<std::string>& b) {
      a.insert(a.end(), b.begin(), b.end());
      return a;
    };
    std::vector<PlacedStage> out;
    if (sim.settings.time_centred_pressure)
      out.push_back({{"predict_deviator",
                      "S* = S^{n+1/2} from the constrained v^n over dt/2 (Jaumann, Hooke, radial return); its "
                      "half-step work in E*; M14 viscous terms",
                      &predict_deviator,
                      {with(gradient_inputs, {"grid.held_velocity_n", "particles.deviator", "particles.div_n",
                                              "particles.visc_q", "particles.energy_work", "particles.density",
                                              "particles.shear_modulus", "particles.yield_stress"}),
                       {"particles.visc_q", "particles.energy_work", "particles.deviator_half"},
                       {}}},
                     {W::After, {"predict_density_energy"}}});
    else
      out.push_back({{"deviator_at_n",
                      "stress deviator S at time n (first order in time), plus the M14 terms",
                      &deviator_at_n,
                      {with(gradient_inputs, {"grid.held_velocity_n", "particles.deviator", "particles.div_n",
                                              "particles.visc_q", "particles.stress_half"}),
                       {"particles.visc_q", "particles.stress_half", "particles.deviator_half"},
                       {}}},
                     {W::After, {"pressure_at_n"}}});
    out.push_back({{"node_forces_with_deviator",
                    "f_i from the full stress -(P + q) I + S (hoop stress term when axisymmetric)",
                    &node_forces_with_deviator,
                    {with(gradient_inputs, {"particles.volume", "particles.stress_half", "particles.deviator_half"}),
                     {"grid.force"},
                     {}}},
                   {W::Replace, {"node_forces"}}});
    out.push_back(
        {{"update_deviator",
          "deviatoric work into E; S^{n+1} (Jaumann, Hooke, von Mises radial return), plastic strain and "
          "rate",
          &update_deviator,
          {with({"shape", "particles.position@n"},
                {"grid.half_velocity", "particles.deviator_half", "particles.volume@n", "particles.mass",
                 "particles.energy", "particles.deviator", "particles.shear_modulus", "particles.yield_stress",
                 "particles.plastic_strain"}),
           {"particles.energy", "particles.deviator", "particles.plastic_strain", "particles.plastic_strain_rate"},
           {}}},
         {W::Before, {"update_particles"}}});
    std::vector<std::string> state_reads{"particles.density", "particles.energy", "particles.pressure",
                                         "particles.plastic_strain", "particles.plastic_strain_rate"};
    if (std::any_of(sim.materials.begin(), sim.materials.end(),
                    [](const Material& m) { return m.strength && m.fracture && m.fracture->softens(); }))
      state_reads.push_back("particles.damage");  // damage softening (carried by the fracture process)
    out.push_back({{"strength_state",
                    "Y, G per strength model at the new state",
                    &evaluate_strength,
                    {state_reads, {"particles.yield_stress", "particles.shear_modulus"}, {}}},
                   {W::After, {"equation_of_state"}}});
    Stage limit{"strength_time_step",
                "the longitudinal elastic wave's limit on the next step",
                &strength_time_step,
                {{"dt_stable", "particles.density", "particles.sound_speed", "particles.shear_modulus",
                  "particles.velocity", "particles.div_n"},
                 {"dt_stable"},
                 {}}};
    limit.limits_time_step = true;
    out.push_back({std::move(limit), {W::After, {"choose_time_step"}}});
    return out;
  }

  std::vector<std::string> carried() const override {
    return {"particles.deviator", "particles.plastic_strain", "particles.plastic_strain_rate", "particles.yield_stress",
            "particles.shear_modulus"};
  }

  void after_eos(Simulation& sim) const override { evaluate_strength(sim); }

  void write_fields(const Simulation& sim, SnapshotFields& out) const override {
    // Solids: the deviator and plastic strain are state (restart needs them).
    const auto& ps = sim.particles;
    out.add_interleaved("stress_deviator", {&ps.dev_xx, &ps.dev_yy, &ps.dev_xy}, "100 GPa");
    auto& tt = out.keep.emplace_back(ps.size());
    for (std::size_t p = 0; p < ps.size(); ++p)
      tt[p] = -(ps.dev_xx[p] + ps.dev_yy[p]);  // derived (traceless), for readers; not read back
    out.reals.push_back({"stress_deviator_tt", tt.data(), ps.size(), 1, "100 GPa"});
    out.reals.push_back({"plastic_strain", ps.plastic_strain.data(), ps.size(), 1, "1"});
    out.reals.push_back({"plastic_strain_rate", ps.plastic_strain_rate.data(), ps.size(), 1, "1/us"});
  }

  void read_fields(Simulation& sim, const DumpReader& dump) const override {
    // S = (xx, yy, xy), plastic strain and its rate are state; a restart needs them, an initial
    // state may omit them (unstressed, no plastic strain).
    auto& ps = sim.particles;
    if (dump.has("stress_deviator")) dump.split("stress_deviator", {&ps.dev_xx, &ps.dev_yy, &ps.dev_xy});
    else if (dump.restart())
      dump.fail("restart dump has no dataset 'stress_deviator' (the scene has a strength model)");
    for (auto [name, target] :
         {std::pair{"plastic_strain", &ps.plastic_strain}, std::pair{"plastic_strain_rate", &ps.plastic_strain_rate}}) {
      if (dump.has(name)) *target = dump.reals(name, 1);
      else if (dump.restart()) dump.fail(std::string("restart dump has no dataset '") + name + "'");
    }
  }
};

}  // namespace

ProcessSpec strength_process() {
  return {"strength",
          "[materials.strength]: Wilkins elastoplasticity, the stress deviator on the particles (M13-M14)",
          {},
          [](const scene::Scene& s) {
            return std::any_of(s.strength_blocks.begin(), s.strength_blocks.end(),
                               [](const auto& b) { return b.has_value(); });
          },
          [](Simulation& sim) -> std::unique_ptr<Process> { return std::make_unique<StrengthProcess>(sim); }};
}

}  // namespace inchm
