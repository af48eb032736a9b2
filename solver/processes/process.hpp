#pragma once
/// @file process.hpp
/// @brief Optional physics as processes: one narrow interface, one registry.
///
/// A process (body force, contact, strength, shock smoothing, the re-projected half step, and
/// from now on fracture, energy/density smoothing, detonation) lives in its own folder under
/// solver/processes/ and is one line of processes/registry.cpp. Its ProcessSpec says when a
/// scene switches it on and which ledger terms it books; the Process it makes configures the
/// simulation (settings, the fields it allocates), inserts its stages into the plan (placed by
/// anchor, checked by contract: sim/step_plan.hpp), and writes and reads its snapshot datasets.
/// The core step and the driver name no process. docs/processes.md: how to add one.

#include <cstdint>
#include <deque>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "io/snapshot.hpp"
#include "sim/ledger.hpp"
#include "sim/step_plan.hpp"

namespace inchm {

class Simulation;
namespace scene {
struct Scene;
}

/// Datasets a process adds to a snapshot; views borrow from the simulation or from `keep`.
struct SnapshotFields {
  std::vector<io::FieldView> reals;
  std::vector<io::IntFieldView> ints;
  std::deque<std::vector<double>> keep;  ///< storage for derived fields a process computes for the snapshot
  /// `components` particle arrays as one N x components dataset (interleaved as it is written,
  /// io::FieldView::parts: no copy held here).
  void add_interleaved(const std::string& name, const std::vector<const std::vector<double>*>& arrays,
                       const std::string& unit);
};

/// A snapshot being read back, with errors that name the file and the dataset.
class DumpReader {
 public:
  DumpReader(const io::Snapshot& snap, std::string file, bool restart)
      : snap_(snap), file_(std::move(file)), restart_(restart) {}
  /// A restart dump (it carries the whole state); otherwise an initial state from elsewhere.
  bool restart() const { return restart_; }
  double time() const { return snap_.attributes.time; }
  bool has(const std::string& name) const;
  /// A real dataset with `components` per particle (InputError if absent or of another shape).
  const std::vector<double>& reals(const std::string& name, int components) const;
  /// Split an N x components dataset into particle arrays.
  void split(const std::string& name, const std::vector<std::vector<double>*>& arrays) const;
  const std::vector<std::int32_t>* ints(const std::string& name) const;
  /// The dump's row of particle p (the dump may be read by block: sim/restore.hpp).
  std::size_t row(std::size_t p) const { return snap_.file_row(p); }
  /// InputError located at the dump.
  [[noreturn]] void fail(const std::string& what) const;

 private:
  const io::Snapshot& snap_;
  std::string file_;
  bool restart_;
};

/// An optional piece of physics, made for one simulation. Its state lives in the simulation
/// (particle and grid fields it allocated); the hooks are const.
class Process {
 public:
  virtual ~Process() = default;
  /// The stages it adds to the plan.
  virtual std::vector<PlacedStage> stages(const Simulation& sim) = 0;
  /// The logical arrays it carries from step to step (contract check; sim/contracts.hpp).
  virtual std::vector<std::string> carried() const { return {}; }
  /// State that follows the EOS (yield stress, shear modulus at the new P, rho, E): run after
  /// every EOS evaluation outside the step (seeding, restarts).
  virtual void after_eos(Simulation&) const {}
  /// Initial values of its particle fields after seeding; body_of: each particle's body.
  virtual void seeded(Simulation&, const std::vector<std::int32_t>& /*body_of*/) const {}
  /// Datasets it adds to snapshots (its state, so that a restart continues bit for bit).
  virtual void write_fields(const Simulation&, SnapshotFields&) const {}
  /// Its datasets read back from a dump.
  virtual void read_fields(Simulation&, const DumpReader&) const {}
  /// Whether its stages may be skipped between steps ([[events]] action "off") and resumed,
  /// leaving a consistent state: true only for a process that adds to what other stages compute
  /// (a force, a smoothing) and replaces no core stage.
  virtual bool can_pause() const { return false; }
};

/// A process as the registry knows it.
struct ProcessSpec {
  std::string name;
  std::string doc;
  /// Registered in every run (zero while the process is off) so the outputs' columns do not
  /// depend on the scene; a restart requires them when the process is on.
  std::vector<LedgerTerm> ledger_terms;
  std::function<bool(const scene::Scene&)> enabled;
  /// Configure the simulation (settings, fields) and return the process.
  std::function<std::unique_ptr<Process>(Simulation&)> make;
};

using ProcessRegistry = std::vector<ProcessSpec>;

/// The processes of the solver, in the order their stages are placed and their ledger terms
/// and datasets are listed (processes/registry.cpp).
const ProcessRegistry& process_registry();

}  // namespace inchm
