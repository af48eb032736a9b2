#pragma once
// Test support: scenes from inline TOML text, and stepping a Simulation without output.
#include <unistd.h>
#include <atomic>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include "scene/scene.hpp"
#include "sim/balance.hpp"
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

/// Take `steps` steps of the plan at the stability limit, as the driver does (the first limit
/// sees the initial divergence); probe(sim, stage) runs after every stage.
template <class Probe>
void advance(Simulation& sim, int steps, Probe&& probe) {
  prepare_first_step(sim);
  for (int k = 0; k < steps; ++k) {
    sim.dt = sim.dt_stable;
    for (const auto& stage : sim.plan) {
      stage.run(sim);
      probe(sim, stage);
    }
    sim.time += sim.dt;
    ++sim.step;
  }
}
inline void advance(Simulation& sim, int steps) {
  advance(sim, steps, [](const Simulation&, const Stage&) {});
}

/// A probe for advance: sum over steps of dt |f_i| after the node forces (the round-off scale
/// of a momentum balance, whose sums of large node forces and wall reactions cancel).
struct ForceImpulse {
  double total = 0;
  void operator()(const Simulation& sim, const Stage& stage) {
    if (stage.name != "advance_nodes") return;
    for (std::size_t i = 0; i < sim.grid.node_count(); ++i)
      total += sim.dt * std::hypot(sim.grid.force_x[i], sim.grid.force_y[i]);
  }
};

/// The driver's balances (sim/balance.hpp) of the present state against `base`.
inline Balance balance_now(const Simulation& sim, const Baseline& base) {
  return balance(conserved_sums(sim.particles, static_cast<int>(sim.materials.size())).back(), sim.ledger, base,
                 sim.geometry.axisymmetric());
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
