// The re-projected half-step velocity (numerics.half_step_velocity = "reprojected").
//
// Why: the grid's own midpoint v^n + dv/2 is not the midpoint of the grid velocities the scheme
// passes through. The next step starts from the projection of the FLIP-updated particles,
// P(u^n + I dv) = v^n + P I dv, with I the node-to-particle interpolation and P the lumped-mass
// projection (P I = M_lumped^-1 M_consistent = 1 + O(h^2)). Advancing the stress and the volume
// with v^n + dv/2 therefore leaves a time error O(dt h^2) (measured: verification/elastic_mms).
//
// What: v_hat = v^n + P I dv / 2 at every free node component; components a wall, the axis or a
// piston holds keep their prescribed value. Everything after this stage (the deviator, the work,
// the volume, the positions, the body-force work) uses it.
//
// Energy: with v_hat the work dt sum_i f_i . v_hat_i equals the particles' FLIP kinetic-energy
// change sum_i m_i dv_i . v_i^n + sum_p m_p |I dv|_p^2 / 2 exactly (sum_i m_i dv_i . (P I dv)_i =
// sum_p m_p |I dv|_p^2), so update_particles returns no transfer mismatch in this mode. Where the
// node update is not a free one (m dv != dt f: wall friction, contact) the terms the ledger booked
// from the grid midpoint are corrected by (m dv - dt f) . (v_hat - v_grid) here, so the audit
// still closes to round-off.
#include <cmath>

#include "processes/reprojection/reprojection_process.hpp"
#include "sim/simulation.hpp"
#include "stages/constraints.hpp"
#include "stages/parallel.hpp"
#include "stages/stages.hpp"
#include "stages/stencil.hpp"

namespace inchm {

void reproject_half_step(Simulation& sim, std::vector<double>& px, std::vector<double>& py) {
  auto& ps = sim.particles;
  Grid& g = sim.grid;
  const std::size_t n = ps.size();
  const std::size_t nodes = g.node_count();
  const double dt = sim.dt;
  // I dv at the particles (the FLIP increment update_particles will give them).
  auto& ix = ps.rho_work;  // predictor scratch, free after pressure_at_half_step (as in shock_smoothing)
  auto& iy = ps.energy_work;
  ix.resize(n);
  iy.resize(n);
#pragma omp parallel for schedule(static)
  for (std::size_t p = 0; p < n; ++p) {
    double ax = 0.0, ay = 0.0;
    for_each_node(g, sim.shape, p, [&](std::size_t i, double s, double, double) {
      ax += s * g.delta_x[i];
      ay += s * g.delta_y[i];
    });
    ix[p] = ax;
    iy[p] = ay;
  }
  // m_i (P I dv)_i = sum_p S_ip m_p (I dv)_p.
  px.resize(nodes);
  py.resize(nodes);
  scatter_to_nodes<2>(n, g, {px.data(), py.data()}, sim.scatter_buffer,
                      [&](std::size_t p, std::array<double*, 2>& out) {
                        const double mx = ps.mass[p] * ix[p], my = ps.mass[p] * iy[p];
                        for_each_node<Walk::Padded>(g, sim.shape, p, [&](std::size_t i, double s, double, double) {
                          out[0][i] += s * mx;
                          out[1][i] += s * my;
                        });
                      });

  const auto cons = constraints(sim);
  const int fields = g.fields();
  const std::size_t layer = g.layer_size();
  const bool contact = fields > 1;
  // acc: 0 correction at constrained nodes (boundary work), 1 its friction part, 2 at contact nodes
  const auto sums = parallel_sums<3>(layer, [&](std::size_t i, std::array<double, 3>& acc) {
    // Held components as advance_nodes held them (a piston face has moved on since).
    const unsigned bits = held_bits(g, i);
    const bool held[2] = {(bits & 1u) != 0, (bits & 2u) != 0};
    const double pos[2] = {g.node_x(g.i_of(i)), g.node_y(g.j_of(i))};
    bool friction = false;
    for (const auto& c : cons)
      if (c.holds(pos) && c.friction > 0.0) friction = true;
    const bool in_contact = contact && g.contact_mass[i] > 0.0;
    double node = 0.0;
    for (int f = 0; f < fields; ++f) {
      const std::size_t k = i + static_cast<std::size_t>(f) * layer;
      const double m = g.mass[k];
      if (!(m > 0.0)) continue;
      const double hat[2] = {g.velocity_x[k] + 0.5 * px[k] / m, g.velocity_y[k] + 0.5 * py[k] / m};
      double* half[2] = {&g.half_x[k], &g.half_y[k]};
      const double jump[2] = {m * g.delta_x[k] - dt * g.force_x[k], m * g.delta_y[k] - dt * g.force_y[k]};
      for (int a = 0; a < 2; ++a) {
        if (held[a]) continue;
        node += jump[a] * (hat[a] - *half[a]);  // zero at a free node: m dv = dt f there
        *half[a] = hat[a];
      }
    }
    if (!g.books(i)) {  // across ranks: another rank counts this node (grid.hpp)
    } else if (in_contact) acc[2] += node;
    else if (held[0] || held[1]) acc[0] += node, acc[1] += friction ? node : 0.0;
    if (in_contact && sim.settings.contact_heat_to_internal)
      for (int f = 0; f < fields; ++f)
        if ((g.contact_touching[i] >> f) & 1u)
          g.contact_heat[i + static_cast<std::size_t>(f) * layer] -= node / g.contact_mass[i];
  });
  sim.ledger["boundary_work"] += sums[0];
  sim.ledger["friction_work"] += sums[1];
  sim.ledger["contact_work"] += sums[2];
}

}  // namespace inchm
