// The damage-type fracture models (fracture/fracture.hpp) on hand-computed states: the
// Tuler-Butcher integral under constant stress and its failure step, the Johnson-Cook failure
// strain against its formula and the accumulated damage, the plastic-work models' sums,
// pressure_cutoff's jump, and the keys.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "core/errors.hpp"
#include "fracture/fracture.hpp"
#include "strength/strength.hpp"
#include "support/scene_fixture.hpp"

namespace inchm {
namespace {

/// One particle's state for a batch (no strength unless a deviator is given).
struct States {
  std::vector<double> pressure, sxx, syy, sxy, rate, energy, damage;
  std::vector<std::int32_t> all;
  std::vector<std::int32_t> failed;
  explicit States(std::vector<double> p) : pressure(std::move(p)) {
    const std::size_t n = pressure.size();
    sxx.assign(n, 0.0);
    syy.assign(n, 0.0);
    sxy.assign(n, 0.0);
    rate.assign(n, 0.0);
    energy.assign(n, 0.0);
    damage.assign(n, 0.0);
    for (std::size_t k = 0; k < n; ++k) all.push_back(static_cast<std::int32_t>(k));
  }
  FractureBatch batch(double dt, bool strength) {
    failed.clear();
    return {&all,
            dt,
            pressure.data(),
            strength ? sxx.data() : nullptr,
            strength ? syy.data() : nullptr,
            strength ? sxy.data() : nullptr,
            strength ? rate.data() : nullptr,
            energy.data(),
            damage.data(),
            &failed};
  }
};

// sigma_r = 1 GPa, lambda = 2, K = 0.8 GPa^2 us = 0.8 (0.01)^2 = 8e-5 (100 GPa)^2 us.
TulerButcherParameters tuler_butcher_parameters(StressCriterion criterion = StressCriterion::PrincipalStress) {
  TulerButcherParameters p;
  p.threshold = 0.01;
  p.exponent = 2.0;
  p.critical_integral = 8e-5;
  p.criterion = criterion;
  return p;
}

TEST(TulerButcher, ConstantStressGivesTheIntegralAndFailsAtThePredictedStep) {
  const TulerButcher model(tuler_butcher_parameters());
  // sigma_1 = -P = 3 GPa: dD/dt = (0.03 - 0.01)^2 / 8e-5 = 5 /us; dt = 0.03 us: 0.15 a step, so
  // D = 0.15 n for n <= 6 (0.9) and D would be 1.05 at step 7: it fails at step 7 (t = 0.21 us,
  // after t_f = K / (sigma_1 - sigma_r)^2 = 0.2 us). Particle 1 at sigma_1 = 0.5 GPa, particle 2
  // at sigma_r exactly and particle 3 in compression take no damage.
  EXPECT_DOUBLE_EQ(model.damage_rate(0.03), 5.0);
  States s({-0.03, -0.005, -0.01, 0.02});
  const double dt = 0.03;
  for (int n = 1; n <= 6; ++n) {
    model.advance(s.batch(dt, false));
    EXPECT_TRUE(s.failed.empty()) << "step " << n;
    EXPECT_NEAR(s.damage[0], 0.15 * n, 1e-14) << "step " << n;
    EXPECT_NEAR(s.damage[0], std::pow(0.03 - 0.01, 2.0) * n * dt / 8e-5, 1e-14);
  }
  model.advance(s.batch(dt, false));
  EXPECT_EQ(s.failed, (std::vector<std::int32_t>{0}));
  EXPECT_EQ(s.damage[0], 1.0);
  EXPECT_EQ(s.damage[1], 0.0);
  EXPECT_EQ(s.damage[2], 0.0);
  EXPECT_EQ(s.damage[3], 0.0);
}

TEST(TulerButcher, PrincipalStressOrPressure) {
  // P = -1 GPa with S = (2, -1, 0) GPa (S_tt = -1 GPa): sigma_1 = 1 + 2 = 3 GPa, so the
  // principal-stress criterion damages at 5 /us; by pressure sigma_1 = 1 GPa = sigma_r: none.
  States s({-0.01});
  s.sxx[0] = 0.02;
  s.syy[0] = -0.01;
  const TulerButcher by_stress(tuler_butcher_parameters());
  const TulerButcher by_pressure(tuler_butcher_parameters(StressCriterion::Pressure));
  by_pressure.advance(s.batch(0.01, true));
  EXPECT_EQ(s.damage[0], 0.0);
  by_stress.advance(s.batch(0.01, true));
  EXPECT_NEAR(s.damage[0], 0.05, 1e-15);
  by_stress.advance(s.batch(0.01, false));  // without strength: -P = 1 GPa, no more damage
  EXPECT_NEAR(s.damage[0], 0.05, 1e-15);
}

TEST(PressureCutoff, JumpsFromZeroToOne) {
  const PressureCutoff model(-0.01, StressCriterion::Pressure);
  States s({-0.02, -0.009});
  model.advance(s.batch(0.1, false));
  EXPECT_EQ(s.failed, (std::vector<std::int32_t>{0}));
  EXPECT_EQ(s.damage, (std::vector<double>{1.0, 0.0}));
  EXPECT_FALSE(model.softens());
}

// OFHC copper (Johnson & Cook 1985, Table 2): D1..D5 = 0.54, 4.89, -3.03, 0.014, 1.12;
// epsdot_0 = 1 /s; T_room 300 K, T_melt 1356 K, c_v = 383 J/kg/K.
JohnsonCookFailureParameters copper() {
  JohnsonCookFailureParameters p;
  p.d1 = 0.54;
  p.d2 = 4.89;
  p.d3 = -3.03;
  p.d4 = 0.014;
  p.d5 = 1.12;
  p.reference_rate = 1e-6;
  p.room_temperature = 300.0;
  p.inv_cv = 1.0 / 383e-8;
  p.melt_temperature = 1356.0;
  return p;
}

TEST(JohnsonCookFailure, FailureStrainIsTheFormula) {
  const JohnsonCookFailure model(copper());
  const double e600 = 300.0 * 383e-8;  // T = 600 K: T* = 300 / 1056
  EXPECT_NEAR(model.homologous_temperature(e600), 300.0 / 1056.0, 1e-14);
  // sigma* = 1/3, epsdot_p = 1000 /s, T = 600 K:
  // [0.54 + 4.89 e^(-1.01)] [1 + 0.014 ln 1000] [1 + 1.12 * 300/1056]
  //   = 2.321030810104749 * 1.0967085739057498 * 1.3181818181818183 = 3.355424422840787.
  EXPECT_NEAR(model.failure_strain(1.0 / 3.0, 1e-3, e600), 3.355424422840787, 1e-12);
  // At the reference rate and below, no rate term; at room temperature, no thermal term:
  // sigma* = 0: 0.54 + 4.89 = 5.43; sigma* = -0.5: 0.54 + 4.89 e^1.515 = 22.7866693102752.
  EXPECT_NEAR(model.failure_strain(0.0, 1e-6, 0.0), 5.43, 1e-13);
  EXPECT_NEAR(model.failure_strain(0.0, 1e-9, 0.0), 5.43, 1e-13);
  EXPECT_NEAR(model.failure_strain(-0.5, 1e-7, 0.0), 22.7866693102752, 1e-12);
  // Above T_melt T* = 1: factor 1 + D5.
  EXPECT_NEAR(model.failure_strain(0.0, 0.0, 2000.0 * 383e-8), 5.43 * 2.12, 1e-12);
  // Deep compression stays finite (the exponent is capped).
  EXPECT_TRUE(std::isfinite(model.failure_strain(-1e6, 0.0, 0.0)));
}

TEST(JohnsonCookFailure, DamageIsThePlasticStrainOverTheFailureStrain) {
  // D1 = 0.1, D2 = 0.2, D3 = -1, no rate or temperature terms: eps_f(0) = 0.3,
  // eps_f(1) = 0.1 + 0.2/e. The deviator S = (2, -2, 0) GPa has sigma_eq = sqrt(3/2 * 8) GPa
  // = sqrt(12) GPa; P = 0 gives sigma* = 0, P = -sigma_eq gives sigma* = 1.
  JohnsonCookFailureParameters p;
  p.d1 = 0.1;
  p.d2 = 0.2;
  p.d3 = -1.0;
  const JohnsonCookFailure model(p);
  EXPECT_NEAR(equivalent_stress(0.02, -0.02, 0.0), std::sqrt(12.0) * 0.01, 1e-16);
  States s({0.0, 0.0, 0.0});
  for (std::size_t k = 0; k < 3; ++k) {
    s.sxx[k] = 0.02;
    s.syy[k] = -0.02;
  }
  s.rate = {2.0, 0.0, 2.0};  // particle 1 does not flow; particle 2 has no deviator below
  s.sxx[2] = s.syy[2] = 0.0;
  const double dt = 0.01;  // d(eps_p) = 0.02 a step
  model.advance(s.batch(dt, true));
  EXPECT_NEAR(s.damage[0], 0.02 / 0.3, 1e-15);
  s.pressure[0] = -std::sqrt(12.0) * 0.01;  // sigma* = 1
  model.advance(s.batch(dt, true));
  const double ef1 = 0.1 + 0.2 * std::exp(-1.0);
  EXPECT_NEAR(s.damage[0], 0.02 / 0.3 + 0.02 / ef1, 1e-14);
  EXPECT_EQ(s.damage[1], 0.0);
  EXPECT_EQ(s.damage[2], 0.0);
  // Steps at sigma* = 1 until D >= 1: remaining (1 - D) / (0.02 / eps_f1) steps, rounded up.
  const int more = static_cast<int>(std::ceil((1.0 - s.damage[0]) / (0.02 / ef1)));
  for (int n = 1; n < more; ++n) {
    model.advance(s.batch(dt, true));
    EXPECT_TRUE(s.failed.empty());
  }
  model.advance(s.batch(dt, true));
  EXPECT_EQ(s.failed, (std::vector<std::int32_t>{0}));
  EXPECT_EQ(s.damage[0], 1.0);
  // Without strength nothing flows.
  States fluid({-0.1});
  model.advance(fluid.batch(dt, false));
  EXPECT_EQ(fluid.damage[0], 0.0);
  // eps_f <= 0 (D1 < 0 at high triaxiality) fails at the first plastic increment; a floor
  // keeps it finite instead.
  p.d1 = -0.5;
  p.d2 = 0.2;
  States brittle({-std::sqrt(12.0) * 0.01});
  brittle.sxx[0] = 0.02;
  brittle.syy[0] = -0.02;
  brittle.rate[0] = 1e-3;
  JohnsonCookFailure(p).advance(brittle.batch(dt, true));
  EXPECT_EQ(brittle.failed, (std::vector<std::int32_t>{0}));
  p.min_failure_strain = 0.05;
  brittle.damage[0] = 0.0;
  JohnsonCookFailure(p).advance(brittle.batch(dt, true));
  EXPECT_NEAR(brittle.damage[0], 1e-5 / 0.05, 1e-16);
}

// ----- keys ---------------------------------------------------------------------------------

/// A one-material scene whose material has `blocks` (strength and fracture sub-tables).
std::string material_scene(const std::string& blocks) {
  return R"([run]
end_time = 1.0
[grid]
x_min = 0.0
x_max = 0.2
y_min = 0.0
y_max = 0.1
cell = 0.05
[[materials]]
name = "copper"
[materials.eos]
type = "mie_gruneisen"
rho0 = "8.93 g/cm3"
c0 = "3.94 km/s"
n = 4.0
gruneisen = 2.0
)" + blocks +
         R"([[bodies]]
material = "copper"
density = "8.93 g/cm3"
[bodies.shape]
type = "rectangle"
x_min = 0.0
x_max = 0.2
y_min = 0.0
y_max = 0.1
)";
}

