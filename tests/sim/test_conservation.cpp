// Conservation by construction (M4): in a closed box of walls, total energy stays constant to
// round-off, mass exactly, and momentum changes only by the wall reaction impulse.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "sim/diagnostics.hpp"
#include "support/scene_fixture.hpp"

namespace inchm {
namespace {

struct Variant {
  std::string geometry;
  std::vector<std::string> overrides;
};

class ClosedBox : public ::testing::TestWithParam<Variant> {};

/// Each particle's mass, in id order (independent of the store's order).
std::vector<double> mass_by_id(const ParticleStore& ps) {
  std::vector<double> m(ps.size());
  for (std::size_t p = 0; p < ps.size(); ++p) m[static_cast<std::size_t>(ps.id[p])] = ps.mass[p];
  return m;
}

TEST_P(ClosedBox, ConservesMassMomentumAndEnergyOver1000Steps) {
  const auto& v = GetParam();
  const auto scene = testing::scene_from_text(testing::colliding_box_scene(v.geometry), v.overrides);
  Simulation sim(scene);
  seed_particles(sim);
  const auto start = conserved_sums(sim.particles, 2).back();
  const auto start_mass_by_id = mass_by_id(sim.particles);
  const Baseline base = baseline_of(sim);
  // Momentum balance holds only up to the round-off of sums of large, cancelling node forces
  // and wall reactions; their summed magnitude is the scale it is measured against.
  testing::ForceImpulse force_impulse;
  testing::advance(sim, 1000, force_impulse);
  const auto end = conserved_sums(sim.particles, 2).back();

  // The run must have done something: kinetic energy exchanged with internal energy.
  EXPECT_GT(std::abs(end.kinetic_energy - start.kinetic_energy), 1e-3 * start.total_energy());
  // Every particle keeps its mass exactly; the total's last bit depends on the summation order,
  // which numerics.sort_interval changes, and on particle splitting (numerics.split_volume: the
  // gas behind the disc expands past a cell per particle), whose children share the mass.
  const bool split = sim.ledger["split_particles"] > 0.0;
  // each split adds three children (the split-off variants keep the exact per-id check)
  EXPECT_EQ(static_cast<double>(sim.particles.size()),
            static_cast<double>(start_mass_by_id.size()) + 3.0 * sim.ledger["split_particles"]);
  if (!split) EXPECT_EQ(mass_by_id(sim.particles), start_mass_by_id);
  if (scene.numerics.integer("sort_interval") == 0 && !split) EXPECT_EQ(end.mass, start.mass);
  else  // each order's sum is within (n - 1) u sum of the exact one (u = eps / 2): two orders within 2 (n - 1) u sum
    EXPECT_NEAR(end.mass, start.mass,
                static_cast<double>(sim.particles.size() - 1) * std::numeric_limits<double>::epsilon() * start.mass);
  // Pure FLIP never needs the energy floor here; with PIC smoothing returned to internal energy
  // the per-particle share can be negative, and any floor applied is booked in the ledger.
  // Known weakness: in the axisymmetric collision a particle next to the axis, squeezed and
  // re-expanded, needs the floor a few times; it is counted and booked, and the balance holds.
  if (scene.numerics.real("flip") == 1.0 && v.geometry == "planar") EXPECT_EQ(sim.ledger["energy_floor_count"], 0);
  EXPECT_LE(std::abs(testing::balance_now(sim, base).energy_imbalance) / start.total_energy(), 1e-12);
  // Fixed walls do no work.
  EXPECT_LE(std::abs(sim.ledger["boundary_work"]) / start.total_energy(), 1e-13);
  // Momentum along x changes only by the wall impulse; in axisymmetric geometry radial
  // momentum is not a conserved quantity, so only x is checked there.
  const double px_scale = force_impulse.total + sim.ledger["boundary_impulse_magnitude"];
  const auto& l = sim.ledger;
  EXPECT_LE(std::abs(balance_residual(end.momentum_x, start.momentum_x, l, Budget::MomentumX)) / px_scale, 1e-12);
  if (v.geometry == "planar")
    EXPECT_LE(std::abs(balance_residual(end.momentum_y, start.momentum_y, l, Budget::MomentumY)) / px_scale, 1e-12);
}

INSTANTIATE_TEST_SUITE_P(
    Variants, ClosedBox,
    ::testing::Values(Variant{"planar", {}}, Variant{"axisymmetric", {}},
                      Variant{"planar", {"numerics.split_volume=0"}},
                      Variant{"axisymmetric", {"numerics.split_volume=0"}}, Variant{"planar", {"numerics.flip=0.9"}},
                      Variant{"planar", {"numerics.flip=0.9", "numerics.smoothing_energy=ledger"}},
                      Variant{"planar", {"numerics.time_centred_pressure=false"}},
                      Variant{"planar", {"numerics.sort_interval=7"}},
                      Variant{"axisymmetric", {"numerics.sort_interval=7"}},
                      Variant{"planar", {"numerics.half_step_velocity=reprojected"}},
                      Variant{"axisymmetric", {"numerics.half_step_velocity=reprojected"}},
                      Variant{"planar", {"numerics.flip=0.9", "numerics.half_step_velocity=reprojected"}},
                      Variant{"planar", {"numerics.flip_in_shocks=0.7", "numerics.state_smoothing=0.3"}},
                      Variant{"axisymmetric", {"numerics.flip_in_shocks=0.7", "numerics.state_smoothing=0.3"}},
                      Variant{"planar", {"numerics.flip_in_shocks=0.7", "numerics.smoothing_energy=ledger"}}),
    [](const auto& info) { return "v" + std::to_string(info.index) + "_" + info.param.geometry; });

TEST(ClosedBoxLedger, SmoothingToLedgerIsBookedAndPositive) {
  const auto scene = testing::scene_from_text(testing::colliding_box_scene("planar"),
                                              {"numerics.flip=0.9", "numerics.smoothing_energy=ledger"});
  Simulation sim(scene);
  seed_particles(sim);
  testing::advance(sim, 300);
  EXPECT_GT(sim.ledger["smoothing_to_ledger"], 0.0);
  EXPECT_EQ(sim.ledger["smoothing_to_ledger"], sim.ledger["smoothing_dissipation"]);
}

// No boundary acts: a pressurised blob expanding into empty space inside an outflow box.
// Momentum must then be conserved to round-off with no ledger term at all.
TEST(FreeExpansion, MomentumAndEnergyConservedWithNoExternalForce) {
  const std::string text = R"([run]
end_time = 10.0
[grid]
x_min = 0.0
x_max = 2.0
y_min = 0.0
y_max = 2.0
cell = 0.03125
[boundaries]
x_min = "outflow"
x_max = "outflow"
y_min = "outflow"
y_max = "outflow"
[[materials]]
name = "gas"
[materials.eos]
type = "ideal_gas"
[[bodies]]
material = "gas"
density = 1.0
pressure = 0.2
velocity = [0.3, -0.1]
[bodies.shape]
type = "disc"
centre = [0.95, 1.0]
radius = 0.2
)";
  const auto scene = testing::scene_from_text(text);
  Simulation sim(scene);
  seed_particles(sim);
  const auto start = conserved_sums(sim.particles, 1).back();
  testing::advance(sim, 40);
  const auto end = conserved_sums(sim.particles, 1).back();
  ASSERT_EQ(sim.ledger["outflow_mass"], 0.0);                 // nothing reached the sides
  EXPECT_GT(end.kinetic_energy, 1.2 * start.kinetic_energy);  // it did expand
  const double scale = start.mass * 0.3;
  EXPECT_LE(std::abs(end.momentum_x - start.momentum_x) / scale, 1e-13);
  EXPECT_LE(std::abs(end.momentum_y - start.momentum_y) / scale, 1e-13);
  EXPECT_LE(std::abs(end.total_energy() - start.total_energy()) / start.total_energy(), 1e-12);
}

// A piston drives a shock into gas; the piston's work is the only ledger term. Both half-step
// velocities must close the balance; the re-projected one needs the held components exactly as
// advance_nodes held them, after the face has moved (stages/constraints.hpp held_bits).
TEST(PistonWork, EnergyBalanceClosesForBothHalfStepVelocities) {
  const std::string text = R"([run]
end_time = 0.2
[grid]
x_min = 0.0
x_max = 1.0
y_min = 0.0
y_max = 0.0625
cell = 0.015625
[boundaries]
x_min = "piston"
x_min_velocity = 0.5
[[materials]]
name = "gas"
[materials.eos]
type = "ideal_gas"
[[bodies]]
material = "gas"
density = 1.0
pressure = 1.0
[bodies.shape]
type = "rectangle"
x_min = 0.0
x_max = 1.0
y_min = 0.0
y_max = 0.0625
)";
  for (const std::string mode : {"grid", "reprojected"}) {
    const auto scene = testing::scene_from_text(text, {"numerics.half_step_velocity=" + mode});
    Simulation sim(scene);
    seed_particles(sim);
    const auto start = conserved_sums(sim.particles, 1).back();
    const Baseline base = baseline_of(sim);
    testing::advance(sim, 150);
    const double work = sim.ledger["boundary_work"];
    EXPECT_GT(work, 0.05 * start.total_energy()) << mode;  // the piston did work
    const double drift = std::abs(testing::balance_now(sim, base).energy_imbalance) / start.total_energy();
    EXPECT_LE(drift, 1e-12) << mode;
    if (mode == "reprojected") EXPECT_EQ(sim.ledger["transfer_mismatch"], 0.0);
    std::cout << "[ measured ] piston, half step " << mode << ": work / E0 " << work / start.total_energy()
              << ", energy drift " << drift << "\n";
  }
}

