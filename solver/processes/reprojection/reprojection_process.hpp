#pragma once
/// @file reprojection_process.hpp
/// @brief The re-projected half-step velocity (numerics.half_step_velocity = "reprojected"):
/// stage reproject_half_step after advance_nodes (and after resolve_contact with contact).

#include <vector>

#include "processes/process.hpp"

namespace inchm {

ProcessSpec reprojection_process();

/// v^{n+1/2} = v^n + P I dv / 2 at free node components (reprojection_stage.cpp).
/// px, py: m_i (P I dv)_i per node, the process's own arrays.
void reproject_half_step(Simulation& sim, std::vector<double>& px, std::vector<double>& py);

}  // namespace inchm
