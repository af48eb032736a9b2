#pragma once
/// @file ledger.hpp
/// @brief Running totals that make the mass, momentum and energy balances auditable in open
/// problems, each term declared once.
///
/// A term is declared once (name, unit, doc, the balance it enters and with which sign); that
/// one table drives the balance (sim/balance.hpp), the history.csv columns, the snapshot
/// attributes "ledger_<name>", the restart, summary.json's "ledger" object and the unit tests'
/// balance helper. The core terms are core_ledger_terms(); a process declares its own in its
/// ProcessSpec (processes/process.hpp). Every known term is registered in every run (zero when
/// its process is off), so the output columns do not depend on the scene; a restart requires
/// the terms of the processes the scene runs.
///
/// Closed box: total energy = initial. Open problem (the Energy terms, in declaration order):
///   E_total(t) = E_total(0) + boundary_work - outflow_energy - smoothing_to_ledger
///                + energy_floor_added + body_force_work + contact_work + contact_heat.
/// The FLIP transfer mismatch is always returned to internal energy; its total is reported so
/// the size of the correction is visible.

#include <string>
#include <string_view>
#include <vector>

namespace inchm {

/// The balance a ledger term enters.
enum class Budget { None, Mass, MomentumX, MomentumY, Energy };

/// One running total, declared once.
struct LedgerTerm {
  LedgerTerm() = default;
  LedgerTerm(std::string name_, std::string unit_, std::string doc_, Budget budget_ = Budget::None, int sign_ = 0,
             bool count_ = false, std::string owner_ = "")
      : name(std::move(name_)),
        unit(std::move(unit_)),
        doc(std::move(doc_)),
        budget(budget_),
        sign(sign_),
        count(count_),
        owner(std::move(owner_)) {}
  std::string name;  ///< history.csv column, summary.json "ledger" key, snapshot attribute "ledger_" + name
  std::string unit;  ///< e.g. "g cm^2/us^2"
  std::string doc;
  Budget budget = Budget::None;  ///< None: a diagnostic (a part of another term, a round-off scale, a count)
  /// +1: brought into the system from outside (expected = initial + term); -1: carried out of it
  /// (expected = initial - term). Unused for Budget::None.
  int sign = 0;
  bool count = false;  ///< an integer count (written as one)
  std::string owner;   ///< the process that books it ("" for the core scheme)
};

/// The core scheme's terms: boundaries (walls, pistons, friction), outflow, velocity smoothing,
/// the FLIP transfer and the energy floor.
const std::vector<LedgerTerm>& core_ledger_terms();

/// The running totals of one run: one double per registered term.
class Ledger {
 public:
  /// Register a term (its value starts at 0); a name may be registered once.
  void add(LedgerTerm term);
  /// The running total of a term by name; an unknown name is a programming error (std::logic_error).
  double& operator[](std::string_view name) { return values_[slot(name)]; }
  double operator[](std::string_view name) const { return values_[slot(name)]; }
  const std::vector<LedgerTerm>& terms() const { return terms_; }
  /// Values in the order of terms().
  std::vector<double>& values() { return values_; }
  const std::vector<double>& values() const { return values_; }
  bool has(std::string_view name) const;
  /// The term's place in terms() and values(); an unknown name is a programming error.
  std::size_t slot(std::string_view name) const;

 private:
  std::vector<LedgerTerm> terms_;
  std::vector<double> values_;
};

}  // namespace inchm
