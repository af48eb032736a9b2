#include "eos/mie_gruneisen.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "eos/eos_lanes.hpp"
#include "eos/state_batch.hpp"
#include "particles/consecutive_runs.hpp"

namespace inchm {
namespace {

/// The root of P(rho, e) = 0 above rho (where P < 0): a bracket grown by 25 % steps until P >= 0
/// at its top, then bisection to a relative width of 1e-14 (about 50 EOS calls; only failed,
/// opened particles ask). P rises with rho along an isoenergetic line for the tensile states a
/// failed particle reaches. No zero-pressure state before 200 steps or before the formulas stop
/// being finite (the Us-up Hugoniot's limit): 0, which the caller reads as "none".
template <class Model>
double zero_pressure_root(const Model& model, double rho, double e) {
  auto pressure = [&](double r) {
    double p = 0, c2 = 0;
    model.state(r, e, p, c2);
    return p;
  };
  double lo = rho, hi = rho;
  for (int k = 0;; ++k) {
    if (k == 200) return 0.0;
    hi = 1.25 * lo;
    const double p = pressure(hi);
    if (!std::isfinite(p)) return 0.0;
    if (p >= 0.0) break;
    lo = hi;
  }
  while (hi - lo > 1e-14 * hi) {
    const double mid = 0.5 * (lo + hi);
    if (mid <= lo || mid >= hi) break;
    (pressure(mid) < 0.0 ? lo : hi) = mid;
  }
  return hi;
}

}  // namespace

// ----- the paper's form --------------------------------------------------------------------

const scene::BlockSpec& MieGruneisen::spec() {
  using scene::key::choice, scene::key::quantity;
  static const scene::BlockSpec s{
      "materials.eos (type = \"mie_gruneisen\")",
      "Mie-Grueneisen in the paper's form: P = rho0 c0^2 / n ((rho/rho0)^n - 1) + Gamma rho E; "
      "c^2 = c0^2 (rho/rho0)^(n-1) + Gamma E + Gamma P / rho. Reference bulk modulus K = rho0 c0^2.",
      {choice("type", "\"mie_gruneisen\"", {"mie_gruneisen"}, "EOS model name"),
       quantity("rho0", "", units::density(), "reference density (e.g. \"7.85 g/cm3\")", "> 0"),
       quantity("c0", "", units::velocity(), "bulk sound speed at rho0, E = 0 (e.g. \"4.67 km/s\")", "> 0"),
       quantity("n", "", units::dimensionless(), "exponent of the cold curve", "> 0"),
       quantity("gruneisen", "", units::dimensionless(), "Grueneisen coefficient Gamma", ">= 0")}};
  return s;
}

std::unique_ptr<Eos> MieGruneisen::make(const scene::Block& block) {
  return std::make_unique<MieGruneisen>(block.real("rho0"), block.real("c0"), block.real("n"), block.real("gruneisen"));
}

void MieGruneisen::state(double rho, double e, double& p, double& c2) const {
  const double eta = rho / rho0_;
  double eta_n1 = 1.0;  // (rho/rho0)^(n-1)
  if (integer_n1_ >= 0)
    for (int k = 0; k < integer_n1_; ++k) eta_n1 *= eta;
  else eta_n1 = std::pow(eta, n_ - 1.0);
  p = rho0_ * c0_ * c0_ / n_ * (eta_n1 * eta - 1.0) + gamma_ * rho * e;
  // dP/drho|_E = c0^2 eta^(n-1) + Gamma E;  dP/dE|_rho = Gamma rho.
  c2 = c0_ * c0_ * eta_n1 + gamma_ * e + gamma_ * p / rho;
}

void MieGruneisen::evaluate(const EosBatch& b) const {
  if (integer_n1_ < 0) return evaluate_state_batch(*this, b);  // std::pow: no lane kernel gives its bits
  for_consecutive_runs(
      *b.particles,
      [&](std::size_t p, std::size_t n) {
        mie_gruneisen_lanes(n, b.density + p, b.energy + p, b.pressure + p, b.sound_speed + p, rho0_, c0_, n_,
                            integer_n1_, gamma_);
      },
      [&](std::size_t p) {
        double pressure = 0, c2 = 0;
        state(b.density[p], b.energy[p], pressure, c2);
        b.pressure[p] = pressure;
        b.sound_speed[p] = std::sqrt(std::max(0.0, c2));
      });
}

double MieGruneisen::zero_pressure_density(double rho, double e) const {
  // P = K/n (eta^n - 1) + Gamma rho0 E eta is increasing and convex in eta = rho/rho0 for n >= 1
  // and E >= 0, and P(1) = Gamma rho0 E >= 0: Newton from rho0 falls monotonically onto the
  // root from above (about five steps to round-off instead of the bracket's fifty EOS calls,
  // which were a tenth of an EFP step). Otherwise (E < 0, n < 1) the bracket.
  if (!(e >= 0.0) || n_ < 1.0) return zero_pressure_root(*this, rho, e);
  // Newton on rho with state(): dP/drho|_E = c^2 - Gamma P / rho (the sound speed's definition).
  double r = rho0_;
  for (int it = 0; it < 100; ++it) {
    double p = 0, c2 = 0;
    state(r, e, p, c2);
    const double step = p / (c2 - gamma_ * p / r);
    if (!(step > 1e-15 * r)) break;  // at the root (or past it by round-off): stop
    r -= step;
  }
  return r > rho ? r : zero_pressure_root(*this, rho, e);
}

double MieGruneisen::energy_from_pressure(double rho, double p) const {
  const double cold = rho0_ * c0_ * c0_ / n_ * (std::pow(rho / rho0_, n_) - 1.0);
  if (gamma_ == 0.0) {
    if (p == cold) return 0.0;
    throw std::domain_error(
        "mie_gruneisen with gruneisen = 0: the pressure does not depend on E, and the given "
        "pressure differs from the cold curve at this density");
  }
  return (p - cold) / (gamma_ * rho);
}

// ----- the Us-up form -----------------------------------------------------------------------

const scene::BlockSpec& MieGruneisenUsUp::spec() {
  using scene::key::choice, scene::key::quantity;
  static const scene::BlockSpec s{
      "materials.eos (type = \"mie_gruneisen_us_up\")",
      "Mie-Grueneisen on the shock Hugoniot Us = c0 + s up: with x = 1 - rho0/rho, P = P_r + Gamma0 rho0 (E - E_r); "
      "compression: P_r = rho0 c0^2 x / (1 - s x)^2, E_r = P_r x / (2 rho0); expansion (x < 0): the same with s = 0 "
      "(P_r = rho0 c0^2 x, E_r = c0^2 x^2 / 2, continuous slope at rho0). No state beyond rho/rho0 = s/(s-1).",
      {choice("type", "\"mie_gruneisen_us_up\"", {"mie_gruneisen_us_up"}, "EOS model name"),
       quantity("rho0", "", units::density(), "reference density", "> 0"),
       quantity("c0", "", units::velocity(), "Us-up intercept (bulk sound speed at rho0)", "> 0"),
       quantity("s", "", units::dimensionless(), "Us-up slope", ">= 0"),
       quantity("gruneisen0", "", units::dimensionless(), "Grueneisen coefficient at rho0 (Gamma rho = Gamma0 rho0)",
                ">= 0")}};
  return s;
}

std::unique_ptr<Eos> MieGruneisenUsUp::make(const scene::Block& block) {
  return std::make_unique<MieGruneisenUsUp>(block.real("rho0"), block.real("c0"), block.real("s"),
                                            block.real("gruneisen0"));
}

void MieGruneisenUsUp::reference(double x, double& pr, double& er, double& dpr, double& der) const {
  const double k0 = rho0_ * c0_ * c0_;
  const double s = x >= 0.0 ? s_ : 0.0;  // expansion branch: linear reference
  const double d = 1.0 - s * x;
  if (!(d > 0.0)) {  // beyond the Hugoniot's compression limit
    pr = er = dpr = der = std::numeric_limits<double>::quiet_NaN();
    return;
  }
  pr = k0 * x / (d * d);
  dpr = k0 * (1.0 + s * x) / (d * d * d);
  er = pr * x / (2.0 * rho0_);
  der = (dpr * x + pr) / (2.0 * rho0_);
}

void MieGruneisenUsUp::state(double rho, double e, double& p, double& c2) const {
  const double x = 1.0 - rho0_ / rho;
  double pr, er, dpr, der;
  reference(x, pr, er, dpr, der);
  const double g = gamma0_ * rho0_;  // Gamma rho, constant
  p = pr + g * (e - er);
  // dx/drho = rho0 / rho^2; dP/dE|_rho = Gamma0 rho0.
  c2 = (dpr - g * der) * rho0_ / (rho * rho) + g * p / (rho * rho);
}

void MieGruneisenUsUp::evaluate(const EosBatch& b) const { evaluate_state_batch(*this, b); }

double MieGruneisenUsUp::zero_pressure_density(double rho, double e) const { return zero_pressure_root(*this, rho, e); }

double MieGruneisenUsUp::energy_from_pressure(double rho, double p) const {
  double pr, er, dpr, der;
  reference(1.0 - rho0_ / rho, pr, er, dpr, der);
  if (!std::isfinite(pr))
    throw std::domain_error("mie_gruneisen_us_up: density beyond the Hugoniot's limit s/(s-1) rho0");
  if (gamma0_ == 0.0) {
    if (p == pr) return er;
    throw std::domain_error(
        "mie_gruneisen_us_up with gruneisen0 = 0: the pressure does not depend on E, and the "
        "given pressure differs from the reference curve at this density");
  }
  return er + (p - pr) / (gamma0_ * rho0_);
}

}  // namespace inchm
