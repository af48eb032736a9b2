#pragma once
/// @file units.hpp
/// @brief The internal unit system (cm, g, µs, K) and parsing of quantities written with units.
///
/// Every number inside the solver is in these units, so velocity is cm/µs, density g/cm³,
/// pressure g/(cm·µs²) = 100 GPa = 1 Mbar, energy g·cm²/µs² = 1e5 J and specific energy
/// cm²/µs² = 1e8 J/kg. Scene files may write quantities with units ("0.7 GPa", "2.1 km/s");
/// this module converts them, and says clearly what is wrong when the unit does not fit.

#include <string>
#include <string_view>

namespace inchm::units {

/// Exponents of the base dimensions length, mass, time and temperature.
struct Dimension {
  int length = 0, mass = 0, time = 0, temperature = 0;
  bool operator==(const Dimension&) const = default;
};

/// @name Named dimensions used by the scene-key registry
/// @{
Dimension dimensionless();
Dimension length();
Dimension time();
Dimension mass();
Dimension velocity();
Dimension density();
Dimension pressure();
Dimension energy();
Dimension specific_energy();
Dimension temperature();
Dimension specific_heat();
Dimension acceleration();
Dimension rate();
/// Dynamic viscosity: pressure × time.
Dimension viscosity();
/// @}

/// The name of a known dimension ("pressure"), else the exponents ("L^1 M^1 T^-2"; temperature
/// is written K).
std::string to_string(const Dimension& dimension);

/// The internal unit of a dimension, readable by a person: "cm/us", "g/cm^3",
/// "100 GPa (g/(cm*us^2))". Dimensionless is "1".
std::string internal_unit_name(const Dimension& dimension);

/// The internal unit of a dimension spelled so that parse_as reads it back with a factor of
/// exactly one: "cm/us", "g/cm^3", "Mbar" (pressure), "g*cm^2/us^2" (energy), "1/us" (rate);
/// "" for dimensionless. Writing "X " + this gives the same double as the bare number X.
std::string internal_unit_symbol(const Dimension& dimension);

/// A value in internal units together with its dimension.
struct Quantity {
  double value;
  Dimension dimension;
};

/// Parse "0.7 GPa", "2.1 km/s", "7.85 g/cm^3", "7.85 g/cc", "0.02cm", "1e-3", "300 K",
/// "1.2e5 J/kg", "10 us", "-0.5 MPa", "1/s". A bare number is dimensionless as written, meaning
/// "already in internal units".
///
/// Unit expressions are symbols joined by '*', '/' or a space ("J/kg/K" is J/(kg·K)); a symbol may
/// carry a power ("cm^3", "cm3", "s^-1", "cm³"). Symbols are case sensitive (m is metre, M is
/// mega). Throws std::invalid_argument saying what is wrong (unknown unit symbol, malformed
/// number); the caller adds the file and line.
Quantity parse_quantity(std::string_view text);

/// Parse @p text and return its value in internal units of @p expected. A bare number is taken as
/// already being in internal units of that dimension; a number with a unit must have that
/// dimension, else std::invalid_argument("expected a pressure (e.g. '0.7 GPa'), got a velocity
/// 'km/s'").
double parse_as(std::string_view text, const Dimension& expected);

}  // namespace inchm::units
