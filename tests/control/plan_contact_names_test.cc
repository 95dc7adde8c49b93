// control/plan.h keeps its own copy of contact::ContactState's names (control/ may not include
// contact/); this test, the only place the two meet, keeps them equal.

#include <gtest/gtest.h>

#include <string_view>

#include "contact/contact_state.h"
#include "control/plan.h"

namespace finemotion::control {
namespace {

TEST(PlanContactNames, EqualContactStateNames) {
  using contact::ContactState;
  constexpr ContactState kStates[] = {ContactState::kNone,     ContactState::kOnePoint,
                                      ContactState::kTwoPoint, ContactState::kThreePoint,
                                      ContactState::kLine,     ContactState::kFace};
  const auto names = ContactStateNames();
  ASSERT_EQ(names.size(), std::size(kStates));
  for (size_t i = 0; i < names.size(); ++i) {
    EXPECT_EQ(names[i], contact::ToString(kStates[i]));
  }
  // The last enumerator is kFace: a state added after it must be added to both lists.
  EXPECT_EQ(static_cast<size_t>(ContactState::kFace) + 1, names.size());
}

}  // namespace
}  // namespace finemotion::control
