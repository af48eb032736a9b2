/// @file rod_impact.cpp
/// @brief Monitor "rod_impact": a rod (a body of one material) hitting a rigid wall — the
/// Taylor test. Measures the rod's length along the wall normal, the radius of its impact face,
/// the time of arrest and, at the end, the profile (radius against height above the wall); it
/// can end the run once the rod is at rest or has left the wall.
///
/// Definitions (all from the particles of the chosen material, domains included):
/// - length: max(a + L_a) - min(a - L_a), a the coordinate along the wall normal, L_a the
///   particle half-width along it;
/// - impact-face radius: the largest transverse extent (b + L_b) of particles whose domain
///   reaches within `face_band` cells of the wall (axisymmetric: the radius);
/// - arrest: the first time the rod's momentum towards the wall is no longer positive;
/// - stop (criterion "rest_or_rebound"), checked only after arrest: the rod is at rest
///   (kinetic energy below rest_fraction of its initial kinetic energy) or has left the wall
///   (it moves away from the wall and a gap of at least half a cell has opened). With an
///   averaging_time > 0 the run goes on for that long after the criterion is met and the
///   reported final length is the time average over that window (elastic ringing makes the
///   instantaneous length oscillate).
/// - average_over = "ringing_period": the window is one full period of the elastic ringing
///   instead (and at least averaging_time). A rod held by the wall rings about its unloaded
///   length with a period ~4 L / c_bar (60-95 us here); the criterion is met at arrest, the
///   turning point of largest elastic compression, so a window shorter than a period averages
///   the compressed phase only and reports the rod too short (measured on the steel Taylor
///   bar: ~0.1 % of L with a 20 us window). The period is read off the momentum towards the
///   wall, which crosses zero at arrest: the window ends once it has risen above a quarter of
///   the largest momentum away from the wall seen in the window and fallen back to <= 0. A rod
///   that left the wall keeps averaging_time.
/// - peak plastic strain: the largest equivalent plastic strain of the rod's particles at the
///   end (it only grows, so the end value is the peak over the run) and where it sits, and the
///   same when the stop criterion was met (the end value also holds what the ringing adds,
///   e.g. at the corner of the impact face on the axis); -1 when the scene has no strength
///   model (the field is then not allocated).

#include <algorithm>
#include <array>
#include <cmath>
#include <fstream>
#include <limits>
#include <span>
#include <sstream>

#include "core/communicator.hpp"
#include "core/errors.hpp"
#include "io/atomic_file.hpp"
#include "monitors/monitor.hpp"
#include "monitors/rod_impact.hpp"
#include "scene/scene.hpp"
#include "sim/simulation.hpp"

namespace inchm {
namespace {

struct RodState {
  double length = 0, face_radius = 0, gap = 0;
  double momentum_to_wall = 0, kinetic = 0;
  double max_radius = 0;
};

class RodImpact final : public Monitor {
 public:
  RodImpact(const scene::Block& b, const scene::Scene& scene, const Simulation& sim, std::string name)
      : name_(std::move(name)) {
    const std::string& mat = b.text("material");
    if (!mat.empty()) {
      const auto it = std::find(scene.material_names.begin(), scene.material_names.end(), mat);
      if (it == scene.material_names.end()) b.fail("material", "no material named '" + mat + "'");
      material_ = static_cast<int>(it - scene.material_names.begin());
    }
    const std::string& wall = b.text("wall");
    const scene::Side side = wall == "x_min"   ? scene::Side::XMin
                             : wall == "x_max" ? scene::Side::XMax
                             : wall == "y_min" ? scene::Side::YMin
                                               : scene::Side::YMax;
    if (scene.side(side).kind != scene::BoundaryKind::Wall)
      b.fail("wall", "boundaries." + wall + " must be \"wall\" for a rod_impact monitor");
    axis_ = (side == scene::Side::XMin || side == scene::Side::XMax) ? 0 : 1;
    towards_ = (side == scene::Side::XMin || side == scene::Side::YMin) ? -1.0 : 1.0;
    wall_ = side == scene::Side::XMin   ? scene.x_min
            : side == scene::Side::XMax ? scene.x_max
            : side == scene::Side::YMin ? scene.y_min
                                        : scene.y_max;
    stop_ = b.text("stop") == "rest_or_rebound";
    rest_fraction_ = b.real("rest_fraction");
    averaging_time_ = b.real("averaging_time");
    ringing_period_ = b.text("average_over") == "ringing_period";
    face_band_ = b.real("face_band") * scene.cell;
    cell_ = scene.cell;
    (void)sim;
  }

