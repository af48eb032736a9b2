/// @file fragments.cpp
/// @brief Connected components of the particles (fragments.hpp has the linking rule).

#include "fracture/fragments.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "fracture/fragment_pairs.hpp"
#include "particles/particle_store.hpp"

namespace inchm {
namespace {

using fragment_detail::DisjointSets;
using fragment_detail::kNone;

/// Uniform bins over the scaled domains; each particle is entered in every bin its scaled
/// domain covers (counting sort, particles in index order within a bin).
class Bins {
 public:
  /// Over the workspace's bin arrays (reused between searches).
  Bins(const FragmentInput& in, const std::vector<std::uint8_t>& active, double factor, FragmentWorkspace& work)
      : start_(work.bin_start), members_(work.bin_members) {
    const std::size_t n = in.x.size();
    double x0 = std::numeric_limits<double>::max(), y0 = x0, x1 = -x0, y1 = -x0;
    double sum_x = 0, sum_y = 0;
    std::size_t count = 0;
    for (std::size_t p = 0; p < n; ++p) {
      if (!active[p]) continue;
      const double ax = factor * in.half_x[p], ay = factor * in.half_y[p];
      x0 = std::min(x0, in.x[p] - ax);
      x1 = std::max(x1, in.x[p] + ax);
      y0 = std::min(y0, in.y[p] - ay);
      y1 = std::max(y1, in.y[p] + ay);
      sum_x += 2 * ax;
      sum_y += 2 * ay;
      ++count;
    }
    if (count == 0) {
      start_.assign(1, 0);
      members_.clear();
      return;
    }
    x0_ = x0;
    y0_ = y0;
    bx_ = sum_x / static_cast<double>(count);
    by_ = sum_y / static_cast<double>(count);
    if (!(bx_ > 0)) bx_ = std::max(x1 - x0, 1.0);
    if (!(by_ > 0)) by_ = std::max(y1 - y0, 1.0);
    // Sparse particles (far apart against their size) would need many empty bins: no more
    // than 4 bins per particle, the bins grown alike in both directions.
    const double cap = 4.0 * static_cast<double>(count) + 16.0;
    const double want = (std::floor((x1 - x0) / bx_) + 1) * (std::floor((y1 - y0) / by_) + 1);
    if (want > cap) {
      const double grow = std::sqrt(want / cap) * (1 + 1e-9);
      bx_ *= grow;
      by_ *= grow;
    }
    nx_ = static_cast<std::size_t>(std::floor((x1 - x0) / bx_)) + 1;
    ny_ = static_cast<std::size_t>(std::floor((y1 - y0) / by_)) + 1;
    start_.assign(nx_ * ny_ + 1, 0);
    auto each_bin = [&](std::size_t p, auto&& visit) {
      const double ax = factor * in.half_x[p], ay = factor * in.half_y[p];
      const std::size_t i0 = ix(in.x[p] - ax), i1 = ix(in.x[p] + ax);
      const std::size_t j0 = iy(in.y[p] - ay), j1 = iy(in.y[p] + ay);
      for (std::size_t j = j0; j <= j1; ++j)
        for (std::size_t i = i0; i <= i1; ++i) visit(j * nx_ + i);
    };
    for (std::size_t p = 0; p < n; ++p)
      if (active[p]) each_bin(p, [&](std::size_t b) { ++start_[b + 1]; });
    for (std::size_t b = 0; b < nx_ * ny_; ++b) start_[b + 1] += start_[b];
    members_.resize(start_.back());
    std::vector<std::size_t>& fill = work.bin_fill;
    fill.assign(start_.begin(), start_.end() - 1);
    for (std::size_t p = 0; p < n; ++p)
      if (active[p]) each_bin(p, [&](std::size_t b) { members_[fill[b]++] = static_cast<std::int32_t>(p); });
  }

  std::size_t count() const { return nx_ * ny_; }
  std::span<const std::int32_t> members(std::size_t b) const {
    return {members_.data() + start_[b], start_[b + 1] - start_[b]};
  }
  std::size_t bin_of(double x, double y) const { return iy(y) * nx_ + ix(x); }

