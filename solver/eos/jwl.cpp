#include "eos/jwl.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

#include "eos/state_batch.hpp"

namespace inchm {

const scene::BlockSpec& Jwl::spec() {
  using scene::key::choice, scene::key::quantity;
  static const scene::BlockSpec s{
      "materials.eos (type = \"jwl\")",
      "Jones-Wilkins-Lee detonation products: P = A (1 - omega/(R1 V)) exp(-R1 V) + B (1 - omega/(R2 V)) "
      "exp(-R2 V) + omega rho E, V = rho0 / rho. With a [detonation] block the explosive's chemical energy is "
      "released into E as the front passes.",
      {choice("type", "\"jwl\"", {"jwl"}, "EOS model name"),
       quantity("rho0", "", units::density(), "unreacted explosive density (e.g. \"1.63 g/cm3\")", "> 0"),
       quantity("a", "", units::pressure(), "A (e.g. \"371.2 GPa\")", ">= 0"),
       quantity("b", "", units::pressure(), "B (e.g. \"3.231 GPa\")", ">= 0"),
       quantity("r1", "", units::dimensionless(), "R1", "> 0"), quantity("r2", "", units::dimensionless(), "R2", "> 0"),
       quantity("omega", "", units::dimensionless(), "Grueneisen coefficient omega of the products", "> 0")}};
  return s;
}

std::unique_ptr<Eos> Jwl::make(const scene::Block& block) {
  return std::make_unique<Jwl>(block.real("rho0"), block.real("a"), block.real("b"), block.real("r1"), block.real("r2"),
                               block.real("omega"));
}

void Jwl::cold(double rho, double& p, double& dp_drho) const {
  const double v = rho0_ / rho;
  p = 0.0, dp_drho = 0.0;
  for (const auto& [a, r] : {std::pair{a_, r1_}, std::pair{b_, r2_}}) {
    const double ex = a * std::exp(-r * v);
    p += ex * (1.0 - omega_ / (r * v));
    // d/dV of A (1 - omega/(R V)) e^{-R V} = A e^{-R V} (omega/(R V^2) - R + omega/V); dV/drho = -V/rho.
    dp_drho -= (v / rho) * ex * (omega_ / (r * v * v) - r + omega_ / v);
  }
}

void Jwl::state(double rho, double e, double& p, double& c2) const {
  double pc = 0, dpc = 0;
  cold(rho, pc, dpc);
  p = pc + omega_ * rho * e;
  c2 = dpc + omega_ * e + omega_ * p / rho;
}

double Jwl::energy_from_pressure(double rho, double p) const {
  double pc = 0, dpc = 0;
  cold(rho, pc, dpc);
  return (p - pc) / (omega_ * rho);
}

void Jwl::evaluate(const EosBatch& b) const { evaluate_state_batch(*this, b); }

}  // namespace inchm
