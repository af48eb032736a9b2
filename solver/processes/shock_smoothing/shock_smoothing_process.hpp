#pragma once
/// @file shock_smoothing_process.hpp
/// @brief Smoothing switched on by a shock detector: the M5 velocity smoothing
/// (numerics.flip_in_shocks < 1) and the M7 energy and density smoothing
/// (numerics.state_smoothing > 0), with a viscosity. Stages after update_particles (after
/// contact_heating with contact): detect_shocks, then smooth_velocity_in_shocks and
/// smooth_state_in_shocks (before the EOS).

#include <algorithm>
#include <cmath>
#include <vector>

#include "processes/process.hpp"

namespace inchm {

class Simulation;

ProcessSpec shock_smoothing_process();

/// The detector's per-particle output for this step.
struct ShockSwitch {
  /// front_p = min(1, (q / (q + |P|)) / shock_share): on inside a shock front.
  std::vector<double>* front;
  /// wake_p = max(front_p, wake_p exp(-1 / shock_wake_steps)): on in the front and for a few
  /// steps after it has passed (carried from step to step; in snapshots as shock_wake).
  std::vector<double>* wake;
};

/// The flow's speed scale, cfl h / dt_stable [cm/us]: what round-off is measured against where a
/// particle's own speed is zero (shock_detector.cpp).
double flow_speed_scale(const Simulation& sim);

/// Departures below this share of round_off_speed are round-off, not a shock or noise: a velocity
/// jump across a cell (the shock switch) or a particle velocity outside its nodes' range (quiet
/// FLIP). Without the floor a cold gas (c = 0) switched both on at random particles.
constexpr double kRoundOffShare = 1e-6;

/// The speed a departure is measured against: the particle's flow and sound speed, or the flow's
/// scale (flow_speed_scale) where that is larger [cm/us].
inline double round_off_speed(double u, double w, double c, double flow_speed) {
  return std::max(std::hypot(u, w) + c, flow_speed);
}

/// Updates the switch (shock_detector.cpp).
void detect_shocks(Simulation& sim, const ShockSwitch& sw);

/// Momentum-conserving relaxation of particle velocities towards their node means where the
/// wake switch is on; the kinetic energy it removes goes to each particle's internal energy by
/// an exact, non-negative local split (velocity_smoothing_stage.cpp).
void smooth_velocity_in_shocks(Simulation& sim, const ShockSwitch& sw);

/// Relaxation of the fluid particles' specific volume and internal energy towards their node
/// means behind the front, keeping the total volume and energy (state_smoothing_stage.cpp).
void smooth_state_in_shocks(Simulation& sim, const ShockSwitch& sw);

}  // namespace inchm
