#include "sim/restore.hpp"

#include <omp.h>

#include <algorithm>

#include "core/fail_together.hpp"
#include "io/snapshot.hpp"
#include "processes/process.hpp"
#include "sim/restart_policy.hpp"
#include "sim/simulation.hpp"

namespace inchm {
namespace {

/// The core particle state, checked: positive mass, volume, density and domain; known materials.
void restore_particles(Simulation& sim, const DumpReader& dump) {
  auto& ps = sim.particles;
  const std::size_t n = dump.reals("position", 2).size() / 2;
  ps.resize(n);
  dump.split("position", {&ps.x, &ps.y});
  dump.split("velocity", {&ps.u, &ps.w});
  dump.split("domain_half_width", {&ps.half_x, &ps.half_y});
  for (auto [name, target] : {std::pair{"density", &ps.density}, std::pair{"specific_internal_energy", &ps.energy},
                              std::pair{"mass", &ps.mass}, std::pair{"volume", &ps.volume}})
    *target = dump.reals(name, 1);
  // The last step's divergence enters the next time-step limit (viscous signal speed); a
  // restart needs it to continue bit for bit. An initial state may omit it (zero).
  if (dump.has("velocity_divergence")) ps.div_n = dump.reals("velocity_divergence", 1);
  else if (dump.restart()) dump.fail("restart dump has no dataset 'velocity_divergence'");
  for (auto [name, target] : {std::pair{"material", &ps.material}, std::pair{"id", &ps.id}}) {
    if (const auto* values = dump.ints(name)) *target = *values;
    else if (std::string(name) == "id" && !dump.restart())
      for (std::size_t p = 0; p < n; ++p) ps.id[p] = static_cast<std::int32_t>(dump.row(p));
    else dump.fail(std::string("dump has no dataset '") + name + "'");
  }
  for (std::size_t p = 0; p < n; ++p)
    if (!(ps.mass[p] > 0 && ps.volume[p] > 0 && ps.density[p] > 0 && ps.half_x[p] > 0 && ps.half_y[p] > 0))
      dump.fail("particle " + std::to_string(dump.row(p)) + " has a non-positive mass, volume, density or domain");
  // Every particle on this scene's grid (a restart may bring a new grid) and its domain within
  // the grid's reach (its ghost layers), as locate_particles requires of every step: the first
  // stages and the processes' restore hooks index nodes from positions before any step could
  // report a particle off the grid.
  const Grid& g = sim.grid;
  const double reach = Grid::kGhost * g.h();
  auto off_grid = [&](std::size_t p) {
    double x = ps.x[p], y = ps.y[p];  // a spherical grid's are logical (r, R0 theta), its domains too
    if (sim.geometry.spherical()) sim.geometry.logical(ps.x[p], ps.y[p], x, y);
    return !(x >= g.x_min() && x <= g.x_max() && y >= g.y_min() && y <= g.y_max() &&
             x - ps.half_x[p] >= g.x_min() - reach && x + ps.half_x[p] <= g.x_max() + reach &&
             y - ps.half_y[p] >= g.y_min() - reach && y + ps.half_y[p] <= g.y_max() + reach);
  };
  std::size_t off = 0, first = n;
  for (std::size_t p = 0; p < n; ++p)
    if (off_grid(p)) first = std::min(first, p), ++off;
  if (off)
    dump.fail(std::to_string(off) + " of " + std::to_string(n) + " particles lie outside the grid (x " +
              std::to_string(g.x_min()) + " .. " + std::to_string(g.x_max()) + ", y " + std::to_string(g.y_min()) +
              " .. " + std::to_string(g.y_max()) + " cm) or reach past its " + std::to_string(Grid::kGhost) +
              " ghost cells, the first: particle " + std::to_string(dump.row(first)) + " at (" +
              std::to_string(ps.x[first]) + ", " + std::to_string(ps.y[first]) + ") cm with half-widths (" +
              std::to_string(ps.half_x[first]) + ", " + std::to_string(ps.half_y[first]) + ") cm");
  for (auto m : ps.material)
    if (m < 0 || static_cast<std::size_t>(m) >= sim.materials.size())
      dump.fail("dump refers to material " + std::to_string(m) + " but the scene has " +
                std::to_string(sim.materials.size()));
}

/// A restart's step, ledger, baseline and pistons. Every term of the core and of the scene's
/// processes must be there; terms of processes the scene does not run may be absent.
void restore_run_state(Simulation& sim, const io::Snapshot& snap, const DumpReader& dump, Baseline& base) {
  const auto& num = snap.attributes.numbers;
  auto number = [&](const std::string& key) {
    const auto it = num.find(key);
    if (it == num.end()) dump.fail("restart dump lacks attribute '" + key + "'");
    return it->second;
  };
  sim.step = snap.attributes.step;
  auto& l = sim.ledger;
  for (std::size_t k = 0; k < l.terms().size(); ++k) {
    const auto& t = l.terms()[k];
    const bool on = t.owner.empty() || std::count(sim.process_names.begin(), sim.process_names.end(), t.owner) > 0;
    const std::string key = "ledger_" + t.name;
    if (on) l.values()[k] = number(key);
    else if (num.count(key)) l.values()[k] = num.at(key);
  }
  base.mass = number("initial_mass");
  base.momentum_x = number("initial_momentum_x");
  base.momentum_y = number("initial_momentum_y");
  base.energy = number("initial_total_energy");
  base.momentum_scale = number("momentum_scale");
  sim.piston_offset = {number("piston_offset_x_min"), number("piston_offset_x_max"), number("piston_offset_y_min"),
                       number("piston_offset_y_max")};
}

}  // namespace

/// M21: what the restart's scene changes against the dump's, and the thread count.
std::vector<std::string> restart_notes(const Simulation& sim, const io::Snapshot& snap, const DumpReader& dump,
                                       const std::string& file) {
  const auto scene = snap.attributes.strings.find("scene");
  if (scene == snap.attributes.strings.end()) dump.fail("restart dump lacks attribute 'scene' (its effective scene)");
  std::vector<std::string> notes = check_restart_changes(scene->second, sim.scene().effective_toml(), file);
  for (auto& n : notes) n = "restart changes " + n;
  const auto threads = snap.attributes.numbers.find("threads");
  if (threads != snap.attributes.numbers.end() && static_cast<int>(threads->second) != omp_get_max_threads())
    notes.push_back("restart with " + std::to_string(omp_get_max_threads()) + " thread(s), the dump was written with " +
                    std::to_string(static_cast<int>(threads->second)) +
                    ": the continuation is not bit for bit the run it continues (sums are split differently)");
  return notes;
}

std::vector<std::string> restore(Simulation& sim, const std::string& file, Baseline& base, bool restart,
                                 const io::RowSelection& keep) {
  io::Snapshot snap;
  inputs_fail_together(sim.comm(), [&] { snap = keep ? io::read_snapshot(file, keep) : io::read_snapshot(file); });
  const DumpReader dump(snap, file, restart);
  // A restart continues bit for bit only from a dump known to be whole: this binary's snapshots
  // carry a checksum (format version 2). An initial state may come from another program.
  if (restart && !snap.attributes.checksum_verified)
    dump.fail("restart dump has no checksum (format version " + std::to_string(snap.attributes.format_version) +
              "; this binary writes " + std::to_string(io::kSnapshotFormatVersion) +
              "): it was not written by inchm since 2026-12-23; start from it with --initial-state instead");
  std::vector<std::string> notes;
  if (restart) notes = restart_notes(sim, snap, dump, file);
  inputs_fail_together(sim.comm(), [&] { restore_particles(sim, dump); });
  // A process that does a collective in read_fields (the separation's fragment search) checks
  // its datasets together first.
  inputs_fail_together(sim.comm(), [&] {
    for (const auto& p : sim.processes) p->read_fields(sim, dump);
  });
  sim.particles.resize(sim.particles.size());  // work arrays
  sim.time = snap.attributes.time;
  sim.index_materials();
  sim.evaluate_eos();
  if (restart) restore_run_state(sim, snap, dump, base);
  return notes;
}

}  // namespace inchm
