// Coulomb friction of a rigid wall (boundaries.<side>_friction): an elastic steel block slides
// along the y_min wall while pressed into it. At every wall node the tangential impulse obeys
// |J_t| <= mu J_n and opposes the slip (or stops it); the kinetic energy friction takes is
// booked (friction_work, inside boundary_work), so the energy balance closes to round-off;
// free slip (mu = 0) gives no tangential impulse at all.
#include <gtest/gtest.h>

#include <cmath>

#include "sim/diagnostics.hpp"
#include "support/scene_fixture.hpp"

namespace inchm {
namespace {

std::string sliding_block(double mu) {
  return R"([run]
end_time = 100.0
[grid]
x_min = 0.0
x_max = 2.0
y_min = 0.0
y_max = 0.5
cell = 0.03125
[boundaries]
y_min_friction = )" +
         std::to_string(mu) + R"(
[[materials]]
name = "steel"
[materials.eos]
type = "mie_gruneisen"
rho0 = "7.85 g/cm3"
c0 = "4.67 km/s"
n = 5
gruneisen = 2
[materials.strength]
type = "ideal_elastoplastic"
yield_strength = "10 GPa"
poisson_ratio = 0.28
[[bodies]]
material = "steel"
density = "7.85 g/cm3"
velocity = ["300 m/s", "-50 m/s"]
[bodies.shape]
type = "rectangle"
x_min = 0.25
x_max = 0.75
y_min = 0.0
y_max = 0.25
)";
}

struct Outcome {
  double energy_drift, friction_work, boundary_work, kinetic0, momentum_x_change, impulse_x, impulse_scale;
  double sum_jt, sum_jn_pushing;
  long sliding_nodes = 0, sticking_nodes = 0, violations = 0;
};

Outcome run(double mu, int steps, const std::vector<std::string>& overrides = {}) {
  const auto scene = testing::scene_from_text(sliding_block(mu), overrides);
  Simulation sim(scene);
  seed_particles(sim);
  const auto start = conserved_sums(sim.particles, 1).back();
  const Baseline base = baseline_of(sim);
  Outcome o{};
  const Grid& g = sim.grid;
  testing::advance(sim, steps, [&](const Simulation&, const Stage& stage) {
    if (stage.name != "advance_nodes") return;
    // The wall nodes (on or behind y = 0): J_n = -dt f_y (their dv_y is 0), J_t = m dv_x - dt f_x.
    for (int j = -Grid::kGhost; j <= 0; ++j)
      for (int i = 0; i <= g.cells_x(); ++i) {
        const std::size_t n = g.index(i, j);
        if (!(g.mass[n] > 0.0)) continue;
        const double jn = -sim.dt * g.force_y[n], jt = g.mass[n] * g.delta_x[n] - sim.dt * g.force_x[n];
        const double tol = 1e-12 * (std::abs(jn) + std::abs(sim.dt * g.force_x[n])) + 1e-30;
        o.sum_jt += jt;
        if (jn > 0.0) o.sum_jn_pushing += jn;
        if (std::abs(jt) > mu * std::max(jn, 0.0) + tol) ++o.violations;
        // Friction never drives the slip: after it, the slip keeps its sign or is stopped.
        const double slip_after = g.velocity_x[n] + g.delta_x[n];
        if (std::abs(jt) > tol && jt * slip_after > 0.0) ++o.violations;
        if (jn > 0.0 && mu > 0.0) (std::abs(jt) >= mu * jn - tol ? o.sliding_nodes : o.sticking_nodes) += 1;
      }
  });
  const auto end = conserved_sums(sim.particles, 1).back();
  const auto& l = sim.ledger;
  o.kinetic0 = start.kinetic_energy;
  o.energy_drift = testing::balance_now(sim, base).energy_imbalance / start.total_energy();
  o.friction_work = l["friction_work"];
  o.boundary_work = l["boundary_work"];
  o.momentum_x_change = end.momentum_x - start.momentum_x;
  o.impulse_x = l["boundary_impulse_x"];
  o.impulse_scale = l["boundary_impulse_magnitude"];
  return o;
}

TEST(WallFriction, CoulombLawAtEveryNodeAndTheEnergyBalanceCloses) {
  const double mu = 0.3;
  const auto o = run(mu, 300);
  EXPECT_EQ(o.violations, 0);
  EXPECT_GT(o.sliding_nodes, 100);  // the block slides along the wall ...
  EXPECT_GT(o.sum_jn_pushing, 0.0);
  // ... and friction takes kinetic energy: booked, and all of the walls' work (fixed walls do no
  // normal work).
  EXPECT_LT(o.friction_work, -1e-3 * o.kinetic0);
  EXPECT_NEAR(o.boundary_work, o.friction_work, 1e-13 * o.kinetic0);
  EXPECT_LE(std::abs(o.energy_drift), 1e-12);
  // Tangential momentum changes by the tangential wall impulse, which is bounded by mu times
  // the wall's push.
  EXPECT_LE(std::abs(o.momentum_x_change - o.impulse_x), 1e-12 * o.impulse_scale);
  EXPECT_NEAR(o.impulse_x, o.sum_jt, 1e-12 * o.impulse_scale);
  EXPECT_LT(o.impulse_x, 0.0);
  EXPECT_LE(std::abs(o.impulse_x), mu * o.sum_jn_pushing * (1 + 1e-12));
  std::cout << "[ measured ] mu 0.3: friction work " << o.friction_work / o.kinetic0 << " of K0, energy drift "
            << o.energy_drift << ", tangential impulse / (mu * pushing normal impulse) "
            << o.impulse_x / (mu * o.sum_jn_pushing) << ", sliding/sticking node-steps " << o.sliding_nodes << "/"
            << o.sticking_nodes << "\n";
}

TEST(WallFriction, EnergyBalanceClosesWithTheReprojectedHalfStep) {
  // numerics.half_step_velocity = "reprojected" rebooks friction's energy with v_hat
  // (processes/reprojection/reprojection_stage.cpp): the balance must still close and fixed walls do no other work.
  const auto o = run(0.3, 300, {"numerics.half_step_velocity=reprojected"});
  EXPECT_EQ(o.violations, 0);
  EXPECT_LT(o.friction_work, -1e-3 * o.kinetic0);
  EXPECT_NEAR(o.boundary_work, o.friction_work, 1e-13 * o.kinetic0);
  EXPECT_LE(std::abs(o.energy_drift), 1e-12);
  std::cout << "[ measured ] mu 0.3, reprojected half step: friction work " << o.friction_work / o.kinetic0
            << " of K0, energy drift " << o.energy_drift << "\n";
}

TEST(WallFriction, FreeSlipByDefaultHasNoTangentialImpulse) {
  const auto o = run(0.0, 300);
  EXPECT_EQ(o.friction_work, 0.0);
  EXPECT_LE(std::abs(o.impulse_x), 1e-13 * o.impulse_scale);
  EXPECT_LE(std::abs(o.energy_drift), 1e-12);
  EXPECT_LE(std::abs(o.boundary_work), 1e-13 * o.kinetic0);
}

TEST(WallFriction, OnlyWallSidesTakeAFrictionCoefficient) {
  std::string text = sliding_block(0.3);
  try {
    testing::scene_from_text(text, {"boundaries.y_min=symmetry"});
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("y_min_friction"), std::string::npos) << e.what();
  }
  EXPECT_THROW(testing::scene_from_text(text, {"boundaries.y_min_friction=-0.1"}), InputError);
}

}  // namespace
}  // namespace inchm
