// The stress used in the node force and the particle work: sigma* = P + q, at time n or
// time-centred by a half-step predictor.
#include <algorithm>
#include <cmath>

#include "sim/simulation.hpp"
#include "stages/stages.hpp"
#include "stages/stencil.hpp"

namespace inchm {
namespace {

/// Divergence of the node velocity field (vx, vy) at particle p, with the hoop term.
inline double divergence_at(const Simulation& sim, std::size_t p, const std::vector<double>& vx,
                            const std::vector<double>& vy) {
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
#pragma omp parallel for schedule(static)
  for (std::size_t p = 0; p < n; ++p) {
    const double div = divergence_at(sim, p, sim.grid.half_x, sim.grid.half_y);
    ps.div_n[p] = div;
    ps.visc_q[p] = viscous_pressure(sim.settings, h, ps.density[p], ps.sound_speed[p], div);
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
  // The EOS's sound speed at n+1/2 is not used: it goes to sound_speed, which no stage reads
  // before equation_of_state writes c^{n+1} there (the step plan's contract says so and the
  // plan check enforces it), instead of an array of its own (8 bytes a particle).
  for (const auto& m : sim.materials)
    m.eos->evaluate(
        {&m.particles, ps.rho_work.data(), ps.energy_work.data(), ps.stress_half.data(), ps.sound_speed.data()});
#pragma omp parallel for schedule(static)
  for (std::size_t p = 0; p < n; ++p) ps.stress_half[p] += ps.visc_q[p];
}

}  // namespace inchm
