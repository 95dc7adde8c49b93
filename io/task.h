#pragma once
// The Task: what the user's task file says, validated, in SI units. It is the single source
// of truth about the world (geometry, friction, uncertainty). Later sections (robot,
// controller, limits, success) are added as further members.

#include <optional>
#include <string>

#include "geometry/parts.h"

namespace finemotion::io {

enum class TaskKind { kPegInHole, kStacking };

// Coulomb friction coefficient, a value (low == high) or a range [low, high].
struct Friction {
  double low = 0;
  double high = 0;
  bool IsRange() const { return low != high; }
};

struct Uncertainty {
  // m: bound on the lateral position error of the peg relative to the hole, |dx| in 2D,
  // the length of (dx, dy) in 3D.
  double position = 0;
  // rad: bound on the angle between the peg axis and the hole axis (in 3D, any direction;
  // for a box peg it also bounds the rotation about the axis).
  double orientation = 0;
};

struct Task {
  std::string source;  // file it was read from, for messages and reports
  TaskKind kind = TaskKind::kPegInHole;
  int dimension = 2;  // 2 (planar, x-y) or 3
  geometry::Peg peg;
  std::optional<geometry::Hole> hole;   // set iff kind == kPegInHole
  std::optional<geometry::Plate> base;  // set iff kind == kStacking
  Friction friction;
  Uncertainty uncertainty;
};

std::string_view ToString(TaskKind kind);

}  // namespace finemotion::io
