// Velocity smoothing behind a shock switch (M5): where the artificial viscosity carries a
// large share of the stress, each particle's velocity relaxes towards the local mass-weighted
// mean of the new particle velocities. The relaxation is written node by node,
//   v_p <- v_p - sum_i S_ip beta_i (v_p - vbar_i),   vbar_i = sum_p S_ip m_p v_p / m_i,
// so sum_p m_p dv_p = -sum_i beta_i (sum_p S_ip m_p v_p - m_i vbar_i) = 0: momentum is
// conserved exactly for any node weights beta_i, which a per-particle PIC/FLIP blend is not.
// The kinetic energy it removes goes to the particles' internal energy or to the ledger.
//
// Off by default (numerics.flip_in_shocks = 1), measured: at 0.9 Sod L1(rho) drops from 9.2e-3
// to 8.3e-3 but the Sedov shock falls 3.9 cells short, because the heat is shared out over all
// smoothed particles in proportion to h_p and the hot near-vacuum core, with the largest
// fluctuations, takes energy that was removed at the front. Keeping each particle's own
// (sign-indefinite) share instead puts the Sedov shock right (+0.55 cells) but cold pre-shock
// particles cannot pay for the kinetic energy they gain (9 % of E0 would have to be booked).
// A local, non-negative split is the open problem.
#include <algorithm>
#include <cmath>

#include "processes/shock_smoothing/shock_smoothing_process.hpp"
#include "sim/simulation.hpp"
#include "stages/parallel.hpp"
#include "stages/stages.hpp"
#include "stages/stencil.hpp"

namespace inchm {

void smooth_velocity_in_shocks(Simulation& sim) {
  auto& ps = sim.particles;
  Grid& g = sim.grid;
  const double beta_max = 1.0 - sim.settings.flip_in_shocks;
  const double share_full = sim.settings.shock_share;
  // Node sums of m v (into delta_x/y, free after update_particles) and of m * switch (into
  // force_x, likewise free).
  std::vector<double>& mvx = g.delta_x;
  std::vector<double>& mvy = g.delta_y;
  std::vector<double>& mswitch = g.force_x;
  scatter_to_nodes<3>(ps.size(), g, {mvx.data(), mvy.data(), mswitch.data()}, sim.scatter_buffer,
                      [&](std::size_t p, std::array<double*, 3>& out) {
                        const double q = ps.visc_q[p];
                        const double share = q > 0.0 ? q / (q + std::abs(ps.pressure[p]) + 1e-300) : 0.0;
                        const double sw = std::min(1.0, share / share_full);
                        const double m = ps.mass[p];
                        for_each_node<Walk::Padded>(g, sim.shape, p, [&](std::size_t i, double s, double, double) {
                          out[0][i] += s * m * ps.u[p];
                          out[1][i] += s * m * ps.w[p];
                          out[2][i] += s * m * sw;
                        });
                      });
  for_active_nodes(g, [&](std::size_t i) {
    const double m = g.mass[i];
    if (m > 0.0) {
      mvx[i] /= m;  // vbar_i
      mvy[i] /= m;
      mswitch[i] = beta_max * std::min(1.0, mswitch[i] / m);  // beta_i
    } else {
      mvx[i] = mvy[i] = mswitch[i] = 0.0;
    }
  });
  const bool to_internal = sim.settings.smoothing_to_internal;
  // Per particle, the heat is measured in the frame of the local mean velocity vbar_p, where
  // the relaxation is a contraction: h_p = m/2 (|v - vbar_p|^2 - |v' - vbar_p|^2) >= 0. The
  // kinetic energy actually removed, sum dk, differs from sum h by the work of the mean flow
  // (a small, second-order term); it is shared out in proportion to h_p so that the total is
  // exact and no particle is handed a negative share.
  std::vector<double>& heat = ps.rho_work;  // free scratch after the predictor
  const auto sums = parallel_sums<2>(ps.size(), [&](std::size_t p, std::array<double, 2>& acc) {
    double dx = 0, dy = 0, mx = 0, my = 0;
    for_each_node(g, sim.shape, p, [&](std::size_t i, double s, double, double) {
      const double b = s * mswitch[i];
      dx += b * (ps.u[p] - mvx[i]);
      dy += b * (ps.w[p] - mvy[i]);
      mx += s * mvx[i];
      my += s * mvy[i];
    });
    heat[p] = 0.0;
    if (dx == 0.0 && dy == 0.0) return;
    const double m = ps.mass[p];
    const double ux = ps.u[p] - dx, uy = ps.w[p] - dy;
    const double rx = ps.u[p] - mx, ry = ps.w[p] - my;
    const double h = 0.5 * m * ((rx * rx + ry * ry) - ((rx - dx) * (rx - dx) + (ry - dy) * (ry - dy)));
    acc[0] += 0.5 * m * ((ps.u[p] * ps.u[p] + ps.w[p] * ps.w[p]) - (ux * ux + uy * uy));
    acc[1] += std::max(0.0, h);
    heat[p] = std::max(0.0, h);
    ps.u[p] = ux;
    ps.w[p] = uy;
  });
  const double removed = sums[0], heat_total = sums[1];
  sim.ledger["smoothing_dissipation"] += removed;
  if (!to_internal || !(heat_total > 0.0)) {
    sim.ledger["smoothing_to_ledger"] += removed;
    return;
  }
  const double scale = removed / heat_total;
  const std::size_t n = ps.size();
#pragma omp parallel for schedule(static)
  for (std::size_t p = 0; p < n; ++p) ps.energy[p] += scale * heat[p] / ps.mass[p];
}

}  // namespace inchm
