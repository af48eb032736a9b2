#pragma once
// Test support: scenes from inline TOML text, and stepping a Simulation without output.
#include <unistd.h>
#include <atomic>
#include <filesystem>
#include <fstream>
#include <string>

#include "scene/scene.hpp"
#include "sim/simulation.hpp"
#include "stages/stages.hpp"

namespace inchm::testing {

/// Write `text` to a fresh temporary .toml file and return its path.
inline std::string write_scene_file(const std::string& text, const std::string& stem = "scene") {
  static std::atomic<int> counter{0};
  const auto dir = std::filesystem::temp_directory_path() / ("inchm_tests_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const auto path = dir / (stem + "_" + std::to_string(counter++) + ".toml");
  std::ofstream(path) << text;
  return path.string();
}

inline scene::Scene scene_from_text(const std::string& text, const std::vector<std::string>& overrides = {}) {
  return scene::load_scene(write_scene_file(text), overrides);
}

/// Take `steps` steps of the plan at the stability limit.
inline void advance(Simulation& sim, int steps) {
  locate_particles(sim);  // as the driver does: the first limit sees the initial divergence
  project_to_grid(sim);
  pressure_at_n(sim);
  choose_time_step(sim);
  for (int k = 0; k < steps; ++k) {
    sim.dt = sim.dt_stable;
    for (const auto& stage : sim.plan) stage.run(sim);
    sim.time += sim.dt;
    ++sim.step;
  }
}

/// A closed box of walls with a dense moving disc in a light gas (the collision exercises
/// shocks, viscosity and the walls). `geometry` is "planar" or "axisymmetric".
inline std::string colliding_box_scene(const std::string& geometry) {
  const bool axi = geometry == "axisymmetric";
  return std::string("[run]\nend_time = 10.0\n") + "[grid]\ngeometry = \"" + geometry +
         "\"\nx_min = 0.0\nx_max = 1.0\ny_min = 0.0\ny_max = 0.5\ncell = 0.03125\n" +
         "[boundaries]\nx_min = \"wall\"\nx_max = \"wall\"\ny_min = \"" + (axi ? "axis" : "wall") +
         "\"\ny_max = \"wall\"\n" +
         "[[materials]]\nname = \"light\"\n[materials.eos]\ntype = \"ideal_gas\"\ngamma = 1.4\n"
         "[[materials]]\nname = \"heavy\"\n[materials.eos]\ntype = \"ideal_gas\"\ngamma = 1.6666666666666667\n"
         "[[bodies]]\nmaterial = \"light\"\ndensity = 0.2\npressure = 0.1\n"
         "[bodies.shape]\ntype = \"rectangle\"\nx_min = 0.0\nx_max = 1.0\ny_min = 0.0\ny_max = 0.5\n"
         "[[bodies]]\nmaterial = \"heavy\"\ndensity = 3.0\npressure = 0.5\nvelocity = [1.5, 0.3]\n"
         "[bodies.shape]\ntype = \"disc\"\ncentre = [0.3, 0.2]\nradius = 0.15\n";
}

}  // namespace inchm::testing
