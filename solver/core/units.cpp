#include "core/units.hpp"

#include <array>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <optional>
#include <stdexcept>
#include <system_error>

namespace inchm::units {

namespace {

constexpr Dimension kDimensionless{};
constexpr Dimension kLength{1, 0, 0, 0};
constexpr Dimension kMass{0, 1, 0, 0};
constexpr Dimension kTime{0, 0, 1, 0};
constexpr Dimension kTemperature{0, 0, 0, 1};
constexpr Dimension kVelocity{1, 0, -1, 0};
constexpr Dimension kAcceleration{1, 0, -2, 0};
constexpr Dimension kDensity{-3, 1, 0, 0};
constexpr Dimension kPressure{-1, 1, -2, 0};
constexpr Dimension kEnergy{2, 1, -2, 0};
constexpr Dimension kForce{1, 1, -2, 0};
constexpr Dimension kSpecificEnergy{2, 0, -2, 0};
constexpr Dimension kSpecificHeat{2, 0, -2, -1};
constexpr Dimension kRate{0, 0, -1, 0};
constexpr Dimension kViscosity{-1, 1, -1, 0};
constexpr Dimension kVolume{3, 0, 0, 0};

/// A dimension the scene registry names, with how to print it and an example for messages.
struct NamedDimension {
  std::string_view name;
  Dimension dimension;
  std::string_view unit_name;
  std::string_view example;
  std::string_view symbol;  ///< the internal unit as the parser reads it, a factor of exactly 1
};

constexpr std::array kNamedDimensions{
    NamedDimension{"dimensionless", kDimensionless, "1", "0.5", ""},
    NamedDimension{"length", kLength, "cm", "0.02 cm", "cm"},
    NamedDimension{"time", kTime, "us", "10 us", "us"},
    NamedDimension{"mass", kMass, "g", "1 g", "g"},
    NamedDimension{"velocity", kVelocity, "cm/us", "2.1 km/s", "cm/us"},
    NamedDimension{"density", kDensity, "g/cm^3", "7.85 g/cm^3", "g/cm^3"},
    NamedDimension{"pressure", kPressure, "100 GPa (g/(cm*us^2))", "0.7 GPa", "Mbar"},
    NamedDimension{"energy", kEnergy, "1e5 J (g*cm^2/us^2)", "1 kJ", "g*cm^2/us^2"},
    NamedDimension{"specific energy", kSpecificEnergy, "1e8 J/kg (cm^2/us^2)", "1.2e5 J/kg", "cm^2/us^2"},
    NamedDimension{"temperature", kTemperature, "K", "300 K", "K"},
    NamedDimension{"specific heat", kSpecificHeat, "1e8 J/(kg*K) (cm^2/(us^2*K))", "450 J/kg/K", "cm^2/us^2/K"},
    NamedDimension{"acceleration", kAcceleration, "cm/us^2", "9.81 m/s^2", "cm/us^2"},
    NamedDimension{"rate", kRate, "1/us", "1e4 1/s", "1/us"},
    NamedDimension{"viscosity", kViscosity, "1e5 Pa*s (g/(cm*us))", "1e-3 Pa*s", "Mbar*us"},
};

const NamedDimension* find_named(const Dimension& d) {
  for (const auto& named : kNamedDimensions) {
    if (named.dimension == d) return &named;
  }
  return nullptr;
}

/// A unit symbol without prefix. Every supported unit is an exact power of ten in cm-g-µs, so a
/// conversion is a single multiplication or division by 10^n (one rounding, no drift).
struct BaseUnit {
  std::string_view symbol;
  Dimension dimension;
  int pow10;        // 1 symbol = 10^pow10 internal units
  bool prefixable;  // "cc" is an alias, not a unit to put "k" in front of
};

constexpr std::array kBaseUnits{
    BaseUnit{"m", kLength, 2, true},      BaseUnit{"g", kMass, 0, true},        BaseUnit{"s", kTime, 6, true},
    BaseUnit{"K", kTemperature, 0, true}, BaseUnit{"Pa", kPressure, -11, true}, BaseUnit{"bar", kPressure, -6, true},
    BaseUnit{"J", kEnergy, -5, true},     BaseUnit{"N", kForce, -7, true},      BaseUnit{"Hz", kRate, -6, true},
    BaseUnit{"cc", kVolume, 0, false},
};

struct Prefix {
  std::string_view symbol;
  int pow10;
};

// Both the micro sign (U+00B5) and Greek mu (U+03BC) are accepted: they look identical.
constexpr std::array kPrefixes{
    Prefix{"n", -9}, Prefix{"u", -6}, Prefix{"\xC2\xB5", -6}, Prefix{"\xCE\xBC", -6}, Prefix{"m", -3},
    Prefix{"c", -2}, Prefix{"k", 3},  Prefix{"M", 6},         Prefix{"G", 9},
};

/// A unit expression reduced to its dimension and power of ten.
struct UnitFactor {
  Dimension dimension;
  int pow10 = 0;
};

void accumulate(UnitFactor& total, const UnitFactor& factor, int exponent) {
  total.dimension.length += exponent * factor.dimension.length;
  total.dimension.mass += exponent * factor.dimension.mass;
  total.dimension.time += exponent * factor.dimension.time;
  total.dimension.temperature += exponent * factor.dimension.temperature;
  total.pow10 += exponent * factor.pow10;
}

std::optional<UnitFactor> lookup_symbol(std::string_view symbol) {
  // An exact symbol wins over a prefix reading, so "Pa" is never "P" + "a".
  for (const auto& base : kBaseUnits) {
    if (base.symbol == symbol) return UnitFactor{base.dimension, base.pow10};
  }
  for (const auto& prefix : kPrefixes) {
    if (symbol.size() <= prefix.symbol.size() || !symbol.starts_with(prefix.symbol)) continue;
    const std::string_view rest = symbol.substr(prefix.symbol.size());
    for (const auto& base : kBaseUnits) {
      if (base.prefixable && base.symbol == rest) {
        return UnitFactor{base.dimension, base.pow10 + prefix.pow10};
      }
    }
  }
  return std::nullopt;
}

bool is_space(char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r'; }
bool is_digit(char c) { return c >= '0' && c <= '9'; }
bool is_ascii_letter(char c) { return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z'); }

std::string_view trim(std::string_view s) {
  while (!s.empty() && is_space(s.front())) s.remove_prefix(1);
  while (!s.empty() && is_space(s.back())) s.remove_suffix(1);
  return s;
}

std::string quoted(std::string_view s) {
  std::string q;
  q.reserve(s.size() + 2);
  q += '\'';
  q += s;
  q += '\'';
  return q;
}

/// Length of a micro sign / Greek mu at the front of @p s, else 0.
std::size_t mu_length(std::string_view s) {
  if (s.starts_with("\xC2\xB5") || s.starts_with("\xCE\xBC")) return 2;
  return 0;
}

/// Superscript characters allowed as powers ("cm³", "s⁻¹").
struct Superscript {
  std::string_view utf8;
  int digit;  // -1 for the superscript minus
};
constexpr std::array kSuperscripts{
    Superscript{"\xE2\x81\xBB", -1},
    Superscript{"\xC2\xB9", 1},
    Superscript{"\xC2\xB2", 2},
    Superscript{"\xC2\xB3", 3},
};

/// Parses unit expressions: symbols joined by '*', '/' or whitespace, each with optional power.
/// Division applies to the next symbol only, so "J/kg/K" is J/(kg*K) and "J/kg*K" is (J/kg)*K.
class UnitParser {
 public:
  UnitParser(std::string_view unit, std::string_view whole) : s_(unit), whole_(whole) {}

  UnitFactor parse() {
    UnitFactor total;
    skip_space();
    // "1/s": the number parser stops before '/', so the expression may start with a division.
    // "5 1/s": an explicit numerator 1 is accepted too.
    if (peek() == '1' && next_non_space_after(1) == '/') {
      ++pos_;
      skip_space();
    }
    bool first = true;
    while (true) {
      skip_space();
      if (at_end()) break;
      int sign = 1;
      const char c = peek();
      if (c == '*' && first) fail("nothing to multiply before '*'");
      if (c == '*' || c == '/') {
        sign = c == '/' ? -1 : 1;
        ++pos_;
        skip_space();
        if (at_end()) fail("missing unit symbol after '" + std::string(1, c) + "'");
      }
      // Without an operator, symbols side by side multiply ("Pa s", "N m").
      if (!starts_symbol()) fail("unexpected " + describe_here());
      const std::string_view symbol = read_symbol();
      const auto factor = lookup_symbol(symbol);
      if (!factor) {
        throw std::invalid_argument("unknown unit symbol " + quoted(symbol) + " in " + quoted(whole_));
      }
      accumulate(total, *factor, sign * read_power());
      first = false;
    }
    return total;
  }

 private:
  bool at_end() const { return pos_ >= s_.size(); }
  char peek() const { return at_end() ? '\0' : s_[pos_]; }
  std::string_view rest() const { return s_.substr(pos_); }

  void skip_space() {
    while (!at_end() && is_space(s_[pos_])) ++pos_;
  }

  char next_non_space_after(std::size_t offset) const {
    std::size_t i = pos_ + offset;
    while (i < s_.size() && is_space(s_[i])) ++i;
    return i < s_.size() ? s_[i] : '\0';
  }

  bool starts_symbol() const { return is_ascii_letter(peek()) || mu_length(rest()) > 0; }

  std::string_view read_symbol() {
    const std::size_t start = pos_;
    while (!at_end()) {
      if (is_ascii_letter(s_[pos_])) {
        ++pos_;
      } else if (const std::size_t n = mu_length(rest())) {
        pos_ += n;
      } else {
        break;
      }
    }
    return s_.substr(start, pos_ - start);
  }

  /// "^3", "^-1", "3", "-1" or superscripts; 1 when there is none.
  int read_power() {
    if (peek() == '^') {
      ++pos_;
      if (!is_digit(peek()) && !((peek() == '-' || peek() == '+') && pos_ + 1 < s_.size() && is_digit(s_[pos_ + 1]))) {
        fail("missing exponent after '^'");
      }
      return read_integer();
    }
    if (is_digit(peek()) || (peek() == '-' && pos_ + 1 < s_.size() && is_digit(s_[pos_ + 1]))) {
      return read_integer();
    }
    return read_superscript().value_or(1);
  }

  int read_integer() {
    const char* first = s_.data() + pos_;
    if (*first == '+') ++first;
    const char* last = first;
    const char* end = s_.data() + s_.size();
    if (last < end && *last == '-') ++last;
    while (last < end && is_digit(*last)) ++last;
    int value = 0;
    const auto [ptr, ec] = std::from_chars(first, last, value);
    if (ec != std::errc{} || ptr != last || std::abs(value) > kMaxPower) {
      fail("exponent out of range");
    }
    pos_ = static_cast<std::size_t>(last - s_.data());
    return value;
  }

  std::optional<int> read_superscript() {
    int sign = 1;
    if (rest().starts_with(kSuperscripts[0].utf8)) {
      sign = -1;
      pos_ += kSuperscripts[0].utf8.size();
    }
    for (const auto& sup : kSuperscripts) {
      if (sup.digit > 0 && rest().starts_with(sup.utf8)) {
        pos_ += sup.utf8.size();
        return sign * sup.digit;
      }
    }
    if (sign < 0) fail("superscript minus without a digit");
    return std::nullopt;
  }

  std::string describe_here() const {
    if (is_digit(peek())) return "number " + quoted(rest());
    return "character " + quoted(rest().substr(0, 1));
  }

  [[noreturn]] void fail(const std::string& what) const { throw std::invalid_argument(what + " in " + quoted(whole_)); }

  static constexpr int kMaxPower = 12;
  std::string_view s_;
  std::string_view whole_;
  std::size_t pos_ = 0;
};

/// 10^n, exact for |n| <= 22 (all the powers units produce in practice).
double exact_pow10(int n) {
  double p = 1.0;
  for (int i = 0; i < n && i < 22; ++i) p *= 10.0;
  return n <= 22 ? p : std::pow(10.0, n);
}

double scale_by_pow10(double value, int pow10) {
  // Dividing by an exact 10^n rounds once, where multiplying by an inexact 1e-n would round twice.
  return pow10 >= 0 ? value * exact_pow10(pow10) : value / exact_pow10(-pow10);
}

/// A quantity as parsed, with the unit text kept for error messages ("" for a bare number).
struct ParsedQuantity {
  Quantity quantity;
  std::string_view unit;
};

/// Length of the number at the front of @p s, or throws naming @p whole as malformed.
std::size_t scan_number(std::string_view s, std::string_view whole) {
  const auto malformed = [&] { throw std::invalid_argument("malformed number " + quoted(whole)); };
  std::size_t i = 0;
  if (i < s.size() && (s[i] == '+' || s[i] == '-')) ++i;
  std::size_t digits = 0;
  while (i < s.size() && is_digit(s[i])) ++i, ++digits;
  if (i < s.size() && s[i] == '.') {
    ++i;
    while (i < s.size() && is_digit(s[i])) ++i, ++digits;
  }
  if (digits == 0) malformed();
  if (i < s.size() && (s[i] == 'e' || s[i] == 'E')) {
    std::size_t j = i + 1;
    if (j < s.size() && (s[j] == '+' || s[j] == '-')) ++j;
    if (j < s.size() && is_digit(s[j])) {
      while (j < s.size() && is_digit(s[j])) ++j;
      i = j;
    } else if (j >= s.size() || !is_ascii_letter(s[j])) {  // NOLINT(bugprone-branch-clone): 2 cases, 2 comments
      malformed();  // "1e", "1e+", "1e-x": a broken exponent, not a unit starting with 'e'
    } else if (j != i + 1) {
      malformed();  // "1e+m"
    }
  }
  // "1.2.3", "1,5", "12a3" is caught by the unit parser; these are clearly a broken number.
  if (i < s.size() && (s[i] == '.' || s[i] == ',' || is_digit(s[i]))) malformed();
  return i;
}

ParsedQuantity parse_detailed(std::string_view text) {
  const std::string_view s = trim(text);
  if (s.empty()) {
    throw std::invalid_argument("empty quantity: expected a number, optionally with a unit");
  }
  const std::size_t n = scan_number(s, s);
  const char* first = s.data() + (s[0] == '+' ? 1 : 0);
  double value = 0.0;
  const auto [ptr, ec] = std::from_chars(first, s.data() + n, value);
  if (ec == std::errc::result_out_of_range) {
    throw std::invalid_argument("number out of range in " + quoted(s));
  }
  if (ec != std::errc{} || ptr != s.data() + n) {
    throw std::invalid_argument("malformed number " + quoted(s));
  }
  const std::string_view unit = trim(s.substr(n));
  if (unit.empty()) return {Quantity{value, kDimensionless}, unit};

  const UnitFactor factor = UnitParser(unit, s).parse();
  const double internal = scale_by_pow10(value, factor.pow10);
  if (!std::isfinite(internal)) {
    throw std::invalid_argument("value out of range in internal units: " + quoted(s));
  }
  return {Quantity{internal, factor.dimension}, unit};
}

/// "a pressure", "an energy", "a quantity of dimension L^1 M^1 T^-2".
std::string with_article(const Dimension& d) {
  const NamedDimension* named = find_named(d);
  if (named == nullptr) return "a quantity of dimension " + to_string(d);
  if (d == kDimensionless) return "a dimensionless number";
  const char first = named->name.front();
  const bool vowel = first == 'a' || first == 'e' || first == 'i' || first == 'o' || first == 'u';
  return (vowel ? "an " : "a ") + std::string(named->name);
}

}  // namespace

Dimension dimensionless() { return kDimensionless; }
Dimension length() { return kLength; }
Dimension time() { return kTime; }
Dimension mass() { return kMass; }
Dimension velocity() { return kVelocity; }
Dimension density() { return kDensity; }
Dimension pressure() { return kPressure; }
Dimension energy() { return kEnergy; }
Dimension specific_energy() { return kSpecificEnergy; }
Dimension temperature() { return kTemperature; }
Dimension specific_heat() { return kSpecificHeat; }
Dimension acceleration() { return kAcceleration; }
Dimension rate() { return kRate; }
Dimension viscosity() { return kViscosity; }

std::string to_string(const Dimension& d) {
  if (const NamedDimension* named = find_named(d)) return std::string(named->name);
  std::string s;
  const auto add = [&s](const char* symbol, int exponent) {
    if (exponent == 0) return;
    if (!s.empty()) s += ' ';
    s += symbol;
    s += '^';
    s += std::to_string(exponent);
  };
  add("L", d.length);
  add("M", d.mass);
  add("T", d.time);
  add("K", d.temperature);
  return s;
}

std::string internal_unit_name(const Dimension& d) {
  if (const NamedDimension* named = find_named(d)) return std::string(named->unit_name);
  // Not a named dimension: spell it in base units, e.g. "g*cm/us^2".
  std::string numerator;
  std::string denominator;
  int denominator_terms = 0;
  const auto add = [&](const char* symbol, int exponent) {
    if (exponent == 0) return;
    std::string& side = exponent > 0 ? numerator : denominator;
    if (!side.empty()) side += '*';
    side += symbol;
    if (std::abs(exponent) != 1) {
      side += '^';
      side += std::to_string(std::abs(exponent));
    }
    if (exponent < 0) ++denominator_terms;
  };
  add("g", d.mass);
  add("cm", d.length);
  add("us", d.time);
  add("K", d.temperature);
  if (numerator.empty()) numerator += '1';
  if (denominator.empty()) return numerator;
  return numerator + "/" + (denominator_terms > 1 ? "(" + denominator + ")" : denominator);
}

std::string internal_unit_symbol(const Dimension& d) {
  if (const NamedDimension* named = find_named(d)) return std::string(named->symbol);
  // Base units one by one, each a factor of exactly 1: "g*cm^2/us^3/K".
  std::string numerator;
  std::string denominator;
  const auto add = [&](const char* symbol, int exponent) {
    if (exponent == 0) return;
    std::string term = symbol;
    if (std::abs(exponent) != 1) term += "^" + std::to_string(std::abs(exponent));
    if (exponent > 0) numerator += (numerator.empty() ? "" : "*") + term;
    else denominator += "/" + term;
  };
  add("g", d.mass);
  add("cm", d.length);
  add("us", d.time);
  add("K", d.temperature);
  return (numerator.empty() ? "1" : numerator) + denominator;
}

Quantity parse_quantity(std::string_view text) { return parse_detailed(text).quantity; }

double parse_as(std::string_view text, const Dimension& expected) {
  const ParsedQuantity parsed = parse_detailed(text);
  // A bare number is already in internal units, whatever the dimension.
  if (parsed.unit.empty() || parsed.quantity.dimension == expected) return parsed.quantity.value;
  std::string message = "expected " + with_article(expected);
  if (const NamedDimension* named = find_named(expected)) {
    message += " (e.g. " + quoted(named->example) + ")";
  }
  message += ", got " + with_article(parsed.quantity.dimension) + " " + quoted(parsed.unit);
  throw std::invalid_argument(message);
}

}  // namespace inchm::units
