// The strength stages in the step (solver/processes/strength/strength_stages.cpp): plan and allocation only for
// solids, a uniform stress on a perturbed layout gives zero interior node force, a rigidly
// spinning pre-stressed body keeps its invariants through update_deviator.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "processes/strength/strength_stages.hpp"
#include "strength/deviator.hpp"
#include "support/scene_fixture.hpp"

namespace inchm {
namespace {

std::string solid_box(const std::string& geometry) {
  const bool axi = geometry == "axisymmetric";
  return std::string("[run]\nend_time = 1.0\n[grid]\ngeometry = \"") + geometry +
         "\"\nx_min = 0.0\nx_max = 1.0\ny_min = 0.0\ny_max = 1.0\ncell = 0.0625\n[boundaries]\ny_min = \"" +
         (axi ? "axis" : "wall") + R"("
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
yield_strength = "0.7 GPa"
poisson_ratio = 0.28
[[bodies]]
material = "steel"
density = "7.85 g/cm3"
pressure = "1 GPa"
[bodies.shape]
type = "rectangle"
x_min = 0.0
x_max = 1.0
y_min = 0.0
y_max = 1.0
)";
}

std::vector<std::string> names(const Simulation& sim) {
  std::vector<std::string> out;
  for (const auto& st : sim.plan) out.push_back(st.name);
  return out;
}

TEST(StrengthPlan, SolidSceneGetsTheStrengthStagesAndFieldsGasSceneNone) {
  const auto solid_scene = testing::scene_from_text(solid_box("planar"));
  Simulation solid(solid_scene);
  const std::vector<std::string> expected{"locate_particles",
                                          "project_to_grid",
                                          "pressure_at_n",
                                          "predict_density_energy",
                                          "predict_deviator",
                                          "pressure_at_half_step",
                                          "node_forces_with_deviator",
                                          "advance_nodes",
                                          "update_deviator",
                                          "update_particles",
                                          "equation_of_state",
                                          "strength_state",
                                          "audit_volume",
                                          "choose_time_step",
                                          "strength_time_step"};
  EXPECT_EQ(names(solid), expected);
  seed_particles(solid);
  EXPECT_TRUE(solid.particles.has_strength);
  EXPECT_EQ(solid.particles.dev_xx.size(), solid.particles.size());
  EXPECT_EQ(solid.particles.plastic_strain.size(), solid.particles.size());
  // The first-order variant takes the deviator at n in its own stage.
  const auto first_order = testing::scene_from_text(solid_box("planar"), {"numerics.time_centred_pressure=false"});
  Simulation fo(first_order);
  const auto fo_names = names(fo);
  const auto at_n = std::find(fo_names.begin(), fo_names.end(), "deviator_at_n");
  ASSERT_NE(at_n, fo_names.end());
  EXPECT_EQ(*(at_n - 1), "pressure_at_n");

  // The same scene without [materials.strength] is a fluid: no strength stage, no fields.
  std::string gas_text = solid_box("planar");
  const auto b = gas_text.find("[materials.strength]"), e = gas_text.find("[[bodies]]");
  gas_text.erase(b, e - b);
  const auto gas_scene = testing::scene_from_text(gas_text);
  Simulation gas(gas_scene);
  for (const auto& n : names(gas))
    EXPECT_TRUE(n != "node_forces_with_deviator" && n != "update_deviator" && n != "deviator_at_n") << n;
  seed_particles(gas);
  EXPECT_FALSE(gas.particles.has_strength);
  EXPECT_TRUE(gas.particles.dev_xx.empty());
  EXPECT_TRUE(gas.particles.shear_modulus.empty());
}

/// A smooth monotone map of [0, 1] onto itself (as in tests/stages/test_patch.cpp).
double warp(double s, double a) { return s + a * std::sin(2 * M_PI * s) / (2 * M_PI); }

/// Largest interior node force of a uniform stress (pressure P and deviator S) on a warped
/// layout whose domains tile the box, relative to |sigma| h.
double max_interior_force(const std::string& geometry, const std::string& shape, const Deviator& s) {
  const auto scene = testing::scene_from_text(solid_box(geometry), {"numerics.shape=" + shape});
  Simulation sim(scene);
  seed_particles(sim);
  auto& ps = sim.particles;
  for (std::size_t p = 0; p < ps.size(); ++p) {
    const double x0 = warp(ps.x[p] - ps.half_x[p], 0.6), x1 = warp(ps.x[p] + ps.half_x[p], 0.6);
    const double y0 = warp(ps.y[p] - ps.half_y[p], 0.4), y1 = warp(ps.y[p] + ps.half_y[p], 0.4);
    ps.x[p] = 0.5 * (x0 + x1);
    ps.y[p] = 0.5 * (y0 + y1);
    ps.half_x[p] = 0.5 * (x1 - x0);
    ps.half_y[p] = 0.5 * (y1 - y0);
    ps.volume[p] = (x1 - x0) * (y1 - y0) * sim.geometry.volume_weight(ps.y[p]);
  }
  locate_particles(sim);
  project_to_grid(sim);
  pressure_at_n(sim);  // P + q with q = 0 (at rest)
  std::fill(ps.dev_half_xx.begin(), ps.dev_half_xx.end(), s.xx);
  std::fill(ps.dev_half_yy.begin(), ps.dev_half_yy.end(), s.yy);
  std::fill(ps.dev_half_xy.begin(), ps.dev_half_xy.end(), s.xy);
  node_forces_with_deviator(sim);
  const Grid& g = sim.grid;
  double worst = 0;
  for (int j = 1; j < g.cells_y(); ++j)
    for (int i = 1; i < g.cells_x(); ++i) {
      const std::size_t n = g.index(i, j);
      // Axisymmetric: the radial force of a uniform stress is the discrete hoop balance, not a
      // divergence of a constant (see test_patch.cpp); the axial one must vanish.
      const double fy = geometry == "planar" ? g.force_y[n] : 0.0;
      worst = std::max(worst, std::hypot(g.force_x[n], fy));
    }
  const double sigma = std::abs(ps.stress_half[0]) + std::sqrt(squared_norm(s));
  return worst / (sigma * g.h());
}

TEST(StrengthPatch, UniformStressGivesZeroInteriorNodeForce) {
  // Planar: any uniform deviator (0.5 GPa scale) on top of the 1 GPa pressure.
  EXPECT_LE(max_interior_force("planar", "gimp", {0.005, -0.002, 0.003}), 1e-13);
  // Axisymmetric: the uniform states in equilibrium there have S_xy = 0 and S_yy = S_tt.
  EXPECT_LE(max_interior_force("axisymmetric", "gimp", {0.004, -0.002, 0.0}), 1e-12);
  // The test tells a consistent operator from one that is not: point-value hats fail it.
  EXPECT_GE(max_interior_force("planar", "linear", {0.005, -0.002, 0.003}), 1e-3);
}

TEST(StrengthStages, TimeStepSeesTheLongitudinalElasticSpeed) {
  // A solid at rest at the reference state (no flow, no viscosity): dt = cfl h / c_L with
  // c_L^2 = (K + 4/3 G) / rho0 = c0^2 + 4/3 G / rho0; the bulk c0 alone would give a 1.3x step.
  std::string text = solid_box("planar");
  const std::string pressure = "pressure = \"1 GPa\"\n";
  text.erase(text.find(pressure), pressure.size());
  // (viscosity.linear = 0: its signal speed 2 c_lin c is added even at rest.)
  const auto scene = testing::scene_from_text(text, {"viscosity.linear=0"});
  Simulation sim(scene);
  seed_particles(sim);
  locate_particles(sim);
  project_to_grid(sim);
  pressure_at_n(sim);
  limit_time_step(sim);  // choose_time_step, then the solids' elastic-wave limit
  const double g = sim.materials[0].strength->shear_modulus0();
  const double c_l = std::sqrt(0.467 * 0.467 + 4.0 / 3.0 * g / 7.85);
  EXPECT_NEAR(sim.dt_stable, 0.4 * 0.0625 / c_l, 1e-15);
  EXPECT_NEAR(c_l, 0.6066507953509993, 1e-12);  // 6.07 km/s, as verification/solids measures
}

TEST(StrengthStages, RigidSpinOfAPrestressedBodyKeepsItsInvariants) {
  // Outflow sides: the perturbed domains reach past the box, and a wall would fold the weights
  // of the nodes behind it onto its own (locate_particles), which a rigid rotation imposed on
  // every node, across the walls, does not respect. The rotation is the subject here.
  const auto scene = testing::scene_from_text(
      solid_box("planar"), {"bodies.0.perturbation=0.2", "boundaries.x_min=\"outflow\"", "boundaries.x_max=\"outflow\"",
                            "boundaries.y_min=\"outflow\"", "boundaries.y_max=\"outflow\""});
  Simulation sim(scene);
  seed_particles(sim);
  auto& ps = sim.particles;
  for (std::size_t p = 0; p < ps.size(); ++p) {  // a non-uniform pre-stress inside the yield surface
    ps.dev_xx[p] = 0.003 * std::sin(3 * ps.x[p]);
    ps.dev_yy[p] = -0.001 + 0.001 * ps.y[p];
    ps.dev_xy[p] = 0.002 * std::cos(2 * ps.y[p]);
    ps.dev_half_xx[p] = ps.dev_xx[p], ps.dev_half_yy[p] = ps.dev_yy[p], ps.dev_half_xy[p] = ps.dev_xy[p];
  }
  const auto start = ps;
  locate_particles(sim);
  // Node velocities of a rigid rotation about (0.5, 0.5): u = -omega (y - 0.5), w = omega (x - 0.5).
  Grid& g = sim.grid;
  const double omega = 0.2;
  g.half_x.assign(g.node_count(), 0.0);
  g.half_y.assign(g.node_count(), 0.0);
  for (std::size_t i = 0; i < g.node_count(); ++i) {
    g.half_x[i] = -omega * (g.node_y(g.j_of(i)) - 0.5);
    g.half_y[i] = omega * (g.node_x(g.i_of(i)) - 0.5);
  }
  sim.dt = 0.5;  // 0.1 rad per step: the rotation is exact (orthogonal) at any size
  double turned = 0;
  for (int k = 0; k < 20; ++k) update_deviator(sim);  // same particles, so the same operator
  for (std::size_t p = 0; p < ps.size(); ++p) {
    const Deviator a{start.dev_xx[p], start.dev_yy[p], start.dev_xy[p]}, b{ps.dev_xx[p], ps.dev_yy[p], ps.dev_xy[p]};
    // To round-off: the node field is linear, so the strain rate is zero up to the round-off
    // of the gradient sums (~2e-16 /us), which the Hooke term picks up (2 G dt ~ 0.9 per
    // step): measured up to 1.4e-12 relative after 20 steps. A forward-Euler rotation would
    // grow |S|^2 by (1 + (omega dt)^2)^20 = 1.2 here.
    const double n2 = squared_norm(a);
    EXPECT_NEAR(squared_norm(b), n2, 1e-10 * n2);
    EXPECT_NEAR(b.xx + b.yy, a.xx + a.yy, 1e-10 * std::sqrt(n2));
    EXPECT_NEAR(b.xx * b.yy - b.xy * b.xy, a.xx * a.yy - a.xy * a.xy, 1e-10 * n2);
    EXPECT_EQ(ps.plastic_strain[p], 0.0);
    // No strain, no deviatoric work: the energy is unchanged to round-off of a zero rate.
    EXPECT_NEAR(ps.energy[p], start.energy[p], 1e-16);
    turned = std::max(turned, std::abs(b.xy - a.xy));
  }
  EXPECT_GT(turned, 1e-3);  // it did turn
}

}  // namespace
}  // namespace inchm
