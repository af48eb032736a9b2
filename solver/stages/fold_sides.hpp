#pragma once
/// @file fold_sides.hpp
/// @brief Stencil weights behind a fixed side folded onto the node on its face, and the error
/// of a particle off the grid (the particle stages of rectangular and spherical grids).

#include <array>
#include <sstream>
#include <string>

#include "shape/shape_functions.hpp"
#include "sim/simulation.hpp"

namespace inchm {

/// A fixed side (wall, symmetry plane, axis) at the grid's edge: the nodes behind it hold no
/// material, yet a particle next to it reaches them with the tail of its domain, often by
/// round-off alone (its edge sits on the face). Such a ghost node gets a mass ~ t^2 and a force
/// ~ t for an overlap t, so f / m ~ 1 / t, and its share of the particle's gradient stays finite
/// as t -> 0 yet vanishes at t = 0: round-off switched it on and off (measured in
/// verification/elastic_mms, and the cause of the plastic-strain spike of the Taylor bar's
/// corner particle). The weights and gradients of nodes behind the face are therefore added to
/// the node on the face: sum S = 1 and sum dS = 0 are kept, the answer is continuous in t, and
/// the ghost nodes never carry mass. Pistons (a moving face) are not folded.
struct FoldSides {
  bool low = false, high = false;
  int last = 0;  ///< index of the node on the high face
};

inline void fold_onto_faces(const FoldSides& f, int& first, int& count, std::array<double, kMaxNodes1d>& w,
                            std::array<double, kMaxNodes1d>& dw, std::array<double, kMaxNodes1d>* wa) {
  if (f.low && first < 0 && first + count > 0) {
    const int drop = -first;  // entries 0..drop-1 lie behind the low face
    for (int k = 0; k < drop; ++k) {
      w[drop] += w[k];
      dw[drop] += dw[k];
      if (wa) (*wa)[drop] += (*wa)[k];
    }
    for (int k = 0; k < kMaxNodes1d; ++k) {
      const bool in = k + drop < count;
      w[k] = in ? w[k + drop] : 0.0;
      dw[k] = in ? dw[k + drop] : 0.0;
      if (wa) (*wa)[k] = in ? (*wa)[k + drop] : 0.0;
    }
    first = 0;
    count -= drop;
  }
  if (f.high && first + count - 1 > f.last && f.last >= first) {
    const int keep = f.last - first + 1;  // entries keep..count-1 lie behind the high face
    for (int k = keep; k < count; ++k) {
      w[keep - 1] += w[k];
      dw[keep - 1] += dw[k];
      if (wa) (*wa)[keep - 1] += (*wa)[k];
      w[k] = dw[k] = 0.0;
      if (wa) (*wa)[k] = 0.0;
    }
    count = keep;
  }
}

inline FoldSides fold_sides(const Simulation& sim, int axis) {
  auto fixed = [&](int side) {
    const auto k = sim.boundaries[side].kind;
    return k == scene::BoundaryKind::Wall || k == scene::BoundaryKind::Symmetry || k == scene::BoundaryKind::Axis;
  };
  FoldSides f;
  f.low = fixed(2 * axis);
  f.high = fixed(2 * axis + 1);
  f.last = axis == 0 ? sim.grid.cells_x() : sim.grid.cells_y();
  return f;
}

/// The error of a particle whose stencil left the grid (locate_particles).
inline std::string left_the_grid(const Simulation& sim, std::size_t p) {
  const auto& ps = sim.particles;
  std::ostringstream os;
  os << "particle " << ps.id[p] << " (material " << sim.materials[ps.material[p]].name << ") left the grid at ("
     << ps.x[p] << ", " << ps.y[p] << ") cm";
  return os.str();
}

}  // namespace inchm