  const std::string& name() const override { return name_; }
  /// Sums and extremes of the rod's particles, combined over the ranks here.
  bool needs_every_particle(const Simulation&) const override { return false; }
  // measure, profile and peak_plastic combine their rank's particles over particle_comm.
  bool ends_need_every_particle() const override { return false; }

  void start(const Simulation& sim) override {
    const RodState s = measure(sim);
    initial_length_ = s.length;
    initial_kinetic_ = s.kinetic;
    initial_momentum_ = s.momentum_to_wall;
    last_ = s;
    last_time_ = sim.time;
    if (s.momentum_to_wall <= 0) arrest_time_ = sim.time;  // e.g. a restart after arrest
  }

  bool after_step(const Simulation& sim, std::string& why) override {
    const RodState s = measure(sim);
    const double t = sim.time, dt = t - last_time_;
    const double previous_momentum = last_.momentum_to_wall;
    last_time_ = t;
    last_ = s;
    peak_face_radius_ = std::max(peak_face_radius_, s.face_radius);
    const bool arrested_now = arrest_time_ < 0 && s.momentum_to_wall <= 0;
    if (arrested_now) arrest_time_ = t;
    if (stop_time_ < 0 && arrest_time_ >= 0) {
      if (s.kinetic < rest_fraction_ * initial_kinetic_) {
        stop_time_ = t;
        stop_reason_ = "at rest (kinetic energy below rest_fraction of the initial)";
      } else if (s.momentum_to_wall < 0 && s.gap >= 0.5 * cell_) {
        stop_time_ = t;
        stop_reason_ = "left the wall (moving away, gap of half a cell)";
        left_wall_ = true;
      }
      if (stop_time_ == t) {
        length_at_stop_ = s.length;
        radius_at_stop_ = s.face_radius;
        plastic_at_stop_ = peak_plastic(sim);
      }
    }
    // The averaging window opens at the criterion; for a ringing period it opens at a
    // downward zero crossing of the momentum towards the wall (the arrest itself, or the next
    // one if the criterion was met later), so that it spans exactly one period.
    if (stop_time_ >= 0 && window_start_ < 0) {
      const bool crossing = arrested_now || (previous_momentum > 0 && s.momentum_to_wall <= 0);
      if (!ringing_period_ || left_wall_ || crossing) {
        window_start_ = t;
        window_min_ = window_max_ = s.length;
      }
    }
    if (window_start_ >= 0 && t > window_start_) {
      window_time_ += dt;
      window_length_ += dt * s.length;
      window_radius_ += dt * s.face_radius;
      window_min_ = std::min(window_min_, s.length);
      window_max_ = std::max(window_max_, s.length);
      // One period: the momentum goes positive and back to <= 0. The hysteresis against
      // jitter at the crossing scales with the ringing itself: a quarter of the largest
      // momentum away from the wall seen in the window (1e-4 of the initial momentum at
      // least). A fixed 1 % of the initial momentum was more than a slow, heavily deformed
      // rod rings with (copper 0.250 km/s at 0.02 cm never closed its window).
      ringing_amplitude_ = std::max(ringing_amplitude_, -s.momentum_to_wall);
      const double hysteresis = std::max(0.25 * ringing_amplitude_, 1e-4 * std::abs(initial_momentum_));
      if (s.momentum_to_wall > hysteresis) rebounded_ = true;
      if (rebounded_ && s.momentum_to_wall <= 0) period_done_ = true;
    }
    rows_.push_back({t, s.length, s.face_radius, s.momentum_to_wall, s.kinetic});
    const bool window_done =
        window_start_ >= 0 && t >= window_start_ + averaging_time_ && (!ringing_period_ || left_wall_ || period_done_);
    if (stop_ && window_done) {
      why = "monitor " + name_ + ": rod " + stop_reason_;
      return true;
    }
    return false;
  }

