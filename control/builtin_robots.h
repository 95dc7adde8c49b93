#pragma once
// Internal: the DH robot files of data/robots/, compiled into the library at configure time
// (control/builtin_robots.cc.in), so that a built-in name needs no data folder at run time.

#include <string_view>

namespace finemotion::control::detail {

struct BuiltInRobotFile {
  std::string_view name;
  std::string_view yaml;
};

// planar3r, puma560, arm7.
extern const BuiltInRobotFile kBuiltInRobotFiles[3];

}  // namespace finemotion::control::detail
