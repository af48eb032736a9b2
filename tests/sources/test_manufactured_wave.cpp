// The manufactured wave's source (solver/sources/manufactured_wave.cpp) against finite
// differences of the map itself: the closed-form acceleration must be Du/Dt + grad p / rho of
// the state it describes, in both geometries, including next to the axis where the torus
// radius ratio y / Y is evaluated by a series.
#include <gtest/gtest.h>

#include <cmath>

#include "sources/manufactured_wave.hpp"

namespace inchm {
namespace {

struct Point {
  double X, Y;
};

void check_source(GeometryKind geometry) {
  ManufacturedWaveParameters p;
  p.amplitude = 0.05;  // large: the nonlinear terms of the source matter
  const ManufacturedWave wave(p, geometry);
  const double t = 0.3, dt = 1e-5, dX = 1e-5;
  const bool axi = geometry == GeometryKind::Axisymmetric;
  for (const Point q : {Point{0.3, 0.4}, Point{0.52, 4e-3}, Point{0.52, 5e-4}, Point{0.1, 0.9}, Point{0.77, 0.06}}) {
    const auto s = wave.state(q.X, q.Y, t);
    // Velocity = time derivative of the position; acceleration = time derivative of velocity.
    const auto a = wave.state(q.X, q.Y, t + dt), b = wave.state(q.X, q.Y, t - dt);
    EXPECT_NEAR(s.u, (a.x - b.x) / (2 * dt), 1e-9);
    EXPECT_NEAR(s.w, (a.y - b.y) / (2 * dt), 1e-9);
    const double ax = (a.u - b.u) / (2 * dt), ay = (a.w - b.w) / (2 * dt);
    // F = dx/dX and grad_X p by central differences; grad_x p = F^{-T} grad_X p.
    const auto xp = wave.state(q.X + dX, q.Y, t), xm = wave.state(q.X - dX, q.Y, t);
    const auto yp = wave.state(q.X, q.Y + dX, t), ym = wave.state(q.X, q.Y - dX, t);
    const double F11 = (xp.x - xm.x) / (2 * dX), F12 = (yp.x - ym.x) / (2 * dX);
    const double F21 = (xp.y - xm.y) / (2 * dX), F22 = (yp.y - ym.y) / (2 * dX);
    const double dpX = (xp.pressure - xm.pressure) / (2 * dX), dpY = (yp.pressure - ym.pressure) / (2 * dX);
    const double det = F11 * F22 - F12 * F21;
    const double gpx = (F22 * dpX - F21 * dpY) / det, gpy = (-F12 * dpX + F11 * dpY) / det;
    double gx = 0, gy = 0;
    wave.acceleration(q.X, q.Y, t, gx, gy);
    EXPECT_NEAR(gx, ax + gpx / s.density, 1e-6) << q.X << ", " << q.Y;
    EXPECT_NEAR(gy, ay + gpy / s.density, 1e-6) << q.X << ", " << q.Y;
    // Mass: rho J = rho0 with J from the differenced map (times y / Y in axisymmetric geometry).
    const double J = det * (axi ? s.y / q.Y : 1.0);
    EXPECT_NEAR(s.density * J, p.density, 1e-9);
    // Isentropic: p / rho^gamma stays the initial constant.
    EXPECT_NEAR(s.pressure / std::pow(s.density, p.gamma), p.pressure / std::pow(p.density, p.gamma), 1e-13);
  }
}

TEST(ManufacturedWave, SourceBalancesMomentumByFiniteDifferencesPlanar) { check_source(GeometryKind::Planar); }
TEST(ManufacturedWave, SourceBalancesMomentumByFiniteDifferencesAxisymmetric) {
  check_source(GeometryKind::Axisymmetric);
}

TEST(ManufacturedWave, StartsAsAUniformGasAtRestAndWallsSeeNoNormalDisplacement) {
  const ManufacturedWave wave({}, GeometryKind::Axisymmetric);
  const auto s0 = wave.state(0.3, 0.2, 0.0);
  EXPECT_EQ(s0.jacobian, 1.0);
  EXPECT_EQ(s0.u, 0.0);
  EXPECT_EQ(s0.density, 1.0);
  // On x = 0, x = 1 the x-displacement vanishes; on y = 0 (axis) and y = 1 the y-displacement.
  for (double t : {0.1, 0.37}) {
    EXPECT_NEAR(wave.state(0.0, 0.3, t).x, 0.0, 1e-18);
    EXPECT_NEAR(wave.state(1.0, 0.3, t).x, 1.0, 1e-15);
    EXPECT_NEAR(wave.state(0.4, 0.0, t).y, 0.0, 1e-18);
    EXPECT_NEAR(wave.state(0.4, 1.0, t).y, 1.0, 1e-15);
  }
}

}  // namespace
}  // namespace inchm
