// Particle update from the half-step node velocities: density, energy, velocity, position and
// domain, then the EOS at the new state.
#include <omp.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <sstream>

#include "core/errors.hpp"
#include "core/fail_together.hpp"
#include "core/lanes.hpp"
#include "sim/simulation.hpp"
#include "stages/parallel.hpp"
#include "stages/particle_lanes.hpp"
#include "stages/spherical.hpp"
#include "stages/stages.hpp"
#include "stages/stencil.hpp"

namespace inchm {
namespace {

/// The node sums of one particle (its gather of v^{n+1/2}, dv and, for a PIC share, v^n).
struct Sums {
  double vhx = 0, vhy = 0, lxx = 0, lyy = 0, dvx = 0, dvy = 0, dv2 = 0, vnx = 0, vny = 0, vhy_area = 0;
};

/// Particle p's node sums. Pure FLIP (alpha = 1, the default) takes no PIC share, so v^n is
/// not gathered (WithPic false): two of the six node arrays the gather reads.
template <bool WithPic>
inline Sums gather(const Grid& g, const ShapeCache& shape, std::size_t p) {
  Sums r;
  for_each_node_hoop(g, shape, p, [&](std::size_t i, double s, double dx, double dy, double sa) {
    r.vhy_area += sa * g.half_y[i];
    r.vhx += s * g.half_x[i];
    r.vhy += s * g.half_y[i];
    r.lxx += g.half_x[i] * dx;
    r.lyy += g.half_y[i] * dy;
    r.dvx += s * g.delta_x[i];
    r.dvy += s * g.delta_y[i];
    r.dv2 += s * (g.delta_x[i] * g.delta_x[i] + g.delta_y[i] * g.delta_y[i]);
    if constexpr (WithPic) {
      r.vnx += s * g.velocity_x[i];
      r.vny += s * g.velocity_y[i];
    }
  });
  return r;
}

/// What the update reads besides the particles, fixed for the step.
struct ParticleStep {
  const Grid& g;               ///< node fields v^{n+1/2} (half_*), dv (delta_*), v^n (velocity_*)
  const ShapeCache& shape;     ///< the particles' stencils at x^n
  const Geometry& geometry;    ///< the hoop term and the volume weight
  double dt;                   ///< time step [us]
  double alpha;                ///< FLIP share of the velocity update (1: pure FLIP)
  double max_half;             ///< cap on a domain's half-width [cm]
  bool smoothing_to_internal;  ///< the PIC blend's kinetic-energy loss goes to internal energy
  bool mismatch_to_internal;   ///< the FLIP transfer mismatch goes to internal energy
  bool gimp;                   ///< the particles' domains (half_x, half_y) deform with the flow
};

/// The step's settings. With the re-projected half-step velocity the work already equals the
/// particles' FLIP kinetic-energy change (processes/reprojection/reprojection_stage.cpp): there is no mismatch to
/// return.
ParticleStep particle_step(const Simulation& sim) {
  const auto& s = sim.settings;
  return {sim.grid,
          sim.shape,
          sim.geometry,
          sim.dt,
          s.flip,
          s.max_half_width,
          s.smoothing_to_internal,
          !s.reprojected_half_step,
          s.shape == ShapeKind::Gimp};
}

/// The node sums of N particles, one per lane (N = 2: one per Pair lane, core/lanes.hpp).
template <std::size_t N>
struct LaneSums {
  Lanes<N> vhx, vhy, lxx, lyy, dvx, dvy, dv2, vnx, vny, vhy_area;
};

/// The gathers of the particles p, packed into lanes.
template <std::size_t N, bool WithPic>
inline LaneSums<N> gather_lanes(const ParticleStep& s, const std::array<std::size_t, N>& p) {
  std::array<Sums, N> sum;
  for (std::size_t k = 0; k < N; ++k) sum[k] = gather<WithPic>(s.g, s.shape, p[k]);
  auto lanes = [&](double Sums::*field) {
    if constexpr (N == 1) return sum[0].*field;
    else return Pair{sum[0].*field, sum[1].*field};
  };
  return {lanes(&Sums::vhx), lanes(&Sums::vhy), lanes(&Sums::lxx), lanes(&Sums::lyy), lanes(&Sums::dvx),
          lanes(&Sums::dvy), lanes(&Sums::dv2), lanes(&Sums::vnx), lanes(&Sums::vny), lanes(&Sums::vhy_area)};
}

/// A particle's new velocity: the FLIP update f = u^n + dv_p and the blend u with PIC.
template <class T>
struct Velocity {
  T fx, fy, ux, uy;
};

/// Velocity: FLIP increment, blended with PIC (v^n_p + dv_p) by (1 - alpha).
template <std::size_t N, bool WithPic>
inline Velocity<Lanes<N>> new_velocity(const ParticleStep& s, const ParticleStore& ps,
                                       const std::array<std::size_t, N>& p, const LaneSums<N>& v) {
  using T = Lanes<N>;
  const T fx = load<N>(ps.u.data(), p) + v.dvx, fy = load<N>(ps.w.data(), p) + v.dvy;
  Velocity<T> r{fx, fy, fx, fy};
  if constexpr (WithPic) {
    const T px = v.vnx + v.dvx, py = v.vny + v.dvy;
    r.ux = s.alpha * fx + (1.0 - s.alpha) * px, r.uy = s.alpha * fy + (1.0 - s.alpha) * py;
  }
  return r;
}

/// The new specific internal energy and the terms the ledger books (acc 0 to 3).
template <class T>
struct Energy {
  T e, mismatch, smoothing, floor_energy;
  decltype(T{} < 0.0) floored;  ///< e fell below zero and was raised to it
};

/// The energy e after the work term, plus the kinetic energy the grid gained but the FLIP
/// transfer did not give this particle (sum_i S_ip |dv_i|^2 - |dv_p|^2 >= 0) and, if so set,
/// what the PIC blend took from the FLIP velocity; floored at zero.
template <std::size_t N>
inline Energy<Lanes<N>> settle_energy(const ParticleStep& s, Lanes<N> e, Lanes<N> m, const LaneSums<N>& v,
                                      const Velocity<Lanes<N>>& u) {
  using T = Lanes<N>;
  const T mismatch = s.mismatch_to_internal ? 0.5 * m * (v.dv2 - (v.dvx * v.dvx + v.dvy * v.dvy)) : T{} + 0.0;
  const T smoothing = 0.5 * m * ((u.fx * u.fx + u.fy * u.fy) - (u.ux * u.ux + u.uy * u.uy));
  e += mismatch / m;
  if (s.smoothing_to_internal) e += smoothing / m;
  const auto floored = e < 0.0;
  const T floor_energy = -e * m;
  return {select(floored, T{} + 0.0, e), mismatch, smoothing, floor_energy, floored};
}

/// Domain: stretch with the diagonal velocity gradient, then rescale so that its area matches
/// the particle volume exactly; no half-width beyond max_half.
template <std::size_t N>
inline void reshape_domain(const ParticleStep& s, ParticleStore& ps, const std::array<std::size_t, N>& p,
                           const LaneSums<N>& v, Lanes<N> volume, Lanes<N> y_new) {
  using T = Lanes<N>;
  const T hx = load<N>(ps.half_x.data(), p) * (1.0 + s.dt * v.lxx),
          hy = load<N>(ps.half_y.data(), p) * (1.0 + s.dt * v.lyy);
  const T area = volume / s.geometry.volume_weight(y_new);
  const T scale = lane_sqrt(area / (4.0 * hx * hy));
  const T sx = hx * scale, sy = hy * scale;
  store<N>(ps.half_x.data(), p, select(s.max_half < sx, T{} + s.max_half, sx));  // std::min(sx, max_half)
  store<N>(ps.half_y.data(), p, select(s.max_half < sy, T{} + s.max_half, sy));
}

/// Whether particle q's new state is usable (positive volume and domain, finite values).
inline bool healthy(const ParticleStore& ps, std::size_t q) {
  return ps.volume[q] > 0.0 && std::isfinite(ps.energy[q]) && std::isfinite(ps.u[q] + ps.w[q]) &&
         std::isfinite(ps.x[q] + ps.y[q]) && ps.half_x[q] > 0.0 && ps.half_y[q] > 0.0;
}

/// The ledger terms of the particles p, lane 0's then lane 1's. acc: 0 transfer mismatch,
/// 1 smoothing dissipation, 2 floor energy, 3 floor count, 4 bad particles.
template <std::size_t N>
inline void tally(const ParticleStore& ps, const std::array<std::size_t, N>& p, const Energy<Lanes<N>>& t,
                  std::array<double, 5>& acc) {
  for (std::size_t k = 0; k < N; ++k) {
    acc[0] += lane_of(t.mismatch, k);
    acc[1] += lane_of(t.smoothing, k);
    if (lane_of(t.floored, k)) {
      acc[2] += lane_of(t.floor_energy, k);
      acc[3] += 1.0;
    }
    if (!healthy(ps, p[k])) acc[4] += 1.0;
  }
}

/// The update of N particles at once (N = 2: one per Pair lane, core/lanes.hpp; the same
/// operations as one at a time, so the same bits).
template <std::size_t N, bool WithPic>
inline void update_lanes(const ParticleStep& s, ParticleStore& ps, const std::array<std::size_t, N>& p,
                         std::array<double, 5>& acc) {
  using T = Lanes<N>;
  const LaneSums<N> v = gather_lanes<N, WithPic>(s, p);
  const T y = load<N>(ps.y.data(), p);
  const T hoop_rate = s.geometry.hoop(y) * v.vhy_area;
  const T div = v.lxx + v.lyy + hoop_rate;
  const T m = load<N>(ps.mass.data(), p);
  const T volume_n = load<N>(ps.volume.data(), p);
  // Work of the node forces on this particle, with the very operator that moved the nodes.
  const T e = load<N>(ps.energy.data(), p) - s.dt * volume_n * load<N>(ps.stress_half.data(), p) * div / m;
  const Velocity<T> u = new_velocity<N, WithPic>(s, ps, p, v);
  const Energy<T> t = settle_energy<N>(s, e, m, v, u);
  store<N>(ps.energy.data(), p, t.e);
  store<N>(ps.u.data(), p, u.ux);
  store<N>(ps.w.data(), p, u.uy);
  // Volume change dV = dt V^n div v^{n+1/2}: exactly the volume the work term above used, so
  // dE = -sigma* dV / m holds to round-off (thermodynamic consistency), and in 1D it is the
  // exact Jacobian of the position update x^{n+1} = x^n + dt v^{n+1/2}(x^n).
  const T volume = volume_n * (1.0 + s.dt * div);
  store<N>(ps.volume.data(), p, volume);
  store<N>(ps.density.data(), p, m / volume);
  store<N>(ps.x.data(), p, load<N>(ps.x.data(), p) + s.dt * v.vhx);
  const T y_new = y + s.dt * v.vhy;
  store<N>(ps.y.data(), p, y_new);
  if (s.gimp) reshape_domain<N>(s, ps, p, v, volume, y_new);
  tally<N>(ps, p, t, acc);
}

/// The arrays and settings of the step for the lane kernel (stages/particle_lanes.hpp).
ParticleLanes lane_arguments(const ParticleStep& s, ParticleStore& ps, bool with_pic) {
  const Grid& g = s.g;
  const ShapeCache& sc = s.shape;
  ParticleLanes a;
  a.dt = s.dt, a.alpha = s.alpha, a.max_half = s.max_half;
  a.with_pic = with_pic, a.smoothing_to_internal = s.smoothing_to_internal;
  a.mismatch_to_internal = s.mismatch_to_internal, a.gimp = s.gimp, a.axisymmetric = s.geometry.axisymmetric();
  a.half_x = g.half_x.data(), a.half_y = g.half_y.data(), a.delta_x = g.delta_x.data(), a.delta_y = g.delta_y.data();
  a.velocity_x = g.velocity_x.data(), a.velocity_y = g.velocity_y.data();
  a.stride = g.stride(), a.column_offset = g.column_offset(), a.row_offset = g.row_offset();
  a.first_i = sc.first_i.data(), a.first_j = sc.first_j.data(), a.count_i = sc.count_i.data();
  a.count_j = sc.count_j.data(), a.wx = sc.wx.data(), a.dwx = sc.dwx.data(), a.wy = sc.wy.data();
  a.dwy = sc.dwy.data(), a.wy_area = sc.radial ? sc.wy_area.data() : sc.wy.data();
  a.x = ps.x.data(), a.y = ps.y.data(), a.u = ps.u.data(), a.w = ps.w.data(), a.energy = ps.energy.data();
  a.volume = ps.volume.data(), a.density = ps.density.data(), a.dom_x = ps.half_x.data(), a.dom_y = ps.half_y.data();
  a.mass = ps.mass.data(), a.stress_half = ps.stress_half.data();
  return a;
}

/// update_lanes over all particles: each thread takes the pairs of particles that
/// parallel_sums' static schedule gives it (so its ledger sums, and their total in thread order,
/// keep the bits of the pair-by-pair loop), runs their full SIMD blocks in the lane kernel
/// (particle_lanes.hpp) and the pairs left after them here; the last particle alone when the
/// count is odd.
template <bool WithPic>
std::array<double, 5> update_all(const ParticleStep& s, ParticleStore& ps) {
  const std::size_t n = ps.size(), pairs = n / 2;
  const ParticleLanes lanes = lane_arguments(s, ps, WithPic);
  const int threads = omp_get_max_threads();
  ThreadPartials<5> partial(threads);
#pragma omp parallel num_threads(threads)
  {
    std::array<double, 5> acc{};
    std::size_t lo = pairs, hi = 0;
#pragma omp for schedule(static)
    for (std::size_t k = 0; k < pairs; ++k) lo = std::min(lo, k), hi = k + 1;  // this thread's pairs
    if (lo < hi) {
      std::size_t p = update_particles_lanes(lanes, 2 * lo, 2 * hi, acc);
      for (; p + 1 < 2 * hi; p += 2) update_lanes<2, WithPic>(s, ps, std::array<std::size_t, 2>{p, p + 1}, acc);
    }
    partial[static_cast<std::size_t>(omp_get_thread_num())] = acc;
  }
  std::array<double, 5> sums = partial.total();
  if (n % 2 == 1) update_lanes<1, WithPic>(s, ps, std::array<std::size_t, 1>{n - 1}, sums);
  return sums;
}

/// Rare path (update_all counted a bad particle): the message for the first one in order, so
/// it is deterministic.
std::string first_bad_particle(const Simulation& sim) {
  const auto& ps = sim.particles;
  for (std::size_t p = 0; p < ps.size(); ++p) {
    if (healthy(ps, p)) continue;
    std::ostringstream os;
    os << "particle " << ps.id[p] << " (material " << sim.materials[ps.material[p]].name << ") at (" << ps.x[p] << ", "
       << ps.y[p] << ") cm went bad at step " << sim.step + 1 << ": volume " << ps.volume[p] << ", density "
       << ps.density[p] << ", energy " << ps.energy[p] << ", velocity (" << ps.u[p] << ", " << ps.w[p] << ")";
    return os.str();
  }
  return "a particle went bad";
}

}  // namespace

void update_particles(Simulation& sim) {
  const ParticleStep s = particle_step(sim);
  const auto sums = sim.geometry.spherical() ? spherical::update_particles(sim)
                    : s.alpha != 1.0         ? update_all<true>(s, sim.particles)
                                             : update_all<false>(s, sim.particles);
  sim.ledger["transfer_mismatch"] += sums[0];
  sim.ledger["smoothing_dissipation"] += sums[1];
  if (!s.smoothing_to_internal) sim.ledger["smoothing_to_ledger"] += sums[1];
  sim.ledger["energy_floor_added"] += sums[2];
  sim.ledger["energy_floor_count"] += sums[3];
  fail_together(sim.comm(), sums[4] > 0.0, [&] { return first_bad_particle(sim); });
}

void equation_of_state(Simulation& sim) { sim.evaluate_material_eos(); }

void remove_outflow(Simulation& sim) {
  auto& ps = sim.particles;
  const Grid& g = sim.grid;
  const std::size_t n = ps.size();
  const bool open[4] = {
      sim.boundaries[0].kind == scene::BoundaryKind::Outflow, sim.boundaries[1].kind == scene::BoundaryKind::Outflow,
      sim.boundaries[2].kind == scene::BoundaryKind::Outflow, sim.boundaries[3].kind == scene::BoundaryKind::Outflow};
  double& out_mass = sim.ledger["outflow_mass"];
  double& out_px = sim.ledger["outflow_momentum_x"];
  double& out_py = sim.ledger["outflow_momentum_y"];
  double& out_energy = sim.ledger["outflow_energy"];
  auto outside = [&](std::size_t p) {
    if (sim.geometry.spherical()) return open[1] && std::hypot(ps.x[p], ps.y[p]) > g.x_max();  // r > r_max
    return (open[0] && ps.x[p] < g.x_min()) || (open[1] && ps.x[p] > g.x_max()) || (open[2] && ps.y[p] < g.y_min()) ||
           (open[3] && ps.y[p] > g.y_max());
  };
  std::size_t first_out = 0;
  while (first_out < n && !outside(first_out)) ++first_out;
  if (first_out == n) return;  // the usual step: nothing leaves, nothing allocated
  std::vector<std::uint8_t> keep(n, 1);
  for (std::size_t p = first_out; p < n; ++p) {
    if (!outside(p)) continue;
    keep[p] = 0;
    const double m = ps.mass[p];
    out_mass += m;
    out_px += m * ps.u[p];
    out_py += m * ps.w[p];
    out_energy += m * (0.5 * (ps.u[p] * ps.u[p] + ps.w[p] * ps.w[p]) + ps.energy[p]);
  }
  ps.compact(keep);
  sim.index_materials();
}

namespace {

/// Particle p's signal speed for the time step: c + |v| + the viscous terms, which act as
/// extra signal speeds (q / (rho c) for the linear part, a diffusion-like limit for the
/// quadratic part) [cm/us].
inline double signal_speed(const ParticleStore& ps, std::size_t p, const SchemeSettings& s, double h) {
  const double c = ps.sound_speed[p];
  const double speed = std::sqrt(ps.u[p] * ps.u[p] + ps.w[p] * ps.w[p]);
  const double compress = ps.div_n[p] < 0.0 ? -ps.div_n[p] : 0.0;
  const double viscous = 2.0 * (s.c_linear * c + s.c_quadratic * h * compress);
  return c + speed + viscous;
}

}  // namespace

std::string fastest_particle(const Simulation& sim) {
  const auto& ps = sim.particles;
  std::size_t best = 0;
  double fastest = -1.0;
  for (std::size_t p = 0; p < ps.size(); ++p) {
    const double v = signal_speed(ps, p, sim.settings, sim.grid.h());
    if (v > fastest) fastest = v, best = p;
  }
  if (fastest < 0.0) return "no particles";
  std::ostringstream os;
  os << "particle " << ps.id[best] << " (material " << sim.materials[ps.material[best]].name << ") at (" << ps.x[best]
     << ", " << ps.y[best] << ") cm: speed " << std::hypot(ps.u[best], ps.w[best]) << " cm/us, sound speed "
     << ps.sound_speed[best] << " cm/us, signal speed " << fastest << " cm/us (the rest is artificial viscosity's)";
  return os.str();
}

void choose_time_step(Simulation& sim) {
  const auto& ps = sim.particles;
  const double h = sim.grid.h();
  const auto& s = sim.settings;
  const std::size_t n = ps.size();
  double fastest = 0.0, fastest_rate = 0.0;
  if (sim.geometry.spherical()) {
    // Cells of dr x r dtheta: each particle's crossing rate of its own cell's smaller side, taken
    // as the signal speed over h of a square grid (dt = cfl h / fastest below).
#pragma omp parallel for schedule(static) reduction(max : fastest, fastest_rate)
    for (std::size_t p = 0; p < n; ++p) {
      const double size = spherical::cell_size(sim, p);
      fastest = std::max(fastest, signal_speed(ps, p, s, size) * (h / size));
      fastest_rate = std::max(fastest_rate, std::abs(ps.div_n[p]));
    }
  } else {
#pragma omp parallel for schedule(static) reduction(max : fastest, fastest_rate)
    for (std::size_t p = 0; p < n; ++p) {
      fastest = std::max(fastest, signal_speed(ps, p, s, h));
      fastest_rate = std::max(fastest_rate, std::abs(ps.div_n[p]));
    }
  }
  fastest = sim.comm().max(fastest), fastest_rate = sim.comm().max(fastest_rate);  // every rank: one dt
  // Solids add the longitudinal elastic wave's limit as a stage of their own (strength_time_step).
  double dt = fastest > 0.0 ? std::min(s.cfl * h / fastest, s.max_dt) : s.max_dt;
  // The volume update V (1 + dt div) must stay well away from zero: near an axis or a centre
  // of convergence the divergence (hoop term ~ w / y) can outrun the sound-speed limit.
  if (fastest_rate > 0.0) dt = std::min(dt, s.max_volume_change / fastest_rate);
  sim.dt_stable = dt;
}

}  // namespace inchm
