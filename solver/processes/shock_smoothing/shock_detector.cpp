// The shock switch that both smoothings read. Inside a front the artificial viscosity carries a
// large share of the stress (q / (q + |P|) >= shock_share there and ~0 in smooth flow, where
// q ~ amplitude * P), which is the front switch. The particle-scale noise of FLIP is made in the
// front but lives behind it: particles cross the front at different phases of the grid and
// leave with different velocities and entropies at one pressure. The wake switch remembers the
// front for shock_wake_steps steps (an exponential decay per step), so the smoothing also reaches
// the particles that have just left the front, where the pressure is already uniform.
#include <algorithm>
#include <cmath>

#include "processes/shock_smoothing/shock_smoothing_process.hpp"
#include "sim/simulation.hpp"

namespace inchm {

double flow_speed_scale(const Simulation& sim) {
  // dt_stable = cfl h / (the fastest signal speed), unless max_dt or the volume bound cut it
  // shorter: then this is below the fastest speed, still the flow's scale.
  return sim.dt_stable > 0.0 ? sim.settings.cfl * sim.grid.h() / sim.dt_stable : 0.0;
}

void detect_shocks(Simulation& sim, const ShockSwitch& sw) {
  auto& ps = sim.particles;
  std::vector<double>& front = *sw.front;
  std::vector<double>& wake = *sw.wake;
  const double share_full = sim.settings.shock_share;
  const double decay = std::exp(-1.0 / sim.settings.shock_wake_steps);
  const double flow_speed = flow_speed_scale(sim);
  const std::size_t n = ps.size();
#pragma omp parallel for schedule(static)
  for (std::size_t p = 0; p < n; ++p) {
    const double q = ps.visc_q[p];
    // Velocity jumps across a cell below kRoundOffShare of the speed are round-off. Without the
    // floor a cold gas (P = 0, Noh's inflow) counted every particle whose divergence came out
    // negative by round-off as a full front: the switch flickered between 0 and 1, and the
    // smoothings turned that into row-to-row differences of 1e-11 within five steps (a planar 1D
    // run then grew transverse velocity to 1e-6). The flow's scale matters ahead of a blast in a
    // cold gas at rest (c = v = 0): Sedov's |rho - 1| 3e-8 eight cells ahead with the particle's own.
    const double speed = round_off_speed(ps.u[p], ps.w[p], ps.sound_speed[p], flow_speed);
    const double noise = ps.density[p] * kRoundOffShare * kRoundOffShare * speed * speed;
    const double share = q > 0.0 ? q / (q + std::abs(ps.pressure[p]) + noise + 1e-300) : 0.0;
    front[p] = std::min(1.0, share / share_full);
    wake[p] = std::max(front[p], wake[p] * decay);
  }
}

}  // namespace inchm
