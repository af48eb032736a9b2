/// @file efp.cpp
/// @brief Monitor "efp": a penetrator (one material) hitting a target plate (another) along
/// +x — the EFP perforation case. Axisymmetric: x is the axis, y the radius. Fragments are the
/// connected pieces of each material (solver/fracture/fragments.hpp, grouped by material, a
/// particle failed when damage >= 1).
///
/// Faces: the target's initial front and rear faces are min(x - L_x) and max(x + L_x) of the
/// target particles at start() (the state the run starts from; a restart starts monitors
/// afresh, so a restarted run gives `front_face` / `rear_face` in the scene instead).
///
/// Measured at every output time ([output] times and interval, as the driver lands on them),
/// at the start and at the end (the fragment search is O(N) over all particles: once per output
/// time, not per step):
/// - fragments.csv: one row per fragment of every material;
/// - main body: the target's heaviest non-dust fragment;
/// - rear fragments: fragments of mass >= min_fragment_mass, of the target other than its main
///   body or of the penetrator (dust included), whose centre of mass lies past the rear face
///   and whose axial centre-of-mass velocity u exceeds arrest_speed; fastest first;
/// - perforated: there is a rear fragment (in summary.json: at the end; the first output time
///   at which one was seen is perforation_time_us);
/// - hole: the intact (damage < 1) target particles (hole_material = "fragments": every target
///   particle of a non-dust fragment, i.e. failed particles still attached to intact material
///   too) with centres in axial slices one cell
///   wide through the plate's initial thickness [front, rear); in each slice the smallest
///   radius of intact material, min(|y - axis| - L_y) (the inner edge of the domains); the hole
///   diameter is the minimum over the slices of twice that (the channel's narrowest diameter:
///   0 until a channel goes through the whole plate), the entrance diameter that of the first
///   slice (at the front face). The axis is y = y_min when the grid's y_min side is an axis or
///   a symmetry plane (or the geometry is axisymmetric); otherwise (a full planar plate) the
///   line y = the penetrator's initial centre of mass, and the hole width is the sum of the
///   smallest distances above and below it. A slice without intact target material does not
///   count; none anywhere gives null. efp_hole.csv: the final profile (slice centre, radius).
///   A plate that is not perforated has a hole diameter of 0 (intact material on the axis
///   somewhere): its crater is the entrance diameter (the paper's "hole diameter 1.5 cm" of the
///   4.2 cm plate is a crater). With the default, failed material (a cracked zone, the spall
///   near the axis) counts as open: the channel can look through before the last intact layer
///   is pushed out; hole_material = "fragments" counts it as closed while it hangs on.
/// - residual velocity: the axial centre-of-mass velocity of the penetrator's heaviest fragment
///   at the end.
/// Every step (cheap: loops over the penetrator's and the target's particle lists):
/// - penetrator centre-of-mass velocity (axisymmetric, or mirrored about y_min: its axial part
///   only, the radial one cancels with the mirror image) and tip position max(x + L_x);
///   penetration depth: the largest tip - front face over the run (all penetrator particles);
/// - arrest: the penetrator's centre-of-mass speed and every particle speed |v| of the target's
///   main body are below arrest_speed; arrest_time_us is the start of the last stretch of steps
///   during which that held up to the end (null if it does not hold at the end). The main body's
///   particles are those of the latest fragment search (by particle id), so a piece that breaks
///   off between two output times counts until the next one: arrest can come late by up to one
///   output interval, never early. efp.csv has these per-step values.

#include "monitors/efp.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <span>
#include <sstream>

#include "core/communicator.hpp"
#include "fracture/fragments.hpp"
#include "io/atomic_file.hpp"
#include "monitors/fragment_table.hpp"
#include "scene/scene.hpp"
#include "sim/simulation.hpp"

