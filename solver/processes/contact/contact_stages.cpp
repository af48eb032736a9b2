// Contact between bodies (M6): one velocity field per body on the shared grid; at the nodes
// that several bodies reach, approaching normal velocities are made equal, tangential ones are
// left alone (free slip) or limited by Coulomb friction, and the bodies separate freely.
//
// Scheme (after advance_nodes has given every field its v^{n+1/2}, dv = v^{n+1} - v^n and the
// wall constraints):
// - Interface normal at node i: the outward normal of the body with the most mass at the node,
//   n = G_r / |G_r|, G_c = sum_{p in c} m_p grad S_ip with the gradient taken at the particle
//   (minus the gradient of body c's mass density at the node: it points out of body c). That
//   body sees n, the others -n; so for two bodies n_2 = -n_1 exactly. Why the heaviest: at a
//   corner of one body that slides on the flat face of another, the corner's own gradient is
//   diagonal and the difference of the two gradients is tilted; contact along a tilted normal
//   pushes against the sliding ("ploughing"). Measured on verification/contact's sliding block
//   (frictionless, 100 us): with the difference of the gradients the block lost 9.3 % of its
//   velocity, with the heaviest body's normal 0.06 %. Components a wall or the axis holds at
//   that node are left out of the normal and of the friction (before, friction could change a
//   wall node's normal velocity: found when the re-projected half step's bookkeeping, which
//   assumes held components have dv = 0, did not close in the disc-into-plate unit test).
// - Gap check (default): at such a node a body takes part only if its particles' domains touch
//   the heaviest body's, or would within the step (scatter_contact_fronts below); without it,
//   bodies sharing a node interact up to about a cell apart (measured: bars 2 cells apart at the
//   finest grid of verification/contact started to push each other in the first steps instead
//   of at 10 us).
// - Centre-of-mass velocity at n+1: v_cm = sum_f m_f v_f^{n+1} / sum_f m_f. Body f approaches
//   when (v_f^{n+1} - v_cm) . n_f > 0; then its normal relative velocity is removed,
//   dv_f -= ((v_f - v_cm) . n_f) n_f, and with friction mu its tangential relative velocity is
//   reduced by at most mu times that normal change (stick if it needs less). The half-step
//   velocity follows the increment, v^{n+1/2} = v^n + dv/2, so the particles' work, FLIP update
//   and positions all see the corrected field.
// - Momentum: for two bodies the changes m_1 dv_1 and m_2 dv_2 are equal and opposite (the same
//   normal, the same relative velocity); any residual (three or more bodies at a node, round-off)
//   is spread over the bodies at the node in proportion to mass, so the total is exact.
// - Energy: the node's kinetic-energy change beyond the work identity, sum_f [m_f (v.dv +
//   |dv|^2/2) - dt f_f . v_f^{n+1/2}], differs from before the correction by W (< 0 for an
//   inelastic impact). With heat = "internal" (default) -W goes to the particles of the node as
//   internal energy, weighted by the mass projection's S_ip m_p (contact_heating), so the total
//   energy is conserved to round-off; with heat = "ledger" W is booked as contact_work.
#include <cmath>
#include <cstdint>

#include "processes/contact/contact_process.hpp"
#include "sim/simulation.hpp"
#include "stages/constraints.hpp"
#include "stages/parallel.hpp"
#include "stages/stages.hpp"
#include "stages/stencil.hpp"

