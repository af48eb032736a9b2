#pragma once
/// @file body_force_process.hpp
/// @brief The body-force process: scene block [body_force] (sources/body_force.hpp), stages
/// body_force (after node_forces) and body_force_work (before update_particles), ledger terms
/// body_force_work and body_force_impulse_x/y, dataset initial_position (the labels, only for a
/// source that needs them).

#include "processes/process.hpp"

namespace inchm {

ProcessSpec body_force_process();

}  // namespace inchm