namespace inchm {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNull = std::numeric_limits<double>::quiet_NaN();  ///< written as null in summary.json

/// A set of particle ids on every rank, from each rank's members: gathered as runs of
/// consecutive ids (a piece of a seeded body is mostly runs: few of them), looked up in a bit
/// table over the ids (N / 8 bytes, not the members' fields).
class IdSet {
 public:
  /// The set of every rank's `ids` (collective over `comm`).
  void assign(const Communicator& comm, std::vector<std::int32_t> ids) {
    std::sort(ids.begin(), ids.end());
    std::vector<std::int32_t> runs;  // (first, last) pairs
    for (std::size_t a = 0; a < ids.size();) {
      std::size_t b = a + 1;
      while (b < ids.size() && ids[b] == ids[b - 1] + 1) ++b;
      runs.insert(runs.end(), {ids[a], ids[b - 1]});
      a = b;
    }
    const std::vector<std::int32_t> all =
        comm.distributed() ? comm.all_gather(std::span<const std::int32_t>(runs)) : runs;
    std::int32_t largest = -1;
    for (std::size_t k = 1; k < all.size(); k += 2) largest = std::max(largest, all[k]);
    bits_.assign(static_cast<std::size_t>(largest + 1) / 64 + 1, 0);
    for (std::size_t k = 0; k + 1 < all.size(); k += 2)
      for (auto id = static_cast<std::size_t>(all[k]); id <= static_cast<std::size_t>(all[k + 1]); ++id)
        bits_[id / 64] |= std::uint64_t{1} << (id % 64);
  }
  bool contains(std::int32_t id) const {
    const auto i = static_cast<std::size_t>(id);
    return i / 64 < bits_.size() && ((bits_[i / 64] >> (i % 64)) & 1u) != 0;
  }

 private:
  std::vector<std::uint64_t> bits_;
};

/// The results of one fragment search with what the monitor derives from it.
struct Sample {
  double time = 0;
  Fragments fragments;
  int main = -1;                                   ///< label of the target's main body (-1: no target fragment)
  int penetrator_main = -1;                        ///< label of the penetrator's heaviest fragment
  std::vector<int> rear;                           ///< labels of the rear fragments, fastest first
  double hole = kNull, entrance = kNull;           ///< [cm]
  std::vector<std::pair<double, double>> profile;  ///< (slice centre, smallest radius) [cm]
};

class Efp final : public Monitor {
 public:
  Efp(const scene::Block& b, const scene::Scene& scene, const Simulation& sim, std::string name)
      : name_(std::move(name)), times_(scene) {
    penetrator_ = material_index(b, scene, "penetrator");
    target_ = material_index(b, scene, "target");
    if (penetrator_ == target_) b.fail("target", "the target must be another material than the penetrator");
    arrest_speed_ = b.real("arrest_speed");
    min_mass_ = b.real("min_fragment_mass");
    options_.linking_factor = b.real("linking_factor");
    options_.face_share = b.real("face_share");
    front_given_ = b.was_given("front_face");
    rear_given_ = b.was_given("rear_face");
    front_ = b.real("front_face");
    rear_ = b.real("rear_face");
    if (front_given_ && rear_given_ && !(rear_ > front_)) b.fail("rear_face", "must lie beyond front_face");
    hole_in_fragments_ = b.text("hole_material") == "fragments";
    cell_ = scene.cell;
    const auto y_min_kind = scene.side(scene::Side::YMin).kind;
    mirrored_ = sim.geometry.axisymmetric() || y_min_kind == scene::BoundaryKind::Axis ||
                y_min_kind == scene::BoundaryKind::Symmetry;
    axis_ = scene.y_min;
    material_names_ = scene.material_names;
  }

  const std::string& name() const override { return name_; }

  void start(const Simulation& sim) override {
    const ParticleStore& ps = sim.particles;
    double lo = kInf, hi = -kInf;
    for (auto p : sim.materials[static_cast<std::size_t>(target_)].particles) {
      lo = std::min(lo, ps.x[p] - ps.half_x[p]);
      hi = std::max(hi, ps.x[p] + ps.half_x[p]);
    }
    if (!front_given_) front_ = sim.particle_comm().min(lo);
    if (!rear_given_) rear_ = sim.particle_comm().max(hi);
    if (!mirrored_) axis_ = penetrator_state(sim).y;
    times_.start(sim.time);
    const PenetratorState pen = penetrator_state(sim);
    depth_ = pen.tip - front_;
    sample(sim);
    step_row(sim);
  }

  bool after_step(const Simulation& sim, std::string& why) override {
    (void)why;
    if (times_.due(sim.time)) sample(sim);
    step_row(sim);
    return false;
  }

  /// Every measurement combines the ranks' particles itself (the fragment search runs across
  /// them, find_material_fragments): no gather.
  bool needs_every_particle(const Simulation&) const override { return false; }
  bool ends_need_every_particle() const override { return false; }

  void finish(const Simulation& sim) override {
    if (samples_.empty() || samples_.back().time != sim.time) sample(sim);
    if (rows_.empty() || rows_.back()[0] != sim.time) step_row(sim);
  }

