#pragma once
/// @file fragments_across_ranks.hpp
/// @brief The fragment search of fragments.hpp over particles spread over the ranks of a
/// distributed run (docs/mpi.md), without gathering them: the pieces, their labels and dust
/// flags are those find_fragments gives on every rank's particles ordered by id.
///
/// How (every relation of the linking rule is between two particles within reach):
/// - Halo: every rank sends the others those of its particles whose reach (the scaled domain,
///   widened to `reach` beyond the domain) meets the bounding box of the other rank's reaches.
///   Each rank then holds every particle within reach of its own: its local set, own and halo,
///   ordered by id, so ties go to the smaller id as in the search over the id-ordered whole.
/// - Intact links: a union-find over the local set (roots: the smallest id); the pieces that
///   meet across ranks are joined through the particles held by two ranks: each halo particle's
///   owner sends its local root, each distinct pair (this rank's local root, the owner's) is
///   gathered (a piece crossing a block edge gives a few, not one a particle) and united on every
///   rank (roots: the smallest id again, so a piece's root is its smallest intact id, whatever the
///   rank count).
/// - Failed particles: each rank attaches its own (the halo covers their reach) to the piece of
///   the nearest intact particle; the failed-link passes run on the local set with the halo's
///   attachments taken from their owners after every pass (one exchange a pass).
/// - Dust: as the intact links, over the unattached failed particles.
/// - Summaries: each rank sums its own particles of each piece (in id order), the partial sums
///   are gathered and added in rank order; the labels follow each piece's smallest id.
/// Every rank then has every fragment's summary, and a label for each particle of its local set.
///
/// Cost a search: the halo (particles within reach of a block edge) sent to the neighbours, and
/// its roots and attachments once each and once a failed-link pass; the pairs of local roots
/// and the partial sums of the pieces gathered to every rank (O(pieces crossing block edges) +
/// O(pieces x ranks)); no rank holds another's bulk.
/// The summaries' sums run in another order than the serial search's (round-off).

#include <cstdint>
#include <span>
#include <utility>
#include <vector>

#include "fracture/fragments.hpp"

namespace inchm {

class Communicator;

/// This rank's particles for a search across ranks.
struct RankFragmentInput {
  FragmentInput particles;           ///< this rank's particles
  std::span<const std::int32_t> id;  ///< their ids, unique over the ranks
  /// The halo also holds the particles within this distance beyond their domains of one of
  /// this rank's (the caller's own relations, e.g. sharing a grid node) [cm], >= 0.
  double reach = 0;
};

/// A rank's own and halo particles, ordered by id, with their fragment labels.
struct LocalParticles {
  std::vector<double> x, y, half_x, half_y;
  std::vector<std::int32_t> id, group, label;  ///< label: the fragment (-1: group < 0)
  std::vector<std::uint8_t> failed;
  std::size_t size() const { return x.size(); }
};

/// The result of a search across ranks.
struct FragmentsAcrossRanks {
  /// label: per particle of this rank (the input's order); fragments: every fragment of every
  /// rank, the same on every rank, in label order (first_particle: its smallest id).
  Fragments found;
  LocalParticles local;  ///< own and halo particles, with labels
};

/// The search's working arrays, kept between searches.
struct RankFragmentWorkspace {
  FragmentWorkspace search;
  std::vector<std::vector<std::size_t>> sent;  ///< per rank: this rank's particles sent to its halo
  std::vector<std::int32_t> local_of_own, local_of_halo, key, attached_to;
  std::vector<std::uint8_t> is_own;  ///< per local particle
  std::vector<double> mass, u, w;    ///< per local particle (own ones only set)
  std::vector<std::pair<std::int32_t, std::size_t>> order, order_scratch, members, members_scratch;
};

/// The fragments of every rank's particles (collective: every rank calls it). On one rank: the
/// search of find_fragments over the particles ordered by id. Throws std::invalid_argument as
/// find_fragments does, or when the ids' length differs.
void find_fragments_across_ranks(const Communicator& comm, const RankFragmentInput& in, const FragmentOptions& options,
                                 RankFragmentWorkspace& work, FragmentsAcrossRanks& out);

}  // namespace inchm
