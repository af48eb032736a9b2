#include "sim/driver.hpp"

#include <omp.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <optional>
#include <set>
#include <span>
#include <sstream>
#include <utility>

#include "core/errors.hpp"
#include "core/fail_together.hpp"
#include "inchm_revision.hpp"
#include "io/atomic_file.hpp"
#include "io/json.hpp"
#include "monitors/monitor.hpp"
#include "shape/weights_lanes.hpp"
#include "sim/balance.hpp"
#include "sim/decomposition.hpp"
#include "sim/diagnostics.hpp"
#include "sim/events.hpp"
#include "sim/gather.hpp"
#include "sim/interrupt.hpp"
#include "sim/output_folder.hpp"
#include "sim/restore.hpp"
#include "sim/simulation.hpp"
#include "stages/stages.hpp"

namespace inchm {
namespace fs = std::filesystem;
namespace {

using Clock = std::chrono::steady_clock;
using Monitors = std::vector<std::unique_ptr<Monitor>>;

/// Peak resident memory of this process [bytes], from /proc (0 where unavailable).
double peak_memory_bytes() {
  std::ifstream is("/proc/self/status");
  for (std::string line; std::getline(is, line);)
    if (line.rfind("VmHWM:", 0) == 0) return 1024.0 * std::stod(line.substr(6));
  return 0.0;
}

/// The conserved sums of the run: every rank's particles (collective in a distributed run).
std::vector<ConservedSums> sums_of(const Simulation& sim) {
  auto sums = conserved_sums(sim.particles, static_cast<int>(sim.materials.size()));
  sum_over_ranks(sums, sim.comm());
  return sums;
}

/// The run's particle count (collective in a distributed run).
long particle_total(const Simulation& sim) { return sim.comm().sum(static_cast<long>(sim.particles.size())); }

/// Snapshot times from the scene, sorted, within (start, end].
std::vector<double> output_times(const scene::Scene& s, double start) {
  std::set<double> times;
  const double end = s.run.real("end_time");
  for (double t : s.output.reals("times"))
    if (t > start && t <= end) times.insert(t);
  const double every = s.output.real("interval");
  if (every > 0)
    for (long k = 1; static_cast<double>(k) * every <= end * (1 + 1e-12); ++k)
      if (static_cast<double>(k) * every > start) times.insert(std::min(static_cast<double>(k) * every, end));
  return {times.begin(), times.end()};
}

std::string format_seconds(double s) {
  char buf[32];
  if (s < 120) std::snprintf(buf, sizeof buf, "%.0f s", s);
  else if (s < 7200) std::snprintf(buf, sizeof buf, "%.1f min", s / 60);
  else std::snprintf(buf, sizeof buf, "%.1f h", s / 3600);
  return buf;
}

/// effective_scene.toml: every key as it ran, then where it came from and the step plan.
void write_effective_scene(const scene::Scene& scene, const Simulation& sim, const RunOptions& options, int threads,
                           const fs::path& dir) {
  const long particles = particle_total(sim);
  if (!sim.comm().is_root()) return;
  std::ostringstream eff;
  eff << scene.effective_toml() << "\n[provenance]\nrevision = \"" << INCHM_GIT_REVISION << "\"\nversion = \""
      << INCHM_VERSION << "\"\nthreads = " << threads << "\nranks = " << sim.comm().size()
      << "\nparticles = " << particles << "\nrestart = \"" << options.restart_file << "\"\ninitial_state = \""
      << options.initial_state << "\"\nstep_plan = [";
  for (std::size_t k = 0; k < sim.plan.size(); ++k) eff << (k ? ", " : "") << '"' << sim.plan[k].name << '"';
  eff << "]\nprocesses = [";
  for (std::size_t k = 0; k < sim.process_names.size(); ++k)
    eff << (k ? ", " : "") << '"' << sim.process_names[k] << '"';
  eff << "]\n";
  io::write_text_atomically(dir / "effective_scene.toml", eff.str());
}

/// The energy floor in the final line when it acted: a run that needed it thousands of times
/// is not the clean run its energy error suggests (the floor's energy is in the ledger).
std::string floor_note(const Ledger& l, const Baseline& base) {
  const double count = l["energy_floor_count"];
  if (count == 0) return "";
  std::ostringstream os;
  os << ", energy floor acted " << static_cast<long>(count) << " time(s) adding " << l["energy_floor_added"]
     << " g cm^2/us^2 (" << l["energy_floor_added"] / std::max(std::abs(base.energy), 1e-300) << " of E0)";
  return os.str();
}

/// A run empties its output folder's fields/ first: a restart or initial state read from there
/// would delete its own source (and a restart's history would be lost). Refused, exit 2.
void refuse_output_over_input(const RunOptions& options) {
  for (const std::string& input : {options.restart_file, options.initial_state}) {
    if (input.empty() || !fs::exists(input) || !fs::exists(fs::path(options.out_dir) / "fields")) continue;
    std::error_code ec;
    if (fs::equivalent(fs::path(input).parent_path(), fs::path(options.out_dir) / "fields", ec))
      throw InputError(SourceLocation{"command line", 0, 0},
                       "--out " + options.out_dir + " is the folder of '" + input +
                           "': a run starts by clearing its fields/, which would delete the dump it continues from; "
                           "give the continued run its own --out folder");
  }
}

/// Everything summary.json says about a run (README "Output folder").
struct RunReport {
  std::string status, message;
  std::string last_snapshot;  ///< relative to the output folder; "" before the first
  double wall = 0;
  long steps_taken = 0;
  Balance balance;
  std::vector<std::string> warnings;  ///< said at the start (restart changes, thread count)
  std::vector<std::string> events;    ///< what the [[events]] did
  io::JsonObject decomposition;       ///< an MPI run's blocks and migration (empty otherwise)
};

io::JsonObject ledger_json(const Ledger& l, const Baseline& base) {
  io::JsonObject j;
  j.add("initial_total_energy", base.energy);
  for (std::size_t k = 0; k < l.terms().size(); ++k) {
    if (l.terms()[k].count) j.add(l.terms()[k].name, static_cast<long>(l.values()[k]));
    else j.add(l.terms()[k].name, l.values()[k]);
  }
  return j;
}

io::JsonObject materials_json(const Simulation& sim) {
  const auto sums = sums_of(sim);
  io::JsonObject per_material;
  for (std::size_t m = 0; m < sim.materials.size(); ++m) {
    const auto& s = sums[m];
    per_material.add(sim.materials[m].name, io::JsonObject()
                                                .add("mass", s.mass)
                                                .add("momentum_x", s.momentum_x)
                                                .add("momentum_y", s.momentum_y)
                                                .add("kinetic_energy", s.kinetic_energy)
                                                .add("internal_energy", s.internal_energy)
                                                .add("x_min", s.x_lo)
                                                .add("x_max", s.x_hi)
                                                .add("y_min", s.y_lo)
                                                .add("y_max", s.y_hi)
                                                .add("particles", s.particles));
  }
  return per_material;
}

/// summary.json (collective in a distributed run: the root writes it).
void write_summary(const fs::path& dir, const scene::Scene& scene, const Simulation& sim, const Baseline& base,
                   int threads, const std::vector<double>& stage_seconds, const Monitors& monitors,
                   const RunReport& r) {
  const long particles = particle_total(sim);
  io::JsonObject per_material = materials_json(sim);
  const double peak_memory = sim.comm().max(peak_memory_bytes());  // the largest rank's
  if (!sim.comm().is_root()) return;
  const double particle_steps = static_cast<double>(particles) * static_cast<double>(r.steps_taken);
  std::vector<std::string> names;
  io::JsonObject seconds;  // wall seconds per stage (a profile); the rest is output and monitors
  for (std::size_t k = 0; k < sim.plan.size(); ++k) {
    names.push_back(sim.plan[k].name);
    seconds.add(sim.plan[k].name, stage_seconds[k]);
  }
  io::JsonObject metrics;
  for (const auto& m : monitors) metrics.add(m->name(), m->metrics());
  io::JsonObject j;
  j.add("status", r.status)
      .add("message", r.message)
      .add("last_snapshot", r.last_snapshot)
      .add("warnings", r.warnings)
      .add("events", r.events)
      .add("pid", static_cast<long>(getpid()))
      .add("scene", scene.file)
      .add("revision", INCHM_GIT_REVISION)
      .add("threads", threads)
      .add("ranks", sim.comm().size())
      .add("simd_target", simd_target())
      .add("steps", sim.step)
      .add("time", sim.time)
      .add("end_time", scene.run.real("end_time"))
      .add("wall_seconds", r.wall)
      .add("particles", particles)
      .add("particle_steps_per_second", r.wall > 0 ? particle_steps / r.wall : 0.0)
      .add("peak_memory_bytes", peak_memory)
      .add("mass_error_rel", r.balance.mass_error_rel)
      .add("momentum_error", r.balance.momentum_error)
      .add("momentum_error_components", sim.geometry.axisymmetric() ? "x (axial; the radial residual changes "
                                                                      "physically through hoop stress)"
                                                                    : "x, y")
      .add("momentum_residual_x", r.balance.momentum_residual_x)
      .add("momentum_residual_y", r.balance.momentum_residual_y)
      .add("momentum_scale", base.momentum_scale)
      .add("energy_error_rel", r.balance.energy_error_rel)
      .add("ledger", ledger_json(sim.ledger, base))
      .add("materials", per_material)
      .add("processes", sim.process_names)
      .add("step_plan", names)
      .add("stage_seconds", seconds)
      .add("metrics", metrics);
  if (sim.comm().distributed()) j.add("decomposition", r.decomposition);
  io::write_text_atomically(dir / "summary.json", j.str() + "\n");
}

/// The time loop: steps to end_time (or max_steps, or a monitor's stop), with history rows,
/// snapshots at the output times and progress lines. Throws NumericalFailure.
class TimeLoop {
 public:
  TimeLoop(const scene::Scene& scene, Simulation& sim, OutputFolder& out, Monitors& monitors, const Baseline& base,
           std::vector<Event> events, bool quiet, Decomposition blocks)
      : scene_(scene),
        sim_(sim),
        out_(out),
        monitors_(monitors),
        base_(base),
        quiet_(quiet),
        stage_seconds_(sim.plan.size(), 0.0),
        times_(output_times(scene, sim.time)),
        outputs_(times_),
        events_(std::move(events)),
        done_(events_.size(), false),
        blocks_(std::move(blocks)),
        balance_interval_(scene.run.integer("balance_interval")) {
    // The loop lands on event times exactly, as on output times.
    for (const auto& e : events_)
      if (!e.by_step && e.time > sim.time && e.time < scene.run.real("end_time")) times_.push_back(e.time);
    std::sort(times_.begin(), times_.end());
    times_.erase(std::unique(times_.begin(), times_.end()), times_.end());
  }

