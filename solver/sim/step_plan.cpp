#include "sim/step_plan.hpp"

#include <algorithm>
#include <sstream>
#include <stdexcept>

#include "processes/process.hpp"
#include "sim/contracts.hpp"
#include "sim/simulation.hpp"
#include "stages/stages.hpp"

namespace inchm {
namespace {

/// The core scheme's stages with their contracts. The particle state a step starts from is
/// core_carried(); everything else is rebuilt every step.
StepPlan core_stages(const Simulation& sim) {
  const bool layered = sim.grid.fields() > 1;  // a velocity field per body: a particle's layer
  const bool pic_share = sim.settings.flip != 1.0;
  std::vector<std::string> locate_reads{"particles.position", "particles.domain"};
  if (layered) locate_reads.push_back("particles.velocity_field");
  StepPlan plan;
  plan.push_back(
      {"locate_particles", "shape weights and gradients at x^n", &locate_particles, {locate_reads, {"shape"}, {}}});
  plan.push_back({"project_to_grid",
                  "node mass and momentum, v_i^n",
                  &project_to_grid,
                  {{"shape", "particles.mass", "particles.velocity"}, {"grid.mass", "grid.velocity_n"}, {}}});
  StageContract at_n{{"shape", "grid.velocity_n", "particles.position", "particles.density", "particles.sound_speed",
                      "particles.pressure"},
                     {"particles.div_n", "particles.visc_q", "particles.stress_half", "grid.held_velocity_n"},
                     {}};
  if (sim.settings.viscosity_limited) {  // node means of div v (viscosity.limiter)
    at_n.reads.push_back("grid.mass");
    at_n.scratch.push_back("grid.force");
  }
  if (sim.settings.time_centred_pressure) {
    plan.push_back({"pressure_at_n", "div v^n, q and P^n + q: the predictor's start", &pressure_at_n, at_n});
    plan.push_back({"predict_density_energy",
                    "rho*, E* at n+1/2 from div v^n",
                    &predict_density_energy,
                    {{"particles.div_n", "particles.density", "particles.energy", "particles.stress_half"},
                     {"particles.rho_work", "particles.energy_work"},
                     {}}});
    plan.push_back({"pressure_at_half_step",
                    "P + q at n+1/2: the EOS per material at rho*, E*",
                    &pressure_at_half_step,
                    {{"particles.rho_work", "particles.energy_work", "particles.visc_q"},
                     {"particles.stress_half", "particles.sound_speed_half"},  // c* until equation_of_state
                     {}}});
  } else {
    plan.push_back({"pressure_at_n", "P + q at time n (first order in time)", &pressure_at_n, at_n});
  }
  plan.push_back({"node_forces",
                  "f_i from particle stress (with hoop term when axisymmetric)",
                  &node_forces,
                  {{"shape", "particles.position", "particles.volume", "particles.stress_half"}, {"grid.force"}, {}}});
  plan.push_back({"advance_nodes",
                  "v_i^{n+1/2}, v_i^{n+1}; walls, axis, pistons; boundary work",
                  &advance_nodes,
                  {{"grid.mass", "grid.velocity_n", "grid.force"},
                   {"grid.half_velocity", "grid.velocity_delta", "grid.held"},
                   {}}});
  std::vector<std::string> update_reads{"shape",
                                        "grid.half_velocity",
                                        "grid.velocity_delta",
                                        "particles.position",
                                        "particles.mass",
                                        "particles.volume",
                                        "particles.energy",
                                        "particles.stress_half",
                                        "particles.velocity",
                                        "particles.domain"};
  if (pic_share) update_reads.push_back("grid.velocity_n");
  plan.push_back({"update_particles",
                  "density, energy, FLIP/PIC velocity, position and domain",
                  &update_particles,
                  {update_reads,
                   {"particles.energy", "particles.velocity", "particles.volume", "particles.density",
                    "particles.position", "particles.domain"},
                   {}}});
  plan.push_back({"equation_of_state",
                  "P^{n+1}, c^{n+1} per material",
                  &equation_of_state,
                  {{"particles.density", "particles.energy"}, {"particles.pressure", "particles.sound_speed"}, {}}});
  bool outflow = false;
  for (const auto& b : sim.boundaries) outflow = outflow || b.kind == scene::BoundaryKind::Outflow;
  if (outflow)
    plan.push_back({"remove_outflow",
                    "particles leaving through outflow sides, booked in the ledger",
                    &remove_outflow,
                    {{"particles.position", "particles.mass", "particles.velocity", "particles.energy"},
                     {},
                     {"shape"}}});  // compaction: the weights no longer match the particles
  if (sim.settings.sort_interval > 0)
    plan.push_back({"sort_particles",
                    "every numerics.sort_interval steps: the particles reordered by cell (ids kept)",
                    &sort_particles,
                    {{"particles.position"}, {}, {"shape"}}});  // the weights no longer match the particles
  Stage limit{"choose_time_step",
              "CFL limit for the next step",
              &choose_time_step,
              {{"particles.sound_speed", "particles.velocity", "particles.div_n"}, {"dt_stable"}, {}}};
  limit.limits_time_step = true;
  plan.push_back(std::move(limit));
  return plan;
}

/// The particle state every step starts from (and must leave for the next).
std::vector<std::string> core_carried() {
  return {"particles.position", "particles.velocity", "particles.mass",     "particles.volume",
          "particles.density",  "particles.energy",   "particles.pressure", "particles.sound_speed",
          "particles.domain",   "particles.div_n",    "dt_stable"};
}

bool answers_to(const Stage& s, const std::string& anchor) { return s.name == anchor || s.replaces == anchor; }

}  // namespace

void place_stage(StepPlan& plan, PlacedStage placed) {
  const auto& pl = placed.placement;
  for (const auto& anchor : pl.anchors) {
    const auto it = std::find_if(plan.begin(), plan.end(), [&](const Stage& s) { return answers_to(s, anchor); });
    if (it == plan.end()) continue;
    switch (pl.where) {
      case Placement::Where::Before:
        plan.insert(it, std::move(placed.stage));
        break;
      case Placement::Where::After:
        plan.insert(it + 1, std::move(placed.stage));
        break;
      case Placement::Where::Replace:
        placed.stage.replaces = it->name;
        *it = std::move(placed.stage);
        break;
    }
    return;
  }
  std::string list;
  for (const auto& a : pl.anchors) list += (list.empty() ? "" : ", ") + a;
  throw std::logic_error("step plan: stage '" + placed.stage.name + "' is placed at " + list +
                         ", which the plan does not have");
}

std::vector<std::string> carried_arrays(const Simulation& sim) {
  std::vector<std::string> carried = core_carried();
  for (const auto& p : sim.processes)
    for (auto& c : p->carried()) carried.push_back(std::move(c));
  return carried;
}

StepPlan build_step_plan(const Simulation& sim) {
  StepPlan plan = core_stages(sim);
  for (std::size_t k = 0; k < sim.processes.size(); ++k) {
    for (auto& placed : sim.processes[k]->stages(sim)) {
      placed.stage.owner = sim.process_names[k];
      place_stage(plan, std::move(placed));
    }
  }
  check_contracts(plan, carried_arrays(sim));
  return plan;
}

std::string describe(const StepPlan& plan, bool contracts) {
  std::ostringstream os;
  auto list = [&](const char* what, const std::vector<std::string>& names) {
    if (names.empty()) return;
    os << "     " << what << ":";
    for (const auto& n : names) os << ' ' << n;
    os << "\n";
  };
  for (std::size_t k = 0; k < plan.size(); ++k) {
    const auto& s = plan[k];
    os << k + 1 << ". " << s.name << " - " << s.doc << "\n";
    if (!contracts) continue;
    if (!s.owner.empty())
      os << "     process: " << s.owner << (s.replaces.empty() ? "" : ", in place of " + s.replaces) << "\n";
    list("reads", s.contract.reads);
    list("writes", s.contract.writes);
    list("scratch", s.contract.scratch);
  }
  return os.str();
}

void prepare_first_step(Simulation& sim) {
  // The first step's limit needs the divergence of the initial flow (converging flows start
  // compressing at once): take it from the same node velocities the step will use.
  locate_particles(sim);
  project_to_grid(sim);
  pressure_at_n(sim);
  limit_time_step(sim);
}

void limit_time_step(Simulation& sim) {
  for (const auto& s : sim.plan)
    if (s.limits_time_step) s.run(sim);
}

}  // namespace inchm
