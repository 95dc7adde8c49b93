#include "planner/section.h"

namespace finemotion::planner {

Section SectionOf(const io::Task& task) {
  Section s;
  s.dimension = task.dimension;
  if (task.dimension == 3) {
    s.up = Eigen::Vector3d::UnitZ();
    s.turn = -Eigen::Vector3d::UnitY();  // x × z = −y
  }
  return s;
}

Eigen::Vector3d Section::SigmaF(int across_position, int up_position, int out_position) const {
  if (dimension == 2) return Eigen::Vector3d(across_position, up_position, out_position);
  return Eigen::Vector3d(across_position, out_position, up_position);
}

Eigen::Vector3d Section::SigmaTau(int turn_position, int other_position, int axis_position) const {
  // 2D: x and y are out-of-plane rotations (held), z is the turn. 3D: x the other in-plane
  // axis, y the turn, z the hole axis.
  if (dimension == 2) return Eigen::Vector3d(1, 1, turn_position);
  return Eigen::Vector3d(other_position, turn_position, axis_position);
}

}  // namespace finemotion::planner
