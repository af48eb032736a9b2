// Fracture (M16: instant fracture at a spall pressure, the Tuler-Butcher and Johnson-Cook damage
// models) as a process: the plan with and without it, the model's criterion, the closed-box
// energy balance while particles are damaged, fail and spalls open (gas and solid, both
// time-centrings, the re-projected half step, damage softening), a bar in uniform tension that
// fails when the Tuler-Butcher integral reaches K, and restarts that continue bit for bit.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "core/errors.hpp"
#include "fracture/fracture.hpp"
#include "io/snapshot.hpp"
#include "sim/diagnostics.hpp"
#include "sim/driver.hpp"
#include "support/scene_fixture.hpp"

namespace inchm {
namespace {

namespace fs = std::filesystem;

/// A steel flyer (0.2 cm, 200 m/s: 4.3 GPa) into a steel plate (0.4 cm) in a closed box of
/// walls, planar strip; instant fracture at -1 GPa: the plate spalls near its rear after
/// about (0.4 + 0.2) / c0 = 1.1 us (~ 60 steps). `extra` goes into the material, `fracture` is
/// its [materials.fracture] block.
const char* kCutoff = "[materials.fracture]\ntype = \"pressure_cutoff\"\nspall_pressure = \"-1 GPa\"\n";
std::string spall_box(const std::string& extra = "", const std::string& end_time = "3.0",
                      const std::string& fracture = kCutoff) {
  return "[run]\nend_time = " + end_time + R"(
[grid]
x_min = 0.0
x_max = 1.0
y_min = 0.0
y_max = 0.1
cell = 0.025
[boundaries]
x_min = "wall"
x_max = "wall"
y_min = "wall"
y_max = "wall"
[output]
times = [1.5]
[[materials]]
name = "steel"
[materials.eos]
type = "mie_gruneisen"
rho0 = "7.85 g/cm3"
c0 = "5.5 km/s"
n = 3.5
gruneisen = 1.33
)" + fracture +
         extra +
         R"([[bodies]]
material = "steel"
density = "7.85 g/cm3"
velocity = ["200 m/s", "3 m/s"]
[bodies.shape]
type = "rectangle"
x_min = 0.1
x_max = 0.3
y_min = 0.0
y_max = 0.1
[[bodies]]
material = "steel"
density = "7.85 g/cm3"
[bodies.shape]
type = "rectangle"
x_min = 0.3
x_max = 0.7
y_min = 0.0
y_max = 0.1
)";
}

const char* kStrength =
    "[materials.strength]\ntype = \"ideal_elastoplastic\"\nyield_strength = \"0.7 GPa\"\npoisson_ratio = 0.27\n";

std::size_t index_of(const StepPlan& plan, const std::string& name) {
  const auto it = std::find_if(plan.begin(), plan.end(), [&](const Stage& s) { return s.name == name; });
  return it == plan.end() ? plan.size() : static_cast<std::size_t>(it - plan.begin());
}

