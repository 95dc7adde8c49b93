#include "geometry/pose.h"

#include <cmath>

#include "geometry/demand.h"

namespace finemotion::geometry {

Eigen::Isometry3d ToIsometry(const Pose2& pose) {
  FM_DEMAND(std::isfinite(pose.x) && std::isfinite(pose.y) && std::isfinite(pose.theta),
            "non-finite planar pose");
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::AngleAxisd(pose.theta, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  X.translation() = Eigen::Vector3d(pose.x, pose.y, 0.0);
  return X;
}

Eigen::Isometry3d ToIsometry(const PoseRpy& pose) {
  FM_DEMAND(std::isfinite(pose.x) && std::isfinite(pose.y) && std::isfinite(pose.z) &&
                std::isfinite(pose.roll) && std::isfinite(pose.pitch) && std::isfinite(pose.yaw),
            "non-finite spatial pose");
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = (Eigen::AngleAxisd(pose.yaw, Eigen::Vector3d::UnitZ()) *
                Eigen::AngleAxisd(pose.pitch, Eigen::Vector3d::UnitY()) *
                Eigen::AngleAxisd(pose.roll, Eigen::Vector3d::UnitX()))
                   .toRotationMatrix();
  X.translation() = Eigen::Vector3d(pose.x, pose.y, pose.z);
  return X;
}

Pose2 ToPose2(const Eigen::Isometry3d& X) {
  return Pose2{X.translation().x(), X.translation().y(),
               std::atan2(X.linear()(1, 0), X.linear()(0, 0))};
}

}  // namespace finemotion::geometry
