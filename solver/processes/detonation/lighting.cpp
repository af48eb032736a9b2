// Lighting times around inert obstacles by fast marching (processes/detonation/lighting.hpp).
#include "processes/detonation/lighting.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <queue>
#include <utility>

#include "processes/detonation/detonation_process.hpp"

namespace inchm {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

}  // namespace

std::vector<double> march_lighting_times(const LightingGrid& g, const std::vector<unsigned char>& explosive_cell,
                                         const std::vector<double>& points, const std::vector<double>& segments,
                                         double speed, double start) {
  const std::size_t nx = g.nx + 1, ny = g.ny + 1;
  auto node = [nx](std::size_t i, std::size_t j) { return j * nx + i; };
  // A node is on the explosive when one of its (up to four) cells is.
  std::vector<unsigned char> open(nx * ny, 0);
  for (std::size_t j = 0; j < g.ny; ++j)
    for (std::size_t i = 0; i < g.nx; ++i)
      if (explosive_cell[j * g.nx + i])
        for (std::size_t dj = 0; dj < 2; ++dj)
          for (std::size_t di = 0; di < 2; ++di) open[node(i + di, j + dj)] = 1;
  std::vector<double> t(nx * ny, kInf);
  std::vector<unsigned char> accepted(nx * ny, 0);
  using Entry = std::pair<double, std::size_t>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<>> heap;
  // Start: the open nodes within two cells of the initiation, at their exact times.
  for (std::size_t j = 0; j < ny; ++j)
    for (std::size_t i = 0; i < nx; ++i) {
      const std::size_t k = node(i, j);
      if (!open[k]) continue;
      const double d = distance_to_initiation(g.x0 + static_cast<double>(i) * g.h, g.y0 + static_cast<double>(j) * g.h,
                                              points, segments);
      if (d <= 2.0 * g.h) {
        t[k] = start + d / speed;
        heap.emplace(t[k], k);
      }
    }
  const double step = g.h / speed;  // the front's time across one cell
  auto update = [&](std::size_t i, std::size_t j) {
    const std::size_t k = node(i, j);
    if (!open[k] || accepted[k]) return;
    auto known = [&](long a, long b) {
      if (a < 0 || b < 0 || a >= static_cast<long>(nx) || b >= static_cast<long>(ny)) return kInf;
      const std::size_t m = node(static_cast<std::size_t>(a), static_cast<std::size_t>(b));
      return accepted[m] ? t[m] : kInf;
    };
    const auto li = static_cast<long>(i), lj = static_cast<long>(j);
    const double a = std::min(known(li - 1, lj), known(li + 1, lj));
    const double b = std::min(known(li, lj - 1), known(li, lj + 1));
    double candidate;
    if (std::isinf(a) && std::isinf(b)) return;
    if (std::abs(a - b) < step) candidate = 0.5 * (a + b + std::sqrt(2.0 * step * step - (a - b) * (a - b)));
    else candidate = std::min(a, b) + step;
    if (candidate < t[k]) {
      t[k] = candidate;
      heap.emplace(candidate, k);
    }
  };
  while (!heap.empty()) {
    const auto [time, k] = heap.top();
    heap.pop();
    if (accepted[k] || time > t[k]) continue;
    accepted[k] = 1;
    const std::size_t i = k % nx, j = k / nx;
    if (i > 0) update(i - 1, j);
    if (i + 1 < nx) update(i + 1, j);
    if (j > 0) update(i, j - 1);
    if (j + 1 < ny) update(i, j + 1);
  }
  return t;
}

double lighting_time_at(const LightingGrid& g, const std::vector<double>& node_times, double x, double y,
                        double speed) {
  const std::size_t nx = g.nx + 1;
  const double fx = std::clamp((x - g.x0) / g.h, 0.0, static_cast<double>(g.nx)),
               fy = std::clamp((y - g.y0) / g.h, 0.0, static_cast<double>(g.ny));
  const std::size_t i = std::min(static_cast<std::size_t>(fx), g.nx - 1),
                    j = std::min(static_cast<std::size_t>(fy), g.ny - 1);
  const double sx = fx - static_cast<double>(i), sy = fy - static_cast<double>(j);
  const double t00 = node_times[j * nx + i], t10 = node_times[j * nx + i + 1];
  const double t01 = node_times[(j + 1) * nx + i], t11 = node_times[(j + 1) * nx + i + 1];
  if (std::isfinite(t00) && std::isfinite(t10) && std::isfinite(t01) && std::isfinite(t11))
    return (1 - sy) * ((1 - sx) * t00 + sx * t10) + sy * ((1 - sx) * t01 + sx * t11);
  double best = kInf;
  for (std::size_t dj = 0; dj < 2; ++dj)
    for (std::size_t di = 0; di < 2; ++di) {
      const double tn = node_times[(j + dj) * nx + i + di];
      if (!std::isfinite(tn)) continue;
      const double nxp = g.x0 + static_cast<double>(i + di) * g.h, nyp = g.y0 + static_cast<double>(j + dj) * g.h;
      best = std::min(best, tn + std::hypot(x - nxp, y - nyp) / speed);
    }
  return best;
}

}  // namespace inchm
