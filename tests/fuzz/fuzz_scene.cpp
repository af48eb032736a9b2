// libFuzzer target: what `inchm check SCENE.toml` does, on the fuzz input as the scene text.
// load_scene_text (the in-memory entry load_scene uses), then, for scenes small enough to keep
// the fuzzer fast, the Simulation, the seeded particles, the effective scene and the step plan.
// Lines "#@set key=value" at the start of the input are --set overrides (their parser is fuzzed too).
#include <omp.h>

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "fuzz_common.hpp"
#include "scene/scene.hpp"
#include "sim/simulation.hpp"
#include "sim/step_plan.hpp"

namespace {

// Caps on what is built (the scene is still parsed and validated whatever its size): node
// count times velocity fields, and an upper bound of the particles the bodies can seed.
constexpr double kMaxNodes = 2.0e4;
constexpr double kMaxParticles = 2.0e4;

bool small_enough(const inchm::scene::Scene& s) {
  double fields = 1.0;
  if (s.contact) {
    fields = static_cast<double>(s.bodies.size());
    if (s.contact->text("fields") == "fragments")
      fields = std::max(fields, static_cast<double>(s.contact->integer("max_fields")));
  }
  if ((s.cells_x + 7.0) * (s.cells_y + 7.0) * fields > kMaxNodes) return false;
  double particles = 0;
  for (const auto& b : s.bodies) {
    const auto box = b.region.bounds();
    const double wx = std::clamp(box[1], s.x_min, s.x_max) - std::clamp(box[0], s.x_min, s.x_max);
    const double wy = std::clamp(box[3], s.y_min, s.y_max) - std::clamp(box[2], s.y_min, s.y_max);
    const double per_cell = static_cast<double>(b.particles_per_cell) * b.particles_per_cell;
    particles += (wx / s.cell + 2.0) * (wy / s.cell + 2.0) * per_cell;
  }
  return particles <= kMaxParticles;
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  omp_set_num_threads(1);
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  std::vector<std::string> overrides;
  std::size_t at = 0;
  while (text.compare(at, 6, "#@set ") == 0) {
    const std::size_t end = std::min(text.find('\n', at), text.size());
    overrides.push_back(text.substr(at + 6, end - at - 6));
    at = end + 1;
    if (at >= text.size()) break;
  }
  inchm::fuzz::expect_clean_failure([&] {
    const inchm::scene::Scene scene = inchm::scene::load_scene_text(text, "fuzz.toml", overrides);
    if (!small_enough(scene)) return;
    inchm::Simulation sim(scene);
    inchm::seed_particles(sim);
    const std::string effective = scene.effective_toml();
    const std::string plan = inchm::describe(sim.plan, true);
    if (effective.empty() || plan.empty()) std::abort();
  });
  return 0;
}
