#pragma once
/// @file spherical_weights.hpp
/// @brief GIMP weights of the spherical grid (M9), averaged over a particle's volume of revolution.
///
/// A particle's domain is the logical rectangle [xi_p -+ a] x [eta_p -+ b] (xi = r, eta = R0
/// theta); its volume element is 2 pi r^2 sin(theta) dr dtheta. The weights are the node hats
/// averaged over that volume, one direction at a time (they are products of the two):
///   radial:  w = int N r^2 dr / Rv,  dw = int N' r^2 dr / Rv,  hoop = int N r dr / Rv,  Rv = int r^2 dr;
///   angular: w = int N s dEta / Tv,  dw = int N' s dEta / Tv,  hoop = int N c dEta / Tv,  Tv = int s dEta,
/// s = sin(eta / R0), c = cos(eta / R0). The radial integrands are polynomials of degree <= 3 on
/// each piece where the hat is linear, so two-point Gauss quadrature there is exact; the angular
/// ones take four points (relative error below 1e-15 for pieces of a cell's width up to a tenth
/// of a radian). The angular hoop weight is not integrated: it is taken from
///   int N c dEta = R0 ([N s] over the domain's ends - int N' s dEta),
/// so that the uniform-pressure force sum_p V_p P (R0 dw + hoop) telescopes exactly over
/// particles whose domains tile a ring and vanishes (at theta = 0 and pi, s = 0). With it a
/// spherically symmetric state has no angular force to round-off: the symmetry the grid keeps.
/// Each direction's parts below r = 0 and outside [0, pi] are left out, as the volume is.

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>

#include "shape/shape_functions.hpp"

namespace inchm {

/// One direction's spherical weights of a particle: node first + k, k < count.
struct SphericalWeights1d {
  int first = 0, count = 0;
  double volume = 0;  ///< int of the measure over the domain (Rv, Tv)
  std::array<double, kMaxNodes1d> w{}, dw{}, hoop{};
};

namespace detail {

/// The nodes and weights of N-point Gauss-Legendre on [-1, 1] (N = 2 or 4).
template <int N>
struct Gauss;
template <>
struct Gauss<2> {
  static constexpr std::array<double, 2> x{-0.57735026918962576451, 0.57735026918962576451};  // -+ 1 / sqrt(3)
  static constexpr std::array<double, 2> w{1.0, 1.0};
};
template <>
struct Gauss<4> {
  static constexpr std::array<double, 4> x{-0.86113631159405257522, -0.33998104358485626480, 0.33998104358485626480,
                                           0.86113631159405257522};
  static constexpr std::array<double, 4> w{0.34785484513745385737, 0.65214515486254614263, 0.65214515486254614263,
                                           0.34785484513745385737};
};

/// The weights over [lo, hi] (logical, lo < hi) of the hats at x0 + k h, with the measure
/// `measure(t)` and the hoop integrand `hoop(t)`: N-point Gauss on every piece between nodes,
/// the measure evaluated once per point for all the integrals.
template <int N, class M, class H>
inline SphericalWeights1d weights_over(double lo, double hi, double x0, double h, M&& measure, H&& hoop) {
  SphericalWeights1d r;
  const double inv_h = 1.0 / h;
  const int first = floor_near_grid((lo - x0) * inv_h);
  const int last = floor_near_grid((hi - x0) * inv_h) + 1;
  r.first = first;
  r.count = std::min(last - first + 1, kMaxNodes1d);
  double volume = 0.0;
  // piece k: [x0 + (first + k) h, x0 + (first + k + 1) h] clipped to [lo, hi]; on it the hats of
  // nodes first + k (falling) and first + k + 1 (rising) are the only ones not zero.
  for (int k = 0; k + 1 < r.count; ++k) {
    const double left = x0 + (first + k) * h;
    const double a = std::max(lo, left), b = std::min(hi, left + h);
    if (!(b > a)) continue;
    const double mid = 0.5 * (a + b), half = 0.5 * (b - a);
    double m0 = 0, m1 = 0, mall = 0, h0 = 0, h1 = 0;
    for (int q = 0; q < N; ++q) {
      const double t = mid + half * Gauss<N>::x[q], rise = (t - left) * inv_h;
      const double m = Gauss<N>::w[q] * measure(t), c = Gauss<N>::w[q] * hoop(t);
      mall += m;
      m1 += rise * m;
      m0 += (1.0 - rise) * m;
      h1 += rise * c;
      h0 += (1.0 - rise) * c;
    }
    volume += half * mall;
    r.w[k] += half * m0;
    r.w[k + 1] += half * m1;
    r.dw[k] -= half * mall * inv_h;
    r.dw[k + 1] += half * mall * inv_h;
    r.hoop[k] += half * h0;
    r.hoop[k + 1] += half * h1;
  }
  const double inv = 1.0 / volume;
  for (int k = 0; k < r.count; ++k) r.w[k] *= inv, r.dw[k] *= inv, r.hoop[k] *= inv;
  r.volume = volume;
  return r;
}

/// The hat of node `node` (index) at logical t.
inline double hat_at(double t, double x0, double h, int node) { return hat((t - x0) / h - node); }

}  // namespace detail

/// Radial weights: domain [xi - a, xi + a] clipped at r = 0; measure r^2, hoop r.
inline SphericalWeights1d spherical_radial_weights(double xi, double a, double x0, double h) {
  const double lo = std::max(xi - a, 0.0), hi = xi + a;
  return detail::weights_over<2>(
      lo, hi, x0, h, [](double r) { return r * r; }, [](double r) { return r; });
}

/// Angular weights: domain [eta - b, eta + b] clipped to [0, pi R0]; measure sin(eta / R0), hoop
/// cos(eta / R0) through the end-point identity (file comment).
inline SphericalWeights1d spherical_angular_weights(double eta, double b, double y0, double h, double r0) {
  const double lo = std::max(eta - b, 0.0), hi = std::min(eta + b, std::numbers::pi * r0);
  const double inv_r0 = 1.0 / r0;
  auto s = [&](double t) { return std::sin(t * inv_r0); };
  SphericalWeights1d r = detail::weights_over<4>(lo, hi, y0, h, s, [](double) { return 0.0; });
  const double s_lo = s(lo), s_hi = s(hi);
  for (int k = 0; k < r.count; ++k) {
    const int node = r.first + k;
    const double ends = detail::hat_at(hi, y0, h, node) * s_hi - detail::hat_at(lo, y0, h, node) * s_lo;
    r.hoop[k] = r0 * (ends / r.volume - r.dw[k]);
  }
  return r;
}

}  // namespace inchm