  io::JsonObject metrics() const override {
    io::JsonObject j;
    const Sample* last = samples_.empty() ? nullptr : &samples_.back();
    std::vector<io::JsonObject> rear;
    double residual = kNull, penetrator_mass = kNull, main_mass = kNull;
    long target_fragments = 0;
    if (last) {
      const auto& fr = last->fragments.fragments;
      for (int k : last->rear) {
        const auto& f = fr[static_cast<std::size_t>(k)];
        rear.push_back(io::JsonObject()
                           .add("material", material_names_[static_cast<std::size_t>(f.group)])
                           .add("mass_g", f.mass)
                           .add("velocity_km_s", kKmPerS * f.u)
                           .add("x_cm", f.x)
                           .add("dust", f.dust)
                           .add("particles", f.particles));
      }
      if (last->penetrator_main >= 0) {
        residual = kKmPerS * fr[static_cast<std::size_t>(last->penetrator_main)].u;
        penetrator_mass = fr[static_cast<std::size_t>(last->penetrator_main)].mass;
      }
      if (last->main >= 0) main_mass = fr[static_cast<std::size_t>(last->main)].mass;
      for (const auto& f : fr) target_fragments += f.group == target_ && f.mass >= min_mass_;
    }
    const bool arrested = !rows_.empty() && candidate_since_ >= 0;
    j.add("perforated", last != nullptr && !last->rear.empty())
        .add("perforation_time_us", perforation_time_ >= 0 ? perforation_time_ : kNull)
        .add("rear_fragments", rear)
        .add("hole_diameter_cm", last ? last->hole : kNull)
        .add("entrance_diameter_cm", last ? last->entrance : kNull)
        .add("penetration_depth_cm", depth_)
        .add("arrest_time_us", arrested ? candidate_since_ : kNull)
        .add("residual_velocity_km_s", residual)
        .add("penetrator_main_mass_g", penetrator_mass)
        .add("target_main_mass_g", main_mass)
        .add("target_fragments", target_fragments)
        .add("final_penetrator_speed_km_s", rows_.empty() ? kNull : rows_.back()[1])
        .add("final_target_max_speed_km_s", rows_.empty() ? kNull : rows_.back()[3])
        .add("front_face_cm", front_)
        .add("rear_face_cm", rear_)
        .add("arrest_speed_km_s", kKmPerS * arrest_speed_)
        .add("min_fragment_mass_g", min_mass_)
        .add("sample_times_us", sample_times())
        .add("fragments_file", "fragments.csv")
        .add("history_file", "efp.csv")
        .add("hole_file", "efp_hole.csv");
    return j;
  }

  void write_files(const std::filesystem::path& dir) const override {
    std::vector<FragmentSearch> searches;
    for (const auto& s : samples_) searches.push_back({s.time, &s.fragments.fragments});
    write_fragments_csv(dir / "fragments.csv", searches, material_names_);
    std::ostringstream h;
    h.precision(12);
    h << "time_us,penetrator_u_km_s,penetrator_tip_cm,target_max_speed_km_s,arrest_condition\n";
    for (const auto& r : rows_) h << r[0] << "," << r[1] << "," << r[2] << "," << r[3] << "," << r[4] << "\n";
    io::write_text_atomically(dir / "efp.csv", h.str());
    std::ostringstream p;
    p.precision(10);
    p << "# smallest radius of intact target material per axial slice (one cell wide) through the plate's initial "
         "thickness, at the end [cm]\nx_cm,radius_cm\n";
    if (!samples_.empty())
      for (const auto& [x, r] : samples_.back().profile) p << x << "," << r << "\n";
    io::write_text_atomically(dir / "efp_hole.csv", p.str());
  }

 private:
  struct PenetratorState {
    double u = 0, w = 0, y = 0, tip = -kInf, speed = 0;
  };

  static int material_index(const scene::Block& b, const scene::Scene& scene, const std::string& key) {
    const std::string& mat = b.text(key);
    const auto it = std::find(scene.material_names.begin(), scene.material_names.end(), mat);
    if (it == scene.material_names.end()) b.fail(key, "no material named '" + mat + "'");
    return static_cast<int>(it - scene.material_names.begin());
  }

