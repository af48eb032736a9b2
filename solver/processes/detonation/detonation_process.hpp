#pragma once
/// @file detonation_process.hpp
/// @brief Detonation at constant velocity (M17): a programmed burn, `[detonation]`.
///
/// The front is prescribed, not computed: each particle of the explosive material lights at
///     t_L = t0 + d / D,
/// d the straight-line distance of its initial centre from the nearest initiation point or
/// segment (Huygens' construction in an explosive the front crosses in straight lines), or with
/// lighting = "around_obstacles" the geodesic distance through the explosive only (the front goes
/// around inert material: fast marching on the grid, lighting.hpp), D the detonation speed. Its
/// burn fraction
///     F = clamp((t - t_L) D / (ramp_cells h), 0, 1)
/// rises over ramp_cells cells of the front's travel; its pressure is F times the products' EOS
/// P(rho, E) (the material's EOS, e.g. JWL or an ideal gas), its sound speed the products'. As F
/// rises the chemical energy is released into the internal energy, dE = q dF, and booked in the
/// ledger (detonation_energy): total energy = initial + released, to the conservation gates.
///
/// When: the burn stage before pressure_at_n, so the step's predictor and its EOS evaluations see
/// F at the step's end (t^{n+1}) and the energy released in it; a time-step limit dt <= cfl h / D
/// after choose_time_step (the front crosses at most cfl of a cell a step).
/// Why F scales P and not the energy: a programmed burn's ramp stands for the reaction zone; the
/// state behind it tends to the Chapman–Jouguet state of the products as h -> 0 when q is the
/// products' energy for a CJ detonation at D (verification/detonation/).
/// Fields: lighting_time (t_L [us], -1 outside the explosive), burn_fraction (F [1]); both in
/// the snapshots, so a restart continues bit for bit.

#include "processes/process.hpp"

namespace inchm {

ProcessSpec detonation_process();

/// The straight-line distance from (x, y) to the nearest of the points (flat x, y pairs) and
/// segments (flat x0, y0, x1, y1 quadruples) [cm].
double distance_to_initiation(double x, double y, const std::vector<double>& points,
                              const std::vector<double>& segments);

}  // namespace inchm
