#include "sim/driver.hpp"

#include <omp.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <set>
#include <sstream>

#include "core/errors.hpp"
#include "inchm_revision.hpp"
#include "io/atomic_file.hpp"
#include "io/json.hpp"
#include "io/snapshot.hpp"
#include "io/xdmf.hpp"
#include "monitors/monitor.hpp"
#include "sim/diagnostics.hpp"
#include "sim/simulation.hpp"
#include "stages/stages.hpp"

namespace inchm {
namespace fs = std::filesystem;
namespace {

using Clock = std::chrono::steady_clock;

/// Peak resident memory of this process [bytes], from /proc (0 where unavailable).
double peak_memory_bytes() {
  std::ifstream is("/proc/self/status");
  for (std::string line; std::getline(is, line);)
    if (line.rfind("VmHWM:", 0) == 0) return 1024.0 * std::stod(line.substr(6));
  return 0.0;
}

/// The initial totals the conservation errors are measured against.
struct Baseline {
  double mass = 0, momentum_x = 0, momentum_y = 0, energy = 0, momentum_scale = 0;
};

struct Balance {
  double mass_error_rel = 0, momentum_error = 0, energy_error_rel = 0, energy_imbalance = 0;
};

Balance balance(const ConservedSums& now, const Ledger& l, const Baseline& b) {
  Balance out;
  out.mass_error_rel = (now.mass + l.outflow_mass - b.mass) / b.mass;
  const double px =
      now.momentum_x + l.outflow_momentum_x - b.momentum_x - l.boundary_impulse_x - l.body_force_impulse_x;
  const double py =
      now.momentum_y + l.outflow_momentum_y - b.momentum_y - l.boundary_impulse_y - l.body_force_impulse_y;
  out.momentum_error = std::hypot(px, py);
  out.energy_imbalance =
      now.total_energy() - (b.energy + l.boundary_work - l.outflow_energy - l.smoothing_to_ledger +
                            l.energy_floor_added + l.body_force_work + l.contact_work + l.contact_heat);
  const double scale = std::max({std::abs(b.energy), std::abs(now.total_energy()), 1e-300});
  out.energy_error_rel = out.energy_imbalance / scale;
  return out;
}

class OutputFolder {
 public:
  OutputFolder(const fs::path& dir, const Simulation& sim) : dir_(dir), sim_(sim) {
    fs::create_directories(dir_ / "fields");
    // A previous run's files must not pass for this run's.
    for (const char* f : {"summary.json", "history.csv", "materials.csv", "fields.xdmf", "effective_scene.toml"})
      fs::remove(dir_ / f);
    for (const auto& e : fs::directory_iterator(dir_ / "fields"))
      if (e.path().extension() == ".h5" || e.path().extension() == ".tmp") fs::remove(e.path());
    history_.open(dir_ / "history.csv");
    history_ << "step,time,dt,mass,momentum_x,momentum_y,kinetic_energy,internal_energy,total_energy,"
                "boundary_work,boundary_impulse_x,boundary_impulse_y,smoothing_dissipation,smoothing_to_ledger,"
                "transfer_mismatch,outflow_mass,outflow_momentum_x,outflow_momentum_y,outflow_energy,"
                "energy_floor_added,energy_floor_count,energy_imbalance,particles,body_force_work,"
                "body_force_impulse_x,body_force_impulse_y,friction_work,contact_work,contact_heat\n";
    history_.precision(17);
    materials_.open(dir_ / "materials.csv");
    materials_ << "step,time,material,mass,momentum_x,momentum_y,kinetic_energy,internal_energy,x_min,x_max,y_min,"
                  "y_max,particles\n";
    materials_.precision(17);
  }

