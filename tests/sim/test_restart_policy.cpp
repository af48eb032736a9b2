#include "sim/restart_policy.hpp"

#include <gtest/gtest.h>

#include <string>

#include "core/errors.hpp"

namespace inchm {
namespace {

const char* kDumped = R"(
[run]
end_time = 10.0
cfl = 0.4
[grid]
geometry = "planar"
cell = 0.5
[[materials]]
name = "steel"
[materials.eos]
rho0 = 8.0
[[bodies]]
material = "steel"
)";

std::string with(std::string text, const std::string& from, const std::string& to) {
  text.replace(text.find(from), from.size(), to);
  return text;
}

std::string refusal(const std::string& restart_scene) {
  try {
    check_restart_changes(kDumped, restart_scene, "dump.h5");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(RestartPolicy, TheSameSceneChangesNothing) { EXPECT_TRUE(check_restart_changes(kDumped, kDumped, "d").empty()); }

TEST(RestartPolicy, TimeControlAndTheGridCellMayChangeAndAreListed) {
  const std::string next = with(with(kDumped, "end_time = 10.0", "end_time = 20.0"), "cell = 0.5", "cell = 0.25");
  const auto notes = check_restart_changes(kDumped, next, "d");
  ASSERT_EQ(notes.size(), 2u);
  EXPECT_EQ(notes[0].rfind("grid.cell: 0.5 -> 0.25", 0), 0u) << notes[0];
  EXPECT_EQ(notes[1].rfind("run.end_time: 10.0 -> 20.0", 0), 0u) << notes[1];
}

TEST(RestartPolicy, AMaterialConstantIsRefusedWithItsReasonAndTheFile) {
  const std::string message = refusal(with(kDumped, "rho0 = 8.0", "rho0 = 8.5"));
  EXPECT_NE(message.find("dump.h5"), std::string::npos) << message;
  EXPECT_NE(message.find("materials[0].eos.rho0: 8.0 -> 8.5"), std::string::npos) << message;
  EXPECT_NE(message.find("made the particles' state"), std::string::npos) << message;
}

TEST(RestartPolicy, EveryRefusedChangeIsListedNotOnlyTheFirst) {
  const std::string next =
      with(with(kDumped, "rho0 = 8.0", "rho0 = 8.5"), "geometry = \"planar\"", "geometry = \"axisymmetric\"");
  const std::string message = refusal(next);
  EXPECT_NE(message.find("materials[0].eos.rho0"), std::string::npos) << message;
  EXPECT_NE(message.find("grid.geometry"), std::string::npos) << message;
}

TEST(RestartPolicy, AddedAndRemovedTablesCount) {
  EXPECT_NE(refusal(std::string(kDumped) + "[[bodies]]\nmaterial = \"steel\"\n").find("bodies[1].material: (absent)"),
            std::string::npos);
  const auto notes = check_restart_changes(kDumped, std::string(kDumped) + "[[monitors]]\ntype = \"efp\"\n", "d");
  ASSERT_EQ(notes.size(), 1u);
  EXPECT_NE(notes[0].find("monitors[0].type"), std::string::npos);
}

TEST(RestartPolicy, UndeclaredKeysMayNotChange) {
  EXPECT_FALSE(restart_rule("sources.amplitude").may_change);
  EXPECT_TRUE(restart_rule("numerics.flip").may_change);
  EXPECT_TRUE(restart_rule("contact.max_fields").may_change);
  EXPECT_FALSE(restart_rule("contact.friction").may_change);
  EXPECT_FALSE(restart_rule("boundaries.x_min").may_change);
}

}  // namespace
}  // namespace inchm
