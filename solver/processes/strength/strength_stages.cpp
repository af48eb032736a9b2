// The strength stages (M13-M14): stress deviator at particles, its force and work, and the
// Wilkins update. See processes/strength/strength_stages.hpp for where each sits in the step and why.
#include "processes/strength/strength_stages.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <tuple>
#include <type_traits>

#include "core/lanes.hpp"
#include "sim/simulation.hpp"
#include "stages/parallel.hpp"
#include "stages/stencil.hpp"
#include "strength/deviator.hpp"

namespace inchm {
namespace {

/// Velocity gradient of the node field (vx, vy) at particle p with the very operator of the
/// divergence in the work term (same weights and gradients at x^n; hoop rate h_p sum S_ip vy_i).
inline VelocityGradient gradient_at(const Simulation& sim, std::size_t p, const std::vector<double>& vx,
                                    const std::vector<double>& vy) {
  VelocityGradient l;
  double vy_p = 0.0;
  // The hoop rate uses the area-averaged weights, as the divergence and the hoop force do.
  for_each_node_hoop(sim.grid, sim.shape, p, [&](std::size_t i, double, double dx, double dy, double sa) {
    l.xx += vx[i] * dx;
    l.xy += vx[i] * dy;
    l.yx += vy[i] * dx;
    l.yy += vy[i] * dy;
    vy_p += sa * vy[i];
  });
  l.tt = sim.geometry.hoop(sim.particles.y[p]) * vy_p;
  return l;
}

/// body(p) for a material's particles two at a time (p a std::array of 2 indices; the last one
/// alone when the count is odd), so pointwise kernels run on Pair lanes (core/lanes.hpp).
template <class Body>
void for_particle_pairs(const std::vector<std::int32_t>& idx, Body&& body) {
  const std::size_t n = idx.size(), pairs = n / 2;
#pragma omp parallel for schedule(static)
  for (std::size_t k = 0; k < pairs; ++k)
    body(std::array<std::size_t, 2>{static_cast<std::size_t>(idx[2 * k]), static_cast<std::size_t>(idx[2 * k + 1])});
  if (n % 2 == 1) body(std::array<std::size_t, 1>{static_cast<std::size_t>(idx[n - 1])});
}

/// gradient_at for N particles, one per lane.
template <std::size_t N>
VelocityGradientOf<Lanes<N>> gradients_at(const Simulation& sim, const std::array<std::size_t, N>& p,
                                          const std::vector<double>& vx, const std::vector<double>& vy) {
  if constexpr (N == 1) {
    return gradient_at(sim, p[0], vx, vy);
  } else {
    const VelocityGradient a = gradient_at(sim, p[0], vx, vy), b = gradient_at(sim, p[1], vx, vy);
    return {Pair{a.xx, b.xx}, Pair{a.xy, b.xy}, Pair{a.yx, b.yx}, Pair{a.yy, b.yy}, Pair{a.tt, b.tt}};
  }
}

/// S* for the force and the work. The grid's half-step arrays hold the constrained v^n here
/// (pressure_at_n put them there), as for the divergence of the pressure predictor.
void deviator_star(Simulation& sim, bool centred) {
  auto& ps = sim.particles;
  const double half_dt = 0.5 * sim.dt;
  const auto& vx = sim.grid.half_x;
  const auto& vy = sim.grid.half_y;
  for (const auto& m : sim.materials) {
    if (!m.strength) continue;
    const double third_lambda1 = m.strength->lambda1() / 3.0, lambda2 = m.strength->lambda2();
    for_particle_pairs(m.particles, [&](const auto& p) {
      constexpr std::size_t N = std::tuple_size_v<std::decay_t<decltype(p)>>;
      using T = Lanes<N>;
      const VelocityGradientOf<T> l = gradients_at<N>(sim, p, vx, vy);
      DeviatorOf<T> s{load<N>(ps.dev_xx.data(), p), load<N>(ps.dev_yy.data(), p), load<N>(ps.dev_xy.data(), p)};
      // M14 bulk viscous stress (tension positive) lambda1/3 div v, as a pressure: dissipative.
      const T div = load<N>(ps.div_n.data(), p);
      const T pv = -third_lambda1 * div;
      store<N>(ps.visc_q.data(), p, load<N>(ps.visc_q.data(), p) + pv);
      if (centred) {
        // The predictor energy E* (predict_half_step did -(P + q) div) gets the deviatoric and
        // M14 work of the half step, so that P* sees the heating a solid's shear does.
        store<N>(ps.energy_work.data(), p,
                 load<N>(ps.energy_work.data(), p) +
                     half_dt * (deviatoric_power(s, l) - pv * div) / load<N>(ps.density.data(), p));
        advance_deviator(s, l, half_dt, load<N>(ps.shear_modulus.data(), p),
                         load<N>(ps.yield_stress.data(), p));  // S^{n+1/2}
      } else {
        store<N>(ps.stress_half.data(), p, load<N>(ps.stress_half.data(), p) + pv);  // no EOS call after this
      }
      // M14 shear viscous stress lambda2 dev D: in force and work, not in the stored (elastic)
      // deviator and not limited by the yield surface.
      const DeviatorOf<T> v = deviatoric_rate(l);
      store<N>(ps.dev_half_xx.data(), p, s.xx + lambda2 * v.xx);
      store<N>(ps.dev_half_yy.data(), p, s.yy + lambda2 * v.yy);
      store<N>(ps.dev_half_xy.data(), p, s.xy + lambda2 * v.xy);
    });
  }
}

}  // namespace

void evaluate_strength(Simulation& sim) {
  auto& ps = sim.particles;
  for (const auto& m : sim.materials) {
    if (!m.strength) continue;
    // Damage softening where the material's fracture model asks for it: its damage field (the
    // fracture process's, D of the last fracture_test). Elsewhere null, and Y, G are the model's.
    const double* damage = nullptr;
    if (m.fracture && m.fracture->softens()) damage = ps.process_fields.at("damage").data();
    m.strength->evaluate({&m.particles, ps.density.data(), ps.energy.data(), ps.pressure.data(),
                          ps.plastic_strain.data(), ps.plastic_strain_rate.data(), ps.yield_stress.data(),
                          ps.shear_modulus.data(), damage, nullptr});
  }
}

void predict_deviator(Simulation& sim) { deviator_star(sim, true); }

void deviator_at_n(Simulation& sim) { deviator_star(sim, false); }

void node_forces_with_deviator(Simulation& sim) {
  auto& ps = sim.particles;
  Grid& g = sim.grid;
  // sigma = -(P + q) I + S, f_i = -sum_p V_p (sigma_p . grad S_ip + h_p sigma_tt,p S_ip e_y):
  //   f_x = sum V [(P + q) dS/dx - (S_xx dS/dx + S_xy dS/dy)],
  //   f_y = sum V [(P + q)(dS/dy + h S) - (S_xy dS/dx + S_yy dS/dy + S_tt h S)].
  // Fluid particles in the same scene have S* = 0.
  scatter_to_nodes<2>(ps.size(), g, {g.force_x.data(), g.force_y.data()}, sim.scatter_buffer,
                      [&](std::size_t p, std::array<double*, 2>& out) {
                        const double v = ps.volume[p];
                        const double vs = v * ps.stress_half[p];
                        const double sxx = v * ps.dev_half_xx[p], syy = v * ps.dev_half_yy[p];
                        const double sxy = v * ps.dev_half_xy[p], stt = -(sxx + syy);
                        const double hoop = sim.geometry.hoop(ps.y[p]);
                        for_each_node_hoop<Walk::Padded>(
                            g, sim.shape, p, [&](std::size_t i, double, double dx, double dy, double sa) {
                              out[0][i] += vs * dx - (sxx * dx + sxy * dy);
                              out[1][i] += vs * (dy + hoop * sa) - (sxy * dx + syy * dy + stt * hoop * sa);
                            });
                      });
}

void update_deviator(Simulation& sim) {
  auto& ps = sim.particles;
  const double dt = sim.dt;
  const auto& vx = sim.grid.half_x;  // v^{n+1/2} after the boundary conditions
  const auto& vy = sim.grid.half_y;
  for (const auto& m : sim.materials) {
    if (!m.strength) continue;
    for_particle_pairs(m.particles, [&](const auto& p) {
      constexpr std::size_t N = std::tuple_size_v<std::decay_t<decltype(p)>>;
      using T = Lanes<N>;
      const VelocityGradientOf<T> l = gradients_at<N>(sim, p, vx, vy);
      // Work of the deviator with the operator, stress and velocity that moved the nodes:
      // m dE = dt V^n S* : D(v^{n+1/2}); the pressure part follows in update_particles.
      const DeviatorOf<T> star{load<N>(ps.dev_half_xx.data(), p), load<N>(ps.dev_half_yy.data(), p),
                               load<N>(ps.dev_half_xy.data(), p)};
      store<N>(ps.energy.data(), p,
               load<N>(ps.energy.data(), p) +
                   dt * load<N>(ps.volume.data(), p) * deviatoric_power(star, l) / load<N>(ps.mass.data(), p));
      DeviatorOf<T> s{load<N>(ps.dev_xx.data(), p), load<N>(ps.dev_yy.data(), p), load<N>(ps.dev_xy.data(), p)};
      const T plastic =
          advance_deviator(s, l, dt, load<N>(ps.shear_modulus.data(), p), load<N>(ps.yield_stress.data(), p));
      store<N>(ps.dev_xx.data(), p, s.xx);
      store<N>(ps.dev_yy.data(), p, s.yy);
      store<N>(ps.dev_xy.data(), p, s.xy);
      store<N>(ps.plastic_strain.data(), p, load<N>(ps.plastic_strain.data(), p) + plastic);
      store<N>(ps.plastic_strain_rate.data(), p, plastic / dt);
    });
  }
}

double strength_signal_speed(const Simulation& sim) {
  const auto& ps = sim.particles;
  const auto& st = sim.settings;
  const double h = sim.grid.h();
  double fastest = 0.0;
  for (const auto& m : sim.materials) {
    if (!m.strength) continue;
    const double nu = m.strength->longitudinal_viscosity();
    const auto& idx = m.particles;
    const std::size_t n = idx.size();
#pragma omp parallel for schedule(static) reduction(max : fastest)
    for (std::size_t k = 0; k < n; ++k) {
      const auto p = static_cast<std::size_t>(idx[k]);
      const double rho = ps.density[p], c = ps.sound_speed[p];
      const double longitudinal = std::sqrt(c * c + (4.0 / 3.0) * std::max(ps.shear_modulus[p], 0.0) / rho);
      const double speed = std::sqrt(ps.u[p] * ps.u[p] + ps.w[p] * ps.w[p]);
      const double compress = ps.div_n[p] < 0.0 ? -ps.div_n[p] : 0.0;
      const double viscous = 2.0 * (st.c_linear * c + st.c_quadratic * h * compress) + 2.0 * nu / (rho * h);
      fastest = std::max(fastest, longitudinal + speed + viscous);
    }
  }
  return fastest;
}

}  // namespace inchm
