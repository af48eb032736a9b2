// Body forces (solver/sources/): the node force sum_p S_ip m_p g_p, its work and impulse in the
// ledger, the Lagrangian labels a body force may need, and the scene checks.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>

#include "core/errors.hpp"
#include "io/snapshot.hpp"
#include "sim/diagnostics.hpp"
#include "sim/driver.hpp"
#include "support/scene_fixture.hpp"

namespace inchm {
namespace {

namespace fs = std::filesystem;

/// A closed box [0, 0.25] x [0, 1] of gas at rest (rho 1, p 1) under gravity along -y (planar)
/// or -x (axisymmetric: along the axis, the box is then [0, 1] x [0, 0.25]).
std::string gravity_box(const std::string& geometry, double g, const std::string& extra = "") {
  const bool axi = geometry == "axisymmetric";
  const std::string w = axi ? "1.0" : "0.25", hgt = axi ? "0.25" : "1.0";
  return "[run]\nend_time = 40.0\n[grid]\ngeometry = \"" + geometry + "\"\nx_min = 0.0\nx_max = " + w +
         "\ny_min = 0.0\ny_max = " + hgt + "\ncell = 0.0625\n[boundaries]\ny_min = \"" + (axi ? "axis" : "wall") +
         "\"\n[[materials]]\nname = \"gas\"\n[materials.eos]\ntype = \"ideal_gas\"\ngamma = 1.4\n"
         "[[bodies]]\nmaterial = \"gas\"\ndensity = 1.0\npressure = 1.0\n[bodies.shape]\ntype = \"rectangle\"\n"
         "x_min = 0.0\nx_max = " +
         w + "\ny_min = 0.0\ny_max = " + hgt + "\n" + "[body_force]\ntype = \"gravity\"\nacceleration = " +
         (axi ? "[" + std::to_string(-g) + ", 0.0]" : "[0.0, " + std::to_string(-g) + "]") + "\n" + extra;
}

struct Totals {
  ConservedSums start, end;
  Balance balance;
};

Totals run_steps(Simulation& sim, int steps) {
  seed_particles(sim);
  Totals t;
  t.start = conserved_sums(sim.particles, 1).back();
  const Baseline base = baseline_of(sim);
  testing::advance(sim, steps);
  t.end = conserved_sums(sim.particles, 1).back();
  t.balance = testing::balance_now(sim, base);
  return t;
}

class GravityBox : public ::testing::TestWithParam<std::string> {};

TEST_P(GravityBox, LedgerClosesAndMomentumChangesOnlyByWeightAndWalls) {
  const auto scene = testing::scene_from_text(gravity_box(GetParam(), 0.05));
  Simulation sim(scene);
  const auto t = run_steps(sim, 1000);
  const auto& l = sim.ledger;
  // The gas falls: gravity did positive work, which went into kinetic and internal energy.
  EXPECT_GT(l["body_force_work"], 1e-5 * t.start.total_energy());  // measured 4.8e-5 (planar)
  EXPECT_LE(std::abs(t.balance.energy_imbalance) / t.start.total_energy(), 1e-12)
      << "body work " << l["body_force_work"];
  EXPECT_LE(std::abs(l["boundary_work"]) / t.start.total_energy(), 1e-13);  // fixed walls do no work
  // The impulse of gravity is the weight times the time (partition of unity), to round-off.
  const double weight_impulse = -0.05 * t.start.mass * sim.time;
  const bool axi = GetParam() == "axisymmetric";
  EXPECT_NEAR((axi ? l["body_force_impulse_x"] : l["body_force_impulse_y"]) / weight_impulse, 1.0, 1e-12);
  // Along gravity momentum changes by the weight's and the walls' impulses only.
  const double p_change = axi ? t.end.momentum_x - t.start.momentum_x : t.end.momentum_y - t.start.momentum_y;
  const double reaction = axi ? l["boundary_impulse_x"] : l["boundary_impulse_y"];
  const double body = axi ? l["body_force_impulse_x"] : l["body_force_impulse_y"];
  EXPECT_LE(std::abs(p_change - reaction - body), 1e-12 * (std::abs(weight_impulse) + l["boundary_impulse_magnitude"]));
}

TEST_P(GravityBox, SettlesToTheHydrostaticGradient) {
  // PIC smoothing (flip 0.5) damps the sloshing; its heat is returned to internal energy. At
  // rest the pressure must carry the weight: dp/dz = -rho g (for any entropy profile). Particle
  // pressures step from cell to cell (the particle density is first order: both particles of a
  // cell compress alike), so the check is on cell means: the least-squares slope of p against
  // z over the cells away from the walls, against the mean density times g.
  const double g = 0.05, h = 0.0625;
  const auto scene = testing::scene_from_text(gravity_box(GetParam(), g, "[numerics]\nflip = 0.5\n"));
  Simulation sim(scene);
  run_steps(sim, 3000);
  const bool axi = GetParam() == "axisymmetric";
  const auto& ps = sim.particles;
  double fastest = 0;
  std::vector<std::array<double, 4>> cells(16, std::array<double, 4>{});  // sum z, p, rho, count
  for (std::size_t p = 0; p < ps.size(); ++p) {
    const double z = axi ? ps.x[p] : ps.y[p];
    auto& a = cells.at(static_cast<std::size_t>(std::floor(z / h)));
    a[0] += z, a[1] += ps.pressure[p], a[2] += ps.density[p], a[3] += 1;
    fastest = std::max(fastest, std::hypot(ps.u[p], ps.w[p]));
  }
  EXPECT_LT(fastest, 1e-3);  // settled: sloshing speed << sqrt(g L) = 0.22
  double sz = 0, sp = 0, szz = 0, szp = 0, rho = 0;
  const int used = 14;
  for (std::size_t c = 1; c + 1 < cells.size(); ++c) {
    const double z = cells[c][0] / cells[c][3], p = cells[c][1] / cells[c][3];
    sz += z, sp += p, szz += z * z, szp += z * p, rho += cells[c][2] / cells[c][3] / used;
  }
  const double slope = (used * szp - sz * sp) / (used * szz - sz * sz);
  // Measured 4.8e-3 (planar) and 4.8e-3 (axisymmetric) at this revision (the residual of the
  // first-order particle pressures); no gravity at the nodes would give 1, the wrong weights O(1).
  EXPECT_NEAR(slope / (-rho * g), 1.0, 0.02) << "slope " << slope;
}

INSTANTIATE_TEST_SUITE_P(Geometries, GravityBox, ::testing::Values("planar", "axisymmetric"));

std::string manufactured_scene(const std::string& extra = "") {
  return "[run]\nend_time = 0.2\n[grid]\nx_min = 0.0\nx_max = 1.0\ny_min = 0.0\ny_max = 1.0\ncell = 0.125\n"
         "[viscosity]\nlinear = 0.0\nquadratic = 0.0\n[body_force]\ntype = \"manufactured_wave\"\namplitude = 0.01\n"
         "[[materials]]\nname = \"gas\"\n[materials.eos]\ntype = \"ideal_gas\"\ngamma = 1.4\n"
         "[[bodies]]\nmaterial = \"gas\"\ndensity = 1.0\npressure = 1.0\n[bodies.shape]\ntype = \"rectangle\"\n"
         "x_min = 0.0\nx_max = 1.0\ny_min = 0.0\ny_max = 1.0\n" +
         extra;
}

TEST(BodyForce, RestartIsBitForBitWithLabelsAndLedger) {
  const fs::path base = fs::temp_directory_path() / ("inchm_bf_restart_" + std::to_string(::getpid()));
  fs::remove_all(base);
  const auto scene = testing::scene_from_text(manufactured_scene("[output]\ntimes = [0.1]\n"));
  RunOptions straight;
  straight.out_dir = (base / "straight").string();
  straight.quiet = true;
  ASSERT_EQ(run_scene(scene, straight), 0);
  RunOptions resumed = straight;
  resumed.out_dir = (base / "resumed").string();
  resumed.restart_file = (base / "straight" / "fields" / "snapshot_00001.h5").string();
  ASSERT_EQ(run_scene(scene, resumed), 0);
  const auto a = io::read_snapshot(base / "straight" / "fields" / "snapshot_00002.h5");
  const auto b = io::read_snapshot(base / "resumed" / "fields" / "snapshot_00001.h5");
  ASSERT_TRUE(a.real_fields.count("initial_position"));
  EXPECT_EQ(a.attributes.step, b.attributes.step);
  for (const auto& [name, values] : a.real_fields) {
    ASSERT_TRUE(b.real_fields.count(name)) << name;
    EXPECT_EQ(values, b.real_fields.at(name)) << name;
  }
  EXPECT_NE(a.attributes.numbers.at("ledger_body_force_work"), 0.0);
  EXPECT_EQ(a.attributes.numbers.at("ledger_body_force_work"), b.attributes.numbers.at("ledger_body_force_work"));
  // The labels are where the particles started.
  const auto first = io::read_snapshot(base / "straight" / "fields" / "snapshot_00000.h5");
  EXPECT_EQ(first.real_fields.at("initial_position"), first.real_fields.at("position"));
  EXPECT_EQ(a.real_fields.at("initial_position"), first.real_fields.at("initial_position"));
  fs::remove_all(base);
}

TEST(BodyForce, OnlyScenesThatNeedThemCarryStagesAndLabels) {
  // A gas-only scene: no body-force stage, no label fields, no label dataset in snapshots.
  const auto gas = testing::scene_from_text(testing::colliding_box_scene("planar"));
  Simulation plain(gas);
  for (const auto& st : plain.plan) EXPECT_EQ(st.name.find("body_force"), std::string::npos) << st.name;
  EXPECT_FALSE(plain.particles.has_labels);
  seed_particles(plain);
  EXPECT_TRUE(plain.particles.label_x.empty());
  // Gravity needs the stages but no labels; the manufactured wave needs both.
  Simulation grav(testing::scene_from_text(gravity_box("planar", 0.01)));
  EXPECT_FALSE(grav.particles.has_labels);
  std::vector<std::string> names;
  for (const auto& st : grav.plan) names.push_back(st.name);
  const auto at = [&](const std::string& n) { return std::find(names.begin(), names.end(), n) - names.begin(); };
  EXPECT_EQ(at("body_force"), at("node_forces") + 1);
  EXPECT_EQ(at("body_force_work"), at("advance_nodes") + 1);
  const auto mms = testing::scene_from_text(manufactured_scene());
  Simulation wave(mms);
  EXPECT_TRUE(wave.particles.has_labels);
  seed_particles(wave);
  EXPECT_EQ(wave.particles.label_x, wave.particles.x);
}

void expect_input_error(const std::string& text, const std::string& needle) {
  try {
    testing::scene_from_text(text);
    FAIL() << "expected an InputError mentioning " << needle;
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(".toml:"), std::string::npos) << e.what();
  }
}

/// `text` with its first `from` replaced by `to` (the edit must apply).
std::string with(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return at == std::string::npos ? text : text.replace(at, from.size(), to);
}

TEST(BodyForce, SceneErrorsNameTheKey) {
  const std::string mms = manufactured_scene(), grav = gravity_box("planar", 0.01);
  // The manufactured source is exact only for the gas it was built for.
  expect_input_error(with(mms, "density = 1.0\npressure", "density = 1.2\npressure"), "bodies.0.density = 1.2");
  expect_input_error(with(mms, "gamma = 1.4\n[[bodies]]", "gamma = 1.6\n[[bodies]]"), "ideal gas with gamma");
  expect_input_error(with(with(mms, "x_max = 1.0\ny_min", "x_max = 1.5\ny_min"), "cell = 0.125", "cell = 0.0625"),
                     "multiple of pi");
  expect_input_error(manufactured_scene("[boundaries]\nx_max = \"outflow\"\n"), "boundaries.x_max must be a wall");
  // Declared keys only, and known types only.
  expect_input_error(with(mms, "amplitude", "amplitudo"), "amplitudo");
  expect_input_error(with(mms, "\"manufactured_wave\"", "\"magic\""), "body_force.type");
  // Gravity: units are checked, and axisymmetric gravity must lie along the axis.
  expect_input_error(with(grav, "acceleration = [0.0, -0.010000]", "acceleration = [0.0, \"-1 m\"]"), "acceleration");
  expect_input_error(with(gravity_box("axisymmetric", 0.01), "[-0.010000, 0.0]", "[0.0, -0.01]"), "along the axis");
}

}  // namespace
}  // namespace inchm