  /// Runs to the end; `message` says why it stopped.
  void run(std::string& message, Balance& balance);
  /// Whether the run stopped on a signal or run.wall_time_limit (not at its end).
  bool interrupted() const { return interrupted_; }
  /// The last snapshot written (relative to the output folder).
  const std::string& last_snapshot() const { return last_snapshot_; }
  /// What the events did, one line each (summary.json "events").
  const std::vector<std::string>& event_log() const { return event_log_; }
  const std::vector<double>& stage_seconds() const { return stage_seconds_; }
  /// The next snapshot of the series, written now.
  void snapshot() {
    char buf[32];
    std::snprintf(buf, sizeof buf, "snapshot_%05d", snapshot_count_++);
    out_.snapshot(buf, base_);
    last_snapshot_ = std::string("fields/") + buf + ".h5";
    last_snapshot_step_ = sim_.step;
  }
  /// Events already due when the loop starts (a restart, or time 0): those that change the run
  /// are applied; the others belong to the part already run.
  void apply_due_changes();
  /// An MPI run: the blocks now, particles sent to another rank and block moves so far
  /// (summary.json "decomposition").
  const Decomposition& blocks() const { return blocks_; }
  long migrated() const { return migrated_; }
  long rebalances() const { return rebalances_; }

 private:
  void take_step(double dt);
  void check_time_step(double dt, double first_dt) const;
  bool monitors_stop(std::string& message);
  bool interrupt_requested(double elapsed, std::string& message) const;
  /// The events that fell due in the last step; true when one stops the run.
  bool run_events(std::string& message);
  void progress(double elapsed) const;