  PenetratorState penetrator_state(const Simulation& sim) const {
    const ParticleStore& ps = sim.particles;
    PenetratorState s;
    double m = 0;
    for (auto p : sim.materials[static_cast<std::size_t>(penetrator_)].particles) {
      m += ps.mass[p];
      s.u += ps.mass[p] * ps.u[p];
      s.w += ps.mass[p] * ps.w[p];
      s.y += ps.mass[p] * ps.y[p];
      s.tip = std::max(s.tip, ps.x[p] + ps.half_x[p]);
    }
    const Communicator& comm = sim.particle_comm();  // one rank unless the particles are spread
    if (comm.distributed()) {
      std::array<double, 4> sums{m, s.u, s.w, s.y};
      comm.sum(std::span<double>(sums));
      m = sums[0], s.u = sums[1], s.w = sums[2], s.y = sums[3];
      s.tip = comm.max(s.tip);
    }
    if (m > 0) s.u /= m, s.w /= m, s.y /= m;
    s.speed = mirrored_ ? std::abs(s.u) : std::hypot(s.u, s.w);
    return s;
  }

  /// The per-step row: penetrator velocity and tip, the main body's fastest particle, and the
  /// arrest bookkeeping.
  void step_row(const Simulation& sim) {
    const ParticleStore& ps = sim.particles;
    const PenetratorState pen = penetrator_state(sim);
    depth_ = std::max(depth_, pen.tip - front_);
    double fastest = 0;
    for (auto p : sim.materials[static_cast<std::size_t>(target_)].particles) {
      if (main_body_.contains(ps.id[p])) fastest = std::max(fastest, std::hypot(ps.u[p], ps.w[p]));
    }
    fastest = sim.particle_comm().max(fastest);
    const bool condition = pen.speed < arrest_speed_ && fastest < arrest_speed_;
    if (!condition) candidate_since_ = -1;
    else if (candidate_since_ < 0) candidate_since_ = sim.time;
    rows_.push_back({sim.time, kKmPerS * pen.u, pen.tip, kKmPerS * fastest, condition ? 1.0 : 0.0});
  }

  void sample(const Simulation& sim) {
    const ParticleStore& ps = sim.particles;
    Sample s;
    s.time = sim.time;
    std::vector<std::uint8_t> failed;
    s.fragments = find_material_fragments(sim, options_, &failed);
    const auto& fr = s.fragments.fragments;
    double main_mass = -1, pen_mass = -1;
    for (std::size_t k = 0; k < fr.size(); ++k) {
      if (fr[k].group == target_ && !fr[k].dust && fr[k].mass > main_mass)
        main_mass = fr[k].mass, s.main = static_cast<int>(k);
      if (fr[k].group == penetrator_ && fr[k].mass > pen_mass)
        pen_mass = fr[k].mass, s.penetrator_main = static_cast<int>(k);
    }
    for (std::size_t k = 0; k < fr.size(); ++k) {
      const auto& f = fr[k];
      const bool candidate = (f.group == target_ && static_cast<int>(k) != s.main) || f.group == penetrator_;
      if (candidate && f.mass >= min_mass_ && f.x > rear_ && f.u > arrest_speed_) s.rear.push_back(static_cast<int>(k));
    }
    std::stable_sort(s.rear.begin(), s.rear.end(), [&](int a, int b) {
      return fr[static_cast<std::size_t>(a)].u > fr[static_cast<std::size_t>(b)].u;
    });
    if (!s.rear.empty() && perforation_time_ < 0) perforation_time_ = s.time;
    // The main body's particles, by id, for the per-step arrest check (a particle may change
    // ranks before the next search).
    std::vector<std::int32_t> main_ids;
    for (std::size_t p = 0; p < ps.size(); ++p)
      if (s.main >= 0 && s.fragments.label[p] == s.main) main_ids.push_back(ps.id[p]);
    main_body_.assign(sim.particle_comm(), std::move(main_ids));
    measure_hole(sim, failed, s);
    if (!samples_.empty()) {  // only the last search's labels and profile are read again
      std::vector<std::int32_t>().swap(samples_.back().fragments.label);
      std::vector<std::pair<double, double>>().swap(samples_.back().profile);
    }
    samples_.push_back(std::move(s));
  }

