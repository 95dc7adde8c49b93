#include "io/task.h"

#include "geometry/demand.h"

namespace finemotion::io {

std::string_view ToString(TaskKind kind) {
  // The names are the task file's `task:` values; the loader parses them back with these.
  switch (kind) {
    case TaskKind::kPegInHole: return "peg_in_hole";
    case TaskKind::kStacking: return "stacking";
  }
  FM_DEMAND(false, "unknown TaskKind");
}

std::span<const std::string_view> TaskRobotNames(int dimension) {
  // The arms are spatial (6 and 7 joints) and planar3r is planar: each fits one dimension.
  static constexpr std::string_view kPlanar[] = {"free", "planar3r"};
  static constexpr std::string_view kSpatial[] = {"free", "puma560", "arm7"};
  FM_DEMAND(dimension == 2 || dimension == 3, "a task's dimension is 2 or 3");
  if (dimension == 2) return kPlanar;
  return kSpatial;
}

}  // namespace finemotion::io
