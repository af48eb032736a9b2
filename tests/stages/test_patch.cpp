// Uniform-pressure patch test: on a perturbed particle layout whose domains still tile the
// box, a uniform pressure gives zero force at every interior node (GIMP) to round-off.
// Point-value linear hats fail it; the test checks that too, so it can tell them apart.
#include <gtest/gtest.h>

#include <cmath>

#include "support/scene_fixture.hpp"

namespace inchm {
namespace {

constexpr const char* kBox = R"(
[run]
end_time = 1.0
[grid]
x_min = 0.0
x_max = 1.0
y_min = 0.0
y_max = 1.0
cell = 0.0625
[[materials]]
name = "gas"
[materials.eos]
type = "ideal_gas"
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
)";

/// A smooth monotone map of [0, 1] onto itself.
double warp(double s, double a) { return s + a * std::sin(2 * M_PI * s) / (2 * M_PI); }

/// Seed, then map each particle's domain (a rectangle) by warps — x by a fixed one, y by one whose
/// strength `y_warp(x)` may depend on the particle's column — so the mapped rectangles still tile
/// the box; centres and half-widths follow the mapped edges. Then the force of P + q at time n.
template <class YWarp>
void warp_layout_and_force(Simulation& sim, YWarp y_warp) {
  seed_particles(sim);
  auto& ps = sim.particles;
  for (std::size_t p = 0; p < ps.size(); ++p) {
    const double a = y_warp(ps.x[p]);
    const double x0 = warp(ps.x[p] - ps.half_x[p], 0.6), x1 = warp(ps.x[p] + ps.half_x[p], 0.6);
    const double y0 = warp(ps.y[p] - ps.half_y[p], a), y1 = warp(ps.y[p] + ps.half_y[p], a);
    ps.x[p] = 0.5 * (x0 + x1);
    ps.y[p] = 0.5 * (y0 + y1);
    ps.half_x[p] = 0.5 * (x1 - x0);
    ps.half_y[p] = 0.5 * (y1 - y0);
    // Axisymmetric: the exact torus volume of the rectangle, 2 pi * y_centroid * area.
    ps.volume[p] = (x1 - x0) * (y1 - y0) * sim.geometry.volume_weight(ps.y[p]);
  }
  locate_particles(sim);
  project_to_grid(sim);
  pressure_at_n(sim);
  node_forces(sim);
}

double max_interior_force(const std::string& shape, const std::string& geometry) {
  const auto scene =
      testing::scene_from_text(kBox, {"numerics.shape=" + shape, "grid.geometry=" + geometry,
                                      geometry == "axisymmetric" ? "boundaries.y_min=axis" : "boundaries.y_min=wall"});
  Simulation sim(scene);
  warp_layout_and_force(sim, [](double) { return 0.4; });
  const Grid& g = sim.grid;
  double worst = 0;
  for (int j = 1; j < g.cells_y(); ++j)
    for (int i = 1; i < g.cells_x(); ++i) {
      const std::size_t n = g.index(i, j);
      // In axisymmetric geometry the radial node force of a uniform pressure is the hoop term
      // balancing d(yP)/dy; what must vanish is the discrete divergence of a constant: test
      // planar only for the y component there.
      const double fy = geometry == "planar" ? g.force_y[n] : 0.0;
      worst = std::max(worst, std::hypot(g.force_x[n], fy));
    }
  return worst / (1.0 * g.h());  // force scale of one cell face: P * h (unit depth)
}

TEST(PatchTest, GimpUniformPressureGivesZeroInteriorForce) { EXPECT_LE(max_interior_force("gimp", "planar"), 1e-13); }

TEST(PatchTest, GimpAxialForceVanishesInAxisymmetricGeometry) {
  EXPECT_LE(max_interior_force("gimp", "axisymmetric"), 1e-12);
}

/// Axisymmetric, domains whose heights differ along a row (the y-warp depends on the column):
/// with the torus-volume-averaged radial weights and the area-averaged hoop weight, a uniform
/// pressure gives zero axial AND radial force (the hoop term balances d(yP)/dy exactly) at every
/// node whose support lies in the tiled box, the axis nodes included. With area-averaged radial
/// weights the axial force on the axis nodes was ~10 % of P h (found by verification/mms).
double max_force_unequal_heights() {
  const auto scene = testing::scene_from_text(kBox, {"grid.geometry=axisymmetric", "boundaries.y_min=axis"});
  Simulation sim(scene);
  // The y-warp's strength depends on the column (the seeded x), so heights differ along a row.
  warp_layout_and_force(sim, [](double x) { return 0.7 * std::sin(2 * M_PI * x); });
  const Grid& g = sim.grid;
  double worst = 0;
  for (int j = 0; j < g.cells_y(); ++j)
    for (int i = 1; i < g.cells_x(); ++i) {
      const std::size_t n = g.index(i, j);
      // Scale: P times the torus area of a cell face at the node's radius (at least one cell).
      const double scale = 2 * M_PI * std::max(j, 1) * g.h() * g.h();
      worst = std::max(worst, std::hypot(g.force_x[n], g.force_y[n]) / scale);
    }
  return worst;
}

TEST(PatchTest, GimpAxisymmetricUnequalHeightsGiveZeroForceAxisIncluded) {
  EXPECT_LE(max_force_unequal_heights(), 1e-12);
}

TEST(PatchTest, LinearHatsFailOnThePerturbedLayout) {
  // Documented weakness of point-value hats: a spurious force of order P h.
  EXPECT_GE(max_interior_force("linear", "planar"), 1e-2);
}

}  // namespace
}  // namespace inchm
