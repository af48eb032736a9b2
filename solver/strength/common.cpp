// Keys shared by every strength model: elastic constants and the M14 viscoplastic terms.
#include <cmath>

#include "strength/strength.hpp"

namespace inchm::strength_keys {

scene::BlockSpec model_spec(const std::string& type, const std::string& doc, std::vector<scene::KeySpec> own) {
  using scene::key::choice, scene::key::quantity;
  std::vector<scene::KeySpec> keys{
      choice("type", "", {type}, "strength model name"),
      // 0 means "not given" for both elastic keys (an effective scene lists both), so 0 is in range.
      quantity("shear_modulus", "0", units::pressure(), "G0; 0 = derive it from poisson_ratio", ">= 0"),
      quantity("poisson_ratio", "0", units::dimensionless(),
               "nu: G0 = 3 K (1 - 2 nu) / (2 (1 + nu)) with K = rho0 c0^2 of the EOS; 0 = give shear_modulus",
               "[0, 0.5)"),
      // A negative viscosity would create energy.
      quantity("lambda1", "0", units::viscosity(),
               "M14 bulk viscosity: pressure -(lambda1/3) div v added to the viscous pressure", ">= 0"),
      quantity("lambda2", "0", units::viscosity(),
               "M14 shear viscosity: lambda2 dev D added to the deviator used in force and work", ">= 0")};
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
    c.shear_modulus = g;
  } else {
    const double k = eos.reference_bulk_modulus();
    if (!(k > 0.0))
      block.fail("poisson_ratio", "needs an EOS with a reference bulk modulus rho0 c0^2 (e.g. mie_gruneisen); \"" +
                                      eos.name() + "\" has none: give shear_modulus");
    c.shear_modulus = 3.0 * k * (1.0 - 2.0 * nu) / (2.0 * (1.0 + nu));
  }
  c.lambda1 = block.real("lambda1");
  c.lambda2 = block.real("lambda2");
  return c;
}

std::vector<scene::KeySpec> thermal_keys() {
  using scene::key::quantity;
  return {
      quantity("room_temperature", "300", units::temperature(),
               "T_room [K]: the temperature at E = 0; T = T_room + E / c_v", ">= 0"),
      quantity("specific_heat", "", units::specific_heat(), "c_v in T = T_room + E / c_v (e.g. \"477 J/kg/K\")", "> 0"),
      quantity("melt_temperature", "", units::temperature(),
               "T_melt [K]: no strength at or above it (> room_temperature)")};
}

Thermal read_thermal(const scene::Block& block) {
  Thermal t;
  t.room = block.real("room_temperature");
  t.inv_cv = 1.0 / block.real("specific_heat");
  t.melt = block.real("melt_temperature");
  if (!(t.melt > t.room)) block.fail("melt_temperature", "must be above room_temperature");
  return t;
}

}  // namespace inchm::strength_keys
