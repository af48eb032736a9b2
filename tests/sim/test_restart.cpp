// Restart from a dump (M20): continuing from a mid-run snapshot gives the same final state,
// bit for bit, as the uninterrupted run (same binary, same thread count).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <limits>

#include "io/snapshot.hpp"
#include "sim/driver.hpp"
#include "sim/restore.hpp"
#include "support/scene_fixture.hpp"

namespace inchm {
namespace {

namespace fs = std::filesystem;

TEST(Restart, ContinuesBitForBit) {
  const fs::path base = fs::temp_directory_path() / ("inchm_restart_" + std::to_string(::getpid()));
  fs::remove_all(base);
  std::string text = testing::colliding_box_scene("planar");
  text.replace(text.find("end_time = 10.0"), 15, "end_time = 0.2");
  text += "[output]\ntimes = [0.1]\n";
  const auto scene = testing::scene_from_text(text);
  RunOptions straight;
  straight.out_dir = (base / "straight").string();
  straight.quiet = true;
  ASSERT_EQ(run_scene(scene, straight), 0);

  RunOptions resumed = straight;
  resumed.out_dir = (base / "resumed").string();
  resumed.restart_file = (base / "straight" / "fields" / "snapshot_00001.h5").string();
  ASSERT_EQ(run_scene(scene, resumed), 0);

  const auto a = io::read_snapshot(base / "straight" / "fields" / "snapshot_00002.h5");
  const auto b = io::read_snapshot(base / "resumed" / "fields" / "snapshot_00001.h5");
  EXPECT_EQ(a.attributes.time, b.attributes.time);
  EXPECT_EQ(a.attributes.step, b.attributes.step);
  for (const auto& [name, values] : a.real_fields) {
    ASSERT_TRUE(b.real_fields.count(name)) << name;
    EXPECT_EQ(values, b.real_fields.at(name)) << name;
  }
  EXPECT_EQ(a.attributes.numbers.at("ledger_transfer_mismatch"), b.attributes.numbers.at("ledger_transfer_mismatch"));
  fs::remove_all(base);
}

TEST(Restart, RejectsADumpWithoutTheLedger) {
  const fs::path dir = fs::temp_directory_path() / ("inchm_restart_bad_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::vector<double> pos{0.5, 0.25};
  const std::vector<double> one{1.0};
  const auto scene = testing::scene_from_text(testing::colliding_box_scene("planar"));
  io::SnapshotAttributes attr;
  attr.strings["scene"] = scene.effective_toml();  // the same scene: only the missing data are wrong
  io::write_snapshot(dir / "bad.h5", attr, {{"position", pos.data(), 1, 2, "cm"}}, {});
  RunOptions o;
  o.out_dir = (dir / "out").string();
  o.quiet = true;
  o.restart_file = (dir / "bad.h5").string();
  try {
    run_scene(scene, o);
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("bad.h5"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("velocity"), std::string::npos) << e.what();
  }
  fs::remove_all(dir);
}

/// The seeded state of `scene` written as an initial-state dump after `edit(position, half,
/// energy, mass)` and restored: the InputError's message ("" if it restored).
template <class Edit>
std::string restore_edited(const scene::Scene& scene, const fs::path& dir, Edit&& edit) {
  Simulation sim(scene);
  seed_particles(sim);
  const auto& ps = sim.particles;
  const std::size_t n = ps.size();
  std::vector<double> position(2 * n), velocity(2 * n), half(2 * n);
  for (std::size_t p = 0; p < n; ++p) {
    position[2 * p] = ps.x[p], position[2 * p + 1] = ps.y[p];
    velocity[2 * p] = ps.u[p], velocity[2 * p + 1] = ps.w[p];
    half[2 * p] = ps.half_x[p], half[2 * p + 1] = ps.half_y[p];
  }
  std::vector<double> energy = ps.energy, mass = ps.mass;
  edit(position, half, energy, mass);
  io::write_snapshot(dir / "state.h5", io::SnapshotAttributes{},
                     {{"position", position.data(), n, 2, "cm"},
                      {"velocity", velocity.data(), n, 2, "cm/us"},
                      {"domain_half_width", half.data(), n, 2, "cm"},
                      {"density", ps.density.data(), n, 1, "g/cm3"},
                      {"specific_internal_energy", energy.data(), n, 1, "cm2/us2"},
                      {"mass", mass.data(), n, 1, "g"},
                      {"volume", ps.volume.data(), n, 1, "cm3"}},
                     {{"material", ps.material.data(), n}});
  Simulation restored(scene);
  Baseline base;
  try {
    restore(restored, (dir / "state.h5").string(), base, false);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

using Values = std::vector<double>;

/// Found by tests/fuzz (fuzz_snapshot): a dump with a NaN position was restored and ran into
/// locate_particles, which cast NaN to a cell index (undefined behaviour). A non-finite value
/// in any dataset a restore reads is bad input, named with the dataset and the particle.
TEST(Restart, RejectsNonFiniteValues) {
  const fs::path dir = fs::temp_directory_path() / ("inchm_restart_nan_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const auto scene = testing::scene_from_text(testing::colliding_box_scene("planar"));
  EXPECT_EQ(restore_edited(scene, dir, [](Values&, Values&, Values&, Values&) {}), "");
  const double inf = std::numeric_limits<double>::infinity();
  const std::string nan_position =
      restore_edited(scene, dir, [](Values& x, Values&, Values&, Values&) { x.back() = std::nan(""); });
  const std::string inf_energy = restore_edited(scene, dir, [&](Values&, Values&, Values& e, Values&) { e[0] = inf; });
  const std::string inf_mass = restore_edited(scene, dir, [&](Values&, Values&, Values&, Values& m) { m[3] = inf; });
  EXPECT_NE(nan_position.find("dataset 'position' has a value that is not finite"), std::string::npos) << nan_position;
  EXPECT_NE(inf_energy.find("dataset 'specific_internal_energy' has a value that is not finite"), std::string::npos)
      << inf_energy;
  EXPECT_NE(inf_mass.find("dataset 'mass' has a value that is not finite"), std::string::npos) << inf_mass;
  fs::remove_all(dir);
}

/// Found by tests/fuzz (fuzz_snapshot): a particle at x = -2e301 restored into a scene with
/// [contact] fields = "fragments"; the separation process's restore hook cast its cell index to
/// long (undefined behaviour). A particle whose domain reaches past the grid's ghost cells is bad input.
TEST(Restart, RejectsParticlesOffTheGrid) {
  const fs::path dir = fs::temp_directory_path() / ("inchm_restart_off_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const auto scene = testing::scene_from_text(testing::colliding_box_scene("planar"));
  const std::string far = restore_edited(scene, dir, [](Values& x, Values&, Values&, Values&) { x[0] = -2e301; });
  const std::string wide = restore_edited(scene, dir, [](Values&, Values& l, Values&, Values&) { l[1] = 1e6; });
  EXPECT_NE(far.find("particle 0 at"), std::string::npos) << far;
  EXPECT_NE(far.find("outside the grid"), std::string::npos) << far;
  EXPECT_NE(wide.find("particle 0 at"), std::string::npos) << wide;
  fs::remove_all(dir);
}

/// Found by tests/fuzz (fuzz_snapshot): with [contact] fields = "fragments", the dataset 'body'
/// (each particle's body index, stored as reals) was cast to int as read (1e300: undefined
/// behaviour; -1 indexed before a vector). A value that is not a body index is bad input.
TEST(Restart, RejectsABodyThatIsNotABodyIndex) {
  const fs::path dir = fs::temp_directory_path() / ("inchm_restart_body_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const auto scene = scene::load_scene(INCHM_SOURCE_DIR "/tests/fuzz/scenes/solid.toml", {});
  for (double bad : {-1.0, 0.5, 1e300, 0.0}) {
    Simulation sim(scene);
    seed_particles(sim);
    const auto& ps = sim.particles;
    const std::size_t n = ps.size();
    std::vector<double> position(2 * n), velocity(2 * n), half(2 * n), body(n);
    for (std::size_t p = 0; p < n; ++p) {
      position[2 * p] = ps.x[p], position[2 * p + 1] = ps.y[p];
      velocity[2 * p] = ps.u[p], velocity[2 * p + 1] = ps.w[p];
      half[2 * p] = ps.half_x[p], half[2 * p + 1] = ps.half_y[p];
      body[p] = ps.field[p];
    }
    body[n - 1] = bad;
    io::write_snapshot(dir / "state.h5", io::SnapshotAttributes{},
                       {{"position", position.data(), n, 2, "cm"},
                        {"velocity", velocity.data(), n, 2, "cm/us"},
                        {"domain_half_width", half.data(), n, 2, "cm"},
                        {"density", ps.density.data(), n, 1, "g/cm3"},
                        {"specific_internal_energy", ps.energy.data(), n, 1, "cm2/us2"},
                        {"mass", ps.mass.data(), n, 1, "g"},
                        {"volume", ps.volume.data(), n, 1, "cm3"},
                        {"body", body.data(), n, 1, "1"}},
                       {{"material", ps.material.data(), n}, {"velocity_field", ps.field.data(), n}});
    Simulation restored(scene);
    Baseline base;
    if (bad == 0.0) {  // a body index: restores
      EXPECT_NO_THROW(restore(restored, (dir / "state.h5").string(), base, false));
      continue;
    }
    try {
      restore(restored, (dir / "state.h5").string(), base, false);
      FAIL() << "expected an InputError for body " << bad;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("dataset 'body' has"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("expected a body index"), std::string::npos) << e.what();
    }
  }
  fs::remove_all(dir);
}

}  // namespace
}  // namespace inchm
