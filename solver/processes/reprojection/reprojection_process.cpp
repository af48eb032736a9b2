// The re-projected half step (numerics.half_step_velocity = "reprojected"): v^{n+1/2} =
// v^n + P I dv / 2 at free node components, the midpoint of successive projected velocities
// (processes/reprojection/reprojection_stage.cpp has the stage and the argument).
#include "processes/reprojection/reprojection_process.hpp"

#include "scene/scene.hpp"
#include "sim/simulation.hpp"

namespace inchm {
namespace {

class ReprojectionProcess final : public Process {
 public:
  explicit ReprojectionProcess(Simulation& sim) {
    // The work then equals the FLIP kinetic-energy change: no transfer mismatch to return.
    sim.settings.reprojected_half_step = true;
  }

  std::vector<PlacedStage> stages(const Simulation& sim) override {
    std::vector<std::string> reads{"shape",      "particles.mass",      "grid.mass", "grid.velocity_n",
                                   "grid.force", "grid.velocity_delta", "grid.held", "grid.half_velocity"};
    std::vector<std::string> writes{"grid.half_velocity", "grid.reprojected"};
    if (sim.grid.fields() > 1) {  // with contact: the contact nodes' terms are rebooked too
      reads.push_back("grid.contact");
      writes.push_back("grid.contact");
    }
    return {{{"reproject_half_step",
              "v^{n+1/2} = v^n + P I dv / 2 at free node components (the midpoint of successive projected "
              "velocities); ledger terms of non-free nodes rebooked",
              [this](Simulation& s) { reproject_half_step(s, px_, py_); },
              {reads, writes, {"particles.rho_work", "particles.energy_work"}}},
             {Placement::Where::After, {"resolve_contact", "advance_nodes"}}}};
  }

 private:
  std::vector<double> px_, py_;  ///< m_i (P I dv)_i per node [g cm/us]
};

}  // namespace

ProcessSpec reprojection_process() {
  return {"reprojection",
          "numerics.half_step_velocity = \"reprojected\": the half-step velocity as the midpoint of projected ones",
          {},
          [](const scene::Scene& s) { return s.numerics.text("half_step_velocity") == "reprojected"; },
          [](Simulation& sim) -> std::unique_ptr<Process> { return std::make_unique<ReprojectionProcess>(sim); }};
}

}  // namespace inchm