const char* kTulerButcher =
    "[materials.fracture]\ntype = \"tuler_butcher\"\nthreshold_stress = \"1 GPa\"\nexponent = 2\n"
    "critical_integral = 0.8\n";

std::string error_of(const std::string& text, const std::vector<std::string>& sets = {}) {
  try {
    testing::scene_from_text(text, sets);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(TulerButcher, KeysInUnitsOfTheIntegral) {
  auto params = [](const std::vector<std::string>& sets) {
    const auto scene = testing::scene_from_text(material_scene(kTulerButcher), sets);
    const auto* model = dynamic_cast<const TulerButcher*>(scene.material_models[0].fracture.get());
    EXPECT_NE(model, nullptr);
    return model ? model->parameters() : TulerButcherParameters{};
  };
  const auto p = params({});
  EXPECT_DOUBLE_EQ(p.threshold, 0.01);
  EXPECT_DOUBLE_EQ(p.critical_integral, 8e-5);  // 0.8 GPa^2 us
  EXPECT_EQ(p.criterion, StressCriterion::PrincipalStress);
  EXPECT_TRUE(p.softening);
  // 0.8 kbar^2 s = 0.8 (1e-3)^2 (100 GPa)^2 * 1e6 us; lambda = 1.5 in GPa: 0.8 * 0.01^1.5.
  EXPECT_DOUBLE_EQ(params({"materials.0.fracture.integral_pressure_unit=\"1 kbar\"",
                           "materials.0.fracture.integral_time_unit=\"1 s\""})
                       .critical_integral,
                   0.8);
  EXPECT_DOUBLE_EQ(params({"materials.0.fracture.exponent=1.5"}).critical_integral, 0.8 * std::pow(0.01, 1.5));
  EXPECT_FALSE(params({"materials.0.fracture.softening=\"none\""}).softening);
  // The effective scene reads back to the same K.
  const auto scene = testing::scene_from_text(material_scene(kTulerButcher), {"materials.0.fracture.exponent=3"});
  const auto again = testing::scene_from_text(scene.effective_toml());
  EXPECT_DOUBLE_EQ(dynamic_cast<const TulerButcher&>(*again.material_models[0].fracture).parameters().critical_integral,
                   0.8 * 1e-6);
}

TEST(TulerButcher, BadKeysNameTheKey) {
  const std::string text = material_scene(kTulerButcher);
  for (const auto& [set, key] : std::vector<std::pair<std::string, std::string>>{
           {"materials.0.fracture.exponent=0", "exponent"},
           {"materials.0.fracture.critical_integral=-1", "critical_integral"},
           {"materials.0.fracture.critical_integral=\"0.8 GPa\"", "critical_integral"},
           {"materials.0.fracture.threshold_stress=\"-1 GPa\"", "threshold_stress"},
           {"materials.0.fracture.threshold_stress=\"1 km/s\"", "threshold_stress"},
           {"materials.0.fracture.integral_time_unit=\"1 GPa\"", "integral_time_unit"},
           {"materials.0.fracture.softening=\"quadratic\"", "softening"},
           {"materials.0.fracture.criterion=\"energy\"", "criterion"},
           {"materials.0.fracture.spall_pressure=\"-1 GPa\"", "spall_pressure"}}) {
    const std::string e = error_of(text, {set});
    EXPECT_NE(e.find("key 'materials.0.fracture." + key + "'"), std::string::npos) << set << ": " << e;
  }
  // In the file: FILE:LINE:COL of the key.
  std::string bad = text;
  bad.replace(bad.find("exponent = 2"), std::string("exponent = 2").size(), "exponent = -2");
  const std::string e = error_of(bad);
  EXPECT_NE(e.find(".toml:20:"), std::string::npos) << e;
  EXPECT_NE(e.find("exponent"), std::string::npos) << e;
  std::string missing = text;
  missing.erase(missing.find("critical_integral = 0.8\n"), std::string("critical_integral = 0.8\n").size());
  EXPECT_NE(error_of(missing).find("critical_integral"), std::string::npos) << error_of(missing);
}

const char* kJohnsonCook =
    "[materials.fracture]\ntype = \"johnson_cook\"\nd1 = 0.54\nd2 = 4.89\nd3 = -3.03\nd4 = 0.014\nd5 = 1.12\n";
const char* kJcStrength =
    "[materials.strength]\ntype = \"johnson_cook\"\nyield_strength = \"90 MPa\"\nhardening_modulus = \"292 MPa\"\n"
    "hardening_exponent = 0.31\nstrain_rate_coefficient = 0.025\nthermal_softening_exponent = 1.09\n"
    "poisson_ratio = 0.35\nspecific_heat = \"383 J/kg/K\"\nmelt_temperature = \"1356 K\"\n";
const char* kIdealStrength =
    "[materials.strength]\ntype = \"ideal_elastoplastic\"\nyield_strength = \"0.2 GPa\"\npoisson_ratio = 0.35\n";

TEST(JohnsonCookFailure, NeedsAStrengthModelAndTakesItsTemperature) {
  const std::string none = error_of(material_scene(kJohnsonCook));
  EXPECT_NE(none.find("materials.0.fracture.type"), std::string::npos) << none;
  EXPECT_NE(none.find("[materials.strength]"), std::string::npos) << none;
  const std::string no_temperature = error_of(material_scene(std::string(kIdealStrength) + kJohnsonCook));
  EXPECT_NE(no_temperature.find("d5"), std::string::npos) << no_temperature;
  EXPECT_NE(no_temperature.find("ideal_elastoplastic"), std::string::npos) << no_temperature;
  // d5 = 0 works with any strength model (T* unused).
  EXPECT_NO_THROW(testing::scene_from_text(material_scene(std::string(kIdealStrength) + kJohnsonCook),
                                           {"materials.0.fracture.d5=0"}));
  const auto scene = testing::scene_from_text(material_scene(std::string(kJcStrength) + kJohnsonCook));
  const auto& jc = dynamic_cast<const JohnsonCookFailure&>(*scene.material_models[0].fracture);
  EXPECT_DOUBLE_EQ(jc.parameters().melt_temperature, 1356.0);
  EXPECT_DOUBLE_EQ(jc.parameters().room_temperature, 300.0);
  EXPECT_DOUBLE_EQ(jc.parameters().inv_cv, 1.0 / 383e-8);
  EXPECT_DOUBLE_EQ(jc.parameters().reference_rate, 1e-6);
  EXPECT_NE(error_of(material_scene(std::string(kJcStrength) + kJohnsonCook), {"materials.0.fracture.d6=1"}).find("d6"),
            std::string::npos);
  EXPECT_NE(error_of(material_scene(std::string(kJcStrength) + kJohnsonCook),
                     {"materials.0.fracture.min_failure_strain=-0.1"})
                .find("min_failure_strain"),
            std::string::npos);
}

TEST(PlasticWork, DamageIsTheWeightedPlasticWorkOverTheCriticalWork) {
  // S = (2, -2, 0) GPa: sigma_eq = sqrt(12) GPa; in-plane principal deviator 2 GPa, S_tt = 0.
  // d(eps_p) = 2 /us * 0.01 us = 0.02 a step; W_c = 1 GPa = 0.01.
  PlasticWorkParameters p;
  p.critical_work = 0.01;
  const PlasticWork equivalent(p);
  p.tensile = true;
  const PlasticWork tensile(p);
  States s({0.0, 0.05, 0.0});  // particle 1 under 5 GPa pressure; particle 2 does not flow
  for (std::size_t k = 0; k < 3; ++k) {
    s.sxx[k] = 0.02;
    s.syy[k] = -0.02;
  }
  s.rate = {2.0, 2.0, 0.0};
  const double dt = 0.01;
  equivalent.advance(s.batch(dt, true));
  const double step_eq = std::sqrt(12.0) * 0.01 * 0.02 / 0.01;
  EXPECT_NEAR(s.damage[0], step_eq, 1e-15);
  EXPECT_NEAR(s.damage[1], step_eq, 1e-15);  // all plastic work counts, whatever the pressure
  EXPECT_EQ(s.damage[2], 0.0);
  // Cockcroft-Latham: sigma_1 = -P + 2 GPa: 2 GPa at P = 0 (0.04 a step), compressive at 5 GPa.
  s.damage = {0.0, 0.0, 0.0};
  EXPECT_NEAR(tensile.work_stress(0.0, 0.02, -0.02, 0.0), 0.02, 1e-17);
  EXPECT_EQ(tensile.work_stress(0.05, 0.02, -0.02, 0.0), 0.0);
  tensile.advance(s.batch(dt, true));
  EXPECT_NEAR(s.damage[0], 0.04, 1e-15);
  EXPECT_EQ(s.damage[1], 0.0);
  // 0.04 a step: D = 0.96 after 24 steps (round-off either side of 1 after 25), fails by step 26.
  int steps = 1;
  while (s.failed.empty() && steps < 40) tensile.advance(s.batch(dt, true)), ++steps;
  EXPECT_GE(steps, 25);
  EXPECT_LE(steps, 26);
  EXPECT_EQ(s.failed, (std::vector<std::int32_t>{0}));
  EXPECT_EQ(s.damage[0], 1.0);
  // Without strength (no deviator, no plastic flow) nothing happens.
  States none({-0.05});
  equivalent.advance(none.batch(dt, false));
  EXPECT_EQ(none.damage[0], 0.0);
}

TEST(PlasticWork, KeysAndItsNeedForStrength) {
  const char* model = "[materials.fracture]\ntype = \"plastic_work\"\ncritical_work = \"0.6 GPa\"\n";
  const std::string none = error_of(material_scene(model));
  EXPECT_NE(none.find("[materials.strength]"), std::string::npos) << none;
  const auto scene = testing::scene_from_text(material_scene(std::string(kIdealStrength) + model));
  const auto& pw = dynamic_cast<const PlasticWork&>(*scene.material_models[0].fracture);
  EXPECT_DOUBLE_EQ(pw.parameters().critical_work, 0.006);
  EXPECT_FALSE(pw.parameters().tensile);
  EXPECT_TRUE(pw.softens());
  const std::string weighting =
      error_of(material_scene(std::string(kIdealStrength) + model), {"materials.0.fracture.weighting=\"shear\""});
  EXPECT_NE(weighting.find("weighting"), std::string::npos) << weighting;
  const std::string negative =
      error_of(material_scene(std::string(kIdealStrength) + model), {"materials.0.fracture.critical_work=\"-1 GPa\""});
  EXPECT_NE(negative.find("critical_work"), std::string::npos) << negative;
}

}  // namespace
}  // namespace inchm
