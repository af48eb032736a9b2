#pragma once
/// @file fragment_table.hpp
/// @brief What the monitors that search fragments share (the `efp` and `fragments` monitors):
/// the search over a simulation's particles (grouped by material, a particle failed when its
/// damage >= 1; solver/fracture/fragments.hpp), the output times at which a monitor searches
/// ([output] times and interval, which the time loop lands on) and the fragments.csv table.
///
/// fragments.csv: one row per fragment of every search,
/// `time_us,fragment,material,mass_g,particles,failed,x_cm,y_cm,u_km_s,w_km_s,x_min_cm,x_max_cm,
/// y_min_cm,y_max_cm,dust` (10 significant digits; velocities in km/s; axisymmetric masses are
/// whole tori and y the mass-weighted mean radius).

#include <cstdint>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "fracture/fragments.hpp"

namespace inchm {

class Simulation;
namespace scene {
struct Scene;
}  // namespace scene

constexpr double kKmPerS = 10.0;  ///< km/s per cm/us

/// The fragments of the current particles, grouped by material; `failed` receives the failed
/// flags it used (damage >= 1; empty without a damage field) when given. Particles spread over
/// ranks (Simulation::particle_comm): the search across them (fracture/fragments_across_ranks.hpp):
/// labels of this rank's particles, every fragment's summary on every rank.
Fragments find_material_fragments(const Simulation& sim, const FragmentOptions& options,
                                  std::vector<std::uint8_t>* failed = nullptr);

/// The output times a monitor searches at: [output] times and every [output] interval, within
/// (start, end] of the run, as the driver lands on them (sim/driver.cpp output_times).
class OutputTimes {
 public:
  explicit OutputTimes(const scene::Scene& scene);
  /// The run starts at `start_time` (a restart: later); the times due are those after it.
  void start(double start_time);
  /// After a step ending at `time`: true once per output time reached (a time passed without
  /// landing on it, e.g. across a restart, is skipped).
  bool due(double time);
  /// Whether due(time) would be true now (it changes nothing).
  bool would_be_due(double time) const;

 private:
  std::vector<double> requested_, times_;
  double interval_ = 0, end_time_ = 0;
  std::size_t next_ = 0;
};

/// One search of a monitor: its time and the fragments found.
struct FragmentSearch {
  double time = 0;                            ///< [us]
  const std::vector<FragmentSummary>* found;  ///< the fragments, in label order
};

/// fragments.csv (header above) of the searches, in order, into `path` (atomically).
void write_fragments_csv(const std::filesystem::path& path, const std::vector<FragmentSearch>& searches,
                         const std::vector<std::string>& material_names);

}  // namespace inchm
