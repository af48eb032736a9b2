// The programmed burn's lighting (solver/processes/detonation/): distances to points and
// segments by hand; fast marching on an open grid against the straight-line times, and a wall
// that the front must go around.
#include <gtest/gtest.h>

#include <cmath>

#include "processes/detonation/detonation_process.hpp"
#include "processes/detonation/lighting.hpp"

namespace inchm {
namespace {

TEST(Detonation, DistanceToPointsAndSegments) {
  EXPECT_DOUBLE_EQ(distance_to_initiation(3, 4, {0, 0}, {}), 5.0);
  EXPECT_DOUBLE_EQ(distance_to_initiation(3, 4, {0, 0, 3, 5}, {}), 1.0);
  // Segment from (0, 0) to (0, 2): beside it, beyond its end.
  EXPECT_DOUBLE_EQ(distance_to_initiation(1.5, 1, {}, {0, 0, 0, 2}), 1.5);
  EXPECT_DOUBLE_EQ(distance_to_initiation(0, 5, {}, {0, 0, 0, 2}), 3.0);
  EXPECT_TRUE(std::isinf(distance_to_initiation(1, 1, {}, {})));
}

TEST(Detonation, FastMarchingOnAnOpenGridIsTheStraightLineToFirstOrder) {
  const LightingGrid g{0.0, 0.0, 0.05, 80, 80};
  const std::vector<unsigned char> all(80 * 80, 1);
  const double speed = 0.8;
  const auto t = march_lighting_times(g, all, {1.0, 1.0}, {}, speed, 0.5);
  double worst = 0;
  for (double x = 0.1; x < 4.0; x += 0.37)
    for (double y = 0.1; y < 4.0; y += 0.41) {
      const double exact = 0.5 + std::hypot(x - 1, y - 1) / speed;
      worst = std::max(worst, std::abs(lighting_time_at(g, t, x, y, speed) - exact));
    }
  EXPECT_LT(worst, 0.1);                                             // ~ h / D log terms; 3.3 us the longest time
  EXPECT_NEAR(lighting_time_at(g, t, 1.0, 1.0, speed), 0.5, 1e-12);  // at the source: exact
}

TEST(Detonation, TheFrontGoesAroundAWall) {
  // A wall of closed cells x in [1.0, 1.2), y below 1.5, on a 2 x 2 grid lit at (0.5, 0.5): the
  // point (1.5, 0.5) behind it is reached over the wall's top, not straight through.
  const LightingGrid g{0.0, 0.0, 0.05, 40, 40};
  std::vector<unsigned char> cells(40 * 40, 1);
  for (std::size_t j = 0; j < 30; ++j)
    for (std::size_t i = 20; i < 24; ++i) cells[j * 40 + i] = 0;
  const auto t = march_lighting_times(g, cells, {0.5, 0.5}, {}, 1.0, 0.0);
  const double around = std::hypot(0.5, 1.0) + 0.2 + std::hypot(0.3, 1.0);  // over both top corners
  EXPECT_NEAR(lighting_time_at(g, t, 1.5, 0.5, 1.0), around, 0.1);
  EXPECT_GT(lighting_time_at(g, t, 1.5, 0.5, 1.0), 1.0 + 0.5);  // far later than straight (1.0)
}

}  // namespace
}  // namespace inchm
