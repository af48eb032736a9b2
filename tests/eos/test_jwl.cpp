// JWL products EOS (solver/eos/jwl.hpp) against a hand evaluation of TNT's published
// parameters, its sound speed against the isentropic derivative by finite differences, and the
// energy for a pressure inverting P exactly.
#include <gtest/gtest.h>

#include <cmath>

#include "eos/jwl.hpp"

namespace inchm {
namespace {

// TNT (Dobratz and Crawford, LLNL Explosives Handbook, 1985): rho0 1.63 g/cm3, A 3.712 Mbar,
// B 0.03231 Mbar, R1 4.15, R2 0.95, omega 0.30; pressures here in Mbar (= 100 GPa).
const Jwl kTnt(1.63, 3.712, 0.03231, 4.15, 0.95, 0.30);

TEST(JwlEos, HandValueAtTheUnreactedDensity) {
  double p = 0, c2 = 0;
  const double e = 0.04;  // 4e6 J/kg: about TNT's detonation energy per gram
  kTnt.state(1.63, e, p, c2);
  const double expected =
      3.712 * (1 - 0.30 / 4.15) * std::exp(-4.15) + 0.03231 * (1 - 0.30 / 0.95) * std::exp(-0.95) + 0.30 * 1.63 * e;
  EXPECT_NEAR(p, expected, 1e-15);
  EXPECT_GT(c2, 0.0);
}

TEST(JwlEos, SoundSpeedMatchesIsentropicDerivative) {
  for (const double rho : {0.5, 1.63, 2.3}) {
    const double e = 0.03, d = 1e-7;
    auto pressure = [](double r, double en) {
      double p = 0, c2 = 0;
      kTnt.state(r, en, p, c2);
      return p;
    };
    const double dp_drho = (pressure(rho + d, e) - pressure(rho - d, e)) / (2 * d);
    const double dp_de = (pressure(rho, e + d) - pressure(rho, e - d)) / (2 * d);
    double p = 0, c2 = 0;
    kTnt.state(rho, e, p, c2);
    EXPECT_NEAR(c2, dp_drho + p / (rho * rho) * dp_de, 1e-7 * c2) << "rho " << rho;
  }
}

TEST(JwlEos, EnergyFromPressureInvertsIt) {
  const double rho = 2.1, p = 0.25;
  const double e = kTnt.energy_from_pressure(rho, p);
  double back = 0, c2 = 0;
  kTnt.state(rho, e, back, c2);
  EXPECT_NEAR(back, p, 1e-15);
  std::vector<std::int32_t> idx{0};
  double pb = 0, c = 0;
  kTnt.evaluate({&idx, &rho, &e, &pb, &c});
  EXPECT_EQ(pb, back);
  EXPECT_EQ(c, std::sqrt(c2));
}

}  // namespace
}  // namespace inchm
