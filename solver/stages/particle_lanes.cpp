// update_particles on lanes, compiled once per SIMD target (Highway's foreach_target includes
// this file again for each); see particle_lanes.hpp. Every expression below is the one of
// stages/particles.cpp, in its order.
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "stages/particle_lanes.cpp"
#include "hwy/foreach_target.h"  // must come before highway.h
#include "hwy/highway.h"

#include "core/wide-inl.h"

#ifndef INCHM_PARTICLE_LANES_ONCE
#define INCHM_PARTICLE_LANES_ONCE
#include <algorithm>
#include <cmath>
#include <numbers>

#include "stages/particle_lanes.hpp"
#endif

HWY_BEFORE_NAMESPACE();
namespace inchm {
namespace HWY_NAMESPACE {

/// The node sums of a block (particles.cpp's Sums).
struct BlockSums {
  Wide vhx, vhy, lxx, lyy, dvx, dvy, dv2, vnx, vny, vhy_area;
};

/// The gather of particles p .. p + kWideLanes - 1 (all of them exist: full blocks only).
inline BlockSums gather_block(const ParticleLanes& a, std::size_t p) {
  namespace hn = hwy::HWY_NAMESPACE;
  const WideTag d;
  const hn::RebindToSigned<WideTag> di;
  constexpr std::size_t N = kWideLanes, K = 4;
  alignas(64) std::int64_t base[N];
  alignas(64) double ni[N], nj[N];
  int most_i = 0, most_j = 0;
  for (std::size_t lane = 0; lane < N; ++lane) {
    const std::size_t q = p + lane;
    base[lane] = (a.first_i[q] + a.column_offset) + (std::int64_t{a.first_j[q]} + a.row_offset) * a.stride;
    ni[lane] = a.count_i[q], nj[lane] = a.count_j[q];
    most_i = std::max<int>(most_i, a.count_i[q]), most_j = std::max<int>(most_j, a.count_j[q]);
  }
  hn::Vec<WideTag> wx[K], dwx[K], wy[K], dwy[K], wa[K];
  hn::LoadInterleaved4(d, a.wx + p * K, wx[0], wx[1], wx[2], wx[3]);
  hn::LoadInterleaved4(d, a.dwx + p * K, dwx[0], dwx[1], dwx[2], dwx[3]);
  hn::LoadInterleaved4(d, a.wy + p * K, wy[0], wy[1], wy[2], wy[3]);
  hn::LoadInterleaved4(d, a.dwy + p * K, dwy[0], dwy[1], dwy[2], dwy[3]);
  hn::LoadInterleaved4(d, a.wy_area + p * K, wa[0], wa[1], wa[2], wa[3]);
  const auto first = hn::Load(di, base);
  const Wide count_i{hn::Load(d, ni)}, count_j{hn::Load(d, nj)};
  BlockSums r;
  for (int b = 0; b < std::min<int>(most_j, K); ++b) {
    for (int i = 0; i < std::min<int>(most_i, K); ++i) {
      const WideMask in{hn::And((wide(double(i)) < count_i).m, (wide(double(b)) < count_j).m)};
      // Lanes outside their stencil read their first node instead (in bounds) and add nothing.
      const auto node = hn::IfThenElse(hn::RebindMask(di, in.m), hn::Add(first, hn::Set(di, b * a.stride + i)), first);
      auto at = [&](const double* f) { return Wide{hn::GatherIndex(d, f, node)}; };
      const Wide hx = at(a.half_x), hy = at(a.half_y), ddx = at(a.delta_x), ddy = at(a.delta_y);
      const Wide s{hn::Mul(wx[i], wy[b])}, dx{hn::Mul(dwx[i], wy[b])}, dy{hn::Mul(wx[i], dwy[b])};
      const Wide sa{hn::Mul(wx[i], wa[b])};
      auto add = [&](Wide& sum, Wide term) { sum = select(in, sum + term, sum); };
      add(r.vhy_area, sa * hy);
      add(r.vhx, s * hx);
      add(r.vhy, s * hy);
      add(r.lxx, hx * dx);
      add(r.lyy, hy * dy);
      add(r.dvx, s * ddx);
      add(r.dvy, s * ddy);
      add(r.dv2, s * (ddx * ddx + ddy * ddy));
      if (a.with_pic) {
        add(r.vnx, s * at(a.velocity_x));
        add(r.vny, s * at(a.velocity_y));
      }
    }
  }
  return r;
}

/// One full block: particles.cpp's update_lanes with its tally.
inline void update_block(const ParticleLanes& a, std::size_t p, std::array<double, 5>& acc) {
  constexpr std::size_t N = kWideLanes;
  const BlockSums v = gather_block(a, p);
  auto in = [&](const double* f) { return load_wide(f + p, N); };
  auto out = [&](double* f, Wide x) { store_wide(f + p, N, x); };
  const Wide y = in(a.y);
  const Wide hoop = a.axisymmetric ? 1.0 / y : wide(0.0);
  const Wide hoop_rate = hoop * v.vhy_area;
  const Wide div = v.lxx + v.lyy + hoop_rate;
  const Wide m = in(a.mass);
  const Wide volume_n = in(a.volume);
  Wide e = in(a.energy) - a.dt * volume_n * in(a.stress_half) * div / m;
  // new_velocity
  const Wide fx = in(a.u) + v.dvx, fy = in(a.w) + v.dvy;
  Wide ux = fx, uy = fy;
  if (a.with_pic) {
    const Wide px = v.vnx + v.dvx, py = v.vny + v.dvy;
    ux = a.alpha * fx + (1.0 - a.alpha) * px, uy = a.alpha * fy + (1.0 - a.alpha) * py;
  }
  // settle_energy
  const Wide mismatch = a.mismatch_to_internal ? 0.5 * m * (v.dv2 - (v.dvx * v.dvx + v.dvy * v.dvy)) : wide(0.0);
  const Wide smoothing = 0.5 * m * ((fx * fx + fy * fy) - (ux * ux + uy * uy));
  e += mismatch / m;
  if (a.smoothing_to_internal) e += smoothing / m;
  const WideMask floored = e < 0.0;
  const Wide floor_energy = -e * m;
  out(a.energy, select(floored, wide(0.0), e));
  out(a.u, ux);
  out(a.w, uy);
  const Wide volume = volume_n * (1.0 + a.dt * div);
  out(a.volume, volume);
  out(a.density, m / volume);
  out(a.x, in(a.x) + a.dt * v.vhx);
  const Wide y_new = y + a.dt * v.vhy;
  out(a.y, y_new);
  if (a.gimp) {  // reshape_domain
    const Wide hx = in(a.dom_x) * (1.0 + a.dt * v.lxx), hy = in(a.dom_y) * (1.0 + a.dt * v.lyy);
    const Wide area = volume / (a.axisymmetric ? 2.0 * std::numbers::pi * y_new : wide(1.0));
    const Wide scale = lane_sqrt(area / (4.0 * hx * hy));
    const Wide sx = hx * scale, sy = hy * scale;
    out(a.dom_x, select(a.max_half < sx, wide(a.max_half), sx));
    out(a.dom_y, select(a.max_half < sy, wide(a.max_half), sy));
  }
  // tally, lane by lane in particle order
  namespace hn = hwy::HWY_NAMESPACE;
  alignas(64) double mis[N], smo[N], flo[N], fl[N];
  hn::Store(mismatch.v, WideTag(), mis);
  hn::Store(smoothing.v, WideTag(), smo);
  hn::Store(floor_energy.v, WideTag(), flo);
  hn::Store(select(floored, wide(1.0), wide(0.0)).v, WideTag(), fl);
  for (std::size_t lane = 0; lane < N; ++lane) {
    const std::size_t q = p + lane;
    acc[0] += mis[lane];
    acc[1] += smo[lane];
    if (fl[lane] != 0.0) {
      acc[2] += flo[lane];
      acc[3] += 1.0;
    }
    const bool healthy = a.volume[q] > 0.0 && std::isfinite(a.energy[q]) && std::isfinite(a.u[q] + a.w[q]) &&
                         std::isfinite(a.x[q] + a.y[q]) && a.dom_x[q] > 0.0 && a.dom_y[q] > 0.0;
    if (!healthy) acc[4] += 1.0;
  }
}

/// Full blocks of [begin, end); returns where the scalar remainder starts.
std::size_t UpdateParticles(const ParticleLanes& a, std::size_t begin, std::size_t end, std::array<double, 5>& acc) {
  std::size_t p = begin;
  for (; p + kWideLanes <= end; p += kWideLanes) update_block(a, p, acc);
  clean_upper_state();
  return p;
}

}  // namespace HWY_NAMESPACE
}  // namespace inchm
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace inchm {

HWY_EXPORT(UpdateParticles);

std::size_t update_particles_lanes(const ParticleLanes& a, std::size_t begin, std::size_t end,
                                   std::array<double, 5>& acc) {
  return HWY_DYNAMIC_DISPATCH(UpdateParticles)(a, begin, end, acc);
}

}  // namespace inchm
#endif
