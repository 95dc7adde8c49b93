#pragma once
// The partitioning plane of the paper's §3 (eq. 20, Fig. 1): with a single reaction force
// f_R at R and moment control about the axis a through O, the plane through the line of
// action of f_R parallel to a separates the reference points O that get a positive moment
// about a from those that get a negative one.
//
// Sign: the moment of f_R about O is (R - O) x f_R. Eq. 20 as printed carries
// -r_OR x f_R with r_OR from O to R; we use the physical sign, which is also the one the
// zone definitions of PHYSICS.md §6 use (e x (O - P) > 0 for a counter-clockwise moment).
// docs/contact.md records this.

#include <Eigen/Core>
#include <string_view>

namespace finemotion::contact {

enum class PartitionStatus {
  kDefined,
  kZeroForce,            // f_R = 0: every O gets the same moment m_R . a + m_D . a
  kForceParallelToAxis,  // f_R parallel to a: f_R has no moment about a from any O
};
std::string_view ToString(PartitionStatus status);

struct PartitionResult {
  PartitionStatus status = PartitionStatus::kDefined;
  // The plane {X : normal . (X - point) = 0}; normal = (a x f_R)/|a x f_R|, so O on its
  // positive side gets a positive moment from f_R. Meaningful only when kDefined.
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();
  Eigen::Vector3d point = Eigen::Vector3d::Zero();  // R
  // N m, about the axis a through O: (m_D + m_R + (R - O) x f_R) . a
  double net_moment = 0;
  double reaction_moment = 0;  // N m, ((R - O) x f_R) . a alone
  int side = 0;  // sign of reaction_moment: +1, -1, or 0 (O on the plane, or degenerate)
};

// Demands finite inputs and a non-zero axis (normalised here). Forces below `force_tol`
// (N) count as zero; |a x f| below force_tol counts as parallel.
PartitionResult CalcPartition(const Eigen::Vector3d& f_R, const Eigen::Vector3d& p_HR,
                              const Eigen::Vector3d& m_R, const Eigen::Vector3d& axis,
                              const Eigen::Vector3d& p_HO, const Eigen::Vector3d& m_D,
                              double force_tol = 1e-12);

}  // namespace finemotion::contact
