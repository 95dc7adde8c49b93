#pragma once
// The plane a peg-in-hole strategy tilts and pivots in, embedded in the task's W. Planar
// tasks use W's x-y plane; spatial ones the x-z plane, the diametral section of a cylinder
// (or a box) tilted about y, where the planar analysis is exact (planner/whitney.h).
//
// In section coordinates (a across, h up the hole) a turn by +θ tilts the peg's axis toward
// −a, as a counter-clockwise turn does in the planar analysis (planner/entry_analysis.h,
// planner/two_point_margin.h): the turn axis is +z in 2D and −y in 3D.

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "io/task.h"

namespace finemotion::planner {

struct Section {
  int dimension = 2;
  Eigen::Vector3d across = Eigen::Vector3d::UnitX();
  Eigen::Vector3d up = Eigen::Vector3d::UnitY();
  Eigen::Vector3d turn = Eigen::Vector3d::UnitZ();  // across × up

  Eigen::Vector3d Point(double a, double h) const { return a * across + h * up; }
  Eigen::Vector3d Direction(const Eigen::Vector2d& ah) const { return Point(ah.x(), ah.y()); }
  Eigen::Matrix3d Tilt(double theta) const {
    return Eigen::AngleAxisd(theta, turn).toRotationMatrix();
  }
  // A peg-frame point given in section coordinates (peg x along its bottom edge in the
  // section, peg y along its axis): the same vector in L, whose axes coincide with W's at
  // zero tilt.
  Eigen::Vector3d PegPoint(const Eigen::Vector2d& ah) const { return Direction(ah); }
  // Selections over W's x, y, z (1: position control, 0: force or moment control): the
  // translation along `across`, along `up` and out of the section (z in 2D, y in 3D).
  Eigen::Vector3d SigmaF(int across_position, int up_position, int out_position) const;
  // The rotation about `turn`, about the other in-plane axis of a spatial task (x; a planar
  // task has none: out-of-plane rotations are position-controlled), and about the hole axis.
  Eigen::Vector3d SigmaTau(int turn_position, int other_position, int axis_position) const;
};

Section SectionOf(const io::Task& task);

}  // namespace finemotion::planner
