// The boxes of node_windows.hpp and the one-rank behaviour of the halo bookkeeping: the MPI
// exchange itself is checked against serial runs by verification/mpi (mpirun).
#include <gtest/gtest.h>

#include <vector>

#include "core/communicator.hpp"
#include "grid/node_windows.hpp"

namespace inchm {
namespace {

TEST(NodeBox, MeetJoinAndGrowAsBoxesDo) {
  const NodeBox a{2, 5, 1, 3}, b{4, 9, 3, 7};
  const NodeBox m = a.meet(b);
  EXPECT_EQ(m.c0, 4);
  EXPECT_EQ(m.c1, 5);
  EXPECT_EQ(m.r0, 3);
  EXPECT_EQ(m.r1, 3);
  EXPECT_EQ(m.size(), 2);
  EXPECT_TRUE(a.meet(NodeBox{6, 8, 0, 9}).empty());
  const NodeBox j = a.join(b);
  EXPECT_EQ(j.size(), 8 * 7);
  EXPECT_EQ(NodeBox{}.join(a).size(), a.size());  // an empty box joins as nothing
  const NodeBox g = a.grown(2, 7, 4);             // clipped to columns 0..6, rows 0..3
  EXPECT_EQ(g.c0, 0);
  EXPECT_EQ(g.c1, 6);
  EXPECT_EQ(g.r0, 0);
  EXPECT_EQ(g.r1, 3);
  EXPECT_TRUE(NodeBox{}.grown(2, 7, 4).empty());
  EXPECT_TRUE(a.holds(5, 3) && !a.holds(6, 3) && !a.holds(5, 4));
}

TEST(NodeWindows, OneRankBooksWhatItsParticlesReachAndKeepsItsSums) {
  const Communicator one;  // one rank: the gathers are the identity
  NodeWindows w;
  const std::vector<NodeBox> touched{{1, 2, 1, 2}, {3, 3, 0, 0}};  // two fields
  w.update(one, touched, 5, 4, NodeBox{0, 4, 0, 3});               // the whole grid stored
  ASSERT_TRUE(w.ready());
  EXPECT_EQ(w.reach(0).c0, 1);
  EXPECT_EQ(w.reach(0).c1, 3);
  EXPECT_EQ(w.need(0).c1, 4);  // grown by kMargin, clipped
  const std::size_t layer = 5 * 4;
  EXPECT_TRUE(w.books(1 * 5 + 1));          // column 1, row 1
  EXPECT_TRUE(w.books(layer + 0 * 5 + 3));  // the second layer, column 3, row 0
  EXPECT_FALSE(w.books(3 * 5 + 0));         // column 0, row 3: nobody reaches it
  // Completing the sums with no other rank changes nothing.
  std::vector<double> a(2 * layer), b(2 * layer);
  for (std::size_t k = 0; k < a.size(); ++k) a[k] = 0.5 * static_cast<double>(k), b[k] = -1.0 * static_cast<double>(k);
  const auto a0 = a, b0 = b;
  double* targets[2] = {a.data(), b.data()};
  std::vector<double> buffer;
  w.combine(one, targets, 2, false, buffer);
  EXPECT_EQ(a, a0);
  EXPECT_EQ(b, b0);
  w.combine(one, targets, 1, true, buffer);
  EXPECT_EQ(a, a0);
}

}  // namespace
}  // namespace inchm