  void history_row(const std::vector<ConservedSums>& sums, const Balance& bal) {
    const auto& t = sums.back();
    const auto& l = sim_.ledger;
    history_ << sim_.step << ',' << sim_.time << ',' << sim_.dt << ',' << t.mass << ',' << t.momentum_x << ','
             << t.momentum_y << ',' << t.kinetic_energy << ',' << t.internal_energy << ',' << t.total_energy() << ','
             << l.boundary_work << ',' << l.boundary_impulse_x << ',' << l.boundary_impulse_y << ','
             << l.smoothing_dissipation << ',' << l.smoothing_to_ledger << ',' << l.transfer_mismatch << ','
             << l.outflow_mass << ',' << l.outflow_momentum_x << ',' << l.outflow_momentum_y << ',' << l.outflow_energy
             << ',' << l.energy_floor_added << ',' << l.energy_floor_count << ',' << bal.energy_imbalance << ','
             << t.particles << ',' << l.body_force_work << ',' << l.body_force_impulse_x << ','
             << l.body_force_impulse_y << ',' << l.friction_work << ',' << l.contact_work << ',' << l.contact_heat
             << '\n';
    for (std::size_t m = 0; m + 1 < sums.size(); ++m) {
      const auto& s = sums[m];
      materials_ << sim_.step << ',' << sim_.time << ',' << sim_.materials[m].name << ',' << s.mass << ','
                 << s.momentum_x << ',' << s.momentum_y << ',' << s.kinetic_energy << ',' << s.internal_energy << ','
                 << s.x_lo << ',' << s.x_hi << ',' << s.y_lo << ',' << s.y_hi << ',' << s.particles << '\n';
    }
    history_.flush();
    materials_.flush();
  }

