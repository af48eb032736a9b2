#pragma once
/// @file step_plan.hpp
/// @brief The time step as an ordered list of named stages, built once from the scene.
///
/// A scheme variant or an optional process changes which stages are in the plan; it never
/// forks the loop. Every stage declares a contract: the named particle and grid arrays it reads
/// and writes, and those it only borrows as scratch. The builder checks the contracts when it
/// builds the plan (sim/contracts.hpp), so a stage put where its inputs do not exist yet, or a
/// scratch array borrowed while another stage still needs its contents, fails at start-up with
/// a message naming the stage and the array. The plan is printed at start-up, stored with the
/// output and unit-tested.

#include <functional>
#include <string>
#include <vector>

namespace inchm {

class Simulation;

/// What a stage reads, writes and borrows, as logical array names ("particles.energy",
/// "grid.half_velocity", "shape"; sim/contracts.cpp lists which share storage).
struct StageContract {
  std::vector<std::string> reads;
  std::vector<std::string> writes;
  std::vector<std::string> scratch;  ///< arrays it overwrites with values no later stage may read
};

struct Stage {
  Stage(std::string name_, std::string doc_, std::function<void(Simulation&)> run_, StageContract contract_ = {})
      : name(std::move(name_)), doc(std::move(doc_)), run(std::move(run_)), contract(std::move(contract_)) {}
  std::string name;
  std::string doc;
  std::function<void(Simulation&)> run;
  StageContract contract;
  std::string owner;     ///< the process that added it ("" for the core scheme)
  std::string replaces;  ///< the core stage it took the place of ("" if none)
  /// Part of the time-step limit: also run, after the first state is known, before step one.
  bool limits_time_step = false;
};

/// Where a process's stage goes: right before or right after the first present of its anchors
/// (a stage that replaced an anchor answers to the anchor's name too), or in place of one.
struct Placement {
  enum class Where { Before, After, Replace } where = Where::After;
  std::vector<std::string> anchors;
};

struct PlacedStage {
  Stage stage;
  Placement placement;
};

using StepPlan = std::vector<Stage>;

/// The plan for this simulation's scene: the core stages, then each process's stages placed
/// in registry order; contracts checked (std::logic_error naming the stage and array).
StepPlan build_step_plan(const Simulation& sim);

/// The logical arrays a step of this simulation starts from: the core particle state and what
/// its processes carry.
std::vector<std::string> carried_arrays(const Simulation& sim);

/// Insert a process's stage into a plan by its placement (std::logic_error when no anchor is
/// in the plan).
void place_stage(StepPlan& plan, PlacedStage placed);

/// "1. locate_particles - ...\n2. ..." for the terminal and effective_scene.toml; with
/// contracts, each stage's reads/writes/scratch follow on indented lines.
std::string describe(const StepPlan& plan, bool contracts = false);

/// Before the first step: shape weights, v^n and div v^n of the initial state, and the
/// time-step limit from them (the driver and the tests' stepping helper both call this).
void prepare_first_step(Simulation& sim);

/// The plan's time-step limits only (a restart has the last step's divergence from its dump).
void limit_time_step(Simulation& sim);

}  // namespace inchm
