#include "verify/random_stream.h"

namespace finemotion::verify {
namespace {

constexpr std::uint64_t kGamma = 0x9e3779b97f4a7c15ull;  // 2^64 / golden ratio, odd

}  // namespace

std::uint64_t Mix64(std::uint64_t x) {
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ull;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebull;
  return x ^ (x >> 31);
}

// The trial index goes through the finaliser before it meets the seed, so that neighbouring
// (seed, trial) pairs land on unrelated keys.
TrialStream::TrialStream(std::uint64_t seed, std::uint64_t trial)
    : key_(Mix64(seed ^ Mix64(trial + kGamma))) {}

std::uint64_t TrialStream::NextBits() { return Mix64(key_ + ++counter_ * kGamma); }

double TrialStream::Uniform() { return static_cast<double>(NextBits() >> 11) * 0x1.0p-53; }

double TrialStream::Uniform(double low, double high) {
  return low == high ? low : low + (high - low) * Uniform();
}

}  // namespace finemotion::verify
