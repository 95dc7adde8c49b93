// Contact-state classification from hand-made contact sets.

#include "contact/contact_state.h"

#include <gtest/gtest.h>

namespace finemotion::contact {
namespace {

ContactPoint At(double x, double y, double z, const Eigen::Vector3d& n) {
  ContactPoint c;
  c.p_HC = Eigen::Vector3d(x, y, z);
  c.nhat_H = n;
  return c;
}

const Eigen::Vector3d kUp = Eigen::Vector3d::UnitZ();
const Eigen::Vector3d kLeft = -Eigen::Vector3d::UnitX();

TEST(ContactState, CountsDistinctPoints) {
  EXPECT_EQ(ClassifyContacts({}, 3).state, ContactState::kNone);
  EXPECT_EQ(ClassifyContacts({At(0, 0, 0, kUp)}, 3).state, ContactState::kOnePoint);
  // A corner in a corner, reported against two surfaces: one point.
  EXPECT_EQ(ClassifyContacts({At(0, 0, 0, kUp), At(0, 0, 0, kLeft)}, 3).state,
            ContactState::kOnePoint);
  EXPECT_EQ(ClassifyContacts({At(0, 0, 0, kUp), At(0.01, 0, -0.005, kLeft)}, 3).state,
            ContactState::kTwoPoint);
  const auto three = ClassifyContacts(
      {At(0, 0, 0, kUp), At(0.01, 0, -0.005, kLeft), At(-0.01, 0, -0.005, -kLeft)}, 3);
  EXPECT_EQ(three.state, ContactState::kThreePoint);
  EXPECT_EQ(three.points, 3);
}

TEST(ContactState, FlushContactsAreLinesAndFaces) {
  // Two points pushing the same way, in one plane across the normal: a line.
  EXPECT_EQ(ClassifyContacts({At(0, 0, 0, kUp), At(0.01, 0, 0, kUp)}, 2).state,
            ContactState::kLine);
  EXPECT_EQ(ClassifyContacts({At(0, 0, 0, kUp), At(0.01, 0, 0, kUp), At(0.02, 0, 0, kUp)}, 3).state,
            ContactState::kLine);
  EXPECT_EQ(ClassifyContacts({At(0, 0, 0, kUp), At(0.01, 0, 0, kUp), At(0, 0.01, 0, kUp)}, 3).state,
            ContactState::kFace);
  // Same normal but at different heights: not flush, two points.
  EXPECT_EQ(ClassifyContacts({At(0, 0, 0, kUp), At(0.01, 0, 0.001, kUp)}, 3).state,
            ContactState::kTwoPoint);
}

}  // namespace
}  // namespace finemotion::contact
