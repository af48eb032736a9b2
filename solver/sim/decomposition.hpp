#pragma once
/// @file decomposition.hpp
/// @brief Rectilinear blocks of cells over the ranks of a distributed run (docs/mpi.md): which
/// rank owns a particle, moving particles to their owner, and moving the block boundaries so
/// that every rank holds about as many particles.
///
/// px x py blocks: cuts at cell columns along x and at cell rows along y (a tensor partition),
/// rank = bx + px by. A particle belongs to the block of its centre's cell (clamped to the grid:
/// a particle past a side, leaving through an outflow, stays with the edge block).
///
/// The grid follows: each rank stores the window of nodes its particles reach and a halo margin
/// (Grid::window, moved by locate_particles), and node sums are completed over the ranks after
/// each scatter by a halo exchange (grid/node_windows.hpp).

#include <functional>
#include <vector>

namespace inchm {

class Simulation;

struct Decomposition {
  int px = 1, py = 1;
  std::vector<int> x_cuts{0, 1}, y_cuts{0, 1};  ///< px + 1 and py + 1 cell indices, 0 .. cells
  /// The owning rank of a particle at (x, y).
  int owner(const Simulation& sim, double x, double y) const;
  /// The most particles a rank holds over their mean (1: perfect balance), from `counts`.
  static double imbalance(const std::vector<long>& counts);
};

/// Blocks for `ranks` ranks whose cuts split the particle count per cell column and per cell row
/// evenly, with px x py = ranks chosen so that blocks are closest to square. The counts are
/// summed over sim.comm() (one rank before spread_over: every rank holds every particle).
Decomposition balanced_blocks(const Simulation& sim, int ranks);

/// visit(x, y) for the positions of particles not yet stored.
using PositionWalk = std::function<void(const std::function<void(double x, double y)>& visit)>;

/// The same for particles not yet stored, at the positions `each_position` visits, on every
/// rank alike: those the scene's bodies will seed (for_each_seed) or a dump's
/// (io::for_each_position). A distributed run seeds and reads by block: every rank sees every
/// position and stores its block's particles only.
Decomposition blocks_for_positions(const Simulation& sim, int ranks, const PositionWalk& each_position);

/// Keep only the particles `blocks` gives `rank` (every rank held all of them: seeding,
/// restore), in their order.
void keep_own_particles(Simulation& sim, const Decomposition& blocks, int rank);

/// Send every particle whose owner under `blocks` is another rank there (all fields travel);
/// the arrivals are appended in rank order. Returns the particles this rank sent.
long migrate_particles(Simulation& sim, const Decomposition& blocks);

/// Particle count of every rank (rank order).
std::vector<long> particle_counts(const Simulation& sim);

}  // namespace inchm
