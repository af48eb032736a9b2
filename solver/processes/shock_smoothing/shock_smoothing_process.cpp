// Smoothing behind a shock switch: M5 (numerics.flip_in_shocks < 1) and M7
// (numerics.state_smoothing > 0). shock_detector.cpp, velocity_smoothing_stage.cpp and
// state_smoothing_stage.cpp have the stages and their measurements.
#include "processes/shock_smoothing/shock_smoothing_process.hpp"

#include "scene/scene.hpp"
#include "sim/simulation.hpp"

namespace inchm {
namespace {

using W = Placement::Where;

bool velocity_on(const scene::Scene& s) {
  return s.numerics.real("flip_in_shocks") < 1.0 || s.numerics.real("noise_smoothing") > 0.0;
}
bool state_on(const scene::Scene& s) {
  return s.numerics.real("state_smoothing") > 0.0 || s.numerics.real("front_energy_smoothing") > 0.0;
}

class ShockSmoothingProcess final : public Process {
 public:
  explicit ShockSmoothingProcess(Simulation& sim)
      : wake_(sim.particles.add_process_field("shock_wake")),
        switch_{&sim.particles.energy_work, &wake_},
        velocity_(velocity_on(sim.scene())),
        state_(state_on(sim.scene()) && !sim.geometry.spherical()) {}

  bool can_pause() const override { return true; }  // smoothings after the transfer; no stage replaced

  std::vector<PlacedStage> stages(const Simulation& sim) override {
    std::vector<PlacedStage> out;
    // The noise switch's sound speed: the predictor's c* at n+1/2 when there is one, else c^n.
    const std::string sound =
        sim.settings.time_centred_pressure ? "particles.sound_speed_half" : "particles.sound_speed";
    out.push_back({{"detect_shocks",
                    "shock switch: front (q / (P + q) over shock_share) and its wake (decays over shock_wake_steps)",
                    [this](Simulation& s) { detect_shocks(s, switch_); },
                    {{"particles.visc_q", "particles.pressure", "particles.shock_wake", "particles.density",
                      "particles.velocity", sound, "dt_stable"},
                     {"particles.shock_wake", "particles.energy_work"},  // energy_work: the front switch
                     {}}},
                   {W::After, {"contact_heating", "update_particles"}}});
    if (velocity_)
      out.push_back({{"smooth_velocity_in_shocks",
                      "relax particle velocities to their node means in the wake (momentum kept; heat to each "
                      "particle's own E)",
                      [this](Simulation& s) { smooth_velocity_in_shocks(s, switch_); },
                      {{"shape", "particles.shock_wake", "particles.energy_work", "particles.mass",
                        "particles.velocity", "particles.energy", sound, "dt_stable"},
                       {"particles.velocity", "particles.energy"},
                       {"grid.velocity_delta", "grid.force", "grid.half_velocity", "particles.rho_work"}}},
                     {W::After, {"detect_shocks"}}});
    if (state_)
      out.push_back({{"smooth_state_in_shocks",
                      "relax fluid particles' 1/rho and E to their node means behind the front (volume and energy "
                      "kept)",
                      [this](Simulation& s) { smooth_state_in_shocks(s, switch_); },
                      {{"shape", "particles.shock_wake", "particles.energy_work", "particles.mass", "particles.density",
                        "particles.energy", "particles.domain"},
                       {"particles.density", "particles.volume", "particles.energy", "particles.domain"},
                       {"grid.velocity_delta", "grid.force", "grid.half_velocity"}}},
                     {W::Before, {"equation_of_state"}}});
    return out;
  }

  std::vector<std::string> carried() const override { return {"particles.shock_wake"}; }

  void write_fields(const Simulation& sim, SnapshotFields& out) const override {
    out.reals.push_back({"shock_wake", wake_.data(), sim.particles.size(), 1, "1"});
  }

  void read_fields(Simulation&, const DumpReader& dump) const override {
    // A restart continues the switch; an initial state may omit it (no shock remembered).
    if (dump.has("shock_wake")) wake_ = dump.reals("shock_wake", 1);
    else if (dump.restart()) dump.fail("restart dump has no dataset 'shock_wake' (the scene smooths in shocks)");
  }

 private:
  std::vector<double>& wake_;
  ShockSwitch switch_;
  bool velocity_, state_;
};

}  // namespace

ProcessSpec shock_smoothing_process() {
  return {"shock_smoothing",
          "numerics.flip_in_shocks < 1 (M5 velocity) or numerics.state_smoothing > 0 (M7 energy and density): "
          "conservative smoothing behind a shock switch",
          {},
          [](const scene::Scene& s) {
            // Only for a scene with a fluid the smoothings act on; a solid scene runs without the stages.
            // A spherical grid runs the velocity smoothing (in the nodes' local components) but not
            // the state smoothing (its domain reshape is in rectangular terms).
            return scene::has_fluid(s) && (velocity_on(s) || (state_on(s) && !s.geometry.spherical())) &&
                   (s.viscosity.real("linear") > 0.0 || s.viscosity.real("quadratic") > 0.0);
          },
          [](Simulation& sim) -> std::unique_ptr<Process> { return std::make_unique<ShockSmoothingProcess>(sim); }};
}

}  // namespace inchm
