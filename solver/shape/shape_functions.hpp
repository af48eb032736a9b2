#pragma once
/// @file shape_functions.hpp
/// @brief Particle-node weights S_ip and their gradients.
///
/// Two choices (scene key numerics.shape):
/// - "gimp" (default): the node hat N_i integrated over the particle's domain, a rectangle of
///   half-widths (lx, ly) from the particle's shape vector (cpGIMP type). It passes the
///   uniform-pressure patch test for any particle positions, which is what keeps sound speed
///   and convergence once particles move off their start positions.
/// - "linear": point values of the hats at the particle centre, kept for comparison. It fails
///   the patch test once particles move (measured on a 1D prototype: sound at ~0.53 c).
/// Both are tensor products of 1D weights, computed here in closed form.

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

namespace inchm {

enum class ShapeKind { Gimp, Linear };

/// At most this many nodes per direction touch a particle (GIMP with half-width <= h).
constexpr int kMaxNodes1d = 4;

namespace detail {

/// floor() for x > -16 without a library call (particles never sit more than kGhost cells
/// outside the grid, so the node coordinate is always > -16). Any other x (a particle that
/// left the grid, NaN) is first clamped to [-17, 5e8] (NaN to -17), so the cast stays defined
/// and the result still lies off the grid, where locate_particles reports it.
inline int floor_near_grid(double x) {
  const double c = std::min(5.0e8, std::max(-17.0, x));  // std::max(-17, NaN) is -17
  return static_cast<int>(c + 16.0) - 16;
}

/// The hat N(xi) = max(0, 1 - |xi|).
inline double hat(double xi) { return std::max(0.0, 1.0 - std::abs(xi)); }

/// Its antiderivative from -1: 0 below -1, 1 above +1.
inline double hat_integral(double xi) {
  if (xi <= -1.0) return 0.0;
  if (xi <= 0.0) return 0.5 * (1.0 + xi) * (1.0 + xi);
  if (xi <= 1.0) return 1.0 - 0.5 * (1.0 - xi) * (1.0 - xi);
  return 1.0;
}

}  // namespace detail

/// 1D weights of the nodes first..first+count-1 for a particle at xp of half-width l.
/// Node k sits at x0 + (first + k) h. Returns count. Inline: it is the innermost hot call.
///
/// `exact_edges` (set for scenes with solids): the first node's weight, whose domain overlap
/// is the tail of its hat, is computed as 0.5 (1 - xi)^2 - 0.5 (1 - xi_r)^2 instead of
/// M(xi_r) - M(xi), which cancels: when the domain edge lies within ~1e-8 h of the node's
/// support edge, the difference rounds to 0 while the gradient (1 - xi) / 2l does not, and a
/// node with (nearly) no mass gets a force; its velocity f / m then is garbage (measured: a
/// 1e14 cm/us node velocity and a blow-up at the first contact of two elastoplastic bodies,
/// where free-surface particles carry normal stress). Both forms are the same in exact
/// arithmetic; gas scenes keep the original arithmetic so their results stay bit-identical.
inline int shape_weights_1d(ShapeKind kind, double xp, double l, double x0, double h, int& first,
                            std::array<double, kMaxNodes1d>& w, std::array<double, kMaxNodes1d>& dw,
                            bool exact_edges = false) {
  w.fill(0.0);
  dw.fill(0.0);
  const double inv_h = 1.0 / h;
  if (kind == ShapeKind::Linear) {
    const double s = (xp - x0) * inv_h;
    first = detail::floor_near_grid(s);
    const double f = s - first;
    w[0] = 1.0 - f;
    w[1] = f;
    dw[0] = -inv_h;
    dw[1] = inv_h;
    return 2;
  }
  // GIMP: S_i = (1/2l) * integral of N_i over [xp - l, xp + l]
  //           = h/(2l) * [M((xp + l - x_i)/h) - M((xp - l - x_i)/h)],
  // dS_i/dxp  = 1/(2l) * [N((xp + l - x_i)/h) - N((xp - l - x_i)/h)].
  const double left = (xp - l - x0) * inv_h;
  const double right = (xp + l - x0) * inv_h;
  first = detail::floor_near_grid(left);
  const int last = detail::floor_near_grid(right) + 1;
  const int count = std::min(last - first + 1, kMaxNodes1d);
  const double scale = h / (2.0 * l);
  const double dscale = 1.0 / (2.0 * l);
  for (int k = 0; k < count; ++k) {
    const double node = first + k;
    w[k] = scale * (detail::hat_integral(right - node) - detail::hat_integral(left - node));
    dw[k] = dscale * (detail::hat(right - node) - detail::hat(left - node));
  }
  if (exact_edges) {
    // left - first is in [0, 1): both ends of the overlap on the hat's descending side.
    const double tail_left = 1.0 - (left - first), tail_right = std::max(0.0, 1.0 - (right - first));
    w[0] = scale * 0.5 * (tail_left * tail_left - tail_right * tail_right);
  }
  return count;
}

/// GIMP weights in the radial direction of an axisymmetric grid, averaged over the particle's
/// torus volume rather than its cross-section:
///   w[k]  = int N_k(y) y dy / (2 l y_p),   dw[k] = int N_k'(y) y dy / (2 l y_p)   over [y_p - l, y_p + l],
/// the exact weights of the mass projection, int rho N dV, and of the force, int sigma grad N dV,
/// for a particle of volume V_p = 2 pi y_p (2 l_x)(2 l). The plain area average (the cross-section
/// weights) only equals them when y is constant over the domain; with it, a uniform pressure gave
/// an axial force on the axis nodes wrong by ~11 % (a patch-test failure, found by the axisymmetric
/// manufactured solution: its velocity converged at first order). `w_area` keeps the area average:
/// the hoop term is int sigma_tt N / y dV = 2 pi int sigma_tt N dA, i.e. V_p / y_p times it.
/// The first node (domain on its hat's descending side) is computed in tail form, as in
/// shape_weights_1d's exact_edges, so a barely touched node gets a weight, not 0 with a gradient.
inline int radial_weights_1d(double yp, double l, double y0, double h, int& first, std::array<double, kMaxNodes1d>& w,
                             std::array<double, kMaxNodes1d>& dw, std::array<double, kMaxNodes1d>& w_area) {
  const int count = shape_weights_1d(ShapeKind::Gimp, yp, l, y0, h, first, w_area, dw, true);
  auto Q = [](double xi) {  // int_{-1}^{xi} hat(t) t dt
    if (xi <= -1.0) return 0.0;
    if (xi <= 0.0) return xi * xi / 2 + xi * xi * xi / 3 - 1.0 / 6;
    if (xi <= 1.0) return -1.0 / 6 + xi * xi / 2 - xi * xi * xi / 3;
    return 0.0;
  };
  auto R = [](double xi) {  // int_{-1}^{xi} hat'(t) t dt
    if (xi <= -1.0) return 0.0;
    if (xi <= 0.0) return xi * xi / 2 - 0.5;
    if (xi <= 1.0) return -0.5 - xi * xi / 2;
    return -1.0;
  };
  // The torus volume lives at y >= 0: a domain reaching over the axis (y0 = 0 on an axisymmetric
  // grid) is integrated over its part above it, normalised by that part's own volume.
  const double lo = std::max(yp - l, 0.0), hi = yp + l;
  const double inv_h = 1.0 / h, left = (lo - y0) * inv_h, right = (hi - y0) * inv_h;
  const double norm = 2.0 / (hi * hi - lo * lo);
  w.fill(0.0);
  dw.fill(0.0);
  for (int k = 0; k < count; ++k) {
    const double node = first + k, yj = y0 + node * h;
    const double a = left - node, b = right - node;
    w[k] = norm * (h * yj * (detail::hat_integral(b) - detail::hat_integral(a)) + h * h * (Q(b) - Q(a)));
    dw[k] = norm * (yj * (detail::hat(b) - detail::hat(a)) + h * (R(b) - R(a)));
  }
  // The node whose hat the domain leaves on its descending side, tail form: with u = 1 - t over
  // [u_r, u_l], int u (y_j + h (1 - u)) h du (no overlap when u_l <= 0).
  const int tail = detail::floor_near_grid(left);
  if (tail >= first && tail < first + count) {
    const double ul = 1.0 - (left - tail), ur = std::max(0.0, 1.0 - (right - tail));
    const double yt = y0 + tail * h;
    if (ul > 0.0)
      w[tail - first] = norm * h * ((yt + h) * 0.5 * (ul * ul - ur * ur) - h * (ul * ul * ul - ur * ur * ur) / 3.0);
  }
  return count;
}

/// Cached 1D weights of every particle for the current step (structure of arrays: a stage that
/// needs only the weights, like the projection, reads only those; with one record per particle it
/// pulled all five arrays' entries through memory, measured 25 -> 33 ns per particle there).
struct ShapeCache {
  std::vector<std::int32_t> first_i, first_j;  ///< first node index per direction
  std::vector<std::uint8_t> count_i, count_j;  ///< nodes per direction
  std::vector<double> wx, dwx, wy, dwy;        ///< kMaxNodes1d entries per particle; dw in [1/cm]
  std::vector<double> wy_area;                 ///< area-averaged y weights (the hoop term), radial weights only
  bool radial = false;                         ///< wy_area is held (axisymmetric GIMP); else it is wy
  // Spherical grid only (shape/spherical_weights.hpp), empty otherwise: wx, dwx, wy, dwy hold the
  // radial and angular weights, hx and hy their hoop weights (int N r dr / Rv, int N cos dEta / Tv),
  // cos_t and sin_t each particle's direction (the basis of its local components).
  std::vector<double> hx, hy;
  std::vector<double> cos_t, sin_t;
  bool spherical = false;
  void resize_spherical(std::size_t n) {
    resize(n, false);
    spherical = true;
    hx.resize(n * kMaxNodes1d);
    hy.resize(n * kMaxNodes1d);
    cos_t.resize(n);
    sin_t.resize(n);
  }
  /// Room for n particles; `with_area`: radial weights, whose area average differs from wy (a
  /// planar scene keeps no copy of wy: 32 bytes a particle).
  void resize(std::size_t n, bool with_area) {
    radial = with_area;
    first_i.resize(n);
    first_j.resize(n);
    count_i.resize(n);
    count_j.resize(n);
    for (auto* v : {&wx, &dwx, &wy, &dwy}) v->resize(n * kMaxNodes1d);
    if (radial) wy_area.resize(n * kMaxNodes1d);
    else std::vector<double>().swap(wy_area);
  }
};

/// Particle p's entries of the cache.
struct ShapeWeights {
  int first_i, first_j, count_i, count_j;
  const double *wx, *dwx, *wy, *dwy, *wy_area;
};

inline ShapeWeights weights_of(const ShapeCache& sc, std::size_t p) {
  const std::size_t o = p * kMaxNodes1d;
  return {sc.first_i[p], sc.first_j[p], sc.count_i[p],
          sc.count_j[p], &sc.wx[o],     &sc.dwx[o],
          &sc.wy[o],     &sc.dwy[o],    sc.radial ? &sc.wy_area[o] : &sc.wy[o]};
}

}  // namespace inchm
