#pragma once
/// @file fragments.hpp
/// @brief Fragments: the connected pieces of material, found from the particles' domains (a
/// pure function over particle arrays, O(N) by cell binning, deterministic). Used by the EFP
/// monitor (solver/monitors/efp.hpp) and meant also for the solver (e.g. one velocity field
/// per fragment).
///
/// Linking rule (and why):
/// - Particles link only within one group (the caller passes the material, or the velocity
///   field); a particle of group < 0 takes part in nothing (label -1).
/// - Two INTACT particles p, q link when they are face neighbours within reach:
///     * within reach: their domain rectangles, each scaled about its centre by
///       `linking_factor` (> 1), overlap with a positive area (the factor bridges the small
///       gaps that deformed GIMP domains leave between neighbours; at 1 the domains of an
///       undeformed lattice only touch, and round-off would decide), and
///     * face neighbours: on one axis their UNSCALED domains overlap by more than
///       `face_share` x the narrower of the two domain widths on that axis (they share a
///       stretch of face, not just a corner).
///   Why the face condition (the staircase problem): across a diagonal crack (failed particles
///   on a staircase), intact particles of the two sides are diagonal neighbours whose domains
///   touch only at a corner; scaled by 1.25 those corners overlap with a positive area
///   (0.25 s x 0.25 s at spacing s), so overlap alone would link the two sides through every
///   step of the staircase. Face neighbours in a lattice share a whole face (overlap = width);
///   diagonal ones share nothing (overlap 0; < 0.2 width on a lattice perturbed by 10 % of
///   the spacing); in a sheared lattice a particle still shares >= half its width with one
///   neighbour of the next row, so intact material is never cut by the rule. Default 0.25.
/// - FAILED particles (failed[p] != 0; callers pass damage >= 1) never link two intact
///   particles: a failed particle joins the fragment of the nearest (centre distance) intact
///   particle of its group whose scaled domain overlaps its own with a positive area (no face
///   condition: it only decides where the failed particle belongs); ties go to the smallest
///   particle index. A spall plane (a layer of failed particles between two intact layers) so
///   gives two fragments even while the failed particles' domains touch both sides; one
///   failed particle thick separates them while linking_factor < 2 (at spacing s the intact
///   rows are 2 s apart and their scaled domains reach linking_factor s / 2 each).
/// - Failed particles with no intact particle in reach link among themselves (scaled domains
///   overlapping with a positive area) and form DUST fragments (dust = true). Reach is direct
///   only: the middle particles of a failed layer three or more particles thick are dust, not
///   part of the fragments on either side.
///
/// Labels are dense, 0..K-1, ordered by each fragment's smallest particle index; summation
/// runs in particle order, so the result depends on the input only (not on threads).
///
/// Cost: bins of the mean scaled domain size, each particle entered in the bins its scaled
/// domain covers (about 4), pairs tested once per bin (the bin holding the lower-left corner
/// of their overlap), union-find with path halving: O(N) for domains of comparable size (the
/// solver caps domain half-widths), plus O(N) memory (a few ints per particle).
///
/// Axisymmetric geometry: mass is the whole torus, so x is the axial centre of mass and y the
/// mass-weighted mean radius (not a centre of mass in 3D, which lies on the axis); likewise w.

#include <cstddef>
#include <cstdint>
#include <span>
#include <utility>
#include <vector>

namespace inchm {

struct ParticleStore;

/// The particle arrays a fragment search reads; all of one length N (empty optional spans).
struct FragmentInput {
  std::span<const double> x, y;            ///< centres [cm]
  std::span<const double> half_x, half_y;  ///< domain half-widths [cm]
  std::span<const double> u, w;            ///< velocities [cm/us] (for the summaries)
  std::span<const double> mass;            ///< [g]
  std::span<const std::int32_t> group;     ///< links only within a group; < 0: left out; empty: all 0
  std::span<const std::uint8_t> failed;    ///< != 0: failed; empty: none failed
};

struct FragmentOptions {
  double linking_factor = 1.25;  ///< domains scaled about their centres by this [1], > 1
  double face_share = 0.25;      ///< intact neighbours share more than this of the narrower face [1], in [0, 1)
  /// Failed particles out of direct reach of an intact one may still join a piece through up to
  /// this many failed neighbours in reach (each takes the piece of its nearest already-attached
  /// failed neighbour, one layer per pass, ties to the smaller index): the inside of a failed
  /// zone several particles thick then splits between its two sides instead of forming one dust
  /// piece that bridges them. 0 (the monitors): direct reach only.
  int failed_links = 0;
};

/// One fragment's totals.
struct FragmentSummary {
  std::int32_t group = 0;          ///< the group (material or velocity field) of its particles
  double mass = 0;                 ///< [g]
  long particles = 0;              ///< particle count
  long failed = 0;                 ///< of which failed
  double x = 0, y = 0;             ///< centre of mass [cm]
  double u = 0, w = 0;             ///< momentum / mass [cm/us]
  double x_min = 0, x_max = 0;     ///< extent of its particles' (unscaled) domains [cm]
  double y_min = 0, y_max = 0;     ///< [cm]
  bool dust = false;               ///< failed particles only, none with an intact particle in reach
  std::size_t first_particle = 0;  ///< its smallest particle index (the labels' order)
};

struct Fragments {
  std::vector<std::int32_t> label;         ///< per particle: its fragment, 0..K-1 (-1: group < 0)
  std::vector<FragmentSummary> fragments;  ///< per fragment, in label order
};

/// The connected components of the particles under the linking rule above. Throws
/// std::invalid_argument when the arrays differ in length or the options are out of range.
Fragments find_fragments(const FragmentInput& in, const FragmentOptions& options = {});

/// The search's working arrays, kept between searches so that a search inside the time step
/// allocates nothing once they have grown to the run's size (tests/sim/test_no_allocation.cpp).
struct FragmentWorkspace {
  std::vector<std::uint8_t> active;
  std::vector<std::int32_t> intact_parent, dust_parent, nearest, via, label_of_root;
  std::vector<double> nearest_d2, via_d2;
  std::vector<std::pair<std::int32_t, std::int32_t>> failed_pairs;
  std::vector<std::size_t> bin_start, bin_fill;
  std::vector<std::int32_t> bin_members;
  /// What one thread found over its bins: links, (failed, intact) attachments, failed pairs.
  struct alignas(64) Found {  // one cache line each: the threads append to their own
    std::vector<std::pair<std::int32_t, std::int32_t>> links, attach, failed;
  };
  std::vector<Found> found;
};

/// find_fragments into `out` (overwritten), with the working arrays of `work`: the same result.
void find_fragments(const FragmentInput& in, const FragmentOptions& options, FragmentWorkspace& work, Fragments& out);

/// The particle store's arrays as a FragmentInput (group and failed given by the caller; the
/// spans refer to `ps`, `group` and `failed`, which must outlive the input).
FragmentInput fragment_input(const ParticleStore& ps, std::span<const std::int32_t> group,
                             std::span<const std::uint8_t> failed);

/// failed[p] = damage[p] >= 1 (the fracture process's damage field); an empty damage (a scene
/// without fracture) gives an empty vector (no particle failed).
std::vector<std::uint8_t> failed_from_damage(std::span<const double> damage);
/// The same into `out` (resized to the particle count).
void failed_from_damage(std::span<const double> damage, std::vector<std::uint8_t>& out);

}  // namespace inchm
