// The irreversible-heat audit. For a fluid particle the heat taken in over a step is, to second
// order in dt, what its internal energy gained beyond the reversible work of its pressure:
//   H_p = m_p (E_p^{n+1} - E_p^n) + (P_p^n + P_p^{n+1}) / 2 (V_p^{n+1} - V_p^n),
// the trapezoidal rule on the EOS pressures at both ends, independent of the pressure the scheme
// used in its work. The second law makes the sum over the fluid, H = sum_p H_p, non-negative up
// to the O(dt^3) time error: the viscosity, the FLIP transfer mismatch and the smoothings only
// ever add heat. A scheme that is anti-dissipative (the pressure at time n above its CFL limit:
// its work lags the compression, and every acoustic cycle hands internal energy to the motion)
// makes the running total negative, and its kinetic energy grows by the same amount. The run
// stops (exit 3) when the running total has fallen below -instability_tolerance times the fluid's
// kinetic energy: internal energy turned into motion by no physical process.
//
// Measured (standing acoustic wave of verification/stiff's CFL sweep, eps = 1e-6, 32 cells):
// time-centred pressure at CFL 0.8, |H_total| <= 1e-16 of the internal energy to t = 8; the
// pressure at time n at CFL 0.8, H_total falls to -2e-3 of it while the kinetic energy grows 1e11x.
// Solids are left out: their internal energy also takes the deviatoric work, whose elastic part
// is reversible and not in the pressure. So are materials with a fracture model: a failure
// releases the tension the particle held (P^n < 0, P^{n+1} = 0 over an opening dV), stored energy
// that really goes into the motion of the pieces, which the trapezoid books as negative heat
// (measured: false alarms on every pulled, spall and wall case of verification/fracture).
#include "processes/stability_audit/stability_audit_process.hpp"

#include <cmath>
#include <span>
#include <sstream>

#include "core/errors.hpp"
#include "scene/scene.hpp"
#include "sim/simulation.hpp"
#include "stages/parallel.hpp"

namespace inchm {
namespace {

using W = Placement::Where;

constexpr double kRoundOff = 1e-12;

class StabilityAuditProcess final : public Process {
 public:
  explicit StabilityAuditProcess(const Simulation& sim) : tolerance_(sim.scene().run.real("instability_tolerance")) {}

  bool can_pause() const override { return true; }  // reads only

  std::vector<PlacedStage> stages(const Simulation&) override {
    return {{{"audit_work_start",
              "instability audit: V^n kept; the fluid's internal energy at n",
              [this](Simulation& s) { start(s); },
              {{"particles.volume", "particles.mass", "particles.energy"}, {"stability_audit.volume_n"}, {}}},
             {W::Before, {"update_particles"}}},
            {{"audit_work_mid",
              "instability audit: sum P^n (V^{n+1} - V^n) over the fluid (P still at n)",
              [this](Simulation& s) { middle(s); },
              {{"stability_audit.volume_n", "particles.volume", "particles.pressure"}, {}, {}}},
             {W::Before, {"equation_of_state"}}},
            {{"audit_work_end",
              "instability audit: fluid heat dU + sum (P^n + P^{n+1}) dV / 2 into the ledger; exit 3 when its "
              "total turns negative beyond run.instability_tolerance of the fluid's kinetic energy",
              [this](Simulation& s) { finish(s); },
              {{"stability_audit.volume_n", "particles.volume", "particles.mass", "particles.energy",
                "particles.pressure", "particles.velocity"},
               {},
               {}}},
             {W::After, {"equation_of_state"}}}};
  }

 private:
  /// The particles audited: fluids whose pressure is their EOS's (no fracture model).
  static bool fluid(const Simulation& sim, std::size_t p) { return sim.is_fluid(p); }

  void start(Simulation& sim) {
    const auto& ps = sim.particles;
    const std::size_t n = ps.size();
    if (volume_n_.size() != n) volume_n_.resize(n);
    energy_n_ = parallel_sums<1>(n, [&](std::size_t p, std::array<double, 1>& acc) {
      volume_n_[p] = ps.volume[p];
      if (fluid(sim, p)) acc[0] += ps.mass[p] * ps.energy[p];
    })[0];
  }