  void snapshot(const std::string& stem, const Baseline& base) {
    const auto& ps = sim_.particles;
    const std::size_t n = ps.size();
    std::vector<double> position(2 * n), velocity(2 * n), half(2 * n);
    for (std::size_t p = 0; p < n; ++p) {
      position[2 * p] = ps.x[p], position[2 * p + 1] = ps.y[p];
      velocity[2 * p] = ps.u[p], velocity[2 * p + 1] = ps.w[p];
      half[2 * p] = ps.half_x[p], half[2 * p + 1] = ps.half_y[p];
    }
    std::vector<io::FieldView> fields{
        {"position", position.data(), n, 2, "cm"},
        {"velocity", velocity.data(), n, 2, "cm/us"},
        {"density", ps.density.data(), n, 1, "g/cm^3"},
        {"pressure", ps.pressure.data(), n, 1, "100 GPa"},
        {"specific_internal_energy", ps.energy.data(), n, 1, "cm^2/us^2"},
        {"sound_speed", ps.sound_speed.data(), n, 1, "cm/us"},
        {"mass", ps.mass.data(), n, 1, "g"},
        {"volume", ps.volume.data(), n, 1, "cm^3"},
        {"domain_half_width", half.data(), n, 2, "cm"},
        {"velocity_divergence", ps.div_n.data(), n, 1, "1/us"},
    };
    std::vector<double> labels;
    if (ps.has_labels) {  // the body force needs them to continue bit for bit
      labels.resize(2 * n);
      for (std::size_t p = 0; p < n; ++p) labels[2 * p] = ps.label_x[p], labels[2 * p + 1] = ps.label_y[p];
      fields.push_back({"initial_position", labels.data(), n, 2, "cm"});
    }
    std::vector<double> deviator, deviator_tt;
    if (ps.has_strength) {  // solids: the deviator and plastic strain are state (restart needs them)
      deviator.resize(3 * n);
      deviator_tt.resize(n);
      for (std::size_t p = 0; p < n; ++p) {
        deviator[3 * p] = ps.dev_xx[p], deviator[3 * p + 1] = ps.dev_yy[p], deviator[3 * p + 2] = ps.dev_xy[p];
        deviator_tt[p] = -(ps.dev_xx[p] + ps.dev_yy[p]);  // derived (traceless), for readers; not read back
      }
      fields.push_back({"stress_deviator", deviator.data(), n, 3, "100 GPa"});
      fields.push_back({"stress_deviator_tt", deviator_tt.data(), n, 1, "100 GPa"});
      fields.push_back({"plastic_strain", ps.plastic_strain.data(), n, 1, "1"});
      fields.push_back({"plastic_strain_rate", ps.plastic_strain_rate.data(), n, 1, "1/us"});
    }
    std::vector<io::IntFieldView> ints{{"material", ps.material.data(), n}, {"id", ps.id.data(), n}};
    if (ps.has_fields) ints.push_back({"velocity_field", ps.field.data(), n});  // contact: the body each moves with
    io::SnapshotAttributes attr;
    attr.time = sim_.time;
    attr.step = sim_.step;
    attr.revision = INCHM_GIT_REVISION;
    const auto& l = sim_.ledger;
    attr.numbers = {{"dt", sim_.dt},
                    {"ledger_boundary_work", l.boundary_work},
                    {"ledger_boundary_impulse_x", l.boundary_impulse_x},
                    {"ledger_boundary_impulse_y", l.boundary_impulse_y},
                    {"ledger_smoothing_dissipation", l.smoothing_dissipation},
                    {"ledger_smoothing_to_ledger", l.smoothing_to_ledger},
                    {"ledger_transfer_mismatch", l.transfer_mismatch},
                    {"ledger_outflow_mass", l.outflow_mass},
                    {"ledger_outflow_momentum_x", l.outflow_momentum_x},
                    {"ledger_outflow_momentum_y", l.outflow_momentum_y},
                    {"ledger_outflow_energy", l.outflow_energy},
                    {"ledger_energy_floor_added", l.energy_floor_added},
                    {"ledger_energy_floor_count", static_cast<double>(l.energy_floor_count)},
                    {"ledger_body_force_work", l.body_force_work},
                    {"ledger_body_force_impulse_x", l.body_force_impulse_x},
                    {"ledger_body_force_impulse_y", l.body_force_impulse_y},
                    {"ledger_friction_work", l.friction_work},
                    {"ledger_contact_work", l.contact_work},
                    {"ledger_contact_heat", l.contact_heat},
                    {"ledger_contact_impulse_residual", l.contact_impulse_residual},
                    {"initial_mass", base.mass},
                    {"initial_momentum_x", base.momentum_x},
                    {"initial_momentum_y", base.momentum_y},
                    {"initial_total_energy", base.energy},
                    {"momentum_scale", base.momentum_scale},
                    {"piston_offset_x_min", sim_.piston_offset[0]},
                    {"piston_offset_x_max", sim_.piston_offset[1]},
                    {"piston_offset_y_min", sim_.piston_offset[2]},
                    {"piston_offset_y_max", sim_.piston_offset[3]}};
    std::string names;
    for (const auto& m : sim_.materials) names += (names.empty() ? "" : ",") + m.name;
    attr.strings = {{"materials", names}, {"geometry", sim_.geometry.name()}};
    const std::string file = stem + ".h5";
    io::write_snapshot(dir_ / "fields" / file, attr, fields, ints);
    io::XdmfEntry entry{"fields/" + file, sim_.time, n, {}, {"material", "id"}};
    for (const auto& f : fields)
      if (f.name != "position") entry.fields.emplace_back(f.name, f.components);
    if (stem.rfind("failure", 0) != 0) {
      xdmf_.push_back(entry);
      io::write_xdmf(dir_ / "fields.xdmf", xdmf_);
    }
  }

  const fs::path& dir() const { return dir_; }

