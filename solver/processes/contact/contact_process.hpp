#pragma once
/// @file contact_process.hpp
/// @brief Contact between bodies (M6): scene block [contact]; every body moves on its own
/// velocity field (a layer of the node arrays, grid/grid.hpp); stages project_with_mass_gradient
/// (in place of project_to_grid), resolve_contact (after advance_nodes) and, with heat = "internal",
/// contact_heating (after update_particles); ledger terms contact_work, contact_heat,
/// contact_impulse_residual; dataset velocity_field (the body each particle moves with).

#include "processes/process.hpp"

namespace inchm {

ProcessSpec contact_process();

/// Contact's stages (processes/contact/contact_stages.cpp).
/// project_to_grid plus sum_p m_p grad S_ip per field (the bodies' interface normals), in one pass.
void project_with_mass_gradient(Simulation& sim);
void resolve_contact(Simulation& sim);  ///< approaching normal velocities equalised, friction
void contact_heating(Simulation& sim);  ///< the contact's kinetic-energy loss into the particles' E

}  // namespace inchm
