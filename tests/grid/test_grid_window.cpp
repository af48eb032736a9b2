// A grid that stores a window of itself (grid.hpp): node indices of the whole grid map into the
// window and back, the layout follows the window, and changing fields keeps it.
#include <gtest/gtest.h>

#include <stdexcept>

#include "grid/grid.hpp"

namespace inchm {
namespace {

TEST(GridWindow, TheWholeGridIsStoredUntilAWindowIsSet) {
  const Grid g(0.0, 0.0, 0.5, 10, 6);
  EXPECT_EQ(g.stride(), g.whole_columns());
  EXPECT_EQ(g.rows(), g.whole_rows());
  EXPECT_EQ(g.index(-Grid::kGhost, -Grid::kGhost), 0u);
  EXPECT_EQ(g.index(0, 0), static_cast<std::size_t>(Grid::kGhost + Grid::kGhost * g.whole_columns()));
  EXPECT_EQ(g.node_count(), static_cast<std::size_t>(g.whole_columns() * g.whole_rows()));
}

TEST(GridWindow, NodeIndicesOfTheWholeGridMapIntoTheWindowAndBack) {
  Grid g(0.0, 0.0, 0.5, 10, 6, 2);
  const NodeBox box{4, 9, 2, 5};  // storage columns 4..9 (i = 1..6), rows 2..5 (j = -1..2)
  g.set_window(box);
  EXPECT_EQ(g.stride(), 6);
  EXPECT_EQ(g.rows(), 4);
  EXPECT_EQ(g.node_count(), 2u * 6u * 4u);
  EXPECT_EQ(g.mass.size(), g.node_count());
  EXPECT_EQ(g.contact_mass.size(), g.layer_size());
  EXPECT_EQ(g.index(1, -1), 0u);  // the window's first node
  for (int j = -1; j <= 2; ++j)
    for (int i = 1; i <= 6; ++i) {
      const std::size_t n = g.index(i, j);
      EXPECT_EQ(g.i_of(n), i);
      EXPECT_EQ(g.j_of(n), j);
      EXPECT_EQ(g.i_of(n + g.layer_size()), i);  // the second field's layer
      EXPECT_EQ(g.j_of(n + g.layer_size()), j);
    }
  ASSERT_EQ(g.active().size(), 1u);
  EXPECT_EQ(g.active()[0].end, g.node_count());
  // More fields keep the window.
  g.set_fields(3);
  EXPECT_EQ(g.window().c0, box.c0);
  EXPECT_EQ(g.node_count(), 3u * 6u * 4u);
  EXPECT_EQ(g.index(6, 2), 5u + 3u * 6u);
}

TEST(GridWindow, AWindowOutsideTheGridIsRefused) {
  Grid g(0.0, 0.0, 1.0, 4, 4);
  EXPECT_THROW(g.set_window(NodeBox{}), std::logic_error);  // empty
  EXPECT_THROW(g.set_window(NodeBox{0, g.whole_columns(), 0, 1}), std::logic_error);
  EXPECT_THROW(g.set_window(NodeBox{-1, 2, 0, 1}), std::logic_error);
}

}  // namespace
}  // namespace inchm