  const scene::Scene& scene_;
  Simulation& sim_;
  OutputFolder& out_;
  Monitors& monitors_;
  const Baseline& base_;
  bool quiet_;
  std::vector<double> stage_seconds_;
  std::vector<double> times_;    ///< where steps land exactly: output and event times, sorted
  std::vector<double> outputs_;  ///< the output times among them
  int snapshot_count_ = 0;
  bool interrupted_ = false;
  std::string last_snapshot_;
  long last_snapshot_step_ = -1;
  std::vector<Event> events_;
  std::vector<bool> done_;
  std::vector<std::string> event_log_;
  Decomposition blocks_;
  long balance_interval_;
  GatherScratch gathered_;  ///< the monitors' view of every rank's particles, kept between steps
  long rebalances_ = 0;
  long migrated_ = 0;
};

void TimeLoop::take_step(double dt) {
  sim_.dt = dt;
  const auto& paused = sim_.paused_processes;
  for (std::size_t k = 0; k < sim_.plan.size(); ++k) {
    if (!paused.empty() && std::find(paused.begin(), paused.end(), sim_.plan[k].owner) != paused.end()) continue;
    const double t0 = omp_get_wtime();
    sim_.plan[k].run(sim_);
    stage_seconds_[k] += omp_get_wtime() - t0;
  }
  if (!sim_.comm().distributed()) return;
  sim_.sum_ledger_over_ranks();
  // Particles go to the rank of their block; every balance_interval steps the blocks move first.
  if ((sim_.step + 1) % balance_interval_ == 0) {
    blocks_ = balanced_blocks(sim_, sim_.comm().size());
    ++rebalances_;
  }
  migrated_ += migrate_particles(sim_, blocks_);
}

void TimeLoop::check_time_step(double dt, double first_dt) const {
  // Two tests: dt against the first step's (a collapse during the run), and the steps still
  // needed against run.step_budget (a step that was tiny from the start, e.g. a body given an
  // absurd speed: the first test never fires there).
  const double min_dt_fraction = scene_.run.real("min_dt_fraction");
  const double budget = scene_.run.real("step_budget");
  const double needed = (scene_.run.real("end_time") - sim_.time) / dt;
  const bool collapsed = !(dt >= min_dt_fraction * first_dt && std::isfinite(dt));
  if (!collapsed && needed <= budget) return;
  std::ostringstream os;
  os << "time step collapsed: dt = " << dt << " us at t = " << sim_.time << " us, step " << sim_.step;
  if (collapsed) os << " (first step had " << first_dt << "; limit min_dt_fraction = " << min_dt_fraction << ")";
  else os << ": " << needed << " more steps to end_time, over run.step_budget = " << budget;
  os << "; fastest signal: " << fastest_particle(sim_);
  throw NumericalFailure(os.str());
}

bool TimeLoop::monitors_stop(std::string& message) {
  if (monitors_.empty()) return false;
  // A distributed run gathers every particle only for a step where a monitor reads them all
  // (a sample); the others sum their own over the ranks (every rank decides alike: by time).
  bool gather = false;
  for (const auto& m : monitors_) gather = gather || m->needs_every_particle(sim_);
  std::optional<WholeParticles> whole;
  if (gather) whole.emplace(sim_, gathered_, true, Gathered::Pieces);
  bool stop = false;
  for (auto& m : monitors_) {  // every monitor sees every step, even after one asked to stop
    std::string why;
    if (m->after_step(sim_, why) && !stop) {
      stop = true;
      message = "stopped by " + why;
    }
  }
  return stop;
}

void TimeLoop::apply_due_changes() {
  bool changed = false;
  for (std::size_t k = 0; k < events_.size(); ++k) {
    if (!is_due(events_[k], sim_)) continue;
    done_[k] = true;
    if (!events_[k].changes_the_run()) continue;
    apply_change(sim_, events_[k]);
    changed = true;
    event_log_.push_back("at the start (t = " + std::to_string(sim_.time) + " us): " + events_[k].describe());
  }
  if (changed) limit_time_step(sim_);  // a new CFL or viscosity acts from the first step
}

bool TimeLoop::run_events(std::string& message) {
  bool stop = false, changed = false;
  for (std::size_t k = 0; k < events_.size(); ++k) {
    if (done_[k] || !is_due(events_[k], sim_)) continue;
    done_[k] = true;
    const Event& e = events_[k];
    std::ostringstream line;
    line << "step " << sim_.step << ", t = " << sim_.time << " us: " << e.describe();
    switch (e.action) {
      case Event::Action::Output:
        if (last_snapshot_step_ != sim_.step) snapshot();
        break;
      case Event::Action::RestartDump:
        out_.snapshot("restart_" + std::to_string(sim_.step), base_);
        line << " -> fields/restart_" << sim_.step << ".h5";
        break;
      case Event::Action::Stop:
        if (!stop) message = "stopped by event: " + e.describe();
        stop = true;
        break;
      default:
        apply_change(sim_, e);
        changed = true;
    }
    event_log_.push_back(line.str());
  }
  if (changed) limit_time_step(sim_);  // the next step already uses the new value
  return stop;
}

bool TimeLoop::interrupt_requested(double elapsed, std::string& message) const {
  if (const int signal = interrupt_signal()) {
    message = std::string("interrupted by ") + signal_name(signal);
    return true;
  }
  const double limit = scene_.run.real("wall_time_limit") * 1e-6;  // [us] -> [s]
  if (limit > 0 && elapsed >= limit) {
    message = "interrupted: run.wall_time_limit = " + format_seconds(limit) + " reached";
    return true;
  }
  return false;
}

void TimeLoop::progress(double elapsed) const {
  const double end_time = scene_.run.real("end_time");
  const double frac = sim_.time / end_time;
  const double eta = frac > 0 ? elapsed * (1 - frac) / frac : 0;
  char line[200];
  std::snprintf(line, sizeof line, "t = %.4e / %.4e us  step %ld  dt %.3e  ETA %s\n", sim_.time, end_time, sim_.step,
                sim_.dt, format_seconds(eta).c_str());
  std::cerr << line;
}

void TimeLoop::run(std::string& message, Balance& balance) {
  const double end_time = scene_.run.real("end_time");
  const long max_steps = scene_.run.integer("max_steps");
  const long history_every = scene_.output.integer("history_interval");
  const double progress_every = scene_.run.real("progress_interval");  // [us] of wall-clock time
  const auto wall_start = Clock::now();
  auto last_progress = wall_start;
  const long first_step = sim_.step;
  const double first_dt = sim_.dt_stable;
  const double tiny = 1e-12 * end_time;
  std::size_t next_output = 0;
  long last_row_step = sim_.step;
  apply_due_changes();
  auto row = [&] {
    const auto sums = sums_of(sim_);
    balance = inchm::balance(sums.back(), sim_.ledger, base_, sim_.geometry.axisymmetric());
    out_.history_row(sums, balance);
    last_row_step = sim_.step;
  };
  while (sim_.time < end_time - tiny) {
    if (sim_.step - first_step >= max_steps) {
      message = "stopped at max_steps";
      break;
    }
    double dt = sim_.dt_stable;
    check_time_step(dt, first_dt);
    while (next_output < times_.size() && times_[next_output] <= sim_.time + tiny) ++next_output;
    const double target = next_output < times_.size() ? times_[next_output] : end_time;
    if (sim_.time + dt > target - tiny) dt = target - sim_.time;
    take_step(dt);
    sim_.time = (std::abs(sim_.time + dt - target) <= tiny) ? target : sim_.time + dt;
    ++sim_.step;

    const bool landed = next_output < times_.size() && sim_.time >= times_[next_output] - tiny;
    const bool at_output = landed && std::binary_search(outputs_.begin(), outputs_.end(), times_[next_output]);
    const bool at_end = sim_.time >= end_time - tiny;
    if ((sim_.step - first_step) % history_every == 0 || at_output || at_end) row();
    if (monitors_stop(message)) break;
    if (at_output && !at_end) snapshot();
    if (landed && !at_end) ++next_output;
    if (!events_.empty() && run_events(message)) break;
    if (sim_.comm().any(
            interrupt_requested(std::chrono::duration<double>(Clock::now() - wall_start).count(), message))) {
      message = sim_.comm().first_text(message);  // a signal or the wall clock on any rank stops all
      interrupted_ = true;
      break;
    }
    if (!quiet_ && sim_.comm().is_root() &&
        std::chrono::duration<double>(Clock::now() - last_progress).count() * 1e6 >= progress_every) {
      last_progress = Clock::now();
      progress(std::chrono::duration<double>(Clock::now() - wall_start).count());
    }
  }
  if (sim_.time < end_time - tiny && last_row_step != sim_.step) row();  // stopped early: no last row yet
  snapshot();  // the final state; after an interruption, the one to restart from
}

}  // namespace

/// The thread count, checked: thousands of OpenMP threads crash or hang the runtime (measured:
/// --threads 99999 segfaulted, 1000 hung on 2 cores), and past a few per core nothing is gained.
int checked_thread_count(const RunOptions& options) {
  const int limit = std::max(64, 4 * omp_get_num_procs());
  const int asked = options.threads > 0 ? options.threads : omp_get_max_threads();
  if (asked > limit)
    throw InputError(SourceLocation{"command line", 0, 0},
                     (options.threads > 0 ? "--threads " : "OMP_NUM_THREADS = ") + std::to_string(asked) +
                         " is more than this machine can use: at most " + std::to_string(limit) + " (4 per core, " +
                         std::to_string(omp_get_num_procs()) + " cores, or 64)");
  return asked;
}

/// The output folder, made: a folder that cannot be made is bad input (exit 2), before the run.
void make_output_folder(const RunOptions& options) {
  const SourceLocation cli{"command line", 0, 0};
  if (options.out_dir.empty()) throw InputError(cli, "--out expects a folder, got an empty string");
  std::error_code ec;
  fs::create_directories(fs::path(options.out_dir) / "fields", ec);
  if (ec) throw InputError(cli, "--out " + options.out_dir + ": cannot make the output folder: " + ec.message());
  const fs::path probe = fs::path(options.out_dir) / ".inchm_write_test";
  if (!std::ofstream(probe)) throw InputError(cli, "--out " + options.out_dir + ": the folder is not writable");
  fs::remove(probe, ec);
}

int run_scene(const scene::Scene& scene, const RunOptions& options) {
  const InterruptGuard interrupts;  // SIGINT/SIGTERM from here on: stop between steps, dump, exit 4
  const int threads = checked_thread_count(options);
  omp_set_num_threads(threads);
  refuse_output_over_input(options);
  Simulation sim(scene, options.processes ? *options.processes : process_registry(),
                 options.comm.distributed() ? GridStorage::Window : GridStorage::Whole);
  Baseline base;
  const bool restart = !options.restart_file.empty();
  std::vector<std::string> restart_warnings;
  // An MPI run seeds or reads by block: every rank sees every particle's position, the blocks
  // are cut from them, and each rank stores its block's particles only.
  Decomposition blocks;
  const bool by_block = options.comm.distributed();
  const int rank = options.comm.rank();
  auto mine = [&](double x, double y) { return blocks.owner(sim, x, y) == rank; };
  const std::string dump = restart ? options.restart_file : options.initial_state;
  if (by_block) {
    inputs_fail_together(options.comm, [&] {
      blocks = blocks_for_positions(sim, options.comm.size(), [&](const std::function<void(double, double)>& visit) {
        if (dump.empty()) for_each_seed(sim, [&](std::size_t, double x, double y, double) { visit(x, y); });
        else io::for_each_position(dump, visit);
      });
    });
    sim.spread_over(options.comm);
  }
  if (!dump.empty()) {
    auto notes = restore(sim, dump, base, restart, by_block ? io::RowSelection(mine) : io::RowSelection());
    if (restart) restart_warnings = std::move(notes);
    sim.settle_ledger();
  } else {
    inputs_fail_together(sim.comm(), [&] { seed_particles(sim, by_block ? std::function(mine) : nullptr); });
  }
  if (!restart) base = baseline_of(sim);  // summed over the ranks
  GatherScratch gathered;                 // the monitors' view of every rank's particles (sim/gather.hpp)
  const bool speaks = !options.quiet && sim.comm().is_root();
  // Monitors measure from the state this run starts from (a restart starts them afresh).
  auto events = scene_events(sim);  // [[events]] checked against the simulation before anything is written
  auto monitors = make_monitors(scene, sim);
  // A monitor whose start or finish reads every particle has them gathered to every rank.
  const bool ends_gather =
      std::any_of(monitors.begin(), monitors.end(), [](const auto& m) { return m->ends_need_every_particle(); });
  {
    std::optional<WholeParticles> whole;
    if (ends_gather) whole.emplace(sim, gathered, true, Gathered::Pieces);
    for (auto& m : monitors) m->start(sim);
  }

  make_output_folder(options);
  OutputFolder out(options.out_dir, sim);
  write_effective_scene(scene, sim, options, threads, out.dir());
  TimeLoop loop(scene, sim, out, monitors, base, std::move(events), options.quiet, blocks);
  const long particles = particle_total(sim);
  if (speaks)
    std::cerr << "inchm: " << scene.file << ", " << particles << " particles, " << threads << " thread(s)"
              << (sim.comm().distributed() ? " on each of " + std::to_string(sim.comm().size()) + " MPI ranks" : "")
              << "\nstep plan:\n"
              << describe(sim.plan);
  const long first_step = sim.step;
  // A run killed outright (SIGKILL, power loss) leaves this "running" summary: the pid tells a
  // reader whether the process is still there.
  RunReport report{"running", "started; this file is rewritten when the run ends", "", 0.0, 0, Balance{}, {}, {}, {}};
  // The scene's warnings (printed when it was read), then the restart's (printed here).
  for (const auto& w : scene.warnings) report.warnings.push_back(w.text());
  for (const auto& w : restart_warnings) {
    if (sim.comm().is_root()) std::cerr << "inchm: warning: " << w << "\n";
    report.warnings.push_back(w);
  }
  write_summary(out.dir(), scene, sim, base, threads, loop.stage_seconds(), monitors, report);

  const auto wall_start = Clock::now();
  {
    const auto sums = sums_of(sim);
    report.balance = balance(sums.back(), sim.ledger, base, sim.geometry.axisymmetric());
    out.history_row(sums, report.balance);
  }
  loop.snapshot();  // snapshot_00000: the state the run starts from

  report.status = "ok";
  report.message = "reached end_time";
  int exit_code = kExitOk;
  try {
    // A restart has the last step's divergence from its dump, as the interrupted run had.
    if (restart) limit_time_step(sim);
    else prepare_first_step(sim);
    loop.run(report.message, report.balance);
    if (loop.interrupted()) {
      report.status = "interrupted";
      report.message += "; continue with --restart " + (out.dir() / loop.last_snapshot()).string();
      exit_code = kExitInterrupted;
    }
  } catch (const NumericalFailure& e) {
    report.status = "failed";
    report.message = std::string("numerical failure: ") + e.what();
    exit_code = kExitNumericalFailure;
    // Every rank is here at once (core/fail_together.hpp): the dump is collective.
    const bool root = sim.comm().is_root();
    if (root) std::cerr << "inchm: error: " << report.message << "\n";
    try {
      sim.sum_ledger_over_ranks();
      out.snapshot("failure_" + std::to_string(sim.step), base);
      if (root)
        std::cerr << "inchm: last state written to " << (out.dir() / "fields").string() << "/failure_" << sim.step
                  << ".h5\n";
    } catch (const std::exception& dump_error) {
      std::cerr << "inchm: could not write the last state: " << dump_error.what() << "\n";
    }
  }
  report.wall = std::chrono::duration<double>(Clock::now() - wall_start).count();
  report.last_snapshot = loop.last_snapshot();
  report.events = loop.event_log();
  report.steps_taken = sim.step - first_step;
  {
    std::optional<WholeParticles> whole;
    if (ends_gather) whole.emplace(sim, gathered, true, Gathered::Pieces);
    for (auto& m : monitors) m->finish(sim);
  }
  if (sim.comm().is_root())
    for (auto& m : monitors) m->write_files(out.dir());
  if (sim.comm().distributed()) {
    const auto counts = particle_counts(sim);
    // Node memory: each rank stores its window of the grid (grid/grid.hpp), against the whole.
    const double stored = static_cast<double>(sim.grid.node_count());
    const std::vector<double> nodes = sim.comm().all_gather(std::span<const double>(&stored, 1));
    const double whole = static_cast<double>(sim.grid.whole_columns()) * sim.grid.whole_rows() * sim.grid.fields();
    report.decomposition =
        io::JsonObject()
            .add("ranks", sim.comm().size())
            .add("blocks_x", loop.blocks().px)
            .add("blocks_y", loop.blocks().py)
            .add("x_cuts", std::vector<double>(loop.blocks().x_cuts.begin(), loop.blocks().x_cuts.end()))
            .add("y_cuts", std::vector<double>(loop.blocks().y_cuts.begin(), loop.blocks().y_cuts.end()))
            .add("particles_per_rank", std::vector<double>(counts.begin(), counts.end()))
            .add("imbalance", Decomposition::imbalance(counts))
            .add("grid_nodes_per_rank", nodes)
            .add("grid_nodes_whole", whole)
            .add("migrated_particles", sim.comm().sum(loop.migrated()))
            .add("rebalances", loop.rebalances())
            .add("communication_seconds", sim.comm().max(sim.comm().seconds()))
            .add("collectives", sim.comm().calls());
  }
  write_summary(out.dir(), scene, sim, base, threads, loop.stage_seconds(), monitors, report);
  if (speaks)
    std::cerr << "inchm: " << report.status << " (" << report.message << "), " << report.steps_taken << " steps in "
              << format_seconds(report.wall) << ", energy error " << report.balance.energy_error_rel
              << floor_note(sim.ledger, base) << ", output in " << out.dir().string() << "\n";
  return exit_code;
}

}  // namespace inchm
