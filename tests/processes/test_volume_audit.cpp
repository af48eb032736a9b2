// The volume-consistency audit: silent while the particles' volumes fill their cells, a
// numerical failure (exit 3) once the volumes inside the material inflate beyond the tolerance.
#include <gtest/gtest.h>

#include <algorithm>
#include <string>

#include "core/errors.hpp"
#include "support/scene_fixture.hpp"

namespace inchm {
namespace {

std::string gas_box() {
  return "[run]\nend_time = 10.0\n[grid]\nx_min = 0.0\nx_max = 1.0\ny_min = 0.0\ny_max = 0.5\ncell = 0.0625\n"
         "[boundaries]\nx_min = \"wall\"\nx_max = \"wall\"\ny_min = \"wall\"\ny_max = \"wall\"\n"
         "[[materials]]\nname = \"gas\"\n[materials.eos]\ntype = \"ideal_gas\"\ngamma = 1.4\n"
         "[[bodies]]\nmaterial = \"gas\"\ndensity = 1.0\npressure = 1.0\nvelocity = [0.3, 0.0]\n"
         "[bodies.shape]\ntype = \"rectangle\"\nx_min = 0.0\nx_max = 1.0\ny_min = 0.0\ny_max = 0.5\n";
}

TEST(VolumeAudit, QuietWhileTheVolumesFillTheCells) {
  const auto scene = testing::scene_from_text(gas_box(), {"run.volume_check_interval=1"});
  Simulation sim(scene);
  seed_particles(sim);
  testing::advance(sim, 40);  // a gas sloshing between walls
  EXPECT_NEAR(sim.ledger["volume_fill_start"], 1.0, 1e-12);
  EXPECT_NEAR(sim.ledger["volume_fill"], 1.0, 0.2);  // measured 1.09 at step 40, well inside the factor 1.5
}

TEST(VolumeAudit, InflatedVolumesStopTheRun) {
  const auto scene = testing::scene_from_text(gas_box(), {"run.volume_check_interval=1"});
  Simulation sim(scene);
  seed_particles(sim);
  testing::advance(sim, 2);
  // Every particle's volume 1.6 times the space it fills, with rho and E left as they are (what
  // a scheme that fails the patch test does over many steps): beyond the factor 1.5.
  for (auto& v : sim.particles.volume) v *= 1.6;
  try {
    testing::advance(sim, 1);
    FAIL() << "no failure";
  } catch (const NumericalFailure& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("instability"), std::string::npos) << what;
    EXPECT_NE(what.find("run.volume_tolerance"), std::string::npos) << what;
  }
}

TEST(VolumeAudit, ToleranceAndSwitchAreTheScenes) {
  const auto scene = testing::scene_from_text(gas_box(), {"run.volume_check_interval=1", "run.volume_tolerance=1.0"});
  Simulation sim(scene);
  seed_particles(sim);
  testing::advance(sim, 2);
  for (auto& v : sim.particles.volume) v *= 1.6;
  EXPECT_NO_THROW(testing::advance(sim, 1));  // within a factor 2
  const auto off = testing::scene_from_text(gas_box(), {"run.volume_check=false", "run.instability_check=false"});
  const auto names = Simulation(off).process_names;
  EXPECT_EQ(std::find(names.begin(), names.end(), "volume_audit"), names.end());
}

}  // namespace
}  // namespace inchm
