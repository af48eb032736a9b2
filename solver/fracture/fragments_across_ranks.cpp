/// @file fragments_across_ranks.cpp
/// @brief The fragment search across ranks (fragments_across_ranks.hpp has the method).

#include "fracture/fragments_across_ranks.hpp"

#include <algorithm>
#include <array>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <utility>

#include "core/communicator.hpp"
#include "fracture/fragment_pairs.hpp"

namespace inchm {
namespace {

using fragment_detail::DisjointSets;
using fragment_detail::kNone;

constexpr double kBig = std::numeric_limits<double>::max();

/// The union of every rank's equivalences of ids (pairs a ~ b, flattened), on every rank; the
/// root of a set is its smallest id. An id in no pair is its own root.
class IdClosure {
 public:
  void build(const Communicator& comm, const std::vector<std::int32_t>& pairs) {
    comm.all_gather(std::span<const std::int32_t>(pairs), all_);
    ids_.assign(all_.begin(), all_.end());
    std::sort(ids_.begin(), ids_.end());
    ids_.erase(std::unique(ids_.begin(), ids_.end()), ids_.end());
    parent_.resize(ids_.size());
    std::iota(parent_.begin(), parent_.end(), std::size_t{0});
    for (std::size_t k = 0; k + 1 < all_.size(); k += 2) unite(index(all_[k]), index(all_[k + 1]));
    for (std::size_t k = 0; k < parent_.size(); ++k) parent_[k] = find(k);
  }
  std::int32_t root(std::int32_t id) const {
    const auto it = std::lower_bound(ids_.begin(), ids_.end(), id);
    if (it == ids_.end() || *it != id) return id;
    return ids_[parent_[static_cast<std::size_t>(it - ids_.begin())]];
  }

