#pragma once
/// @file strength_process.hpp
/// @brief Solids (M13-M14): on when a material has [materials.strength]. Allocates the stress
/// deviator, plastic strain and its rate, Y and G; stages predict_deviator (or deviator_at_n in
/// the first-order variant), node_forces_with_deviator (in place of node_forces),
/// update_deviator (before update_particles), strength_state (after equation_of_state) and
/// strength_time_step (after choose_time_step); datasets stress_deviator, stress_deviator_tt
/// (derived), plastic_strain, plastic_strain_rate. The stages are processes/strength/strength_stages.hpp.

#include "processes/process.hpp"

namespace inchm {

ProcessSpec strength_process();

}  // namespace inchm
