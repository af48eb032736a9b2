#include "scene/scene_specs.hpp"

namespace inchm::scene::specs {
namespace {
using key::boolean;
using key::choice;
using key::integer;
using key::quantity;
using key::quantity_list;
using key::text;
const std::vector<std::string> kSideKinds{"wall", "symmetry", "axis", "outflow", "piston"};
}  // namespace

const BlockSpec& run() {
  static const BlockSpec s{
      "run",
      "Time control.",
      {quantity("end_time", "", units::time(), "simulated time to stop at", "> 0"),
       quantity("cfl", "0.4", units::dimensionless(),
                "Courant number: dt = cfl * h / max(c + |v| + viscous signal speed)", "(0, 1]"),
       quantity("max_dt", "1e30", units::time(), "upper bound on the time step", "> 0"),
       quantity("max_volume_change", "0.2", units::dimensionless(),
                "bound on a particle's relative volume change per step: dt * |div v| <= this", "(0, 1)"),
       quantity("min_dt_fraction", "1e-6", units::dimensionless(),
                "the run fails (exit 3) when dt falls below this fraction of the first step's dt"),
       boolean("instability_check", "true",
               "stop the run (exit 3) when the fluid's irreversible heat turns negative: kinetic energy made out of "
               "internal energy by an anti-dissipative scheme (processes/stability_audit)"),
       quantity("instability_tolerance", "0.1", units::dimensionless(),
                "how far below zero the fluid's irreversible heat may fall, as a share of its kinetic energy, "
                "before the run stops",
                "> 0"),
       boolean("volume_check", "true",
               "stop the run (exit 3) when the particles' volumes no longer fill the cells they occupy: the median "
               "over interior cells of particle volume per cell volume departs from its first value "
               "(processes/volume_audit)"),
       quantity("volume_tolerance", "0.5", units::dimensionless(),
                "how far the median fill may depart from its first value, as a factor 1 + this either way, before "
                "the run stops",
                "> 0"),
       integer("volume_check_interval", "10", "steps between volume audits", ">= 1"),
       integer("balance_interval", "50",
               "MPI runs: steps between moves of the block boundaries that even out the particle count per rank "
               "(docs/mpi.md); particles move to their block's rank every step",
               ">= 1"),
       quantity("step_budget", "1e9", units::dimensionless(),
                "the run fails (exit 3) when the steps still needed at the current dt, (end_time - t) / dt, exceed "
                "this many (a time step collapsed from the first step on, e.g. by an absurd speed)",
                "> 0"),
       integer("max_steps", "100000000", "stop (status ok, reason max_steps) after this many steps", ">= 1"),
       quantity("wall_time_limit", "\"0 s\"", units::time(),
                "wall-clock time after which the run stops between steps, writes a restartable snapshot and exits "
                "with status interrupted (exit 4); 0: no limit [given in s]",
                ">= 0"),
       quantity("progress_interval", "\"2 s\"", units::time(),
                "wall-clock seconds between progress lines [given in s]")}};
  return s;
}

const BlockSpec& grid() {
  static const BlockSpec s{
      "grid",
      "The fixed Eulerian grid. Axisymmetric: x along the axis, y = radius (y_min = 0). Spherical: an (r, theta) "
      "grid of the meridian plane (theta from the x axis, the axis of symmetry) given by r_min, r_max, theta_min, "
      "theta_max and theta_cells, with cell = dr; x_min .. y_max are not used there, and the spherical keys are "
      "not used by the other geometries.",
      {choice("geometry", "\"planar\"", {"planar", "axisymmetric", "spherical"},
              "planar (unit depth), axisymmetric (tori) or spherical (tori on an (r, theta) grid)"),
       quantity("x_min", "0.0", units::length(), "left edge (planar, axisymmetric: required)"),
       quantity("x_max", "0.0", units::length(), "right edge (planar, axisymmetric: required)"),
       quantity("y_min", "0.0", units::length(), "bottom edge (planar, axisymmetric: required)"),
       quantity("y_max", "0.0", units::length(), "top edge (planar, axisymmetric: required)"),
       quantity("cell", "", units::length(),
                "square cell size h (spherical: dr); the extents must be whole multiples of it", "> 0"),
       quantity("r_min", "0.0", units::length(), "spherical: inner radius", ">= 0"),
       quantity("r_max", "0.0", units::length(), "spherical: outer radius (required there)"),
       quantity("theta_min", "0.0", units::dimensionless(), "spherical: first polar angle [degrees]", "[0, 180]"),
       quantity("theta_max", "180.0", units::dimensionless(), "spherical: last polar angle [degrees]", "[0, 180]"),
       integer("theta_cells", "0", "spherical: cells over [theta_min, theta_max] (required there)", ">= 0")}};
  return s;
}

const BlockSpec& numerics() {
  static const BlockSpec s{
      "numerics",
      "Scheme choices.",
      {choice("shape", "\"gimp\"", {"gimp", "linear"},
              "shape functions: gimp = hats integrated over the particle domain (default); linear = point values"),
       quantity("flip", "1.0", units::dimensionless(),
                "particle-velocity blend: 1 = pure FLIP, 0 = pure PIC (smoothing)", "[0, 1]"),
       quantity("flip_in_shocks", "1.0", units::dimensionless(),
                "blend used where the viscosity carries a large share of the stress (shock switch)", "[0, 1]"),
       quantity("shock_share", "0.1", units::dimensionless(),
                "q / (P + q) above which flip_in_shocks applies fully (ramped linearly below)", "(0, 1]"),
       quantity("noise_smoothing", "0.3", units::dimensionless(),
                "quiet FLIP: largest share by which a fluid particle's velocity relaxes per step to its node means "
                "where it lies outside their range by noise_level of its sound speed (momentum kept, heat to the "
                "particle's own E); 0: off",
                "[0, 1]"),
       quantity("noise_level", "0.01", units::dimensionless(),
                "particle-scale velocity noise, as a share of the sound speed, at which noise_smoothing is fully on",
                "> 0"),
       quantity("shock_wake_steps", "10", units::dimensionless(),
                "steps over which the shock switch decays (e-folding) after a particle has left the front: the "
                "smoothings reach the wake the front leaves",
                "> 0"),
       quantity("state_smoothing", "0.3", units::dimensionless(),
                "M7: largest share by which a fluid particle's 1/rho and E relax per step to their node means "
                "behind a shock front (volume and energy kept; the same weights keep a uniform pressure); 0: off",
                "[0, 1]"),
       quantity("front_energy_smoothing", "0", units::dimensionless(),
                "M7 in the front: largest share by which a fluid particle's E relaxes per step to its node mean "
                "where the front switch is on (energy kept; an artificial heat flux through the shock that "
                "spreads the wall heating of Noh's problem); 0: off",
                "[0, 1]"),
       quantity("split_volume", "1", units::dimensionless(),
                "near-vacuum continuity: a fluid particle whose volume exceeds this many cells splits into four "
                "that fill its domain (mass, momentum and energy kept); 0: off",
                ">= 0"),
       quantity("state_spread_limit", "0.1", units::dimensionless(),
                "M7 is off at a node where the fluid's 1/rho varies by this much (relative standard deviation): "
                "contacts stay sharp",
                "> 0"),
       choice("smoothing_energy", "\"internal\"", {"internal", "ledger"},
              "kinetic energy removed by PIC smoothing: returned to the particle's internal energy, or carried in the "
              "ledger"),
       boolean("time_centred_pressure", "true",
               "use a half-step predictor pressure in force and work (second order in time); false = pressure at n"),
       choice("half_step_velocity", "\"grid\"", {"grid", "reprojected"},
              "node velocity at n+1/2 for the stress, work, volume and positions: grid = v^n + dv/2, the node "
              "update's midpoint; reprojected = v^n + P I dv/2, the midpoint of successive steps' projected "
              "velocities (no O(dt h^2) time error, no FLIP transfer mismatch; one more gather and scatter)"),
       quantity("max_domain_stretch", "1.0", units::dimensionless(),
                "cap on a particle's domain half-width, in cells (GIMP)", "[0.25, 1]"),
       integer("sort_interval", "0",
               "steps between reorderings of the particles by cell (row-major), so that neighbours in memory share "
               "nodes: for layouts that come in any order (--initial-state) or mix; 0: never. The order changes the "
               "sums' last bits, not the physics",
               ">= 0")}};
  return s;
}

const BlockSpec& viscosity() {
  static const BlockSpec s{
      "viscosity",
      "Artificial viscosity, only in compression: q = linear c h rho |div v| + quadratic h^2 rho (div v)^2.",
      {quantity("linear", "0.2", units::dimensionless(), "linear coefficient c_lin", ">= 0"),
       quantity("quadratic", "2.0", units::dimensionless(), "quadratic coefficient c_quad", ">= 0"),
       choice("limiter", "\"none\"", {"none", "uniform_compression"},
              "none: q wherever the flow compresses; uniform_compression: q scaled by 1 - phi, phi the smallest "
              "ratio of a neighbouring node's divergence to the node's, so a compression that is the same over "
              "neighbouring nodes (smooth or convergent flow) takes no q and a shock the full q")}};
  return s;
}

const BlockSpec& boundaries() {
  static const BlockSpec s{
      "boundaries",
      "Per side: wall (reflecting; free slip unless given a Coulomb friction coefficient), symmetry (same as wall), "
      "axis (y_min of an axisymmetric grid), "
      "outflow (particles leaving are removed and booked in the ledger), piston (prescribed normal velocity).",
      {choice("x_min", "\"wall\"", kSideKinds, "left side"), choice("x_max", "\"wall\"", kSideKinds, "right side"),
       choice("y_min", "\"wall\"", kSideKinds, "bottom side"), choice("y_max", "\"wall\"", kSideKinds, "top side"),
       quantity("x_min_velocity", "0", units::velocity(), "piston speed into the domain at x_min"),
       quantity("x_max_velocity", "0", units::velocity(), "piston speed into the domain at x_max"),
       quantity("y_min_velocity", "0", units::velocity(), "piston speed into the domain at y_min"),
       quantity("y_max_velocity", "0", units::velocity(), "piston speed into the domain at y_max"),
       quantity("x_min_friction", "0", units::dimensionless(),
                "wall at x_min: Coulomb friction coefficient (0 = free slip)", ">= 0"),
       quantity("x_max_friction", "0", units::dimensionless(),
                "wall at x_max: Coulomb friction coefficient (0 = free slip)", ">= 0"),
       quantity("y_min_friction", "0", units::dimensionless(),
                "wall at y_min: Coulomb friction coefficient (0 = free slip)", ">= 0"),
       quantity("y_max_friction", "0", units::dimensionless(),
                "wall at y_max: Coulomb friction coefficient (0 = free slip)", ">= 0")}};
  return s;
}

const BlockSpec& output() {
  static const BlockSpec s{
      "output",
      "What the run writes besides summary.json (the final state is always written).",
      {quantity_list("times", "[]", units::time(), "snapshot times (fields/*.h5)", ">= 0"),
       quantity("interval", "0", units::time(), "also a snapshot every interval (0 = off)", ">= 0"),
       integer("history_interval", "10", "steps between history.csv rows (the first and last step are always written)",
               ">= 1")}};
  return s;
}

const BlockSpec& material() {
  static const BlockSpec s{
      "materials",
      "A material: a name, an EOS sub-table [materials.eos] with its type and, for a solid, a strength sub-table "
      "[materials.strength] with its type (absent: a fluid, no stress deviator) and, where it can break, a fracture "
      "sub-table [materials.fracture] with its type (absent: it never fails).",
      {text("name", "", "material name, used by bodies")}};
  return s;
}

const BlockSpec& body() {
  static const BlockSpec s{
      "bodies",
      "A region filled with particles of one material; later bodies replace earlier ones where they overlap. "
      "Give at most one non-zero value of pressure, specific_internal_energy, total_internal_energy (none: E = 0).",
      {text("material", "", "material name"), quantity("density", "", units::density(), "initial density", "> 0"),
       quantity("pressure", "0", units::pressure(), "initial pressure (E from the EOS)", ">= 0"),
       quantity("specific_internal_energy", "0", units::specific_energy(), "initial E", ">= 0"),
       quantity("total_internal_energy", "0", units::energy(),
                "internal energy spread evenly per mass over the body (Sedov-type deposits; axisymmetric: whole torus)",
                ">= 0"),
       quantity_list("velocity", "[0, 0]", units::velocity(), "initial velocity [u, w]"),
       quantity("radial_velocity", "0", units::velocity(),
                "added velocity along the direction from centre (negative: inward)"),
       quantity_list("centre", "[0, 0]", units::length(), "centre for radial_velocity"),
       integer("particles_per_cell", "2", "particles per cell per direction (2 = 4 per cell at the quarter points)",
               "[1, 8]"),
       quantity("perturbation", "0", units::dimensionless(), "random offset of each particle, fraction of its spacing",
                "[0, 0.5)"),
       integer("seed", "1", "random seed of the perturbation")}};
  return s;
}

const BlockSpec& rectangle() {
  static const BlockSpec s{
      "bodies.shape (type = \"rectangle\")",
      "Axis-aligned rectangle.",
      {choice("type", "", {"rectangle"}, "shape type"), quantity("x_min", "", units::length(), "left"),
       quantity("x_max", "", units::length(), "right"), quantity("y_min", "", units::length(), "bottom"),
       quantity("y_max", "", units::length(), "top")}};
  return s;
}

const BlockSpec& disc() {
  static const BlockSpec s{
      "bodies.shape (type = \"disc\")",
      "Disc or annulus (in axisymmetric geometry: a sphere or shell).",
      {choice("type", "", {"disc"}, "shape type"), quantity_list("centre", "[0, 0]", units::length(), "centre [x, y]"),
       quantity("radius", "", units::length(), "outer radius (> inner_radius)", "> 0"),
       quantity("inner_radius", "0", units::length(), "inner radius", ">= 0")}};
  return s;
}

const BlockSpec& polygon() {
  static const BlockSpec s{
      "bodies.shape (type = \"polygon\")",
      "Simple polygon (even-odd rule).",
      {choice("type", "", {"polygon"}, "shape type"),
       quantity_list("points", "", units::length(), "vertices as a flat list x0, y0, x1, y1, ... (at least 3)")}};
  return s;
}

const BlockSpec& gravity() {
  static const BlockSpec s{
      "body_force (type = \"gravity\")",
      "Uniform gravity: rho g in the momentum equation (node force sum_p S_ip m_p g; its work is booked as "
      "body_force_work). Axisymmetric: along the axis only.",
      {choice("type", "", {"gravity"}, "body-force model"),
       quantity_list("acceleration", "", units::acceleration(), "g = [g_x, g_y] (e.g. [0, \"-9.81 m/s^2\"])")}};
  return s;
}

const BlockSpec& manufactured_wave() {
  static const BlockSpec s{
      "body_force (type = \"manufactured_wave\")",
      "Source of the manufactured solution x = X + A (1 - cos omega t) (sin kX cos kY, cos kX sin kY) of an "
      "isentropic ideal gas (verification/mms): g = Du/Dt + grad p / rho at each particle's label X. The scene must "
      "match it: ideal gas with this gamma, bodies at rest with this density and pressure, wall/axis sides on "
      "multiples of pi / k.",
      {choice("type", "", {"manufactured_wave"}, "body-force model"),
       quantity("amplitude", "1e-4", units::length(), "A: displacement amplitude (the displacement peaks at 2 A)",
                ">= 0"),
       quantity("angular_frequency", "6.283185307179586", units::rate(), "omega"),
       quantity("wavenumber", "3.141592653589793", units::Dimension{-1, 0, 0, 0},
                "k; the sides must lie on multiples of pi / k", "> 0"),
       quantity("gamma", "1.4", units::dimensionless(), "ratio of specific heats of the gas (must match the material)",
                "> 1"),
       quantity("density", "1.0", units::density(), "rho0 of the gas at rest (must match the bodies)", "> 0"),
       quantity("pressure", "1.0", units::pressure(), "p0 of the gas at rest (must match the bodies)", "> 0")}};
  return s;
}

const BlockSpec& event() {
  static const BlockSpec s{
      "events",
      "The interrupt table (M19): [[events]] tables, each acting once when the run reaches its time or step "
      "(the time loop lands on event times exactly). Events at or before a restart's time that change the run "
      "(set, off, on) are applied again at the restart's start; the others are not repeated.",
      {quantity("time", "\"0 us\"", units::time(), "simulated time at which it acts (give time or step)", ">= 0"),
       integer("step", "0", "step after which it acts (give time or step)", ">= 0"),
       choice("action", "", {"output", "restart_dump", "stop", "set", "off", "on"},
              "output: a snapshot in the series; restart_dump: fields/restart_STEP.h5 (outside the series); stop: "
              "end the run (status ok); set: give a counting parameter (key) a new value; off / on: pause or "
              "resume a process (process)"),
       text("key", "\"\"",
            "set: run.cfl | run.max_volume_change | viscosity.linear | viscosity.quadratic | numerics.flip | "
            "numerics.flip_in_shocks | numerics.shock_share"),
       quantity("value", "0", units::dimensionless(), "set: the new value (checked against the key's range)"),
       text("process", "\"\"", "off / on: a process that can pause (body_force, shock_smoothing)")}};
  return s;
}

const BlockSpec& contact() {
  static const BlockSpec s{
      "contact",
      "Contact between bodies (M6). With this block every body moves on its own velocity field on the "
      "grid; where two or more bodies share a node and their particle domains touch (gap_check), the normal "
      "of their interface comes from the bodies' mass gradients and approaching normal velocities are made "
      "equal (momentum-conserving), "
      "so bodies can slide and separate. Absent: all bodies share one velocity field (they stick).",
      {quantity("friction", "0", units::dimensionless(),
                "Coulomb coefficient between bodies (0 = free slip): the tangential velocity change is at most "
                "friction * the normal one",
                ">= 0"),
       boolean("gap_check", "true",
               "act only where the bodies' particle domains touch or will touch within the step (the gap along the "
               "normal, from the particles at the node); false: wherever two bodies reach one node, i.e. up to about "
               "a cell apart"),
       quantity("gap_tolerance", "0.01", units::dimensionless(),
                "with gap_check: a gap below this many cells counts as touching (1e-2 keeps a pressed contact from "
                "flickering; approaching bodies meet that much early)",
                "[0, 1]"),
       choice("heat", "\"internal\"", {"internal", "ledger"},
              "internal: the kinetic energy the contact removes is given to the particles at the contact nodes as "
              "internal energy (total energy conserved); ledger: booked as contact_work instead"),
       choice("fields", "\"bodies\"", {"bodies", "fragments"},
              "bodies: one velocity field per body for the whole run; fragments: one per fragment (M8, loss of "
              "continuity): the connected pieces of each body (solver/fracture/fragments.hpp; failed particles never "
              "link two pieces) are found again as material fails and coloured onto max_fields fields so that pieces "
              "sharing a node never share a field; opened cracks then separate freely and closed ones meet as "
              "contacts"),
       integer("max_fields", "16",
               "with fields = \"fragments\": velocity fields on the grid (memory: one layer of node "
               "arrays each, ~110 bytes a node); pieces beyond what they can colour share their heaviest "
               "neighbour's field (booked as separation_shared; EFP 4.2 cm at 0.1 cm: 8.5 pieces a search with 8 "
               "fields, 0.06 with 16)",
               "[2, 64]"),
       integer("fragment_interval", "1",
               "with fields = \"fragments\": steps between fragment searches while particles keep failing (a search "
               "also runs every 20 x this many steps without failures)",
               ">= 1"),
       quantity("linking_factor", "1.25", units::dimensionless(),
                "with fields = \"fragments\": domains scaled by this when testing whether two intact particles "
                "touch (fragments.hpp)",
                "(1, 2)")}};
  return s;
}

const BlockSpec& mixed_cells() {
  static const BlockSpec s{
      "mixed_cells",
      "Mixed cells by the concentration method (M10, our reading of Bakhrakh & Spiridonov 1999; "
      "docs/mixed_cells.md): in a grid cell whose particle centres belong to two or more materials, the cell's "
      "volume change is shared among the materials so that their pressure increments are equal (the stiffer "
      "material is compressed less), and the cell pushes its nodes with one effective pressure. Definitions: "
      "solver/processes/mixed_cells/.",
      {choice("method", "\"none\"", {"none", "concentrations"},
              "none: every particle takes the divergence interpolated at its centre (the scheme without the "
              "option); concentrations: the equal-pressure-increment closure in mixed cells"),
       quantity("min_fraction", "0.01", units::dimensionless(),
                "volume concentration below which a material in a cell is left out of the closure (its particles "
                "keep their own divergence and stress)",
                "(0, 0.5)")}};
  return s;
}

}  // namespace inchm::scene::specs