  void finish(const Simulation& sim) override {
    profile_ = profile(sim);
    plastic_ = peak_plastic(sim);
  }

  io::JsonObject metrics() const override {
    const bool stopped = stop_time_ >= 0;
    const bool averaged = stopped && window_time_ > 0;
    io::JsonObject j;
    j.add("initial_length_cm", initial_length_)
        .add("final_length_cm", averaged ? window_length_ / window_time_ : (stopped ? length_at_stop_ : last_.length))
        .add("final_length_at_stop_cm", stopped ? length_at_stop_ : last_.length)
        .add("final_length_window_min_cm", averaged ? window_min_ : (stopped ? length_at_stop_ : last_.length))
        .add("final_length_window_max_cm", averaged ? window_max_ : (stopped ? length_at_stop_ : last_.length))
        .add("final_face_radius_cm",
             averaged ? window_radius_ / window_time_ : (stopped ? radius_at_stop_ : last_.face_radius))
        .add("peak_face_radius_cm", peak_face_radius_)
        .add("final_max_radius_cm", last_.max_radius)
        .add("time_of_arrest_us", arrest_time_)
        .add("stop_time_us", stop_time_)
        .add("averaging_start_us", window_start_)
        .add("averaging_time_us", window_time_)
        .add("average_over", ringing_period_ ? std::string("ringing_period") : std::string("time"))
        .add("ringing_period_complete", period_done_)
        .add("criterion_met", stopped)
        .add("stop_reason", stopped ? stop_reason_ : std::string("criterion not met before the end of the run"))
        .add("peak_plastic_strain", plastic_[0])
        .add("peak_plastic_strain_height_cm", plastic_[1])
        .add("peak_plastic_strain_radius_cm", plastic_[2])
        .add("peak_plastic_strain_at_stop", plastic_at_stop_[0])
        .add("final_kinetic_fraction", initial_kinetic_ > 0 ? last_.kinetic / initial_kinetic_ : 0.0)
        .add("profile_file", "rod_profile.csv")
        .add("history_file", "rod_history.csv");
    return j;
  }

  void write_files(const std::filesystem::path& dir) const override {
    std::ostringstream p;
    p << "# rod profile at the end: height above the wall (bin centre) and the largest transverse extent of the\n"
         "# particle domains in that bin (axisymmetric: radius), bins one cell wide [cm]\nheight_cm,radius_cm\n";
    p.precision(9);
    for (const auto& [h, r] : profile_) p << h << "," << r << "\n";
    io::write_text_atomically(dir / "rod_profile.csv", p.str());
    std::ostringstream h;
    h << "time_us,length_cm,face_radius_cm,momentum_to_wall,kinetic_energy\n";
    h.precision(12);
    for (const auto& r : rows_) h << r[0] << "," << r[1] << "," << r[2] << "," << r[3] << "," << r[4] << "\n";
    io::write_text_atomically(dir / "rod_history.csv", h.str());
  }

 private:
  bool mine(const ParticleStore& ps, std::size_t p) const { return material_ < 0 || ps.material[p] == material_; }

