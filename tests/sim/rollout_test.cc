// Rollouts of the shipped plans on their tasks, checked against what the simulator's truth
// and the plans imply: the truth overrides a plan that claims success too early, a rollout
// is bit-identical when repeated, and the sliding of a stacked peg is measured from its first
// contact; and at 3.75 µm of clearance, where the peg touches each wall of the slot twice,
// a world that used to run away now goes in.

#include "sim/rollout.h"

#include <gtest/gtest.h>

#include <cstring>
#include <string>

#include "control/plan_file.h"
#include "geometry/pose.h"
#include "io/task_loader.h"
#include "sim/rollout_report.h"

namespace finemotion::sim {
namespace {

std::string DataPath(const std::string& relative) {
  return std::string(FINEMOTION_SOURCE_DIR) + "/" + relative;
}

TEST(Rollout, TheTruthOverridesAPlanThatClaimsSuccessAboveTheHole) {
  const io::Task task = io::LoadTask(DataPath("data/tasks/planar_peg_in_hole.yaml"));
  control::Plan plan = control::ReadPlan(DataPath("data/plans/planar_one_point.json"));
  // The approach phase claims success right away, 5 mm above the mouth.
  control::Guard done;
  done.kind = control::Guard::Kind::kTimeout;
  done.after = 0.01;
  done.next = "success";
  plan.phases[0].guards = {done};
  const RolloutResult r = RunRollout(task, plan, RolloutOptions());
  EXPECT_EQ(r.execution.status, control::ExecutionStatus::kSucceeded);
  EXPECT_FALSE(r.success);
  EXPECT_EQ(r.reason, control::FailureReason::kMissed);
  EXPECT_LT(r.final_depth, 0);
  EXPECT_NE(r.detail.find("the truth disagrees"), std::string::npos) << r.detail;
}

// Once the peg is in the 3.75 µm slot it touches each wall at two points whose lever arms
// differ by about a micrometre: their friction rows are equal to within 1e-4, Lemke met false
// rays there, and the frictionless fallback (dropping friction from a peg held by it) threw
// this world's peg out at 6.4 mm deep (`unstable` at 2.279 s, 22 failed steps). Merging the
// friction of contacts on one line (docs/simulator.md) keeps friction in those steps.
TEST(Rollout, TwoContactsOnEachWallOfATightSlotKeepTheirFriction) {
  const io::Task task = io::LoadTask(DataPath("tests/sim/data/planar_3um75_clearance.yaml"));
  const control::Plan plan =
      control::ReadPlan(DataPath("tests/sim/data/planar_3um75_one_point.json"));
  RolloutOptions options;
  options.X_NT =
      geometry::ToIsometry(geometry::Pose2{1.0374863526447037e-06, 0, 0.0078443724009518295});
  options.mu = 0.3;
  options.seed = 4570290814603031972u;
  const RolloutResult r = RunRollout(task, plan, options);
  EXPECT_TRUE(r.success) << r.detail;
  EXPECT_GT(r.final_depth, 0.02);
}

TEST(Rollout, RepeatsBitForBit) {
  // The stacking plan on a tilted base (a short run: about 1 s simulated) with sensor noise.
  const io::Task task = io::LoadTask(DataPath("data/tasks/stacking.yaml"));
  const control::Plan plan = control::ReadPlan(DataPath("data/plans/stacking.json"));
  RolloutOptions options;
  options.X_NT = geometry::ToIsometry(geometry::PoseRpy{2e-4, 1e-4, 0, 0.01, 0.015, 0});
  options.record_trace = true;
  options.plant.sensor.noise_stddev = Vector6::Constant(1e-3);
  options.seed = 11;
  const RolloutResult a = RunRollout(task, plan, options);
  const RolloutResult b = RunRollout(task, plan, options);
  ASSERT_EQ(a.trace.size(), b.trace.size());
  ASSERT_GT(a.trace.size(), 500u);
  for (std::size_t i = 0; i < a.trace.size(); ++i) {
    ASSERT_EQ(std::memcmp(a.trace[i].p_NP.data(), b.trace[i].p_NP.data(), 3 * sizeof(double)), 0)
        << i;
    ASSERT_EQ(std::memcmp(a.trace[i].R_NP.data(), b.trace[i].R_NP.data(), 9 * sizeof(double)), 0)
        << i;
    ASSERT_EQ(
        std::memcmp(a.trace[i].sensed_O.data(), b.trace[i].sensed_O.data(), 6 * sizeof(double)), 0)
        << i;
  }
  EXPECT_EQ(a.success, b.success);
  EXPECT_EQ(a.time, b.time);
  // Another sensor seed gives another noise stream, so other sensed wrenches.
  options.seed = 12;
  const RolloutResult c = RunRollout(task, plan, options);
  EXPECT_NE(std::memcmp(a.trace.back().sensed_O.data(), c.trace.back().sensed_O.data(),
                        6 * sizeof(double)),
            0);
}

TEST(Rollout, StackingSlidesLessThanItsToleranceOnATiltedBase) {
  const io::Task task = io::LoadTask(DataPath("data/tasks/stacking.yaml"));
  const control::Plan plan = control::ReadPlan(DataPath("data/plans/stacking.json"));
  RolloutOptions options;
  options.X_NT = geometry::ToIsometry(geometry::PoseRpy{3e-4, -2e-4, 0, 0.015, -0.01, 0});
  options.record_trace = true;
  const RolloutResult r = RunRollout(task, plan, options);
  EXPECT_TRUE(r.success) << r.detail;
  EXPECT_LE(r.final_sliding, plan.success.sliding);
  EXPECT_LE(r.final_tilt, plan.success.flush_tilt);
  // The peg started upright, the base tilted by about 1 deg: it had to turn to lie flush.
  EXPECT_GT((r.trace.front().R_NP - r.trace.back().R_NP).norm(), 0.01);
}

}  // namespace
}  // namespace finemotion::sim
