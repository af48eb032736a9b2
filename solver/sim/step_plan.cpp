#include "sim/step_plan.hpp"

#include <sstream>

#include "sim/simulation.hpp"
#include "stages/stages.hpp"
#include "stages/strength.hpp"

namespace inchm {

StepPlan build_step_plan(const Simulation& sim) {
  StepPlan plan;
  plan.push_back({"locate_particles", "shape weights and gradients at x^n", &locate_particles});
  const bool contact = sim.settings.contact;
  plan.push_back({"project_to_grid",
                  contact ? "node mass and momentum, v_i^n, and the mass gradient, per body's velocity field"
                          : "node mass and momentum, v_i^n",
                  &project_to_grid});
  // Solids (a material with a strength model) add the stress deviator: its predictor inside
  // predict_half_step, its own force stage and its update (stages/strength.hpp).
  const bool solid = sim.particles.has_strength;
  if (sim.settings.time_centred_pressure)
    plan.push_back({"predict_half_step",
                    solid ? "P + q and the stress deviator S at n+1/2 from a half-step predictor (EOS per material; "
                            "Jaumann, Hooke, radial return)"
                          : "P + q at n+1/2 from a half-step predictor (EOS per material)",
                    &predict_half_step});
  else plan.push_back({"pressure_at_n", "P + q at time n (first order in time)", &pressure_at_n});
  if (solid && !sim.settings.time_centred_pressure)
    plan.push_back({"deviator_at_n", "stress deviator S at time n (first order in time)", &deviator_at_n});
  if (solid)
    plan.push_back({"node_forces_with_deviator",
                    "f_i from the full stress -(P + q) I + S (hoop stress term when axisymmetric)",
                    &node_forces_with_deviator});
  else plan.push_back({"node_forces", "f_i from particle stress (with hoop term when axisymmetric)", &node_forces});
  if (sim.body_force)
    plan.push_back(
        {"body_force", "f_i += sum_p S_ip m_p g_p(t^{n+1/2}) (" + sim.body_force.model->name() + ")", &body_force});
  plan.push_back({"advance_nodes", "v_i^{n+1/2}, v_i^{n+1}; walls, axis, pistons; boundary work", &advance_nodes});
  if (contact)
    plan.push_back(
        {"resolve_contact",
         std::string(sim.settings.contact_gap_check ? "bodies whose particle domains touch at a node (gap check): "
                                                    : "bodies sharing a node: ") +
             "approaching normal velocities equalised along the mass-gradient normal "
             "(momentum-conserving), Coulomb friction; bodies separate freely",
         &resolve_contact});
  if (sim.settings.reprojected_half_step)
    plan.push_back({"reproject_half_step",
                    "v^{n+1/2} = v^n + P I dv / 2 at free node components (the midpoint of successive projected "
                    "velocities); ledger terms of non-free nodes rebooked",
                    &reproject_half_step});
  if (sim.body_force)
    plan.push_back(
        {"body_force_work", "body-force work dt f_body . v^{n+1/2} and impulse into the ledger", &body_force_work});
  if (solid)
    plan.push_back(
        {"update_deviator",
         "deviatoric work into E; S^{n+1} (Jaumann, Hooke, von Mises radial return), plastic strain and rate",
         &update_deviator});
  plan.push_back({"update_particles", "density, energy, FLIP/PIC velocity, position and domain", &update_particles});
  if (contact && sim.settings.contact_heat_to_internal)
    plan.push_back({"contact_heating", "the kinetic energy the contact removed, into the particles' internal energy",
                    &contact_heating});
  if (sim.settings.flip_in_shocks < 1.0 && (sim.settings.c_linear > 0.0 || sim.settings.c_quadratic > 0.0))
    plan.push_back({"smooth_velocity_in_shocks",
                    "relax particle velocities to the local mean where q dominates (momentum-conserving)",
                    &smooth_velocity_in_shocks});
  plan.push_back({"equation_of_state",
                  solid ? "P^{n+1}, c^{n+1} per material; Y, G per strength model" : "P^{n+1}, c^{n+1} per material",
                  &equation_of_state});
  bool outflow = false;
  for (const auto& b : sim.boundaries) outflow = outflow || b.kind == scene::BoundaryKind::Outflow;
  if (outflow)
    plan.push_back(
        {"remove_outflow", "particles leaving through outflow sides, booked in the ledger", &remove_outflow});
  plan.push_back({"choose_time_step", "CFL limit for the next step", &choose_time_step});
  return plan;
}

std::string describe(const StepPlan& plan) {
  std::ostringstream os;
  for (std::size_t k = 0; k < plan.size(); ++k) os << k + 1 << ". " << plan[k].name << " - " << plan[k].doc << "\n";
  return os.str();
}

}  // namespace inchm