TEST(Fracture, OnlyAScenesWithAFractureModelHaveItsStagesAndFields) {
  std::string without = spall_box();
  without.erase(without.find("[materials.fracture]"), std::string("[materials.fracture]\ntype = \"pressure_cutoff\"\n"
                                                                  "spall_pressure = \"-1 GPa\"\n")
                                                          .size());
  const auto plain_scene = testing::scene_from_text(without);
  Simulation plain(plain_scene);
  EXPECT_EQ(index_of(plain.plan, "fracture_test"), plain.plan.size());
  EXPECT_EQ(index_of(plain.plan, "fracture_release"), plain.plan.size());
  EXPECT_EQ(plain.particles.process_fields.count("damage"), 0u);  // a fluid: the gas defaults' shock_wake only
  EXPECT_EQ(plain.particles.process_fields.count("solid_volume"), 0u);
  EXPECT_TRUE(plain.ledger.has("fracture_failures"));  // every run has the columns (zero)

  const auto scene = testing::scene_from_text(spall_box());
  Simulation sim(scene);
  ASSERT_EQ(sim.process_names, (std::vector<std::string>{"fracture", "volume_audit"}));
  const auto& plan = sim.plan;
  EXPECT_EQ(index_of(plan, "fracture_test"), index_of(plan, "equation_of_state") + 1);
  EXPECT_EQ(index_of(plan, "fracture_release"), index_of(plan, "pressure_at_half_step") + 1);
  EXPECT_LT(index_of(plan, "fracture_release"), index_of(plan, "node_forces"));
  EXPECT_EQ(sim.particles.process_fields.count("damage"), 1u);
  EXPECT_EQ(sim.particles.process_fields.count("solid_volume"), 1u);

  const auto solid_scene = testing::scene_from_text(spall_box(kStrength));
  Simulation solid(solid_scene);
  EXPECT_EQ(index_of(solid.plan, "fracture_test"), index_of(solid.plan, "strength_state") + 1);
  EXPECT_EQ(index_of(solid.plan, "fracture_release"), index_of(solid.plan, "pressure_at_half_step") + 1);
  EXPECT_GT(index_of(solid.plan, "fracture_release"), index_of(solid.plan, "predict_deviator"));

  const auto first_scene = testing::scene_from_text(spall_box(kStrength), {"numerics.time_centred_pressure=false"});
  Simulation first(first_scene);
  EXPECT_EQ(index_of(first.plan, "fracture_release"), index_of(first.plan, "deviator_at_n") + 1);
}

TEST(Fracture, PressureCutoffCriteria) {
  const PressureCutoff by_pressure(-0.01, PressureCutoff::Criterion::Pressure);
  const PressureCutoff by_stress(-0.01, PressureCutoff::Criterion::PrincipalStress);
  // p0: tension beyond P_sp; p1: at P_sp exactly (not below); p2: compressed but sheared so that
  // sigma_1 = -P + S_1 > 0.01; p3: intact under both.
  const std::vector<double> p{-0.02, -0.01, 0.001, -0.005};
  const std::vector<double> sxx{0.0, 0.0, 0.02, 0.0}, syy{0.0, 0.0, -0.02, 0.0}, sxy{0.0, 0.0, 0.0, 0.001};
  const std::vector<std::int32_t> all{0, 1, 2, 3};
  const std::vector<double> rate(4, 0.0), energy(4, 0.0);
  std::vector<double> damage(4, 0.0);
  std::vector<std::int32_t> failed;
  auto batch = [&](bool strength) {
    failed.clear();
    std::fill(damage.begin(), damage.end(), 0.0);
    return FractureBatch{&all,
                         0.01,
                         p.data(),
                         strength ? sxx.data() : nullptr,
                         strength ? syy.data() : nullptr,
                         strength ? sxy.data() : nullptr,
                         strength ? rate.data() : nullptr,
                         energy.data(),
                         damage.data(),
                         &failed};
  };
  by_pressure.advance(batch(true));
  EXPECT_EQ(failed, (std::vector<std::int32_t>{0}));
  EXPECT_EQ(damage, (std::vector<double>{1.0, 0.0, 0.0, 0.0}));
  by_stress.advance(batch(true));
  EXPECT_EQ(failed, (std::vector<std::int32_t>{0, 2}));
  EXPECT_EQ(damage, (std::vector<double>{1.0, 0.0, 1.0, 0.0}));
  by_stress.advance(batch(false));  // no strength: the pressure
  EXPECT_EQ(failed, (std::vector<std::int32_t>{0}));
  EXPECT_DOUBLE_EQ(largest_principal_stress(0.1, 0.0, 0.0, 0.0), -0.1);
  EXPECT_DOUBLE_EQ(largest_principal_stress(0.0, 0.01, -0.03, 0.0), 0.02);  // S_tt = 0.02 is the largest
}

