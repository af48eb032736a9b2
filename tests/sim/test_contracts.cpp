// Stage contracts (sim/contracts.hpp): a plan whose stages read what does not exist yet, borrow
// an array another stage still needs, or leave the carried state spoiled fails when it is
// built, with a message naming the stage and the array.
#include <gtest/gtest.h>

#include <algorithm>
#include <stdexcept>

#include "sim/contracts.hpp"
#include "sim/simulation.hpp"
#include "support/scene_fixture.hpp"

namespace inchm {
namespace {

Stage stage(const std::string& name, StageContract c) {
  return Stage(
      name, "", [](Simulation&) {}, std::move(c));
}

/// The message check_contracts throws, or "" when the plan is fine.
std::string violation(const StepPlan& plan, const std::vector<std::string>& carried = {}) {
  try {
    check_contracts(plan, carried);
  } catch (const std::logic_error& e) {
    return e.what();
  }
  return "";
}

void expect_mentions(const std::string& msg, const std::vector<std::string>& words) {
  EXPECT_FALSE(msg.empty());
  for (const auto& w : words) EXPECT_NE(msg.find(w), std::string::npos) << "'" << w << "' not in: " << msg;
}

TEST(StageContracts, AReadNeedsAnEarlierWriteOrCarriedState) {
  const StepPlan good{stage("make", {{}, {"a"}, {}}), stage("use", {{"a", "x"}, {}, {}})};
  EXPECT_EQ(violation(good, {"x"}), "");
  const StepPlan swapped{good[1], good[0]};
  expect_mentions(violation(swapped, {"x"}), {"'use'", "'a'"});
  expect_mentions(violation(good), {"'use'", "'x'"});  // x is not carried
}

TEST(StageContracts, ScratchMustNotBorrowWhatALaterStageReads) {
  const StepPlan plan{stage("make", {{}, {"a"}, {}}), stage("borrow", {{}, {}, {"a"}}), stage("use", {{"a"}, {}, {}})};
  expect_mentions(violation(plan), {"'borrow'", "'a'", "'use'"});
  // Borrowing it once nobody needs it any more is fine.
  const StepPlan later{plan[0], plan[2], plan[1]};
  EXPECT_EQ(violation(later), "");
}

TEST(StageContracts, CarriedStateMustSurviveTheStep) {
  const StepPlan plan{stage("borrow", {{}, {}, {"x"}})};
  expect_mentions(violation(plan, {"x"}), {"carried", "'x'"});
}

TEST(StageContracts, SharedStorageHoldsOneThingAtATime) {
  // The constrained v^n lives in the half-step arrays until advance_nodes overwrites them.
  ASSERT_EQ(storage_of("grid.held_velocity_n"), storage_of("grid.half_velocity"));
  const StepPlan plan{stage("at_n", {{}, {"grid.held_velocity_n"}, {}}),
                      stage("advance", {{}, {"grid.half_velocity"}, {}}),
                      stage("predict", {{"grid.held_velocity_n"}, {}, {}})};
  expect_mentions(violation(plan), {"'predict'", "grid.held_velocity_n", "grid.half_velocity", "'advance'"});
}

TEST(StageContracts, AReadAtTimeNComesBeforeTheStageThatAdvancesIt) {
  const StepPlan plan{stage("move", {{"x"}, {"x"}, {}}), stage("needs_old", {{"x@n"}, {}, {}})};
  expect_mentions(violation(plan, {"x"}), {"'needs_old'", "'x'", "'move'", "time n"});
  EXPECT_EQ(violation({plan[1], plan[0]}, {"x"}), "");
}

// The real plans: every V&V-style scene's plan passes (it was built), and moving a stage to where
// the comments of old said it must not go now fails by contract.
std::string solid_scene() {
  return R"(
[run]
end_time = 1.0
[grid]
x_min = 0.0
x_max = 1.0
y_min = 0.0
y_max = 1.0
cell = 0.125
[[materials]]
name = "steel"
[materials.eos]
type = "mie_gruneisen"
rho0 = 7.85
c0 = 0.457
n = 4.0
gruneisen = 2.0
[materials.strength]
type = "ideal_elastoplastic"
shear_modulus = 0.8
yield_strength = 0.01
[[bodies]]
material = "steel"
density = 7.85
[bodies.shape]
type = "rectangle"
x_min = 0.25
x_max = 0.75
y_min = 0.25
y_max = 0.75
)";
}

StepPlan moved(StepPlan plan, const std::string& name, const std::string& after) {
  const auto from = std::find_if(plan.begin(), plan.end(), [&](const Stage& s) { return s.name == name; });
  Stage s = *from;
  plan.erase(from);
  const auto to = std::find_if(plan.begin(), plan.end(), [&](const Stage& t) { return t.name == after; });
  plan.insert(to + 1, s);
  return plan;
}

TEST(StageContracts, TheSolidPlanFailsWhenItsStagesAreMoved) {
  const auto scene = testing::scene_from_text(solid_scene());
  Simulation sim(scene);
  const auto carried = carried_arrays(sim);
  EXPECT_EQ(violation(sim.plan, carried), "");
  // The deviator update needs x^n and V^n: after update_particles it would see x^{n+1}.
  expect_mentions(violation(moved(sim.plan, "update_deviator", "update_particles"), carried),
                  {"'update_deviator'", "particles.", "'update_particles'"});
  // The node force needs S*, which the predictor makes (moved after the force, or after
  // advance_nodes, where it would also read v^{n+1/2} for the constrained v^n).
  for (const char* after : {"node_forces_with_deviator", "advance_nodes"})
    expect_mentions(violation(moved(sim.plan, "predict_deviator", after), carried),
                    {"'node_forces_with_deviator'", "particles.deviator_half"});
  // With a force stage that does not need S*, the predictor itself is caught reading the
  // half-step velocity where the constrained v^n was.
  auto plan = moved(sim.plan, "predict_deviator", "advance_nodes");
  for (auto& st : plan)
    if (st.name == "node_forces_with_deviator") std::erase(st.contract.reads, "particles.deviator_half");
  expect_mentions(violation(plan, carried), {"'predict_deviator'", "grid.held_velocity_n", "'advance_nodes'"});
}

TEST(StageContracts, ScratchUsersOfTheGasPlanAreCheckedToo) {
  const auto scene = testing::scene_from_text(testing::colliding_box_scene("planar"), {"numerics.flip_in_shocks=0.9"});
  Simulation sim(scene);
  // Shock smoothing borrows the node increments; before update_particles it would destroy them.
  expect_mentions(violation(moved(sim.plan, "smooth_velocity_in_shocks", "advance_nodes"), carried_arrays(sim)),
                  {"'smooth_velocity_in_shocks'", "grid.velocity_delta", "'update_particles'"});
}

TEST(StageContracts, APlacementNeedsItsAnchor) {
  StepPlan plan{stage("a", {})};
  EXPECT_THROW(place_stage(plan, {stage("b", {}), {Placement::Where::After, {"missing"}}}), std::logic_error);
  place_stage(plan, {stage("b", {}), {Placement::Where::After, {"missing", "a"}}});  // the first present
  ASSERT_EQ(plan.size(), 2u);
  EXPECT_EQ(plan[1].name, "b");
  place_stage(plan, {stage("c", {}), {Placement::Where::Replace, {"a"}}});
  EXPECT_EQ(plan[0].name, "c");
  EXPECT_EQ(plan[0].replaces, "a");
  place_stage(plan, {stage("d", {}), {Placement::Where::Before, {"a"}}});  // "c" answers to "a"
  EXPECT_EQ(plan[0].name, "d");
}

TEST(StageContracts, CheckPrintsTheContracts) {
  const auto scene = testing::scene_from_text(solid_scene());
  Simulation sim(scene);
  const std::string text = describe(sim.plan, true);
  expect_mentions(text, {"update_deviator", "process: strength", "reads:", "particles.position@n",
                         "writes:", "in place of node_forces"});
}

}  // namespace
}  // namespace inchm
