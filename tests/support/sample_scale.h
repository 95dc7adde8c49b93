#pragma once
// Statistical tests (brute-force comparisons, random property tests) run on a tenth of their
// samples in the sanitizer build: there they look for memory errors and undefined
// behaviour, which a tenth of the cases exercises as well, at ten times the cost per case.
// The Release run checks the full counts the acceptance criteria name.

#include <algorithm>

namespace finemotion::test_support {

#if defined(FINEMOTION_SANITIZED_BUILD)
inline constexpr int kSampleDivisor = 10;
#else
inline constexpr int kSampleDivisor = 1;
#endif

// n samples in a Release build, n / 10 (at least 1) in the sanitizer build.
constexpr int Samples(int n) { return std::max(1, n / kSampleDivisor); }

}  // namespace finemotion::test_support
