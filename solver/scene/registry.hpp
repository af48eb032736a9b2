#pragma once
/// @file registry.hpp
/// @brief A registry maps a scene name (`type = "ideal_gas"`) to an entry: the model's key
/// table and its factory. EOS, strength models and monitors each have one; these helpers are
/// the one lookup they share.

#include <algorithm>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace inchm::scene {

/// Scene name -> entry, in the order the scene reference lists them.
template <class Entry>
using Registry = std::vector<std::pair<std::string, Entry>>;

/// The entry registered as `name`, or nullptr.
template <class Entry>
const Entry* find_entry(const Registry<Entry>& registry, std::string_view name) {
  const auto it = std::find_if(registry.begin(), registry.end(), [&](const auto& e) { return e.first == name; });
  return it == registry.end() ? nullptr : &it->second;
}

/// The registered names, quoted, for an error message: `"a" "b"`.
template <class Entry>
std::string registered_names(const Registry<Entry>& registry) {
  std::string out;
  for (const auto& e : registry) out += (out.empty() ? "\"" : " \"") + e.first + "\"";
  return out;
}

}  // namespace inchm::scene
