#pragma once
/// @file keys.hpp
/// @brief Declared scene keys: every module lists its keys (type, default, unit, doc) in one
/// table of KeySpec. The same table validates the scene, fills defaults, writes the effective
/// scene and generates docs/scene_reference.md (`inchm keys --markdown`).

#include <string>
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

/// One declared key of a scene block.
struct KeySpec {
  std::string name;  ///< key inside its block
  KeyKind kind = KeyKind::Quantity;
  std::string default_value;           ///< TOML literal of the default; empty means required
  units::Dimension dimension{};        ///< for Quantity and QuantityList
  std::string doc;                     ///< one line for the reference
  std::vector<std::string> choices{};  ///< for Choice
};

/// A named block (e.g. "grid") and the keys it accepts.
struct BlockSpec {
  std::string name;
  std::string doc;
  std::vector<KeySpec> keys;
};

}  // namespace inchm::scene