  RodState measure(const Simulation& sim) const {
    const ParticleStore& ps = sim.particles;
    const auto& a = axis_ == 0 ? ps.x : ps.y;
    const auto& b = axis_ == 0 ? ps.y : ps.x;
    const auto& la = axis_ == 0 ? ps.half_x : ps.half_y;
    const auto& lb = axis_ == 0 ? ps.half_y : ps.half_x;
    const auto& va = axis_ == 0 ? ps.u : ps.w;
    double lo = std::numeric_limits<double>::max(), hi = -lo, near = lo;
    RodState s;
    for (std::size_t p = 0; p < ps.size(); ++p) {
      if (!mine(ps, p)) continue;
      lo = std::min(lo, a[p] - la[p]);
      hi = std::max(hi, a[p] + la[p]);
      const double distance = towards_ < 0 ? (a[p] - la[p]) - wall_ : wall_ - (a[p] + la[p]);
      near = std::min(near, distance);
      s.momentum_to_wall += ps.mass[p] * va[p] * towards_;
      s.kinetic += 0.5 * ps.mass[p] * (ps.u[p] * ps.u[p] + ps.w[p] * ps.w[p]);
      s.max_radius = std::max(s.max_radius, b[p] + lb[p]);
    }
    const Communicator& comm = sim.particle_comm();  // one rank unless the particles are spread
    if (comm.distributed()) {
      std::array<double, 2> sums{s.momentum_to_wall, s.kinetic}, lows{lo, near}, highs{hi, s.max_radius};
      comm.sum(std::span<double>(sums));
      comm.min(std::span<double>(lows));
      comm.max(std::span<double>(highs));
      s.momentum_to_wall = sums[0], s.kinetic = sums[1], lo = lows[0], near = lows[1], hi = highs[0];
      s.max_radius = highs[1];
    }
    for (std::size_t p = 0; p < ps.size(); ++p) {
      if (!mine(ps, p)) continue;
      const double distance = towards_ < 0 ? (a[p] - la[p]) - wall_ : wall_ - (a[p] + la[p]);
      if (distance <= near + face_band_) s.face_radius = std::max(s.face_radius, b[p] + lb[p]);
    }
    s.face_radius = comm.max(s.face_radius);
    s.length = hi - lo;
    s.gap = near;
    return s;
  }

  /// {peak equivalent plastic strain, its height above the wall, its radius}; {-1, 0, 0}
  /// without a strength model (plastic_strain is allocated only for solids).
  std::array<double, 3> peak_plastic(const Simulation& sim) const {
    const ParticleStore& ps = sim.particles;
    std::array<double, 3> out{-1.0, 0.0, 0.0};
    if (!ps.has_strength || ps.plastic_strain.size() != ps.size()) return out;
    const auto& a = axis_ == 0 ? ps.x : ps.y;
    const auto& b = axis_ == 0 ? ps.y : ps.x;
    for (std::size_t p = 0; p < ps.size(); ++p) {
      if (!mine(ps, p) || !(ps.plastic_strain[p] > out[0])) continue;
      out = {ps.plastic_strain[p], std::abs(a[p] - wall_), b[p]};
    }
    const Communicator& comm = sim.particle_comm();
    if (!comm.distributed()) return out;
    // The largest over the ranks; a tie goes to the lowest rank.
    const std::vector<double> all = comm.all_gather(std::span<const double>(out));
    out = {all[0], all[1], all[2]};
    for (std::size_t k = 3; k + 2 < all.size(); k += 3)
      if (all[k] > out[0]) out = {all[k], all[k + 1], all[k + 2]};
    return out;
  }

  std::vector<std::pair<double, double>> profile(const Simulation& sim) const {
    const ParticleStore& ps = sim.particles;
    const auto& a = axis_ == 0 ? ps.x : ps.y;
    const auto& b = axis_ == 0 ? ps.y : ps.x;
    const auto& lb = axis_ == 0 ? ps.half_y : ps.half_x;
    std::vector<double> radius;
    for (std::size_t p = 0; p < ps.size(); ++p) {
      if (!mine(ps, p)) continue;
      const double height = std::abs(a[p] - wall_);
      const auto bin = static_cast<std::size_t>(height / cell_);
      if (bin >= radius.size()) radius.resize(bin + 1, 0.0);
      radius[bin] = std::max(radius[bin], b[p] + lb[p]);
    }
    const Communicator& comm = sim.particle_comm();
    radius.resize(static_cast<std::size_t>(comm.max(static_cast<long>(radius.size()))), 0.0);
    comm.max(std::span<double>(radius));
    std::vector<std::pair<double, double>> out;
    for (std::size_t k = 0; k < radius.size(); ++k)
      if (radius[k] > 0) out.emplace_back((static_cast<double>(k) + 0.5) * cell_, radius[k]);
    return out;
  }

