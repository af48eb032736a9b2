#include "eos/ideal_gas.hpp"

#include <algorithm>
#include <cmath>

namespace inchm {

const scene::BlockSpec& IdealGas::spec() {
  using scene::key::choice, scene::key::quantity;
  static const scene::BlockSpec s{"materials.eos (type = \"ideal_gas\")",
                                  "Ideal (polytropic) gas, P = (gamma - 1) rho E.",
                                  {choice("type", "\"ideal_gas\"", {"ideal_gas"}, "EOS model name"),
                                   quantity("gamma", "1.4", units::dimensionless(), "ratio of specific heats", "> 1")}};
  return s;
}

std::unique_ptr<Eos> IdealGas::make(const scene::Block& block) {
  return std::make_unique<IdealGas>(block.real("gamma"));
}

void IdealGas::evaluate(const EosBatch& b) const {
  const auto& idx = *b.particles;
  const double gm1 = gamma_ - 1.0;
  const std::size_t n = idx.size();
#pragma omp parallel for schedule(static)
  for (std::size_t k = 0; k < n; ++k) {
    const auto p = static_cast<std::size_t>(idx[k]);
    const double pressure = gm1 * b.density[p] * b.energy[p];
    b.pressure[p] = pressure;
    b.sound_speed[p] = std::sqrt(std::max(0.0, gamma_ * pressure / b.density[p]));
  }
}

}  // namespace inchm
