#pragma once
/// @file parallel.hpp
/// @brief Deterministic OpenMP helpers: for a given thread count, the same input gives the
/// same bits. Scatters go to per-thread node buffers (static schedule) that are summed in
/// thread order; reductions keep per-thread partials summed in thread order.

#include <omp.h>

#include <algorithm>
#include <array>
#include <cstddef>
#include <limits>
#include <vector>

#include "grid/grid.hpp"

namespace inchm {

/// Whether `active` is the whole array [0, nodes) (one field: always).
inline bool whole(const std::vector<NodeRange>& active, std::size_t nodes) {
  return active.size() == 1 && active[0].begin == 0 && active[0].end == nodes;
}

/// Accumulate F node fields from a particle loop: kernel(p, std::array<double*, F>& out) adds
/// into out[f][node]. The targets are overwritten with the sums on the active nodes (the
/// particles reach no other node); elsewhere they are left alone.
template <int F, class Kernel>
void scatter_to_nodes(std::size_t particles, std::size_t nodes, const std::vector<NodeRange>& active,
                      const std::array<double*, F>& targets, std::vector<double>& buffer, Kernel&& kernel) {
  const int threads = omp_get_max_threads();
  if (threads == 1) {
    for (double* t : targets)
      for (const auto& r : active) std::fill(t + r.begin, t + r.end, 0.0);
    std::array<double*, F> out = targets;
    for (std::size_t p = 0; p < particles; ++p) kernel(p, out);
    return;
  }
  buffer.resize(static_cast<std::size_t>(threads) * F * nodes);
#pragma omp parallel num_threads(threads)
  {
    const int t = omp_get_thread_num();
    const int team = omp_get_num_threads();  // can be fewer than asked for: only their rows were zeroed
    std::array<double*, F> out;
    for (int f = 0; f < F; ++f) {
      out[f] = buffer.data() + (static_cast<std::size_t>(t) * F + f) * nodes;
      for (const auto& r : active) std::fill(out[f] + r.begin, out[f] + r.end, 0.0);
    }
#pragma omp for schedule(static)
    for (std::size_t p = 0; p < particles; ++p) kernel(p, out);
    for (const auto& r : active) {
#pragma omp for schedule(static)
      for (std::size_t n = r.begin; n < r.end; ++n)
        for (int f = 0; f < F; ++f) {
          double s = 0.0;
          for (int tt = 0; tt < team; ++tt) s += buffer[(static_cast<std::size_t>(tt) * F + f) * nodes + n];
          targets[f][n] = s;
        }
    }
  }
}

/// Complete F node fields over the ranks of a distributed grid: the halo sums of
/// grid/node_windows.hpp, on the nodes this rank needs. Nothing on one rank.
template <int F>
void sum_over_ranks(const Grid& g, const std::array<double*, F>& targets, std::vector<double>& buffer) {
  if (g.communicator().distributed()) g.windows.combine(g.communicator(), targets.data(), F, false, buffer);
}

/// The same on every node of the grid's active ranges (grid/grid.hpp), summed over the ranks
/// of a distributed grid.
template <int F, class Kernel>
void scatter_to_nodes(std::size_t particles, const Grid& g, const std::array<double*, F>& targets,
                      std::vector<double>& buffer, Kernel&& kernel) {
  scatter_to_nodes<F>(particles, g.node_count(), g.active(), targets, buffer, kernel);
  sum_over_ranks<F>(g, targets, buffer);
}

/// Maximum of contributions per node from a particle loop: kernel(p, double* out) raises
/// out[node] with std::max. The target is overwritten on the active nodes (-infinity where
/// nothing reached them). Deterministic for any thread count: the maximum does not depend
/// on the order.
template <class Kernel>
void scatter_max_to_nodes(std::size_t particles, std::size_t nodes, const std::vector<NodeRange>& active,
                          double* target, std::vector<double>& buffer, Kernel&& kernel) {
  const double none = -std::numeric_limits<double>::infinity();
  const int threads = omp_get_max_threads();
  if (threads == 1) {
    for (const auto& r : active) std::fill(target + r.begin, target + r.end, none);
    for (std::size_t p = 0; p < particles; ++p) kernel(p, target);
    return;
  }
  buffer.resize(static_cast<std::size_t>(threads) * nodes);
#pragma omp parallel num_threads(threads)
  {
    const int t = omp_get_thread_num();
    const int team = omp_get_num_threads();  // as in scatter_to_nodes
    double* out = buffer.data() + static_cast<std::size_t>(t) * nodes;
    for (const auto& r : active) std::fill(out + r.begin, out + r.end, none);
#pragma omp for schedule(static)
    for (std::size_t p = 0; p < particles; ++p) kernel(p, out);
    for (const auto& r : active) {
#pragma omp for schedule(static)
      for (std::size_t n = r.begin; n < r.end; ++n) {
        double m = none;
        for (int tt = 0; tt < team; ++tt) m = std::max(m, buffer[static_cast<std::size_t>(tt) * nodes + n]);
        target[n] = m;
      }
    }
  }
}

/// The same on the grid's active nodes.
template <class Kernel>
void scatter_max_to_nodes(std::size_t particles, const Grid& g, double* target, std::vector<double>& buffer,
                          Kernel&& kernel) {
  scatter_max_to_nodes(particles, g.node_count(), g.active(), target, buffer, kernel);
  if (!g.communicator().distributed()) return;
  double* const targets[1] = {target};
  g.windows.combine(g.communicator(), targets, 1, true, buffer);
}

/// The scatters on every node of an array of `nodes` (no grid: the helpers' own tests).
template <int F, class Kernel>
void scatter_to_nodes(std::size_t particles, std::size_t nodes, const std::array<double*, F>& targets,
                      std::vector<double>& buffer, Kernel&& kernel) {
  scatter_to_nodes<F>(particles, nodes, std::vector<NodeRange>{{0, nodes}}, targets, buffer, kernel);
}
template <class Kernel>
void scatter_max_to_nodes(std::size_t particles, std::size_t nodes, double* target, std::vector<double>& buffer,
                          Kernel&& kernel) {
  scatter_max_to_nodes(particles, nodes, std::vector<NodeRange>{{0, nodes}}, target, buffer, kernel);
}

/// fn(i) for every active node of the grid, in parallel (node-wise work: no reduction).
template <class Fn>
void for_active_nodes(const Grid& g, Fn&& fn) {
  for (const auto& r : g.active()) {
#pragma omp parallel for schedule(static)
    for (std::size_t i = r.begin; i < r.end; ++i) fn(i);
  }
}

/// Per-thread partial sums of K quantities, summed in thread order. Held on the stack for up
/// to 64 threads (no heap allocation inside a step; tests/sim/test_no_allocation.cpp), on the
/// heap beyond.
template <int K>
class ThreadPartials {
 public:
  explicit ThreadPartials(int threads) : threads_(static_cast<std::size_t>(threads)) {
    if (threads_ > kInline) heap_.assign(threads_, std::array<double, K>{});
    data_ = threads_ > kInline ? heap_.data() : inline_.data();
  }
  std::array<double, K>& operator[](std::size_t t) { return data_[t]; }
  /// The sum over every thread's entry, in thread order (entries of idle threads are zero).
  std::array<double, K> total() const {
    std::array<double, K> sum{};
    for (std::size_t t = 0; t < threads_; ++t)
      for (int k = 0; k < K; ++k) sum[k] += data_[t][k];
    return sum;
  }

