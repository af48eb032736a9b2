// Strength models against hand values, the shear modulus from Poisson's ratio, and the scene
// validation of the shared keys.
#include <gtest/gtest.h>

#include <cmath>

#include "eos/mie_gruneisen.hpp"
#include "strength/models.hpp"
#include "support/scene_fixture.hpp"

namespace inchm {
namespace {

struct Out {
  double y, g;
};

Out eval(const StrengthModel& m, double rho, double e, double p, double eps, double rate) {
  std::vector<std::int32_t> idx{0};
  Out o{};
  m.evaluate({&idx, &rho, &e, &p, &eps, &rate, &o.y, &o.g});
  return o;
}

std::string steel_scene(const std::string& strength) {
  return R"([run]
end_time = 1.0
[grid]
x_min = 0.0
x_max = 1.0
y_min = 0.0
y_max = 0.1
cell = 0.05
[[materials]]
name = "steel"
[materials.eos]
type = "mie_gruneisen"
rho0 = "7.85 g/cm3"
c0 = "4.67 km/s"
n = 5
gruneisen = 2
[materials.strength]
)" + strength +
         R"(
[[bodies]]
material = "steel"
density = "7.85 g/cm3"
[bodies.shape]
type = "rectangle"
x_min = 0.0
x_max = 1.0
y_min = 0.0
y_max = 0.1
)";
}

