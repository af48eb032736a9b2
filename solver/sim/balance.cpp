#include "sim/balance.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <span>

#include "sim/simulation.hpp"

namespace inchm {
// The carried-out terms first, then the initial total, then the brought-in ones, each group in
// declaration order (the order of the sums before the terms were a table: the same bits).
double balance_residual(double now, double initial, const Ledger& l, Budget budget) {
  const auto& terms = l.terms();
  double r = now;
  for (std::size_t k = 0; k < terms.size(); ++k)
    if (terms[k].budget == budget && terms[k].sign < 0) r += l.values()[k];
  r -= initial;
  for (std::size_t k = 0; k < terms.size(); ++k)
    if (terms[k].budget == budget && terms[k].sign > 0) r -= l.values()[k];
  return r;
}

Baseline baseline_of(const Simulation& sim) {
  const auto& ps = sim.particles;
  const auto sums = conserved_sums(ps, static_cast<int>(sim.materials.size())).back();
  Baseline b{sums.mass, sums.momentum_x, sums.momentum_y, sums.total_energy(), 0};
  for (std::size_t p = 0; p < ps.size(); ++p)
    b.momentum_scale += ps.mass[p] * (std::hypot(ps.u[p], ps.w[p]) + ps.sound_speed[p]);
  if (!sim.comm().distributed()) return b;
  // Seeded by block: each rank's part, summed in rank order.
  std::array<double, 5> parts{b.mass, b.momentum_x, b.momentum_y, b.energy, b.momentum_scale};
  sim.comm().sum(std::span<double>(parts));
  return {parts[0], parts[1], parts[2], parts[3], parts[4]};
}

Balance balance(const ConservedSums& now, const Ledger& l, const Baseline& base, bool axisymmetric) {
  Balance out;
  out.mass_error_rel = balance_residual(now.mass, base.mass, l, Budget::Mass) / base.mass;
  out.momentum_residual_x = balance_residual(now.momentum_x, base.momentum_x, l, Budget::MomentumX);
  out.momentum_residual_y = balance_residual(now.momentum_y, base.momentum_y, l, Budget::MomentumY);
  out.momentum_error =
      axisymmetric ? std::abs(out.momentum_residual_x) : std::hypot(out.momentum_residual_x, out.momentum_residual_y);
  double expected = base.energy;
  const auto& terms = l.terms();
  for (std::size_t k = 0; k < terms.size(); ++k)
    if (terms[k].budget == Budget::Energy) expected += terms[k].sign * l.values()[k];
  out.energy_imbalance = now.total_energy() - expected;
  const double scale = std::max({std::abs(base.energy), std::abs(now.total_energy()), 1e-300});
  out.energy_error_rel = out.energy_imbalance / scale;
  return out;
}

}  // namespace inchm