namespace inchm::scene::specs {

const BlockSpec& detonation() {
  static const BlockSpec s{
      "detonation",
      "A programmed burn (M17): the detonation front runs through one explosive material at the speed D from the "
      "initiation points and segments; each particle lights at t0 + (straight-line distance) / D, its burn "
      "fraction F rises from 0 to 1 over ramp_cells cells of the front's travel, its pressure is F times its EOS's "
      "(the products', e.g. type = \"jwl\"), and the chemical energy q is released into its internal energy as F "
      "rises (booked as detonation_energy). Definitions: solver/processes/detonation/.",
      {text("material", "", "the explosive material (its EOS is the detonation products')"),
       quantity("speed", "", units::velocity(), "detonation speed D (e.g. \"6.93 km/s\")", "> 0"),
       quantity("energy", "", units::specific_energy(),
                "chemical energy released per unit mass q (e.g. \"4.29 MJ/kg\"); for a CJ detonation of an ideal-gas "
                "product, q = D^2 / (2 (gamma^2 - 1))",
                ">= 0"),
       quantity_list("points", "[]", units::length(), "initiation points as a flat list x0, y0, x1, y1, ..."),
       quantity_list("segments", "[]", units::length(),
                     "initiation segments (lines lit at once) as a flat list x0, y0, x1, y1 per segment"),
       quantity("time", "0", units::time(), "initiation time t0", ">= 0"),
       choice("lighting", "\"straight\"", {"straight", "around_obstacles"},
              "straight: t0 + straight-line distance / D (an explosive the front crosses in straight lines); "
              "around_obstacles: the first arrival through the explosive only, by fast marching on the grid's nodes "
              "(the front goes around inert material and voids; error O(h); explosive it never reaches never "
              "lights, lighting_time 1e30)"),
       quantity("ramp_cells", "2", units::dimensionless(), "cells of front travel over which F rises 0 -> 1", "> 0")}};
  return s;
}

}  // namespace inchm::scene::specs
