#pragma once
/// @file fragment_pairs.hpp
/// @brief The parts of the fragment search (fragments.hpp) that the search over one store and
/// the search across ranks (fragments_across_ranks.hpp) share: the pairs within reach, the
/// union-find, the attachment of failed particles and the failed-link passes. Internal to
/// solver/fracture/.

#include <cstdint>
#include <span>
#include <utility>
#include <vector>

#include "fracture/fragments.hpp"

namespace inchm::fragment_detail {

inline constexpr std::int32_t kNone = -1;

/// Union-find over particle indices; the root of a set is always its smallest index, so the
/// sets and their roots depend on the links only, not on the order they were found in.
class DisjointSets {
 public:
  /// Over the storage `parent` (resized to n; a workspace's, reused between searches).
  DisjointSets(std::vector<std::int32_t>& parent, std::size_t n) : parent_(parent) {
    parent_.resize(n);
    for (std::size_t p = 0; p < n; ++p) parent_[p] = static_cast<std::int32_t>(p);
  }
  std::int32_t find(std::int32_t p) {
    while (parent_[p] != p) {
      parent_[p] = parent_[parent_[p]];  // path halving
      p = parent_[p];
    }
    return p;
  }
  void unite(std::int32_t a, std::int32_t b) {
    a = find(a);
    b = find(b);
    if (a == b) return;
    if (a < b) parent_[b] = a;
    else parent_[a] = b;
  }

 private:
  std::vector<std::int32_t>& parent_;
};

/// Throws std::invalid_argument when the arrays differ in length or the options are out of
/// range (fragments.hpp).
void check_input(const FragmentInput& in, const FragmentOptions& options);

/// The pairs within reach among the particles flagged in work.active (sized to the input), each
/// once, into the threads' lists work.found: links of intact face neighbours, (failed, intact)
/// attachments, failed pairs. Reads x, y, half_x, half_y, group and failed of `in` only.
void find_pairs(const FragmentInput& in, const FragmentOptions& options, FragmentWorkspace& work);

/// What the threads found, applied in thread order: links united in `intact`, each failed
/// particle's nearest intact one in reach (centre distance, ties to the smaller index) into
/// work.nearest (kNone: none), failed pairs into work.failed_pairs.
void apply_pairs(const FragmentInput& in, FragmentWorkspace& work, DisjointSets& intact);

/// One failed-link pass (FragmentOptions::failed_links; Jacobi): every failed particle whose
/// `attached_to` is kNone and that has an attached failed neighbour in work.failed_pairs takes
/// the value of the nearest such neighbour (ties to the smaller index). Whether any did.
bool failed_link_pass(const FragmentInput& in, FragmentWorkspace& work, std::vector<std::int32_t>& attached_to);

}  // namespace inchm::fragment_detail
