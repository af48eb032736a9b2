// Node stages: internal forces, the half-step node velocity, and boundary conditions.
#include <cmath>

#include "sim/simulation.hpp"
#include "stages/constraints.hpp"
#include "stages/parallel.hpp"
#include "stages/spherical.hpp"
#include "stages/stages.hpp"
#include "stages/stencil.hpp"

namespace inchm {
namespace {

/// A spherical grid from r = 0: its nodes at r = 0 are one point, the centre, which the wall
/// (u_r = 0 at every one of them) holds at rest, so their u_theta is held too.
bool spherical_centre(const Simulation& sim) { return sim.geometry.spherical() && sim.grid.x_min() == 0.0; }

}  // namespace

void node_forces(Simulation& sim) {
  if (sim.geometry.spherical()) return spherical::node_forces(sim, false);
  auto& ps = sim.particles;
  Grid& g = sim.grid;
  scatter_to_nodes<2>(ps.size(), g, {g.force_x.data(), g.force_y.data()}, sim.scatter_buffer,
                      [&](std::size_t p, std::array<double*, 2>& out) {
                        const double vs = ps.volume[p] * ps.stress_half[p];
                        const double hoop = sim.geometry.hoop(ps.y[p]);
                        for_each_node_hoop<Walk::Padded>(g, sim.shape, p,
                                                         [&](std::size_t i, double, double dx, double dy, double sa) {
                                                           out[0][i] += vs * dx;
                                                           out[1][i] += vs * (dy + hoop * sa);
                                                         });
                      });
}

void constrained_velocity_at_n(Simulation& sim, std::vector<double>& vx, std::vector<double>& vy) {
  Grid& g = sim.grid;
  const auto cons = constraints(sim);
  const bool centre = spherical_centre(sim);
  vx.resize(g.node_count());
  vy.resize(g.node_count());
  for_active_nodes(g, [&](std::size_t i) {
    vx[i] = g.velocity_x[i];
    vy[i] = g.velocity_y[i];
    const double pos[2] = {g.node_x(g.i_of(i)), g.node_y(g.j_of(i))};
    for (const auto& c : cons) {
      if (!c.holds(pos)) continue;
      (c.axis == 0 ? vx : vy)[i] = c.normal_velocity;
    }
    if (centre && g.i_of(i) <= 0) vy[i] = 0.0;
  });
}

void advance_nodes(Simulation& sim) {
  Grid& g = sim.grid;
  const double dt = sim.dt;
  const auto cons = constraints(sim);
  const bool spherical_grid = sim.geometry.spherical(), centre = spherical_centre(sim);
  bool friction = false;
  for (const auto& c : cons) friction = friction || c.friction > 0.0;
  // Boundary impulse: (m_i dv_i - dt f_i) is the reaction impulse of the constraint.
  const auto sums = parallel_sums_active<5>(g, [&](std::size_t i, std::array<double, 5>& acc) {
    const double m = g.mass[i];
    g.held[i] = 0;
    if (!(m > 0.0)) {
      g.half_x[i] = g.half_y[i] = g.delta_x[i] = g.delta_y[i] = 0.0;
      return;
    }
    double v[2] = {g.velocity_x[i], g.velocity_y[i]};
    double dv[2] = {dt * g.force_x[i] / m, dt * g.force_y[i] / m};
    double half[2] = {v[0] + 0.5 * dv[0], v[1] + 0.5 * dv[1]};
    const double pos[2] = {g.node_x(g.i_of(i)), g.node_y(g.j_of(i))};
    bool constrained = false;
    bool held[2] = {false, false};
    for (const auto& c : cons) {
      if (!c.holds(pos)) continue;
      // The node moves with the wall: its half-step normal velocity is the wall's and its
      // velocity increment is zero (the particles' own normal velocity change comes from the
      // free nodes only, which is what a linear profile ending on the wall gives).
      half[c.axis] = c.normal_velocity;
      dv[c.axis] = 0.0;
      constrained = true;
      held[c.axis] = true;
    }
    if (centre && g.i_of(i) <= 0) {  // the centre of a spherical grid: every node there is one point, at rest
      half[1] = 0.0;
      dv[1] = 0.0;
      held[1] = true;
    }
    if (friction && constrained) {
      // Coulomb friction of a wall: the tangential impulse J_t opposes the slip and is at most
      // mu J_n, J_n = (m dv - dt f) . n_in the wall's push (none when the material pulls away).
      // It stops the slip at n+1 if that needs less (stick). The tangential half-step velocity
      // follows the changed increment, so the particles see it; what friction takes out,
      // J_t . v_t^{n+1/2}, is the tangential part of the node's boundary-work term below (a
      // kinetic-energy loss to the wall, except in a step where the unopposed update would
      // already reverse the slip) and is also reported on its own as friction_work.
      for (const auto& c : cons) {
        if (!(c.friction > 0.0) || !c.holds(pos)) continue;
        const int t = 1 - c.axis;
        if (held[t]) continue;  // a corner: the tangent is another side's normal
        const double f[2] = {g.force_x[i], g.force_y[i]};
        const double jn = (c.low ? 1.0 : -1.0) * (m * dv[c.axis] - dt * f[c.axis]);
        if (!(jn > 0.0)) continue;
        const double slip = v[t] + dv[t];  // tangential velocity at n+1 without friction
        const double limit = c.friction * jn;
        if (std::abs(m * slip) <= limit) dv[t] = -v[t];   // stick: at rest on the wall at n+1
        else dv[t] += (slip > 0.0 ? -limit : limit) / m;  // slide: the full mu J_n against the slip
        half[t] = v[t] + 0.5 * dv[t];
        acc[4] += (m * dv[t] - dt * f[t]) * half[t];
      }
    }
    // The stages after this one (contact, reprojection) must see the same held set even
    // though a piston face has moved on by the end of this stage.
    g.held[i] = static_cast<std::uint8_t>((held[0] ? 1 : 0) | (held[1] ? 2 : 0));
    g.half_x[i] = half[0];
    g.half_y[i] = half[1];
    g.delta_x[i] = dv[0];
    g.delta_y[i] = dv[1];
    if (constrained && g.books(i)) {  // across ranks: each node counted once (grid.hpp)
      const double j0 = m * dv[0] - dt * g.force_x[i], j1 = m * dv[1] - dt * g.force_y[i];
      double jx = j0, jy = j1;
      // a spherical grid's node arrays hold local components: the ledger books Cartesian ones
      if (spherical_grid) spherical::to_cartesian_at_node(sim, i, j0, j1, jx, jy);
      // Energy this node adds beyond the work identity: the kinetic energy the particles gain
      // through it, m (v^n . dv + |dv|^2 / 2), minus the work the particles' stress did on it,
      // dt f . v^{n+1/2}. Zero for a free node by construction; for a fixed wall both are 0.
      acc[0] += m * (v[0] * dv[0] + v[1] * dv[1] + 0.5 * (dv[0] * dv[0] + dv[1] * dv[1])) -
                dt * (g.force_x[i] * half[0] + g.force_y[i] * half[1]);
      acc[1] += jx;
      acc[2] += jy;
      acc[3] += std::hypot(jx, jy);
    }
  });
  sim.ledger["boundary_work"] += sums[0];
  sim.ledger["boundary_impulse_x"] += sums[1];
  sim.ledger["boundary_impulse_y"] += sums[2];
  sim.ledger["boundary_impulse_magnitude"] += sums[3];
  sim.ledger["friction_work"] += sums[4];
  for (int s = 0; s < 4; ++s)
    if (sim.boundaries[s].kind == scene::BoundaryKind::Piston) sim.piston_offset[s] += dt * sim.boundaries[s].velocity;
}

}  // namespace inchm
