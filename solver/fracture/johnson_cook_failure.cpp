// Johnson-Cook ductile failure (fracture/fracture.hpp): damage as plastic strain over the
// failure strain at the particle's triaxiality, plastic strain rate and temperature.
#include <algorithm>
#include <cmath>

#include "fracture/fracture.hpp"
#include "strength/strength.hpp"

namespace inchm {
namespace {

/// Cap on D3 sigma* in exp(): beyond it eps_f is astronomically large (no damage), and exp()
/// stays finite (deep compression with D3 < 0 would otherwise overflow).
constexpr double kMaxExponent = 300.0;

}  // namespace

const scene::BlockSpec& JohnsonCookFailure::spec() {
  using scene::key::quantity;
  const auto one = units::dimensionless();
  static const scene::BlockSpec s{
      "materials.fracture (type = \"johnson_cook\")",
      "Ductile failure (Johnson & Cook 1985, M16): D = sum d(eps_p) / eps_f, eps_f = [D1 + D2 exp(D3 sigma*)] "
      "[1 + D4 ln max(epsdot_p/epsdot_0, 1)] [1 + D5 T*], sigma* = -P / sigma_eq, T* the strength model's "
      "homologous temperature; fails at D = 1. Needs [materials.strength].",
      {scene::key::choice("type", "", {"johnson_cook"}, "fracture model name"),
       quantity("d1", "", one, "D1 (may be negative, e.g. -0.8 for 4340 steel)"), quantity("d2", "", one, "D2"),
       quantity("d3", "0", one, "D3, as published (negative for ductile metals: eps_f falls with triaxiality)"),
       quantity("d4", "0", one, "D4: strain-rate factor 1 + D4 ln max(epsdot_p / epsdot_0, 1)"),
       quantity("d5", "0", one, "D5: temperature factor 1 + D5 T* (needs a strength model with temperature)"),
       quantity("reference_strain_rate", "\"1 1/s\"", units::rate(), "epsdot_0", "> 0"),
       quantity("min_failure_strain", "0", one, "floor of eps_f (0: eps_f <= 0 fails at the first plastic increment)",
                ">= 0"),
       fracture_keys::softening_key()}};
  return s;
}

std::unique_ptr<FractureModel> JohnsonCookFailure::make(const scene::Block& block, const StrengthModel* strength) {
  if (strength == nullptr)
    block.fail("type",
               "johnson_cook failure accumulates plastic strain: the material needs a [materials.strength] block");
  JohnsonCookFailureParameters p;
  p.d1 = block.real("d1");
  p.d2 = block.real("d2");
  p.d3 = block.real("d3");
  p.d4 = block.real("d4");
  p.d5 = block.real("d5");
  p.reference_rate = block.real("reference_strain_rate");
  p.min_failure_strain = block.real("min_failure_strain");
  p.softening = block.text("softening") == "linear";
  if (const auto* t = strength->thermal()) {
    p.room_temperature = t->room;
    p.inv_cv = t->inv_cv;
    p.melt_temperature = t->melt;
  } else if (p.d5 != 0.0) {
    block.fail("d5", "needs a temperature, and strength model \"" + strength->name() +
                         "\" has none (johnson_cook and steinberg_guinan have one): give d5 = 0");
  }
  return std::make_unique<JohnsonCookFailure>(p);
}

double JohnsonCookFailure::homologous_temperature(double energy) const {
  if (p_.inv_cv == 0.0) return 0.0;
  const double t = p_.room_temperature + energy * p_.inv_cv;
  return std::clamp((t - p_.room_temperature) / (p_.melt_temperature - p_.room_temperature), 0.0, 1.0);
}

double JohnsonCookFailure::failure_strain(double triaxiality, double rate, double energy) const {
  // D3 = 0 or D2 = 0: no triaxiality dependence (and no 0 * inf from an extreme sigma*).
  const double exponent = p_.d3 != 0.0 ? std::min(p_.d3 * triaxiality, kMaxExponent) : 0.0;
  const double stress_term = p_.d2 != 0.0 ? p_.d1 + p_.d2 * std::exp(exponent) : p_.d1;
  const double ratio = rate / p_.reference_rate;
  const double rate_term = p_.d4 != 0.0 && ratio > 1.0 ? 1.0 + p_.d4 * std::log(ratio) : 1.0;
  const double thermal_term = p_.d5 != 0.0 ? 1.0 + p_.d5 * homologous_temperature(energy) : 1.0;
  return std::max(stress_term * rate_term * thermal_term, p_.min_failure_strain);
}

void JohnsonCookFailure::advance(const FractureBatch& b) const {
  if (b.plastic_strain_rate == nullptr || b.dev_xx == nullptr) return;  // no strength: no plastic flow
  for (const auto p : *b.particles) {
    const double rate = b.plastic_strain_rate[p];
    if (!(rate > 0.0)) continue;
    const double sigma_eq = equivalent_stress(b.dev_xx[p], b.dev_yy[p], b.dev_xy[p]);
    if (!(sigma_eq > 0.0)) continue;  // triaxiality undefined (melted: Y = 0)
    const double eps_f = failure_strain(-b.pressure[p] / sigma_eq, rate, b.energy[p]);
    settle_damage(b, p, eps_f > 0.0 ? b.damage[p] + rate * b.dt / eps_f : 1.0);
  }
}

}  // namespace inchm
