// Two runs with the same inputs are bit-identical (DESIGN.md, reliability rules): the whole
// trajectory and every impulse, compared with memcmp.

#include <gtest/gtest.h>

#include <cstring>

#include "tests/physics/physics_scenarios.h"
#include "tests/support/sample_scale.h"

namespace finemotion::sim::physics {
namespace {

bool SameBits(const FreeBodyState& a, const FreeBodyState& b) {
  return std::memcmp(a.p_HP.data(), b.p_HP.data(), sizeof(double) * 3) == 0 &&
         std::memcmp(a.q_HP.coeffs().data(), b.q_HP.coeffs().data(), sizeof(double) * 4) == 0 &&
         std::memcmp(a.v_HCm_H.data(), b.v_HCm_H.data(), sizeof(double) * 3) == 0 &&
         std::memcmp(a.w_HP_H.data(), b.w_HP_H.data(), sizeof(double) * 3) == 0 &&
         std::memcmp(&a.time, &b.time, sizeof(double)) == 0;
}

bool SameBits(const ContactImpulse& a, const ContactImpulse& b) {
  return std::memcmp(&a.normal, &b.normal, sizeof(double)) == 0 &&
         std::memcmp(a.impulse_H.data(), b.impulse_H.data(), sizeof(double) * 3) == 0 &&
         std::memcmp(&a.slip_multiplier, &b.slip_multiplier, sizeof(double)) == 0;
}

TEST(Determinism, RepeatedRunsAreBitIdentical) {
  for (const Scenario& s :
       {Drop(2, test_support::Samples(600)), Drop(3, test_support::Samples(600)),
        TightCylinder(test_support::Samples(600)), TwoPointSlot(0.2, 5, 50)}) {
    const RunRecord a = RunScenario(s);
    const RunRecord b = RunScenario(s);
    ASSERT_EQ(a.states.size(), b.states.size());
    for (size_t i = 0; i < a.states.size(); ++i) {
      ASSERT_TRUE(SameBits(a.states[i], b.states[i])) << s.name << " state " << i;
    }
    ASSERT_EQ(a.impulses.size(), b.impulses.size());
    for (size_t i = 0; i < a.impulses.size(); ++i) {
      ASSERT_EQ(a.impulses[i].size(), b.impulses[i].size()) << s.name << " step " << i;
      for (size_t j = 0; j < a.impulses[i].size(); ++j) {
        ASSERT_TRUE(SameBits(a.impulses[i][j], b.impulses[i][j])) << s.name << " step " << i;
      }
    }
    // The runs moved: the comparison is not of two constant sequences.
    EXPECT_FALSE(SameBits(a.states.front(), a.states.back())) << s.name;
  }
}

}  // namespace
}  // namespace finemotion::sim::physics
