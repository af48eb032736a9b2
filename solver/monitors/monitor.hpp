#pragma once
/// @file monitor.hpp
/// @brief Monitors: measurements a scene asks for during a run ([[monitors]] tables), reported
/// in summary.json `metrics` and in files of their own; a monitor may also end the run when
/// its criterion is met (e.g. an impacting rod has come to rest).
///
/// Monitors only read the simulation; they never change the physics of a step.

#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "io/json.hpp"

namespace inchm {

class Simulation;
namespace scene {
struct Scene;
struct BlockSpec;
class Block;
}  // namespace scene

class Monitor {
 public:
  virtual ~Monitor() = default;
  /// The state the run starts from (after seeding or reading a restart).
  virtual void start(const Simulation& sim) = 0;
  /// After every step. Returns true when the monitor asks to end the run; `why` says why.
  virtual bool after_step(const Simulation& sim, std::string& why) = 0;
  /// Whether the coming after_step reads every particle. In an MPI run the driver then gathers
  /// them to every rank (an O(N) exchange, sim/gather.hpp); false: it reads its rank's own and
  /// combines them over Simulation::particle_comm() itself.
  virtual bool needs_every_particle(const Simulation& sim) const {
    (void)sim;
    return true;
  }
  /// The same for start and finish (default: they see every particle).
  virtual bool ends_need_every_particle() const { return true; }
  /// The run has ended (whatever the reason): take the final measurements.
  virtual void finish(const Simulation& sim) = 0;
  /// Its numbers, under metrics.<name> in summary.json.
  virtual io::JsonObject metrics() const = 0;
  /// Its data files (e.g. a profile), written into the output folder at the end.
  virtual void write_files(const std::filesystem::path& out_dir) const = 0;
  virtual const std::string& name() const = 0;
};

struct MonitorEntry {
  const scene::BlockSpec* spec;
  /// Build from the validated block; `name` is its key under summary.json metrics.
  std::function<std::unique_ptr<Monitor>(const scene::Block&, const scene::Scene&, const Simulation&, std::string name)>
      make;
};

/// The monitor registry: [[monitors]] type -> keys and factory (adding a monitor is one line there).
const std::vector<std::pair<std::string, MonitorEntry>>& monitor_registry();

/// The monitors of a scene's [[monitors]] tables, in order.
std::vector<std::unique_ptr<Monitor>> make_monitors(const scene::Scene& scene, const Simulation& sim);

}  // namespace inchm
