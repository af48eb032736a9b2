// M5: particle velocities relaxed to the local mean where the viscosity dominates
// (numerics.flip_in_shocks < 1; processes/shock_smoothing/shock_smoothing_stage.cpp has the stage and its
// measurements).
#include "processes/shock_smoothing/shock_smoothing_process.hpp"

#include "scene/scene.hpp"
#include "sim/simulation.hpp"

namespace inchm {
namespace {

class ShockSmoothingProcess final : public Process {
 public:
  bool can_pause() const override { return true; }  // a smoothing after the transfer; no stage replaced

  std::vector<PlacedStage> stages(const Simulation&) override {
    return {{{"smooth_velocity_in_shocks",
              "relax particle velocities to the local mean where q dominates (momentum-conserving)",
              &smooth_velocity_in_shocks,
              {{"shape", "grid.mass", "particles.visc_q", "particles.pressure", "particles.mass", "particles.velocity",
                "particles.energy"},
               {"particles.velocity", "particles.energy"},
               // node sums of m v and m * switch, the particles' heat
               {"grid.velocity_delta", "grid.force", "particles.rho_work"}}},
             {Placement::Where::After, {"contact_heating", "update_particles"}}}};
  }
};

}  // namespace

ProcessSpec shock_smoothing_process() {
  return {"shock_smoothing",
          "numerics.flip_in_shocks < 1: momentum-conserving velocity smoothing in shocks (M5)",
          {},
          [](const scene::Scene& s) {
            return s.numerics.real("flip_in_shocks") < 1.0 &&
                   (s.viscosity.real("linear") > 0.0 || s.viscosity.real("quadratic") > 0.0);
          },
          [](Simulation&) -> std::unique_ptr<Process> { return std::make_unique<ShockSmoothingProcess>(); }};
}

}  // namespace inchm
