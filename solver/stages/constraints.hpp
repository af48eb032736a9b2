#pragma once
/// @file constraints.hpp
/// @brief The node constraints of walls, symmetry planes, the axis and pistons (internal to the
/// node stages: advance_nodes applies them, resolve_contact keeps off what they hold).

#include <array>

#include "sim/simulation.hpp"

namespace inchm {

/// Nodes on or beyond a constrained side get a prescribed normal half-step velocity and no
/// normal velocity increment. A fixed wall then does exactly zero work; a piston's work is
/// booked in the ledger.
struct Constraint {
  bool active = false;
  int axis = 0;     ///< 0: x-normal, 1: y-normal
  bool low = true;  ///< side at the low end of its axis
  double face = 0;  ///< constrained nodes: coordinate <= face (low) or >= face (high) [cm]
  double normal_velocity = 0;
  double friction = 0;  ///< Coulomb coefficient of a wall side (0 = free slip)
  /// Whether a node at `pos` lies on or behind the face (and so takes the prescribed velocity).
  bool holds(const double pos[2]) const { return active && (low ? pos[axis] <= face : pos[axis] >= face); }
};

/// The components advance_nodes held at layer node i this step (bit 0: x, bit 1: y), from any
/// body's layer that has mass there. Stages after advance_nodes use this, not constraints():
/// a piston face has moved on by then.
inline unsigned held_bits(const Grid& g, std::size_t i) {
  unsigned bits = 0;
  for (int f = 0; f < g.fields(); ++f) bits |= g.held[i + static_cast<std::size_t>(f) * g.layer_size()];
  return bits;
}

inline std::array<Constraint, 4> constraints(const Simulation& sim) {
  std::array<Constraint, 4> c{};
  const Grid& g = sim.grid;
  const double tol = 1e-9 * g.h();
  for (int s = 0; s < 4; ++s) {
    const auto& b = sim.boundaries[s];
    if (b.kind == scene::BoundaryKind::Outflow) continue;
    Constraint& k = c[s];
    k.active = true;
    k.axis = s / 2;
    k.low = (s % 2) == 0;
    const double edge = s == 0 ? g.x_min() : s == 1 ? g.x_max() : s == 2 ? g.y_min() : g.y_max();
    if (b.kind == scene::BoundaryKind::Piston) {
      // Positive velocity points into the domain; the face moves with it.
      k.normal_velocity = k.low ? b.velocity : -b.velocity;
      k.face = edge + (k.low ? 1.0 : -1.0) * sim.piston_offset[s];
    } else {
      k.face = edge;
    }
    k.friction = b.kind == scene::BoundaryKind::Wall ? b.friction : 0.0;
    k.face += k.low ? tol : -tol;
  }
  return c;
}

}  // namespace inchm
