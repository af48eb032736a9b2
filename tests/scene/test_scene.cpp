// Scene validation: unknown keys, wrong units and missing keys are errors that name the file,
// line, column and key; --set overrides are validated like file keys.
#include <gtest/gtest.h>

#include <cmath>
#include <sstream>

#include "core/errors.hpp"
#include "sim/simulation.hpp"
#include "support/scene_fixture.hpp"

namespace inchm {
namespace {

const std::string kMinimal = R"([run]
end_time = 0.25
[grid]
x_min = 0.0
x_max = 1.0
y_min = 0.0
y_max = 0.1
cell = 0.05
[[materials]]
name = "gas"
[materials.eos]
type = "ideal_gas"
gamma = 1.4
[[bodies]]
material = "gas"
density = 1.0
pressure = 1.0
[bodies.shape]
type = "rectangle"
x_min = 0.0
x_max = 1.0
y_min = 0.0
y_max = 0.1
)";

std::string error_of(const std::string& text, const std::vector<std::string>& overrides = {}) {
  try {
    testing::scene_from_text(text, overrides);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

std::string replace(std::string s, const std::string& from, const std::string& to) {
  const auto at = s.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return s.replace(at, from.size(), to);
}

TEST(SceneLoad, MinimalSceneResolvesDefaultsAndUnits) {
  const auto s = testing::scene_from_text(replace(kMinimal, "cell = 0.05", "cell = \"0.5 mm\""));
  EXPECT_DOUBLE_EQ(s.cell, 0.05);
  EXPECT_EQ(s.cells_x, 20);
  EXPECT_EQ(s.cells_y, 2);
  EXPECT_DOUBLE_EQ(s.run.real("cfl"), 0.4);
  EXPECT_FALSE(s.run.was_given("cfl"));
  EXPECT_NE(s.effective_toml().find("cfl = 0.40000000000000002  # default"), std::string::npos) << s.effective_toml();
}

TEST(SceneLoad, EffectiveSceneReadsBackToTheSameSettings) {
  const auto a = testing::scene_from_text(kMinimal, {"bodies.0.velocity=[\"0.1 km/s\", 0]"});
  const auto b = testing::scene_from_text(a.effective_toml());
  // Same keys and values; only the "default" marks differ (everything is given in the re-read).
  auto values = [](const std::string& toml) {
    std::string out, line;
    std::istringstream is(toml.substr(toml.find("[run]")));
    while (std::getline(is, line)) out += line.substr(0, line.find("  #")) + "\n";
    return out;
  };
  EXPECT_EQ(values(a.effective_toml()), values(b.effective_toml()));
  EXPECT_DOUBLE_EQ(b.bodies[0].velocity_x, 0.01);
}

TEST(SceneErrors, UnknownKeyNamesFileLineColumnAndKey) {
  const std::string msg = error_of(replace(kMinimal, "cell = 0.05", "cell = 0.05\ncel = 1"));
  EXPECT_NE(msg.find(":9:1: error: unknown key 'grid.cel'"), std::string::npos) << msg;
  EXPECT_NE(msg.find(".toml"), std::string::npos) << msg;
}

TEST(SceneErrors, WrongUnitIsAnError) {
  const std::string msg = error_of(replace(kMinimal, "cell = 0.05", "cell = \"3 km/s\""));
  EXPECT_NE(msg.find(":8:8: error: key 'grid.cell'"), std::string::npos) << msg;
  EXPECT_NE(msg.find("length"), std::string::npos) << msg;
}

TEST(SceneErrors, MissingRequiredKey) {
  const std::string msg = error_of(replace(kMinimal, "density = 1.0\n", ""));
  EXPECT_NE(msg.find("missing required key 'bodies.0.density'"), std::string::npos) << msg;
}

TEST(SceneErrors, BadChoiceUnknownEosAndUnknownMaterial) {
  EXPECT_NE(error_of(kMinimal, {"numerics.shape=cubic"}).find("numerics.shape"), std::string::npos);
  EXPECT_NE(error_of(replace(kMinimal, "type = \"ideal_gas\"", "type = \"stiff\"")).find("unknown EOS type \"stiff\""),
            std::string::npos);
  EXPECT_NE(error_of(replace(kMinimal, "material = \"gas\"", "material = \"air\"")).find("no material named 'air'"),
            std::string::npos);
}

TEST(SceneErrors, GridMustBeWholeCellsAndAxisymmetricNeedsAxis) {
  EXPECT_NE(error_of(kMinimal, {"grid.cell=0.03"}).find("whole number of cells"), std::string::npos);
  EXPECT_NE(error_of(kMinimal, {"grid.geometry=axisymmetric"}).find("y_min = \"axis\""), std::string::npos);
  EXPECT_NE(error_of(kMinimal, {"boundaries.x_min=axis"}).find("only for y_min"), std::string::npos);
}

TEST(SceneOverrides, SetAppliesValuesWithUnitsAndRejectsUnknownKeys) {
  const auto s = testing::scene_from_text(kMinimal, {"grid.cell=0.25mm", "materials.0.eos.gamma=1.6", "run.cfl=0.3"});
  EXPECT_DOUBLE_EQ(s.cell, 0.025);
  EXPECT_DOUBLE_EQ(s.eos_blocks[0].real("gamma"), 1.6);
  const std::string msg = error_of(kMinimal, {"grid.size=3"});
  EXPECT_NE(msg.find("--set"), std::string::npos) << msg;
  EXPECT_NE(msg.find("unknown key 'grid.size'"), std::string::npos) << msg;
  EXPECT_NE(error_of(kMinimal, {"bodies.5.density=1"}).find("not an index"), std::string::npos);
}

TEST(SceneModels, BuiltOnceByTheLoaderAndSharedWithEverySimulation) {
  const auto s = testing::scene_from_text(kMinimal);
  ASSERT_EQ(s.material_models.size(), 1u);
  ASSERT_TRUE(s.material_models[0].eos);
  EXPECT_EQ(s.material_models[0].eos->name(), "ideal_gas");
  EXPECT_FALSE(s.material_models[0].strength);
  Simulation a(s), b(s);
  EXPECT_EQ(a.materials[0].eos.get(), s.material_models[0].eos.get());
  EXPECT_EQ(b.materials[0].eos.get(), s.material_models[0].eos.get());
  EXPECT_FALSE(a.materials[0].strength);
}

TEST(SceneErrors, RelationsBetweenKeysAreStillChecked) {
  EXPECT_NE(error_of(kMinimal, {"grid.x_max=-1"}).find("key 'grid.x_max': must be greater than x_min"),
            std::string::npos);
  EXPECT_NE(error_of(kMinimal, {"bodies.0.specific_internal_energy=2"}).find("give at most one non-zero value"),
            std::string::npos);
  const std::string disc =
      error_of(replace(kMinimal, "type = \"rectangle\"\nx_min = 0.0\nx_max = 1.0\ny_min = 0.0\ny_max = 0.1",
                       "type = \"disc\"\nradius = 0.1\ninner_radius = 0.2"));
  EXPECT_NE(disc.find("must be greater than inner_radius"), std::string::npos) << disc;
}

TEST(StepPlan, GasSceneHasNoStrengthStageAndOutflowOnlyWhenNeeded) {
  // The gas defaults: M7's state smoothing and quiet FLIP behind the shock switch, particle
  // splitting, the two audits.
  const auto s = testing::scene_from_text(kMinimal);
  Simulation sim(s);
  std::vector<std::string> names;
  for (const auto& st : sim.plan) names.push_back(st.name);
  const std::vector<std::string> expected{"locate_particles",
                                          "project_to_grid",
                                          "pressure_at_n",
                                          "predict_density_energy",
                                          "pressure_at_half_step",
                                          "node_forces",
                                          "advance_nodes",
                                          "audit_work_start",
                                          "update_particles",
                                          "detect_shocks",
                                          "smooth_velocity_in_shocks",
                                          "smooth_state_in_shocks",
                                          "audit_work_mid",
                                          "equation_of_state",
                                          "audit_work_end",
                                          "split_particles",
                                          "audit_volume",
                                          "choose_time_step"};
  EXPECT_EQ(names, expected);
  // Each of them leaves the plan when switched off.
  const auto plain_scene = testing::scene_from_text(
      kMinimal, {"numerics.state_smoothing=0", "numerics.noise_smoothing=0", "numerics.split_volume=0"});
  Simulation plain(plain_scene);
  names.clear();
  for (const auto& st : plain.plan) names.push_back(st.name);
  const std::vector<std::string> without_options{
      "locate_particles",  "project_to_grid", "pressure_at_n",    "predict_density_energy", "pressure_at_half_step",
      "node_forces",       "advance_nodes",   "audit_work_start", "update_particles",       "audit_work_mid",
      "equation_of_state", "audit_work_end",  "audit_volume",     "choose_time_step"};
  EXPECT_EQ(names, without_options);
  const auto unchecked = testing::scene_from_text(kMinimal, {"run.instability_check=false"});
  EXPECT_EQ(Simulation(unchecked).plan.size(), expected.size() - 3);
  const auto no_volume_check = testing::scene_from_text(kMinimal, {"run.volume_check=false"});
  EXPECT_EQ(Simulation(no_volume_check).plan.size(), expected.size() - 1);
  const auto open =
      testing::scene_from_text(kMinimal, {"boundaries.x_max=outflow", "numerics.time_centred_pressure=false"});
  Simulation sim2(open);
  names.clear();
  for (const auto& st : sim2.plan) names.push_back(st.name);
  EXPECT_NE(std::find(names.begin(), names.end(), "remove_outflow"), names.end());
  EXPECT_NE(std::find(names.begin(), names.end(), "pressure_at_n"), names.end());
}

TEST(Seeding, QuarterPointLayoutAndBodyOverrides) {
  const auto s = testing::scene_from_text(kMinimal);
  Simulation sim(s);
  seed_particles(sim);
  EXPECT_EQ(sim.particles.size(), 20u * 2u * 4u);
  EXPECT_DOUBLE_EQ(sim.particles.x[0], 0.0125);
  EXPECT_DOUBLE_EQ(sim.particles.half_x[0], 0.0125);
  double mass = 0;
  for (double m : sim.particles.mass) mass += m;
  EXPECT_NEAR(mass, 1.0 * 0.1, 1e-14);
}

}  // namespace
}  // namespace inchm

namespace inchm {
namespace {

TEST(Regions, PolygonAndSubtractionSeedOnlyInsideTheDifference) {
  // A 1 x 0.5 strip minus a disc of radius 0.15 at (0.5, 0.25), plus a triangle body of another
  // material that replaces what it overlaps.
  const std::string text = R"([run]
end_time = 1.0
[grid]
x_min = 0.0
x_max = 1.0
y_min = 0.0
y_max = 0.5
cell = 0.01
[[materials]]
name = "a"
[materials.eos]
type = "ideal_gas"
[[materials]]
name = "b"
[materials.eos]
type = "ideal_gas"
[[bodies]]
material = "a"
density = 1.0
[bodies.shape]
type = "rectangle"
x_min = 0.0
x_max = 1.0
y_min = 0.0
y_max = 0.5
[[bodies.shape.subtract]]
type = "disc"
centre = [0.5, 0.25]
radius = 0.15
[[bodies]]
material = "b"
density = 2.0
[bodies.shape]
type = "polygon"
points = [0.0, 0.0, 0.2, 0.0, 0.0, 0.2]
)";
  const auto scene = testing::scene_from_text(text);
  Simulation sim(scene);
  seed_particles(sim);
  const auto& ps = sim.particles;
  double mass_a = 0, mass_b = 0;
  for (std::size_t p = 0; p < ps.size(); ++p) {
    const double r = std::hypot(ps.x[p] - 0.5, ps.y[p] - 0.25);
    EXPECT_GT(r, 0.15) << "particle inside the subtracted disc";
    // Lattice points can lie on the hypotenuse x + y = 0.2 itself; only test clear cases.
    const double side = ps.x[p] + ps.y[p] - 0.2;
    if (std::abs(side) > 1e-9) EXPECT_EQ(ps.material[p], side < 0 ? 1 : 0) << ps.x[p] << ", " << ps.y[p];
    (ps.material[p] == 0 ? mass_a : mass_b) += ps.mass[p];
  }
  // Areas to within the lattice resolution (quarter-point particles, spacing 0.005).
  EXPECT_NEAR(mass_a, 1.0 * (0.5 - M_PI * 0.15 * 0.15 - 0.02), 2e-3);
  EXPECT_NEAR(mass_b, 2.0 * 0.02, 2e-3);
  // The effective scene keeps the nesting and reads back.
  const auto again = testing::scene_from_text(scene.effective_toml());
  ASSERT_EQ(again.bodies.size(), 2u);
  EXPECT_EQ(again.bodies[0].region.subtract.size(), 1u);
  EXPECT_EQ(again.bodies[1].region.type, "polygon");
}

}  // namespace
}  // namespace inchm
