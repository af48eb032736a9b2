// Restart from a dump (M20): continuing from a mid-run snapshot gives the same final state,
// bit for bit, as the uninterrupted run (same binary, same thread count).
#include <gtest/gtest.h>

#include <filesystem>

#include "io/snapshot.hpp"
#include "sim/driver.hpp"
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

}  // namespace
}  // namespace inchm
