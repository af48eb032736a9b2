// Shape functions: partition of unity, zero gradient sum, linear reproduction, for both kinds.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "shape/shape_functions.hpp"

namespace inchm {
namespace {

struct Case {
  ShapeKind kind;
  double half_width;  // in cells
};

class ShapeFunctions : public ::testing::TestWithParam<Case> {};

TEST_P(ShapeFunctions, PartitionOfUnityZeroGradientSumAndLinearReproduction) {
  const auto [kind, l_cells] = GetParam();
  const double x0 = -0.3, h = 0.07, l = l_cells * h;
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> pos(x0 + 2 * h, x0 + 20 * h);
  for (int trial = 0; trial < 2000; ++trial) {
    const double xp = pos(rng);
    std::array<double, kMaxNodes1d> w, dw;
    int first = 0;
    const int n = shape_weights_1d(kind, xp, l, x0, h, first, w, dw);
    double sum = 0, dsum = 0, first_moment = 0, dfirst = 0;
    for (int k = 0; k < n; ++k) {
      const double xi = x0 + (first + k) * h;
      EXPECT_GE(w[k], -1e-15);
      sum += w[k];
      dsum += dw[k];
      first_moment += w[k] * xi;
      dfirst += dw[k] * xi;
    }
    // Round-off: the position relative to the grid (~20 cells here) is rounded once, then the
    // GIMP weight divides by the domain width 2l/h, so ~eps * 20 * h/(2l) <= 1e-13.
    EXPECT_NEAR(sum, 1.0, 1e-13);
    EXPECT_NEAR(dsum, 0.0, 1e-12 / h);
    // A linear nodal field is reproduced at the particle, and so is its gradient.
    EXPECT_NEAR(first_moment, xp, 1e-13);
    EXPECT_NEAR(dfirst, 1.0, 1e-12);
  }
}

INSTANTIATE_TEST_SUITE_P(Kinds, ShapeFunctions,
                         ::testing::Values(Case{ShapeKind::Linear, 0.25}, Case{ShapeKind::Gimp, 0.25},
                                           Case{ShapeKind::Gimp, 0.1}, Case{ShapeKind::Gimp, 0.5},
                                           Case{ShapeKind::Gimp, 0.9}, Case{ShapeKind::Gimp, 1.0}));

TEST(ShapeFunctionsGimp, GradientMatchesFiniteDifferenceOfWeights) {
  const double x0 = 0, h = 0.1, l = 0.025;
  for (double xp : {0.31, 0.349, 0.376, 0.4249}) {
    std::array<double, kMaxNodes1d> w, dw, wp, dwp, wm, dwm;
    int first = 0, fp = 0, fm = 0;
    const int n = shape_weights_1d(ShapeKind::Gimp, xp, l, x0, h, first, w, dw);
    const double eps = 1e-7;
    shape_weights_1d(ShapeKind::Gimp, xp + eps, l, x0, h, fp, wp, dwp);
    shape_weights_1d(ShapeKind::Gimp, xp - eps, l, x0, h, fm, wm, dwm);
    for (int k = 0; k < n; ++k) {
      auto at = [&](int f, const std::array<double, kMaxNodes1d>& a, int node) {
        const int j = node - f;
        return (j >= 0 && j < kMaxNodes1d) ? a[j] : 0.0;
      };
      const int node = first + k;
      EXPECT_NEAR(dw[k], (at(fp, wp, node) - at(fm, wm, node)) / (2 * eps), 1e-5);
    }
  }
}

// A particle far off the grid or at NaN (a solution gone bad): the first node is computed
// without undefined behaviour (the cast of NaN or 1e300 to int was; UBSan, found by
// tests/fuzz) and lies off the grid, so locate_particles reports the particle as having left it.
TEST(ShapeFunctions, FirstNodeOfAParticleOffTheGridIsDefined) {
  for (ShapeKind kind : {ShapeKind::Gimp, ShapeKind::Linear}) {
    for (double xp : {std::nan(""), 1e300, -1e300, 1e12, -1e12}) {
      std::array<double, kMaxNodes1d> w, dw, wa;
      int first = 0;
      const int n = shape_weights_1d(kind, xp, 0.25, 0.0, 1.0, first, w, dw, true);
      EXPECT_TRUE(first < -3 || first > 100'000'000) << xp << ": " << first;
      EXPECT_GE(n, 0);
      EXPECT_LE(n, kMaxNodes1d);
      if (kind == ShapeKind::Gimp) {
        const int m = radial_weights_1d(xp, 0.25, 0.0, 1.0, first, w, dw, wa);
        EXPECT_TRUE(first < -3 || first > 100'000'000) << xp << ": " << first;
        EXPECT_LE(m, kMaxNodes1d);
      }
    }
  }
}

}  // namespace
}  // namespace inchm
