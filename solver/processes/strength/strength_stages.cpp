// The strength stages (M13-M14): stress deviator at particles, its force and work, and the
// Wilkins update. See processes/strength/strength_stages.hpp for where each sits in the step and why.
#include "processes/strength/strength_stages.hpp"

#include <algorithm>
#include <array>
#include <cmath>

#include "particles/consecutive_runs.hpp"
#include "sim/simulation.hpp"
#include "stages/parallel.hpp"
#include "stages/spherical.hpp"
#include "stages/stencil.hpp"
#include "strength/deviator.hpp"
#include "strength/deviator_lanes.hpp"

namespace inchm {
namespace {

/// Velocity gradient of the node field (vx, vy) at particle p with the very operator of the
/// divergence in the work term (same weights and gradients at x^n; hoop rate h_p sum S_ip vy_i).
inline VelocityGradient gradient_at(const Simulation& sim, std::size_t p, const std::vector<double>& vx,
                                    const std::vector<double>& vy) {
  if (sim.geometry.spherical()) return spherical::gradient_at(sim, p, vx, vy);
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

/// A chunk of a material's particles for the lane kernels (strength/deviator_lanes.hpp): their
/// velocity gradients, and, unless the chunk's particles are consecutive in the store (then the
/// kernels work on the store's arrays in place), copies of the fields the kernel reads and
/// writes, gathered before and scattered back after.
constexpr std::size_t kChunk = 256;

struct Chunk {
  const std::int32_t* idx;
  std::size_t n;
  bool consecutive() const { return inchm::consecutive(idx, n); }
};

/// Velocity gradients of a chunk's particles into l (five arrays of kChunk).
void gradients_of(const Simulation& sim, const Chunk& c, const std::vector<double>& vx, const std::vector<double>& vy,
                  double (&l)[5][kChunk]) {
  for (std::size_t k = 0; k < c.n; ++k) {
    const VelocityGradient g = gradient_at(sim, static_cast<std::size_t>(c.idx[k]), vx, vy);
    l[0][k] = g.xx, l[1][k] = g.xy, l[2][k] = g.yx, l[3][k] = g.yy, l[4][k] = g.tt;
  }
}

/// Where a kernel finds a field: the store's array at the chunk's first particle, or a copy
/// gathered for the chunk (in, inout) and scattered back after the kernel (inout, out).
class Fields {
 public:
  explicit Fields(const Chunk& c) : c_(c), in_place_(c.consecutive()) {}
  const double* in(const std::vector<double>& field) {
    if (in_place_) return field.data() + c_.idx[0];
    double* copy = copies_[used_++];
    gather(field, copy);
    return copy;
  }
  double* inout(std::vector<double>& field) {
    double* copy = out(field);
    if (!in_place_) gather(field, copy);
    return copy;
  }
  double* out(std::vector<double>& field) {
    if (in_place_) return field.data() + c_.idx[0];
    written_[writes_++] = {&field, copies_[used_]};
    return copies_[used_++];
  }
  void scatter_back() {
    for (std::size_t w = 0; w < writes_; ++w)
      for (std::size_t k = 0; k < c_.n; ++k)
        (*written_[w].field)[static_cast<std::size_t>(c_.idx[k])] = written_[w].copy[k];
  }

 private:
  void gather(const std::vector<double>& field, double* copy) const {
    for (std::size_t k = 0; k < c_.n; ++k) copy[k] = field[static_cast<std::size_t>(c_.idx[k])];
  }
  static constexpr std::size_t kMaxFields = 16;
  struct Written {
    std::vector<double>* field;
    double* copy;
  };
  Chunk c_;
  bool in_place_;
  std::size_t used_ = 0, writes_ = 0;
  Written written_[kMaxFields] = {};
  double copies_[kMaxFields][kChunk];
};

/// kernel(material, n, l, fields) for the particles of every material with strength, kChunk at
/// a time in parallel: n particles, l their velocity gradients of the node field (vx, vy), fields
/// where the kernel finds theirs (written ones go back to the store after it).
template <class Kernel>
void for_strength_chunks(Simulation& sim, const std::vector<double>& vx, const std::vector<double>& vy,
                         Kernel&& kernel) {
  for (const auto& m : sim.materials) {
    if (!m.strength) continue;
    const auto& idx = m.particles;
    const std::size_t n = idx.size(), chunks = (n + kChunk - 1) / kChunk;
#pragma omp parallel for schedule(static)
    for (std::size_t k = 0; k < chunks; ++k) {
      const Chunk c{idx.data() + k * kChunk, std::min(kChunk, n - k * kChunk)};
      double l[5][kChunk];
      gradients_of(sim, c, vx, vy, l);
      Fields f(c);
      kernel(m, c.n, l, f);
      f.scatter_back();
    }
  }
}

/// S* for the force and the work. The grid's half-step arrays hold the constrained v^n here
/// (pressure_at_n put them there), as for the divergence of the pressure predictor.
void deviator_star(Simulation& sim, bool centred) {
  auto& ps = sim.particles;
  const double half_dt = 0.5 * sim.dt;
  for_strength_chunks(sim, sim.grid.half_x, sim.grid.half_y, [&](const auto& m, std::size_t n, auto& l, Fields& f) {
    // S^{n+1/2} (centred) or S^n, the M14 bulk viscous stress lambda1/3 div v as a pressure
    // into q (and E* gets the half step's deviatoric and M14 work, so that P* sees the heating
    // a solid's shear does), and S* with the M14 shear viscous stress lambda2 dev D (in force
    // and work, not in the stored elastic deviator, not limited by the yield surface).
    DeviatorStarLanes a;
    a.n = n;
    a.l_xx = l[0], a.l_xy = l[1], a.l_yx = l[2], a.l_yy = l[3], a.l_tt = l[4];
    a.dev_xx = f.in(ps.dev_xx), a.dev_yy = f.in(ps.dev_yy), a.dev_xy = f.in(ps.dev_xy);
    a.div = f.in(ps.div_n), a.density = f.in(ps.density);
    a.shear = f.in(ps.shear_modulus), a.yield = f.in(ps.yield_stress);
    a.visc_q = f.inout(ps.visc_q);
    a.energy_work = centred ? f.inout(ps.energy_work) : nullptr;
    a.stress_half = centred ? nullptr : f.inout(ps.stress_half);
    a.dev_half_xx = f.out(ps.dev_half_xx), a.dev_half_yy = f.out(ps.dev_half_yy);
    a.dev_half_xy = f.out(ps.dev_half_xy);
    deviator_star_lanes(a, m.strength->lambda1() / 3.0, m.strength->lambda2(), half_dt, centred);
  });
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
  if (sim.geometry.spherical()) return spherical::node_forces(sim, true);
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
  // v^{n+1/2} after the boundary conditions
  for_strength_chunks(sim, sim.grid.half_x, sim.grid.half_y, [&](const auto&, std::size_t n, auto& l, Fields& f) {
    // Work of the deviator with the operator, stress and velocity that moved the nodes:
    // m dE = dt V^n S* : D(v^{n+1/2}) (the pressure part follows in update_particles); then
    // the Wilkins step S^n -> S^{n+1} and the plastic strain.
    DeviatorUpdateLanes a;
    a.n = n;
    a.l_xx = l[0], a.l_xy = l[1], a.l_yx = l[2], a.l_yy = l[3], a.l_tt = l[4];
    a.star_xx = f.in(ps.dev_half_xx), a.star_yy = f.in(ps.dev_half_yy), a.star_xy = f.in(ps.dev_half_xy);
    a.volume = f.in(ps.volume), a.mass = f.in(ps.mass);
    a.shear = f.in(ps.shear_modulus), a.yield = f.in(ps.yield_stress);
    a.energy = f.inout(ps.energy), a.dev_xx = f.inout(ps.dev_xx), a.dev_yy = f.inout(ps.dev_yy);
    a.dev_xy = f.inout(ps.dev_xy), a.plastic_strain = f.inout(ps.plastic_strain);
    a.plastic_strain_rate = f.out(ps.plastic_strain_rate);
    update_deviator_lanes(a, dt);
  });
}

double strength_signal_speed(const Simulation& sim) {
  const auto& ps = sim.particles;
  const auto& st = sim.settings;
  const double h = sim.grid.h();
  double fastest = 0.0;
  const bool spherical_grid = sim.geometry.spherical();
  for (const auto& m : sim.materials) {
    if (!m.strength) continue;
    const double nu = m.strength->longitudinal_viscosity();
    if (spherical_grid) {  // each particle's own cell size (stages/particles.cpp, choose_time_step)
      for (const auto q : m.particles) {
        const auto p = static_cast<std::size_t>(q);
        const double size = spherical::cell_size(sim, p), rho = ps.density[p], cs = ps.sound_speed[p];
        const double longitudinal = std::sqrt(cs * cs + (4.0 / 3.0) * std::max(ps.shear_modulus[p], 0.0) / rho);
        const double speed = std::sqrt(ps.u[p] * ps.u[p] + ps.w[p] * ps.w[p]);
        const double compress = ps.div_n[p] < 0.0 ? -ps.div_n[p] : 0.0;
        const double viscous = 2.0 * (st.c_linear * cs + st.c_quadratic * size * compress) + 2.0 * nu / (rho * size);
        fastest = std::max(fastest, (longitudinal + speed + viscous) * (h / size));
      }
      continue;
    }
    const auto& idx = m.particles;
    const std::size_t n = idx.size(), chunks = (n + kChunk - 1) / kChunk;
    // The largest speed is the same number however the particles are grouped (std::max's rule
    // everywhere, so a NaN is passed over alike): chunks of consecutive particles go to the lane
    // kernel (strength/deviator_lanes.hpp), others one by one.
#pragma omp parallel for schedule(static) reduction(max : fastest)
    for (std::size_t k = 0; k < chunks; ++k) {
      const Chunk c{idx.data() + k * kChunk, std::min(kChunk, n - k * kChunk)};
      if (c.consecutive()) {
        const auto p = static_cast<std::size_t>(c.idx[0]);
        const SignalSpeedLanes a{c.n,      &ps.density[p], &ps.sound_speed[p], &ps.shear_modulus[p], &ps.u[p],
                                 &ps.w[p], &ps.div_n[p],   st.c_linear,        st.c_quadratic,       h,
                                 nu};
        fastest = signal_speed_lanes(a, fastest);
        continue;
      }
      for (std::size_t q = 0; q < c.n; ++q) {
        const auto p = static_cast<std::size_t>(c.idx[q]);
        const double rho = ps.density[p], cs = ps.sound_speed[p];
        const double longitudinal = std::sqrt(cs * cs + (4.0 / 3.0) * std::max(ps.shear_modulus[p], 0.0) / rho);
        const double speed = std::sqrt(ps.u[p] * ps.u[p] + ps.w[p] * ps.w[p]);
        const double compress = ps.div_n[p] < 0.0 ? -ps.div_n[p] : 0.0;
        const double viscous = 2.0 * (st.c_linear * cs + st.c_quadratic * h * compress) + 2.0 * nu / (rho * h);
        fastest = std::max(fastest, longitudinal + speed + viscous);
      }
    }
  }
  return fastest;
}

}  // namespace inchm
