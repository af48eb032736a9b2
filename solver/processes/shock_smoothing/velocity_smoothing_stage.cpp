// Velocity smoothing behind a shock switch (M5): where the wake switch is on, each particle's
// velocity relaxes towards the local mass-weighted mean of the new particle velocities. The
// relaxation is written node by node,
//   v_p <- v_p - d_p,   d_p = sum_i S_ip beta_i (v_p - vbar_i),   vbar_i = sum_p S_ip m_p v_p / M_i,
// (sums over the fluid particles, M_i = sum_p S_ip m_p over them) so
// sum_p m_p d_p = sum_i beta_i (sum_p S_ip m_p v_p - M_i vbar_i) = 0: momentum is conserved
// exactly for any node weights beta_i, which a per-particle PIC/FLIP blend is not.
//
// The kinetic energy removed splits exactly into non-negative particle shares. With
// a_p = sum_i S_ip beta_i |v_p - vbar_i|^2, and sum_p S_ip m_p (v_p - vbar_i) = 0 at every node,
//   K - K' = sum_p m_p (v_p . d_p - |d_p|^2 / 2) = sum_p m_p (a_p - |d_p|^2 / 2),
// and |d_p|^2 <= (sum_i S_ip beta_i) a_p <= a_p (Cauchy-Schwarz, beta_i <= 1), so each share
// h_p = m_p (a_p - |d_p|^2 / 2) >= m_p a_p / 2 >= 0 is the particle's own: its internal energy
// takes it (or the ledger does, numerics.smoothing_energy = "ledger"). The energy is conserved
// to round-off and nothing crosses the domain (the open problem of the earlier, global split,
// which took energy removed at the Sedov front into the hot near-vacuum core).
#include <algorithm>
#include <cmath>
#include <limits>

#include "processes/shock_smoothing/shock_smoothing_process.hpp"
#include "sim/simulation.hpp"
#include "stages/parallel.hpp"
#include "stages/spherical.hpp"
#include "stages/stages.hpp"
#include "stages/stencil.hpp"