  std::string name_;
  int material_ = -1;
  int axis_ = 0;
  double towards_ = -1, wall_ = 0, cell_ = 1;
  bool stop_ = true;
  double rest_fraction_ = 0.01, averaging_time_ = 0, face_band_ = 0;
  double initial_length_ = 0, initial_kinetic_ = 0, initial_momentum_ = 0;
  bool ringing_period_ = false, left_wall_ = false, rebounded_ = false, period_done_ = false;
  double ringing_amplitude_ = 0;  ///< largest momentum away from the wall in the window
  double arrest_time_ = -1, stop_time_ = -1, window_start_ = -1, last_time_ = 0;
  double length_at_stop_ = 0, radius_at_stop_ = 0, peak_face_radius_ = 0;
  double window_time_ = 0, window_length_ = 0, window_radius_ = 0, window_min_ = 0, window_max_ = 0;
  std::string stop_reason_;
  RodState last_;
  std::vector<std::array<double, 5>> rows_;
  std::vector<std::pair<double, double>> profile_;
  std::array<double, 3> plastic_{-1.0, 0.0, 0.0}, plastic_at_stop_{-1.0, 0.0, 0.0};
};

}  // namespace

const scene::BlockSpec& rod_impact_spec() {
  using scene::key::choice, scene::key::quantity, scene::key::text;
  static const scene::BlockSpec s{
      "monitors (type = \"rod_impact\")",
      "A rod hitting a rigid wall (Taylor test): length along the wall normal, impact-face radius, time of arrest, "
      "final profile (rod_profile.csv) and history (rod_history.csv); summary.json metrics.<name>. Can end the run "
      "once the rod is at rest or has left the wall (checked after arrest, i.e. once its momentum towards the wall "
      "is no longer positive).",
      {choice("type", "", {"rod_impact"}, "monitor type"),
       text("name", "\"\"", "key under summary.json metrics (default: the type)"),
       text("material", "\"\"", "material whose particles form the rod (empty: all particles)"),
       choice("wall", "\"x_min\"", {"x_min", "x_max", "y_min", "y_max"}, "side of the grid the rod hits (a wall)"),
       choice(
           "stop", "\"rest_or_rebound\"", {"rest_or_rebound", "never"},
           "end the run when the rod is at rest (kinetic energy < rest_fraction of the initial) or has left the wall "
           "(moving away with a gap of half a cell), plus averaging_time; never: run to end_time"),
       quantity("rest_fraction", "0.01", units::dimensionless(),
                "kinetic-energy fraction below which the rod is at rest", "(0, 1)"),
       quantity("averaging_time", "0", units::time(),
                "after the stop criterion, run this long and report the time-averaged length (elastic ringing)",
                ">= 0"),
       choice("average_over", "\"time\"", {"time", "ringing_period"},
              "time: average over averaging_time; ringing_period: over one full period of the rod's elastic ringing "
              "against the wall (until its momentum towards the wall has turned positive and back), at least "
              "averaging_time (a rod that left the wall: averaging_time)"),
       quantity("face_band", "2", units::dimensionless(),
                "particles whose domain reaches within this many cells of the wall form the impact face", ">= 0")}};
  return s;
}

std::unique_ptr<Monitor> make_rod_impact(const scene::Block& b, const scene::Scene& scene, const Simulation& sim,
                                         std::string name) {
  return std::make_unique<RodImpact>(b, scene, sim, std::move(name));
}

}  // namespace inchm