std::string error_of(const std::string& text, const std::vector<std::string>& sets = {}) {
  try {
    testing::scene_from_text(text, sets);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

const char* kIdeal = "type = \"ideal_elastoplastic\"\nyield_strength = \"0.7 GPa\"\npoisson_ratio = 0.28";

TEST(StrengthModels, ShearModulusFromPoissonRatioAndTheEosBulkModulus) {
  const auto s = testing::scene_from_text(steel_scene(kIdeal));
  Simulation sim(s);
  ASSERT_TRUE(sim.materials[0].strength);
  EXPECT_EQ(sim.materials[0].strength.get(), s.material_models[0].strength.get());  // built once, by the loader
  // G = 3 K (1 - 2 nu) / (2 (1 + nu)), K = rho0 c0^2 = 1.71199865 (171.2 GPa): 88.27 GPa.
  EXPECT_NEAR(sim.materials[0].strength->shear_modulus0(), 0.8827493039062501, 1e-15);
  const auto o = eval(*sim.materials[0].strength, 8.0, 0.01, 0.1, 0.3, 1.0);
  EXPECT_DOUBLE_EQ(o.y, 0.007);
  EXPECT_NEAR(o.g, 0.8827493039062501, 1e-15);
  EXPECT_TRUE(sim.particles.has_strength);
}

TEST(StrengthModels, JohnsonCookHandValueAndMelt) {
  // A 350 MPa, B 275 MPa, n 0.36, C 0.022, m 1, T_melt 1793 K, c_v 477 J/kg/K (an Armco-like
  // set); eps_p 0.1 at 1e4 /s and T = 800 K. Value from the formula in Python.
  const auto s = testing::scene_from_text(steel_scene(
      "type = \"johnson_cook\"\nshear_modulus = \"80 GPa\"\nyield_strength = \"350 MPa\"\nhardening_modulus = \"275 "
      "MPa\"\nhardening_exponent = 0.36\nstrain_rate_coefficient = 0.022\nmelt_temperature = 1793\nspecific_heat = "
      "\"477 J/kg/K\""));
  Simulation sim(s);
  const auto& m = *sim.materials[0].strength;
  const double cv = 4.77e-6;  // 477 J/kg/K in cm^2/(us^2 K)
  const auto o = eval(m, 7.85, 500 * cv, 0.0, 0.1, 1e-2);
  EXPECT_NEAR(o.y, 0.0037597338062802057, 1e-16);
  EXPECT_DOUBLE_EQ(o.g, 0.8);
  // Below the reference rate the rate term is 1; at T_melt there is no strength.
  EXPECT_NEAR(eval(m, 7.85, 0.0, 0.0, 0.0, 1e-9).y, 0.0035, 1e-17);
  EXPECT_EQ(eval(m, 7.85, 1500 * cv, 0.0, 0.0, 0.0).y, 0.0);
}

TEST(StrengthModels, SteinbergGuinanHandValueCapAndMelt) {
  // Copper-like SG set: G0 47.7 GPa, Y0 0.12 GPa, Y_max 0.64 GPa, beta 36, n 0.45, A 2.83 /Mbar,
  // B -3.77e-4 /K, T_melt 1790 K, c_v 383 J/kg/K, on a rho0 8.93 EOS; rho 9.5, P 0.1 (10 GPa),
  // T 500 K, eps_p 0.05. Values from the formula in Python.
  const std::string text = R"([run]
end_time = 1.0
[grid]
x_min = 0.0
x_max = 1.0
y_min = 0.0
y_max = 0.1
cell = 0.05
[[materials]]
name = "copper"
[materials.eos]
type = "mie_gruneisen_us_up"
rho0 = 8.93
c0 = "3.94 km/s"
s = 1.49
gruneisen0 = 2.02
[materials.strength]
type = "steinberg_guinan"
shear_modulus = "47.7 GPa"
yield_strength = "0.12 GPa"
max_yield_strength = "0.64 GPa"
hardening_coefficient = 36
hardening_exponent = 0.45
pressure_coefficient = "2.83 1/Mbar"
temperature_coefficient = -3.77e-4
melt_temperature = 1790
specific_heat = "383 J/kg/K"
[[bodies]]
material = "copper"
density = 8.93
[bodies.shape]
type = "rectangle"
x_min = 0.0
x_max = 1.0
y_min = 0.0
y_max = 0.1
)";
  const auto s = testing::scene_from_text(text);
  Simulation sim(s);
  const auto& m = *sim.materials[0].strength;
  const double cv = 3.83e-6;
  const auto o = eval(m, 9.5, 200 * cv, 0.1, 0.05, 0.0);
  EXPECT_NEAR(o.g, 0.5732695084016224, 1e-15);
  EXPECT_NEAR(o.y, 0.0022921488866735826, 1e-16);
  // Work hardening is capped at Y_max (times G/G0 = 1 at rest, room temperature).
  EXPECT_NEAR(eval(m, 8.93, 0.0, 0.0, 100.0, 0.0).y, 0.0064, 1e-17);
  const auto molten = eval(m, 8.93, 1500 * cv, 0.0, 0.0, 0.0);
  EXPECT_EQ(molten.y, 0.0);
  EXPECT_EQ(molten.g, 0.0);
}

TEST(StrengthModels, SceneErrorsNameTheKey) {
  EXPECT_NE(error_of(steel_scene("type = \"ideal_elastoplastic\"\nyield_strength = \"0.7 GPa\"")).find("shear_modulus"),
            std::string::npos);
  const std::string both = error_of(steel_scene(std::string(kIdeal) + "\nshear_modulus = \"80 GPa\""));
  EXPECT_NE(both.find("not both"), std::string::npos) << both;
  EXPECT_NE(error_of(steel_scene(kIdeal), {"materials.0.strength.poisson_ratio=0.6"}).find("[0, 0.5)"),
            std::string::npos);
  EXPECT_NE(error_of(steel_scene("type = \"von_mises\"")).find("unknown strength model"), std::string::npos);
  EXPECT_NE(error_of(steel_scene(std::string(kIdeal) + "\nsurprise = 1")).find("surprise"), std::string::npos);
  EXPECT_NE(error_of(steel_scene(kIdeal), {"materials.0.strength.lambda2=-1"}).find("lambda2"), std::string::npos);
  // Poisson's ratio needs the EOS's rho0 c0^2: an ideal gas has none.
  std::string gas = steel_scene(kIdeal);
  gas.replace(gas.find("type = \"mie_gruneisen\""), 22, "type = \"ideal_gas\"");
  for (const char* key : {"rho0 = \"7.85 g/cm3\"\n", "c0 = \"4.67 km/s\"\n", "n = 5\n", "gruneisen = 2\n"})
    gas.erase(gas.find(key), std::string(key).size());
  const std::string msg = error_of(gas);
  EXPECT_NE(msg.find("rho0 c0^2"), std::string::npos) << msg;
  EXPECT_NE(msg.find("poisson_ratio"), std::string::npos) << msg;
}

TEST(StrengthModels, EffectiveSceneListsTheStrengthBlockAndRereads) {
  const auto s = testing::scene_from_text(steel_scene(kIdeal));
  const std::string eff = s.effective_toml();
  EXPECT_NE(eff.find("[materials.strength]"), std::string::npos);
  const auto again = testing::scene_from_text(eff);
  ASSERT_TRUE(again.strength_blocks[0].has_value());
  EXPECT_DOUBLE_EQ(again.strength_blocks[0]->real("yield_strength"), 0.007);
}

}  // namespace
}  // namespace inchm
