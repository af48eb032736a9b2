// The spherical grid's weights (shape/spherical_weights.hpp) against integrals done here
// another way, and the identities the symmetric force balance rests on.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "grid/geometry.hpp"
#include "shape/spherical_weights.hpp"

namespace inchm {
namespace {

/// Midpoint rule with many points: an independent value of int_lo^hi f.
template <class F>
double midpoint(double lo, double hi, F&& f, int n = 200000) {
  const double d = (hi - lo) / n;
  double s = 0.0;
  for (int k = 0; k < n; ++k) s += f(lo + (k + 0.5) * d);
  return s * d;
}

TEST(SphericalWeights, RadialWeightsAreVolumeAveragesOfTheHats) {
  const double h = 0.1, x0 = 0.0, xi = 0.237, a = 0.04;
  const SphericalWeights1d w = spherical_radial_weights(xi, a, x0, h);
  const double rv = midpoint(xi - a, xi + a, [](double r) { return r * r; });
  double sum = 0.0, dsum = 0.0;
  for (int k = 0; k < w.count; ++k) {
    const double node = w.first + k;
    auto hat = [&](double r) { return std::max(0.0, 1.0 - std::abs((r - x0) / h - node)); };
    EXPECT_NEAR(w.w[k], midpoint(xi - a, xi + a, [&](double r) { return hat(r) * r * r; }) / rv, 1e-9);
    EXPECT_NEAR(w.hoop[k], midpoint(xi - a, xi + a, [&](double r) { return hat(r) * r; }) / rv, 1e-8);
    sum += w.w[k];
    dsum += w.dw[k];
  }
  EXPECT_NEAR(sum, 1.0, 1e-15);  // a partition of unity
  EXPECT_NEAR(dsum, 0.0, 1e-12);
  EXPECT_NEAR(w.volume, rv, 1e-12);
}

TEST(SphericalWeights, AngularHoopWeightIsTheCosineAverage) {
  const double h = 0.05, r0 = 1.3, eta = 0.61, b = 0.02;
  const SphericalWeights1d w = spherical_angular_weights(eta, b, 0.0, h, r0);
  auto s = [&](double t) { return std::sin(t / r0); };
  const double tv = midpoint(eta - b, eta + b, s);
  double sum = 0.0;
  for (int k = 0; k < w.count; ++k) {
    const double node = w.first + k;
    auto hat = [&](double t) { return std::max(0.0, 1.0 - std::abs(t / h - node)); };
    EXPECT_NEAR(w.w[k], midpoint(eta - b, eta + b, [&](double t) { return hat(t) * s(t); }) / tv, 1e-9);
    // the hoop weight comes from the end-point identity; here it is integrated directly
    EXPECT_NEAR(w.hoop[k], midpoint(eta - b, eta + b, [&](double t) { return hat(t) * std::cos(t / r0); }) / tv, 1e-8);
    sum += w.w[k];
  }
  EXPECT_NEAR(sum, 1.0, 1e-15);
  EXPECT_NEAR(w.volume, tv, 1e-12);
}

TEST(SphericalWeights, UniformPressureAngularForceTelescopesOverARing) {
  // Particles whose domains tile 0 <= theta <= pi, volumes in proportion to their angular
  // integrals (a symmetric ring): sum_p (V_p / Tv_p) Tv_p (R0 dw + hoop) at every node is 0.
  const int cells = 12, per_cell = 2;
  const double h = 0.1, r0 = h / (std::numbers::pi / cells), b = 0.5 * h / per_cell;
  std::vector<double> force(cells + 1, 0.0);
  double largest = 0.0;
  for (int p = 0; p < cells * per_cell; ++p) {
    const double eta = (2 * p + 1) * b;
    const SphericalWeights1d w = spherical_angular_weights(eta, b, 0.0, h, r0);
    for (int k = 0; k < w.count; ++k) {
      const int node = w.first + k;
      if (node > cells) {  // a domain ending on the last node lists the next one, with nothing
        EXPECT_EQ(w.w[k], 0.0);
        EXPECT_EQ(w.hoop[k], 0.0);
        continue;
      }
      ASSERT_GE(node, 0);
      const double term = w.volume * (r0 * w.dw[k] + w.hoop[k]);
      force[static_cast<std::size_t>(node)] += term;
      largest = std::max(largest, std::abs(term));
    }
  }
  for (double f : force) EXPECT_NEAR(f, 0.0, 1e-14 * largest);
}

TEST(SphericalWeights, DomainVolumeIsTheExactVolumeOfRevolution) {
  const Geometry geo(GeometryKind::Spherical, 2.0);
  const double xi = 1.5, eta = 1.1, a = 0.05, b = 0.04;
  const double t0 = (eta - b) / 2.0, t1 = (eta + b) / 2.0;
  const double exact = 2.0 * std::numbers::pi * ((xi + a) * (xi + a) * (xi + a) - (xi - a) * (xi - a) * (xi - a)) /
                       3.0 * (std::cos(t0) - std::cos(t1));
  EXPECT_NEAR(geo.spherical_volume(xi, eta, a, b), exact, 1e-14 * exact);
  double x = 0, y = 0, xi2 = 0, eta2 = 0;
  geo.physical(xi, eta, x, y);
  geo.logical(x, y, xi2, eta2);
  EXPECT_NEAR(xi2, xi, 1e-15);
  EXPECT_NEAR(eta2, eta, 1e-15);
}

}  // namespace
}  // namespace inchm
