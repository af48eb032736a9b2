#pragma once
/// @file diagnostics.hpp
/// @brief Conserved sums over particles (whole problem and per material).

#include <string>
#include <vector>

#include "core/communicator.hpp"
#include "particles/particle_store.hpp"

namespace inchm {

struct ConservedSums {
  double mass = 0;
  double momentum_x = 0, momentum_y = 0;
  double kinetic_energy = 0, internal_energy = 0;
  double x_lo = 0, x_hi = 0, y_lo = 0, y_hi = 0;  ///< extent of the particle centres [cm]
  long particles = 0;
  double total_energy() const { return kinetic_energy + internal_energy; }
};

/// Sums in a fixed order (fixed-size chunks, then chunks in order), so the result does not
/// depend on the thread count. Index = material, plus one more entry for the whole problem.
std::vector<ConservedSums> conserved_sums(const ParticleStore& ps, int materials);

/// The sums of every rank's particles, on every rank (nothing on one rank).
void sum_over_ranks(std::vector<ConservedSums>& sums, const Communicator& comm);

}  // namespace inchm
