/// @file fragment_table.cpp
/// @brief The fragment search, output times and fragments.csv shared by the monitors
/// (monitors/fragment_table.hpp).

#include "monitors/fragment_table.hpp"

#include <algorithm>
#include <set>
#include <sstream>

#include "core/communicator.hpp"
#include "fracture/fragments_across_ranks.hpp"
#include "io/atomic_file.hpp"
#include "scene/scene.hpp"
#include "sim/simulation.hpp"

namespace inchm {

Fragments find_material_fragments(const Simulation& sim, const FragmentOptions& options,
                                  std::vector<std::uint8_t>* failed) {
  const ParticleStore& ps = sim.particles;
  const auto damage = ps.process_fields.find("damage");
  std::vector<std::uint8_t> flags =
      damage == ps.process_fields.end() ? std::vector<std::uint8_t>{} : failed_from_damage(damage->second);
  const Communicator& comm = sim.particle_comm();
  Fragments out;
  if (!comm.distributed()) {
    out = find_fragments(fragment_input(ps, ps.material, flags), options);
  } else {  // the particles spread over the ranks: the search across them, labels of this rank's
    RankFragmentWorkspace work;
    FragmentsAcrossRanks across;
    find_fragments_across_ranks(comm, {fragment_input(ps, ps.material, flags), ps.id, 0.0}, options, work, across);
    out = std::move(across.found);
  }
  if (failed) *failed = std::move(flags);
  return out;
}

OutputTimes::OutputTimes(const scene::Scene& scene) {
  const std::set<double> unique(scene.output.reals("times").begin(), scene.output.reals("times").end());
  requested_.assign(unique.begin(), unique.end());
  interval_ = scene.output.real("interval");
  end_time_ = scene.run.real("end_time");
}

void OutputTimes::start(double start_time) {
  times_.clear();
  for (double t : requested_)
    if (t > start_time && t <= end_time_) times_.push_back(t);
  if (interval_ > 0)
    for (long k = 1; static_cast<double>(k) * interval_ <= end_time_ * (1 + 1e-12); ++k)
      if (static_cast<double>(k) * interval_ > start_time)
        times_.push_back(std::min(static_cast<double>(k) * interval_, end_time_));
  std::sort(times_.begin(), times_.end());
  times_.erase(std::unique(times_.begin(), times_.end()), times_.end());
  next_ = 0;
}

bool OutputTimes::would_be_due(double time) const {
  const double tiny = 1e-12 * end_time_;
  std::size_t next = next_;
  while (next < times_.size() && times_[next] < time - tiny) ++next;
  return next < times_.size() && time >= times_[next] - tiny;
}

bool OutputTimes::due(double time) {
  const double tiny = 1e-12 * end_time_;
  while (next_ < times_.size() && times_[next_] < time - tiny) ++next_;  // passed (a stop/restart)
  if (next_ < times_.size() && time >= times_[next_] - tiny) {
    ++next_;
    return true;
  }
  return false;
}

void write_fragments_csv(const std::filesystem::path& path, const std::vector<FragmentSearch>& searches,
                         const std::vector<std::string>& material_names) {
  std::ostringstream f;
  f.precision(10);
  f << "time_us,fragment,material,mass_g,particles,failed,x_cm,y_cm,u_km_s,w_km_s,x_min_cm,x_max_cm,y_min_cm,"
       "y_max_cm,dust\n";
  for (const auto& s : searches)
    for (std::size_t k = 0; k < s.found->size(); ++k) {
      const auto& g = (*s.found)[k];
      f << s.time << "," << k << "," << material_names[static_cast<std::size_t>(g.group)] << "," << g.mass << ","
        << g.particles << "," << g.failed << "," << g.x << "," << g.y << "," << kKmPerS * g.u << "," << kKmPerS * g.w
        << "," << g.x_min << "," << g.x_max << "," << g.y_min << "," << g.y_max << "," << (g.dust ? 1 : 0) << "\n";
    }
  io::write_text_atomically(path, f.str());
}

}  // namespace inchm
