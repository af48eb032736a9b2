#include "sim/output_folder.hpp"

#include <omp.h>

#include "inchm_revision.hpp"
#include "io/atomic_file.hpp"
#include "io/snapshot.hpp"
#include "sim/gather.hpp"
#include "sim/simulation.hpp"

namespace inchm {
namespace fs = std::filesystem;

namespace {

/// The particle datasets every run writes; `keep` holds the interleaved copies.
void core_fields(const ParticleStore& ps, SnapshotFields& out) {
  const std::size_t n = ps.size();
  out.add_interleaved("position", {&ps.x, &ps.y}, "cm");
  out.add_interleaved("velocity", {&ps.u, &ps.w}, "cm/us");
  out.reals.push_back({"density", ps.density.data(), n, 1, "g/cm^3"});
  out.reals.push_back({"pressure", ps.pressure.data(), n, 1, "100 GPa"});
  out.reals.push_back({"specific_internal_energy", ps.energy.data(), n, 1, "cm^2/us^2"});
  out.reals.push_back({"sound_speed", ps.sound_speed.data(), n, 1, "cm/us"});
  out.reals.push_back({"mass", ps.mass.data(), n, 1, "g"});
  out.reals.push_back({"volume", ps.volume.data(), n, 1, "cm^3"});
  out.add_interleaved("domain_half_width", {&ps.half_x, &ps.half_y}, "cm");
  out.reals.push_back({"velocity_divergence", ps.div_n.data(), n, 1, "1/us"});
  out.ints.push_back({"material", ps.material.data(), n});
  out.ints.push_back({"id", ps.id.data(), n});
}

/// Snapshot attributes: the step, every ledger term, the baseline and the pistons (a restart
/// reads them all back: sim/restore.cpp).
io::SnapshotAttributes attributes(const Simulation& sim, const Baseline& base, const std::string& scene) {
  io::SnapshotAttributes attr;
  attr.time = sim.time;
  attr.step = sim.step;
  attr.revision = INCHM_GIT_REVISION;
  attr.numbers["dt"] = sim.dt;
  const auto& l = sim.ledger;
  for (std::size_t k = 0; k < l.terms().size(); ++k) attr.numbers["ledger_" + l.terms()[k].name] = l.values()[k];
  attr.numbers["initial_mass"] = base.mass;
  attr.numbers["initial_momentum_x"] = base.momentum_x;
  attr.numbers["initial_momentum_y"] = base.momentum_y;
  attr.numbers["initial_total_energy"] = base.energy;
  attr.numbers["momentum_scale"] = base.momentum_scale;
  const char* sides[4] = {"x_min", "x_max", "y_min", "y_max"};
  for (int s = 0; s < 4; ++s) attr.numbers[std::string("piston_offset_") + sides[s]] = sim.piston_offset[s];
  std::string names;
  for (const auto& m : sim.materials) names += (names.empty() ? "" : ",") + m.name;
  // The scene and the thread count it ran under: a restart checks what it changes (M21) and
  // says when another thread count makes it not bit for bit.
  attr.strings = {{"materials", names}, {"geometry", sim.geometry.name()}, {"scene", scene}};
  attr.numbers["threads"] = omp_get_max_threads();
  return attr;
}

}  // namespace

void OutputFolder::roots_numbers(io::SnapshotAttributes& attr) const {
  // A failure dump is written mid-step, before the ledger's increments were summed over the
  // ranks: the attributes every rank writes alike are the root's (its values plus -0.0 from the
  // others, which adds nothing, not even to the sign of a zero).
  std::vector<double> values;
  for (const auto& [key, v] : attr.numbers) values.push_back(sim_.comm().is_root() ? v : -0.0);
  sim_.comm().sum(std::span<double>(values));
  std::size_t k = 0;
  for (auto& [key, v] : attr.numbers) v = values[k++];
}

OutputFolder::OutputFolder(const fs::path& dir, Simulation& sim)
    : dir_(dir), sim_(sim), writes_(sim.comm().is_root()), effective_scene_(sim.scene().effective_toml()) {
  if (!writes_) {
    sim.comm().barrier();  // the root has emptied the folder
    return;
  }
  fs::create_directories(dir_ / "fields");
  for (const char* f : {"summary.json", "history.csv", "materials.csv", "fields.xdmf", "effective_scene.toml"})
    fs::remove(dir_ / f);
  for (const auto& e : fs::directory_iterator(dir_ / "fields"))
    if (e.path().extension() == ".h5" || e.path().extension() == ".tmp") fs::remove(e.path());
  // Headers whole (tmp + rename), then rows appended one flush each: a run killed at any moment
  // leaves tables of complete rows (a row is far smaller than the stream's buffer, so each flush
  // is one write).
  std::string header =
      "step,time,dt,mass,momentum_x,momentum_y,kinetic_energy,internal_energy,total_energy,energy_imbalance,particles";
  for (const auto& t : sim_.ledger.terms()) header += ',' + t.name;
  io::write_text_atomically(dir_ / "history.csv", header + '\n');
  io::write_text_atomically(dir_ / "materials.csv",
                            "step,time,material,mass,momentum_x,momentum_y,kinetic_energy,internal_energy,x_min,x_max,"
                            "y_min,y_max,particles\n");
  history_.open(dir_ / "history.csv", std::ios::app);
  history_.precision(17);
  materials_.open(dir_ / "materials.csv", std::ios::app);
  materials_.precision(17);
  sim.comm().barrier();
}

void OutputFolder::history_row(const std::vector<ConservedSums>& sums, const Balance& bal) {
  if (!writes_) return;
  const auto& t = sums.back();
  history_ << sim_.step << ',' << sim_.time << ',' << sim_.dt << ',' << t.mass << ',' << t.momentum_x << ','
           << t.momentum_y << ',' << t.kinetic_energy << ',' << t.internal_energy << ',' << t.total_energy() << ','
           << bal.energy_imbalance << ',' << t.particles;
  const auto& l = sim_.ledger;
  for (std::size_t k = 0; k < l.terms().size(); ++k) {
    if (l.terms()[k].count) history_ << ',' << static_cast<long>(l.values()[k]);
    else history_ << ',' << l.values()[k];
  }
  history_ << '\n';
  for (std::size_t m = 0; m + 1 < sums.size(); ++m) {
    const auto& s = sums[m];
    materials_ << sim_.step << ',' << sim_.time << ',' << sim_.materials[m].name << ',' << s.mass << ',' << s.momentum_x
               << ',' << s.momentum_y << ',' << s.kinetic_energy << ',' << s.internal_energy << ',' << s.x_lo << ','
               << s.x_hi << ',' << s.y_lo << ',' << s.y_hi << ',' << s.particles << '\n';
  }
  history_.flush();
  materials_.flush();
}

void OutputFolder::snapshot(const std::string& stem, const Baseline& base) {
  const std::string file = stem + ".h5";
  SnapshotFields fields;
  std::size_t n = 0;
  if (io::kParallelSnapshots && sim_.comm().distributed()) {
    // Parallel HDF5: each rank writes a contiguous piece of the id order (sim/gather.hpp), so the
    // file is the one a gather to the root would write, and no rank holds more than its share.
    const IdRangeParticles piece(sim_, gathered_);
    core_fields(sim_.particles, fields);
    for (const auto& p : sim_.processes) p->write_fields(sim_, fields);
    io::SnapshotAttributes attr = attributes(sim_, base, effective_scene_);
    roots_numbers(attr);
    io::write_snapshot(dir_ / "fields" / file, attr, fields.reals, fields.ints, sim_.comm(),
                       {piece.range().first_row, piece.range().total_rows});
    n = piece.range().total_rows;
    if (!writes_) return;
  } else {
    const WholeParticles whole(sim_, gathered_, false);
    if (!whole.here()) return;  // this rank's particles went to the root
    core_fields(sim_.particles, fields);
    for (const auto& p : sim_.processes) p->write_fields(sim_, fields);
    io::write_snapshot(dir_ / "fields" / file, attributes(sim_, base, effective_scene_), fields.reals, fields.ints);
    n = sim_.particles.size();
  }
  // A failure dump and an event's restart dump are not part of the series.
  if (stem.rfind("failure", 0) == 0 || stem.rfind("restart", 0) == 0) return;
  // The Polyvertex connectivity (0..N-1), one small file per particle count the run has had.
  const std::string vertices = "fields/polyvertex_" + std::to_string(n) + ".h5";
  if (!fs::exists(dir_ / vertices)) io::write_vertex_file(dir_ / vertices, n);
  io::XdmfEntry entry{"fields/" + file, vertices, sim_.time, n, {}};
  for (const auto& f : fields.reals)
    if (f.name != "position") entry.fields.push_back({f.name, f.components, f.unit, false});
  for (const auto& f : fields.ints) entry.fields.push_back({f.name, 1, "1", true});
  xdmf_.push_back(entry);
  io::write_xdmf(dir_ / "fields.xdmf", xdmf_);
}

}  // namespace inchm