namespace inchm {
namespace {

/// The node's energy beyond the work identity (as advance_nodes books for walls).
inline double node_excess(const Grid& g, std::size_t k, double dt) {
  const double m = g.mass[k];
  const double vx = g.velocity_x[k], vy = g.velocity_y[k], dx = g.delta_x[k], dy = g.delta_y[k];
  return m * (vx * dx + vy * dy + 0.5 * (dx * dx + dy * dy)) -
         dt * (g.force_x[k] * g.half_x[k] + g.force_y[k] * g.half_y[k]);
}

/// The components a wall or the axis held at a node (as advance_nodes held them: a piston face
/// has moved on since).
struct Held {
  bool x, y;
};

/// held_bits(g, i) as two flags.
inline Held held_at(const Grid& g, std::size_t i) {
  const unsigned bits = held_bits(g, i);
  return {(bits & 1u) != 0, (bits & 2u) != 0};
}

/// Which fields are active at a node of the layer: field f's active range in layer
/// coordinates [lo[f], hi[f]) (empty for a field without particles). Outside it every node
/// array of field f is zero (grid/grid.hpp), so a node loop may skip the field there.
struct LayerSpans {
  std::array<std::size_t, Grid::kMaxFields> lo{}, hi{};  // fixed size: no allocation inside the step
  explicit LayerSpans(const Grid& g) {
    const std::size_t layer = g.layer_size(), fields = static_cast<std::size_t>(g.fields());
    for (const auto& r : g.active())
      for (std::size_t f = r.begin / layer; f < fields && f * layer < r.end; ++f) {
        lo[f] = r.begin > f * layer ? r.begin - f * layer : 0;
        hi[f] = std::min(r.end - f * layer, layer);
      }
  }
  bool has(int f, std::size_t i) const {
    const auto k = static_cast<std::size_t>(f);
    return i >= lo[k] && i < hi[k];
  }
};

/// Step 1: at the candidate nodes (two or more bodies present) the heaviest body and its unit
/// outward normal, without the components a wall or the axis holds there; elsewhere a zero
/// normal, which the later steps read as "no contact here".
void find_interface_normals(Grid& g, const LayerSpans& spans) {
  const int fields = g.fields();
  const std::size_t layer = g.layer_size();
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < layer; ++i) {
    double heaviest = 0.0;
    int present = 0, ref = 0;
    for (int f = 0; f < fields; ++f) {
      if (!spans.has(f, i)) continue;  // zero mass there
      const double m = g.mass[i + f * layer];
      if (!(m > 0.0)) continue;
      ++present;
      if (m > heaviest) heaviest = m, ref = f;
    }
    g.contact_normal_x[i] = g.contact_normal_y[i] = 0.0;
    g.contact_ref[i] = ref;
    if (present < 2) continue;
    const Held held = held_at(g, i);
    const std::size_t r = i + ref * layer;
    const double nx = held.x ? 0.0 : g.mass_gradient_x[r], ny = held.y ? 0.0 : g.mass_gradient_y[r];
    const double len = std::hypot(nx, ny);
    if (!(len > 0.0)) continue;
    g.contact_normal_x[i] = nx / len;
    g.contact_normal_y[i] = ny / len;
  }
}

/// Step 2 (gap check): each body's front at a candidate node, the farthest reach of its
/// particles' domains along its outward normal (the reference body's n, the others' -n); a
/// rectangle of half-widths (lx, ly) reaches |nx| lx + |ny| ly past its centre. The gap between
/// the reference body and body f is then -(front_ref + front_f): zero where their domains
/// touch, negative where they overlap.
void scatter_contact_fronts(Simulation& sim) {
  Grid& g = sim.grid;
  const auto& ps = sim.particles;
  const std::size_t layer = g.layer_size();
  scatter_max_to_nodes(ps.size(), g, g.contact_front.data(), sim.scatter_buffer, [&](std::size_t p, double* out) {
    const int f = ps.field[p];
    const double x = ps.x[p], y = ps.y[p], lx = ps.half_x[p], ly = ps.half_y[p];
    for_each_node<Walk::Padded>(g, sim.shape, p, [&](std::size_t k, double s, double, double) {
      if (!(s > 0.0)) return;  // the stencil's zero padding
      const std::size_t i = k - static_cast<std::size_t>(f) * layer;
      const double nx = g.contact_normal_x[i], ny = g.contact_normal_y[i];
      if (nx == 0.0 && ny == 0.0) return;
      const double sign = f == g.contact_ref[i] ? 1.0 : -1.0;
      const double reach = sign * (x * nx + y * ny) + std::abs(nx) * lx + std::abs(ny) * ly;
      out[k] = std::max(out[k], reach);
    });
  });
}

/// What the node corrections of step 3 read besides the grid, fixed for the step.
struct ContactStep {
  double dt;         ///< time step [us]
  double mu;         ///< Coulomb coefficient between bodies (0: free slip)
  double touch_tol;  ///< gap at or below which bodies count as touching [cm]
  bool gap_check;    ///< false: every body with mass at a candidate node takes part
  bool to_internal;  ///< the contact work goes to the particles' internal energy (else the ledger)
  int fields;
  std::size_t layer;
};

/// The step's contact settings. Bodies count as touching within gap_tolerance cells. In
/// pressed contact the estimated gap wanders by ~1e-3 to 1e-2 of a cell (the domain edges move
/// with velocities interpolated from node rows the contact does not correct): with a round-off
/// tolerance the contact flickers, each re-engagement a small inelastic impact (measured on
/// verification/contact's sliding block: frictionless velocity loss 0.17 % instead of 0.06 %,
/// friction error 0.76 % instead of 0.15 %; 1e-3 of a cell still flickers, 1e-2 does not).
/// Approaching bodies then meet gap_tolerance cells early, instead of up to a cell early
/// without the check.
ContactStep contact_step(const Simulation& sim) {
  const auto& s = sim.settings;
  return {sim.dt,
          s.contact_friction,
          s.contact_gap_tolerance * sim.grid.h(),
          s.contact_gap_check,
          s.contact_heat_to_internal,
          sim.grid.fields(),
          sim.grid.layer_size()};
}

/// A candidate node of step 3: its layer index, the reference (heaviest) body and that body's
/// unit outward normal.
struct Interface {
  std::size_t i;
  int ref;
  double nx, ny;
};

/// The bodies that take part at the node, bit f for body f (the scene allows at most 64
/// bodies): the reference body and every other body whose gap, shrunk by its closing over the
/// step at the half-step velocities, is closed (the domains touch now or would overlap at
/// n+1). 0 when no other body touches.
inline std::uint64_t touching_bodies(const Grid& g, const ContactStep& c, const Interface& n) {
  const std::size_t r = n.i + n.ref * c.layer;
  auto touches = [&](int f) {
    const std::size_t k = n.i + f * c.layer;
    if (!(g.mass[k] > 0.0)) return false;
    if (!c.gap_check) return true;
    const double gap = -(g.contact_front[r] + g.contact_front[k]);
    const double closing = (g.half_x[r] - g.half_x[k]) * n.nx + (g.half_y[r] - g.half_y[k]) * n.ny;
    return gap - c.dt * std::max(closing, 0.0) <= c.touch_tol;
  };
  std::uint64_t touching = 0;
  for (int f = 0; f < c.fields; ++f)
    if (f != n.ref && touches(f)) touching |= std::uint64_t{1} << f;
  if (touching == 0) return 0;
  return touching | std::uint64_t{1} << n.ref;
}

/// The touching bodies at a node: which, their mass and their centre-of-mass velocity at n+1.
struct Engaged {
  std::uint64_t bodies;
  double mass, cmx, cmy;
  bool has(int f) const { return (bodies >> f) & 1u; }
};

/// The touching bodies' mass and centre-of-mass velocity v_cm = sum_f m_f v_f^{n+1} / sum_f m_f,
/// recorded at the node (contact_mass, contact_touching) for the diagnostics and the half step.
inline Engaged engage(Grid& g, const ContactStep& c, std::size_t i, std::uint64_t touching) {
  Engaged e{touching, 0.0, 0.0, 0.0};
  double px = 0.0, py = 0.0;
  for (int f = 0; f < c.fields; ++f) {
    if (!e.has(f)) continue;
    const std::size_t k = i + f * c.layer;
    const double m = g.mass[k];
    e.mass += m;
    px += m * (g.velocity_x[k] + g.delta_x[k]);
    py += m * (g.velocity_y[k] + g.delta_y[k]);
  }
  g.contact_mass[i] = e.mass;
  g.contact_touching[i] = touching;
  e.cmx = px / e.mass, e.cmy = py / e.mass;
  return e;
}

/// The node's energy beyond the work identity before the corrections, and the momentum
/// sum_f m_f dv_f they added (the residual that share_residual spreads).
struct Corrected {
  double before, rx, ry;
};

/// Each approaching body, (v_f^{n+1} - v_cm) . n_f > 0, loses its normal relative velocity and,
/// with friction mu, up to mu times that of its tangential one (stick if it needs less).
inline Corrected remove_approach(Grid& g, const ContactStep& c, const Interface& n, Held held, const Engaged& e) {
  Corrected r{0.0, 0.0, 0.0};
  for (int f = 0; f < c.fields; ++f) {
    if (!e.has(f)) continue;
    const std::size_t k = n.i + f * c.layer;
    const double m = g.mass[k];
    r.before += node_excess(g, k, c.dt);
    // The interface normal is the heaviest body's outward normal (others see it reversed).
    const double sign = f == n.ref ? 1.0 : -1.0;
    const double nx = sign * n.nx, ny = sign * n.ny;
    // A component a wall or the axis holds takes no correction, normal or frictional: the
    // relative velocity is that of the free components (the tangent of a wall node is along it).
    const double relx = held.x ? 0.0 : g.velocity_x[k] + g.delta_x[k] - e.cmx;
    const double rely = held.y ? 0.0 : g.velocity_y[k] + g.delta_y[k] - e.cmy;
    const double vn = relx * nx + rely * ny;
    if (!(vn > 0.0)) continue;  // separating or sliding: the bodies move freely
    double cx = -vn * nx, cy = -vn * ny;
    if (c.mu > 0.0) {
      const double tx = relx - vn * nx, ty = rely - vn * ny, slip = std::hypot(tx, ty);
      if (slip > 0.0) {
        const double take = std::min(c.mu * vn, slip) / slip;  // stick when mu vn covers the slip
        cx -= take * tx, cy -= take * ty;
      }
    }
    g.delta_x[k] += cx, g.delta_y[k] += cy;
    r.rx += m * cx, r.ry += m * cy;
  }
  return r;
}

/// Exact momentum: whatever the corrections do not cancel, all touching bodies share in
/// proportion to mass; the half-step velocity follows the increment, v^{n+1/2} = v^n + dv/2.
/// Returns the node's energy beyond the work identity after the corrections.
inline double share_residual(Grid& g, const ContactStep& c, std::size_t i, Held held, const Engaged& e,
                             const Corrected& r) {
  const double sx = r.rx / e.mass, sy = r.ry / e.mass;
  double after = 0.0;
  for (int f = 0; f < c.fields; ++f) {
    if (!e.has(f)) continue;
    const std::size_t k = i + f * c.layer;
    if (!held.x) g.delta_x[k] -= sx;
    if (!held.y) g.delta_y[k] -= sy;
    g.half_x[k] = held.x ? g.half_x[k] : g.velocity_x[k] + 0.5 * g.delta_x[k];
    g.half_y[k] = held.y ? g.half_y[k] : g.velocity_y[k] + 0.5 * g.delta_y[k];
    after += node_excess(g, k, c.dt);
  }
  return after;
}

/// Step 3 at layer node i: the corrections where bodies touch, and the heat -W/m they leave
/// for contact_heating. acc: 0 contact work W, 1 residual momentum spread |R|, 2 nodes in
/// contact.
inline void correct_node(Grid& g, const ContactStep& c, const LayerSpans& spans, std::size_t i,
                         std::array<double, 3>& acc) {
  for (int f = 0; f < c.fields; ++f)
    if (spans.has(f, i)) g.contact_heat[i + f * c.layer] = 0.0;  // zero outside already
  g.contact_mass[i] = 0.0;
  g.contact_touching[i] = 0;
  const double nx = g.contact_normal_x[i], ny = g.contact_normal_y[i];
  if (nx == 0.0 && ny == 0.0) return;
  const Interface n{i, g.contact_ref[i], nx, ny};
  const std::uint64_t touching = touching_bodies(g, c, n);
  if (touching == 0) return;
  const Held held = held_at(g, i);
  const Engaged e = engage(g, c, i, touching);
  const Corrected r = remove_approach(g, c, n, held, e);
  const double work = share_residual(g, c, i, held, e, r) - r.before;
  acc[0] += work;
  acc[1] += std::hypot(r.rx, r.ry);
  acc[2] += 1.0;
  if (c.to_internal)
    for (int f = 0; f < c.fields; ++f)
      if (e.has(f)) g.contact_heat[i + f * c.layer] = -work / e.mass;
}

}  // namespace

