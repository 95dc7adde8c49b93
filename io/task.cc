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

}  // namespace finemotion::io
