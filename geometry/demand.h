#pragma once
// FM_DEMAND: an always-on invariant check. It lives in the lowest layer (geometry) so that
// every module can use it. A failed demand is a bug in finemotion, never bad user input:
// user input is rejected with std::invalid_argument before it reaches an invariant.

#include <source_location>
#include <string_view>

namespace finemotion::geometry::internal {
[[noreturn]] void DemandFailed(std::string_view condition, std::string_view message,
                               std::source_location where);
}  // namespace finemotion::geometry::internal

#define FM_DEMAND(condition, message)                                                  \
  do {                                                                                 \
    if (!(condition)) [[unlikely]] {                                                   \
      ::finemotion::geometry::internal::DemandFailed(#condition, message,              \
                                                     std::source_location::current()); \
    }                                                                                  \
  } while (false)
