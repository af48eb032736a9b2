// The particles reordered by cell (numerics.sort_interval, stages/sort_particles.cpp): a
// permutation that keeps every field with its particle, in cell order, only on its steps.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>

#include "stages/stages.hpp"
#include "support/scene_fixture.hpp"

namespace inchm {
namespace {

/// Every real field and the integer ones of each particle, by id.
std::map<std::int32_t, std::vector<double>> by_id(ParticleStore& ps) {
  std::map<std::int32_t, std::vector<double>> out;
  const auto fields = ps.real_fields();
  for (std::size_t p = 0; p < ps.size(); ++p) {
    auto& row = out[ps.id[p]];
    for (const auto* f : fields) row.push_back((*f)[p]);
    row.push_back(ps.material[p]);
    if (ps.has_fields) row.push_back(ps.field[p]);
  }
  return out;
}

/// The store in reverse order (a layout in any order).
void reverse_order(ParticleStore& ps) {
  std::vector<std::uint32_t> reverse(ps.size());
  std::iota(reverse.rbegin(), reverse.rend(), 0u);
  std::vector<double> reals;
  std::vector<std::int32_t> ints;
  ps.permute(reverse, reals, ints);
}

TEST(SortParticles, PermutesEveryFieldWithItsParticleIntoCellOrder) {
  // Two solid bodies in contact with fracture: strength, damage and velocity-field arrays.
  const auto scene = scene::load_scene(std::string(INCHM_SOURCE_DIR) + "/validation/efp/efp_4.2.toml",
                                       {"grid.cell=0.2", "numerics.sort_interval=3"});
  Simulation sim(scene);
  seed_particles(sim);
  testing::advance(sim, 2);  // the sort ran at step 0; particles have moved since
  ASSERT_TRUE(sim.particles.has_strength && sim.particles.has_fields);
  ASSERT_TRUE(sim.particles.process_fields.count("damage"));
  // Mix the store up (a layout in any order), then sort.
  auto& ps = sim.particles;
  reverse_order(ps);
  sim.index_materials();
  const auto before = by_id(ps);
  sim.step = 3;  // a sorting step
  sort_particles(sim);
  EXPECT_EQ(by_id(ps), before);  // the same particles, each with all its values
  const Grid& g = sim.grid;
  auto key = [&](std::size_t p) {
    const auto i = std::clamp(static_cast<long>(std::floor((ps.x[p] - g.x_min()) / g.h())), 0L, g.cells_x() - 1L);
    const auto j = std::clamp(static_cast<long>(std::floor((ps.y[p] - g.y_min()) / g.h())), 0L, g.cells_y() - 1L);
    return (static_cast<long>(ps.field[p]) * g.cells_y() + j) * g.cells_x() + i;
  };
  for (std::size_t p = 1; p < ps.size(); ++p) ASSERT_LE(key(p - 1), key(p)) << "at " << p;
  // Stable: within a cell the mixed-up (reversed) order is kept, so ids fall.
  for (std::size_t p = 1; p < ps.size(); ++p)
    if (key(p - 1) == key(p)) ASSERT_GT(ps.id[p - 1], ps.id[p]);
  // The material lists follow the new order.
  std::size_t listed = 0;
  for (const auto& m : sim.materials)
    for (const auto p : m.particles) {
      ASSERT_EQ(sim.materials[ps.material[p]].name, m.name);
      ++listed;
    }
  EXPECT_EQ(listed, ps.size());
}

TEST(SortParticles, OnlyOnItsStepsAndNeverWhenOff) {
  for (const char* every : {"0", "5"}) {
    const auto scene = scene::load_scene(std::string(INCHM_SOURCE_DIR) + "/verification/sod/sod_x.toml",
                                         {std::string("numerics.sort_interval=") + every});
    Simulation sim(scene);
    seed_particles(sim);
    auto& ps = sim.particles;
    reverse_order(ps);
    const auto ids = ps.id;
    sim.step = 4;  // not a sorting step of either
    sort_particles(sim);
    EXPECT_EQ(ps.id, ids) << every;
    sim.step = 5;
    sort_particles(sim);
    if (std::string(every) == "0") EXPECT_EQ(ps.id, ids);
    else EXPECT_NE(ps.id, ids);
  }
}

}  // namespace
}  // namespace inchm
