/// @file monitors.cpp
/// @brief The monitor registry: [[monitors]] type -> implementation.

#include "monitors/monitor.hpp"
#include "scene/scene.hpp"

namespace inchm {

std::unique_ptr<Monitor> make_rod_impact(const scene::Block& b, const scene::Scene& scene, const Simulation& sim,
                                         std::string name);

std::vector<std::unique_ptr<Monitor>> make_monitors(const scene::Scene& scene, const Simulation& sim) {
  std::vector<std::unique_ptr<Monitor>> out;
  for (const auto& b : scene.monitor_blocks) {
    std::string name = b.text("name");
    if (name.empty()) name = b.text("type");
    for (const auto& m : out)
      if (m->name() == name) b.fail("name", "two monitors are called '" + name + "'");
    // Only one type so far; the choice key of the spec rejects any other.
    out.push_back(make_rod_impact(b, scene, sim, name));
  }
  return out;
}

}  // namespace inchm
