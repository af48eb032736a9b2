#include "core/units.hpp"

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

namespace u = inchm::units;

namespace {

/// The message of the std::invalid_argument that parsing @p text throws, or "" if none.
template <typename F>
std::string invalid_argument_message(F&& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(UnitsDimension, NamedDimensionsAreDistinctAndNamed) {
  EXPECT_EQ(u::pressure(), (u::Dimension{-1, 1, -2, 0}));
  EXPECT_EQ(u::viscosity(), (u::Dimension{-1, 1, -1, 0}));
  EXPECT_EQ(u::specific_heat(), (u::Dimension{2, 0, -2, -1}));
  EXPECT_EQ(u::to_string(u::pressure()), "pressure");
  EXPECT_EQ(u::to_string(u::velocity()), "velocity");
  EXPECT_EQ(u::to_string(u::dimensionless()), "dimensionless");
  EXPECT_EQ(u::to_string(u::Dimension{1, 1, -2, 0}), "L^1 M^1 T^-2");
  EXPECT_EQ(u::to_string(u::Dimension{0, 0, 0, 2}), "K^2");
  EXPECT_NE(u::specific_energy(), u::energy());
  EXPECT_NE(u::rate(), u::time());
}

TEST(UnitsDimension, InternalUnitNames) {
  EXPECT_EQ(u::internal_unit_name(u::velocity()), "cm/us");
  EXPECT_EQ(u::internal_unit_name(u::density()), "g/cm^3");
  EXPECT_EQ(u::internal_unit_name(u::pressure()), "100 GPa (g/(cm*us^2))");
  EXPECT_EQ(u::internal_unit_name(u::length()), "cm");
  EXPECT_EQ(u::internal_unit_name(u::rate()), "1/us");
  EXPECT_EQ(u::internal_unit_name(u::Dimension{1, 1, -2, 0}), "g*cm/us^2");
  EXPECT_EQ(u::internal_unit_name(u::Dimension{-2, 0, -1, -1}), "1/(cm^2*us*K)");
}

TEST(UnitsParse, BareNumbersAreDimensionless) {
  for (const char* text : {"1e-3", "  1e-3 ", "0.001", "+1e-3", "1E-3", ".001", "1.0e-03"}) {
    const u::Quantity q = u::parse_quantity(text);
    EXPECT_DOUBLE_EQ(q.value, 1e-3) << text;
    EXPECT_EQ(q.dimension, u::dimensionless()) << text;
  }
  EXPECT_DOUBLE_EQ(u::parse_quantity("-2").value, -2.0);
  EXPECT_DOUBLE_EQ(u::parse_quantity("5.").value, 5.0);
}

TEST(UnitsParse, HandCheckedConversions) {
  struct Case {
    const char* text;
    double internal;
    u::Dimension dimension;
  };
  const Case cases[] = {
      {"1 GPa", 0.01, u::pressure()},  // 1e9 Pa * 1e-11
      {"0.7 GPa", 0.007, u::pressure()},
      {"-0.5 MPa", -5e-6, u::pressure()},
      {"1 Mbar", 1.0, u::pressure()},
      {"1 kbar", 1e-3, u::pressure()},
      {"1 bar", 1e-6, u::pressure()},
      {"1 Pa", 1e-11, u::pressure()},
      {"2.1 km/s", 0.21, u::velocity()},  // 2100 m/s = 2.1e5 cm / 1e6 us
      {"1 m/s", 1e-4, u::velocity()},
      {"1 mm/us", 0.1, u::velocity()},
      {"7.85 g/cm^3", 7.85, u::density()},
      {"7.85 g/cm3", 7.85, u::density()},
      {"7.85 g/cc", 7.85, u::density()},
      {"1 kg/m^3", 1e-3, u::density()},        // 1e3 g / 1e6 cm^3
      {"1 J/kg", 1e-8, u::specific_energy()},  // 1e4 cm^2 / 1e12 us^2
      {"1 MJ/kg", 0.01, u::specific_energy()},
      {"1.2e5 J/kg", 1.2e-3, u::specific_energy()},
      {"1 m^2/s^2", 1e-8, u::specific_energy()},
      {"1 J", 1e-5, u::energy()},
      {"1 kJ", 1e-2, u::energy()},
      {"300 K", 300.0, u::temperature()},
      {"10 ms", 1e4, u::time()},
      {"10 us", 10.0, u::time()},
      {"1 s", 1e6, u::time()},
      {"3 ns", 3e-3, u::time()},
      {"0.02cm", 0.02, u::length()},
      {"1 m", 100.0, u::length()},
      {"1 km", 1e5, u::length()},
      {"1 mm", 0.1, u::length()},
      {"1 um", 1e-4, u::length()},
      {"1 kg", 1e3, u::mass()},
      {"1 mg", 1e-3, u::mass()},
      {"1 N", 1e-7, u::Dimension{1, 1, -2, 0}},  // 1e3 g * 1e2 cm / 1e12 us^2
      {"1/s", 1e-6, u::rate()},
      {"1e6 1/s", 1.0, u::rate()},
      {"2 s^-1", 2e-6, u::rate()},
      {"2 s-1", 2e-6, u::rate()},
      {"1 Hz", 1e-6, u::rate()},
      {"9.81 m/s^2", 9.81e-10, u::acceleration()},
      {"450 J/kg/K", 4.5e-6, u::specific_heat()},
      {"1e-3 Pa*s", 1e-8, u::viscosity()},  // 1e-3 Pa*s = 1e-2 poise = 1e-8 internal
      {"1 Pa s", 1e-5, u::viscosity()},
      {"1 kg*m^-3", 1e-3, u::density()},
      {"1 kg m^-3", 1e-3, u::density()},
  };
  for (const Case& c : cases) {
    const u::Quantity q = u::parse_quantity(c.text);
    EXPECT_DOUBLE_EQ(q.value, c.internal) << c.text;
    EXPECT_EQ(q.dimension, c.dimension) << c.text << " parsed as " << u::to_string(q.dimension);
  }
}

TEST(UnitsParse, MicroSignsAndSuperscripts) {
  EXPECT_DOUBLE_EQ(u::parse_quantity("5 \xC2\xB5s").value, 5.0);  // micro sign
  EXPECT_DOUBLE_EQ(u::parse_quantity("5 \xCE\xBCs").value, 5.0);  // Greek mu
  EXPECT_DOUBLE_EQ(u::parse_quantity("20 \xC2\xB5m").value, 2e-3);
  const u::Quantity q = u::parse_quantity("7.85 g/cm\xC2\xB3");  // cm³
  EXPECT_DOUBLE_EQ(q.value, 7.85);
  EXPECT_EQ(q.dimension, u::density());
  EXPECT_EQ(u::parse_quantity("3 s\xE2\x81\xBB\xC2\xB9").dimension, u::rate());  // s⁻¹
}

TEST(UnitsParse, WhitespaceVariants) {
  for (const char* text : {"2.1 km/s", "2.1km/s", "  2.1 km/s  ", "2.1\tkm/s", "2.1 km / s", "2.1 km/ s", "2.1 km*s^-1",
                           "2.1 km * s^-1", "2.1 km s^-1"}) {
    const u::Quantity q = u::parse_quantity(text);
    EXPECT_DOUBLE_EQ(q.value, 0.21) << text;
    EXPECT_EQ(q.dimension, u::velocity()) << text;
  }
}

TEST(UnitsParse, CaseSensitiveSymbols) {
  EXPECT_DOUBLE_EQ(u::parse_quantity("1 Ms").value, 1e12);          // megasecond
  EXPECT_DOUBLE_EQ(u::parse_quantity("1 ms").value, 1e3);           // millisecond
  EXPECT_THROW(u::parse_quantity("1 gpa"), std::invalid_argument);  // not giga-pascal
}

TEST(UnitsParse, UnknownSymbolsAreNamed) {
  EXPECT_NE(invalid_argument_message([] { u::parse_quantity("3 xyz"); }).find("unknown unit symbol 'xyz'"),
            std::string::npos);
  EXPECT_NE(invalid_argument_message([] { u::parse_quantity("1 gpa"); }).find("unknown unit symbol 'gpa'"),
            std::string::npos);
  EXPECT_NE(invalid_argument_message([] { u::parse_quantity("2 km/hr"); }).find("unknown unit symbol 'hr'"),
            std::string::npos);
  EXPECT_NE(invalid_argument_message([] { u::parse_quantity("2 kcc"); }).find("'kcc'"), std::string::npos);
  EXPECT_NE(invalid_argument_message([] { u::parse_quantity("20 C"); }).find("'C'"), std::string::npos);
}

TEST(UnitsParse, MalformedInputIsRejected) {
  for (const char* text :
       {"",       "   ",     "abc",     "GPa",     "1.2.3", "1,5",     "--1",     "+-1",    "1e",
        "1e+",    "1e-GPa",  ".",       "-",       "e5",    "inf",     "nan",     "1 GPa/", "1 cm^",
        "1 cm^x", "1 km//s", "1 km/*s", "1 cm^99", "1e400", "1 (GPa)", "1 GPa 2", "1 Pa.s", "1 *s"}) {
    EXPECT_THROW(u::parse_quantity(text), std::invalid_argument) << "'" << text << "'";
  }
  EXPECT_NE(invalid_argument_message([] { u::parse_quantity("1.2.3 GPa"); }).find("malformed number"),
            std::string::npos);
  EXPECT_NE(invalid_argument_message([] { u::parse_quantity("abc"); }).find("malformed number"), std::string::npos);
}

TEST(UnitsParseAs, BareNumberIsInternalUnits) {
  EXPECT_DOUBLE_EQ(u::parse_as("0.007", u::pressure()), 0.007);
  EXPECT_DOUBLE_EQ(u::parse_as("  42 ", u::velocity()), 42.0);
  EXPECT_DOUBLE_EQ(u::parse_as("0.5", u::dimensionless()), 0.5);
}

TEST(UnitsParseAs, MatchingUnitIsConverted) {
  EXPECT_DOUBLE_EQ(u::parse_as("0.7 GPa", u::pressure()), 0.007);
  EXPECT_DOUBLE_EQ(u::parse_as("2.1 km/s", u::velocity()), 0.21);
  EXPECT_DOUBLE_EQ(u::parse_as("7.85 g/cc", u::density()), 7.85);
  EXPECT_DOUBLE_EQ(u::parse_as("1 MJ/kg", u::specific_energy()), 0.01);
  EXPECT_DOUBLE_EQ(u::parse_as("5 mm/km", u::dimensionless()), 5e-6);
}

TEST(UnitsParseAs, DimensionMismatchSaysWhatWasExpected) {
  const std::string message = invalid_argument_message([] { u::parse_as("2.1 km/s", u::pressure()); });
  EXPECT_EQ(message, "expected a pressure (e.g. '0.7 GPa'), got a velocity 'km/s'");

  const std::string energy = invalid_argument_message([] { u::parse_as("1 kJ/kg", u::energy()); });
  EXPECT_NE(energy.find("expected an energy"), std::string::npos) << energy;
  EXPECT_NE(energy.find("got a specific energy 'kJ/kg'"), std::string::npos) << energy;

  const std::string force = invalid_argument_message([] { u::parse_as("3 N", u::pressure()); });
  EXPECT_NE(force.find("L^1 M^1 T^-2 'N'"), std::string::npos) << force;

  const std::string number = invalid_argument_message([] { u::parse_as("3 GPa", u::dimensionless()); });
  EXPECT_NE(number.find("expected a dimensionless number"), std::string::npos) << number;

  EXPECT_THROW(u::parse_as("300 K", u::time()), std::invalid_argument);
  EXPECT_THROW(u::parse_as("1 GPa", u::viscosity()), std::invalid_argument);
  EXPECT_THROW(u::parse_as("1 xyz", u::length()), std::invalid_argument);
}
