#include "sim/ledger.hpp"

#include <stdexcept>

namespace inchm {

const std::vector<LedgerTerm>& core_ledger_terms() {
  // The order is the order of the history.csv columns and of the energy balance's sum (its
  // round-off): keep it.
  static const std::vector<LedgerTerm> terms{
      {"boundary_work", "g cm^2/us^2", "work done on the material by walls and pistons", Budget::Energy, +1},
      {"boundary_impulse_x", "g cm/us", "impulse of wall and piston reactions, x", Budget::MomentumX, +1},
      {"boundary_impulse_y", "g cm/us", "impulse of wall and piston reactions, y", Budget::MomentumY, +1},
      {"boundary_impulse_magnitude", "g cm/us",
       "sum of |reaction impulse| over nodes and steps (the round-off scale of the momentum balance)"},
      {"friction_work", "g cm^2/us^2", "the part of boundary_work done by wall friction (< 0: kinetic energy lost)"},
      {"outflow_mass", "g", "mass carried out through outflow sides", Budget::Mass, -1},
      {"outflow_momentum_x", "g cm/us", "momentum carried out, x", Budget::MomentumX, -1},
      {"outflow_momentum_y", "g cm/us", "momentum carried out, y", Budget::MomentumY, -1},
      {"outflow_energy", "g cm^2/us^2", "kinetic + internal energy carried out", Budget::Energy, -1},
      {"smoothing_dissipation", "g cm^2/us^2", "kinetic energy removed by PIC velocity smoothing"},
      {"smoothing_to_ledger", "g cm^2/us^2", "the part of smoothing_dissipation not returned to internal energy",
       Budget::Energy, -1},
      {"transfer_mismatch", "g cm^2/us^2", "FLIP grid-to-particle kinetic energy mismatch, returned to E"},
      {"energy_floor_added", "g cm^2/us^2", "internal energy the floors added", Budget::Energy, +1},
      {"energy_floor_count", "1", "times a particle's negative E was raised to 0 (counted, never hidden)", Budget::None,
       0, true},
  };
  return terms;
}

void Ledger::add(LedgerTerm term) {
  if (has(term.name)) throw std::logic_error("ledger term '" + term.name + "' registered twice");
  terms_.push_back(std::move(term));
  values_.push_back(0.0);
}

bool Ledger::has(std::string_view name) const {
  for (const auto& t : terms_)
    if (t.name == name) return true;
  return false;
}

std::size_t Ledger::slot(std::string_view name) const {
  for (std::size_t k = 0; k < terms_.size(); ++k)
    if (terms_[k].name == name) return k;
  throw std::logic_error("no ledger term '" + std::string(name) + "' is registered");
}

}  // namespace inchm