TEST(Fracture, SpallPressureMustBeNegativeAndTheEffectiveSceneRereads) {
  try {
    testing::scene_from_text(spall_box(), {"materials.0.fracture.spall_pressure=\"1 GPa\""});
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("spall_pressure"), std::string::npos) << e.what();
  }
  EXPECT_THROW(testing::scene_from_text(spall_box(), {"materials.0.fracture.criterion=\"energy\""}), InputError);
  const auto scene = testing::scene_from_text(spall_box(), {"materials.0.fracture.criterion=\"principal_stress\""});
  const std::string eff = scene.effective_toml();
  EXPECT_NE(eff.find("[materials.fracture]"), std::string::npos);
  const auto again = testing::scene_from_text(eff);
  ASSERT_TRUE(again.fracture_blocks[0].has_value());
  EXPECT_DOUBLE_EQ(again.fracture_blocks[0]->real("spall_pressure"), -0.01);
  EXPECT_EQ(again.fracture_blocks[0]->text("criterion"), "principal_stress");
  EXPECT_NE(again.material_models[0].fracture, nullptr);
}

/// Damage models for the spall box: Tuler-Butcher at 0.5 GPa (the spall's ~2 GPa tension for
/// ~0.3 us integrates to ~0.7 GPa^2 us > K); Johnson-Cook with eps_f = 0.5 % (the 4.3 GPa shock
/// leaves ~1 % plastic strain); plastic work at 4 MPa. All soften (the default).
const char* kTulerButcher =
    "[materials.fracture]\ntype = \"tuler_butcher\"\nthreshold_stress = \"0.5 GPa\"\nexponent = 2\n"
    "critical_integral = 0.05\n";
const char* kJohnsonCookFailure = "[materials.fracture]\ntype = \"johnson_cook\"\nd1 = 0.003\nd2 = 0.002\nd3 = -1.5\n";
/// Critical plastic work 4 MPa: Y = 0.7 GPa times ~0.6 % plastic strain.
const char* kPlasticWork = "[materials.fracture]\ntype = \"plastic_work\"\ncritical_work = \"4 MPa\"\n";

std::string fracture_model_name(const Simulation& sim) { return sim.materials[0].fracture->name(); }

class FractureBox : public ::testing::TestWithParam<std::vector<std::string>> {};

TEST_P(FractureBox, SpallsAndConservesEnergyToRoundOff) {
  const auto& overrides = GetParam();
  auto has = [&](const char* marker) {
    return std::find(overrides.begin(), overrides.end(), marker) != overrides.end();
  };
  const bool jc = has("johnson_cook"), work = has("plastic_work"), solid = has("solid") || jc || work;
  const char* fracture = jc                     ? kJohnsonCookFailure
                         : work                 ? kPlasticWork
                         : has("tuler_butcher") ? kTulerButcher
                                                : kCutoff;
  std::vector<std::string> sets;
  for (const auto& o : overrides)
    if (o != "solid" && o != "tuler_butcher" && o != "johnson_cook" && o != "plastic_work") sets.push_back(o);
  const auto scene = testing::scene_from_text(spall_box(solid ? kStrength : "", "3.0", fracture), sets);
  Simulation sim(scene);
  seed_particles(sim);
  const auto start = conserved_sums(sim.particles, 1).back();
  const Baseline base = baseline_of(sim);
  double worst = 0.0;
  bool tension_in_failed = false;
  long steps = 0;
  testing::advance(sim, 160, [&](const Simulation& s, const Stage& stage) {
    const auto& damage = s.particles.process_fields.at("damage");
    if (stage.name == "node_forces" || stage.name == "node_forces_with_deviator")
      for (std::size_t p = 0; p < s.particles.size(); ++p)
        if (damage[p] >= 1.0 && s.particles.stress_half[p] < 0.0) tension_in_failed = true;
    if (stage.name != "choose_time_step") return;
    ++steps;
    worst = std::max(worst, std::abs(testing::balance_now(s, base).energy_imbalance) / start.total_energy());
  });
  const auto& ps = sim.particles;
  const auto& damage = ps.process_fields.at("damage");
  const auto& solid_volume = ps.process_fields.at("solid_volume");
  const double failed = static_cast<double>(std::count(damage.begin(), damage.end(), 1.0));
  // It spalled: particles failed (booked), a void opened, none of them carries tension.
  EXPECT_GT(failed, 0.0);
  EXPECT_EQ(sim.ledger["fracture_failures"], failed);
  double void_volume = 0.0;
  const auto damaged = std::count_if(damage.begin(), damage.end(), [](double d) { return d > 0.0 && d < 1.0; });
  for (std::size_t p = 0; p < ps.size(); ++p) {
    EXPECT_GE(damage[p], 0.0);
    EXPECT_LE(damage[p], 1.0);
    if (damage[p] < 1.0) continue;
    void_volume += std::max(ps.volume[p] - solid_volume[p], 0.0);
    EXPECT_GE(ps.pressure[p], 0.0);
    if (solid && ps.volume[p] > solid_volume[p]) {  // open: no shear (closed ones shear again)
      EXPECT_EQ(ps.dev_xx[p] * ps.dev_xx[p] + ps.dev_yy[p] * ps.dev_yy[p] + ps.dev_xy[p] * ps.dev_xy[p], 0.0);
    }
  }
  EXPECT_GT(void_volume, 0.0);
  EXPECT_FALSE(tension_in_failed);
  if (solid) {
    EXPECT_GT(sim.ledger["fracture_shear_release"], 0.0);
  }
  EXPECT_LE(worst, 1e-12);
  std::cout << "[ measured ] " << fracture_model_name(sim) << ": failed " << failed << ", damaged " << damaged
            << ", void volume " << void_volume << " cm^3, worst energy drift " << worst << " over " << steps
            << " steps\n";
}

