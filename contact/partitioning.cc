#include "contact/partitioning.h"

#include <Eigen/Geometry>
#include <cmath>

#include "geometry/demand.h"

namespace finemotion::contact {

std::string_view ToString(PartitionStatus status) {
  switch (status) {
    case PartitionStatus::kDefined: return "defined";
    case PartitionStatus::kZeroForce: return "zero_force";
    case PartitionStatus::kForceParallelToAxis: return "force_parallel_to_axis";
  }
  FM_DEMAND(false, "unknown PartitionStatus");
}

PartitionResult CalcPartition(const Eigen::Vector3d& f_R, const Eigen::Vector3d& p_HR,
                              const Eigen::Vector3d& m_R, const Eigen::Vector3d& axis,
                              const Eigen::Vector3d& p_HO, const Eigen::Vector3d& m_D,
                              double force_tol) {
  FM_DEMAND(f_R.allFinite() && p_HR.allFinite() && m_R.allFinite() && axis.allFinite() &&
                p_HO.allFinite() && m_D.allFinite(),
            "non-finite partitioning input");
  FM_DEMAND(axis.norm() > 0, "the moment axis must not be zero");
  const Eigen::Vector3d a = axis.normalized();
  PartitionResult result;
  result.point = p_HR;
  result.reaction_moment = (p_HR - p_HO).cross(f_R).dot(a);
  result.net_moment = (m_D + m_R).dot(a) + result.reaction_moment;
  const Eigen::Vector3d a_cross_f = a.cross(f_R);
  if (f_R.norm() <= force_tol) {
    result.status = PartitionStatus::kZeroForce;
    return result;
  }
  if (a_cross_f.norm() <= force_tol) {
    result.status = PartitionStatus::kForceParallelToAxis;
    return result;
  }
  result.normal = a_cross_f.normalized();
  result.side = (result.reaction_moment > 0) - (result.reaction_moment < 0);
  return result;
}

}  // namespace finemotion::contact
