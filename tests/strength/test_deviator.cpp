// The pointwise Wilkins update (solver/strength/deviator.hpp) against analytic loading paths:
// uniaxial strain (yield strain, flat plastic plateau, the Hugoniot elastic limit
// (1 - nu)/(1 - 2 nu) Y), pure shear, simple shear with rotation (second order in dt), and a
// rigid spin of a pre-stressed body (invariants unchanged); two particles per Pair lane give the
// bits of one at a time.
#include <gtest/gtest.h>

#include <bit>
#include <cfenv>
#include <cmath>
#include <cstdint>
#include <random>

#include "strength/deviator.hpp"

namespace inchm {
namespace {

// The paper's steel: K = rho0 c0^2 (7.85 g/cm3, 4.67 km/s), nu 0.28, Y0 0.7 GPa (internal units).
constexpr double kBulk = 7.85 * 0.467 * 0.467;
constexpr double kNu = 0.28;
const double kShear = 3.0 * kBulk * (1.0 - 2.0 * kNu) / (2.0 * (1.0 + kNu));
constexpr double kYield = 0.007;

TEST(DeviatorUpdate, UniaxialStrainYieldsAtTheHugoniotElasticLimit) {
  // Compression along x with the lateral strains held at zero (planar plane strain: tt = zz = 0).
  const double yield_strain = kYield / (2.0 * kShear);  // |S| reaches sqrt(2/3) Y at |eps| = Y / (2 G)
  const double step = yield_strain / 40.37, rate = 0.01, dt = step / rate;
  VelocityGradient l;
  l.xx = -rate;
  Deviator s;
  double strain = 0, plastic = 0, last_elastic_stress = 0, first_plastic_stress = 0;
  int first_plastic = -1;
  for (int k = 1; k <= 200; ++k) {
    const double de = advance_deviator(s, l, dt, kShear, kYield);
    strain += step;
    plastic += de;
    const double sigma = kBulk * strain - s.xx;  // compressive normal stress P - S_xx, P = K |eps_v|
    if (de == 0.0) {
      ASSERT_LT(first_plastic, 0) << "elastic again after yielding, step " << k;
      EXPECT_NEAR(s.xx, -4.0 / 3.0 * kShear * strain, 1e-13);  // Hooke in uniaxial strain
      last_elastic_stress = sigma;
    } else {
      if (first_plastic < 0) {
        first_plastic = k;
        first_plastic_stress = sigma;
        EXPECT_LE(strain - step, yield_strain);
        EXPECT_GT(strain, yield_strain);
      }
      // The plateau: S on the yield surface, S_xx = -2/3 Y, S_yy = S_tt = Y/3, and the plastic
      // strain of uniaxial strain, 2/3 (|eps| - eps_y).
      EXPECT_NEAR(s.xx, -2.0 / 3.0 * kYield, 1e-16);
      EXPECT_NEAR(s.yy, kYield / 3.0, 1e-16);
      EXPECT_NEAR(s.tt(), kYield / 3.0, 1e-16);
      EXPECT_NEAR(plastic, 2.0 / 3.0 * (strain - yield_strain), 1e-15);
    }
  }
  ASSERT_EQ(first_plastic, 41);
  // HEL = (1 - nu)/(1 - 2 nu) Y: 1.145 GPa for the paper's steel, between the last elastic and
  // the first plastic state of the path.
  const double hel = (1.0 - kNu) / (1.0 - 2.0 * kNu) * kYield;
  EXPECT_NEAR(hel, 0.011454545454545455, 1e-17);
  EXPECT_LE(last_elastic_stress, hel);
  EXPECT_GE(first_plastic_stress, hel);
  EXPECT_NEAR(kBulk * yield_strain + 4.0 / 3.0 * kShear * yield_strain, hel, 1e-15);
}

TEST(DeviatorUpdate, PureShearPlateausAtTheVonMisesShearYield) {
  // Symmetric velocity gradient (no spin): S_xy = G gamma until Y / sqrt(3).
  const double gamma_rate = 0.02, dt = 0.01;
  VelocityGradient l;
  l.xy = l.yx = 0.5 * gamma_rate;
  const double yield_gamma = kYield / (std::sqrt(3.0) * kShear);
  Deviator s;
  double gamma = 0, plastic = 0;
  bool yielded = false;
  for (int k = 0; k < 500; ++k) {
    const double de = advance_deviator(s, l, dt, kShear, kYield);
    gamma += gamma_rate * dt;
    plastic += de;
    EXPECT_EQ(s.xx, 0.0);
    EXPECT_EQ(s.yy, 0.0);
    if (gamma <= yield_gamma) {
      EXPECT_EQ(de, 0.0);
      EXPECT_NEAR(s.xy, kShear * gamma, 1e-15);
    } else {
      yielded = true;
      EXPECT_NEAR(s.xy, kYield / std::sqrt(3.0), 1e-16);
      EXPECT_NEAR(plastic, (gamma - yield_gamma) / std::sqrt(3.0), 1e-14);  // epsdot_p = gammadot_p / sqrt(3)
    }
  }
  EXPECT_TRUE(yielded);
}

TEST(DeviatorUpdate, SimpleShearWithRotationIsSecondOrderInTime) {
  // u = gammadot y: the hypoelastic Jaumann solution is S_xy = G sin(gamma),
  // S_xx = -S_yy = G (1 - cos(gamma)). Elastic (no yield).
  auto error = [](int steps) {
    VelocityGradient l;
    l.xy = 1.0;
    Deviator s;
    const double dt = 1.0 / steps, g = 1.0;
    for (int k = 0; k < steps; ++k) advance_deviator(s, l, dt, g, 1e30);
    return std::max(
        {std::abs(s.xy - std::sin(1.0)), std::abs(s.xx - (1 - std::cos(1.0))), std::abs(s.yy + (1 - std::cos(1.0)))});
  };
  const double e1 = error(50), e2 = error(100), e3 = error(200);
  EXPECT_LT(e2, 1e-5);
  EXPECT_GE(std::log2(e1 / e2), 1.9);
  EXPECT_GE(std::log2(e2 / e3), 1.9);
}

TEST(DeviatorUpdate, RigidSpinKeepsTheInvariantsAndTurnsTheStress) {
  // u = -omega y, w = omega x: no strain, spin omega. A pre-stressed body only turns.
  const double omega = 3.0, dt = 0.1;  // a large angle per step on purpose
  VelocityGradient l;
  l.xy = -omega;
  l.yx = omega;
  const Deviator s0{0.3, -0.1, 0.2};
  Deviator s = s0;
  const double norm0 = squared_norm(s0), trace0 = s0.xx + s0.yy, det0 = s0.xx * s0.yy - s0.xy * s0.xy;
  const int steps = 1000;
  for (int k = 0; k < steps; ++k) {
    EXPECT_EQ(advance_deviator(s, l, dt, 1.0, 1e30), 0.0);
    EXPECT_NEAR(squared_norm(s), norm0, 1e-14);
    EXPECT_NEAR(s.xx + s.yy, trace0, 1e-14);
    EXPECT_NEAR(s.xx * s.yy - s.xy * s.xy, det0, 1e-14);
  }
  // Each half step turns by 2 atan(omega dt / 4) (Hughes-Winget); the stress follows the body
  // counter-clockwise: S = R(theta) S0 R(theta)^T.
  const double theta = steps * 4.0 * std::atan(omega * dt / 4.0);
  const double c = std::cos(theta), sn = std::sin(theta);
  const double xx = c * c * s0.xx - 2 * c * sn * s0.xy + sn * sn * s0.yy;
  const double yy = sn * sn * s0.xx + 2 * c * sn * s0.xy + c * c * s0.yy;
  const double xy = c * sn * (s0.xx - s0.yy) + (c * c - sn * sn) * s0.xy;
  EXPECT_NEAR(s.xx, xx, 1e-11);
  EXPECT_NEAR(s.yy, yy, 1e-11);
  EXPECT_NEAR(s.xy, xy, 1e-11);
}

TEST(DeviatorUpdate, RadialReturnScalesOntoTheSurfaceAndCountsThePlasticStrain) {
  Deviator s{0.02, -0.005, 0.01};
  const double before = std::sqrt(squared_norm(s)), g = 0.8;
  const double de = radial_return(s, kYield, g);
  EXPECT_NEAR(squared_norm(s), 2.0 / 3.0 * kYield * kYield, 1e-18);
  // (sigma_eq,trial - Y) / (3 G), sigma_eq = sqrt(3/2) |S|.
  EXPECT_NEAR(de, (std::sqrt(1.5) * before - kYield) / (3.0 * g), 1e-16);
  Deviator inside{0.001, 0.0, 0.0};
  EXPECT_EQ(radial_return(inside, kYield, g), 0.0);
  EXPECT_EQ(inside.xx, 0.001);
  Deviator fluid{0.01, 0.02, 0.0};  // Y = 0: no deviator at all
  radial_return(fluid, 0.0, g);
  EXPECT_EQ(squared_norm(fluid), 0.0);
}

// Found by scripts/fpe_check (INCHM_TRAP_FPE=1): every solid scene trapped a division by zero
// in the first step, the radial return's Y/|S| of an unstressed particle, computed and thrown
// away by select(). The return of an unstressed particle, or with zero shear modulus, raises
// no floating-point flag, one lane or two.
TEST(DeviatorUpdate, RadialReturnOfAnUnstressedParticleRaisesNoFlag) {
  volatile double none = 0.0, g = 0.8, y = kYield;  // run time values: nothing folded at compile time
  std::feclearexcept(FE_ALL_EXCEPT);
  Deviator zero{none, none, none};
  EXPECT_EQ(radial_return(zero, y, g), 0.0);
  Deviator plastic{0.02, -0.005, 0.01};
  EXPECT_EQ(radial_return(plastic, y, none), 0.0);  // no shear modulus: no plastic strain counted
  DeviatorOf<Pair> pair{Pair{none, 0.02}, Pair{none, -0.005}, Pair{none, 0.01}};
  volatile double kept = radial_return(pair, Pair{y, y}, Pair{g, none})[1] + pair.xx[0] + pair.xx[1];
  EXPECT_FALSE(std::fetestexcept(FE_DIVBYZERO | FE_INVALID | FE_OVERFLOW));
  EXPECT_EQ(zero.xx, 0.0);
  EXPECT_EQ(pair.xx[0], 0.0);
  EXPECT_TRUE(std::isfinite(kept));
}

TEST(DeviatorUpdate, TwoLanesGiveTheBitsOfOneParticleAtATime) {
  // The stages run particles in Pair lanes (core/lanes.hpp) and promise the scalar bits: every
  // lane must do the same IEEE operations. Elastic and plastic states, zero yield (a fluid), zero
  // shear, a spin, and the two lanes on different branches of the return.
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  auto bits = [](double a, double b) { return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b); };
  for (int trial = 0; trial < 4000; ++trial) {
    Deviator s[2];
    VelocityGradient l[2];
    double shear[2], yield[2];
    for (int k = 0; k < 2; ++k) {
      s[k] = {0.01 * u(rng), 0.01 * u(rng), 0.01 * u(rng)};
      l[k] = {u(rng), u(rng), u(rng), u(rng), 0.3 * u(rng)};
      shear[k] = trial % 7 == 0 ? 0.0 : kShear * (1.0 + 0.5 * u(rng));
      yield[k] = trial % 5 == 0 ? 0.0 : kYield * (1.0 + u(rng));
    }
    const double dt = 0.01 * (1.5 + u(rng));
    DeviatorOf<Pair> sp{Pair{s[0].xx, s[1].xx}, Pair{s[0].yy, s[1].yy}, Pair{s[0].xy, s[1].xy}};
    const VelocityGradientOf<Pair> lp{Pair{l[0].xx, l[1].xx}, Pair{l[0].xy, l[1].xy}, Pair{l[0].yx, l[1].yx},
                                      Pair{l[0].yy, l[1].yy}, Pair{l[0].tt, l[1].tt}};
    const Pair work = deviatoric_power(sp, lp);
    const Pair plastic = advance_deviator(sp, lp, dt, Pair{shear[0], shear[1]}, Pair{yield[0], yield[1]});
    for (int k = 0; k < 2; ++k) {
      const double w = deviatoric_power(s[k], l[k]);
      const double de = advance_deviator(s[k], l[k], dt, shear[k], yield[k]);
      EXPECT_TRUE(bits(work[k], w)) << trial;
      EXPECT_TRUE(bits(plastic[k], de)) << trial;
      EXPECT_TRUE(bits(sp.xx[k], s[k].xx) && bits(sp.yy[k], s[k].yy) && bits(sp.xy[k], s[k].xy)) << trial;
    }
  }
}

}  // namespace
}  // namespace inchm