INSTANTIATE_TEST_SUITE_P(
    Variants, FractureBox,
    ::testing::Values(std::vector<std::string>{}, std::vector<std::string>{"solid"},
                      std::vector<std::string>{"solid", "materials.0.fracture.criterion=\"principal_stress\""},
                      std::vector<std::string>{"solid", "numerics.time_centred_pressure=false"},
                      std::vector<std::string>{"numerics.time_centred_pressure=false"},
                      std::vector<std::string>{"numerics.half_step_velocity=reprojected"},
                      std::vector<std::string>{"tuler_butcher"}, std::vector<std::string>{"tuler_butcher", "solid"},
                      std::vector<std::string>{"tuler_butcher", "solid", "numerics.time_centred_pressure=false"},
                      std::vector<std::string>{"johnson_cook"}, std::vector<std::string>{"plastic_work"}),
    [](const auto& info) { return "v" + std::to_string(info.index); });

/// A steel bar that fills a box of walls at 0.6 % below its reference density: uniform
/// hydrostatic tension (-P = sigma_1 ~ 1.5 GPa) at rest, so sigma_1 stays constant until the
/// particles fail. The step is fixed by run.max_dt = 2 ns (the elastic limit is ~ 18 ns).
/// Tuler-Butcher sigma_r = 0.5 GPa, lambda = 2, K = 0.1 GPa^2 us: t_f = K / (sigma_1 - sigma_r)^2
/// ~ 0.1 us, ~ 50 steps.
std::string tension_bar(const std::string& extra) {
  return R"([run]
end_time = 1.0
max_dt = "2 ns"
[grid]
x_min = 0.0
x_max = 0.4
y_min = 0.0
y_max = 0.1
cell = 0.025
[boundaries]
x_min = "wall"
x_max = "wall"
y_min = "wall"
y_max = "wall"
[[materials]]
name = "steel"
[materials.eos]
type = "mie_gruneisen"
rho0 = "7.85 g/cm3"
c0 = "5.5 km/s"
n = 3.5
gruneisen = 1.33
[materials.fracture]
type = "tuler_butcher"
threshold_stress = "0.5 GPa"
exponent = 2
critical_integral = 0.1
)" + extra +
         R"([[bodies]]
material = "steel"
density = "7.80 g/cm3"
[bodies.shape]
type = "rectangle"
x_min = 0.0
x_max = 0.4
y_min = 0.0
y_max = 0.1
)";
}

