#pragma once
/// @file particle_lanes.hpp
/// @brief update_particles on a SIMD target's full register (runtime dispatch, as
/// shape/weights_lanes.hpp): each particle's node gather of v^{n+1/2}, dv (and v^n for a PIC
/// share) with its exact stencil, and the point update of stages/particles.cpp, the same IEEE
/// operations in the same order per particle, so the same bits on every target
/// (tests/stages/test_particle_lanes.cpp and the scalar path it replaces).

#include <array>
#include <cstddef>
#include <cstdint>

namespace inchm {

/// Everything the update of particles [begin, end) reads and writes.
struct ParticleLanes {
  // the step
  double dt, alpha, max_half;
  bool with_pic, smoothing_to_internal, mismatch_to_internal, gimp, axisymmetric;
  // the nodes (Grid arrays) and the stencils (ShapeCache arrays, kMaxNodes1d weights a particle)
  const double *half_x, *half_y, *delta_x, *delta_y, *velocity_x, *velocity_y;
  std::int64_t stride;
  int column_offset, row_offset;  ///< Grid::index(i, j) = (i + column_offset) + (j + row_offset) * stride
  const std::int32_t *first_i, *first_j;
  const std::uint8_t *count_i, *count_j;
  const double *wx, *dwx, *wy, *dwy, *wy_area;
  // the particles
  double *x, *y, *u, *w, *energy, *volume, *density, *dom_x, *dom_y;
  const double *mass, *stress_half;
};

/// Updates the full blocks of particles [begin, end) (kWideLanes at a time) and adds their ledger
/// terms to acc in particle order; returns where the rest (fewer than a block) starts:
/// 0 transfer mismatch, 1 smoothing dissipation, 2 floor energy, 3 floor count, 4 bad particles.
std::size_t update_particles_lanes(const ParticleLanes& a, std::size_t begin, std::size_t end,
                                   std::array<double, 5>& acc);

}  // namespace inchm
