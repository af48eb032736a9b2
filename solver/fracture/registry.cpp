// The fracture registry and what the models share: principal and equivalent stress, the
// softening key (fracture/fracture.hpp).
#include <algorithm>
#include <cmath>

#include "fracture/fracture.hpp"

namespace inchm {

const std::vector<std::pair<std::string, FractureEntry>>& fracture_registry() {
  static const std::vector<std::pair<std::string, FractureEntry>> registry{
      {"pressure_cutoff", {&PressureCutoff::spec(), &PressureCutoff::make}},
      {"tuler_butcher", {&TulerButcher::spec(), &TulerButcher::make}},
      {"johnson_cook", {&JohnsonCookFailure::spec(), &JohnsonCookFailure::make}},
      {"plastic_work", {&PlasticWork::spec(), &PlasticWork::make}},
  };
  return registry;
}

double largest_principal_stress(double pressure, double sxx, double syy, double sxy) {
  const double mean = 0.5 * (sxx + syy), half = 0.5 * (sxx - syy);
  const double in_plane = mean + std::sqrt(half * half + sxy * sxy);
  return -pressure + std::max(in_plane, -(sxx + syy));
}

double equivalent_stress(double sxx, double syy, double sxy) {
  const double stt = -(sxx + syy);
  return std::sqrt(1.5 * (sxx * sxx + syy * syy + stt * stt + 2.0 * sxy * sxy));
}

namespace fracture_keys {
scene::KeySpec softening_key() {
  return scene::key::choice("softening", "\"linear\"", {"linear", "none"},
                            "damage softening of an intact particle: \"linear\" scales its strength model's Y and G "
                            "by (1 - D); \"none\": damage only decides failure");
}
}  // namespace fracture_keys

}  // namespace inchm
