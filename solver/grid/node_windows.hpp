#pragma once
/// @file node_windows.hpp
/// @brief Which nodes each rank of a distributed run reaches, and the halo sums over them
/// (docs/mpi.md, "Node sums").
///
/// Every rank stores only a window of the grid (Grid::window, set by locate_particles to cover
/// its need box below). Boxes here are in the whole grid's storage coordinates, the same on
/// every rank; the node arrays passed in are this rank's window. After
/// locate_particles each rank knows, for every rank q and field f, the box of columns and rows
/// its particles' stencils cover (`touched(q, f)`), and the box over all fields (`reach(q)`).
/// A rank needs correct node values on `need(q)`: its reach grown by kMargin nodes (a node-only
/// stage may read a node's neighbours). A scatter's sums are then completed by exchanging only
/// the overlaps: rank q sends its partial sums on touched(q, f) ∩ need(r) to every rank r, and
/// each rank adds, on its need window, the partials of every rank that touched the node, in
/// rank order (the same bits on every rank that holds the node). Outside its need window a
/// rank's node values are its own partial sums: its particles never read them.
///
/// Node totals (boundary work, contact work, ...) count every node once: on the lowest rank
/// whose reach holds it (`books`), where its value is complete.

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

namespace inchm {

class Communicator;

/// A box of node columns c0..c1 and rows r0..r1 (storage coordinates within one layer:
/// column = i + kGhost, row = j + kGhost), inclusive; empty when c0 > c1 or r0 > r1.
struct NodeBox {
  int c0 = 1, c1 = 0, r0 = 1, r1 = 0;
  bool empty() const { return c0 > c1 || r0 > r1; }
  bool holds(int c, int r) const { return c >= c0 && c <= c1 && r >= r0 && r <= r1; }
  long size() const { return empty() ? 0 : static_cast<long>(c1 - c0 + 1) * (r1 - r0 + 1); }
  NodeBox meet(const NodeBox& o) const;
  /// Grown by m nodes on each side, clipped to columns [0, columns) and rows [0, rows).
  NodeBox grown(int m, int columns, int rows) const;
  /// The smallest box holding both.
  NodeBox join(const NodeBox& o) const;
};

class NodeWindows {
 public:
  /// Nodes a rank needs beyond its particles' stencils: two rings (a node stage reads at most
  /// its neighbours; the second is a margin).
  static constexpr int kMargin = 2;

  /// Set this rank's touched boxes (one per field) and learn every rank's (collective).
  /// `columns` x `rows`: the whole grid's layer; `window`: the box this rank's node arrays store
  /// (it must hold this rank's need box).
  void update(const Communicator& comm, std::span<const NodeBox> mine, int columns, int rows, const NodeBox& window);
  bool ready() const { return ranks_ > 0; }
  const NodeBox& touched(int rank, int field) const {
    return touched_[static_cast<std::size_t>(rank) * static_cast<std::size_t>(fields_) +
                    static_cast<std::size_t>(field)];
  }
  const NodeBox& reach(int rank) const { return reach_[static_cast<std::size_t>(rank)]; }
  const NodeBox& need(int rank) const { return need_[static_cast<std::size_t>(rank)]; }
  /// Whether this rank counts node `index` (any layer of its window) in node totals.
  bool books(std::size_t index) const;
  /// The nodes of `field` inside this rank's need box that some rank's particles reach: where
  /// this rank's node values may be nonzero after a scatter.
  NodeBox reached(int field) const;

  /// Complete the sums (or maxima, `maximum`) of `count` node arrays of the grid over the ranks,
  /// on this rank's need window (collective). Every array holds one layer per field. Maxima are
  /// written only where some rank reached the node (elsewhere the array keeps its value).
  /// `buffer`: scratch.
  void combine(const Communicator& comm, double* const* targets, int count, bool maximum,
               std::vector<double>& buffer) const;

 private:
  int ranks_ = 0, rank_ = 0, fields_ = 1, columns_ = 0, rows_ = 0;
  NodeBox window_;
  std::vector<NodeBox> touched_, reach_, need_;
  // combine's scratch, kept between calls: the sums, and per field the box of nodes to complete.
  mutable std::vector<double> result_;
  mutable std::vector<NodeBox> others_;
  mutable std::vector<std::size_t> start_;
};

}  // namespace inchm
