// Restart of a solid (M20): the stress deviator, plastic strain and its rate are state in the
// snapshot, and the friction ledger resumes, so continuing from a mid-run snapshot gives the
// uninterrupted run's final state bit for bit (same binary, same thread count).
#include <gtest/gtest.h>

#include <filesystem>

#include "io/snapshot.hpp"
#include "sim/driver.hpp"
#include "support/scene_fixture.hpp"

namespace inchm {
namespace {

namespace fs = std::filesystem;

// A steel disc hitting a Johnson-Cook copper block that rests on a frictional floor.
constexpr const char* kScene = R"([run]
end_time = 1.2
[grid]
x_min = 0.0
x_max = 1.0
y_min = 0.0
y_max = 0.5
cell = 0.03125
[boundaries]
y_min_friction = 0.2
[output]
times = [0.6]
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
[[materials]]
name = "copper"
[materials.eos]
type = "mie_gruneisen_us_up"
rho0 = "8.93 g/cm3"
c0 = "3.94 km/s"
s = 1.49
gruneisen0 = 2.02
[materials.strength]
type = "johnson_cook"
poisson_ratio = 0.34
yield_strength = "90 MPa"
hardening_modulus = "292 MPa"
hardening_exponent = 0.31
strain_rate_coefficient = 0.025
melt_temperature = 1356
specific_heat = "383 J/kg/K"
[[bodies]]
material = "steel"
density = "7.85 g/cm3"
velocity = ["800 m/s", "-300 m/s"]
[bodies.shape]
type = "disc"
centre = [0.3, 0.2]
radius = 0.15
[[bodies]]
material = "copper"
density = "8.93 g/cm3"
[bodies.shape]
type = "rectangle"
x_min = 0.47
x_max = 0.8
y_min = 0.0
y_max = 0.3
)";

TEST(SolidRestart, ContinuesBitForBitWithDeviatorPlasticStrainAndFriction) {
  const fs::path base = fs::temp_directory_path() / ("inchm_solid_restart_" + std::to_string(::getpid()));
  fs::remove_all(base);
  const auto scene = testing::scene_from_text(kScene);
  RunOptions straight;
  straight.out_dir = (base / "straight").string();
  straight.quiet = true;
  ASSERT_EQ(run_scene(scene, straight), 0);
  RunOptions resumed = straight;
  resumed.out_dir = (base / "resumed").string();
  resumed.restart_file = (base / "straight" / "fields" / "snapshot_00001.h5").string();
  ASSERT_EQ(run_scene(scene, resumed), 0);

  const auto mid = io::read_snapshot(base / "straight" / "fields" / "snapshot_00001.h5");
  const auto a = io::read_snapshot(base / "straight" / "fields" / "snapshot_00002.h5");
  const auto b = io::read_snapshot(base / "resumed" / "fields" / "snapshot_00001.h5");
  // The run must carry state worth restoring at the restart point.
  double eps = 0;
  for (double e : mid.real_fields.at("plastic_strain")) eps = std::max(eps, e);
  EXPECT_GT(eps, 0.01);
  EXPECT_LT(mid.attributes.numbers.at("ledger_friction_work"), 0.0);
  for (const char* name : {"stress_deviator", "stress_deviator_tt", "plastic_strain", "plastic_strain_rate"})
    EXPECT_TRUE(a.real_fields.count(name)) << name;
  EXPECT_EQ(a.attributes.step, b.attributes.step);
  for (const auto& [name, values] : a.real_fields) {
    ASSERT_TRUE(b.real_fields.count(name)) << name;
    EXPECT_EQ(values, b.real_fields.at(name)) << name;
  }
  EXPECT_EQ(a.attributes.numbers.at("ledger_friction_work"), b.attributes.numbers.at("ledger_friction_work"));
  EXPECT_EQ(a.attributes.numbers.at("ledger_boundary_work"), b.attributes.numbers.at("ledger_boundary_work"));
  fs::remove_all(base);
}

TEST(SolidRestart, RejectsADumpWithoutTheDeviator) {
  // A gas run's dump has no stress deviator: restarting a solid scene from it is an input error,
  // refused by the restart policy (a material's model changed) before the datasets are read.
  const fs::path base = fs::temp_directory_path() / ("inchm_solid_restart_bad_" + std::to_string(::getpid()));
  fs::remove_all(base);
  std::string gas = testing::colliding_box_scene("planar");
  gas.replace(gas.find("end_time = 10.0"), 15, "end_time = 0.01");
  RunOptions o;
  o.out_dir = (base / "gas").string();
  o.quiet = true;
  ASSERT_EQ(run_scene(testing::scene_from_text(gas), o), 0);
  std::string solid = gas;
  solid +=
      "[materials.strength]\ntype = \"ideal_elastoplastic\"\nyield_strength = \"0.1 GPa\"\nshear_modulus = \"1 GPa\"\n";
  // (appended to the last [[materials]] table, "heavy")
  RunOptions r = o;
  r.out_dir = (base / "solid").string();
  r.restart_file = (base / "gas" / "fields" / "snapshot_00001.h5").string();
  try {
    run_scene(testing::scene_from_text(solid), r);
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(".strength.type: (absent) -> "), std::string::npos) << e.what();
  }
  fs::remove_all(base);
}

}  // namespace
}  // namespace inchm