TEST(Fracture, BarInUniformTensionFailsWhenTheTulerButcherIntegralReachesK) {
  for (const bool solid : {false, true}) {
    const auto scene = testing::scene_from_text(tension_bar(solid ? kStrength : ""));
    Simulation sim(scene);
    seed_particles(sim);
    const auto& ps = sim.particles;
    const std::size_t n = ps.size();
    const double sigma1 = -ps.pressure[0];
    ASSERT_GT(sigma1, 0.01);  // > 1 GPa of tension
    const double k = 0.1 * 0.01 * 0.01, dt = 0.002;
    const double t_f = k / ((sigma1 - 0.005) * (sigma1 - 0.005));  // the failure time of the integral
    const double per_step = dt / t_f;                              // dD per step
    long failed_at = -1;
    double worst_pressure = 0.0, worst_damage = 0.0, worst_modulus = 0.0;
    const double g0 = solid ? sim.materials[0].strength->shear_modulus0() : 0.0;
    double expected_modulus = -1.0;
    long modulus_checks = 0;
    if (solid) EXPECT_EQ(index_of(sim.plan, "strength_state"), index_of(sim.plan, "fracture_test") + 1);
    testing::advance(sim, 60, [&](const Simulation& s, const Stage& stage) {
      if (stage.name == "strength_state" && expected_modulus >= 0.0) {
        ++modulus_checks;
        for (std::size_t p = 0; p < n; ++p)
          worst_modulus = std::max(worst_modulus, std::abs(s.particles.shear_modulus[p] - expected_modulus));
        expected_modulus = -1.0;
      }
      if (stage.name != "fracture_test") return;
      ASSERT_EQ(s.dt, dt);
      const auto& damage = s.particles.process_fields.at("damage");
      const long step = s.step + 1;  // steps completed at the end of this one
      const auto failed = std::count(damage.begin(), damage.end(), 1.0);
      if (failed > 0 && failed_at < 0) {
        failed_at = step;
        EXPECT_EQ(static_cast<std::size_t>(failed), n) << "the whole bar fails in one step";
      }
      if (failed_at > 0) return;
      for (std::size_t p = 0; p < n; ++p) {
        worst_pressure = std::max(worst_pressure, std::abs(-s.particles.pressure[p] - sigma1));
        worst_damage = std::max(worst_damage, std::abs(damage[p] - per_step * static_cast<double>(step)));
        // Softening: strength_state runs after this test, G = G0 (1 - D^{n+1}) (checked next stage).
        if (solid) expected_modulus = g0 * (1.0 - per_step * static_cast<double>(step));
      }
    });
    // The bar stays in uniform tension (round-off), D grows as the integral, and it fails at the
    // first step whose end passes t_f: (n_f - 1) dt < t_f <= n_f dt.
    EXPECT_LE(worst_pressure, 1e-12 * sigma1) << solid;
    EXPECT_LE(worst_damage, 1e-12) << solid;
    EXPECT_LE(worst_modulus, 1e-12 * g0) << solid;
    EXPECT_EQ(modulus_checks, solid ? failed_at - 1 : 0);
    const long predicted = static_cast<long>(std::ceil(t_f / dt));
    EXPECT_GT(std::abs(t_f / dt - std::round(t_f / dt)), 1e-3) << "choose K so that t_f is not on a step";
    EXPECT_EQ(failed_at, predicted) << "t_f = " << t_f << " us, dt = " << dt;
    EXPECT_EQ(sim.ledger["fracture_failures"], static_cast<double>(n));
    std::cout << "[ measured ] " << (solid ? "solid" : "fluid") << ": sigma_1 = " << sigma1 * 100.0
              << " GPa, t_f = " << t_f << " us, failed at step " << failed_at << " (t = " << failed_at * dt << " us)\n";
  }
}

