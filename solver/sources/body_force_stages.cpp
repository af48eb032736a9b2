// The body-force stages: the node force sum_p S_ip m_p g_p and its work and impulse in the
// ledger. Only scenes with a [body_force] block have them in their step plan.
#include "sim/simulation.hpp"
#include "sources/body_force.hpp"
#include "stages/parallel.hpp"
#include "stages/stencil.hpp"

namespace inchm {

void body_force(Simulation& sim) {
  auto& bf = sim.body_force;
  const auto& ps = sim.particles;
  Grid& g = sim.grid;
  const std::size_t n = ps.size(), nodes = g.node_count();
  bf.gx.resize(n);
  bf.gy.resize(n);
  // Time-centred like the pressure: the node velocity update is a midpoint rule.
  bf.model->acceleration(ps, sim.time + 0.5 * sim.dt, bf.gx, bf.gy);
  bf.node_x.resize(nodes);
  bf.node_y.resize(nodes);
  // The same weights S_ip as the mass projection: with uniform g every node gets f = m_i g.
  scatter_to_nodes<2>(n, nodes, {bf.node_x.data(), bf.node_y.data()}, sim.scatter_buffer,
                      [&](std::size_t p, std::array<double*, 2>& out) {
                        const double fx = ps.mass[p] * bf.gx[p], fy = ps.mass[p] * bf.gy[p];
                        for_each_node<Walk::Padded>(g, sim.shape, p, [&](std::size_t i, double s, double, double) {
                          out[0][i] += s * fx;
                          out[1][i] += s * fy;
                        });
                      });
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < nodes; ++i) {
    g.force_x[i] += bf.node_x[i];
    g.force_y[i] += bf.node_y[i];
  }
}

void body_force_work(Simulation& sim) {
  const auto& bf = sim.body_force;
  const Grid& g = sim.grid;
  // The constrained half-step velocities of advance_nodes: a wall's normal component is zero,
  // so the body force does no work through it (the wall's reaction takes that part).
  const auto sums = parallel_sums<3>(g.node_count(), [&](std::size_t i, std::array<double, 3>& acc) {
    acc[0] += bf.node_x[i] * g.half_x[i] + bf.node_y[i] * g.half_y[i];
    acc[1] += bf.node_x[i];
    acc[2] += bf.node_y[i];
  });
  sim.ledger.body_force_work += sim.dt * sums[0];
  sim.ledger.body_force_impulse_x += sim.dt * sums[1];
  sim.ledger.body_force_impulse_y += sim.dt * sums[2];
}

}  // namespace inchm
