#pragma once
/// @file simulation.hpp
/// @brief A Simulation owns everything a run needs (grid, particles, materials, boundaries,
/// settings, ledger and the step plan); stages get it as their argument. No global state.

#include <array>
#include <functional>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "core/communicator.hpp"
#include "eos/eos.hpp"
#include "fracture/fracture.hpp"
#include "grid/geometry.hpp"
#include "grid/grid.hpp"
#include "particles/particle_store.hpp"
#include "processes/process.hpp"
#include "scene/scene.hpp"
#include "shape/shape_functions.hpp"
#include "sim/ledger.hpp"
#include "sim/step_plan.hpp"
#include "strength/strength.hpp"

namespace inchm {

struct Material {
  std::string name;
  std::shared_ptr<const Eos> eos;                 ///< shared with the scene (Scene::material_models)
  std::vector<std::int32_t> particles;            ///< indices of this material's particles (for batched calls)
  std::shared_ptr<const StrengthModel> strength;  ///< [materials.strength]; null: no strength (a fluid)
  std::shared_ptr<const FractureModel> fracture;  ///< [materials.fracture]; null: it never fails
};

/// Scheme settings resolved from the scene.
struct SchemeSettings {
  ShapeKind shape = ShapeKind::Gimp;
  double flip = 1.0;                  ///< 1 = FLIP, 0 = PIC
  double flip_in_shocks = 1.0;        ///< blend where the viscosity dominates
  double shock_share = 0.1;           ///< q / (P + q) at which the shock blend is fully on
  double noise_smoothing = 0;         ///< quiet FLIP: relaxation of noisy velocities to node means (0: off)
  double noise_level = 0.01;          ///< noise / c at which noise_smoothing is fully on
  double shock_wake_steps = 10;       ///< e-folding steps of the shock switch behind the front
  double state_smoothing = 0;         ///< M7: relaxation of 1/rho and E to node means behind shocks (0: off)
  double state_spread_limit = 0.1;    ///< M7 off where 1/rho varies over a node by this (relative std)
  double front_energy_smoothing = 0;  ///< M7 in the front: relaxation of E to node means (0: off)
  bool smoothing_to_internal = true;
  bool time_centred_pressure = true;
  bool reprojected_half_step = false;  ///< v^{n+1/2} = v^n + P I dv / 2 (else the grid midpoint v^n + dv / 2)
  double max_half_width = 1.0;         ///< cap on particle half-width [cm] (set from cells)
  double c_linear = 0.2, c_quadratic = 2.0;
  bool viscosity_limited = false;  ///< q off where the compression is uniform over neighbouring nodes
  double cfl = 0.4, max_dt = 1e30;
  double max_volume_change = 0.2;        ///< dt |div v| bound
  bool contact = false;                  ///< [contact]: one velocity field per body
  double contact_friction = 0;           ///< Coulomb coefficient between bodies
  bool contact_gap_check = true;         ///< contact only where particle domains touch (else: shared nodes)
  double contact_gap_tolerance = 0.01;   ///< gap [cells] below which domains count as touching
  bool contact_heat_to_internal = true;  ///< contact's kinetic-energy loss -> particles' E (else ledger)
  /// Node weights that do not cancel at domain edges, and weights behind fixed sides folded
  /// onto the face node (solids: their free and walled surfaces carry stress).
  bool exact_edges = false;
  long sort_interval = 0;  ///< steps between reorderings of the particles by cell (0: never)
};

/// What the grid stores (grid/grid.hpp): all of it, or, on a rank of a distributed run, only the
/// window its particles reach, which locate_particles sets on the first step (nothing before).
enum class GridStorage { Whole, Window };

class Simulation {
 public:
  /// The processes of `registry` that the scene switches on configure it, in registry order.
  explicit Simulation(const scene::Scene& scene, const ProcessRegistry& registry = process_registry(),
                      GridStorage storage = GridStorage::Whole);

