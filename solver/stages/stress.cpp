// The stress used in the node force and the particle work: sigma* = P + q, at time n or
// time-centred by a half-step predictor.
#include <algorithm>
#include <cmath>

#include "sim/simulation.hpp"
#include "stages/parallel.hpp"
#include "stages/spherical.hpp"
#include "stages/stages.hpp"
#include "stages/stencil.hpp"

namespace inchm {
namespace {

/// Divergence of the node velocity field (vx, vy) at particle p, with the hoop term.
inline double divergence_at(const Simulation& sim, std::size_t p, const std::vector<double>& vx,
                            const std::vector<double>& vy) {
  if (sim.geometry.spherical()) return spherical::divergence_at(sim, p, vx, vy);
  double div = 0.0, vy_p = 0.0;
  for_each_node_hoop(sim.grid, sim.shape, p, [&](std::size_t i, double, double dx, double dy, double sa) {
    div += vx[i] * dx + vy[i] * dy;
    vy_p += sa * vy[i];
  });
  return div + sim.geometry.hoop(sim.particles.y[p]) * vy_p;
}

/// Artificial viscosity, only in compression: q = rho (c_lin c h |div| + c_quad h^2 div^2).
inline double viscous_pressure(const SchemeSettings& s, double h, double rho, double c, double div) {
  if (div >= 0.0) return 0.0;
  return rho * (s.c_linear * c * h * (-div) + s.c_quadratic * h * h * div * div);
}

}  // namespace

void pressure_at_n(Simulation& sim) {
  auto& ps = sim.particles;
  const double h = sim.grid.h();
  const std::size_t n = ps.size();
  // The half-step node arrays are free until advance_nodes: they hold the constrained v^n.
  constrained_velocity_at_n(sim, sim.grid.half_x, sim.grid.half_y);
  if (!sim.settings.viscosity_limited) {
#pragma omp parallel for schedule(static)
    for (std::size_t p = 0; p < n; ++p) {
      const double div = divergence_at(sim, p, sim.grid.half_x, sim.grid.half_y);
      ps.div_n[p] = div;
      ps.visc_q[p] = viscous_pressure(sim.settings, h, ps.density[p], ps.sound_speed[p], div);
      ps.stress_half[p] = ps.pressure[p] + ps.visc_q[p];
    }
    return;
  }
  // viscosity.limiter = "uniform_compression": q scaled by 1 - phi_p, where
  //   phi_p = min(1, sum_i S_ip dbar_i / div_p),   dbar_i = sum_p S_ip m_p div_p / m_i,
  // the particle's divergence smoothed over its neighbours (node means, interpolated back) over its
  // own, where it compresses. A compression that is the same over neighbouring particles (smooth
  // or convergent flow: Noh's cold inflow, div v = -u/r, which the plain q heats before the shock
  // arrives, E ~ c_quad h^2 u^2 / r^2) gives phi ~ 1 and no q; inside a shock a particle compresses
  // more than its smoothed neighbourhood and keeps 1 - phi of q; phi < 0 (the neighbourhood
  // expands) keeps all of it. Measured (docs/scheme.md): the smallest ratio over the stencil's
  // nodes instead of the smoothed one left the Noh plateaus at -11 % / -31 %. Fluids only: solids
  // keep the plain q.
#pragma omp parallel for schedule(static)
  for (std::size_t p = 0; p < n; ++p) ps.div_n[p] = divergence_at(sim, p, sim.grid.half_x, sim.grid.half_y);
  Grid& g = sim.grid;
  std::vector<double>& m_div = g.force_x;  // free until node_forces
  scatter_to_nodes<1>(n, g, {m_div.data()}, sim.scatter_buffer, [&](std::size_t p, std::array<double*, 1>& out) {
    const double md = ps.mass[p] * ps.div_n[p];
    for_each_node<Walk::Padded>(g, sim.shape, p, [&](std::size_t i, double s, double, double) { out[0][i] += s * md; });
  });
  for_active_nodes(g, [&](std::size_t i) { m_div[i] = g.mass[i] > 0.0 ? m_div[i] / g.mass[i] : 0.0; });
#pragma omp parallel for schedule(static)
  for (std::size_t p = 0; p < n; ++p) {
    const double div = ps.div_n[p];
    double q = viscous_pressure(sim.settings, h, ps.density[p], ps.sound_speed[p], div);
    if (q > 0.0 && sim.is_fluid(p)) {
      double mean = 0.0;
      for_each_node(g, sim.shape, p, [&](std::size_t i, double s, double, double) { mean += s * m_div[i]; });
      const double phi = std::min(1.0, mean / div);
      q *= 1.0 - std::max(0.0, phi);
    }
    ps.visc_q[p] = q;
    ps.stress_half[p] = ps.pressure[p] + ps.visc_q[p];
  }
}

void predict_density_energy(Simulation& sim) {
  auto& ps = sim.particles;
  const double half_dt = 0.5 * sim.dt;
  const std::size_t n = ps.size();
  // Density and energy at n+1/2 from div v^n and P^n + q (explicit predictor).
#pragma omp parallel for schedule(static)
  for (std::size_t p = 0; p < n; ++p) {
    const double div = ps.div_n[p], rho = ps.density[p];
    ps.rho_work[p] = rho / (1.0 + half_dt * div);
    ps.energy_work[p] = ps.energy[p] - half_dt * ps.stress_half[p] * div / rho;
  }
}

void pressure_at_half_step(Simulation& sim) {
  auto& ps = sim.particles;
  const std::size_t n = ps.size();
  // The EOS's sound speed at n+1/2 goes to sound_speed (the contract's particles.sound_speed_half,
  // read only by the quiet-FLIP switch) until equation_of_state writes c^{n+1} there, instead of
  // an array of its own (8 bytes a particle).
  for (const auto& m : sim.materials)
    m.eos->evaluate(
        {&m.particles, ps.rho_work.data(), ps.energy_work.data(), ps.stress_half.data(), ps.sound_speed.data()});
#pragma omp parallel for schedule(static)
  for (std::size_t p = 0; p < n; ++p) ps.stress_half[p] += ps.visc_q[p];
}

}  // namespace inchm
