#pragma once
/// @file body_force.hpp
/// @brief Body forces (the rho g term of the momentum equation): a narrow interface, the
/// factory from the scene's [body_force] block. The process that runs it (its state, its two
/// stages, its ledger terms) is processes/body_force/.
///
/// Scene block [body_force], type = "gravity" (key acceleration [cm/us^2]) or
/// "manufactured_wave" (see manufactured_wave.hpp); absent = no body force, no stage, no
/// extra particle fields.
///
/// How it enters the scheme (docs/scheme.md, "Body force"):
///   f_i += sum_p S_ip m_p g_p(t^{n+1/2})            (stage body_force, after node_forces)
/// so a uniform g gives every node exactly the acceleration g (partition of unity), and the
/// FLIP increment carries it to the particles. The energy the force puts in is
///   W = dt sum_i f_body,i . v_i^{n+1/2}             (stage body_force_work, after advance_nodes)
/// with the constrained half-step velocities: the kinetic energy the nodes gain from the whole
/// force is dt sum f . v^{n+1/2} on free nodes, the internal-force part cancels the particles'
/// work term as before, the constrained nodes' remainder is boundary_work (advance_nodes
/// computes it with the total force), so E(t) = E(0) + boundary_work + body_force_work + ...
/// closes to round-off. The impulse dt sum_i f_body,i is booked for the momentum balance.

#include <memory>
#include <string>
#include <vector>

#include "particles/particle_store.hpp"

namespace inchm {

namespace scene {
struct Scene;
}
class Simulation;

/// A body force: the acceleration of each particle at a given time.
class BodyForce {
 public:
  virtual ~BodyForce() = default;
  virtual std::string name() const = 0;
  /// Whether it needs each particle's Lagrangian label (position at t = 0); the particle store
  /// then carries label_x/label_y, written to snapshots as "initial_position".
  virtual bool needs_labels() const = 0;
  /// g_p at time t for every particle [cm/us^2] (one virtual call per stage, not per particle).
  virtual void acceleration(const ParticleStore& ps, double t, std::vector<double>& gx,
                            std::vector<double>& gy) const = 0;
};

/// The scene's body force, or null without a [body_force] block. Checks what the model needs
/// from the rest of the scene (InputError naming the key otherwise); load_scene calls it so
/// that `inchm check` reports these errors too.
std::unique_ptr<BodyForce> make_body_force(const scene::Scene& scene);

}  // namespace inchm
