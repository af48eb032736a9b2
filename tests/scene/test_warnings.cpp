// Scene warnings and the errors a new user meets first: a bare number in a dimensional key
// (read in internal units, warned about with the key, the unit and the line), a body partly or
// wholly outside the grid, and a bad --set value blamed on the command line.
#include <gtest/gtest.h>

#include <string>

#include "core/errors.hpp"
#include "core/units.hpp"
#include "sim/simulation.hpp"
#include "support/scene_fixture.hpp"

namespace inchm {
namespace {

// Every dimensional value carries its unit: no warnings. Line numbers matter below.
const std::string kWithUnits = R"([run]
end_time = "0.25 us"
[grid]
x_min = 0.0
x_max = "1 cm"
y_min = 0.0
y_max = "0.1 cm"
cell = "0.05 cm"
[[materials]]
name = "gas"
[materials.eos]
type = "ideal_gas"
gamma = 1.4
[[bodies]]
material = "gas"
density = "1 g/cm^3"
pressure = "1 Mbar"
[bodies.shape]
type = "rectangle"
x_min = 0.0
x_max = "1 cm"
y_min = 0.0
y_max = "0.1 cm"
)";

std::string replace(std::string s, const std::string& from, const std::string& to) {
  const auto at = s.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return s.replace(at, from.size(), to);
}

std::string all_warnings(const scene::Scene& s) {
  std::string out;
  for (const auto& w : s.warnings) out += w.text() + "\n";
  return out;
}

std::string error_of(const std::string& text, const std::vector<std::string>& overrides = {}) {
  try {
    const auto s = testing::scene_from_text(text, overrides);
    Simulation sim(s);
    seed_particles(sim);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(BareNumbers, SceneWithUnitsHasNoWarnings) {
  const auto s = testing::scene_from_text(kWithUnits);
  EXPECT_TRUE(s.warnings.empty()) << all_warnings(s);
}

TEST(BareNumbers, WarnNamingLineKeyAndTheUnitTheyWereReadIn) {
  const auto s = testing::scene_from_text(replace(kWithUnits, "density = \"1 g/cm^3\"", "density = 12"));
  ASSERT_EQ(s.warnings.size(), 1u) << all_warnings(s);
  const auto& w = s.warnings[0];
  EXPECT_EQ(w.where.line, 16);
  EXPECT_EQ(w.where.column, 11);
  EXPECT_DOUBLE_EQ(s.bodies[0].density, 12.0);  // still read, in internal units
  const std::string text = w.text();
  EXPECT_NE(text.find(":16:11: warning: key 'bodies.0.density' = 12 has no unit; read in internal units as 12 "
                      "g/cm^3 (density); write \"12 g/cm^3\" to silence this"),
            std::string::npos)
      << text;
}

TEST(BareNumbers, PressureSaysWhatItsInternalUnitIs) {
  const auto s = testing::scene_from_text(replace(kWithUnits, "pressure = \"1 Mbar\"", "pressure = 100"));
  ASSERT_EQ(s.warnings.size(), 1u) << all_warnings(s);
  EXPECT_NE(s.warnings[0].text().find("'bodies.0.pressure' = 100 has no unit; read in internal units as 100 Mbar "
                                      "(pressure, 1 Mbar = 100 GPa); write \"100 Mbar\""),
            std::string::npos)
      << s.warnings[0].text();
}

TEST(BareNumbers, ListsAndNumbersInStringsWarnZeroDoesNot) {
  auto text = replace(kWithUnits, "pressure = \"1 Mbar\"", "pressure = \"1 Mbar\"\nvelocity = [0.5, 0]");
  text = replace(text, "end_time = \"0.25 us\"", "end_time = \"0.25\"");
  const auto s = testing::scene_from_text(text);
  ASSERT_EQ(s.warnings.size(), 2u) << all_warnings(s);
  EXPECT_NE(s.warnings[0].text().find("key 'run.end_time' = 0.25 has no unit"), std::string::npos);
  EXPECT_NE(s.warnings[1].text().find("key 'bodies.0.velocity' = [0.5, 0] has no unit; read in internal units as "
                                      "[0.5, 0] cm/us (velocity); write [\"0.5 cm/us\", \"0 cm/us\"]"),
            std::string::npos)
      << s.warnings[1].text();
  // x_min = 0.0 and y_min = 0.0 are bare but zero: the same in every unit, no warning.
}

TEST(BareNumbers, InternalUnitSymbolsReadBackBitForBit) {
  for (const auto& d :
       {units::length(), units::time(), units::mass(), units::velocity(), units::density(), units::pressure(),
        units::energy(), units::specific_energy(), units::temperature(), units::specific_heat(), units::acceleration(),
        units::rate(), units::viscosity(), units::Dimension{-2, 1, -3, 1}}) {
    const std::string symbol = units::internal_unit_symbol(d);
    for (const char* x : {"0.1", "1e-7", "0.0078125", "-4.74", "123456.789"}) {
      const double bare = units::parse_as(x, d);
      EXPECT_EQ(units::parse_as(std::string(x) + " " + symbol, d), bare) << x << " " << symbol;
    }
  }
}

TEST(SetBlame, ErrorsAndWarningsInASetValueNameTheCommandLine) {
  const std::string unit = error_of(kWithUnits, {"grid.cell=3 km/s"});
  EXPECT_EQ(unit.rfind("command line: --set grid.cell=\"3 km/s\": error: key 'grid.cell': expected a length", 0), 0u)
      << unit;
  const std::string key = error_of(kWithUnits, {"grid.bogus=3"});
  EXPECT_EQ(key.rfind("command line: --set grid.bogus=3: error: unknown key 'grid.bogus'", 0), 0u) << key;
  const std::string range = error_of(kWithUnits, {"run.cfl=7"});
  EXPECT_EQ(range.rfind("command line: --set run.cfl=7: error: key 'run.cfl'", 0), 0u) << range;
  const std::string type = error_of(kWithUnits, {"grid.geometry=3"});
  EXPECT_EQ(type.rfind("command line: --set grid.geometry=3: error: key 'grid.geometry'", 0), 0u) << type;
  // A relation between a file key and a --set one blames the --set.
  const std::string cells = error_of(kWithUnits, {"grid.cell=0.03cm"});
  EXPECT_EQ(cells.rfind("command line: --set grid.cell=0.03cm: error: key 'grid.cell'", 0), 0u) << cells;

  const auto s = testing::scene_from_text(kWithUnits, {"bodies.0.density=2"});
  ASSERT_EQ(s.warnings.size(), 1u) << all_warnings(s);
  EXPECT_EQ(s.warnings[0].text(),
            "command line: --set bodies.0.density=2: warning: key 'bodies.0.density' = 2 has no unit; read in "
            "internal units as 2 g/cm^3 (density); write \"2 g/cm^3\" to silence this");
}

TEST(ClippedBodies, PartlyOutsideWarnsWithTheCountsAtTheBodysLine) {
  // 20 x 2 cells, 4 particles each; the body reaches 0.5 cm past x_min: 10 x 2 cells dropped.
  const auto s =
      testing::scene_from_text(replace(kWithUnits, "rectangle\"\nx_min = 0.0", "rectangle\"\nx_min = \"-0.5 cm\""));
  ASSERT_EQ(s.warnings.size(), 1u) << all_warnings(s);
  EXPECT_EQ(s.warnings[0].where.line, 14);  // [[bodies]]
  EXPECT_NE(
      s.warnings[0].text().find("warning: body 0 (material 'gas') is partly outside the grid: 80 of 240 "
                                "particles dropped (grid x 0..1 cm, y 0..0.1 cm; body x -0.5..1 cm, y 0..0.1 cm)"),
      std::string::npos)
      << s.warnings[0].text();
  Simulation sim(s);
  seed_particles(sim);
  EXPECT_EQ(sim.particles.size(), 160u);
}

TEST(ClippedBodies, BodiesOnTheBoundaryOrCutByTheAxisDoNotWarn) {
  // Exactly the grid (the scene as it is): no warning.
  EXPECT_TRUE(testing::scene_from_text(kWithUnits).warnings.empty());
  // A disc centred on the axis of an axisymmetric grid: its lower half is the mirror image.
  auto axi = replace(kWithUnits, "[grid]\n", "[grid]\ngeometry = \"axisymmetric\"\n");
  axi = replace(axi, "[[materials]]", "[boundaries]\ny_min = \"axis\"\n[[materials]]");
  axi +=
      "[[bodies]]\nmaterial = \"gas\"\ndensity = \"2 g/cm^3\"\n[bodies.shape]\ntype = \"disc\"\n"
      "centre = [\"0.5 cm\", 0]\nradius = \"0.08 cm\"\n";
  const auto s = testing::scene_from_text(axi);
  EXPECT_TRUE(s.warnings.empty()) << all_warnings(s);
}

TEST(ClippedBodies, ABodyWithNoParticlesIsAnErrorAtItsLine) {
  const std::string outside = error_of(replace(kWithUnits, "rectangle\"\nx_min = 0.0\nx_max = \"1 cm\"",
                                               "rectangle\"\nx_min = \"2 cm\"\nx_max = \"3 cm\""));
  EXPECT_NE(outside.find(":14:1: error: body 0 (material 'gas') has no particles: it is wholly outside the grid"),
            std::string::npos)
      << outside;
  // 0.01 cm wide between the particles at x = 0.5 +- 0.0125 cm.
  const std::string small = error_of(replace(kWithUnits, "rectangle\"\nx_min = 0.0\nx_max = \"1 cm\"",
                                             "rectangle\"\nx_min = \"0.495 cm\"\nx_max = \"0.505 cm\""));
  EXPECT_NE(small.find(":14:1: error: body 0 (material 'gas') has no particles: it is smaller than a particle"),
            std::string::npos)
      << small;
  // Covered by a later body (which replaces it where they overlap).
  const std::string covered = error_of(kWithUnits +
                                       "[[bodies]]\nmaterial = \"gas\"\ndensity = \"2 g/cm^3\"\n"
                                       "[bodies.shape]\ntype = \"rectangle\"\nx_min = 0.0\nx_max = \"1 "
                                       "cm\"\ny_min = 0.0\ny_max = \"0.1 cm\"\n");
  EXPECT_NE(covered.find(":14:1: error: body 0 (material 'gas') has no particles: later bodies"), std::string::npos)
      << covered;
}

}  // namespace
}  // namespace inchm
