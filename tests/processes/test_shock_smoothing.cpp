// The M5 velocity and M7 energy/density smoothings behind the shock switch: what each keeps
// exactly, applied directly to a shocked state of the colliding box with the switch forced on.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "processes/shock_smoothing/shock_smoothing_process.hpp"
#include "sim/diagnostics.hpp"
#include "support/scene_fixture.hpp"

namespace inchm {
namespace {

/// The colliding box after 60 steps (a shock runs through it), with both smoothings on.
Simulation shocked_box(const std::string& geometry) {
  static std::vector<scene::Scene> scenes;  // a Simulation keeps a pointer to its scene
  scenes.push_back(testing::scene_from_text(testing::colliding_box_scene(geometry),
                                            {"numerics.flip_in_shocks=0.5", "numerics.state_smoothing=0.5",
                                             "numerics.noise_smoothing=0", "numerics.split_volume=0"}));
  Simulation sim(scenes.back());
  seed_particles(sim);
  testing::advance(sim, 60);
  return sim;
}

/// The switch on everywhere: the wake 1, the front 0 (the smoothings then act at full strength).
struct ForcedSwitch {
  std::vector<double> front, wake;
  explicit ForcedSwitch(std::size_t n) : front(n, 0.0), wake(n, 1.0) {}
  ShockSwitch view() { return {&front, &wake}; }
};

double total_volume(const ParticleStore& ps) {
  double v = 0;
  for (std::size_t p = 0; p < ps.size(); ++p) v += ps.volume[p];
  return v;
}

TEST(StateSmoothing, KeepsVolumeAndEnergyAndStaysConvex) {
  for (const std::string geometry : {"planar", "axisymmetric"}) {
    auto sim = shocked_box(geometry);
    auto& ps = sim.particles;
    const auto before = conserved_sums(ps, 2).back();
    const double volume = total_volume(ps);
    const double e_min = *std::min_element(ps.energy.begin(), ps.energy.end());
    const double e_max = *std::max_element(ps.energy.begin(), ps.energy.end());
    const std::vector<double> energy0 = ps.energy;
    ForcedSwitch sw(ps.size());
    smooth_state_in_shocks(sim, sw.view());
    const auto after = conserved_sums(ps, 2).back();
    EXPECT_NEAR(after.internal_energy, before.internal_energy, 1e-14 * before.internal_energy) << geometry;
    EXPECT_NEAR(total_volume(ps), volume, 1e-14 * volume) << geometry;
    EXPECT_NE(ps.energy, energy0) << geometry;  // it did act
    for (std::size_t p = 0; p < ps.size(); ++p) {
      ASSERT_GE(ps.energy[p], e_min * (1 - 1e-14)) << geometry;  // a convex combination of old values
      ASSERT_LE(ps.energy[p], e_max * (1 + 1e-14)) << geometry;
      ASSERT_NEAR(ps.volume[p], ps.mass[p] / ps.density[p], 1e-14 * ps.volume[p]);
    }
  }
}

TEST(StateSmoothing, KeepsAUniformPressureUniform) {
  // An ideal gas at one pressure with particle-scale entropy noise: tau varies by +-4 %, E follows
  // E = P tau / (gamma - 1). The same weights for tau and E keep P exactly.
  auto sim = shocked_box("planar");
  auto& ps = sim.particles;
  const double gamma = 1.4, p0 = 0.7;
  for (std::size_t p = 0; p < ps.size(); ++p) {
    const double tau = (1.0 + 0.04 * std::sin(1.7 * static_cast<double>(p))) / 1.3;
    ps.density[p] = 1.0 / tau;
    ps.volume[p] = ps.mass[p] * tau;
    ps.energy[p] = p0 * tau / (gamma - 1.0);
  }
  const std::vector<double> density0 = ps.density;
  ForcedSwitch sw(ps.size());
  smooth_state_in_shocks(sim, sw.view());
  EXPECT_NE(ps.density, density0);
  for (std::size_t p = 0; p < ps.size(); ++p) ASSERT_NEAR((gamma - 1.0) * ps.density[p] * ps.energy[p], p0, 1e-14) << p;
}

/// Largest relative change of tau when it jumps 8x between the box's halves, smoothed with the
/// switch on everywhere and the given spread limit.
double contact_mixing(double spread_limit) {
  auto sim = shocked_box("planar");
  sim.settings.state_spread_limit = spread_limit;
  auto& ps = sim.particles;
  const double mid = 0.5;  // the box spans x in [0, 1]
  for (std::size_t p = 0; p < ps.size(); ++p) {
    const double tau = ps.x[p] < mid ? 1.0 : 8.0;
    ps.density[p] = 1.0 / tau;
    ps.volume[p] = ps.mass[p] * tau;
  }
  ForcedSwitch sw(ps.size());
  smooth_state_in_shocks(sim, sw.view());
  double worst = 0;
  for (std::size_t p = 0; p < ps.size(); ++p) {
    const double side = ps.x[p] < mid ? 1.0 : 8.0;
    worst = std::max(worst, std::abs(1.0 / ps.density[p] - side) / side);
  }
  return worst;
}

/// A gas strip of 32 x 4 cells on its start layout (four particles per cell) with one option set.
scene::Scene gas_strip(const std::string& option) {
  return testing::scene_from_text(
      "[run]\nend_time = 1.0\n[grid]\nx_min = 0.0\nx_max = 1.0\ny_min = 0.0\ny_max = 0.125\ncell = 0.03125\n"
      "[boundaries]\nx_min = \"wall\"\nx_max = \"wall\"\ny_min = \"wall\"\ny_max = \"wall\"\n"
      "[[materials]]\nname = \"gas\"\n[materials.eos]\ntype = \"ideal_gas\"\ngamma = 1.4\n"
      "[[bodies]]\nmaterial = \"gas\"\ndensity = 1.0\npressure = 1.0\n"
      "[bodies.shape]\ntype = \"rectangle\"\nx_min = 0.0\nx_max = 1.0\ny_min = 0.0\ny_max = 0.125\n",
      {option});
}

TEST(StateSmoothing, DomainsTakeTheVolumeAlongTheGradient) {
  // A gas strip on the start layout with tau varying along x only: the volume the smoothing moves
  // must stay along x. Spread over both directions (as the update's area rescale would), it
  // stretched the domains across a 1D flow until their tails reached the next node row and the
  // rows drifted apart (Sod along x: |v_y| 5e-3 at the shock).
  static const auto scene = gas_strip("numerics.state_smoothing=0.5");
  Simulation sim(scene);
  seed_particles(sim);
  auto& ps = sim.particles;
  const double quarter = 0.25 * sim.grid.h();
  for (std::size_t p = 0; p < ps.size(); ++p) {
    const double tau = 1.0 + 0.2 * std::sin(12.0 * ps.x[p]);
    ps.density[p] = 1.0 / tau;
    ps.volume[p] = ps.mass[p] * tau;
    ps.half_x[p] = ps.volume[p] / (4.0 * quarter);
  }
  locate_particles(sim);
  const std::vector<double> volume0 = ps.volume;
  ForcedSwitch sw(ps.size());
  smooth_state_in_shocks(sim, sw.view());
  EXPECT_NE(ps.volume, volume0);
  for (std::size_t p = 0; p < ps.size(); ++p) {
    ASSERT_NEAR(4.0 * ps.half_x[p] * ps.half_y[p], ps.volume[p], 1e-13 * ps.volume[p]) << p;  // planar: unit depth
    ASSERT_NEAR(ps.half_y[p], quarter, 1e-14 * quarter) << p;
  }
}

TEST(StateSmoothing, SpreadLimitKeepsAContactSharp) {
  // With the default limit (0.1) the nodes on the contact are off: one full-strength pass moves
  // the particles next to it by a few per cent of their side's tau (measured 3.4 %, from the
  // nodes one cell off the contact, where the other side's weight is small); without the limit
  // they take intermediate states.
  const double limited = contact_mixing(0.1), unlimited = contact_mixing(1e30);
  std::printf("contact mixing: limited %.4f, unlimited %.4f\n", limited, unlimited);
  EXPECT_LT(limited, 0.05);
  EXPECT_GT(unlimited, 5 * limited);
}

TEST(VelocitySmoothing, QuietFlipLeavesAResolvedFieldAloneAndDampsParticleNoise) {
  static const auto scene = gas_strip("numerics.noise_smoothing=0.5");
  Simulation sim(scene);
  seed_particles(sim);
  locate_particles(sim);
  auto& ps = sim.particles;
  // A steep but resolved velocity field: a particle lies inside the range of its nodes' means,
  // or outside it only by the O(h^2 u'') of an extremum or the one-sided mean of a wall node,
  // far below the noise level, so the switch stays (nearly) off however large the gradient
  // (measured: the largest change 1.3e-3 c, at the particle next to the wall).
  for (std::size_t p = 0; p < ps.size(); ++p) ps.u[p] = 0.3 * std::sin(6.0 * ps.x[p]), ps.w[p] = 0.0;
  const std::vector<double> resolved = ps.u;
  ForcedSwitch off(ps.size());
  std::fill(off.wake.begin(), off.wake.end(), 0.0);  // no shock: only the noise switch can act
  smooth_velocity_in_shocks(sim, off.view());
  double largest = 0;
  for (std::size_t p = 0; p < ps.size(); ++p)
    largest = std::max(largest, std::abs(ps.u[p] - resolved[p]) / ps.sound_speed[p]);
  EXPECT_LT(largest, 0.2 * sim.settings.noise_level);
  // Particle-scale noise on top (alternate particles +-5 % of the sound speed): damped.
  double before = 0, after = 0;
  for (std::size_t p = 0; p < ps.size(); ++p) ps.u[p] += (p % 2 ? 0.05 : -0.05) * ps.sound_speed[p];
  for (std::size_t p = 0; p < ps.size(); ++p) before += std::pow(ps.u[p] - resolved[p], 2);
  smooth_velocity_in_shocks(sim, off.view());
  for (std::size_t p = 0; p < ps.size(); ++p) after += std::pow(ps.u[p] - resolved[p], 2);
  EXPECT_LT(after, 0.7 * before);
}

TEST(VelocitySmoothing, KeepsMomentumAndEnergyWithNonNegativeShares) {
  for (const std::string geometry : {"planar", "axisymmetric"}) {
    auto sim = shocked_box(geometry);
    auto& ps = sim.particles;
    const auto before = conserved_sums(ps, 2).back();
    const std::vector<double> energy0 = ps.energy;
    ForcedSwitch sw(ps.size());
    smooth_velocity_in_shocks(sim, sw.view());
    const auto after = conserved_sums(ps, 2).back();
    const double scale = std::abs(before.momentum_x) + std::abs(before.momentum_y) + 1e-300;
    EXPECT_LT(after.kinetic_energy, before.kinetic_energy) << geometry;  // it did act
    EXPECT_NEAR(after.total_energy(), before.total_energy(), 1e-14 * before.total_energy()) << geometry;
    EXPECT_LE(std::abs(after.momentum_x - before.momentum_x) / scale, 1e-13) << geometry;
    EXPECT_LE(std::abs(after.momentum_y - before.momentum_y) / scale, 1e-13) << geometry;
    for (std::size_t p = 0; p < ps.size(); ++p) ASSERT_GE(ps.energy[p], energy0[p]) << geometry;  // h_p >= 0
  }
}

}  // namespace
}  // namespace inchm