  void measure_hole(const Simulation& sim, const std::vector<std::uint8_t>& failed, Sample& s) const {
    const ParticleStore& ps = sim.particles;
    const auto slices = static_cast<std::size_t>(std::max(1.0, std::ceil((rear_ - front_) / cell_ - 1e-9)));
    std::vector<double> above(slices, kInf), below(slices, kInf);
    for (auto p : sim.materials[static_cast<std::size_t>(target_)].particles) {
      if (hole_in_fragments_) {
        const auto k = s.fragments.label[p];
        if (k < 0 || s.fragments.fragments[static_cast<std::size_t>(k)].dust) continue;
      } else if (!failed.empty() && failed[p]) {
        continue;
      }
      if (ps.x[p] < front_ || ps.x[p] >= rear_) continue;
      const auto k = std::min(slices - 1, static_cast<std::size_t>((ps.x[p] - front_) / cell_));
      const double r = std::max(std::abs(ps.y[p] - axis_) - ps.half_y[p], 0.0);
      auto& side = (mirrored_ || ps.y[p] >= axis_) ? above : below;
      side[k] = std::min(side[k], r);
    }
    sim.particle_comm().min(std::span<double>(above));  // each rank's particles, then over the ranks
    sim.particle_comm().min(std::span<double>(below));
    double hole = kInf;
    for (std::size_t k = 0; k < slices; ++k) {
      const double width = mirrored_ ? 2 * above[k] : above[k] + below[k];
      if (k == 0) s.entrance = std::isfinite(width) ? width : kNull;
      hole = std::min(hole, width);
      if (std::isfinite(above[k]))
        s.profile.emplace_back(front_ + (static_cast<double>(k) + 0.5) * cell_, mirrored_ ? above[k] : 0.5 * width);
    }
    s.hole = std::isfinite(hole) ? hole : kNull;
  }

  std::vector<double> sample_times() const {
    std::vector<double> t;
    for (const auto& s : samples_) t.push_back(s.time);
    return t;
  }

  std::string name_;
  int penetrator_ = 0, target_ = 1;
  double arrest_speed_ = 0.001, min_mass_ = 0.01;
  FragmentOptions options_;
  bool front_given_ = false, rear_given_ = false, mirrored_ = true, hole_in_fragments_ = false;
  double front_ = 0, rear_ = 0, axis_ = 0, cell_ = 1;
  OutputTimes times_;
  std::vector<std::string> material_names_;
  double depth_ = 0, candidate_since_ = -1, perforation_time_ = -1;
  IdSet main_body_;
  std::vector<Sample> samples_;
  std::vector<std::array<double, 5>> rows_;  ///< time, penetrator u [km/s], tip [cm], target max speed [km/s], arrest
};

}  // namespace

const scene::BlockSpec& efp_spec() {
  using scene::key::quantity, scene::key::text, scene::key::choice;
  static const scene::BlockSpec s{
      "monitors (type = \"efp\")",
      "A penetrator hitting a target plate along +x (EFP perforation; axisymmetric: x the axis): fragments "
      "(fragments.csv, at the output times, the start and the end), perforation, rear fragments, hole and entrance "
      "diameter, penetration depth, arrest time, residual velocity (summary.json metrics.<name>), penetrator "
      "history per step (efp.csv), final hole profile (efp_hole.csv). Definitions: solver/monitors/efp.cpp; "
      "linking rule: solver/fracture/fragments.hpp. Never ends the run.",
      {choice("type", "", {"efp"}, "monitor type"),
       text("name", "\"\"", "key under summary.json metrics (default: the type)"),
       text("penetrator", "", "material of the penetrator"), text("target", "", "material of the target plate"),
       quantity("arrest_speed", "\"10 m/s\"", units::velocity(),
                "arrest: penetrator centre-of-mass speed and every main-body particle speed below this; rear "
                "fragments move away (+x) faster than this",
                "> 0"),
       quantity("min_fragment_mass", "\"0.01 g\"", units::mass(),
                "lighter fragments do not count as rear fragments (axisymmetric: torus mass)", ">= 0"),
       quantity("linking_factor", "1.25", units::dimensionless(),
                "particle domains scaled about their centres by this when fragments are linked (< 2: a failed layer "
                "one particle thick separates)",
                "(1, 3]"),
       quantity("face_share", "0.25", units::dimensionless(),
                "intact neighbours link only when they share more than this of the narrower face (keeps a "
                "diagonal crack open)",
                "[0, 1)"),
       choice("hole_material", "\"intact\"", {"intact", "fragments"},
              "what lines the hole: intact target particles (damage < 1), or every target particle of a non-dust "
              "fragment (failed ones attached to intact material included)"),
       quantity("front_face", "0", units::length(),
                "the target's initial front face (default: min(x - L_x) of its particles at the start)"),
       quantity("rear_face", "0", units::length(),
                "the target's initial rear face (default: max(x + L_x) of its particles at the start)")}};
  return s;
}

std::unique_ptr<Monitor> make_efp(const scene::Block& b, const scene::Scene& scene, const Simulation& sim,
                                  std::string name) {
  return std::make_unique<Efp>(b, scene, sim, std::move(name));
}

}  // namespace inchm
