#pragma once
/// @file geometry.hpp
/// @brief The one place that knows planar from axisymmetric geometry.
///
/// Planar: a particle is a prism of unit depth, volume = area. Axisymmetric (x along the axis,
/// y = radius): a particle is a torus, volume = 2*pi*y*area, and the divergence and the node
/// force carry the hoop term (velocity_y / y, sigma_phiphi / y). Stages ask this policy; they
/// never branch on the geometry themselves.

#include <numbers>

namespace inchm {

enum class GeometryKind { Planar, Axisymmetric };

class Geometry {
 public:
  explicit Geometry(GeometryKind kind = GeometryKind::Planar) : kind_(kind) {}
  GeometryKind kind() const { return kind_; }
  bool axisymmetric() const { return kind_ == GeometryKind::Axisymmetric; }

  /// Volume of a particle of cross-section area 1 centred at radius y [cm^3 per cm^2]. T is
  /// double, or Pair for two particles at once (core/lanes.hpp): the same operations per lane.
  template <class T>
  T volume_weight(T y) const {
    return axisymmetric() ? 2.0 * std::numbers::pi * y : T{} + 1.0;
  }

  /// Coefficient of the hoop term: 1/y in axisymmetric geometry, 0 in planar [1/cm].
  template <class T>
  T hoop(T y) const {
    return axisymmetric() ? 1.0 / y : T{} + 0.0;
  }

  const char* name() const { return axisymmetric() ? "axisymmetric" : "planar"; }

 private:
  GeometryKind kind_;
};

}  // namespace inchm
