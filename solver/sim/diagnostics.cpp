#include "sim/diagnostics.hpp"

#include <algorithm>
#include <limits>
#include <span>

namespace inchm {

std::vector<ConservedSums> conserved_sums(const ParticleStore& ps, int materials) {
  constexpr std::size_t kChunk = 4096;
  const std::size_t n = ps.size();
  const std::size_t chunks = (n + kChunk - 1) / kChunk;
  const std::size_t slots = static_cast<std::size_t>(materials) + 1;
  std::vector<ConservedSums> partial(chunks * slots);
  constexpr double kInf = std::numeric_limits<double>::infinity();
  for (auto& s : partial) s.x_lo = s.y_lo = kInf, s.x_hi = s.y_hi = -kInf;

#pragma omp parallel for schedule(static)
  for (std::size_t c = 0; c < chunks; ++c) {
    for (std::size_t p = c * kChunk; p < std::min(n, (c + 1) * kChunk); ++p) {
      for (std::size_t slot : {static_cast<std::size_t>(ps.material[p]), slots - 1}) {
        ConservedSums& s = partial[c * slots + slot];
        const double m = ps.mass[p];
        s.mass += m;
        s.momentum_x += m * ps.u[p];
        s.momentum_y += m * ps.w[p];
        s.kinetic_energy += 0.5 * m * (ps.u[p] * ps.u[p] + ps.w[p] * ps.w[p]);
        s.internal_energy += m * ps.energy[p];
        s.x_lo = std::min(s.x_lo, ps.x[p]);
        s.x_hi = std::max(s.x_hi, ps.x[p]);
        s.y_lo = std::min(s.y_lo, ps.y[p]);
        s.y_hi = std::max(s.y_hi, ps.y[p]);
        s.particles += 1;
      }
    }
  }
  std::vector<ConservedSums> total(slots);
  for (auto& s : total) s.x_lo = s.y_lo = kInf, s.x_hi = s.y_hi = -kInf;
  for (std::size_t c = 0; c < chunks; ++c)
    for (std::size_t k = 0; k < slots; ++k) {
      const auto& a = partial[c * slots + k];
      auto& s = total[k];
      s.mass += a.mass;
      s.momentum_x += a.momentum_x;
      s.momentum_y += a.momentum_y;
      s.kinetic_energy += a.kinetic_energy;
      s.internal_energy += a.internal_energy;
      s.x_lo = std::min(s.x_lo, a.x_lo);
      s.x_hi = std::max(s.x_hi, a.x_hi);
      s.y_lo = std::min(s.y_lo, a.y_lo);
      s.y_hi = std::max(s.y_hi, a.y_hi);
      s.particles += a.particles;
    }
  return total;
}

void sum_over_ranks(std::vector<ConservedSums>& sums, const Communicator& comm) {
  if (!comm.distributed()) return;
  std::vector<double> added, lowest, highest;
  for (const auto& s : sums) {
    added.insert(added.end(), {s.mass, s.momentum_x, s.momentum_y, s.kinetic_energy, s.internal_energy,
                               static_cast<double>(s.particles)});
    lowest.insert(lowest.end(), {s.x_lo, s.y_lo});
    highest.insert(highest.end(), {s.x_hi, s.y_hi});
  }
  comm.sum(std::span<double>(added));
  comm.min(std::span<double>(lowest));
  comm.max(std::span<double>(highest));
  for (std::size_t k = 0; k < sums.size(); ++k) {
    auto& s = sums[k];
    const double* a = &added[6 * k];
    s.mass = a[0], s.momentum_x = a[1], s.momentum_y = a[2], s.kinetic_energy = a[3], s.internal_energy = a[4];
    s.particles = static_cast<long>(a[5]);
    s.x_lo = lowest[2 * k], s.y_lo = lowest[2 * k + 1];
    s.x_hi = highest[2 * k], s.y_hi = highest[2 * k + 1];
  }
}

}  // namespace inchm