 private:
  std::size_t ix(double x) const { return clamp_index((x - x0_) / bx_, nx_); }
  std::size_t iy(double y) const { return clamp_index((y - y0_) / by_, ny_); }
  static std::size_t clamp_index(double f, std::size_t n) {
    if (!(f > 0)) return 0;
    const auto k = static_cast<std::size_t>(f);
    return std::min(k, n - 1);
  }
  double x0_ = 0, y0_ = 0, bx_ = 1, by_ = 1;
  std::size_t nx_ = 0, ny_ = 0;
  std::vector<std::size_t>& start_;
  std::vector<std::int32_t>& members_;
};

}  // namespace

namespace fragment_detail {

void check_input(const FragmentInput& in, const FragmentOptions& o) {
  const std::size_t n = in.x.size();
  auto same = [n](std::size_t m, bool optional) { return m == n || (optional && m == 0); };
  if (!same(in.y.size(), false) || !same(in.half_x.size(), false) || !same(in.half_y.size(), false) ||
      !same(in.u.size(), false) || !same(in.w.size(), false) || !same(in.mass.size(), false) ||
      !same(in.group.size(), true) || !same(in.failed.size(), true))
    throw std::invalid_argument("find_fragments: the particle arrays differ in length");
  if (!(o.linking_factor > 1) || !std::isfinite(o.linking_factor))
    throw std::invalid_argument("find_fragments: linking_factor must be > 1, got " + std::to_string(o.linking_factor));
  if (!(o.face_share >= 0 && o.face_share < 1))
    throw std::invalid_argument("find_fragments: face_share must be in [0, 1), got " + std::to_string(o.face_share));
}

void find_pairs(const FragmentInput& in, const FragmentOptions& options, FragmentWorkspace& work) {
  const std::size_t n = in.x.size();
  const double f = options.linking_factor, share = options.face_share;
  auto group = [&](std::size_t p) { return in.group.empty() ? 0 : in.group[p]; };
  auto failed = [&](std::size_t p) { return !in.failed.empty() && in.failed[p] != 0; };
  // Pairs within reach, each once: in the bin holding the lower-left corner of the overlap of
  // their scaled domains (a corner inside both domains, so both are entered in that bin).
  const Bins bins(in, work.active, f, work);
  // The pairs are found in parallel over the bins, each thread keeping what it found; applied
  // afterwards in thread order. Round-robin blocks of 64 bins (static): balanced, and a
  // thread's share, so the capacity its lists keep between searches, does not depend on the
  // machine's load (a dynamic schedule let one thread's lists outgrow their room under load;
  // 1-2 % slower on two threads than dynamic, EFP 4.2 at 0.1 cm). The result does not depend on that order: a union's
  // root is the set's smallest index, and the attachments and the failed-link passes keep the nearest with ties to the
  // smaller index.
  using Found = FragmentWorkspace::Found;
  std::vector<Found>& found = work.found;
  const auto threads = static_cast<std::size_t>(omp_get_max_threads());
  if (found.size() < threads) found.resize(threads);
  // Room for a crack front's worth of pairs from the start (n / 8 each, a few bytes a
  // particle), so the lists do not double their way up from nothing inside the first steps of
  // fracture; beyond it they grow, and keep what they grew to.
  const std::size_t room = n / 8 + 64;
  for (Found& mine : found) {
    mine.links.clear(), mine.attach.clear(), mine.failed.clear();
    mine.links.reserve(room), mine.attach.reserve(room), mine.failed.reserve(room);
  }
  work.failed_pairs.clear();
  work.failed_pairs.reserve(room);
  const auto bin_count = static_cast<long>(bins.count());
#pragma omp parallel
  {
    Found& mine = found[static_cast<std::size_t>(omp_get_thread_num())];
#pragma omp for schedule(static, 64)
    for (long bl = 0; bl < bin_count; ++bl) {
      const auto b = static_cast<std::size_t>(bl);
      const auto m = bins.members(b);
      for (std::size_t i = 0; i < m.size(); ++i) {
        const std::int32_t p = m[i];
        const double pax = f * in.half_x[p], pay = f * in.half_y[p];
        for (std::size_t j = i + 1; j < m.size(); ++j) {
          const std::int32_t q = m[j];
          if (group(p) != group(q)) continue;
          const double qax = f * in.half_x[q], qay = f * in.half_y[q];
          const double cx = std::max(in.x[p] - pax, in.x[q] - qax), cy = std::max(in.y[p] - pay, in.y[q] - qay);
          const double sx = std::min(in.x[p] + pax, in.x[q] + qax) - cx;
          const double sy = std::min(in.y[p] + pay, in.y[q] + qay) - cy;
          if (!(sx > 0 && sy > 0) || bins.bin_of(cx, cy) != b) continue;  // out of reach, or another bin's pair
          const bool fp = failed(p), fq = failed(q);
          if (fp && fq) {
            mine.failed.emplace_back(p, q);
          } else if (fp) {
            mine.attach.emplace_back(p, q);
          } else if (fq) {
            mine.attach.emplace_back(q, p);
          } else {
            const double px = std::min(in.x[p] + in.half_x[p], in.x[q] + in.half_x[q]) -
                              std::max(in.x[p] - in.half_x[p], in.x[q] - in.half_x[q]);
            const double py = std::min(in.y[p] + in.half_y[p], in.y[q] + in.half_y[q]) -
                              std::max(in.y[p] - in.half_y[p], in.y[q] - in.half_y[q]);
            const bool face = px > share * 2 * std::min(in.half_x[p], in.half_x[q]) ||
                              py > share * 2 * std::min(in.half_y[p], in.half_y[q]);
            if (face) mine.links.emplace_back(p, q);
          }
        }
      }
    }
  }
}

void apply_pairs(const FragmentInput& in, FragmentWorkspace& work, DisjointSets& intact) {
  const std::size_t n = in.x.size();
  std::vector<std::int32_t>& nearest = work.nearest;
  nearest.assign(n, kNone);
  std::vector<double>& nearest_d2 = work.nearest_d2;
  nearest_d2.assign(n, std::numeric_limits<double>::max());
  auto attach = [&](std::int32_t p, std::int32_t q) {  // p failed, q intact
    const double dx = in.x[p] - in.x[q], dy = in.y[p] - in.y[q], d2 = dx * dx + dy * dy;
    if (d2 < nearest_d2[p] || (d2 == nearest_d2[p] && q < nearest[p])) {
      nearest_d2[p] = d2;
      nearest[p] = q;
    }
  };
  for (const FragmentWorkspace::Found& mine : work.found) {
    for (const auto& [p, q] : mine.links) intact.unite(p, q);
    for (const auto& [p, q] : mine.attach) attach(p, q);
    work.failed_pairs.insert(work.failed_pairs.end(), mine.failed.begin(), mine.failed.end());
  }
}

bool failed_link_pass(const FragmentInput& in, FragmentWorkspace& work, std::vector<std::int32_t>& attached_to) {
  const std::size_t n = in.x.size();
  std::vector<std::int32_t>& via = work.via;  // the attached failed neighbour it joins through
  via.assign(n, kNone);
  std::vector<double>& via_d2 = work.via_d2;
  via_d2.assign(n, std::numeric_limits<double>::max());
  auto offer = [&](std::int32_t p, std::int32_t q) {  // p unattached, q attached
    const double dx = in.x[p] - in.x[q], dy = in.y[p] - in.y[q], d2 = dx * dx + dy * dy;
    if (d2 < via_d2[p] || (d2 == via_d2[p] && q < via[p])) via_d2[p] = d2, via[p] = q;
  };
  for (const auto& [p, q] : work.failed_pairs) {
    if (attached_to[p] == kNone && attached_to[q] != kNone) offer(p, q);
    if (attached_to[q] == kNone && attached_to[p] != kNone) offer(q, p);
  }
  bool joined = false;
  for (std::size_t p = 0; p < n; ++p)
    if (via[p] != kNone) attached_to[p] = attached_to[via[p]], joined = true;
  return joined;
}

}  // namespace fragment_detail

Fragments find_fragments(const FragmentInput& in, const FragmentOptions& options) {
  FragmentWorkspace work;
  Fragments out;
  find_fragments(in, options, work, out);
  return out;
}

void find_fragments(const FragmentInput& in, const FragmentOptions& options, FragmentWorkspace& work, Fragments& out) {
  fragment_detail::check_input(in, options);
  const std::size_t n = in.x.size();
  auto group = [&](std::size_t p) { return in.group.empty() ? 0 : in.group[p]; };
  auto failed = [&](std::size_t p) { return !in.failed.empty() && in.failed[p] != 0; };
  std::vector<std::uint8_t>& active = work.active;
  active.resize(n);
  for (std::size_t p = 0; p < n; ++p) active[p] = group(p) >= 0;
  fragment_detail::find_pairs(in, options, work);
  DisjointSets intact(work.intact_parent, n), dust(work.dust_parent, n);
  fragment_detail::apply_pairs(in, work, intact);
  std::vector<std::int32_t>& nearest = work.nearest;  // failed particle -> nearest intact one in reach
  // Failed particles out of direct reach join through failed neighbours, one layer per pass.
  for (int pass = 0; pass < options.failed_links; ++pass)
    if (!fragment_detail::failed_link_pass(in, work, nearest)) break;
  // Failed particles without an intact one in reach cluster among themselves (dust).
  for (const auto& [p, q] : work.failed_pairs)
    if (nearest[p] == kNone && nearest[q] == kNone) dust.unite(p, q);

  // Dense labels in order of each fragment's smallest particle index. Roots are particle
  // indices: intact roots and dust roots never coincide (one is intact, the other failed).
  out.label.assign(n, kNone);
  out.fragments.clear();
  out.fragments.reserve(n / 64 + 64);
  std::vector<std::int32_t>& label_of_root = work.label_of_root;
  label_of_root.assign(n, kNone);
  for (std::size_t p = 0; p < n; ++p) {
    if (!active[p]) continue;
    const auto pi = static_cast<std::int32_t>(p);
    const bool orphan = failed(p) && nearest[p] == kNone;
    const std::int32_t root = !failed(p) ? intact.find(pi) : orphan ? dust.find(pi) : intact.find(nearest[p]);
    if (label_of_root[root] == kNone) {
      label_of_root[root] = static_cast<std::int32_t>(out.fragments.size());
      FragmentSummary s;
      s.group = group(p);
      s.dust = orphan;
      s.first_particle = p;
      s.x_min = s.y_min = std::numeric_limits<double>::max();
      s.x_max = s.y_max = -std::numeric_limits<double>::max();
      out.fragments.push_back(s);
    }
    const std::int32_t k = label_of_root[root];
    out.label[p] = k;
    FragmentSummary& s = out.fragments[static_cast<std::size_t>(k)];
    const double m = in.mass[p];
    s.mass += m;
    ++s.particles;
    if (failed(p)) ++s.failed;
    s.x += m * in.x[p];
    s.y += m * in.y[p];
    s.u += m * in.u[p];
    s.w += m * in.w[p];
    s.x_min = std::min(s.x_min, in.x[p] - in.half_x[p]);
    s.x_max = std::max(s.x_max, in.x[p] + in.half_x[p]);
    s.y_min = std::min(s.y_min, in.y[p] - in.half_y[p]);
    s.y_max = std::max(s.y_max, in.y[p] + in.half_y[p]);
  }
  for (auto& s : out.fragments) {
    if (!(s.mass > 0)) continue;  // massless particles: leave the sums (zero) as they are
    s.x /= s.mass;
    s.y /= s.mass;
    s.u /= s.mass;
    s.w /= s.mass;
  }
}

FragmentInput fragment_input(const ParticleStore& ps, std::span<const std::int32_t> group,
                             std::span<const std::uint8_t> failed) {
  return {ps.x, ps.y, ps.half_x, ps.half_y, ps.u, ps.w, ps.mass, group, failed};
}

std::vector<std::uint8_t> failed_from_damage(std::span<const double> damage) {
  std::vector<std::uint8_t> out;
  failed_from_damage(damage, out);
  return out;
}

void failed_from_damage(std::span<const double> damage, std::vector<std::uint8_t>& out) {
  out.resize(damage.size());
  for (std::size_t p = 0; p < damage.size(); ++p) out[p] = damage[p] >= 1.0 ? 1 : 0;
}

}  // namespace inchm
