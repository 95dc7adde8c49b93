// Sampled worlds stay inside the task's uncertainty, follow the documented distributions (a
// moment each, against its closed form) and depend on (seed, trial) alone.

#include "verify/world_sampler.h"

#include <gtest/gtest.h>

#include <cmath>

#include "io/task_loader.h"

namespace finemotion::verify {
namespace {

const std::filesystem::path kSourceDir = FINEMOTION_SOURCE_DIR;

TEST(SampleWorld, PlanarWorldsStayInsideAndAreUniform) {
  const io::Task task = io::LoadTask(kSourceDir / "data/tasks/planar_peg_in_hole.yaml");
  const double delta = task.uncertainty.position, theta_u = task.uncertainty.orientation;
  constexpr int kN = 20000;
  double sum_dx2 = 0, sum_tilt = 0;
  for (int i = 0; i < kN; ++i) {
    const SampledWorld w = SampleWorld(task, 3, i, ModelError{});
    ASSERT_LE(std::abs(w.offset.x()), delta);
    ASSERT_EQ(w.offset.y(), 0);
    ASSERT_LE(std::abs(w.tilt), theta_u);
    ASSERT_GE(w.mu, task.friction.low);
    ASSERT_LE(w.mu, task.friction.high);
    ASSERT_LE(std::abs(w.mass_scale - 1), 0.05);
    ASSERT_LE(w.com_offset.norm(), 0.0005);
    ASSERT_EQ(w.com_offset.z(), 0);
    EXPECT_NEAR(w.X_NT.translation().x(), w.offset.x(), 0);
    sum_dx2 += w.offset.x() * w.offset.x();
    sum_tilt += w.tilt;
  }
  // Uniform on [−δ, δ]: E[x²] = δ²/3; the standard error of the mean of x² is about
  // δ²/(√(45) √N) ≈ 0.1 % of δ² here.
  EXPECT_NEAR(sum_dx2 / kN, delta * delta / 3, 0.01 * delta * delta);
  EXPECT_NEAR(sum_tilt / kN, 0, 0.02 * theta_u);
}

TEST(SampleWorld, SpatialOffsetsFillTheDiscAndTiltsTheCap) {
  const io::Task task = io::LoadTask(kSourceDir / "data/tasks/box_peg_in_hole.yaml");
  const double delta = task.uncertainty.position, theta_u = task.uncertainty.orientation;
  constexpr int kN = 20000;
  double sum_r2 = 0, sum_t2 = 0;
  for (int i = 0; i < kN; ++i) {
    const SampledWorld w = SampleWorld(task, 9, i, ModelError{});
    ASSERT_LE(w.offset.norm(), delta * (1 + 1e-15));
    ASSERT_LE(w.tilt, theta_u);
    ASSERT_LE(std::abs(w.yaw), theta_u);
    // The hole's axis is tilted by exactly w.tilt (the yaw turns about the axis itself).
    EXPECT_NEAR(std::acos(std::min(1.0, w.X_NT.linear()(2, 2))), w.tilt, 1e-7);
    sum_r2 += w.offset.squaredNorm();
    sum_t2 += w.tilt * w.tilt;
  }
  // Uniform over a disc of radius ρ: E[r²] = ρ²/2 (offset ρ = δ, tilt cap ρ = θ_u).
  EXPECT_NEAR(sum_r2 / kN, delta * delta / 2, 0.01 * delta * delta);
  EXPECT_NEAR(sum_t2 / kN, theta_u * theta_u / 2, 0.01 * theta_u * theta_u);
}

TEST(SampleWorld, SameSeedAndTrialSameWorld) {
  const io::Task task = io::LoadTask(kSourceDir / "data/tasks/cylinder_peg_in_hole.yaml");
  const SampledWorld a = SampleWorld(task, 5, 77, ModelError{});
  const SampledWorld b = SampleWorld(task, 5, 77, ModelError{});
  EXPECT_EQ(a.offset, b.offset);
  EXPECT_EQ(a.tilt, b.tilt);
  EXPECT_EQ(a.sensor_seed, b.sensor_seed);
  EXPECT_TRUE(a.X_NT.isApprox(b.X_NT, 0));
  EXPECT_NE(SampleWorld(task, 5, 78, ModelError{}).sensor_seed, a.sensor_seed);
  EXPECT_NE(SampleWorld(task, 6, 77, ModelError{}).sensor_seed, a.sensor_seed);
}

}  // namespace
}  // namespace finemotion::verify
