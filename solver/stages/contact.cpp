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
//   the heaviest body's, or would within the step (stage 2 below); without it, bodies sharing a
//   node interact up to about a cell apart (measured: bars 2 cells apart at the finest grid of
//   verification/contact started to push each other in the first steps instead of at 10 us).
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

}  // namespace

void resolve_contact(Simulation& sim) {
  Grid& g = sim.grid;
  const auto& ps = sim.particles;
  const double dt = sim.dt, mu = sim.settings.contact_friction;
  const bool to_internal = sim.settings.contact_heat_to_internal, gap_check = sim.settings.contact_gap_check;
  const int fields = g.fields();
  const std::size_t layer = g.layer_size();

  // 1. Candidate nodes (two or more bodies present): the heaviest body and its unit outward
  //    normal, without the components a wall or the axis holds there.
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < layer; ++i) {
    double heaviest = 0.0;
    int present = 0, ref = 0;
    for (int f = 0; f < fields; ++f) {
      const double m = g.mass[i + f * layer];
      if (!(m > 0.0)) continue;
      ++present;
      if (m > heaviest) heaviest = m, ref = f;
    }
    g.contact_normal_x[i] = g.contact_normal_y[i] = 0.0;
    g.contact_ref[i] = ref;
    if (present < 2) continue;
    // Held components as advance_nodes held them (a piston face has moved on since).
    const unsigned bits = held_bits(g, i);
    const bool held[2] = {(bits & 1u) != 0, (bits & 2u) != 0};
    const std::size_t r = i + ref * layer;
    const double nx = held[0] ? 0.0 : g.mass_gradient_x[r], ny = held[1] ? 0.0 : g.mass_gradient_y[r];
    const double len = std::hypot(nx, ny);
    if (!(len > 0.0)) continue;
    g.contact_normal_x[i] = nx / len;
    g.contact_normal_y[i] = ny / len;
  }

  // 2. Gap check: each body's front at a candidate node, the farthest reach of its particles'
  //    domains along its outward normal (the reference body's n, the others' -n); a rectangle of
  //    half-widths (lx, ly) reaches |nx| lx + |ny| ly past its centre. The gap between the
  //    reference body and body f is then -(front_ref + front_f): zero where their domains touch,
  //    negative where they overlap.
  if (gap_check)
    scatter_max_to_nodes(ps.size(), g.node_count(), g.contact_front.data(), sim.scatter_buffer,
                         [&](std::size_t p, double* out) {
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
  // Bodies count as touching within gap_tolerance cells. In pressed contact the estimated gap
  // wanders by ~1e-3 to 1e-2 of a cell (the domain edges move with velocities interpolated from
  // node rows the contact does not correct): with a round-off tolerance the contact flickers,
  // each re-engagement a small inelastic impact (measured on verification/contact's sliding
  // block: frictionless velocity loss 0.17 % instead of 0.06 %, friction error 0.76 % instead
  // of 0.15 %; 1e-3 of a cell still flickers, 1e-2 does not). Approaching bodies then meet
  // gap_tolerance cells early, instead of up to a cell early without the check.
  const double touch_tol = sim.settings.contact_gap_tolerance * g.h();

  // 3. Corrections at the nodes where bodies touch.
  // acc: 0 contact work W, 1 residual momentum spread |R|, 2 nodes in contact
  const auto sums = parallel_sums<3>(layer, [&](std::size_t i, std::array<double, 3>& acc) {
    for (int f = 0; f < fields; ++f) g.contact_heat[i + f * layer] = 0.0;
    g.contact_mass[i] = 0.0;
    g.contact_touching[i] = 0;
    const double nx0 = g.contact_normal_x[i], ny0 = g.contact_normal_y[i];
    if (nx0 == 0.0 && ny0 == 0.0) return;
    const int ref = g.contact_ref[i];
    const std::size_t r = i + ref * layer;
    // Body f (not the reference) touches when the gap, shrunk by its closing over the step at
    // the half-step velocities, is closed: the domains touch now or would overlap at n+1.
    auto touches = [&](int f) {
      const std::size_t k = i + f * layer;
      if (!(g.mass[k] > 0.0)) return false;
      if (!gap_check) return true;
      const double gap = -(g.contact_front[r] + g.contact_front[k]);
      const double closing = (g.half_x[r] - g.half_x[k]) * nx0 + (g.half_y[r] - g.half_y[k]) * ny0;
      return gap - dt * std::max(closing, 0.0) <= touch_tol;
    };
    std::uint64_t touching = 0;  // bit f: body f takes part (the scene allows at most 64 bodies)
    for (int f = 0; f < fields; ++f)
      if (f != ref && touches(f)) touching |= std::uint64_t{1} << f;
    if (touching == 0) return;
    touching |= std::uint64_t{1} << ref;
    auto engaged = [&](int f) { return (touching >> f) & 1u; };
    const unsigned bits = held_bits(g, i);
    const bool held[2] = {(bits & 1u) != 0, (bits & 2u) != 0};
    double mass = 0.0, px = 0.0, py = 0.0;
    for (int f = 0; f < fields; ++f) {
      if (!engaged(f)) continue;
      const std::size_t k = i + f * layer;
      const double m = g.mass[k];
      mass += m;
      px += m * (g.velocity_x[k] + g.delta_x[k]);
      py += m * (g.velocity_y[k] + g.delta_y[k]);
    }
    g.contact_mass[i] = mass;
    g.contact_touching[i] = touching;
    const double cmx = px / mass, cmy = py / mass;
    double before = 0.0, rx = 0.0, ry = 0.0;
    for (int f = 0; f < fields; ++f) {
      if (!engaged(f)) continue;
      const std::size_t k = i + f * layer;
      const double m = g.mass[k];
      before += node_excess(g, k, dt);
      // The interface normal is the heaviest body's outward normal (others see it reversed).
      const double sign = f == ref ? 1.0 : -1.0;
      const double nx = sign * nx0, ny = sign * ny0;
      // A component a wall or the axis holds takes no correction, normal or frictional: the
      // relative velocity is that of the free components (the tangent of a wall node is along it).
      const double relx = held[0] ? 0.0 : g.velocity_x[k] + g.delta_x[k] - cmx;
      const double rely = held[1] ? 0.0 : g.velocity_y[k] + g.delta_y[k] - cmy;
      const double vn = relx * nx + rely * ny;
      if (!(vn > 0.0)) continue;  // separating or sliding: the bodies move freely
      double cx = -vn * nx, cy = -vn * ny;
      if (mu > 0.0) {
        const double tx = relx - vn * nx, ty = rely - vn * ny, slip = std::hypot(tx, ty);
        if (slip > 0.0) {
          const double take = std::min(mu * vn, slip) / slip;  // stick when mu vn covers the slip
          cx -= take * tx, cy -= take * ty;
        }
      }
      g.delta_x[k] += cx, g.delta_y[k] += cy;
      rx += m * cx, ry += m * cy;
    }
    // Exact momentum: whatever the corrections do not cancel, all touching bodies share.
    const double sx = rx / mass, sy = ry / mass;
    double after = 0.0;
    for (int f = 0; f < fields; ++f) {
      if (!engaged(f)) continue;
      const std::size_t k = i + f * layer;
      if (!held[0]) g.delta_x[k] -= sx;
      if (!held[1]) g.delta_y[k] -= sy;
      g.half_x[k] = held[0] ? g.half_x[k] : g.velocity_x[k] + 0.5 * g.delta_x[k];
      g.half_y[k] = held[1] ? g.half_y[k] : g.velocity_y[k] + 0.5 * g.delta_y[k];
      after += node_excess(g, k, dt);
    }
    const double work = after - before;
    acc[0] += work;
    acc[1] += std::hypot(rx, ry);
    acc[2] += 1.0;
    if (to_internal)
      for (int f = 0; f < fields; ++f)
        if (engaged(f)) g.contact_heat[i + f * layer] = -work / mass;
  });
  sim.ledger["contact_work"] += sums[0];
  sim.ledger["contact_impulse_residual"] += sums[1];
  sim.contact_nodes = static_cast<long>(sums[2]);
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
