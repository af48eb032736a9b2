// Mixed cells by the concentration method (solver/processes/mixed_cells/, M10): the closure's
// identities on hand-made cells; the option in the closed box of two gases (energy to
// round-off, mass exact, the answer changed); the plan with and without it; bad input.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

#include "core/errors.hpp"
#include "processes/mixed_cells/closure.hpp"
#include "sim/diagnostics.hpp"
#include "support/scene_fixture.hpp"

namespace inchm {
namespace {

using mixed_cells::close_cell;
using mixed_cells::Closure;
using mixed_cells::MaterialSums;

/// A cell of three materials: volumes V_k, stiffness K_k (uniform per material), stress sigma_k.
std::vector<MaterialSums> cell_of(const std::vector<std::array<double, 3>>& vks) {
  std::vector<MaterialSums> m;
  for (const auto& [v, k, s] : vks) m.push_back({v, v * k, v * s});
  return m;
}

TEST(MixedCellsClosure, WeightsSumToOneAndRatesRecombineToTheCellsRate) {
  const auto m = cell_of({{0.3, 2.5, 1.0}, {0.5, 0.01, 0.2}, {0.2, 40.0, 3.0}});
  std::vector<double> r(3);
  const Closure c = close_cell(m, 0.01, r);
  ASSERT_TRUE(c.mixed);
  EXPECT_EQ(c.taking_part, 3);
  double weights = 0, recombined = 0, compliance = 0;
  const double D = -0.7;
  for (std::size_t k = 0; k < 3; ++k) {
    const double alpha = m[k].volume / c.volume, K = m[k].stiffness_volume / m[k].volume;
    weights += alpha * r[k];                    // w_k = alpha_k K_mix / K_k
    recombined += alpha * r[k] * D;             // sum alpha_k D_k
    compliance += alpha / K;                    // 1 / K_mix
    EXPECT_NEAR(K * r[k], c.k_mix, 1e-15 * K);  // equal pressure increments: K_k D_k = K_mix D
  }
  EXPECT_NEAR(weights, 1.0, 1e-15);
  EXPECT_NEAR(recombined, D, 1e-15);
  EXPECT_NEAR(c.k_mix, 1.0 / compliance, 1e-15 * c.k_mix);
  // The soft material takes most of the volume change, the stiff one little.
  EXPECT_GT(r[1], 1.0);
  EXPECT_LT(r[2], r[0]);
}

TEST(MixedCellsClosure, EffectivePressureDoesTheParticlesWork) {
  // Node work P_eff V D = particles' work sum_k V_k sigma_k D_k, for any D.
  const auto m = cell_of({{0.4, 1e-3, 5e-4}, {0.6, 3.0, 0.02}});
  std::vector<double> r(2);
  const Closure c = close_cell(m, 0.01, r);
  ASSERT_TRUE(c.mixed);
  for (const double D : {-2.0, 0.3}) {
    const double nodes = c.stress * c.volume * D;
    const double particles = m[0].stress_volume * r[0] * D + m[1].stress_volume * r[1] * D;
    EXPECT_NEAR(nodes, particles, 1e-15 * std::abs(nodes));
  }
  // P_eff lies between the materials' stresses (a weighted mean, weights in [0, 1]).
  EXPECT_GT(c.stress, 5e-4);
  EXPECT_LT(c.stress, 0.02);
}

TEST(MixedCellsClosure, OneMaterialOrATraceLeavesTheCellUnchanged) {
  std::vector<double> r(2, -1.0);
  const auto one = cell_of({{1.0, 2.0, 0.5}, {0.0, 0.0, 0.0}});
  EXPECT_FALSE(close_cell(one, 0.01, r).mixed);
  EXPECT_EQ(r[0], 0.0);
  EXPECT_EQ(r[1], 0.0);
  // A trace below min_fraction takes no part: the cell is not mixed.
  const auto trace = cell_of({{1.0, 2.0, 0.5}, {0.005, 1e-4, 1e-5}});
  const Closure c = close_cell(trace, 0.01, r);
  EXPECT_FALSE(c.mixed);
  EXPECT_EQ(c.taking_part, 1);
  EXPECT_EQ(r[1], 0.0);
  // Equal stiffness: every ratio 1 (the core scheme's equal compression), P_eff the volume mean.
  const auto equal = cell_of({{0.25, 2.0, 1.0}, {0.75, 2.0, 3.0}});
  const Closure e = close_cell(equal, 0.01, r);
  ASSERT_TRUE(e.mixed);
  EXPECT_NEAR(r[0], 1.0, 1e-15);
  EXPECT_NEAR(r[1], 1.0, 1e-15);
  EXPECT_NEAR(e.stress, 0.25 * 1.0 + 0.75 * 3.0, 1e-15);
}

TEST(MixedCellsClosure, AMaterialWithoutStiffnessLeavesTheCellUnmixed) {
  std::vector<double> r(2);
  const auto cold = cell_of({{0.5, 2.0, 0.5}, {0.5, 0.0, 0.0}});
  const Closure c = close_cell(cold, 0.01, r);
  EXPECT_FALSE(c.mixed);
  EXPECT_TRUE(c.no_stiffness);
  EXPECT_EQ(r[0], 0.0);
}

std::string box_with_option(const std::string& geometry) {
  return testing::colliding_box_scene(geometry) + "[mixed_cells]\nmethod = \"concentrations\"\n";
}

struct Variant {
  std::string geometry;
  std::vector<std::string> overrides;
};

class MixedCellsBox : public ::testing::TestWithParam<Variant> {};

TEST_P(MixedCellsBox, ConservesMassAndEnergyToRoundOffAndChangesTheAnswer) {
  const auto& v = GetParam();
  const auto scene = testing::scene_from_text(box_with_option(v.geometry), v.overrides);
  Simulation sim(scene);
  seed_particles(sim);
  const auto start = conserved_sums(sim.particles, 2).back();
  const Baseline base = baseline_of(sim);
  testing::ForceImpulse force_impulse;
  testing::advance(sim, 400, force_impulse);
  const auto end = conserved_sums(sim.particles, 2).back();
  EXPECT_GT(sim.ledger["mixed_cell_steps"], 1000.0);  // the disc's rim: mixed cells every step
  EXPECT_GT(std::abs(end.kinetic_energy - start.kinetic_energy), 1e-3 * start.total_energy());
  // Mass: exact unless particles were split or reordered (the sum's order; test_conservation.cpp).
  if (scene.numerics.integer("sort_interval") == 0 && sim.ledger["split_particles"] == 0.0) {
    EXPECT_EQ(end.mass, start.mass);
  } else {
    EXPECT_NEAR(end.mass, start.mass, 1e-13 * start.mass);
  }
  EXPECT_LE(std::abs(testing::balance_now(sim, base).energy_imbalance) / start.total_energy(), 1e-12);
  const double px_scale = force_impulse.total + sim.ledger["boundary_impulse_magnitude"];
  EXPECT_LE(std::abs(balance_residual(end.momentum_x, start.momentum_x, sim.ledger, Budget::MomentumX)) / px_scale,
            1e-12);
  // Without the option the same steps give another state.
  auto off = v.overrides;
  off.push_back("mixed_cells.method=none");
  const auto plain = testing::scene_from_text(box_with_option(v.geometry), off);
  Simulation other(plain);
  seed_particles(other);
  testing::advance(other, 400);
  EXPECT_EQ(other.ledger["mixed_cell_steps"], 0.0);
  const auto end_off = conserved_sums(other.particles, 2).back();
  EXPECT_NE(end_off.internal_energy, end.internal_energy);
}

INSTANTIATE_TEST_SUITE_P(Variants, MixedCellsBox,
                         ::testing::Values(Variant{"planar", {}}, Variant{"axisymmetric", {}},
                                           Variant{"planar", {"numerics.time_centred_pressure=false"}},
                                           Variant{"planar", {"numerics.sort_interval=7", "numerics.split_volume=0"}},
                                           Variant{"planar", {"viscosity.limiter=uniform_compression"}},
                                           Variant{"planar", {"numerics.shape=linear"}}),
                         [](const auto& info) { return "v" + std::to_string(info.index) + "_" + info.param.geometry; });

TEST(MixedCellsPlan, TheOptionAddsItsStagesAndNoneAddsNothing) {
  auto names = [](const Simulation& sim) {
    std::vector<std::string> n;
    for (const auto& s : sim.plan) n.push_back(s.name);
    return n;
  };
  const auto on = testing::scene_from_text(box_with_option("planar"));
  Simulation sim_on(on);
  const auto n_on = names(sim_on);
  for (const char* s : {"mixed_cells_at_n", "mixed_cells_pressure", "mixed_cells_rate", "mixed_cells_update"})
    EXPECT_NE(std::find(n_on.begin(), n_on.end(), s), n_on.end()) << s;
  // The order the energy identity needs.
  auto at = [&](const char* s) { return std::find(n_on.begin(), n_on.end(), s) - n_on.begin(); };
  EXPECT_LT(at("pressure_at_n"), at("mixed_cells_at_n"));
  EXPECT_LT(at("mixed_cells_at_n"), at("predict_density_energy"));
  EXPECT_LT(at("pressure_at_half_step"), at("mixed_cells_pressure"));
  EXPECT_EQ(at("mixed_cells_pressure") + 1, at("node_forces"));
  EXPECT_EQ(at("mixed_cells_rate") + 1, at("update_particles"));
  EXPECT_EQ(at("update_particles") + 1, at("mixed_cells_update"));
  const auto off = testing::scene_from_text(box_with_option("planar"), {"mixed_cells.method=none"});
  Simulation sim_off(off);
  for (const auto& n : names(sim_off)) EXPECT_EQ(n.find("mixed_cells"), std::string::npos) << n;
  const auto absent = testing::scene_from_text(testing::colliding_box_scene("planar"));
  Simulation sim_absent(absent);
  EXPECT_EQ(names(sim_absent), names(sim_off));
}

TEST(MixedCellsInput, BadValuesNameTheKey) {
  auto message = [](const std::string& text, const std::vector<std::string>& sets = {}) -> std::string {
    try {
      testing::scene_from_text(text, sets);
    } catch (const InputError& e) {
      return e.what();
    }
    return "";
  };
  const std::string box = testing::colliding_box_scene("planar");
  const std::string unknown = message(box + "[mixed_cells]\nmethod = \"youngs\"\n");
  EXPECT_NE(unknown.find("method"), std::string::npos) << unknown;
  EXPECT_NE(unknown.find("concentrations"), std::string::npos) << unknown;  // the choices listed
  const auto method_line = std::count(box.begin(), box.end(), '\n') + 2;    // after [mixed_cells]
  EXPECT_NE(unknown.find(":" + std::to_string(method_line) + ":"), std::string::npos) << unknown;
  const std::string fraction = message(box + "[mixed_cells]\nmethod = \"concentrations\"\nmin_fraction = 0.7\n");
  EXPECT_NE(fraction.find("min_fraction"), std::string::npos) << fraction;
  const std::string typo = message(box + "[mixed_cells]\nmethods = \"concentrations\"\n");
  EXPECT_NE(typo.find("methods"), std::string::npos) << typo;
  const std::string contact = message(box + "[contact]\n[mixed_cells]\nmethod = \"concentrations\"\n");
  EXPECT_NE(contact.find("one shared velocity field"), std::string::npos) << contact;
}

}  // namespace
}  // namespace inchm
