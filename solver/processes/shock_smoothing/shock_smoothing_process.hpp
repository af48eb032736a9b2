#pragma once
/// @file shock_smoothing_process.hpp
/// @brief M5 velocity smoothing in shocks (numerics.flip_in_shocks < 1 with a viscosity): stage
/// smooth_velocity_in_shocks after update_particles (after contact_heating with contact).

#include "processes/process.hpp"

namespace inchm {

ProcessSpec shock_smoothing_process();

/// Momentum-conserving relaxation of particle velocities where q dominates (shock_smoothing_stage.cpp).
void smooth_velocity_in_shocks(Simulation& sim);

}  // namespace inchm
