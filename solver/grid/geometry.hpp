#pragma once
/// @file geometry.hpp
/// @brief The one place that knows planar from axisymmetric geometry, and a rectangular grid
/// from a spherical one.
///
/// Planar: a particle is a prism of unit depth, volume = area. Axisymmetric (x along the axis,
/// y = radius): a particle is a torus, volume = 2*pi*y*area, and the divergence and the node
/// force carry the hoop term (velocity_y / y, sigma_phiphi / y). Stages ask this policy; they
/// never branch on the geometry themselves.
///
/// Spherical (M9): the same axisymmetric body of revolution, on an (r, theta) grid of the
/// meridian plane (theta from the x axis, the axis of symmetry). The grid is square in its
/// logical coordinates xi = r, eta = R0 theta with R0 = h / dtheta, so the Grid class, its node
/// indices, its walls and the particles' logical domains (half_x along r, half_y along eta) stay
/// those of a rectangular grid. The particles keep physical positions and Cartesian velocities;
/// the node arrays hold the local components (u_r, u_theta) at each node, and
/// stages/spherical.cpp does the weights (volume element r^2 sin(theta)), the transfers and the
/// forces with the basis rotation. docs/scheme.md, "Spherical grids".

#include <algorithm>
#include <cmath>
#include <numbers>

namespace inchm {

enum class GeometryKind { Planar, Axisymmetric, Spherical };

class Geometry {
 public:
  explicit Geometry(GeometryKind kind = GeometryKind::Planar, double logical_radius = 1.0)
      : kind_(kind), logical_radius_(logical_radius) {}
  GeometryKind kind() const { return kind_; }
  /// A body of revolution (axisymmetric or spherical grid).
  bool axisymmetric() const { return kind_ != GeometryKind::Planar; }
  /// The (r, theta) grid: logical coordinates (r, R0 theta).
  bool spherical() const { return kind_ == GeometryKind::Spherical; }
  /// R0 = h / dtheta [cm]: eta = R0 theta (spherical only).
  double logical_radius() const { return logical_radius_; }

  /// Volume of a particle of cross-section area 1 centred at radius y [cm^3 per cm^2]. T is
  /// double, or Pair for two particles at once (core/lanes.hpp): the same operations per lane.
  /// Rectangular grids only (the spherical grid integrates its domains: spherical_volume).
  template <class T>
  T volume_weight(T y) const {
    return axisymmetric() ? 2.0 * std::numbers::pi * y : T{} + 1.0;
  }

  /// Coefficient of the hoop term: 1/y in axisymmetric geometry, 0 in planar [1/cm].
  template <class T>
  T hoop(T y) const {
    return axisymmetric() ? 1.0 / y : T{} + 0.0;
  }

  /// Spherical grid: the physical point (x, y) of the logical point (xi, eta).
  void physical(double xi, double eta, double& x, double& y) const {
    const double theta = eta / logical_radius_;
    x = xi * std::cos(theta);
    y = xi * std::sin(theta);
  }
  /// Spherical grid: the logical point of the physical point (x, y), y >= 0.
  void logical(double x, double y, double& xi, double& eta) const {
    xi = std::hypot(x, y);
    eta = logical_radius_ * std::atan2(y, x);
  }
  /// Spherical grid: int sin(theta) dtheta over the logical angular range eta -+ b, its parts
  /// outside 0 <= theta <= pi left out. Inside, 2 sin(theta) sin(beta): one factor sin(theta) for
  /// every domain of a ring, so that the particles of a symmetric ring see the same radial
  /// solution (stages/spherical.cpp, radial_half_width) and split together.
  double angular_measure(double eta, double b) const {
    const double theta = eta / logical_radius_, beta = b / logical_radius_;
    // a domain seeded against the axis (eta = b) touches it within round-off: not clipped
    const double touch = 1e-12 * beta;
    if (theta - beta >= -touch && theta + beta <= std::numbers::pi + touch)
      return 2.0 * std::sin(theta) * std::sin(beta);
    const double t0 = std::max(theta - beta, 0.0), t1 = std::min(theta + beta, std::numbers::pi);
    return t1 > t0 ? 2.0 * std::sin(0.5 * (t0 + t1)) * std::sin(0.5 * (t1 - t0)) : 0.0;
  }

  /// Spherical grid: the volume of revolution of a particle's logical domain as the particle
  /// update sizes it (stages/spherical.cpp, radial_half_width inverts it for the radial
  /// half-width): no clip at r = 0, and angular_measure's one factor sin(theta) for all the
  /// domains of a ring, so that particle splitting finds a ring's particles alike.
  double ring_volume(double xi, double eta, double a, double b) const {
    return 2.0 * std::numbers::pi * (2.0 * a * xi * xi + 2.0 * a * a * a / 3.0) * angular_measure(eta, b);
  }

  /// Spherical grid: the volume of revolution of the logical rectangle of centre (xi, eta) and
  /// half-widths (a, b), 2 pi int r^2 dr int sin(theta) dtheta, its parts below r = 0 and outside
  /// 0 <= theta <= pi left out [cm^3].
  double spherical_volume(double xi, double eta, double a, double b) const {
    const double r0 = std::max(xi - a, 0.0), r1 = xi + a;
    const double radial = (r1 * r1 * r1 - r0 * r0 * r0) / 3.0;
    const double t0 = std::max((eta - b) / logical_radius_, 0.0);
    const double t1 = std::min((eta + b) / logical_radius_, std::numbers::pi);
    // cos t0 - cos t1 without cancellation
    const double angular = 2.0 * std::sin(0.5 * (t0 + t1)) * std::sin(0.5 * (t1 - t0));
    return 2.0 * std::numbers::pi * radial * angular;
  }

  const char* name() const {
    return kind_ == GeometryKind::Spherical ? "spherical" : axisymmetric() ? "axisymmetric" : "planar";
  }

 private:
  GeometryKind kind_;
  double logical_radius_;
};

}  // namespace inchm
