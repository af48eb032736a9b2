#pragma once
/// @file gather.hpp
/// @brief The particles of every rank in one store, ordered by id, for what reads them as a
/// whole: the monitors, the snapshot writer and the separation's fragment search.
///
/// Ordered by id, the gathered store is the serial run's order wherever the serial store keeps
/// its particles in id order (no numerics.sort_interval, no splitting): sums over it then have
/// the serial bits. Its cost is the whole particle set on each receiving rank, O(N) a call: the
/// distributed searches and the parallel writer of docs/mpi.md are what would remove it.

#include <cstddef>
#include <cstdint>
#include <vector>

#include "particles/particle_store.hpp"

namespace inchm {

class Simulation;

/// Which fields a gather carries.
enum class Gathered {
  All,
  /// What the monitors (solver/monitors/) and the fragment search of the separation read:
  /// centres, domains, velocities, mass, material, id, velocity field, plastic strain, damage and
  /// body. Every other field is NaN in the gathered store, so that a reader that came to need
  /// one would show it at once.
  Pieces
};

/// A gather's store and buffers, kept by the caller from call to call (fresh ones cost 60 ms a
/// call in page faults and zero-filling on 95 000 particles, measured).
struct GatherScratch {
  ParticleStore store;  ///< the gathered particles
  std::vector<double> reals, all_reals;
  std::vector<std::int32_t> ints, all_ints;
  std::vector<std::int64_t> slot_of_id;  ///< by id - lowest_id: its place in `store`
  std::int32_t lowest_id = 0;
  std::vector<std::size_t> order;
  std::vector<int> counts;
};

/// Every rank's particles into `scratch.store`, ordered by id: on every rank (`everywhere`), or
/// on the root only (empty elsewhere). `where`, with `everywhere`, gets for each of this rank's
/// particles its index in the store.
void gather_particles(const Simulation& sim, GatherScratch& scratch, bool everywhere,
                      std::vector<std::size_t>* where = nullptr, Gathered which = Gathered::All);

/// Where this rank's share of the id order lies in the whole: rows [first_row, first_row +
/// its count) of total_rows.
struct IdRange {
  std::size_t first_row = 0, total_rows = 0;
};

/// Every particle into `scratch.store` of the rank whose share of the ids holds it (the ids 0 ..
/// largest split evenly over the ranks), ordered by id there, all fields: each rank then holds
/// one contiguous piece of the id order, O(N / R) (collective; the parallel snapshot writer).
IdRange gather_id_range(const Simulation& sim, GatherScratch& scratch);

/// For the lifetime of this object, sim.particles holds this rank's share of the id order
/// (gather_id_range; on one rank: its own particles, as they are). Sums over particles stay
/// right: each particle is on one rank.
class IdRangeParticles {
 public:
  IdRangeParticles(Simulation& sim, GatherScratch& scratch);
  ~IdRangeParticles();
  IdRangeParticles(const IdRangeParticles&) = delete;
  IdRangeParticles& operator=(const IdRangeParticles&) = delete;
  const IdRange& range() const { return range_; }

 private:
  Simulation& sim_;
  ParticleStore& own_;
  IdRange range_;
  bool swapped_ = false;
};

/// For the lifetime of this object, sim.particles holds every rank's particles (on every rank,
/// or on the root only), with the material lists to match; this rank's own come back after.
/// The field arrays' contents are exchanged, not the arrays: references that processes hold to
/// their fields stay valid. Nothing happens on one rank.
class WholeParticles {
 public:
  /// `scratch`: the caller's, kept between calls.
  WholeParticles(Simulation& sim, GatherScratch& scratch, bool everywhere, Gathered which = Gathered::All);
  ~WholeParticles();
  WholeParticles(const WholeParticles&) = delete;
  WholeParticles& operator=(const WholeParticles&) = delete;
  /// Whether this rank holds them (false on the other ranks of a root-only gather).
  bool here() const { return here_; }

 private:
  Simulation& sim_;
  ParticleStore& own_;
  bool swapped_ = false, here_ = true;
};

/// Exchange the contents of every field of two stores with the same fields.
void swap_contents(ParticleStore& a, ParticleStore& b);

}  // namespace inchm
