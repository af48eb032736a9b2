#include "sim/restart_policy.hpp"

#include <array>
#include <map>
#include <sstream>
#include <string_view>

#include <toml++/toml.h>

#include "core/errors.hpp"

namespace inchm {
namespace {

/// The declaration: a key matches the first rule whose pattern equals it or, for "block.*",
/// starts with "block.". Keys matching none may not change.
struct Declared {
  std::string_view pattern;
  bool may_change;
  std::string_view reason;
};

constexpr std::array kRules{
    Declared{"grid.geometry", false, "planar and axisymmetric particles have different masses (slab or torus)"},
    Declared{"grid.*", true, "the particles carry all state: a new grid is a restart without remapping"},
    Declared{"run.*", true, "time control"},
    Declared{"numerics.*", true, "a numerical choice"},
    Declared{"viscosity.*", true, "a numerical choice"},
    Declared{"output.*", true, "what is written"},
    Declared{"monitors.*", true, "measurements; monitors start afresh on a restart"},
    Declared{"events.*", true, "the interrupt table: what the run does from now on"},
    Declared{"contact.gap_check", true, "a numerical choice of the contact"},
    Declared{"contact.gap_tolerance", true, "a numerical choice of the contact"},
    Declared{"contact.max_fields", true, "a numerical choice of the separation"},
    Declared{"contact.fragment_interval", true, "a numerical choice of the separation"},
    Declared{"contact.*", false, "the contact's physics (friction, heat, which fields) is part of the problem"},
    Declared{"materials.*", false, "a material's constants and models made the particles' state"},
    Declared{"bodies.*", false,
             "bodies seed the particles at the start; a restart takes them from the dump, so a change would be "
             "ignored"},
    Declared{"boundaries.*", false, "the boundaries are part of the problem"},
    Declared{"body_force.*", false, "the body force is part of the problem"},
};

/// "materials[1].eos.rho0" -> "materials.eos.rho0".
std::string without_indices(const std::string& path) {
  std::string out;
  bool skip = false;
  for (char c : path) {
    if (c == '[') skip = true;
    else if (c == ']') skip = false;
    else if (!skip) out += c;
  }
  return out;
}

/// Every leaf of a TOML tree as "path" -> its TOML text; arrays of tables get indices.
void flatten(const toml::node& node, const std::string& path, std::map<std::string, std::string>& out) {
  if (const auto* table = node.as_table()) {
    for (const auto& [key, value] : *table)
      flatten(value, path.empty() ? std::string(key.str()) : path + "." + std::string(key.str()), out);
  } else if (const auto* array = node.as_array(); array && array->is_array_of_tables()) {
    for (std::size_t k = 0; k < array->size(); ++k) flatten(*array->get(k), path + "[" + std::to_string(k) + "]", out);
  } else {
    std::ostringstream os;
    node.visit([&](const auto& concrete) { os << concrete; });
    out[path] = os.str();
  }
}

std::map<std::string, std::string> leaves(const std::string& toml_text, const std::string& what,
                                          const std::string& dump_file) {
  std::map<std::string, std::string> out;
  try {
    flatten(toml::parse(toml_text), "", out);
  } catch (const toml::parse_error& e) {
    throw InputError(SourceLocation{dump_file, 0, 0}, what + " does not parse: " + std::string(e.description()));
  }
  return out;
}

}  // namespace

RestartRule restart_rule(const std::string& key) {
  for (const auto& rule : kRules) {
    const std::string_view p = rule.pattern;
    const bool prefix = p.ends_with(".*");
    if (prefix ? std::string_view(key).starts_with(p.substr(0, p.size() - 1)) : key == p)
      return {rule.may_change, std::string(rule.reason)};
  }
  return {false, "not declared as changeable on a restart"};
}

std::vector<std::string> check_restart_changes(const std::string& dumped_scene, const std::string& restart_scene,
                                               const std::string& dump_file) {
  const auto before = leaves(dumped_scene, "the dump's scene (attribute 'scene')", dump_file);
  const auto after = leaves(restart_scene, "the restart's scene", dump_file);
  std::map<std::string, std::pair<std::string, std::string>> changed;  // path -> (before, after)
  for (const auto& [path, value] : before) {
    const auto it = after.find(path);
    const std::string now = it == after.end() ? "(absent)" : it->second;
    if (now != value) changed[path] = {value, now};
  }
  for (const auto& [path, value] : after)
    if (!before.count(path)) changed[path] = {"(absent)", value};

  std::vector<std::string> allowed;
  std::string refused;
  for (const auto& [path, values] : changed) {
    const RestartRule rule = restart_rule(without_indices(path));
    const std::string line = path + ": " + values.first + " -> " + values.second + " (" + rule.reason + ")";
    if (rule.may_change) allowed.push_back(line);
    else refused += "\n  " + line;
  }
  if (!refused.empty())
    throw InputError(SourceLocation{dump_file, 0, 0},
                     "the restart changes keys that may not change on a restart (docs/restart.md):" + refused);
  return allowed;
}

}  // namespace inchm
