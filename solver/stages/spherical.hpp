#pragma once
/// @file spherical.hpp
/// @brief The core stages' work on a spherical (r, theta) grid (M9, grid/geometry.hpp).
///
/// The core stages call these when sim.geometry.spherical(); the rectangular grids keep their
/// own (vectorised) code and bits. On the spherical grid the node arrays hold local components:
/// velocity_x, force_x, half_x, delta_x along e_r of the node, the _y arrays along e_theta.
/// Per particle p and stencil node (a, b) the weights are
///   S = wr_a wt_b,  g_r = dwr_a wt_b ("dS/dr"),  g_t = R0 hr_a dwt_b ("(1/r) dS/dtheta"),
///   h_r = hr_a wt_b ("S / r"),  h_t = hr_a ht_b ("S cot(theta) / r"),
/// all averaged over the particle's volume of revolution (shape/spherical_weights.hpp). The
/// velocity gradient in the particle's local basis is
///   L_rr = sum g_r u_r,  L_rt = sum (g_t u_r - h_r u_t),  L_tr = sum g_r u_t,
///   L_tt = sum (g_t u_t + h_r u_r),  L_phiphi = sum (h_r u_r + h_t u_t),
/// and the node force is its transpose, f_i = -sum_p V_p (sigma_p : dL_p / du_i), so the work
/// identity of the scheme (stages/stages.hpp) holds as on a rectangular grid.

#include <array>
#include <cstddef>
#include <vector>

#include "strength/deviator.hpp"

namespace inchm {

class Simulation;

namespace spherical {

void locate_particles(Simulation& sim);
void project_to_grid(Simulation& sim);
/// div v at particle p of the node field (vr, vt) (local components).
double divergence_at(const Simulation& sim, std::size_t p, const std::vector<double>& vr,
                     const std::vector<double>& vt);
/// The Cartesian velocity gradient (xx, xy, yx, yy, tt) at particle p of the node field (vr, vt).
VelocityGradient gradient_at(const Simulation& sim, std::size_t p, const std::vector<double>& vr,
                             const std::vector<double>& vt);
/// f_i from sigma* = -(P + q) I (+ the deviator S* when `deviator`).
void node_forces(Simulation& sim, bool deviator);
/// Density, energy, velocity, position and domain of every particle; the ledger sums of
/// stages/particles.cpp's update (transfer mismatch, smoothing, floor energy, floor count, bad
/// particles).
std::array<double, 5> update_particles(Simulation& sim);
/// Particle p's cell size for the time step: min(dr, r dtheta) [cm].
double cell_size(const Simulation& sim, std::size_t p);
/// Nodes: rotate the local components (jr, jt) at node index i to Cartesian (jx, jy).
void to_cartesian_at_node(const Simulation& sim, std::size_t i, double jr, double jt, double& jx, double& jy);

/// Local components (r, theta) of the Cartesian vector (x, y) at direction (c, s), and back.
inline void to_local(double c, double s, double x, double y, double& r, double& t) {
  r = c * x + s * y;
  t = -s * x + c * y;
}
inline void to_cartesian(double c, double s, double r, double t, double& x, double& y) {
  x = c * r - s * t;
  y = s * r + c * t;
}

}  // namespace spherical
}  // namespace inchm
