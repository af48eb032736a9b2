#pragma once
/// @file jwl.hpp
/// @brief Jones–Wilkins–Lee EOS of detonation products (M17), `[materials.eos] type = "jwl"`.
///
/// With V = rho0 / rho (the relative volume against the unreacted explosive's density rho0):
///     P = A (1 - omega / (R1 V)) exp(-R1 V) + B (1 - omega / (R2 V)) exp(-R2 V) + omega rho E,
///     c^2 = dP/drho|_E + omega P / rho,
///     dP/drho|_E = -(V / rho) sum_i A_i exp(-R_i V) (omega / (R_i V^2) - R_i + omega / V) + omega E
/// (E. L. Lee, H. C. Hornig, J. W. Kury, UCRL-50422, 1968). E is the products' specific internal
/// energy: the detonation process (processes/detonation/) releases the explosive's chemical
/// energy into it as the burn front passes. c^2 is floored at 0 for the signal speed only.
/// energy_from_pressure inverts P exactly (P is linear in E). Keys: rho0, a, b, r1, r2, omega.

#include "eos/eos.hpp"

namespace inchm {

class Jwl final : public Eos {
 public:
  Jwl(double rho0, double a, double b, double r1, double r2, double omega)
      : rho0_(rho0), a_(a), b_(b), r1_(r1), r2_(r2), omega_(omega) {}
  void evaluate(const EosBatch& batch) const override;
  double energy_from_pressure(double rho, double p) const override;
  std::string name() const override { return "jwl"; }
  double reference_density() const override { return rho0_; }
  /// P and c^2 at (rho, e).
  void state(double rho, double e, double& p, double& c2) const;

  static const scene::BlockSpec& spec();
  static std::unique_ptr<Eos> make(const scene::Block& block);

 private:
  /// The E-independent part of P (the two exponential terms) and its rho-derivative.
  void cold(double rho, double& p, double& dp_drho) const;
  double rho0_, a_, b_, r1_, r2_, omega_;
};

}  // namespace inchm
