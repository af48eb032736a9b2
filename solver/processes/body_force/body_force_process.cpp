// The body-force process ([body_force], sources/body_force.hpp): the node force
// sum_p S_ip m_p g_p and its work and impulse in the ledger, and the Lagrangian labels a
// manufactured source evaluates its particles at.
#include "processes/body_force/body_force_process.hpp"

#include "scene/scene.hpp"
#include "sim/simulation.hpp"
#include "sources/body_force.hpp"
#include "stages/parallel.hpp"
#include "stages/stencil.hpp"

namespace inchm {
namespace {

class BodyForceProcess final : public Process {
 public:
  BodyForceProcess(Simulation& sim, std::shared_ptr<const BodyForce> model) : model_(std::move(model)) {
    sim.particles.has_labels = model_->needs_labels();
  }

  std::vector<PlacedStage> stages(const Simulation&) override {
    std::vector<std::string> reads{"shape", "particles.mass"};
    if (model_->needs_labels()) reads.push_back("particles.label");
    reads.push_back("grid.force");
    return {
        {{"body_force",
          "f_i += sum_p S_ip m_p g_p(t^{n+1/2}) (" + model_->name() + ")",
          [this](Simulation& s) { add_node_force(s); },
          {reads, {"grid.force", "body_force.node_force"}, {}}},
         {Placement::Where::After, {"node_forces"}}},
        {{"body_force_work",
          "body-force work dt f_body . v^{n+1/2} and impulse into the ledger",
          [this](Simulation& s) { book_work(s); },
          {{"body_force.node_force", "grid.half_velocity"}, {}, {}}},
         {Placement::Where::Before, {"update_particles"}}},
    };
  }

  bool can_pause() const override { return true; }  // a force added to the nodes; no stage replaced

  std::vector<std::string> carried() const override {
    if (model_->needs_labels()) return {"particles.label"};
    return {};
  }

  void seeded(Simulation& sim, const std::vector<std::int32_t>&) const override {
    auto& ps = sim.particles;
    if (!ps.has_labels) return;
    ps.label_x = ps.x;  // the Lagrangian label is where the particle starts
    ps.label_y = ps.y;
  }

  void write_fields(const Simulation& sim, SnapshotFields& out) const override {
    const auto& ps = sim.particles;
    if (ps.has_labels)  // the body force needs them to continue bit for bit
      out.add_interleaved("initial_position", {&ps.label_x, &ps.label_y}, "cm");
  }

  void read_fields(Simulation& sim, const DumpReader& dump) const override {
    auto& ps = sim.particles;
    if (!ps.has_labels) return;
    // The body force evaluates each particle at its label. A dump that has them (restarts, or
    // an initial state from another program) gives them; an initial state at t = 0 may omit
    // them (its positions are the labels); later than t = 0 they cannot be guessed.
    if (dump.has("initial_position")) {
      dump.split("initial_position", {&ps.label_x, &ps.label_y});
    } else if (!dump.restart() && dump.time() == 0.0) {
      ps.label_x = ps.x;
      ps.label_y = ps.y;
    } else {
      dump.fail("dump has no dataset 'initial_position' (the body force evaluates each particle at its label)");
    }
  }

 private:
  /// Particle accelerations at t^{n+1/2}, scattered to the nodes and added to the force.
  void add_node_force(Simulation& sim) {
    const auto& ps = sim.particles;
    Grid& g = sim.grid;
    const std::size_t n = ps.size(), nodes = g.node_count();  // node_x_/y_ hold sums on the active nodes only
    gx_.resize(n);
    gy_.resize(n);
    // Time-centred like the pressure: the node velocity update is a midpoint rule.
    model_->acceleration(ps, sim.time + 0.5 * sim.dt, gx_, gy_);
    node_x_.resize(nodes);
    node_y_.resize(nodes);
    // The same weights S_ip as the mass projection: with uniform g every node gets f = m_i g.
    scatter_to_nodes<2>(n, g, {node_x_.data(), node_y_.data()}, sim.scatter_buffer,
                        [&](std::size_t p, std::array<double*, 2>& out) {
                          const double fx = ps.mass[p] * gx_[p], fy = ps.mass[p] * gy_[p];
                          for_each_node<Walk::Padded>(g, sim.shape, p, [&](std::size_t i, double s, double, double) {
                            out[0][i] += s * fx;
                            out[1][i] += s * fy;
                          });
                        });
    for_active_nodes(g, [&](std::size_t i) {
      g.force_x[i] += node_x_[i];
      g.force_y[i] += node_y_[i];
    });
  }

  /// The work dt f_body . v^{n+1/2} and the impulse dt f_body into the ledger.
  void book_work(Simulation& sim) const {
    const Grid& g = sim.grid;
    // The constrained half-step velocities of advance_nodes: a wall's normal component is zero,
    // so the body force does no work through it (the wall's reaction takes that part).
    const auto sums = parallel_sums_active<3>(g, [&](std::size_t i, std::array<double, 3>& acc) {
      if (!g.books(i)) return;  // across ranks: another rank counts this node (grid.hpp)
      acc[0] += node_x_[i] * g.half_x[i] + node_y_[i] * g.half_y[i];
      acc[1] += node_x_[i];
      acc[2] += node_y_[i];
    });
    sim.ledger["body_force_work"] += sim.dt * sums[0];
    sim.ledger["body_force_impulse_x"] += sim.dt * sums[1];
    sim.ledger["body_force_impulse_y"] += sim.dt * sums[2];
  }

  std::shared_ptr<const BodyForce> model_;  ///< built once by the scene loader
  std::vector<double> gx_, gy_;             ///< particle accelerations at t^{n+1/2} [cm/us^2]
  std::vector<double> node_x_, node_y_;     ///< f_body,i = sum_p S_ip m_p g_p [g cm/us^2]
};

}  // namespace

ProcessSpec body_force_process() {
  return {
      "body_force",
      "[body_force]: gravity or a manufactured source, f_i += sum_p S_ip m_p g_p",
      {{"body_force_work", "g cm^2/us^2", "work of the body force, dt sum_i f_body,i . v_i^{n+1/2}", Budget::Energy, +1,
        false, "body_force"},
       {"body_force_impulse_x", "g cm/us", "impulse of the body force, dt sum_i f_body,i, x", Budget::MomentumX, +1,
        false, "body_force"},
       {"body_force_impulse_y", "g cm/us", "impulse of the body force, y", Budget::MomentumY, +1, false, "body_force"}},
      [](const scene::Scene& s) { return s.body_force_model != nullptr; },
      [](Simulation& sim) -> std::unique_ptr<Process> {
        return std::make_unique<BodyForceProcess>(sim, sim.scene().body_force_model);
      }};
}

}  // namespace inchm
