#pragma once
/// @file balance.hpp
/// @brief The conservation balances of a run, from its conserved sums, its ledger and the
/// totals it started from. The driver's summary and history and the unit tests use this one
/// function, so every registered ledger term enters every balance the same way.

#include "sim/diagnostics.hpp"
#include "sim/ledger.hpp"

namespace inchm {

class Simulation;

/// The initial totals the conservation errors are measured against.
struct Baseline {
  double mass = 0, momentum_x = 0, momentum_y = 0, energy = 0;
  double momentum_scale = 0;  ///< sum_p m_p (|v_p| + c_p) at the start [g cm/us]: the momentum error's scale
};

/// The baseline of a simulation's present state, over the ranks of sim.comm().
Baseline baseline_of(const Simulation& sim);

struct Balance {
  double mass_error_rel = 0;  ///< (M + mass carried out - M0) / M0
  /// |P + carried out - P0 - brought in| [g cm/us]: both components in planar geometry, the
  /// axial (x) one alone in axisymmetric geometry, where the radial sum of m v_y changes
  /// physically (hoop stress: the tori's pressure and stress push outward), so it is no balance.
  double momentum_error = 0;
  double momentum_residual_x = 0, momentum_residual_y = 0;  ///< the signed residuals [g cm/us]
  double energy_error_rel = 0;                              ///< energy_imbalance / max(|E0|, |E|)
  double energy_imbalance = 0;  ///< E - (E0 + sum of the Energy terms with their signs) [g cm^2/us^2]
};

/// now + (what was carried out) - initial - (what was brought in) for one Budget (Mass,
/// MomentumX or MomentumY): zero when the balance closes.
double balance_residual(double now, double initial, const Ledger& ledger, Budget budget);

/// The balances: each Budget's terms with their signs, in declaration order.
Balance balance(const ConservedSums& now, const Ledger& ledger, const Baseline& base, bool axisymmetric);

}  // namespace inchm
