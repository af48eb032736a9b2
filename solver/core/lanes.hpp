#pragma once
/// @file lanes.hpp
/// @brief Two particles per register for pointwise kernels (the Wilkins update, the particle update).
///
/// A pointwise kernel written once as a template over its value type runs either on `double`
/// (one particle) or on `Pair` (two particles, one SSE2 register; GCC/Clang vector extension).
/// Every operation is the same IEEE operation lane by lane, with no fused multiply-add and no
/// reassociation, so both give the same bits as the scalar code; branches become `select`.
/// Why: the update is a latency-bound chain of divisions and a square root per particle, too
/// long for the out-of-order window to overlap two particles; two lanes run both chains in one
/// (measured: 46 -> 25 ns per particle for the Wilkins update alone on this machine).

#include <array>
#include <cmath>
#include <cstddef>
#include <type_traits>

namespace inchm {

using Pair = double __attribute__((vector_size(16)));
using PairMask = decltype(Pair{} < Pair{});  // lane masks: all bits set where true

inline double select(bool m, double a, double b) { return m ? a : b; }
inline Pair select(PairMask m, Pair a, Pair b) { return m ? a : b; }

inline double lane_sqrt(double x) { return std::sqrt(x); }
inline Pair lane_sqrt(Pair x) {
#if defined(__SSE2__)
  return __builtin_ia32_sqrtpd(x);
#else
  return Pair{std::sqrt(x[0]), std::sqrt(x[1])};
#endif
}

/// Lane k of a value (k = 0 for a double), and of a comparison's result.
inline double lane_of(double v, std::size_t) { return v; }
inline double lane_of(Pair v, std::size_t k) { return v[k]; }
inline bool lane_of(bool m, std::size_t) { return m; }
inline bool lane_of(PairMask m, std::size_t k) { return m[k] != 0; }

/// The value type of N particles at once (N = 1 or 2).
template <int N>
using Lanes = std::conditional_t<N == 2, Pair, double>;

/// a[p[0]], ..., a[p[N-1]] in one value.
template <int N>
inline Lanes<N> load(const double* a, const std::array<std::size_t, N>& p) {
  if constexpr (N == 1) return a[p[0]];
  else return Pair{a[p[0]], a[p[1]]};
}

template <int N>
inline void store(double* a, const std::array<std::size_t, N>& p, Lanes<N> v) {
  if constexpr (N == 1) {
    a[p[0]] = v;
  } else {
    a[p[0]] = v[0];
    a[p[1]] = v[1];
  }
}

}  // namespace inchm
