#include "strength/models.hpp"
#include "strength/strength.hpp"

namespace inchm {

const std::vector<std::pair<std::string, StrengthEntry>>& strength_registry() {
  static const std::vector<std::pair<std::string, StrengthEntry>> registry{
      {"ideal_elastoplastic", {&IdealElastoplastic::spec(), &IdealElastoplastic::make}},
      {"johnson_cook", {&JohnsonCook::spec(), &JohnsonCook::make}},
      {"steinberg_guinan", {&SteinbergGuinan::spec(), &SteinbergGuinan::make}},
  };
  return registry;
}

}  // namespace inchm