 private:
  fs::path dir_;
  const Simulation& sim_;
  std::ofstream history_, materials_;
  std::vector<io::XdmfEntry> xdmf_;
};

/// Snapshot times from the scene, sorted, within (start, end].
std::vector<double> output_times(const scene::Scene& s, double start) {
  std::set<double> times;
  const double end = s.run.real("end_time");
  for (double t : s.output.reals("times"))
    if (t > start && t <= end) times.insert(t);
  const double every = s.output.real("interval");
  if (every > 0)
    for (long k = 1; k * every <= end * (1 + 1e-12); ++k)
      if (k * every > start) times.insert(std::min(k * every, end));
  return {times.begin(), times.end()};
}

/// Read particles from a snapshot. A restart (with_ledger) also resumes the ledger, the
/// conservation baseline and the pistons; an initial state only brings the particles.
void restore(Simulation& sim, const std::string& file, Baseline& base, bool with_ledger) {
  const io::Snapshot snap = io::read_snapshot(file);
  auto& ps = sim.particles;
  const SourceLocation where{file, 0, 0};
  auto field = [&](const std::string& name, int comps) -> const std::vector<double>& {
    auto it = snap.real_fields.find(name);
    if (it == snap.real_fields.end()) throw InputError(where, "dump has no dataset '" + name + "'");
    if (snap.components.at(name) != comps)
      throw InputError(where, "dataset '" + name + "' has " + std::to_string(snap.components.at(name)) +
                                  " components, expected " + std::to_string(comps));
    return it->second;
  };
  const auto& pos = field("position", 2);
  const std::size_t n = pos.size() / 2;
  ps.resize(n);
  const auto& vel = field("velocity", 2);
  const auto& half = field("domain_half_width", 2);
  for (std::size_t p = 0; p < n; ++p) {
    ps.x[p] = pos[2 * p], ps.y[p] = pos[2 * p + 1];
    ps.u[p] = vel[2 * p], ps.w[p] = vel[2 * p + 1];
    ps.half_x[p] = half[2 * p], ps.half_y[p] = half[2 * p + 1];
  }
  for (auto [name, target] : {std::pair{"density", &ps.density}, std::pair{"specific_internal_energy", &ps.energy},
                              std::pair{"mass", &ps.mass}, std::pair{"volume", &ps.volume}}) {
    *target = field(name, 1);
  }
  // The last step's divergence enters the next time-step limit (viscous signal speed); a
  // restart needs it to continue bit for bit. An initial state may omit it (zero).
  if (snap.real_fields.count("velocity_divergence")) ps.div_n = field("velocity_divergence", 1);
  else if (with_ledger) throw InputError(where, "restart dump has no dataset 'velocity_divergence'");
  for (auto [name, target] : {std::pair{"material", &ps.material}, std::pair{"id", &ps.id}}) {
    auto it = snap.int_fields.find(name);
    if (it != snap.int_fields.end()) {
      *target = it->second;
    } else if (std::string(name) == "id" && !with_ledger) {
      for (std::size_t p = 0; p < n; ++p) ps.id[p] = static_cast<std::int32_t>(p);
    } else {
      throw InputError(where, std::string("dump has no dataset '") + name + "'");
    }
  }
  for (std::size_t p = 0; p < n; ++p)
    if (!(ps.mass[p] > 0 && ps.volume[p] > 0 && ps.density[p] > 0 && ps.half_x[p] > 0 && ps.half_y[p] > 0))
      throw InputError(where, "particle " + std::to_string(p) + " has a non-positive mass, volume, density or domain");
  if (ps.has_fields) {
    // Contact: which body's velocity field each particle moves on; a dump must say (it cannot
    // be recovered from the particles).
    auto it = snap.int_fields.find("velocity_field");
    if (it == snap.int_fields.end())
      throw InputError(where, "dump has no dataset 'velocity_field' (the scene has [contact]: each particle's body)");
    ps.field = it->second;
    for (auto f : ps.field)
      if (f < 0 || f >= sim.grid.fields())
        throw InputError(where, "dump's velocity_field refers to body " + std::to_string(f) + " but the scene has " +
                                    std::to_string(sim.grid.fields()));
  }
  for (auto m : ps.material)
    if (m < 0 || static_cast<std::size_t>(m) >= sim.materials.size())
      throw InputError(where, "dump refers to material " + std::to_string(m) + " but the scene has " +
                                  std::to_string(sim.materials.size()));
  if (ps.has_labels) {
    // The body force evaluates each particle at its label. A dump that has them (restarts, or
    // an initial state from another program) gives them; an initial state at t = 0 may omit
    // them (its positions are the labels); later than t = 0 they cannot be guessed.
    if (snap.real_fields.count("initial_position")) {
      const auto& lab = field("initial_position", 2);
      ps.label_x.resize(n), ps.label_y.resize(n);
      for (std::size_t p = 0; p < n; ++p) ps.label_x[p] = lab[2 * p], ps.label_y[p] = lab[2 * p + 1];
    } else if (!with_ledger && snap.attributes.time == 0.0) {
      ps.label_x = ps.x;
      ps.label_y = ps.y;
    } else {
      throw InputError(where, "the body force needs the particles' labels: dump has no dataset 'initial_position'");
    }
  }
  if (ps.has_strength) {
    // Solids: S = (xx, yy, xy), plastic strain and its rate are state; a restart needs them,
    // an initial state may omit them (unstressed, no plastic strain).
    if (snap.real_fields.count("stress_deviator")) {
      const auto& d = field("stress_deviator", 3);
      for (std::size_t p = 0; p < n; ++p)
        ps.dev_xx[p] = d[3 * p], ps.dev_yy[p] = d[3 * p + 1], ps.dev_xy[p] = d[3 * p + 2];
    } else if (with_ledger) {
      throw InputError(where, "restart dump has no dataset 'stress_deviator' (the scene has a strength model)");
    }
    for (auto [name, target] :
         {std::pair{"plastic_strain", &ps.plastic_strain}, std::pair{"plastic_strain_rate", &ps.plastic_strain_rate}}) {
      if (snap.real_fields.count(name)) *target = field(name, 1);
      else if (with_ledger) throw InputError(where, std::string("restart dump has no dataset '") + name + "'");
    }
  }
  ps.resize(n);  // work arrays
  sim.time = snap.attributes.time;
  sim.index_materials();
  sim.evaluate_eos();
  if (!with_ledger) return;
  const auto& num = snap.attributes.numbers;
  auto number = [&](const std::string& key) {
    auto it = num.find(key);
    if (it == num.end()) throw InputError(where, "restart dump lacks attribute '" + key + "'");
    return it->second;
  };
  sim.step = snap.attributes.step;
  auto& l = sim.ledger;
  l.boundary_work = number("ledger_boundary_work");
  l.boundary_impulse_x = number("ledger_boundary_impulse_x");
  l.boundary_impulse_y = number("ledger_boundary_impulse_y");
  l.smoothing_dissipation = number("ledger_smoothing_dissipation");
  l.smoothing_to_ledger = number("ledger_smoothing_to_ledger");
  l.transfer_mismatch = number("ledger_transfer_mismatch");
  l.outflow_mass = number("ledger_outflow_mass");
  l.outflow_momentum_x = number("ledger_outflow_momentum_x");
  l.outflow_momentum_y = number("ledger_outflow_momentum_y");
  l.outflow_energy = number("ledger_outflow_energy");
  l.energy_floor_added = number("ledger_energy_floor_added");
  l.energy_floor_count = static_cast<long>(number("ledger_energy_floor_count"));
  if (sim.body_force) {  // dumps of runs without a body force need not carry these
    l.body_force_work = number("ledger_body_force_work");
    l.body_force_impulse_x = number("ledger_body_force_impulse_x");
    l.body_force_impulse_y = number("ledger_body_force_impulse_y");
  }
  bool friction = false;  // likewise, dumps of runs without wall friction need not carry it
  for (const auto& b : sim.boundaries) friction = friction || b.friction > 0.0;
  if (friction) l.friction_work = number("ledger_friction_work");
  if (sim.settings.contact) {  // likewise for contact
    l.contact_work = number("ledger_contact_work");
    l.contact_heat = number("ledger_contact_heat");
    l.contact_impulse_residual = number("ledger_contact_impulse_residual");
  }
  base.mass = number("initial_mass");
  base.momentum_x = number("initial_momentum_x");
  base.momentum_y = number("initial_momentum_y");
  base.energy = number("initial_total_energy");
  base.momentum_scale = number("momentum_scale");
  sim.piston_offset = {number("piston_offset_x_min"), number("piston_offset_x_max"), number("piston_offset_y_min"),
                       number("piston_offset_y_max")};
}

std::string format_seconds(double s) {
  char buf[32];
  if (s < 120) std::snprintf(buf, sizeof buf, "%.0f s", s);
  else if (s < 7200) std::snprintf(buf, sizeof buf, "%.1f min", s / 60);
  else std::snprintf(buf, sizeof buf, "%.1f h", s / 3600);
  return buf;
}

}  // namespace

int run_scene(const scene::Scene& scene, const RunOptions& options) {
  if (options.threads > 0) omp_set_num_threads(options.threads);
  const int threads = omp_get_max_threads();
  Simulation sim(scene);
  Baseline base;
  if (!options.restart_file.empty()) restore(sim, options.restart_file, base, true);
  else if (!options.initial_state.empty()) restore(sim, options.initial_state, base, false);
  else seed_particles(sim);
  const auto start_sums = conserved_sums(sim.particles, static_cast<int>(sim.materials.size())).back();
  if (options.restart_file.empty()) {
    base = {start_sums.mass, start_sums.momentum_x, start_sums.momentum_y, start_sums.total_energy(), 0};
    for (std::size_t p = 0; p < sim.particles.size(); ++p)
      base.momentum_scale +=
          sim.particles.mass[p] * (std::hypot(sim.particles.u[p], sim.particles.w[p]) + sim.particles.sound_speed[p]);
  }
  // Monitors measure from the state this run starts from (a restart starts them afresh).
  auto monitors = make_monitors(scene, sim);
  for (auto& m : monitors) m->start(sim);

  OutputFolder out(options.out_dir, sim);
  const std::string plan_text = describe(sim.plan);
  {
    std::ostringstream eff;
    eff << scene.effective_toml() << "\n[provenance]\nrevision = \"" << INCHM_GIT_REVISION << "\"\nversion = \""
        << INCHM_VERSION << "\"\nthreads = " << threads << "\nparticles = " << sim.particles.size() << "\nrestart = \""
        << options.restart_file << "\"\ninitial_state = \"" << options.initial_state << "\"\nstep_plan = [";
    for (std::size_t k = 0; k < sim.plan.size(); ++k) eff << (k ? ", " : "") << '"' << sim.plan[k].name << '"';
    eff << "]\n";
    io::write_text_atomically(out.dir() / "effective_scene.toml", eff.str());
  }
  std::vector<double> stage_seconds(sim.plan.size(), 0.0);
  auto write_summary = [&](const std::string& status, const std::string& message, double wall, long steps_taken,
                           const Balance& bal) {
    const auto sums = conserved_sums(sim.particles, static_cast<int>(sim.materials.size()));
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
    const auto& l = sim.ledger;
    const double particle_steps = static_cast<double>(sim.particles.size()) * static_cast<double>(steps_taken);
    io::JsonObject j;
    j.add("status", status)
        .add("message", message)
        .add("scene", scene.file)
        .add("revision", INCHM_GIT_REVISION)
        .add("threads", threads)
        .add("steps", sim.step)
        .add("time", sim.time)
        .add("end_time", scene.run.real("end_time"))
        .add("wall_seconds", wall)
        .add("particles", static_cast<long>(sim.particles.size()))
        .add("particle_steps_per_second", wall > 0 ? particle_steps / wall : 0.0)
        .add("peak_memory_bytes", peak_memory_bytes())
        .add("mass_error_rel", bal.mass_error_rel)
        .add("momentum_error", bal.momentum_error)
        .add("momentum_scale", base.momentum_scale)
        .add("energy_error_rel", bal.energy_error_rel)
        .add("ledger", io::JsonObject()
                           .add("initial_total_energy", base.energy)
                           .add("boundary_work", l.boundary_work)
                           .add("boundary_impulse_x", l.boundary_impulse_x)
                           .add("boundary_impulse_y", l.boundary_impulse_y)
                           .add("smoothing_dissipation", l.smoothing_dissipation)
                           .add("smoothing_to_ledger", l.smoothing_to_ledger)
                           .add("transfer_mismatch", l.transfer_mismatch)
                           .add("outflow_mass", l.outflow_mass)
                           .add("outflow_energy", l.outflow_energy)
                           .add("energy_floor_added", l.energy_floor_added)
                           .add("energy_floor_count", l.energy_floor_count)
                           .add("body_force_work", l.body_force_work)
                           .add("body_force_impulse_x", l.body_force_impulse_x)
                           .add("body_force_impulse_y", l.body_force_impulse_y)
                           .add("friction_work", l.friction_work)
                           .add("contact_work", l.contact_work)
                           .add("contact_heat", l.contact_heat)
                           .add("contact_impulse_residual", l.contact_impulse_residual))
        .add("materials", per_material)
        .add("step_plan",
             [&] {
               std::vector<std::string> names;
               for (const auto& s : sim.plan) names.push_back(s.name);
               return names;
             }())
        .add("stage_seconds",
             [&] {
               // Wall seconds spent in each stage over this run (a profile); the rest of
               // wall_seconds is history rows, monitors and output.
               io::JsonObject t;
               for (std::size_t k = 0; k < sim.plan.size(); ++k) t.add(sim.plan[k].name, stage_seconds[k]);
               return t;
             }())
        .add("metrics", [&] {
          io::JsonObject metrics;
          for (const auto& m : monitors) metrics.add(m->name(), m->metrics());
          return metrics;
        }());
    io::write_text_atomically(out.dir() / "summary.json", j.str() + "\n");
  };

  if (!options.quiet)
    std::cerr << "inchm: " << scene.file << ", " << sim.particles.size() << " particles, " << threads
              << " thread(s)\nstep plan:\n"
              << plan_text;
  write_summary("running", "", 0.0, 0, Balance{});

  const double end_time = scene.run.real("end_time");
  const long max_steps = scene.run.integer("max_steps");
  const long history_every = scene.output.integer("history_interval");
  const double min_dt_fraction = scene.run.real("min_dt_fraction");
  const double progress_every = scene.run.real("progress_interval");  // [us] of wall-clock time
  const auto times = output_times(scene, sim.time);
  std::size_t next_output = 0;
  int snapshot_count = 0;
  auto snapshot_name = [&] {
    char buf[32];
    std::snprintf(buf, sizeof buf, "snapshot_%05d", snapshot_count++);
    return std::string(buf);
  };

  const auto wall_start = Clock::now();
  auto last_progress = wall_start;
  auto elapsed = [&] { return std::chrono::duration<double>(Clock::now() - wall_start).count(); };
  const long first_step = sim.step;
  Balance bal = balance(start_sums, sim.ledger, base);
  out.history_row(conserved_sums(sim.particles, static_cast<int>(sim.materials.size())), bal);
  out.snapshot(snapshot_name(), base);  // snapshot_00000: the state the run starts from

  std::string status = "ok", message = "reached end_time";
  int exit_code = kExitOk;
  double first_dt = 0;
  try {
    // The first step's limit needs the divergence of the initial flow (converging flows
    // start compressing at once): take it from the same node velocities the step will use.
    // A restart has the last step's divergence from its dump, as the interrupted run had.
    if (options.restart_file.empty()) {
      locate_particles(sim);
      project_to_grid(sim);
      pressure_at_n(sim);
    }
    choose_time_step(sim);
    first_dt = sim.dt_stable;
    const double tiny = 1e-12 * end_time;
    long last_row_step = sim.step;
    while (sim.time < end_time - tiny) {
      if (sim.step - first_step >= max_steps) {
        message = "stopped at max_steps";
        break;
      }
      double dt = sim.dt_stable;
      if (!(dt >= min_dt_fraction * first_dt) || !std::isfinite(dt)) {
        std::ostringstream os;
        os << "time step collapsed: dt = " << dt << " us at t = " << sim.time << " us, step " << sim.step
           << " (first step had " << first_dt << "; limit min_dt_fraction = " << min_dt_fraction << ")";
        throw NumericalFailure(os.str());
      }
      while (next_output < times.size() && times[next_output] <= sim.time + tiny) ++next_output;
      const double target = next_output < times.size() ? times[next_output] : end_time;
      if (sim.time + dt > target - tiny) dt = target - sim.time;
      sim.dt = dt;
      for (std::size_t k = 0; k < sim.plan.size(); ++k) {
        const double t0 = omp_get_wtime();
        sim.plan[k].run(sim);
        stage_seconds[k] += omp_get_wtime() - t0;
      }
      sim.time = (std::abs(sim.time + dt - target) <= tiny) ? target : sim.time + dt;
      ++sim.step;

      const bool at_output = next_output < times.size() && sim.time >= times[next_output] - tiny;
      const bool at_end = sim.time >= end_time - tiny;
      if ((sim.step - first_step) % history_every == 0 || at_output || at_end) {
        const auto sums = conserved_sums(sim.particles, static_cast<int>(sim.materials.size()));
        bal = balance(sums.back(), sim.ledger, base);
        out.history_row(sums, bal);
        last_row_step = sim.step;
      }
      bool monitor_stop = false;
      for (auto& m : monitors) {
        std::string why;
        if (m->after_step(sim, why) && !monitor_stop) {
          monitor_stop = true;
          message = "stopped by " + why;
        }
      }
      if (monitor_stop) break;
      if (at_output && !at_end) {
        out.snapshot(snapshot_name(), base);
        ++next_output;
      }
      if (!options.quiet &&
          std::chrono::duration<double>(Clock::now() - last_progress).count() * 1e6 >= progress_every) {
        last_progress = Clock::now();
        const double frac = sim.time / end_time;
        const double eta = frac > 0 ? elapsed() * (1 - frac) / frac : 0;
        char line[200];
        std::snprintf(line, sizeof line, "t = %.4e / %.4e us  step %ld  dt %.3e  ETA %s\n", sim.time, end_time,
                      sim.step, sim.dt, format_seconds(eta).c_str());
        std::cerr << line;
      }
    }
    if (sim.time < end_time - tiny && last_row_step != sim.step) {  // stopped early: no last row yet
      const auto sums = conserved_sums(sim.particles, static_cast<int>(sim.materials.size()));
      bal = balance(sums.back(), sim.ledger, base);
      out.history_row(sums, bal);
    }
    out.snapshot(snapshot_name(), base);
  } catch (const NumericalFailure& e) {
    status = "failed";
    message = std::string("numerical failure: ") + e.what();
    exit_code = kExitNumericalFailure;
    std::cerr << "inchm: error: " << message << "\n";
    try {
      out.snapshot("failure_" + std::to_string(sim.step), base);
      std::cerr << "inchm: last state written to " << (out.dir() / "fields").string() << "/failure_" << sim.step
                << ".h5\n";
    } catch (const std::exception& dump_error) {
      std::cerr << "inchm: could not write the last state: " << dump_error.what() << "\n";
    }
  }
  const double wall = elapsed();
  for (auto& m : monitors) {
    m->finish(sim);
    m->write_files(out.dir());
  }
  write_summary(status, message, wall, sim.step - first_step, bal);
  if (!options.quiet)
    std::cerr << "inchm: " << status << " (" << message << "), " << sim.step - first_step << " steps in "
              << format_seconds(wall) << ", energy error " << bal.energy_error_rel << ", output in "
              << out.dir().string() << "\n";
  return exit_code;
}

}  // namespace inchm
