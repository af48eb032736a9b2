// Energy and density smoothing for monotone solutions (M7). Behind a shock front (the wake
// switch on, the front switch off; weights beta_i), a fluid particle's specific volume tau = 1/rho
// and specific internal energy E relax towards the node means of the fluid particles (in the
// front, E alone, with weights beta_front_i added to beta_i for E),
//   f_p <- (1 - b_p) f_p + sum_i S_ip beta_i fbar_i,   fbar_i = sum_q S_iq m_q f_q / M_i,
//   b_p = sum_i S_ip beta_i,   M_i = sum_q S_iq m_q   (sums over fluid particles),
// written node by node so that sum_p m_p f_p is unchanged for any node weights beta_i: the total
// volume and the total internal energy are kept to round-off, and nothing is booked. Each new
// value is a convex combination of old ones (b_p <= 1), so E >= 0 and rho > 0 stay.
//
// Why these choices (measured on Sod, docs/scheme.md has the table):
// - tau and E take the same weights: for an ideal gas at one pressure E = P tau / (gamma - 1),
//   so the smoothing keeps a uniform pressure uniform; it removes the entropy noise that the
//   front leaves on the particles without launching a wave.
// - Not inside the front: there the pressure varies, and mixing pre- and post-shock states
//   moved the Sod plateau density by -7 % with the front switch (the plateau's mean error went
//   from 6.8e-3 to 2.0e-2 at 512 cells while its noise fell from 7.0e-3 to 1.0e-3).
// - beta_i falls to 0 where the fluid's tau varies over the node by more than spread_limit
//   (relative standard deviation): a contact, whose particles differ in entropy by design,
//   stays sharp; the noise behind a front is a few per cent.
// - In the front itself (the front switch on) only E relaxes, by front_energy_smoothing: an
//   artificial heat flux through the shock, which takes the excess heat of Noh's wall heating
//   (a hot, thin core at the origin) into the surrounding shocked gas.
// - Solids do not take part (their state carries a stress history that a scalar mean would not
//   respect), nor do mixed nodes' solid particles.
#include <algorithm>
#include <cmath>

#include "processes/shock_smoothing/shock_smoothing_process.hpp"
#include "sim/simulation.hpp"
#include "stages/parallel.hpp"
#include "stages/stages.hpp"
#include "stages/stencil.hpp"

namespace inchm {
namespace {

/// A GIMP domain takes the volume that the smoothing moves (ratio = new / old volume) along the
/// direction in which the node means of tau vary: that is the direction the volume diffuses
/// in. Spreading it evenly instead, as the update's area rescale would, stretched the domains
/// across the flow in a 1D run (Sod along x: the y half-width grew past a quarter cell, the
/// tails reached the next node row, and the rows drifted apart until |v_y| was 5e-3 at the
/// shock, against 6e-14 without the smoothing). Half-widths scale by ratio^(g_x^2 / |g|^2) and
/// ratio^(g_y^2 / |g|^2): their product is the ratio exactly, and a gradient along x leaves the
/// y half-width unchanged to round-off.
/// As in the update, no half-width beyond max_half.
inline void reshape_along_gradient(ParticleStore& ps, std::size_t p, double ratio, double gx, double gy,
                                   double max_half) {
  const double g2 = gx * gx + gy * gy;
  const double share_x = g2 > 0.0 ? gx * gx / g2 : 0.5;
  const double log_ratio = std::log(ratio);
  ps.half_x[p] = std::min(max_half, ps.half_x[p] * std::exp(share_x * log_ratio));
  ps.half_y[p] = std::min(max_half, ps.half_y[p] * std::exp((1.0 - share_x) * log_ratio));
}

}  // namespace

void smooth_state_in_shocks(Simulation& sim, const ShockSwitch& sw) {
  auto& ps = sim.particles;
  Grid& g = sim.grid;
  const double beta_max = sim.settings.state_smoothing;
  const double spread_limit = sim.settings.state_spread_limit;
  const std::vector<double>& front = *sw.front;
  const std::vector<double>& wake = *sw.wake;
  // Node sums over fluid particles of m tau, m E, m tau^2, m * switch and m, in the node
  // arrays that are free after update_particles.
  std::vector<double>& m_tau = g.delta_x;
  std::vector<double>& m_energy = g.delta_y;
  std::vector<double>& m_tau2 = g.half_x;
  std::vector<double>& m_switch = g.force_x;
  std::vector<double>& m_fluid = g.force_y;
  std::vector<double>& m_front = g.half_y;
  const double beta_front = sim.settings.front_energy_smoothing;
  scatter_to_nodes<6>(ps.size(), g,
                      {m_tau.data(), m_energy.data(), m_tau2.data(), m_switch.data(), m_fluid.data(), m_front.data()},
                      sim.scatter_buffer, [&](std::size_t p, std::array<double*, 6>& out) {
                        if (!sim.is_fluid(p)) return;
                        const double m = ps.mass[p], tau = 1.0 / ps.density[p], e = ps.energy[p];
                        const double on = wake[p] * (1.0 - front[p]);
                        for_each_node<Walk::Padded>(g, sim.shape, p, [&](std::size_t i, double s, double, double) {
                          const double sm = s * m;
                          out[0][i] += sm * tau;
                          out[1][i] += sm * e;
                          out[2][i] += sm * tau * tau;
                          out[3][i] += sm * on;
                          out[4][i] += sm;
                          out[5][i] += sm * front[p];
                        });
                      });
  for_active_nodes(g, [&](std::size_t i) {
    const double m = m_fluid[i];
    if (!(m > 0.0)) {
      m_tau[i] = m_energy[i] = m_switch[i] = m_front[i] = 0.0;
      return;
    }
    m_tau[i] /= m;  // tau bar
    m_energy[i] /= m;
    const double spread = std::sqrt(std::max(0.0, m_tau2[i] / m - m_tau[i] * m_tau[i])) / m_tau[i];
    m_switch[i] = beta_max * std::min(1.0, m_switch[i] / m) * std::max(0.0, 1.0 - spread / spread_limit);  // beta_i
    m_front[i] = beta_front * std::min(1.0, m_front[i] / m);
  });
  const bool gimp = sim.settings.shape == ShapeKind::Gimp;
  const double max_half = sim.settings.max_half_width;
  const std::size_t n = ps.size();
#pragma omp parallel for schedule(static)
  for (std::size_t p = 0; p < n; ++p) {
    if (!sim.is_fluid(p)) continue;
    double b = 0, tau_mean = 0, e_mean = 0, bf = 0, grad_x = 0, grad_y = 0;
    for_each_node(g, sim.shape, p, [&](std::size_t i, double s, double dsx, double dsy) {
      const double w = s * m_switch[i];
      b += w;
      bf += s * m_front[i];
      tau_mean += w * m_tau[i];
      e_mean += (w + s * m_front[i]) * m_energy[i];
      grad_x += dsx * m_tau[i];
      grad_y += dsy * m_tau[i];
    });
    if (b == 0.0 && bf == 0.0) continue;
    const double tau = (1.0 - b) / ps.density[p] + tau_mean;
    ps.energy[p] = (1.0 - b - bf) * ps.energy[p] + e_mean;
    if (gimp) reshape_along_gradient(ps, p, tau * ps.density[p], grad_x, grad_y, max_half);
    ps.density[p] = 1.0 / tau;
    ps.volume[p] = ps.mass[p] * tau;
  }
}

}  // namespace inchm
