// Rectilinear blocks (sim/decomposition.hpp): cuts that split the particle count evenly, blocks
// closest to square, owners, and keeping a block's particles. On one rank (no mpirun): the
// counts are the particles this process holds, as after seeding.
#include <gtest/gtest.h>

#include <algorithm>
#include <numeric>
#include <set>

#include "core/errors.hpp"
#include "sim/decomposition.hpp"
#include "support/scene_fixture.hpp"

namespace inchm {
namespace {

const char* kBox = R"(
[run]
end_time = 1.0
[grid]
x_min = 0.0
x_max = 4.0
y_min = 0.0
y_max = 1.0
cell = 0.1
[[materials]]
name = "gas"
[materials.eos]
type = "ideal_gas"
gamma = 1.4
[[bodies]]
material = "gas"
density = 1.0
pressure = 1.0
[bodies.shape]
type = "rectangle"
x_min = 0.0
x_max = 1.0
y_min = 0.0
y_max = 1.0
[[bodies]]
material = "gas"
density = 1.0
pressure = 1.0
[bodies.shape]
type = "rectangle"
x_min = 1.0
x_max = 4.0
y_min = 0.0
y_max = 0.5
)";

TEST(Decomposition, CutsSplitTheParticleCountAndBlocksAreNearSquare) {
  const auto scene = testing::scene_from_text(kBox);
  Simulation sim(scene);
  seed_particles(sim);
  const std::size_t n = sim.particles.size();
  for (int ranks : {2, 3, 4}) {
    const Decomposition d = balanced_blocks(sim, ranks);
    ASSERT_EQ(d.px * d.py, ranks);
    EXPECT_EQ(d.px, ranks);  // a 40 x 10 grid: blocks along x are the squarer ones
    std::vector<long> count(static_cast<std::size_t>(ranks), 0);
    for (std::size_t p = 0; p < n; ++p)
      ++count[static_cast<std::size_t>(d.owner(sim, sim.particles.x[p], sim.particles.y[p]))];
    EXPECT_EQ(std::accumulate(count.begin(), count.end(), 0L), static_cast<long>(n));
    // Cuts fall on cell columns: each block within one column's particles of n / ranks.
    const long column = 2 * 10 * 2;  // the first body's columns hold 2 x 20 particles (2 per cell and direction)
    for (long c : count) EXPECT_LE(std::abs(c - static_cast<long>(n) / ranks), column) << ranks << " ranks";
    EXPECT_LE(Decomposition::imbalance(count), 1.0 + static_cast<double>(column * ranks) / static_cast<double>(n));
  }
}

TEST(Decomposition, EveryParticleHasOneOwnerAndKeepingSplitsTheStore) {
  const auto scene = testing::scene_from_text(kBox);
  Simulation sim(scene);
  seed_particles(sim);
  const Decomposition d = balanced_blocks(sim, 2);
  std::set<std::int32_t> seen;
  for (int rank = 0; rank < 2; ++rank) {
    Simulation part(scene);
    seed_particles(part);
    keep_own_particles(part, d, rank);
    for (std::size_t p = 0; p < part.particles.size(); ++p) {
      EXPECT_EQ(d.owner(part, part.particles.x[p], part.particles.y[p]), rank);
      EXPECT_TRUE(seen.insert(part.particles.id[p]).second);  // no particle on two ranks
    }
    std::size_t listed = 0;
    for (const auto& m : part.materials) listed += m.particles.size();
    EXPECT_EQ(listed, part.particles.size());  // the material lists follow
  }
  EXPECT_EQ(seen.size(), sim.particles.size());
  // A particle past a side belongs to the edge block.
  EXPECT_EQ(d.owner(sim, -1.0, 0.5), 0);
  EXPECT_EQ(d.owner(sim, 9.0, 0.5), 1);
}

TEST(Decomposition, MoreRanksThanTheGridCanShareIsBadInput) {
  const auto scene = testing::scene_from_text(kBox);
  Simulation sim(scene);
  seed_particles(sim);
  EXPECT_THROW(balanced_blocks(sim, 401), InputError);  // 400 cells
  EXPECT_THROW(balanced_blocks(sim, 41 * 11), InputError);
}

}  // namespace
}  // namespace inchm
