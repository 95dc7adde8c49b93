// The partitioning plane of eq. 20: the moment sign flips across it, it holds the line of
// action and is parallel to the axis, and the degenerate cases are reported as such.

#include "contact/partitioning.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <random>

namespace finemotion::contact {
namespace {

const Eigen::Vector3d kZero = Eigen::Vector3d::Zero();

TEST(Partition, SignFlipsAcrossThePlane) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int trial = 0; trial < 1000; ++trial) {
    const Eigen::Vector3d f(u(rng), u(rng), u(rng)), R(u(rng), u(rng), u(rng)),
        a(u(rng), u(rng), u(rng)), O(u(rng), u(rng), u(rng));
    const PartitionResult p = CalcPartition(f, R, kZero, a, O, kZero);
    ASSERT_EQ(p.status, PartitionStatus::kDefined);
    // The plane contains the line of action and is parallel to the axis.
    EXPECT_NEAR(p.normal.dot(f), 0, 1e-12);
    EXPECT_NEAR(p.normal.dot(a), 0, 1e-12);
    // The side of O decides the sign; its mirror image across the plane gets the opposite.
    const double s = p.normal.dot(O - R);
    EXPECT_EQ(p.side, (s > 0) - (s < 0));
    const Eigen::Vector3d mirror = O - 2 * s * p.normal;
    const PartitionResult q = CalcPartition(f, R, kZero, a, mirror, kZero);
    EXPECT_NEAR(q.reaction_moment, -p.reaction_moment, 1e-12);
    // The moment is the physical one, (R - O) x f about a.
    EXPECT_NEAR(p.reaction_moment, (R - O).cross(f).dot(a.normalized()), 1e-12);
  }
}

TEST(Partition, DesiredMomentShiftsTheNetMoment) {
  const PartitionResult p =
      CalcPartition({1, 0, 0}, {0, 0, 0}, kZero, {0, 0, 1}, {0, 1, 0}, {0, 0, 0.25});
  // (R - O) x f = (0, -1, 0) x (1, 0, 0) = (0, 0, 1): a push to the right below O turns
  // the part counter-clockwise about O.
  EXPECT_DOUBLE_EQ(p.reaction_moment, 1.0);
  EXPECT_DOUBLE_EQ(p.net_moment, p.reaction_moment + 0.25);
}

TEST(Partition, DegenerateCases) {
  EXPECT_EQ(CalcPartition(kZero, {1, 0, 0}, kZero, {0, 0, 1}, kZero, kZero).status,
            PartitionStatus::kZeroForce);
  EXPECT_EQ(CalcPartition({0, 0, 2}, {1, 0, 0}, kZero, {0, 0, 1}, kZero, kZero).status,
            PartitionStatus::kForceParallelToAxis);
  const PartitionResult p = CalcPartition(kZero, {1, 0, 0}, {0, 0, 0.5}, {0, 0, 1}, kZero, kZero);
  EXPECT_EQ(p.side, 0);
  EXPECT_DOUBLE_EQ(p.net_moment, 0.5);
  EXPECT_TRUE(p.normal.allFinite());
}

}  // namespace
}  // namespace finemotion::contact
