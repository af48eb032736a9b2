// Tuler-Butcher kinetic fracture (fracture/fracture.hpp): the damage integral of the stress
// above a threshold.
#include <cmath>

#include "fracture/fracture.hpp"

namespace inchm {

const scene::BlockSpec& TulerButcher::spec() {
  using scene::key::choice, scene::key::quantity;
  static const scene::BlockSpec s{
      "materials.fracture (type = \"tuler_butcher\")",
      "Kinetic fracture (Tuler & Butcher 1968, M16): D = K_acc / K with K_acc = integral of (sigma_1 - sigma_r)^lambda "
      "dt while sigma_1 > sigma_r; the particle fails at D = 1 (no tension, no shear, compression recovers). K is "
      "written as a number in integral_pressure_unit^lambda * integral_time_unit (by default GPa^lambda us).",
      {choice("type", "", {"tuler_butcher"}, "fracture model name"),
       quantity("threshold_stress", "", units::pressure(),
                "sigma_r: no damage while sigma_1 <= sigma_r (e.g. \"1 GPa\", tension positive)", ">= 0"),
       quantity("exponent", "", units::dimensionless(), "lambda in (sigma_1 - sigma_r)^lambda", "> 0"),
       quantity("critical_integral", "", units::dimensionless(),
                "K, a number in integral_pressure_unit^lambda * integral_time_unit (e.g. 0.8 with lambda = 2: "
                "0.8 GPa^2 us)",
                "> 0"),
       quantity("integral_pressure_unit", "\"1 GPa\"", units::pressure(),
                "the pressure unit K is written in (e.g. \"1 kbar\", \"1 MPa\")", "> 0"),
       quantity("integral_time_unit", "\"1 us\"", units::time(), "the time unit K is written in (e.g. \"1 s\")", "> 0"),
       choice("criterion", "\"principal_stress\"", {"principal_stress", "pressure"},
              "sigma_1: the largest principal stress of -P I + S, or -P (the same without strength)"),
       fracture_keys::softening_key()}};
  return s;
}

std::unique_ptr<FractureModel> TulerButcher::make(const scene::Block& block, const StrengthModel*) {
  TulerButcherParameters p;
  p.threshold = block.real("threshold_stress");
  p.exponent = block.real("exponent");
  // K [P_u^lambda t_u] -> [(100 GPa)^lambda us]: P_u and t_u are already in internal units.
  p.critical_integral = block.real("critical_integral") * std::pow(block.real("integral_pressure_unit"), p.exponent) *
                        block.real("integral_time_unit");
  if (!(std::isfinite(p.critical_integral) && p.critical_integral > 0.0))
    block.fail("critical_integral", "K in internal units is not a positive finite number");
  p.criterion = block.text("criterion") == "pressure" ? StressCriterion::Pressure : StressCriterion::PrincipalStress;
  p.softening = block.text("softening") == "linear";
  return std::make_unique<TulerButcher>(p);
}

double TulerButcher::damage_rate(double sigma1) const {
  const double over = sigma1 - p_.threshold;
  return over > 0.0 ? std::pow(over, p_.exponent) * inv_k_ : 0.0;
}

void TulerButcher::advance(const FractureBatch& b) const {
  const bool principal = p_.criterion == StressCriterion::PrincipalStress && b.dev_xx != nullptr;
  for (const auto p : *b.particles) {
    const double sigma1 =
        principal ? largest_principal_stress(b.pressure[p], b.dev_xx[p], b.dev_yy[p], b.dev_xy[p]) : -b.pressure[p];
    const double rate = damage_rate(sigma1);
    if (rate == 0.0) continue;
    settle_damage(b, p, b.damage[p] + rate * b.dt);
  }
}

}  // namespace inchm