  void middle(Simulation& sim) {
    const auto& ps = sim.particles;
    pressure_n_dv_ = parallel_sums<1>(ps.size(), [&](std::size_t p, std::array<double, 1>& acc) {
      if (fluid(sim, p)) acc[0] += ps.pressure[p] * (ps.volume[p] - volume_n_[p]);
    })[0];
  }

  void finish(Simulation& sim) {
    const auto& ps = sim.particles;
    const auto local = parallel_sums<3>(ps.size(), [&](std::size_t p, std::array<double, 3>& acc) {
      if (!fluid(sim, p)) return;
      acc[0] += ps.mass[p] * ps.energy[p];
      acc[1] += ps.pressure[p] * (ps.volume[p] - volume_n_[p]);
      acc[2] += 0.5 * ps.mass[p] * (ps.u[p] * ps.u[p] + ps.w[p] * ps.w[p]);
    });
    // Across ranks: the step's heat, the kinetic and the internal energy of all of them, so that
    // every rank decides alike; the root books the heat (the driver sums the ledger over ranks).
    std::array<double, 3> sums{local[0] - energy_n_ + 0.5 * (pressure_n_dv_ + local[1]), local[2], local[0]};
    sim.comm().sum(std::span<double>(sums));
    double& booked = sim.ledger["irreversible_heat"];
    const double heat = booked + sums[0];
    if (sim.books_node_terms()) booked = heat;  // the root (on one rank: always)
    const double kinetic = sums[1];
    sums[0] = sums[2];
    // Below round_off of the internal energy the running total is the sums' rounding (each step
    // differences two sums of U; measured |H| <= 4e-16 U over 379 steps on the stable wave at CFL 0.8).
    const double limit = tolerance_ * kinetic + kRoundOff * std::abs(sums[0]);
    if (!(heat < -limit)) return;
    std::ostringstream os;
    os << "instability: the fluid's kinetic energy grows out of its internal energy with no physical cause "
          "(an anti-dissipative scheme, e.g. numerics.time_centred_pressure = false above its CFL limit): the "
          "irreversible heat since the start is "
       << heat << " g cm^2/us^2, below -(" << tolerance_ << " x the fluid's kinetic energy " << kinetic
       << " (run.instability_tolerance) + " << kRoundOff << " x its internal energy " << sums[0]
       << "), at t = " << sim.time << " us, step " << sim.step;
    // Where: the fluid particle that moves fastest against its sound speed (the spurious motion's peak).
    std::size_t worst = ps.size();
    double worst_mach = -1.0;
    for (std::size_t p = 0; p < ps.size(); ++p) {
      if (!fluid(sim, p)) continue;
      const double mach = std::hypot(ps.u[p], ps.w[p]) / (ps.sound_speed[p] + 1e-300);
      if (mach > worst_mach) worst_mach = mach, worst = p;
    }
    if (worst < ps.size())
      os << "; fastest fluid particle against its sound speed: id " << ps.id[worst] << " at (" << ps.x[worst] << ", "
         << ps.y[worst] << ") cm, |v| = " << std::hypot(ps.u[worst], ps.w[worst]) << " cm/us = " << worst_mach << " c";
    throw NumericalFailure(os.str());
  }

  /// V^n of each particle, from audit_work_start to audit_work_end (both inside one step, before
  /// any stage removes or reorders particles: not a particle field, not in snapshots).
  std::vector<double> volume_n_;
  double tolerance_;
  double energy_n_ = 0, pressure_n_dv_ = 0;
};

}  // namespace

ProcessSpec stability_audit_process() {
  return {"stability_audit",
          "run.instability_check: the fluid's irreversible heat must stay >= 0 (exit 3 otherwise)",
          {{"irreversible_heat", "g cm^2/us^2",
            "the fluid's heat taken in, dU + sum (P^n + P^{n+1}) dV / 2 per step (>= 0 by the second law; the "
            "instability audit)",
            Budget::None, 0, false, "stability_audit"}},
          // a scene without such a fluid runs without it
          [](const scene::Scene& s) { return s.run.flag("instability_check") && scene::has_fluid(s); },
          [](Simulation& sim) -> std::unique_ptr<Process> { return std::make_unique<StabilityAuditProcess>(sim); }};
}

}  // namespace inchm
