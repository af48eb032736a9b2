#pragma once
/// @file events.hpp
/// @brief The interrupt table (M19): [[events]] that act once when the run reaches their time or
/// step: an output, a restart dump, a stop, a new value for a counting parameter, a process
/// switched off or on.

#include <string>
#include <vector>

#include "core/errors.hpp"

namespace inchm {

class Simulation;

struct Event {
  enum class Action { Output, RestartDump, Stop, Set, Off, On };
  Action action = Action::Output;
  bool by_step = false;
  double time = 0;  ///< [us], when !by_step
  long step = 0;    ///< when by_step
  std::string key;  ///< Set: "run.cfl", ...
  double value = 0;
  std::string process;  ///< Off / On
  SourceLocation where;
  /// Whether the event changes how the run goes on (set, off, on): applied again at a restart.
  bool changes_the_run() const { return action == Action::Set || action == Action::Off || action == Action::On; }
  /// "set run.cfl = 0.2 (scene.toml:40:1)"
  std::string describe() const;
};

/// The scene's events, checked against this simulation: a settable key and a value in its
/// range, a process that is running and can pause. InputError at the event's table.
std::vector<Event> scene_events(const Simulation& sim);

/// Whether the event is due at the simulation's present time and step.
bool is_due(const Event& e, const Simulation& sim);

/// Apply a Set / Off / On event to the simulation (its settings or its paused processes).
void apply_change(Simulation& sim, const Event& e);

}  // namespace inchm
