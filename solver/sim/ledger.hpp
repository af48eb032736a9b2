#pragma once
/// @file ledger.hpp
/// @brief Running totals that make the energy balance auditable in open problems.
///
/// Closed box: total energy = initial. Open problem:
///   E_total(t) = E_total(0) + boundary_work - outflow_energy - smoothing_to_ledger
///                + energy_floor_added + body_force_work + contact_work + contact_heat.
/// The FLIP transfer mismatch is always returned to internal energy; its total is reported so
/// the size of the correction is visible.

namespace inchm {

struct Ledger {
  double boundary_work = 0;       ///< work done on the material by walls and pistons [g cm^2/us^2]
  double boundary_impulse_x = 0;  ///< impulse of wall and piston reactions [g cm/us]
  double boundary_impulse_y = 0;
  double boundary_impulse_magnitude = 0;  ///< sum of |reaction impulse| over nodes and steps (round-off scale)
  double friction_work = 0;          ///< the part of boundary_work done by wall friction (< 0: kinetic energy lost)
  double smoothing_dissipation = 0;  ///< kinetic energy removed by PIC velocity smoothing
  double smoothing_to_ledger = 0;    ///< the part of it not returned to internal energy
  double transfer_mismatch = 0;      ///< FLIP grid-to-particle kinetic energy mismatch, returned to E
  double outflow_mass = 0;           ///< [g]
  double outflow_momentum_x = 0, outflow_momentum_y = 0;
  double outflow_energy = 0;      ///< kinetic + internal energy carried out
  long energy_floor_count = 0;    ///< times a particle's negative E was raised to 0 (counted, never hidden)
  double energy_floor_added = 0;  ///< internal energy those floors added
  double body_force_work = 0;     ///< work of the body force, dt sum_i f_body,i . v_i^{n+1/2}
  double body_force_impulse_x = 0, body_force_impulse_y = 0;  ///< dt sum_i f_body,i [g cm/us]
  /// Contact (M6): kinetic energy the contact corrections added to the grid (< 0: removed); with
  /// [contact] heat = "internal" the same amount is given back as internal energy (contact_heat)
  /// and it is not part of the balance; with heat = "ledger" it is (like boundary_work).
  double contact_work = 0;
  double contact_heat = 0;              ///< internal energy given to particles by the contact
  double contact_impulse_residual = 0;  ///< |sum of the contact's momentum changes| (round-off scale)
};

}  // namespace inchm
