#pragma once
// Exit codes of the finemotion command (DESIGN.md "The command line").

namespace finemotion::cli {

inline constexpr int kExitOk = 0;          // success
inline constexpr int kExitInfeasible = 1;  // strategy infeasible / verification below target
inline constexpr int kExitBadInput = 2;    // bad input or usage, with a one-line reason
inline constexpr int kExitInternal = 3;    // internal error (a bug: please report it)

}  // namespace finemotion::cli
