/// @file fragments_monitor.cpp
/// @brief Monitor "fragments": the fragments of every material (solver/fracture/fragments.hpp,
/// grouped by material, a particle failed when damage >= 1), searched at the start, at every
/// output time ([output] times and interval, which the time loop lands on) and at the end; the
/// search is O(N) over all particles, so it runs at those times only, never per step.
///
/// fragments.csv: every fragment of every search (monitors/fragment_table.hpp, the same table as
/// the efp monitor's). summary.json metrics.<name>, from the last search:
/// - fragments: the number of counted fragments: not dust, mass >= min_mass;
/// - dust_fragments: the number of dust fragments (failed particles with no intact particle in
///   reach), whatever their mass;
/// - materials: per material name, {fragments, dust_fragments, mass_g}: the counts as above and
///   the mass of its counted fragments (axisymmetric: whole tori);
/// - largest: the `largest` heaviest counted fragments, heaviest first (ties: label order):
///   material, mass_g, velocity_km_s / w_km_s (momentum / mass, x and y), x_cm / y_cm (centre of
///   mass), x_min_cm / x_max_cm, particles, failed;
/// - fragments_per_search: the counted fragments of each search, with search_times_us.
/// Never ends the run.

#include "monitors/fragments_monitor.hpp"

#include <algorithm>
#include <map>

#include "monitors/fragment_table.hpp"
#include "scene/scene.hpp"
#include "sim/simulation.hpp"

namespace inchm {
namespace {

class FragmentsMonitor final : public Monitor {
 public:
  FragmentsMonitor(const scene::Block& b, const scene::Scene& scene, std::string name)
      : name_(std::move(name)), times_(scene), material_names_(scene.material_names) {
    min_mass_ = b.real("min_mass");
    largest_ = static_cast<std::size_t>(b.integer("largest"));
    options_.linking_factor = b.real("linking_factor");
    options_.face_share = b.real("face_share");
  }

  const std::string& name() const override { return name_; }

  void start(const Simulation& sim) override {
    searches_.clear();
    times_.start(sim.time);
    search(sim);
  }

  bool after_step(const Simulation& sim, std::string& why) override {
    (void)why;
    if (times_.due(sim.time)) search(sim);
    return false;
  }

  /// The search runs across the ranks (find_material_fragments): no gather.
  bool needs_every_particle(const Simulation&) const override { return false; }
  bool ends_need_every_particle() const override { return false; }

  void finish(const Simulation& sim) override {
    if (searches_.empty() || searches_.back().time != sim.time) search(sim);
  }

  io::JsonObject metrics() const override {
    io::JsonObject j;
    long counted = 0, dust = 0;
    std::vector<io::JsonObject> largest;
    io::JsonObject per_material;
    if (!searches_.empty()) {
      const auto& fr = searches_.back().found;
      std::vector<long> n(material_names_.size(), 0), n_dust(material_names_.size(), 0);
      std::vector<double> mass(material_names_.size(), 0.0);
      std::vector<std::size_t> order;
      for (std::size_t k = 0; k < fr.size(); ++k) {
        const auto g = static_cast<std::size_t>(fr[k].group);
        if (fr[k].dust) {
          ++dust, ++n_dust[g];
        } else if (counts(fr[k])) {
          ++counted, ++n[g], mass[g] += fr[k].mass;
          order.push_back(k);
        }
      }
      std::stable_sort(order.begin(), order.end(),
                       [&](std::size_t a, std::size_t b) { return fr[a].mass > fr[b].mass; });
      if (order.size() > largest_) order.resize(largest_);
      for (std::size_t k : order) {
        const auto& f = fr[k];
        largest.push_back(io::JsonObject()
                              .add("material", material_names_[static_cast<std::size_t>(f.group)])
                              .add("mass_g", f.mass)
                              .add("velocity_km_s", kKmPerS * f.u)
                              .add("w_km_s", kKmPerS * f.w)
                              .add("x_cm", f.x)
                              .add("y_cm", f.y)
                              .add("x_min_cm", f.x_min)
                              .add("x_max_cm", f.x_max)
                              .add("particles", f.particles)
                              .add("failed", f.failed));
      }
      for (std::size_t m = 0; m < material_names_.size(); ++m)
        per_material.add(
            material_names_[m],
            io::JsonObject().add("fragments", n[m]).add("dust_fragments", n_dust[m]).add("mass_g", mass[m]));
    }
    std::vector<double> times;
    std::vector<double> per_search;
    for (const auto& s : searches_) {
      times.push_back(s.time);
      per_search.push_back(
          static_cast<double>(std::count_if(s.found.begin(), s.found.end(), [&](const auto& f) { return counts(f); })));
    }
    j.add("fragments", counted)
        .add("dust_fragments", dust)
        .add("materials", per_material)
        .add("largest", largest)
        .add("min_mass_g", min_mass_)
        .add("search_times_us", times)
        .add("fragments_per_search", per_search)
        .add("fragments_file", "fragments.csv");
    return j;
  }

  void write_files(const std::filesystem::path& dir) const override {
    std::vector<FragmentSearch> searches;
    for (const auto& s : searches_) searches.push_back({s.time, &s.found});
    write_fragments_csv(dir / "fragments.csv", searches, material_names_);
  }

 private:
  struct Search {
    double time = 0;
    std::vector<FragmentSummary> found;
  };

  bool counts(const FragmentSummary& f) const { return !f.dust && f.mass >= min_mass_; }

  void search(const Simulation& sim) {
    searches_.push_back({sim.time, find_material_fragments(sim, options_).fragments});
  }

  std::string name_;
  OutputTimes times_;
  std::vector<std::string> material_names_;
  double min_mass_ = 0;
  std::size_t largest_ = 5;
  FragmentOptions options_;
  std::vector<Search> searches_;
};

}  // namespace

const scene::BlockSpec& fragments_monitor_spec() {
  using scene::key::quantity, scene::key::text, scene::key::choice, scene::key::integer;
  static const scene::BlockSpec s{
      "monitors (type = \"fragments\")",
      "The fragments of every material (connected pieces; failed = damage >= 1), searched at the start, the output "
      "times and the end: fragments.csv (every fragment of every search), and in summary.json metrics.<name> the "
      "count of fragments (not dust, mass >= min_mass), dust fragments, per material, and the largest fragments "
      "(mass, velocity). Definitions: solver/monitors/fragments_monitor.cpp; linking rule: "
      "solver/fracture/fragments.hpp. Never ends the run.",
      {choice("type", "", {"fragments"}, "monitor type"),
       text("name", "\"\"", "key under summary.json metrics (default: the type)"),
       quantity("min_mass", "\"0 g\"", units::mass(),
                "lighter fragments are not counted (planar: per unit depth; axisymmetric: torus mass)", ">= 0"),
       integer("largest", "5", "how many of the heaviest fragments summary.json lists", ">= 0"),
       quantity("linking_factor", "1.25", units::dimensionless(),
                "particle domains scaled about their centres by this when fragments are linked (< 2: a failed layer "
                "one particle thick separates)",
                "(1, 3]"),
       quantity("face_share", "0.25", units::dimensionless(),
                "intact neighbours link only when they share more than this of the narrower face (keeps a "
                "diagonal crack open)",
                "[0, 1)")}};
  return s;
}

std::unique_ptr<Monitor> make_fragments_monitor(const scene::Block& b, const scene::Scene& scene, const Simulation& sim,
                                                std::string name) {
  (void)sim;
  return std::make_unique<FragmentsMonitor>(b, scene, std::move(name));
}

}  // namespace inchm
