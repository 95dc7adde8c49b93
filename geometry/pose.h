#pragma once
// Poses as users write them, and as the contact code uses them (docs/notation.md).
// Planar tasks live in the x-y plane of the hole frame H and turn about z; a planar pose is
// embedded in 3D as a rotation about z, so one set of contact types serves both.

#include <Eigen/Geometry>

namespace finemotion::geometry {

// Planar pose of the peg frame P in H: position (x, y) in m, theta in rad counter-clockwise
// from H to P.
struct Pose2 {
  double x = 0;
  double y = 0;
  double theta = 0;
};

// Spatial pose of P in H: position in m, R = Rz(yaw) Ry(pitch) Rx(roll), angles in rad.
struct PoseRpy {
  double x = 0;
  double y = 0;
  double z = 0;
  double roll = 0;
  double pitch = 0;
  double yaw = 0;
};

// X_HP as an isometry. Demands finite values (the I/O layer rejects others first).
Eigen::Isometry3d ToIsometry(const Pose2& pose);
Eigen::Isometry3d ToIsometry(const PoseRpy& pose);

// The rotation about z and the translation in x-y of a planar isometry (inverse of the
// above for poses that are planar).
Pose2 ToPose2(const Eigen::Isometry3d& X);

}  // namespace finemotion::geometry