namespace inchm {
namespace {
/// Nodes with less weight than this do not set the range of the noise switch: a domain edge
/// on a node line gives the next node a weight of round-off size (1e-11), which switched that
/// node in and out of the range row by row and broke a 1D flow's symmetry (planar Noh:
/// |v_y| 1.5e-4 by t = 0.6, against 1e-14 with the threshold).
constexpr double kRangeWeight = 1e-3;

/// Particle p's velocity in the components the node arrays hold: Cartesian on a rectangular
/// grid, the local (u_r, u_theta) at its angle on a spherical one (M9, stages/spherical.cpp).
/// The rotation keeps |v|, so the heat shares below hold in either.
inline void grid_components(const Simulation& sim, bool spherical, std::size_t p, double& a, double& b) {
  const auto& ps = sim.particles;
  if (!spherical) {
    a = ps.u[p], b = ps.w[p];
    return;
  }
  spherical::to_local(sim.shape.cos_t[p], sim.shape.sin_t[p], ps.u[p], ps.w[p], a, b);
}

/// Subtracts the change (da, db), in the nodes' components, from particle p's velocity.
inline void subtract_change(Simulation& sim, bool spherical, std::size_t p, double da, double db) {
  auto& ps = sim.particles;
  if (!spherical) {
    ps.u[p] -= da;
    ps.w[p] -= db;
    return;
  }
  double dx = 0, dy = 0;
  spherical::to_cartesian(sim.shape.cos_t[p], sim.shape.sin_t[p], da, db, dx, dy);
  ps.u[p] -= dx;
  ps.w[p] -= dy;
}
}  // namespace

void smooth_velocity_in_shocks(Simulation& sim, const ShockSwitch& sw) {
  auto& ps = sim.particles;
  Grid& g = sim.grid;
  const double beta_max = 1.0 - sim.settings.flip_in_shocks;
  const std::vector<double>& wake = *sw.wake;
  const std::vector<double>& front = *sw.front;
  // Node sums over the fluid particles of m v (into delta_x/y, free after update_particles), of
  // m * switch and of m (into force_x/y, likewise free). Solids do not take part: a solid's
  // velocity field carries its elastic waves and its impact (smoothing it in the EFP's
  // penetrator, where the wake switch is on during the whole perforation, cut the depth reached
  // at h = 0.2 from 3.85 to 1.27 cm).
  std::vector<double>& mvx = g.delta_x;
  std::vector<double>& mvy = g.delta_y;
  std::vector<double>& mswitch = g.force_x;
  std::vector<double>& mfluid = g.force_y;
  const bool spherical = sim.geometry.spherical();
  scatter_to_nodes<4>(ps.size(), g, {mvx.data(), mvy.data(), mswitch.data(), mfluid.data()}, sim.scatter_buffer,
                      [&](std::size_t p, std::array<double*, 4>& out) {
                        if (!sim.is_fluid(p)) return;
                        const double m = ps.mass[p];
                        double va = 0, vb = 0;
                        grid_components(sim, spherical, p, va, vb);
                        for_each_node<Walk::Padded>(g, sim.shape, p, [&](std::size_t i, double s, double, double) {
                          out[0][i] += s * m * va;
                          out[1][i] += s * m * vb;
                          out[2][i] += s * m * wake[p];
                          out[3][i] += s * m;
                        });
                      });
  const double beta_noise = sim.settings.noise_smoothing;
  for_active_nodes(g, [&](std::size_t i) {
    const double m = mfluid[i];
    if (m > 0.0) {
      mvx[i] /= m;  // vbar_i
      mvy[i] /= m;
      mswitch[i] = beta_max * std::min(1.0, mswitch[i] / m);  // beta_i from the shock switch
    } else {
      mvx[i] = mvy[i] = mswitch[i] = 0.0;
    }
  });
  if (beta_noise > 0.0) {
    // The noise switch: a fluid particle whose velocity lies outside the range of its stencil's
    // node means, by noise_level of its sound speed, carries particle-scale noise the grid
    // cannot see (FLIP's null space). A resolved velocity field, however steep, lies inside that
    // range (interpolation between nodes), so a rarefaction is left alone: measuring the
    // departure from the interpolated mean instead, the switch came on in LeBlanc's fan, where the
    // gas is cold and the curvature large, and its dissipation slowed the contact and the shock
    // (L1(rho) 3.5e-3 -> 1.3e-2; with the range 4.5e-3). Its node sums (m * switch) are summed
    // like the shock switch's, and the two node weights add (capped at 1).
    std::vector<double>& noisy = ps.rho_work;
    const double level = sim.settings.noise_level;
    const double flow_speed = flow_speed_scale(sim);
    const std::size_t n = ps.size();
#pragma omp parallel for schedule(static)
    for (std::size_t p = 0; p < n; ++p) {
      noisy[p] = 0.0;
      if (!sim.is_fluid(p)) continue;
      double low_x = std::numeric_limits<double>::infinity(), high_x = -low_x, low_y = low_x, high_y = -low_x;
      const auto widen = [&](std::size_t i) {
        low_x = std::min(low_x, mvx[i]), high_x = std::max(high_x, mvx[i]);
        low_y = std::min(low_y, mvy[i]), high_y = std::max(high_y, mvy[i]);
      };
      if (spherical) {
        // Each direction's weight on its own: the angular weights of a ring's particles differ
        // (the one next to the axis has its stencil folded), and with the product's threshold
        // they chose different radial nodes for the range of u_r. That broke Sedov's symmetry
        // from 1.7e-13 to 4.8e-11 in one step, next to the axis.
        const ShapeWeights c = weights_of(sim.shape, p);
        detail::walk<Walk::Exact>(g, c, [&](std::size_t i, int a, int b) {
          if (c.wx[a] > kRangeWeight && c.wy[b] > kRangeWeight) widen(i);
        });
      } else {
        for_each_node(g, sim.shape, p, [&](std::size_t i, double s, double, double) {
          if (s > kRangeWeight) widen(i);
        });
      }
      double va = 0, vb = 0;
      grid_components(sim, spherical, p, va, vb);
      const double out_x = std::max(0.0, std::max(low_x - va, va - high_x));
      const double out_y = std::max(0.0, std::max(low_y - vb, vb - high_y));
      const double speed = round_off_speed(ps.u[p], ps.w[p], ps.sound_speed[p], flow_speed);
      // Not in the front, which is the shock switch's: there particles overshoot their nodes by
      // the physics of the jump, and smoothing them grew a transverse mode out of round-off
      // (Toro 3 at 400 cells: |v_y| 0.16, against 1e-11 without the front).
      noisy[p] = (1.0 - front[p]) * std::min(1.0, std::hypot(out_x, out_y) /
                                                      (level * ps.sound_speed[p] + kRoundOffShare * speed + 1e-300));
    }
    std::vector<double>& m_noise = g.half_x;  // v^{n+1/2} is not read after update_particles
    scatter_to_nodes<1>(ps.size(), g, {m_noise.data()}, sim.scatter_buffer,
                        [&](std::size_t p, std::array<double*, 1>& out) {
                          if (!sim.is_fluid(p)) return;
                          const double mn = ps.mass[p] * noisy[p];
                          for_each_node<Walk::Padded>(
                              g, sim.shape, p, [&](std::size_t i, double s, double, double) { out[0][i] += s * mn; });
                        });
    for_active_nodes(g, [&](std::size_t i) {
      const double m = mfluid[i];
      if (m > 0.0) mswitch[i] = std::min(1.0, mswitch[i] + beta_noise * std::min(1.0, m_noise[i] / m));
    });
  }
  // Each particle's heat share h_p goes to its own E in the same pass (or, with
  // numerics.smoothing_energy = "ledger", only to the ledger).
  const bool to_internal = sim.settings.smoothing_to_internal;
  const auto removed = parallel_sums<1>(ps.size(), [&](std::size_t p, std::array<double, 1>& acc) {
    if (!sim.is_fluid(p)) return;
    double dx = 0, dy = 0, a = 0, va = 0, vb = 0;
    grid_components(sim, spherical, p, va, vb);
    for_each_node(g, sim.shape, p, [&](std::size_t i, double s, double, double) {
      const double b = s * mswitch[i];
      const double ex = va - mvx[i], ey = vb - mvy[i];
      dx += b * ex;
      dy += b * ey;
      a += b * (ex * ex + ey * ey);
    });
    const double heat = ps.mass[p] * (a - 0.5 * (dx * dx + dy * dy));
    acc[0] += heat;
    subtract_change(sim, spherical, p, dx, dy);
    if (to_internal) ps.energy[p] += heat / ps.mass[p];
  })[0];
  sim.ledger["smoothing_dissipation"] += removed;
  if (!to_internal) sim.ledger["smoothing_to_ledger"] += removed;
}

}  // namespace inchm
