#pragma once
// Counter-based random numbers for campaigns: the k-th number of trial t's stream under the
// campaign seed s is a pure function of (s, t, k). A trial's world therefore depends on its
// index alone, not on which thread, shard or MPI rank runs it, nor on how many trials ran
// before it: the property that makes a report identical for any split (DESIGN.md).
//
// The generator is SplitMix64 (Steele, Lea & Flood 2014, the generator of Java's
// SplittableRandom): the state after k steps is key + k γ with γ the odd golden-ratio
// constant, and each output is the state through a bijective 64-bit finaliser, so the k-th
// output needs no earlier one. The key mixes the seed and the trial index through the same
// finaliser. SplitMix64 passes BigCrush; it is not for cryptography.

#include <cstdint>

namespace finemotion::verify {

// SplitMix64's finaliser: a bijection of 64-bit words with full avalanche.
std::uint64_t Mix64(std::uint64_t x);

class TrialStream {
 public:
  TrialStream(std::uint64_t seed, std::uint64_t trial);
  std::uint64_t NextBits();                 // the next 64 random bits
  double Uniform();                         // in [0, 1), 53 random bits
  double Uniform(double low, double high);  // in [low, high); low when low == high

 private:
  std::uint64_t key_;
  std::uint64_t counter_ = 0;
};

}  // namespace finemotion::verify
