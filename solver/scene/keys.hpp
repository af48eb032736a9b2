#pragma once
/// @file keys.hpp
/// @brief Declared scene keys: every module lists its keys (type, default, unit, range, doc) in
/// one table of KeySpec. The same table validates the scene, fills defaults, writes the
/// effective scene and generates docs/scene_reference.md (`inchm keys --markdown`).

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/units.hpp"

namespace inchm::scene {

enum class KeyKind {
  Quantity,      ///< a number, optionally with a unit ("0.7 GPa"); stored in internal units
  Integer,       ///< a whole number
  Boolean,       ///< true / false
  Choice,        ///< one of a fixed list of words
  Text,          ///< free text (names)
  QuantityList,  ///< an array of quantities of one dimension ([0, "1 km/s"])
};

/// One end of a range: the bound (in internal units) and whether it is excluded.
struct Bound {
  double value = 0;
  bool open = false;  ///< true: the bound itself is not allowed ("> 0"), false: it is (">= 0")
};

/// The values a numeric key accepts, written as in the reference: "(0, 1]", "[1, 8]", "> 1",
/// ">= 0", "< 0.5", "<= 1"; empty: any finite value. Read once from that text, so the
/// declaration, the check and the reference say the same thing.
struct Range {
  std::optional<Bound> min, max;

  Range() = default;
  /// Not explicit, so a key table can write the range as text. A malformed text is a bug in the
  /// table, not in a scene: std::logic_error.
  Range(const char* text);  // NOLINT(google-explicit-constructor)

  bool contains(double x) const;
  bool empty() const { return !min && !max; }
  /// The range as it was written (normalised): "(0, 1]", "> 1"; "" when empty.
  std::string to_string() const;
};

/// One declared key of a scene block.
struct KeySpec {
  std::string name;  ///< key inside its block
  KeyKind kind = KeyKind::Quantity;
  std::string default_value;           ///< TOML literal of the default; empty means required
  units::Dimension dimension{};        ///< for Quantity and QuantityList
  std::string doc;                     ///< one line for the reference
  std::vector<std::string> choices{};  ///< for Choice
  Range range{};                       ///< for Quantity, Integer and (each element of) QuantityList
};

/// Constructors for key tables: a default is a TOML literal ("" = required), a range is its text.
namespace key {
inline KeySpec quantity(std::string name, std::string def, units::Dimension d, std::string doc, Range range = {}) {
  return {std::move(name), KeyKind::Quantity, std::move(def), d, std::move(doc), {}, range};
}
inline KeySpec integer(std::string name, std::string def, std::string doc, Range range = {}) {
  return {std::move(name), KeyKind::Integer, std::move(def), units::dimensionless(), std::move(doc), {}, range};
}
inline KeySpec boolean(std::string name, std::string def, std::string doc) {
  return {std::move(name), KeyKind::Boolean, std::move(def), units::dimensionless(), std::move(doc), {}, {}};
}
inline KeySpec choice(std::string name, std::string def, std::vector<std::string> choices, std::string doc) {
  return {
      std::move(name), KeyKind::Choice, std::move(def), units::dimensionless(), std::move(doc), std::move(choices), {}};
}
inline KeySpec text(std::string name, std::string def, std::string doc) {
  return {std::move(name), KeyKind::Text, std::move(def), units::dimensionless(), std::move(doc), {}, {}};
}
/// An array of quantities; `each` is the range of every element.
inline KeySpec quantity_list(std::string name, std::string def, units::Dimension d, std::string doc, Range each = {}) {
  return {std::move(name), KeyKind::QuantityList, std::move(def), d, std::move(doc), {}, each};
}
}  // namespace key

/// A named block (e.g. "grid") and the keys it accepts.
struct BlockSpec {
  std::string name;
  std::string doc;
  std::vector<KeySpec> keys;
};

}  // namespace inchm::scene