  const scene::Scene& scene() const { return *scene_; }
  /// The ranks the particles are spread over (sim/decomposition.hpp); the grid holds the same.
  /// One rank until spread_over: seeding and restores run on every rank alike, with every particle.
  const Communicator& comm() const { return comm_; }
  /// The ranks over which sim.particles are spread right now: comm(), or one rank while a
  /// gather holds every particle here (sim/gather.hpp). What sums over the particles (the
  /// monitors) sums over these ranks.
  const Communicator& particle_comm() const { return holds_every_particle ? one_rank_ : comm_; }
  /// Set by WholeParticles while sim.particles holds every rank's particles.
  bool holds_every_particle = false;
  /// From now on this rank holds only its own particles (sim/decomposition.hpp), node sums are
  /// summed over `comm`, and the ledger is the run's total as of the last step's end.
  void spread_over(const Communicator& comm);
  /// After a set-up by block on every rank (a restore after spread_over): the root's ledger,
  /// the dump's totals and any term the set-up booked there, becomes every rank's, and the
  /// totals from which the steps' increments are summed.
  void settle_ledger();
  /// The run's total of a ledger term now, over every rank: its value at the last step's end
  /// plus every rank's increments since. Collective in a distributed run.
  double ledger_total(std::string_view name) const;
  /// Sum the ledger's increments since the last call over the ranks (the driver, after each
  /// step); every rank then holds the run's totals.
  void sum_ledger_over_ranks();
  /// Whether this rank books the ledger terms of decisions every rank makes alike (the audits'
  /// fill and heat, the separation's field count): the root. Node work (boundaries, contact,
  /// reprojection, node body forces) is booked per node by the rank that Grid::books names,
  /// particle terms by the rank that owns the particle; the driver sums each step's increments
  /// over the ranks.
  bool books_node_terms() const { return comm_.is_root(); }
  /// Whether particle p's material is a fluid without strength and without a fracture model:
  /// what the gas-dynamic options and audits act on. A fracture model's failures open cracks
  /// that a smoothing would average across (measured: quiet FLIP took 19 % of the speed of the
  /// pulled bar's halves), and release stored tension the audit would book as negative heat.
  bool is_fluid(std::size_t p) const {
    const Material& m = materials[particles.material[p]];
    return !m.strength && !m.fracture;
  }
  Geometry geometry;
  Grid grid;
  ParticleStore particles;
  ShapeCache shape;
  std::vector<Material> materials;
  SchemeSettings settings;
  std::array<scene::BoundarySetting, 4> boundaries{};
  StepPlan plan;
  Ledger ledger;
  /// The scene's optional physics (processes/process.hpp), in registry order, and their names.
  std::vector<std::unique_ptr<Process>> processes;
  std::vector<std::string> process_names;

  double time = 0;
  long step = 0;
  double dt = 0;                              ///< the step being taken (set by the driver before the plan runs)
  double dt_stable = 0;                       ///< the stability limit found by choose_time_step
  std::array<double, 4> piston_offset{};      ///< how far each piston face has moved in [cm]
  long contact_nodes = 0;                     ///< nodes where bodies were in contact in the last step (diagnostic)
  std::vector<std::string> paused_processes;  ///< switched off by an [[events]] table: their stages skipped

  /// Evaluate each material's EOS on its particles' (density, energy) -> (pressure, c).
  void evaluate_material_eos();
  /// The EOS, then what the processes derive from it (Y, G of solids): for a state that did
  /// not come from a step (seeding, restarts).
  void evaluate_eos();
  /// Rebuild per-material particle lists (after seeding, restarts and removals).
  void index_materials();
  /// Per-thread scratch for deterministic node scatters.
  std::vector<double> scatter_buffer;
  /// Scratch of sort_particles (stages/sort_particles.cpp), kept between sorts.
  struct SortScratch {
    std::vector<std::size_t> key;             ///< per particle: its cell (all layers)
    std::vector<std::uint32_t> start, order;  ///< per cell: first slot; the permutation
    std::vector<double> reals;
    std::vector<std::int32_t> ints;
  } sort_scratch;

 private:
  const scene::Scene* scene_;
  Communicator comm_, one_rank_;
  std::vector<double> ledger_summed_;  ///< the totals at the last sum_ledger_over_ranks
};

/// visit(body, x, y, spacing) for every particle the scene's bodies seed, in seeding order (the
/// order of their ids): body by body, cell row by row, and within a cell row by row; a later
/// body replaces an earlier one where they overlap. Every rank visits every particle alike.
void for_each_seed(const Simulation& sim,
                   const std::function<void(std::size_t body, double x, double y, double spacing)>& visit);

/// Fill the particle store from the scene's bodies (quarter-point layout by default). `keep`
/// (x, y): whether this rank stores the particle seeded there (a distributed run seeds by
/// block); ids, body masses and the checks count every particle, stored or not.
void seed_particles(Simulation& sim, const std::function<bool(double x, double y)>& keep = {});

}  // namespace inchm
