#pragma once
/// @file mixed_cells_process.hpp
/// @brief Mixed cells by the concentration method (M10), an option: `[mixed_cells] method =
/// "concentrations"` (default "none": the scheme without it, bit for bit).
///
/// Scene keys ([mixed_cells]): method ("none" | "concentrations"), min_fraction (default 0.01:
/// a material below this volume concentration in a cell is left out of the closure).
///
/// A cell is the grid cell that holds particle centres at x^n. Where two or more materials take
/// part, the cell's volumetric rate D = sum_p V_p div_p / sum_p V_p is shared among them as
/// D_k = D K_mix / K_k (K_k = rho c^2, 1 / K_mix = sum alpha_k / K_k; closure.hpp), which makes
/// their pressure increments equal and keeps the cell's volume change; each particle of k takes
/// D_k for its density and energy, and the cell pushes its nodes with one effective pressure
/// P_eff = sum_k w_k (P + q)_k, w_k = alpha_k K_mix / K_k, so that the node work equals the
/// particles' work (energy conserved to round-off). The stages (mixed_cells_process.cpp):
///   mixed_cells_at_n      after pressure_at_n: the closure at time n for the predictor
///                         (div_n := D_k^n, q from it);
///   mixed_cells_pressure  before node_forces: the closure at n+1/2, stress_half := P_eff;
///   mixed_cells_rate      before update_particles: D^{n+1/2} per cell, D_k per particle;
///   mixed_cells_update    after update_particles: E, V, rho and the domain with D_k and each
///                         particle's own P + q.
/// The time step sees the rates through div_n (choose_time_step's dt |div_n| bound), which holds
/// D_k^n in the mixed cells; a restart reads div_n from its dump, so it takes the uninterrupted
/// run's dt.
/// The cell sums are node-indexed (cell (i, j) at node (i, j)) and completed over the ranks of
/// a distributed run by the halo sums of every other scatter (stages/parallel.hpp).
/// Citation: S. M. Bakhrakh, V. F. Spiridonov, VANT ser. Mat. modelirovanie fiz. protsessov,
/// 1999, vyp. 4, pp. 32-36 (not available to us: the closure is our reading of the method's
/// family, docs/mixed_cells.md).

#include "processes/process.hpp"

namespace inchm {

ProcessSpec mixed_cells_process();

}  // namespace inchm
