#pragma once
/// @file restart_policy.hpp
/// @brief What a restart may change (M21), declared per key, and the check that enforces it.
///
/// A snapshot carries the effective scene it was written under (attribute "scene"). A restart
/// compares it with its own effective scene key by key: time control, numerics, viscosity,
/// output, monitors and the grid's cell and extent may change (the particles carry all state,
/// so a new grid is a restart without remapping); the problem itself (materials, bodies,
/// boundaries, geometry, physics of contact, body force) may not, since the particles' state was
/// made by it. Every refused change is listed with its reason (InputError, exit 2).

#include <string>
#include <vector>

namespace inchm {

/// Whether a key (dotted path without array indices, e.g. "materials.eos.rho0") may change on a
/// restart, and why.
struct RestartRule {
  bool may_change;
  std::string reason;
};
RestartRule restart_rule(const std::string& key);

/// Compare the effective scene of a dump with the restart's. Throws InputError at @p dump_file
/// listing every refused change; returns one line per allowed change (for the log and summary).
std::vector<std::string> check_restart_changes(const std::string& dumped_scene, const std::string& restart_scene,
                                               const std::string& dump_file);

}  // namespace inchm
