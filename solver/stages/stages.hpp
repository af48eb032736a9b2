#pragma once
/// @file stages.hpp
/// @brief The stages of one INCH-M time step, in the order the plan runs them.
///
/// Notation: S_ip shape weights, v_i node velocity, n / n+1/2 / n+1 time levels.
/// Energy is conserved by construction (Sofronov-Isaev): the node force
///   f_i = sum_p V_p^n sigma_p* (grad S_ip + hoop_p S_ip e_y)
/// and the particle work  m_p dE_p = -dt V_p^n sigma_p* div_p(v^{n+1/2})  use the same operator,
/// the same stress sigma* = P + q and the same half-step node velocity, so the kinetic energy the
/// grid gains is exactly the internal energy the particles lose. The FLIP kinetic-energy
/// mismatch of the grid-to-particle transfer is returned to each particle's internal energy
/// (none with numerics.half_step_velocity = "reprojected": processes/reprojection/).
/// Optional physics adds its own stages (solver/processes/).

#include <string>
#include <vector>

namespace inchm {

class Simulation;
class Grid;

void locate_particles(Simulation& sim);  ///< shape weights and gradients at x^n
void project_to_grid(Simulation& sim);   ///< node mass and momentum, v_i^n
/// v_i = (m v)_i / m_i where m_i > 0, else 0 (the end of every projection).
void node_velocities_from_momentum(Grid& g);
/// div v^n, q and sigma* = P^n + q^n from the constrained v^n (left in the grid's half-step
/// arrays for the deviator predictor); the first-order variant stops here.
void pressure_at_n(Simulation& sim);
void predict_density_energy(Simulation& sim);  ///< rho*, E* at n+1/2 from div v^n (the predictor)
void pressure_at_half_step(Simulation& sim);   ///< sigma* = P(rho*, E*) + q per material
void node_forces(Simulation& sim);             ///< f_i
void advance_nodes(Simulation& sim);           ///< v_i^{n+1/2}, v_i^{n+1}, boundary conditions, boundary work
void update_particles(Simulation& sim);        ///< density, energy, velocity (FLIP/PIC), position, domain
void equation_of_state(Simulation& sim);       ///< P^{n+1}, c^{n+1}
void remove_outflow(Simulation& sim);          ///< particles leaving through outflow sides
/// Every numerics.sort_interval steps, the particles reordered by cell (a permutation of the
/// store, ids kept; stages/sort_particles.cpp).
void sort_particles(Simulation& sim);
void choose_time_step(Simulation& sim);  ///< CFL limit for the next step
/// The particle with the largest time-step signal speed, described for an error message
/// (id, material, place, speeds).
std::string fastest_particle(const Simulation& sim);

/// Node velocity at time n with the walls' normal velocities imposed (for the predictor, which
/// must not see the unconstrained projection next to a wall). Not a stage.
void constrained_velocity_at_n(Simulation& sim, std::vector<double>& vx, std::vector<double>& vy);

}  // namespace inchm
