#pragma once
/// @file grid.hpp
/// @brief The fixed regular Eulerian grid: node coordinates and node fields.
///
/// Nodes i = 0..nx, j = 0..ny lie on [x_min, x_max] x [y_min, y_max] with spacing h; kGhost
/// extra layers on each side let a particle domain reach past the boundary without special
/// cases in the shape functions. The grid only carries what the step needs for derivatives;
/// all material state lives on the particles.
///
/// Velocity fields (contact, M6): with F > 1 fields every node array holds F layers of
/// layer_size() nodes, one per body; field f's node (i, j) is at index(i, j) + f * layer_size().
/// A particle reaches its body's layer through its stencil (locate_particles folds the layer
/// into the stencil's first row), so every stage that scatters or gathers works per field
/// unchanged.
///
/// Active nodes: node loops run over active() only, the index ranges that can hold anything
/// this step. With one field that is the whole array, always. With several, each field's range
/// covers the stencils of its particles (set_active at the start of the step, from the shape
/// cache): a small fragment's field is a few rows, not a whole layer (the EFP case has 16
/// fields, most of them small pieces). Outside the ranges every node array holds exactly what
/// a loop over all nodes would leave at a massless node (zeros; contact_front, read only where
/// a field has mass, is 0 there instead of -infinity): set_active zeroes what leaves a range.
/// Reductions over the ranges keep the thread partition of the whole array
/// (parallel_sums_active), so the results are the bits of a loop over every node.
///
/// Stored window: a grid holds the nodes of a box of the whole grid's storage columns and rows
/// (column = i + kGhost, row = j + kGhost). That is the whole grid, except on a rank of a
/// distributed run, which keeps only the window its particles' stencils reach and the margin
/// the halo sums need (set_window; stages/transfer.cpp moves it as the particles move). Node
/// indices (i, j) stay those of the whole grid everywhere: index() maps them into the window,
/// i_of() and j_of() map back, so boundary conditions that compare i with 0 or cells_x() work
/// on any window. stride(), rows(), layer_size() and node_count() describe what is stored.

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "core/communicator.hpp"
#include "grid/node_windows.hpp"

namespace inchm {

/// Node indices [begin, end).
struct NodeRange {
  std::size_t begin = 0, end = 0;
};

class Grid {
 public:
  /// Ghost layers: a particle domain may reach one cell past a side (half-width <= h), and the
  /// stencil fast path pads a 2-node stencil to 3 nodes.
  static constexpr int kGhost = 3;

  Grid() = default;
  Grid(double x_min, double y_min, double h, int cells_x, int cells_y, int fields = 1);

  double h() const { return h_; }
  int cells_x() const { return cells_x_; }
  int cells_y() const { return cells_y_; }
  double x_min() const { return x_min_; }
  double y_min() const { return y_min_; }
  double x_max() const { return x_min_ + h_ * cells_x_; }
  double y_max() const { return y_min_ + h_ * cells_y_; }

  /// Node columns and rows of the whole grid, ghosts included.
  int whole_columns() const { return cells_x_ + 1 + 2 * kGhost; }
  int whole_rows() const { return cells_y_ + 1 + 2 * kGhost; }
  /// The stored box of storage columns and rows (the whole grid unless set_window changed it).
  const NodeBox& window() const { return window_; }
  /// Store only `box` (inside the whole grid, not empty): every node array is reallocated for
  /// it and zeroed, and the whole window becomes active. Nothing is kept: node arrays are
  /// rebuilt from the particles every step, so a window is moved only between steps or before
  /// the step's first scatter.
  void set_window(const NodeBox& box);
  /// Stored node columns and rows (one layer).
  int stride() const { return window_.c1 - window_.c0 + 1; }
  int rows() const { return window_.r1 - window_.r0 + 1; }
  /// index(i, j) = (i + column_offset()) + (j + row_offset()) * stride().
  int column_offset() const { return column_offset_; }
  int row_offset() const { return row_offset_; }
  std::size_t layer_size() const { return static_cast<std::size_t>(stride()) * rows(); }
  /// Velocity fields (1 without contact).
  int fields() const { return fields_; }
  /// Make it `fields` velocity fields (contact, separation: while the processes are built),
  /// reallocating every node array for the window, zeroed.
  void set_fields(int fields);
  /// Nodes in every node array: all layers.
  std::size_t node_count() const { return layer_size() * static_cast<std::size_t>(fields_); }
  /// The node ranges node loops visit this step, sorted, disjoint, at most one per field.
  const std::vector<NodeRange>& active() const { return active_; }
  /// Make `ranges` (sorted, disjoint) the active nodes, zeroing every node array where a node
  /// leaves them (copied into storage the grid keeps: no allocation once it has the size).
  void set_active(std::span<const NodeRange> ranges);
  /// The most velocity fields a grid may have (the separation's max_fields limit).
  static constexpr int kMaxFields = 64;
  /// The ranks whose particles share this grid (core/communicator.hpp). A distributed run
  /// keeps its window of the grid on every rank and completes the node values of every
  /// particle-to-node scatter over the ranks on the nodes this rank needs (stages/parallel.hpp,
  /// `windows`); a grid of one rank (the default) does nothing more.
  const Communicator& communicator() const { return comm_; }
  void set_communicator(const Communicator& comm) { comm_ = comm; }
  /// Whether this rank counts node `index` in node totals (ledger terms of node work): always on
  /// one rank; across ranks, once per node (grid/node_windows.hpp).
  bool books(std::size_t index) const { return !comm_.distributed() || windows.books(index); }
  /// A distributed run's node windows, set by locate_particles every step.
  NodeWindows windows;

