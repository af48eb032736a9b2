// The fragment search across ranks (solver/fracture/fragments_across_ranks.hpp) on one rank: the
// pieces, labels and summaries of find_fragments over the particles ordered by id, whatever
// order the store holds them in (the multi-rank search is checked against serial runs in
// verification/mpi/test_mpi.py).
#include <gtest/gtest.h>

#include <algorithm>
#include <numeric>
#include <random>
#include <stdexcept>

#include "core/communicator.hpp"
#include "fracture/fragments_across_ranks.hpp"

namespace inchm {
namespace {

/// A perturbed lattice of two groups with a failed band three particles wide (joined to its sides
/// through failed links), a diagonal crack, and loose failed clusters (dust).
struct Cracked {
  std::vector<double> x, y, hx, hy, u, w, mass;
  std::vector<std::int32_t> group, id;
  std::vector<std::uint8_t> failed;

  Cracked() {
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> jitter(-0.04, 0.04);
    const double s = 0.1;
    for (int i = 0; i < 24; ++i)
      for (int j = 0; j < 14; ++j) {
        const bool band = i >= 8 && i <= 10, diagonal = i > 14 && i - 14 == j / 2;
        add((i + 0.5 + jitter(rng)) * s, (j + 0.5 + jitter(rng)) * s, s / 2 * (1 + jitter(rng)),
            s / 2 * (1 + jitter(rng)), 1.0 + 0.01 * i, 0.1 * i - 0.05 * j, j < 7 ? 0 : 1, band || diagonal);
      }
    for (int k = 0; k < 12; ++k)  // loose failed particles beyond the lattice: dust
      add(3.0 + 0.09 * (k % 4), 0.2 + 0.3 * (k / 4), 0.05, 0.05, 0.5, 1.0, k % 2, true);
    add(5.0, 5.0, 0.05, 0.05, 1.0, 0.0, -1, false);  // left out (group < 0)
  }
  void add(double px, double py, double phx, double phy, double m, double vx, std::int32_t g, bool f) {
    x.push_back(px), y.push_back(py), hx.push_back(phx), hy.push_back(phy);
    u.push_back(vx), w.push_back(-vx), mass.push_back(m), group.push_back(g), failed.push_back(f ? 1 : 0);
  }
  FragmentInput input() const { return {x, y, hx, hy, u, w, mass, group, failed}; }
  /// The same particles in the order `order` (new index k holds old order[k]).
  Cracked permuted(const std::vector<std::size_t>& order) const {
    Cracked c = *this;
    auto take = [&](auto& dst, const auto& src) {
      for (std::size_t k = 0; k < order.size(); ++k) dst[k] = src[order[k]];
    };
    take(c.x, x), take(c.y, y), take(c.hx, hx), take(c.hy, hy), take(c.u, u), take(c.w, w), take(c.mass, mass);
    take(c.group, group), take(c.id, id), take(c.failed, failed);
    return c;
  }
};

TEST(FragmentsAcrossRanks, OneRankIsTheSearchOverTheIdOrder) {
  Cracked by_id;
  by_id.id.resize(by_id.x.size());
  std::iota(by_id.id.begin(), by_id.id.end(), 0);
  FragmentOptions options;
  options.failed_links = 4;
  const Fragments expected = find_fragments(by_id.input(), options);
  ASSERT_GT(expected.fragments.size(), 4u);
  ASSERT_TRUE(std::any_of(expected.fragments.begin(), expected.fragments.end(), [](auto& f) { return f.dust; }));

  std::vector<std::size_t> order(by_id.x.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::shuffle(order.begin(), order.end(), std::mt19937(3));
  const Cracked shuffled = by_id.permuted(order);
  RankFragmentWorkspace work;
  FragmentsAcrossRanks got;
  for (int repeat = 0; repeat < 2; ++repeat) {  // the kept workspace gives the same result
    find_fragments_across_ranks(Communicator{}, {shuffled.input(), shuffled.id, 0.2}, options, work, got);
    ASSERT_EQ(got.found.fragments.size(), expected.fragments.size());
    for (std::size_t k = 0; k < order.size(); ++k)
      EXPECT_EQ(got.found.label[k], expected.label[order[k]]) << "particle id " << order[k];
    for (std::size_t f = 0; f < expected.fragments.size(); ++f) {
      const auto &a = got.found.fragments[f], &b = expected.fragments[f];
      EXPECT_EQ(a.group, b.group);
      EXPECT_EQ(a.dust, b.dust);
      EXPECT_EQ(a.particles, b.particles);
      EXPECT_EQ(a.failed, b.failed);
      EXPECT_EQ(a.first_particle, b.first_particle);  // in the id order, the smallest id
      // The sums run in id order in both: the same bits.
      EXPECT_EQ(a.mass, b.mass);
      EXPECT_EQ(a.x, b.x);
      EXPECT_EQ(a.y, b.y);
      EXPECT_EQ(a.u, b.u);
      EXPECT_EQ(a.w, b.w);
      EXPECT_EQ(a.x_min, b.x_min);
      EXPECT_EQ(a.y_max, b.y_max);
    }
    // The local set of one rank is its own particles, ordered by id, with their labels.
    ASSERT_EQ(got.local.size(), by_id.x.size());
    for (std::size_t l = 0; l < got.local.size(); ++l) {
      EXPECT_EQ(got.local.id[l], static_cast<std::int32_t>(l));
      EXPECT_EQ(got.local.label[l], expected.label[l]);
    }
  }
}

TEST(FragmentsAcrossRanks, RefusesIdsOfAnotherLength) {
  Cracked c;
  c.id.assign(3, 0);
  RankFragmentWorkspace work;
  FragmentsAcrossRanks got;
  EXPECT_THROW(find_fragments_across_ranks(Communicator{}, {c.input(), c.id, 0.0}, {}, work, got),
               std::invalid_argument);
}

}  // namespace
}  // namespace inchm