TEST(Fracture, RestartsBitForBitAndNeedsItsDatasets) {
  const fs::path base = fs::temp_directory_path() / ("inchm_fracture_" + std::to_string(::getpid()));
  fs::remove_all(base);
  const auto scene = testing::scene_from_text(spall_box(kStrength));
  RunOptions straight;
  straight.out_dir = (base / "straight").string();
  straight.quiet = true;
  straight.threads = 1;
  ASSERT_EQ(run_scene(scene, straight), 0);
  RunOptions resumed = straight;
  resumed.out_dir = (base / "resumed").string();
  resumed.restart_file = (base / "straight" / "fields" / "snapshot_00001.h5").string();
  ASSERT_EQ(run_scene(scene, resumed), 0);
  const auto mid = io::read_snapshot(base / "straight" / "fields" / "snapshot_00001.h5");
  const auto a = io::read_snapshot(base / "straight" / "fields" / "snapshot_00002.h5");
  const auto b = io::read_snapshot(base / "resumed" / "fields" / "snapshot_00001.h5");
  ASSERT_TRUE(a.real_fields.count("damage"));
  ASSERT_TRUE(a.real_fields.count("void_volume"));
  const auto& mid_damage = mid.real_fields.at("damage");
  EXPECT_GT(std::count(mid_damage.begin(), mid_damage.end(), 1.0), 0);  // the dump holds failed particles
  for (const auto& [name, values] : a.real_fields) EXPECT_EQ(values, b.real_fields.at(name)) << name;
  for (const auto& [key, value] : a.attributes.numbers) EXPECT_EQ(value, b.attributes.numbers.at(key)) << key;

  // A dump of the scene without fracture cannot restart it: switching fracture on is a change of
  // a material that a restart refuses (sim/restart_policy.hpp), naming the key.
  std::string without = spall_box(kStrength);
  without.erase(without.find("[materials.fracture]"), std::string("[materials.fracture]\ntype = \"pressure_cutoff\"\n"
                                                                  "spall_pressure = \"-1 GPa\"\n")
                                                          .size());
  RunOptions plain = straight;
  plain.out_dir = (base / "plain").string();
  ASSERT_EQ(run_scene(testing::scene_from_text(without), plain), 0);
  resumed.restart_file = (base / "plain" / "fields" / "snapshot_00001.h5").string();
  try {
    run_scene(scene, resumed);
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(".fracture.type: (absent) -> "), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("may not change on a restart"), std::string::npos) << e.what();
  }
  fs::remove_all(base);
}

TEST(Fracture, DamageModelsRestartBitForBit) {
  // A restart dump holds intermediate damage (0 < D < 1) and softened strength: Y and G are
  // re-evaluated from the dump's damage before the first step, so the run continues bit for bit.
  const fs::path base = fs::temp_directory_path() / ("inchm_damage_" + std::to_string(::getpid()));
  fs::remove_all(base);
  for (const char* fracture : {kTulerButcher, kJohnsonCookFailure, kPlasticWork}) {
    const auto scene = testing::scene_from_text(spall_box(kStrength, "3.0", fracture));
    RunOptions straight;
    straight.out_dir = (base / "straight").string();
    straight.quiet = true;
    straight.threads = 1;
    ASSERT_EQ(run_scene(scene, straight), 0);
    RunOptions resumed = straight;
    resumed.out_dir = (base / "resumed").string();
    resumed.restart_file = (base / "straight" / "fields" / "snapshot_00001.h5").string();
    ASSERT_EQ(run_scene(scene, resumed), 0);
    const auto mid = io::read_snapshot(base / "straight" / "fields" / "snapshot_00001.h5");
    const auto a = io::read_snapshot(base / "straight" / "fields" / "snapshot_00002.h5");
    const auto b = io::read_snapshot(base / "resumed" / "fields" / "snapshot_00001.h5");
    const auto& mid_damage = mid.real_fields.at("damage");
    EXPECT_GT(std::count_if(mid_damage.begin(), mid_damage.end(), [](double d) { return d > 0.0 && d < 1.0; }), 0)
        << fracture;
    for (const auto& [name, values] : a.real_fields) EXPECT_EQ(values, b.real_fields.at(name)) << name << fracture;
    for (const auto& [key, value] : a.attributes.numbers) EXPECT_EQ(value, b.attributes.numbers.at(key)) << key;
    fs::remove_all(base);
  }
}

}  // namespace
}  // namespace inchm