TEST(Determinism, SameInputSameThreadsSameBits) {
  const auto scene = testing::scene_from_text(testing::colliding_box_scene("planar"));
  auto run = [&] {
    Simulation sim(scene);
    seed_particles(sim);
    testing::advance(sim, 100);
    return sim.particles;
  };
  const auto a = run();
  const auto b = run();
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t p = 0; p < a.size(); ++p) {
    ASSERT_EQ(a.x[p], b.x[p]);
    ASSERT_EQ(a.u[p], b.u[p]);
    ASSERT_EQ(a.energy[p], b.energy[p]);
  }
}

}  // namespace
}  // namespace inchm

namespace inchm {
namespace {

TEST(Balance, AxisymmetricMomentumErrorIsTheAxialResidualAlone) {
  // Hoop stress changes the radial sum of m v_y physically: the error must not count it there.
  Ledger l;
  for (const auto& t : core_ledger_terms()) l.add(t);
  Baseline base{1.0, 2.0, 3.0, 10.0, 1.0};
  ConservedSums now;
  now.mass = 1.0;
  now.momentum_x = 2.0 + 3e-13;
  now.momentum_y = 3.5;
  const Balance planar = balance(now, l, base, false);
  const Balance axi = balance(now, l, base, true);
  EXPECT_EQ(axi.momentum_residual_x, now.momentum_x - base.momentum_x);  // no ledger terms booked
  EXPECT_EQ(axi.momentum_error, std::abs(axi.momentum_residual_x));
  EXPECT_NEAR(planar.momentum_error, 0.5, 1e-12);
  EXPECT_DOUBLE_EQ(axi.momentum_residual_y, 0.5);
  EXPECT_EQ(axi.momentum_residual_x, planar.momentum_residual_x);
}

}  // namespace
}  // namespace inchm
