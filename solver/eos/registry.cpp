#include "eos/eos.hpp"
#include "eos/ideal_gas.hpp"
#include "eos/jwl.hpp"
#include "eos/mie_gruneisen.hpp"

namespace inchm {

const std::vector<std::pair<std::string, EosEntry>>& eos_registry() {
  static const std::vector<std::pair<std::string, EosEntry>> registry{
      {"ideal_gas", {&IdealGas::spec(), &IdealGas::make}},
      {"jwl", {&Jwl::spec(), &Jwl::make}},
      {"mie_gruneisen", {&MieGruneisen::spec(), &MieGruneisen::make}},
      {"mie_gruneisen_us_up", {&MieGruneisenUsUp::spec(), &MieGruneisenUsUp::make}},
  };
  return registry;
}

}  // namespace inchm
