#include "sim/events.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "scene/scene_specs.hpp"
#include "sim/simulation.hpp"

namespace inchm {
namespace {

/// The counting parameters an event may set: the scheme setting each one drives, and the key
/// table that gives its range.
struct Settable {
  const char* key;
  double SchemeSettings::*setting;
  const scene::BlockSpec& (*spec)();
};

const Settable kSettable[] = {
    {"run.cfl", &SchemeSettings::cfl, scene::specs::run},
    {"run.max_volume_change", &SchemeSettings::max_volume_change, scene::specs::run},
    {"viscosity.linear", &SchemeSettings::c_linear, scene::specs::viscosity},
    {"viscosity.quadratic", &SchemeSettings::c_quadratic, scene::specs::viscosity},
    {"numerics.flip", &SchemeSettings::flip, scene::specs::numerics},
    {"numerics.flip_in_shocks", &SchemeSettings::flip_in_shocks, scene::specs::numerics},
    {"numerics.shock_share", &SchemeSettings::shock_share, scene::specs::numerics},
};

const Settable* settable(const std::string& key) {
  for (const auto& s : kSettable)
    if (key == s.key) return &s;
  return nullptr;
}

std::string settable_list() {
  std::string out;
  for (const auto& s : kSettable) out += (out.empty() ? "" : ", ") + std::string(s.key);
  return out;
}

const scene::Range* range_of(const Settable& s) {
  const std::string name = std::string(s.key).substr(std::string(s.key).find('.') + 1);
  for (const auto& k : s.spec().keys)
    if (k.name == name) return &k.range;
  return nullptr;
}

Event::Action action_of(const std::string& a) {
  if (a == "output") return Event::Action::Output;
  if (a == "restart_dump") return Event::Action::RestartDump;
  if (a == "stop") return Event::Action::Stop;
  if (a == "set") return Event::Action::Set;
  if (a == "off") return Event::Action::Off;
  return Event::Action::On;
}

}  // namespace

std::string Event::describe() const {
  std::ostringstream os;
  switch (action) {
    case Action::Output:
      os << "output";
      break;
    case Action::RestartDump:
      os << "restart dump";
      break;
    case Action::Stop:
      os << "stop";
      break;
    case Action::Set:
      os << "set " << key << " = " << value;
      break;
    case Action::Off:
      os << "switch " << process << " off";
      break;
    case Action::On:
      os << "switch " << process << " on";
      break;
  }
  if (by_step) os << " after step " << step;
  else os << " at t = " << time << " us";
  os << " (" << where.file << ":" << where.line << ")";
  return os.str();
}

std::vector<Event> scene_events(const Simulation& sim) {
  std::vector<Event> events;
  for (const auto& b : sim.scene().event_blocks) {
    Event e;
    e.action = action_of(b.text("action"));
    e.by_step = b.was_given("step");
    e.time = b.real("time");
    e.step = b.integer("step");
    e.key = b.text("key");
    e.value = b.real("value");
    e.process = b.text("process");
    e.where = b.location();
    if (e.action == Event::Action::Set) {
      const Settable* s = settable(e.key);
      if (!s) b.fail("key", "an event can set " + settable_list() + "; got '" + e.key + "'");
      const scene::Range* r = range_of(*s);
      if (r && !r->contains(e.value))
        b.fail("value", e.key + " must be in " + r->to_string() + "; got " + std::to_string(e.value));
    } else if (!e.key.empty()) {
      b.fail("key", "'key' belongs to action \"set\"");
    }
    if (e.action == Event::Action::Off || e.action == Event::Action::On) {
      const auto it = std::find(sim.process_names.begin(), sim.process_names.end(), e.process);
      if (it == sim.process_names.end()) {
        std::string running;
        for (const auto& n : sim.process_names) running += (running.empty() ? "" : ", ") + n;
        b.fail("process", "'" + e.process + "' is not a process of this scene (running: " +
                              (running.empty() ? "none" : running) + ")");
      }
      if (!sim.processes[static_cast<std::size_t>(it - sim.process_names.begin())]->can_pause())
        b.fail("process", "process '" + e.process +
                              "' cannot be switched off during a run (its stages replace or feed others; only a "
                              "force or a smoothing can pause)");
    } else if (!e.process.empty()) {
      b.fail("process", "'process' belongs to actions \"off\" and \"on\"");
    }
    events.push_back(e);
  }
  return events;
}

bool is_due(const Event& e, const Simulation& sim) {
  if (e.by_step) return sim.step >= e.step;
  const double end = sim.scene().run.real("end_time");
  return sim.time >= e.time - 1e-12 * end;
}

void apply_change(Simulation& sim, const Event& e) {
  auto& paused = sim.paused_processes;
  if (e.action == Event::Action::Set) {
    sim.settings.*(settable(e.key)->setting) = e.value;
  } else if (e.action == Event::Action::Off) {
    if (std::find(paused.begin(), paused.end(), e.process) == paused.end()) paused.push_back(e.process);
  } else if (e.action == Event::Action::On) {
    paused.erase(std::remove(paused.begin(), paused.end(), e.process), paused.end());
  }
}

}  // namespace inchm
