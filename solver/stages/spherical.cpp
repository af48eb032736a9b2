// The core stages on a spherical (r, theta) grid: weights, transfers, forces and the particle
// update in the nodes' local components (stages/spherical.hpp; docs/scheme.md, "Spherical grids").
#include "stages/spherical.hpp"

#include <algorithm>
#include <cmath>

#include "core/fail_together.hpp"
#include "shape/spherical_weights.hpp"
#include "sim/simulation.hpp"
#include "stages/fold_sides.hpp"
#include "stages/parallel.hpp"
#include "stages/stages.hpp"
#include "stages/stencil.hpp"

namespace inchm::spherical {
namespace {

/// f(node, S, g_r, g_t, h_r, h_t) over particle p's stencil (stages/spherical.hpp).
template <Walk W = Walk::Exact, class F>
inline void for_each_node_spherical(const Grid& grid, const ShapeCache& sc, double r0, std::size_t p, F&& f) {
  const ShapeWeights c = weights_of(sc, p);
  const double* hr = &sc.hx[p * kMaxNodes1d];
  const double* ht = &sc.hy[p * kMaxNodes1d];
  detail::walk<W>(grid, c, [&](std::size_t i, int a, int b) {
    f(i, c.wx[a] * c.wy[b], c.dwx[a] * c.wy[b], r0 * hr[a] * c.dwy[b], hr[a] * c.wy[b], hr[a] * ht[b]);
  });
}

/// The radial core r < R0 / 2, where the grid's angular spacing r dtheta is below half its
/// radial one, and the ramp out to R0 (where r dtheta = dr) over which a particle's angular
/// terms come in. Angular modes finer than the cells are not resolved next to the centre, and
/// their coupling (~ 1 / (r dtheta)) would limit the step as r -> 0: measured on Noh's problem,
/// a checkerboard in theta grew 7x a step at dt ~ h dtheta / c next to the centre, and the
/// stable step, r dtheta / c at the innermost particle, fell to 1e-5 us as the flow converged.
/// A core particle is taken as radial: its velocity gradient and its force use u_r alone (L_rr
/// and the hoop rates L_tt = L_phiphi = sum h_r u_r); it still moves with the node velocity,
/// u_theta included. Outside the core its angular terms (those with u_theta, and the angular
/// derivatives of u_r) carry the share angular_share(), a smoothstep from 0 at R0 / 2 to 1 at
/// R0, in the gradient and in the force alike: the same operator both ways, so the work
/// identity holds, and a spherically symmetric flow is unchanged.
///
/// The core's sharp edge grew an angular mode in the ring just outside it, next to the axis:
/// Sedov's |u_theta| / |u_r| 2.3e-8 at step 600, 0.28 at step 2000, and the near-empty core's
/// step fell to 3e-6 us (71 000 steps to t = 0.5, its pressure drained by 99 %). Measured at
/// step 4000 with ramps (linear; smoothstep) to R0: -; 3.0e-7, to 1.5 R0: 6.8e-6; 3.2e-10, to
/// 2 R0: 4.2e-8; 5.5e-9. With the smoothsteps the run reaches t = 0.5 in 15 000 - 23 000 steps
/// with the shock's angular spread at round-off. The ramp's cost: a particle inside R0 has its
/// angular forces cut, and the axial momentum is kept less well (the Verney shell, which
/// collapses from 1.05 R0 to 0.8 R0: 3.3e-4 of its scale against 4.7e-7 with the sharp edge;
/// 4.6e-3 with the ramp to 1.5 R0). So the ramp ends at R0, the least of them.
inline double core_radius(const Simulation& sim) { return 0.5 * sim.geometry.logical_radius(); }
inline double angular_share(const Simulation& sim, std::size_t p) {
  const double core = core_radius(sim), outer = sim.geometry.logical_radius();
  const double r2 = sim.particles.x[p] * sim.particles.x[p] + sim.particles.y[p] * sim.particles.y[p];
  if (r2 < core * core) return 0.0;
  if (r2 >= outer * outer) return 1.0;
  const double t = (std::sqrt(r2) - core) / (outer - core);
  return t * t * (3.0 - 2.0 * t);
}

/// The gradient of the node field (vr, vt) at particle p in its local basis (r, theta, phi).
struct LocalGradient {
  double rr = 0, rt = 0, tr = 0, tt = 0, pp = 0;
  /// The rate of the domain's logical angular width: (1/r) du_t/dtheta.
  double eta_rate = 0;
};

/// `at_node(i, S)` is called at every stencil node on the same walk (the particle update's
/// gathers ride along instead of walking the stencil a second time).
template <class AtNode>
inline LocalGradient local_gradient(const Simulation& sim, std::size_t p, const std::vector<double>& vr,
                                    const std::vector<double>& vt, AtNode&& at_node) {
  LocalGradient l;
  double hr_ur = 0, hr_ut = 0;
  const double phi = angular_share(sim, p);
  if (phi == 0.0) {
    for_each_node_spherical(sim.grid, sim.shape, sim.geometry.logical_radius(), p,
                            [&](std::size_t i, double s, double gr, double, double hr, double) {
                              at_node(i, s);
                              l.rr += gr * vr[i];
                              hr_ur += hr * vr[i];
                            });
    l.tt = l.pp = hr_ur;
    return l;
  }
  for_each_node_spherical(sim.grid, sim.shape, sim.geometry.logical_radius(), p,
                          [&](std::size_t i, double s, double gr, double gt, double hr, double ht) {
                            at_node(i, s);
                            l.rr += gr * vr[i];
                            l.rt += gt * vr[i];
                            l.tr += gr * vt[i];
                            l.eta_rate += gt * vt[i];
                            hr_ur += hr * vr[i];
                            hr_ut += hr * vt[i];
                            l.pp += ht * vt[i];
                          });
  if (phi < 1.0) {
    l.rt = phi * (l.rt - hr_ut);
    l.tr *= phi;
    l.eta_rate *= phi;
    l.pp *= phi;
  } else {
    l.rt -= hr_ut;
  }
  l.tt = l.eta_rate + hr_ur;
  l.pp += hr_ur;
  return l;
}

inline LocalGradient local_gradient(const Simulation& sim, std::size_t p, const std::vector<double>& vr,
                                    const std::vector<double>& vt) {
  return local_gradient(sim, p, vr, vt, [](std::size_t, double) {});
}

/// Particle p's logical radial half-width for which its domain's volume of revolution is V,
/// keeping the angular one: a radially symmetric flow keeps every angular width, so domains
/// that tile a ring keep tiling it (the exact angular balance, shape/spherical_weights.hpp).
/// Solves ((xi + a)^3 - (xi - a)^3) / 3 = 2 a xi^2 + 2 a^3 / 3 = R by Newton from the stretched a.
inline double radial_half_width(const Geometry& geo, double xi, double eta, double a, double b, double volume) {
  // the same factor sin(theta) for every domain of a ring (Geometry::angular_measure), clipped
  // only where the domain reaches past the axis (a particle that drifted next to it: without
  // the clip its measure 2 sin(theta) sin(beta) tends to 0 and the radial width runs away)
  const double angular = geo.angular_measure(eta, b);
  const double target = volume / (2.0 * std::numbers::pi * angular);
  for (int k = 0; k < 4; ++k) {
    const double f = 2.0 * a * xi * xi + 2.0 * a * a * a / 3.0 - target;
    const double df = 2.0 * xi * xi + 2.0 * a * a;
    a -= f / df;
  }
  return a;
}

/// A side theta = const that is a symmetry plane (a cone, or the plane theta = 90 degrees):
/// a particle that steps across it is its mirror image on the other side, reflected back.
struct MirrorSide {
  double c = 1, s = 0;  ///< the side's direction (cos, sin of its angle)
  double beyond = 1;    ///< +1: past theta_max (c y - s x > 0); -1: before theta_min
  void reflect(double& x, double& y, double& u, double& w) const {
    const double along = c * x + s * y, speed = c * u + s * w;
    x = 2.0 * along * c - x, y = 2.0 * along * s - y;
    u = 2.0 * speed * c - u, w = 2.0 * speed * s - w;
  }
};

/// The spherical grid's symmetry sides in theta (the axis at 0 or 180 degrees has its own
/// mirror, y -> -y, in update_particles).
inline std::vector<MirrorSide> symmetry_sides(const Simulation& sim) {
  std::vector<MirrorSide> out;
  const double r0 = sim.geometry.logical_radius();
  const auto side = [&](scene::Side which) { return sim.boundaries[static_cast<int>(which)].kind; };
  if (side(scene::Side::YMin) == scene::BoundaryKind::Symmetry) {
    const double theta = sim.grid.y_min() / r0;
    out.push_back({std::cos(theta), std::sin(theta), -1.0});
  }
  if (side(scene::Side::YMax) == scene::BoundaryKind::Symmetry) {
    const double theta = sim.grid.y_max() / r0;
    out.push_back({std::cos(theta), std::sin(theta), 1.0});
  }
  return out;
}

}  // namespace

double cell_size(const Simulation& sim, std::size_t p) {
  const auto& ps = sim.particles;
  const double h = sim.grid.h();
  // The angular spacing r dtheta at the particle, but not below h / 2: the particles of the
  // radial core see no angular gradients (angular_share()).
  const double r = std::max(std::hypot(ps.x[p], ps.y[p]), core_radius(sim));
  return std::min(h, r * h / sim.geometry.logical_radius());
}

void to_cartesian_at_node(const Simulation& sim, std::size_t i, double jr, double jt, double& jx, double& jy) {
  const double theta = sim.grid.node_y(sim.grid.j_of(i)) / sim.geometry.logical_radius();
  to_cartesian(std::cos(theta), std::sin(theta), jr, jt, jx, jy);
}

void locate_particles(Simulation& sim) {
  auto& ps = sim.particles;
  auto& sc = sim.shape;
  const Grid& g = sim.grid;
  const Geometry& geo = sim.geometry;
  const std::size_t n = ps.size();
  sc.resize_spherical(n);
  const FoldSides fold_r = fold_sides(sim, 0), fold_t = fold_sides(sim, 1);
  long outside = -1;
#pragma omp parallel for schedule(static) reduction(max : outside)
  for (std::size_t p = 0; p < n; ++p) {
    double xi = 0, eta = 0;
    geo.logical(ps.x[p], ps.y[p], xi, eta);
    const double radius = std::hypot(ps.x[p], ps.y[p]);
    sc.cos_t[p] = radius > 0.0 ? ps.x[p] / radius : 1.0;
    sc.sin_t[p] = radius > 0.0 ? ps.y[p] / radius : 0.0;
    SphericalWeights1d wr = spherical_radial_weights(xi, ps.half_x[p], g.x_min(), g.h());
    SphericalWeights1d wt = spherical_angular_weights(eta, ps.half_y[p], g.y_min(), g.h(), geo.logical_radius());
    bool bad = !std::isfinite(xi) || !std::isfinite(eta);
    for (auto* d : {&wr, &wt}) {
      const int cells = d == &wr ? g.cells_x() : g.cells_y();
      bad = bad || d->first < -Grid::kGhost || d->first + std::max(d->count, 3) - 1 > cells + Grid::kGhost;
      fold_onto_faces(d == &wr ? fold_r : fold_t, d->first, d->count, d->w, d->dw, &d->hoop);
    }
    const std::size_t o = p * kMaxNodes1d;
    sc.first_i[p] = wr.first, sc.count_i[p] = static_cast<std::uint8_t>(wr.count);
    sc.first_j[p] = wt.first, sc.count_j[p] = static_cast<std::uint8_t>(wt.count);
    for (int k = 0; k < kMaxNodes1d; ++k) {
      sc.wx[o + k] = wr.w[k], sc.dwx[o + k] = wr.dw[k], sc.hx[o + k] = wr.hoop[k];
      sc.wy[o + k] = wt.w[k], sc.dwy[o + k] = wt.dw[k], sc.hy[o + k] = wt.hoop[k];
    }
    if (bad) outside = std::max(outside, static_cast<long>(p));
  }
  fail_together(sim.comm(), outside >= 0, [&] { return left_the_grid(sim, static_cast<std::size_t>(outside)); });
}

void project_to_grid(Simulation& sim) {
  auto& ps = sim.particles;
  Grid& g = sim.grid;
  const auto& sc = sim.shape;
  scatter_to_nodes<3>(ps.size(), g, {g.mass.data(), g.velocity_x.data(), g.velocity_y.data()}, sim.scatter_buffer,
                      [&](std::size_t p, std::array<double*, 3>& out) {
                        double ur = 0, ut = 0;
                        to_local(sc.cos_t[p], sc.sin_t[p], ps.u[p], ps.w[p], ur, ut);
                        const double m = ps.mass[p], mr = m * ur, mt = m * ut;
                        for_each_node<Walk::Padded>(g, sc, p, [&](std::size_t i, double s, double, double) {
                          out[0][i] += s * m;
                          out[1][i] += s * mr;
                          out[2][i] += s * mt;
                        });
                      });
  node_velocities_from_momentum(g);
}

double divergence_at(const Simulation& sim, std::size_t p, const std::vector<double>& vr,
                     const std::vector<double>& vt) {
  const LocalGradient l = local_gradient(sim, p, vr, vt);
  return l.rr + l.tt + l.pp;
}

VelocityGradient gradient_at(const Simulation& sim, std::size_t p, const std::vector<double>& vr,
                             const std::vector<double>& vt) {
  const LocalGradient l = local_gradient(sim, p, vr, vt);
  const double c = sim.shape.cos_t[p], s = sim.shape.sin_t[p];
  // L = R L_local R^T, R = [e_r e_theta] = [[c, -s], [s, c]]
  VelocityGradient g;
  g.xx = c * c * l.rr - c * s * (l.rt + l.tr) + s * s * l.tt;
  g.xy = c * s * (l.rr - l.tt) + c * c * l.rt - s * s * l.tr;
  g.yx = c * s * (l.rr - l.tt) - s * s * l.rt + c * c * l.tr;
  g.yy = s * s * l.rr + c * s * (l.rt + l.tr) + c * c * l.tt;
  g.tt = l.pp;
  return g;
}

void node_forces(Simulation& sim, bool deviator) {
  auto& ps = sim.particles;
  Grid& g = sim.grid;
  const auto& sc = sim.shape;
  const double r0 = sim.geometry.logical_radius();
  scatter_to_nodes<2>(ps.size(), g, {g.force_x.data(), g.force_y.data()}, sim.scatter_buffer,
                      [&](std::size_t p, std::array<double*, 2>& out) {
                        const double v = ps.volume[p], pressure = ps.stress_half[p];
                        // sigma = -(P + q) I + S in the particle's local basis
                        double srr = -pressure, stt = -pressure, srt = 0.0, spp = -pressure;
                        const double phi = angular_share(sim, p);
                        const bool radial_only = phi == 0.0;
                        if (deviator) {
                          const double c = sc.cos_t[p], s = sc.sin_t[p];
                          const double xx = ps.dev_half_xx[p], yy = ps.dev_half_yy[p], xy = ps.dev_half_xy[p];
                          srr += c * c * xx + 2.0 * c * s * xy + s * s * yy;
                          stt += s * s * xx - 2.0 * c * s * xy + c * c * yy;
                          srt += c * s * (yy - xx) + (c * c - s * s) * xy;
                          spp -= xx + yy;
                        }
                        for_each_node_spherical<Walk::Padded>(
                            g, sc, r0, p, [&](std::size_t i, double, double gr, double gt, double hr, double ht) {
                              if (radial_only) {  // the radial core: angular_share()
                                out[0][i] -= v * (srr * gr + (stt + spp) * hr);
                                return;
                              }
                              out[0][i] -= v * (srr * gr + (phi * srt) * gt + (stt + spp) * hr);
                              out[1][i] -= (v * phi) * (srt * gr + stt * gt - srt * hr + spp * ht);
                            });
                      });
}

std::array<double, 5> update_particles(Simulation& sim) {
  auto& ps = sim.particles;
  const Grid& g = sim.grid;
  const auto& sc = sim.shape;
  const auto& st = sim.settings;
  const Geometry& geo = sim.geometry;
  const double dt = sim.dt, alpha = st.flip;
  const bool mismatch_to_internal = !st.reprojected_half_step;
  const std::size_t n = ps.size();
  const std::vector<MirrorSide> mirrors = symmetry_sides(sim);
  const auto sums = parallel_sums<5>(n, [&](std::size_t p, std::array<double, 5>& acc) {
    // gathers in the nodes' local components
    double vr = 0, vt = 0, dvr = 0, dvt = 0, dv2 = 0, nr = 0, nt = 0;
    const LocalGradient l = local_gradient(sim, p, g.half_x, g.half_y, [&](std::size_t i, double s) {
      vr += s * g.half_x[i];
      vt += s * g.half_y[i];
      dvr += s * g.delta_x[i];
      dvt += s * g.delta_y[i];
      dv2 += s * (g.delta_x[i] * g.delta_x[i] + g.delta_y[i] * g.delta_y[i]);
      if (alpha != 1.0) {
        nr += s * g.velocity_x[i];
        nt += s * g.velocity_y[i];
      }
    });
    const double div = l.rr + l.tt + l.pp;
    const double c = sc.cos_t[p], s = sc.sin_t[p];
    double vx = 0, vy = 0, dvx = 0, dvy = 0;
    to_cartesian(c, s, vr, vt, vx, vy);
    to_cartesian(c, s, dvr, dvt, dvx, dvy);
    const double m = ps.mass[p], volume_n = ps.volume[p];
    double e = ps.energy[p] - dt * volume_n * ps.stress_half[p] * div / m;
    // velocity: FLIP, blended with PIC by 1 - alpha
    const double fx = ps.u[p] + dvx, fy = ps.w[p] + dvy;
    double ux = fx, uy = fy;
    if (alpha != 1.0) {
      double px = 0, py = 0;
      to_cartesian(c, s, nr + dvr, nt + dvt, px, py);
      ux = alpha * fx + (1.0 - alpha) * px, uy = alpha * fy + (1.0 - alpha) * py;
    }
    const double mismatch = mismatch_to_internal ? 0.5 * m * (dv2 - (dvr * dvr + dvt * dvt)) : 0.0;
    const double smoothing = 0.5 * m * ((fx * fx + fy * fy) - (ux * ux + uy * uy));
    e += mismatch / m;
    if (st.smoothing_to_internal) e += smoothing / m;
    acc[0] += mismatch;
    acc[1] += smoothing;
    if (e < 0.0) {
      acc[2] += -e * m;
      acc[3] += 1.0;
      e = 0.0;
    }
    ps.energy[p] = e;
    ps.u[p] = ux;
    ps.w[p] = uy;
    const double volume = volume_n * (1.0 + dt * div);
    ps.volume[p] = volume;
    ps.density[p] = m / volume;
    ps.x[p] += dt * vx;
    ps.y[p] += dt * vy;
    const double along = c * ps.x[p] + s * ps.y[p];
    if (along < 0.0) {
      // Past the centre, a wall (its nodes at rest): a particle next to it whose domain reaches
      // the next ring moves with that ring's velocity and can step over r = 0 (Sedov's hot core,
      // with particle speeds near 2c). It is reflected back at the plane through the centre
      // normal to its ray, its radial velocity reversed: its kinetic energy kept.
      ps.x[p] -= 2.0 * along * c, ps.y[p] -= 2.0 * along * s;
      const double radial = c * ps.u[p] + s * ps.w[p];
      ps.u[p] -= 2.0 * radial * c, ps.w[p] -= 2.0 * radial * s;
    }
    for (const MirrorSide& m : mirrors)
      if (m.beyond * (m.c * ps.y[p] - m.s * ps.x[p]) > 0.0) m.reflect(ps.x[p], ps.y[p], ps.u[p], ps.w[p]);
    if (ps.y[p] < 0.0) {
      // Across the axis: the same ring of the body of revolution seen from the other side. The
      // particle's image (y, w) -> (-y, -w) keeps its axial momentum and its energy.
      ps.y[p] = -ps.y[p];
      ps.w[p] = -ps.w[p];
    }
    // domain: the angular width with its own rate, the radial one from the volume
    double xi = 0, eta = 0;
    geo.logical(ps.x[p], ps.y[p], xi, eta);
    const double b = std::min(ps.half_y[p] * (1.0 + dt * l.eta_rate), st.max_half_width);
    const double a = radial_half_width(geo, xi, eta, ps.half_x[p] * (1.0 + dt * l.rr), b, volume);
    ps.half_x[p] = std::min(a, st.max_half_width);
    ps.half_y[p] = b;
    const bool healthy = volume > 0.0 && std::isfinite(e) && std::isfinite(ux + uy) &&
                         std::isfinite(ps.x[p] + ps.y[p]) && ps.half_x[p] > 0.0 && ps.half_y[p] > 0.0;
    if (!healthy) acc[4] += 1.0;
  });
  return sums;
}

}  // namespace inchm::spherical