 private:
  static constexpr std::size_t kInline = 64;
  std::size_t threads_;
  std::array<std::array<double, K>, kInline> inline_{};
  std::vector<std::array<double, K>> heap_;
  std::array<double, K>* data_;
};

/// Sum K quantities over a loop: kernel(i, std::array<double, K>& acc). Deterministic for a
/// given thread count.
template <int K, class Kernel>
std::array<double, K> parallel_sums(std::size_t count, Kernel&& kernel) {
  const int threads = omp_get_max_threads();
  ThreadPartials<K> partial(threads);
#pragma omp parallel num_threads(threads)
  {
    // A local accumulator (not the shared vector's element) so the compiler can keep it in
    // registers: stores through the kernel's particle arrays cannot alias it.
    std::array<double, K> acc{};
#pragma omp for schedule(static)
    for (std::size_t i = 0; i < count; ++i) kernel(i, acc);
    partial[static_cast<std::size_t>(omp_get_thread_num())] = acc;
  }
  return partial.total();
}

/// parallel_sums over the grid's active nodes: kernel(i, acc) for i in them, with every thread
/// summing the active part of the block that schedule(static) gives it over all node_count()
/// nodes (libgomp's: the first n % team threads one node more), so for kernels that add
/// nothing at a massless node the sums are the bits of parallel_sums over every node.
template <int K, class Kernel>
std::array<double, K> parallel_sums_active(const Grid& g, Kernel&& kernel) {
  const std::size_t n = g.node_count();
  const auto& active = g.active();
  if (whole(active, n)) return parallel_sums<K>(n, kernel);
  const int threads = omp_get_max_threads();
  ThreadPartials<K> partial(threads);
#pragma omp parallel num_threads(threads)
  {
    std::array<double, K> acc{};
    const auto t = static_cast<std::size_t>(omp_get_thread_num());
    const auto team = static_cast<std::size_t>(omp_get_num_threads());
    const std::size_t q = n / team, extra = n % team;
    const std::size_t begin = t * q + std::min(t, extra), end = begin + q + (t < extra ? 1 : 0);
    for (const auto& r : active)
      for (std::size_t i = std::max(r.begin, begin); i < std::min(r.end, end); ++i) kernel(i, acc);
    partial[t] = acc;
  }
  return partial.total();
}

}  // namespace inchm
