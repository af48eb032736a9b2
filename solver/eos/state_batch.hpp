#pragma once
/// @file state_batch.hpp
/// @brief The batched loop of an EOS whose state is one inline call, state(rho, e, P, c^2):
/// virtual dispatch once per material, the state per particle, c floored at 0 for the signal.

#include <algorithm>
#include <cmath>
#include <cstddef>

#include "eos/eos.hpp"

namespace inchm {

template <class Model>
void evaluate_state_batch(const Model& model, const EosBatch& b) {
  const auto& idx = *b.particles;
  const std::size_t n = idx.size();
#pragma omp parallel for schedule(static)
  for (std::size_t k = 0; k < n; ++k) {
    const auto p = static_cast<std::size_t>(idx[k]);
    double pressure = 0, c2 = 0;
    model.state(b.density[p], b.energy[p], pressure, c2);
    b.pressure[p] = pressure;
    b.sound_speed[p] = std::sqrt(std::max(0.0, c2));
  }
}

}  // namespace inchm
