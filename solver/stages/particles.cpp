// Particle update from the half-step node velocities: density, energy, velocity, position and
// domain, then the EOS at the new state.
#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <tuple>
#include <type_traits>

#include "core/errors.hpp"
#include "core/lanes.hpp"
#include "sim/simulation.hpp"
#include "stages/parallel.hpp"
#include "stages/stages.hpp"
#include "stages/stencil.hpp"

namespace inchm {

void update_particles(Simulation& sim) {
  auto& ps = sim.particles;
  const Grid& g = sim.grid;
  const double dt = sim.dt;
  const double alpha = sim.settings.flip;
  const bool smoothing_to_internal = sim.settings.smoothing_to_internal;
  const double max_half = sim.settings.max_half_width;
  const bool gimp = sim.settings.shape == ShapeKind::Gimp;
  // With the re-projected half-step velocity the work already equals the particles' FLIP
  // kinetic-energy change (processes/reprojection/reprojection_stage.cpp): there is no mismatch to return.
  const bool mismatch_to_internal = !sim.settings.reprojected_half_step;
  const std::size_t n = ps.size();

  // The node sums of one particle (its gather of v^{n+1/2}, dv and, for a PIC share, v^n).
  struct Sums {
    double vhx = 0, vhy = 0, lxx = 0, lyy = 0, dvx = 0, dvy = 0, dv2 = 0, vnx = 0, vny = 0, vhy_area = 0;
  };
  // Pure FLIP (alpha = 1, the default) takes no PIC share, so v^n is not gathered: two of the
  // six node arrays the gather reads.
  const bool pic_share = alpha != 1.0;
  auto gather = [&](std::size_t p, auto with_pic) {
    Sums r;
    for_each_node_hoop(g, sim.shape, p, [&](std::size_t i, double s, double dx, double dy, double sa) {
      r.vhy_area += sa * g.half_y[i];
      r.vhx += s * g.half_x[i];
      r.vhy += s * g.half_y[i];
      r.lxx += g.half_x[i] * dx;
      r.lyy += g.half_y[i] * dy;
      r.dvx += s * g.delta_x[i];
      r.dvy += s * g.delta_y[i];
      r.dv2 += s * (g.delta_x[i] * g.delta_x[i] + g.delta_y[i] * g.delta_y[i]);
      if constexpr (decltype(with_pic)::value) {
        r.vnx += s * g.velocity_x[i];
        r.vny += s * g.velocity_y[i];
      }
    });
    return r;
  };
  // The update of N particles at once (N = 2: one per Pair lane, core/lanes.hpp; the same
  // operations as one at a time, so the same bits); acc gets lane 0's terms, then lane 1's.
  // acc: 0 transfer mismatch, 1 smoothing dissipation, 2 floor energy, 3 floor count, 4 bad particles
  auto update = [&](const auto& p, std::array<double, 5>& acc, auto with_pic) {
    constexpr std::size_t N = std::tuple_size_v<std::decay_t<decltype(p)>>;
    using T = Lanes<N>;
    std::array<Sums, N> sum;
    for (std::size_t k = 0; k < N; ++k) sum[k] = gather(p[k], with_pic);
    auto lanes = [&](double Sums::*field) {
      if constexpr (N == 1) return sum[0].*field;
      else return Pair{sum[0].*field, sum[1].*field};
    };
    const T vhx = lanes(&Sums::vhx), vhy = lanes(&Sums::vhy), lxx = lanes(&Sums::lxx), lyy = lanes(&Sums::lyy);
    const T dvx = lanes(&Sums::dvx), dvy = lanes(&Sums::dvy), dv2 = lanes(&Sums::dv2);
    const T vhy_area = lanes(&Sums::vhy_area);
    const T y = load<N>(ps.y.data(), p);
    const T hoop_rate = sim.geometry.hoop(y) * vhy_area;
    const T div = lxx + lyy + hoop_rate;
    const T m = load<N>(ps.mass.data(), p);
    const T volume_n = load<N>(ps.volume.data(), p);

    // Work of the node forces on this particle, with the very operator that moved the nodes.
    T e = load<N>(ps.energy.data(), p) - dt * volume_n * load<N>(ps.stress_half.data(), p) * div / m;

    // Velocity: FLIP increment, blended with PIC by (1 - alpha).
    const T fx = load<N>(ps.u.data(), p) + dvx, fy = load<N>(ps.w.data(), p) + dvy;
    T ux = fx, uy = fy;
    if constexpr (decltype(with_pic)::value) {
      const T px = lanes(&Sums::vnx) + dvx, py = lanes(&Sums::vny) + dvy;
      ux = alpha * fx + (1.0 - alpha) * px, uy = alpha * fy + (1.0 - alpha) * py;
    }
    // Kinetic energy the grid gained but the FLIP transfer did not give this particle
    // (sum_i S_ip |dv_i|^2 - |dv_p|^2 >= 0): returned to its internal energy.
    const T mismatch = mismatch_to_internal ? 0.5 * m * (dv2 - (dvx * dvx + dvy * dvy)) : T{} + 0.0;
    const T smoothing = 0.5 * m * ((fx * fx + fy * fy) - (ux * ux + uy * uy));
    e += mismatch / m;
    if (smoothing_to_internal) e += smoothing / m;
    const auto floored = e < 0.0;
    const T floor_energy = -e * m;
    e = select(floored, T{} + 0.0, e);
    store<N>(ps.energy.data(), p, e);
    store<N>(ps.u.data(), p, ux);
    store<N>(ps.w.data(), p, uy);

    // Volume change dV = dt V^n div v^{n+1/2}: exactly the volume the work term above used, so
    // dE = -sigma* dV / m holds to round-off (thermodynamic consistency), and in 1D it is the
    // exact Jacobian of the position update x^{n+1} = x^n + dt v^{n+1/2}(x^n).
    const T volume = volume_n * (1.0 + dt * div);
    store<N>(ps.volume.data(), p, volume);
    store<N>(ps.density.data(), p, m / volume);

    store<N>(ps.x.data(), p, load<N>(ps.x.data(), p) + dt * vhx);
    const T y_new = y + dt * vhy;
    store<N>(ps.y.data(), p, y_new);

    if (gimp) {
      // Domain: stretch with the diagonal velocity gradient, then rescale so that its area
      // matches the particle volume exactly.
      const T hx = load<N>(ps.half_x.data(), p) * (1.0 + dt * lxx),
              hy = load<N>(ps.half_y.data(), p) * (1.0 + dt * lyy);
      const T area = volume / sim.geometry.volume_weight(y_new);
      const T scale = lane_sqrt(area / (4.0 * hx * hy));
      const T sx = hx * scale, sy = hy * scale;
      store<N>(ps.half_x.data(), p, select(max_half < sx, T{} + max_half, sx));  // std::min(sx, max_half)
      store<N>(ps.half_y.data(), p, select(max_half < sy, T{} + max_half, sy));
    }
    for (std::size_t k = 0; k < N; ++k) {
      const std::size_t q = p[k];
      acc[0] += lane_of(mismatch, k);
      acc[1] += lane_of(smoothing, k);
      if (lane_of(floored, k)) {
        acc[2] += lane_of(floor_energy, k);
        acc[3] += 1.0;
      }
      if (!(ps.volume[q] > 0.0) || !std::isfinite(ps.energy[q]) || !std::isfinite(ps.u[q] + ps.w[q]) ||
          !std::isfinite(ps.x[q] + ps.y[q]) || !(ps.half_x[q] > 0.0 && ps.half_y[q] > 0.0))
        acc[4] += 1.0;
    }
  };
  const std::size_t pairs = n / 2;
  auto run = [&](auto with_pic) {
    auto sums = parallel_sums<5>(pairs, [&](std::size_t k, std::array<double, 5>& acc) {
      update(std::array<std::size_t, 2>{2 * k, 2 * k + 1}, acc, with_pic);
    });
    if (n % 2 == 1) update(std::array<std::size_t, 1>{n - 1}, sums, with_pic);
    return sums;
  };
  const auto sums = pic_share ? run(std::true_type{}) : run(std::false_type{});
  sim.ledger["transfer_mismatch"] += sums[0];
  sim.ledger["smoothing_dissipation"] += sums[1];
  if (!smoothing_to_internal) sim.ledger["smoothing_to_ledger"] += sums[1];
  sim.ledger["energy_floor_added"] += sums[2];
  sim.ledger["energy_floor_count"] += sums[3];
  if (sums[4] > 0.0) {
    // Rare path: find the first bad particle in order, so the message is deterministic.
    for (std::size_t p = 0; p < n; ++p) {
      if (ps.volume[p] > 0.0 && std::isfinite(ps.energy[p]) && std::isfinite(ps.u[p] + ps.w[p]) &&
          std::isfinite(ps.x[p] + ps.y[p]) && ps.half_x[p] > 0.0 && ps.half_y[p] > 0.0)
        continue;
      std::ostringstream os;
      os << "particle " << ps.id[p] << " (material " << sim.materials[ps.material[p]].name << ") at (" << ps.x[p]
         << ", " << ps.y[p] << ") cm went bad at step " << sim.step + 1 << ": volume " << ps.volume[p] << ", density "
         << ps.density[p] << ", energy " << ps.energy[p] << ", velocity (" << ps.u[p] << ", " << ps.w[p] << ")";
      throw NumericalFailure(os.str());
    }
  }
}

void equation_of_state(Simulation& sim) { sim.evaluate_material_eos(); }

void remove_outflow(Simulation& sim) {
  auto& ps = sim.particles;
  const Grid& g = sim.grid;
  const std::size_t n = ps.size();
  const bool open[4] = {
      sim.boundaries[0].kind == scene::BoundaryKind::Outflow, sim.boundaries[1].kind == scene::BoundaryKind::Outflow,
      sim.boundaries[2].kind == scene::BoundaryKind::Outflow, sim.boundaries[3].kind == scene::BoundaryKind::Outflow};
  std::vector<std::uint8_t> keep(n, 1);
  bool any = false;
  for (std::size_t p = 0; p < n; ++p) {
    const bool out = (open[0] && ps.x[p] < g.x_min()) || (open[1] && ps.x[p] > g.x_max()) ||
                     (open[2] && ps.y[p] < g.y_min()) || (open[3] && ps.y[p] > g.y_max());
    if (!out) continue;
    any = true;
    keep[p] = 0;
    const double m = ps.mass[p];
    sim.ledger["outflow_mass"] += m;
    sim.ledger["outflow_momentum_x"] += m * ps.u[p];
    sim.ledger["outflow_momentum_y"] += m * ps.w[p];
    sim.ledger["outflow_energy"] += m * (0.5 * (ps.u[p] * ps.u[p] + ps.w[p] * ps.w[p]) + ps.energy[p]);
  }
  if (!any) return;
  ps.compact(keep);
  sim.index_materials();
}

void choose_time_step(Simulation& sim) {
  const auto& ps = sim.particles;
  const double h = sim.grid.h();
  const auto& s = sim.settings;
  const std::size_t n = ps.size();
  double fastest = 0.0, fastest_rate = 0.0;
#pragma omp parallel for schedule(static) reduction(max : fastest, fastest_rate)
  for (std::size_t p = 0; p < n; ++p) {
    const double c = ps.sound_speed[p];
    const double speed = std::sqrt(ps.u[p] * ps.u[p] + ps.w[p] * ps.w[p]);
    // The viscous terms act as extra signal speeds: q / (rho c) for the linear part and a
    // diffusion-like limit for the quadratic part.
    const double compress = ps.div_n[p] < 0.0 ? -ps.div_n[p] : 0.0;
    const double viscous = 2.0 * (s.c_linear * c + s.c_quadratic * h * compress);
    fastest = std::max(fastest, c + speed + viscous);
    fastest_rate = std::max(fastest_rate, std::abs(ps.div_n[p]));
  }
  // Solids add the longitudinal elastic wave's limit as a stage of their own (strength_time_step).
  double dt = fastest > 0.0 ? std::min(s.cfl * h / fastest, s.max_dt) : s.max_dt;
  // The volume update V (1 + dt div) must stay well away from zero: near an axis or a centre
  // of convergence the divergence (hoop term ~ w / y) can outrun the sound-speed limit.
  if (fastest_rate > 0.0) dt = std::min(dt, s.max_volume_change / fastest_rate);
  sim.dt_stable = dt;
}

}  // namespace inchm