  /// Storage index of node (i, j) of the whole grid (i in [-kGhost, cells_x + kGhost]), which
  /// must lie in the window.
  std::size_t index(int i, int j) const {
    return static_cast<std::size_t>(i + column_offset_) + static_cast<std::size_t>(j + row_offset_) * stride();
  }
  double node_x(int i) const { return x_min_ + h_ * i; }
  double node_y(int j) const { return y_min_ + h_ * j; }
  /// Logical index (i, j) of a storage index.
  int i_of(std::size_t n) const { return static_cast<int>(in_layer(n) % stride()) - column_offset_; }
  int j_of(std::size_t n) const { return static_cast<int>(in_layer(n) / stride()) - row_offset_; }
  /// The index within its layer.
  std::size_t in_layer(std::size_t n) const { return fields_ == 1 ? n : n % layer_size(); }

  // Node fields, one array each (structure of arrays), all node_count() long.
  std::vector<double> mass;        ///< m_i [g]
  std::vector<double> velocity_x;  ///< v_i at time n from particle momentum [cm/us]
  std::vector<double> velocity_y;
  std::vector<double> force_x;  ///< internal force f_i [g cm/us^2]
  std::vector<double> force_y;
  std::vector<double> half_x;  ///< v_i at n+1/2 after boundary conditions [cm/us]
  std::vector<double> half_y;
  std::vector<double> delta_x;  ///< v_i^{n+1} - v_i^n after boundary conditions [cm/us]
  std::vector<double> delta_y;
  std::vector<std::uint8_t> held;  ///< components advance_nodes held this step (bit 0: x, bit 1: y)
  // Contact only (fields() > 1), empty otherwise:
  std::vector<double> mass_gradient_x;  ///< sum_p m_p dS_ip/dx per field: the body's interface normal [g/cm]
  std::vector<double> mass_gradient_y;
  std::vector<double> contact_heat;  ///< specific energy the contact gives the particles at this node [cm^2/us^2]
  std::vector<double>
      contact_normal_x;  ///< per node (one layer): the heaviest body's unit outward normal, 0 off contact
  std::vector<double> contact_normal_y;
  std::vector<std::int32_t> contact_ref;  ///< per node (one layer): the field whose normal that is
  std::vector<double> contact_mass;       ///< per node (one layer): mass of the touching bodies, 0 where none touch [g]
  std::vector<std::uint64_t> contact_touching;  ///< per node (one layer): bit f set when body f took part
  std::vector<double>
      contact_front;  ///< per field: max over its particles at the node of the domain's reach along its normal [cm]

 private:
  double x_min_ = 0, y_min_ = 0, h_ = 1;
  int cells_x_ = 0, cells_y_ = 0;
  int fields_ = 1;
  NodeBox window_;
  int column_offset_ = kGhost, row_offset_ = kGhost;
  std::vector<NodeRange> active_;  ///< initially the whole array
  void allocate();
  Communicator comm_;
};

}  // namespace inchm
