// The counter-based stream: SplitMix64's known answers (Vigna's reference splitmix64.c from
// state 0), reproducibility by (seed, trial) alone, independence of neighbouring trials, and
// uniformity by a chi-square test with a fixed seed (so it cannot flake).

#include "verify/random_stream.h"

#include <gtest/gtest.h>

#include <array>
#include <set>

namespace finemotion::verify {
namespace {

TEST(Mix64, MatchesTheReferenceSplitMix64) {
  // splitmix64.c with x = 0: next() adds γ, then mixes. Its first three outputs.
  constexpr std::uint64_t kGamma = 0x9e3779b97f4a7c15ull;
  EXPECT_EQ(Mix64(1 * kGamma), 0xe220a8397b1dcdafull);
  EXPECT_EQ(Mix64(2 * kGamma), 0x6e789e6aa1b965f4ull);
  EXPECT_EQ(Mix64(3 * kGamma), 0x06c45d188009454full);
}

TEST(TrialStream, DependsOnSeedAndTrialOnly) {
  TrialStream a(42, 7), b(42, 7);
  std::array<std::uint64_t, 5> first{};
  for (auto& x : first) x = a.NextBits();
  // Another stream used in between changes nothing (no shared state).
  TrialStream other(42, 8);
  for (int i = 0; i < 100; ++i) other.NextBits();
  for (std::uint64_t x : first) EXPECT_EQ(b.NextBits(), x);
  // Neighbouring trials and seeds start apart.
  std::set<std::uint64_t> starts;
  for (std::uint64_t seed : {1u, 2u}) {
    for (std::uint64_t trial = 0; trial < 1000; ++trial)
      starts.insert(TrialStream(seed, trial).NextBits());
  }
  EXPECT_EQ(starts.size(), 2000u);
}

TEST(TrialStream, UniformPassesChiSquare) {
  constexpr int kBins = 20, kDraws = 200000;
  std::array<int, kBins> count{};
  for (int trial = 0; trial < kDraws / 100; ++trial) {
    TrialStream s(5, trial);
    for (int k = 0; k < 100; ++k) {
      const double u = s.Uniform();
      ASSERT_GE(u, 0);
      ASSERT_LT(u, 1);
      ++count[static_cast<int>(u * kBins)];
    }
  }
  const double expected = static_cast<double>(kDraws) / kBins;
  double chi2 = 0;
  for (int c : count) chi2 += (c - expected) * (c - expected) / expected;
  // 19 degrees of freedom: the 0.999 quantile is 43.8.
  EXPECT_LT(chi2, 43.8);
  EXPECT_EQ(TrialStream(1, 1).Uniform(3.0, 3.0), 3.0);
}

}  // namespace
}  // namespace finemotion::verify