 private:
  std::size_t index(std::int32_t id) const {
    return static_cast<std::size_t>(std::lower_bound(ids_.begin(), ids_.end(), id) - ids_.begin());
  }
  std::size_t find(std::size_t k) {
    while (parent_[k] != k) k = parent_[k] = parent_[parent_[k]];
    return k;
  }
  void unite(std::size_t a, std::size_t b) {
    a = find(a), b = find(b);
    if (a < b) parent_[b] = a;
    else if (b < a) parent_[a] = b;
  }
  std::vector<std::int32_t> all_, ids_;
  std::vector<std::size_t> parent_;
};

/// Sorts (key, value) pairs by key, stably; keys are ids (>= 0). Passes of 11-bit digits, as
/// many as the largest key needs (two below 4 194 304): O(n), where a comparison sort of the
/// local set and of the pieces' members was a third of a search (EFP 4.0 on 2 ranks: 15 and
/// 19 ms of 70); 2048 buckets keep the scattered writes in cache.
template <class Value>
void sort_by_id(std::vector<std::pair<std::int32_t, Value>>& v, std::vector<std::pair<std::int32_t, Value>>& other) {
  constexpr int kBits = 11;
  constexpr std::size_t kBuckets = std::size_t{1} << kBits;
  std::uint32_t largest = 0;
  for (const auto& e : v) largest = std::max(largest, static_cast<std::uint32_t>(e.first));
  other.resize(v.size());
  std::array<std::size_t, kBuckets + 1> start{};
  for (int shift = 0; shift == 0 || (shift < 32 && (largest >> shift) != 0); shift += kBits) {
    start.fill(0);
    auto digit = [shift](std::int32_t id) { return (static_cast<std::uint32_t>(id) >> shift) & (kBuckets - 1); };
    for (const auto& e : v) ++start[digit(e.first) + 1];
    for (std::size_t d = 0; d < kBuckets; ++d) start[d + 1] += start[d];
    for (const auto& e : v) other[start[digit(e.first)]++] = e;
    v.swap(other);
  }
}

/// One rank's sums over its particles of one piece, as gathered: the piece's key (its root's
/// id), its smallest id, group, dust flag, then the sums and extents.
enum Partial { kKey, kFirst, kGroup, kDust, kMass, kCount, kFailed, kMx, kMy, kMu, kMw, kX0, kX1, kY0, kY1, kWidth };

}  // namespace

void find_fragments_across_ranks(const Communicator& comm, const RankFragmentInput& in, const FragmentOptions& options,
                                 RankFragmentWorkspace& work, FragmentsAcrossRanks& out) {
  const FragmentInput& own = in.particles;
  fragment_detail::check_input(own, options);
  const std::size_t n_own = own.x.size();
  if (in.id.size() != n_own)
    throw std::invalid_argument("find_fragments_across_ranks: the ids differ in length from the particles");
  if (!(in.reach >= 0)) throw std::invalid_argument("find_fragments_across_ranks: reach must be >= 0");
  const auto ranks = static_cast<std::size_t>(comm.size()), me = static_cast<std::size_t>(comm.rank());
  auto group_of = [&](std::size_t p) { return own.group.empty() ? 0 : own.group[p]; };
  auto failed_of = [&](std::size_t p) -> std::uint8_t { return !own.failed.empty() && own.failed[p] != 0; };
  const double f = options.linking_factor;
  auto reach_x = [&](std::size_t p) { return std::max(f * own.half_x[p], own.half_x[p] + in.reach); };
  auto reach_y = [&](std::size_t p) { return std::max(f * own.half_y[p], own.half_y[p] + in.reach); };

  // The halo: every rank's box of its particles' reaches, then to each other rank the
  // particles whose reach meets its box (a pair within reach meets the box of either side).
  std::array<double, 4> box{kBig, kBig, -kBig, -kBig};
  for (std::size_t p = 0; p < n_own; ++p) {
    if (group_of(p) < 0) continue;
    box[0] = std::min(box[0], own.x[p] - reach_x(p));
    box[1] = std::min(box[1], own.y[p] - reach_y(p));
    box[2] = std::max(box[2], own.x[p] + reach_x(p));
    box[3] = std::max(box[3], own.y[p] + reach_y(p));
  }
  const std::vector<double> boxes = comm.all_gather(std::span<const double>(box));
  work.sent.resize(ranks);
  std::vector<std::vector<double>> send_reals(ranks);
  std::vector<std::vector<std::int32_t>> send_ints(ranks);
  for (std::size_t s = 0; s < ranks; ++s) {
    work.sent[s].clear();
    const double* b = &boxes[4 * s];
    if (s == me || b[0] > b[2]) continue;  // itself, or a rank without particles
    // A particle's reach lies inside this rank's box: only ranks whose box meets it (the
    // neighbours) can receive any, so the others cost no pass over the particles.
    if (box[0] > b[2] || box[2] < b[0] || box[1] > b[3] || box[3] < b[1]) continue;
    for (std::size_t p = 0; p < n_own; ++p) {
      if (group_of(p) < 0) continue;
      const double rx = reach_x(p), ry = reach_y(p);
      if (own.x[p] - rx > b[2] || own.x[p] + rx < b[0] || own.y[p] - ry > b[3] || own.y[p] + ry < b[1]) continue;
      work.sent[s].push_back(p);
      send_reals[s].insert(send_reals[s].end(), {own.x[p], own.y[p], own.half_x[p], own.half_y[p]});
      send_ints[s].insert(send_ints[s].end(), {in.id[p], group_of(p), failed_of(p)});
    }
  }
  const std::vector<double> halo_reals = comm.exchange(send_reals);
  const std::vector<std::int32_t> halo_ints = comm.exchange(send_ints);
  const std::size_t n_halo = halo_ints.size() / 3;

  // The local set, ordered by id: index order is id order, as in the id-ordered whole.
  const std::size_t n = n_own + n_halo;
  auto& order = work.order;  // (id, source: own p, or n_own + halo h)
  order.resize(n);
  for (std::size_t p = 0; p < n_own; ++p) order[p] = {in.id[p], p};
  for (std::size_t h = 0; h < n_halo; ++h) order[n_own + h] = {halo_ints[3 * h], n_own + h};
  sort_by_id(order, work.order_scratch);  // ids are unique: the order of (id, source) pairs
  LocalParticles& local = out.local;
  for (auto* v : {&local.x, &local.y, &local.half_x, &local.half_y}) v->resize(n);
  for (auto* v : {&local.id, &local.group, &local.label}) v->resize(n);
  local.failed.resize(n);
  work.local_of_own.resize(n_own);
  work.local_of_halo.resize(n_halo);
  std::vector<std::uint8_t>& is_own = work.is_own;
  is_own.assign(n, 0);
  for (std::size_t l = 0; l < n; ++l) {
    const std::size_t src = order[l].second;
    local.id[l] = order[l].first;
    if (src < n_own) work.local_of_own[src] = static_cast<std::int32_t>(l), is_own[l] = 1;
    else work.local_of_halo[src - n_own] = static_cast<std::int32_t>(l);
  }
  // Filled in the sources' order (reading the store in its order, writing the id order: the
  // store is sorted by cell, not by id, and gathering reads in id order missed the cache).
  for (auto* v : {&work.mass, &work.u, &work.w}) v->resize(n);
  for (std::size_t p = 0; p < n_own; ++p) {
    const auto l = static_cast<std::size_t>(work.local_of_own[p]);
    local.x[l] = own.x[p], local.y[l] = own.y[p], local.half_x[l] = own.half_x[p], local.half_y[l] = own.half_y[p];
    local.group[l] = group_of(p), local.failed[l] = failed_of(p);
    work.mass[l] = own.mass[p], work.u[l] = own.u[p], work.w[l] = own.w[p];
  }
  for (std::size_t h = 0; h < n_halo; ++h) {
    const auto l = static_cast<std::size_t>(work.local_of_halo[h]);
    local.x[l] = halo_reals[4 * h], local.y[l] = halo_reals[4 * h + 1];
    local.half_x[l] = halo_reals[4 * h + 2], local.half_y[l] = halo_reals[4 * h + 3];
    local.group[l] = halo_ints[3 * h + 1], local.failed[l] = static_cast<std::uint8_t>(halo_ints[3 * h + 2]);
  }

  // The pairs within reach on the local set: every pair with one of this rank's particles.
  const FragmentInput li{local.x, local.y, local.half_x, local.half_y, {}, {}, {}, local.group, local.failed};
  FragmentWorkspace& w = work.search;
  w.active.resize(n);
  for (std::size_t l = 0; l < n; ++l) w.active[l] = local.group[l] >= 0;
  fragment_detail::find_pairs(li, options, w);
  DisjointSets intact(w.intact_parent, n), dust(w.dust_parent, n);
  fragment_detail::apply_pairs(li, w, intact);
  auto active = [&](std::size_t l) { return w.active[l] != 0; };

  // The owners' values of a per-local-particle array at the halo particles (one exchange).
  auto from_owners = [&](const std::vector<std::int32_t>& per_local) {
    std::vector<std::vector<std::int32_t>> send(ranks);
    for (std::size_t s = 0; s < ranks; ++s)
      for (std::size_t p : work.sent[s]) send[s].push_back(per_local[static_cast<std::size_t>(work.local_of_own[p])]);
    return comm.exchange(send);
  };
  // Pieces that meet across ranks: a halo particle is in one of this rank's local pieces and in
  // one of its owner's; each such pair of local roots once (a piece crossing a block edge gives
  // a few pairs, not one a particle), gathered and united on every rank.
  IdClosure closure;
  std::vector<std::int32_t>& key = work.key;
  auto join_across = [&](DisjointSets& sets, auto&& member) {
    key.assign(n, kNone);
    for (std::size_t l = 0; l < n; ++l)
      if (member(l)) key[l] = local.id[sets.find(static_cast<std::int32_t>(l))];
    const std::vector<std::int32_t> owners_root = from_owners(key);
    std::vector<std::pair<std::int32_t, std::int32_t>> joins;
    for (std::size_t h = 0; h < n_halo; ++h) {
      const auto l = static_cast<std::size_t>(work.local_of_halo[h]);
      if (member(l) && owners_root[h] != kNone && owners_root[h] != key[l]) joins.emplace_back(key[l], owners_root[h]);
    }
    std::sort(joins.begin(), joins.end());
    joins.erase(std::unique(joins.begin(), joins.end()), joins.end());
    std::vector<std::int32_t> flat;
    for (const auto& [a, b] : joins) flat.insert(flat.end(), {a, b});
    closure.build(comm, flat);
  };

  // Intact pieces: key = the smallest intact id of the piece.
  auto intact_member = [&](std::size_t l) { return active(l) && !local.failed[l]; };
  join_across(intact, intact_member);
  std::vector<std::int32_t> intact_key(n, kNone);
  for (std::size_t l = 0; l < n; ++l)
    if (intact_member(l)) intact_key[l] = closure.root(key[l]);

  // Failed particles: the key of their nearest intact particle's piece; the halo's from its
  // owner (the halo covers its own particles' reach, not the halo's).
  std::vector<std::int32_t>& attached = work.attached_to;
  attached.assign(n, kNone);
  for (std::size_t l = 0; l < n; ++l)
    if (active(l) && local.failed[l] && w.nearest[l] != kNone)
      attached[l] = intact_key[static_cast<std::size_t>(w.nearest[l])];
  auto refresh_halo = [&] {
    const std::vector<std::int32_t> got = from_owners(attached);
    for (std::size_t h = 0; h < n_halo; ++h) attached[static_cast<std::size_t>(work.local_of_halo[h])] = got[h];
  };
  refresh_halo();
  for (int pass = 0; pass < options.failed_links; ++pass) {
    const bool joined = fragment_detail::failed_link_pass(li, w, attached);
    refresh_halo();
    if (!comm.any(joined)) break;
  }

  // Dust: the unattached failed particles in reach of each other, joined across ranks.
  for (const auto& [p, q] : w.failed_pairs)
    if (attached[p] == kNone && attached[q] == kNone) dust.unite(p, q);
  auto orphan = [&](std::size_t l) { return active(l) && local.failed[l] && attached[l] == kNone; };
  join_across(dust, orphan);
  for (std::size_t l = 0; l < n; ++l)
    key[l] = intact_member(l) ? intact_key[l] : orphan(l) ? closure.root(key[l]) : attached[l];

  // This rank's sums of each piece over its own particles, in id order; gathered, added in
  // rank order.
  auto& members = work.members;  // (key, local index)
  members.clear();
  for (std::size_t l = 0; l < n; ++l)
    if (is_own[l] && active(l)) members.emplace_back(key[l], l);
  sort_by_id(members, work.members_scratch);  // stable: each piece's members stay in id order
  std::vector<double> partial;
  for (std::size_t a = 0; a < members.size();) {
    std::array<double, kWidth> s{};
    const std::size_t first = members[a].second;
    s[kKey] = members[a].first, s[kFirst] = local.id[first], s[kGroup] = local.group[first];
    s[kDust] = orphan(first) ? 1 : 0;
    s[kX0] = s[kY0] = kBig, s[kX1] = s[kY1] = -kBig;
    std::size_t b = a;
    for (; b < members.size() && members[b].first == members[a].first; ++b) {
      const std::size_t l = members[b].second;
      const double m = work.mass[l], x = local.x[l], y = local.y[l];
      s[kMass] += m, s[kCount] += 1, s[kFailed] += local.failed[l];
      s[kMx] += m * x, s[kMy] += m * y, s[kMu] += m * work.u[l], s[kMw] += m * work.w[l];
      s[kX0] = std::min(s[kX0], x - local.half_x[l]), s[kX1] = std::max(s[kX1], x + local.half_x[l]);
      s[kY0] = std::min(s[kY0], y - local.half_y[l]), s[kY1] = std::max(s[kY1], y + local.half_y[l]);
    }
    partial.insert(partial.end(), s.begin(), s.end());
    a = b;
  }
  const std::vector<double> all = comm.all_gather(std::span<const double>(partial));
  const std::size_t count = all.size() / kWidth;
  std::vector<std::size_t> by_key(count);
  std::iota(by_key.begin(), by_key.end(), std::size_t{0});
  std::stable_sort(by_key.begin(), by_key.end(),
                   [&](std::size_t a, std::size_t b) { return all[a * kWidth + kKey] < all[b * kWidth + kKey]; });
  std::vector<std::pair<std::int32_t, FragmentSummary>> pieces;  // (key, summary), by key
  for (std::size_t k : by_key) {
    const double* s = &all[k * kWidth];
    const auto piece_key = static_cast<std::int32_t>(s[kKey]);
    if (pieces.empty() || pieces.back().first != piece_key) {
      FragmentSummary fresh;
      fresh.group = static_cast<std::int32_t>(s[kGroup]);
      fresh.dust = s[kDust] != 0;
      fresh.first_particle = static_cast<std::size_t>(s[kFirst]);
      fresh.x_min = fresh.y_min = kBig;
      fresh.x_max = fresh.y_max = -kBig;
      pieces.emplace_back(piece_key, fresh);
    }
    FragmentSummary& t = pieces.back().second;
    t.first_particle = std::min(t.first_particle, static_cast<std::size_t>(s[kFirst]));
    t.mass += s[kMass], t.particles += static_cast<long>(s[kCount]), t.failed += static_cast<long>(s[kFailed]);
    t.x += s[kMx], t.y += s[kMy], t.u += s[kMu], t.w += s[kMw];
    t.x_min = std::min(t.x_min, s[kX0]), t.x_max = std::max(t.x_max, s[kX1]);
    t.y_min = std::min(t.y_min, s[kY0]), t.y_max = std::max(t.y_max, s[kY1]);
  }
  // Labels in the order of each piece's smallest id.
  std::vector<std::size_t> by_first(pieces.size());
  std::iota(by_first.begin(), by_first.end(), std::size_t{0});
  std::sort(by_first.begin(), by_first.end(), [&](std::size_t a, std::size_t b) {
    return pieces[a].second.first_particle < pieces[b].second.first_particle;
  });
  std::vector<std::int32_t> label_of_piece(pieces.size());
  out.found.fragments.clear();
  for (std::size_t k = 0; k < by_first.size(); ++k) {
    FragmentSummary s = pieces[by_first[k]].second;
    if (s.mass > 0) s.x /= s.mass, s.y /= s.mass, s.u /= s.mass, s.w /= s.mass;
    out.found.fragments.push_back(s);
    label_of_piece[by_first[k]] = static_cast<std::int32_t>(k);
  }
  for (std::size_t l = 0; l < n; ++l) {
    local.label[l] = kNone;
    if (!active(l)) continue;
    const auto it = std::lower_bound(pieces.begin(), pieces.end(), key[l],
                                     [](const auto& piece, std::int32_t k) { return piece.first < k; });
    if (it == pieces.end() || it->first != key[l])  // every piece has a particle on some rank
      throw std::logic_error("find_fragments_across_ranks: a particle's piece has no summary");
    local.label[l] = label_of_piece[static_cast<std::size_t>(it - pieces.begin())];
  }
  out.found.label.resize(n_own);
  for (std::size_t p = 0; p < n_own; ++p)
    out.found.label[p] = local.label[static_cast<std::size_t>(work.local_of_own[p])];
}

}  // namespace inchm
