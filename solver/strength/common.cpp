// Keys shared by every strength model: elastic constants and the M14 viscoplastic terms.
#include <cmath>

#include "strength/strength.hpp"

namespace inchm::strength_keys {

scene::BlockSpec model_spec(const std::string& type, const std::string& doc, std::vector<scene::KeySpec> own) {
  using scene::KeyKind;
  std::vector<scene::KeySpec> keys{
      {"type", KeyKind::Choice, "", units::dimensionless(), "strength model name", {type}},
      {"shear_modulus", KeyKind::Quantity, "0", units::pressure(), "G0; 0 = derive it from poisson_ratio", {}},
      {"poisson_ratio",
       KeyKind::Quantity,
       "0",
       units::dimensionless(),
       "nu in (0, 0.5): G0 = 3 K (1 - 2 nu) / (2 (1 + nu)) with K = rho0 c0^2 of the EOS; 0 = give shear_modulus",
       {}},
      {"lambda1",
       KeyKind::Quantity,
       "0",
       units::viscosity(),
       "M14 bulk viscosity: pressure -(lambda1/3) div v added to the viscous pressure",
       {}},
      {"lambda2",
       KeyKind::Quantity,
       "0",
       units::viscosity(),
       "M14 shear viscosity: lambda2 dev D added to the deviator used in force and work",
       {}}};
  for (auto& k : own) keys.push_back(std::move(k));
  return {"materials.strength (type = \"" + type + "\")", doc, std::move(keys)};
}

ElasticViscous read_common(const scene::Block& block, const Eos& eos) {
  ElasticViscous c;
  const double g = block.real("shear_modulus"), nu = block.real("poisson_ratio");
  // Zero means "not given" (an effective scene lists both keys, one of them 0).
  if (g != 0.0 && nu != 0.0) block.fail("poisson_ratio", "give either shear_modulus or poisson_ratio, not both");
  if (g == 0.0 && nu == 0.0) block.fail("shear_modulus", "give shear_modulus (G0) or poisson_ratio (nu)");
  if (g != 0.0) {
    if (!(g > 0.0)) block.fail("shear_modulus", "must be positive");
    c.shear_modulus = g;
  } else {
    if (!(nu > 0.0 && nu < 0.5)) block.fail("poisson_ratio", "must be in (0, 0.5)");
    const double k = eos.reference_bulk_modulus();
    if (!(k > 0.0))
      block.fail("poisson_ratio", "needs an EOS with a reference bulk modulus rho0 c0^2 (e.g. mie_gruneisen); \"" +
                                      eos.name() + "\" has none: give shear_modulus");
    c.shear_modulus = 3.0 * k * (1.0 - 2.0 * nu) / (2.0 * (1.0 + nu));
  }
  c.lambda1 = block.real("lambda1");
  c.lambda2 = block.real("lambda2");
  if (c.lambda1 < 0.0) block.fail("lambda1", "must be >= 0 (a negative viscosity creates energy)");
  if (c.lambda2 < 0.0) block.fail("lambda2", "must be >= 0 (a negative viscosity creates energy)");
  return c;
}

std::vector<scene::KeySpec> thermal_keys() {
  using scene::KeyKind;
  return {
      {"room_temperature",
       KeyKind::Quantity,
       "300",
       units::temperature(),
       "T_room [K]: the temperature at E = 0; T = T_room + E / c_v",
       {}},
      {"specific_heat",
       KeyKind::Quantity,
       "",
       units::specific_heat(),
       "c_v in T = T_room + E / c_v (e.g. \"477 J/kg/K\")",
       {}},
      {"melt_temperature", KeyKind::Quantity, "", units::temperature(), "T_melt [K]: no strength at or above it", {}}};
}

Thermal read_thermal(const scene::Block& block) {
  Thermal t;
  t.room = block.real("room_temperature");
  if (!(t.room >= 0.0)) block.fail("room_temperature", "must be >= 0 K");
  const double cv = block.real("specific_heat");
  if (!(cv > 0.0)) block.fail("specific_heat", "must be positive");
  t.inv_cv = 1.0 / cv;
  t.melt = block.real("melt_temperature");
  if (!(t.melt > t.room)) block.fail("melt_temperature", "must be above room_temperature");
  return t;
}

}  // namespace inchm::strength_keys