void resolve_contact(Simulation& sim) {
  Grid& g = sim.grid;
  const ContactStep c = contact_step(sim);
  const LayerSpans spans(g);
  find_interface_normals(g, spans);
  if (c.gap_check) scatter_contact_fronts(sim);
  // Across ranks every rank corrects every node it holds, and each node's totals are counted
  // once (grid.hpp, books).
  const bool distributed = g.communicator().distributed();
  const auto sums = parallel_sums<3>(c.layer, [&](std::size_t i, std::array<double, 3>& acc) {
    if (!distributed) return correct_node(g, c, spans, i, acc);
    std::array<double, 3> node{};
    correct_node(g, c, spans, i, node);
    if (g.books(i))
      for (int k = 0; k < 3; ++k) acc[k] += node[k];
  });
  sim.ledger["contact_work"] += sums[0];
  sim.ledger["contact_impulse_residual"] += sums[1];
  sim.contact_nodes = g.communicator().sum(static_cast<long>(sums[2]));
}

void contact_heating(Simulation& sim) {
  auto& ps = sim.particles;
  const Grid& g = sim.grid;
  // The same weights as the mass projection: sum_p m_p S_ip = m_i per field, so the particles
  // of node i receive exactly m_i q_i in total.
  const auto sums = parallel_sums<1>(ps.size(), [&](std::size_t p, std::array<double, 1>& acc) {
    double q = 0.0;
    for_each_node(g, sim.shape, p, [&](std::size_t i, double s, double, double) { q += s * g.contact_heat[i]; });
    if (q == 0.0) return;
    ps.energy[p] += q;
    acc[0] += ps.mass[p] * q;
  });
  sim.ledger["contact_heat"] += sums[0];
}

}  // namespace inchm
