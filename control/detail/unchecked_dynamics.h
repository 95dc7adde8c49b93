#pragma once
// The real-time entry points of control/robot_dynamics.h and control/operational_space.h
// without the checks of q and q̇, for a caller that has checked them itself
// (HybridController::Step checks their sizes and finiteness once, before anything else): the
// same results as CalcForwardKinematics, CalcJointSpaceModel, CalcPointKinematics and
// CalcOperationalSpaceModel (model overload), which are these after CheckVector on q and q̇.
// Everything else is still checked (the free body's unit quaternion, the frame, the point, that the
// Data belongs to the model).

#include <Eigen/Core>

#include "control/operational_space.h"
#include "control/robot_dynamics.h"
#include "control/robot_model.h"

namespace finemotion::control::detail {

// q has model.nq finite values.
void ForwardKinematicsUnchecked(const RobotModel& model, const Eigen::Ref<const Eigen::VectorXd>& q,
                                RobotData& data);

// q has model.nq finite values, v model.nv.
void JointSpaceModelUnchecked(const RobotModel& model, const Eigen::Ref<const Eigen::VectorXd>& q,
                              const Eigen::Ref<const Eigen::VectorXd>& v, RobotData& data);

// v has model.nv finite values.
void PointKinematicsUnchecked(const RobotModel& model, const RobotData& data, int frame,
                              const Eigen::Vector3d& p_LP,
                              const Eigen::Ref<const Eigen::VectorXd>& v, Jacobian& J,
                              Vector6& jdot_v, Eigen::Vector3d& p_WP);

// v has model.nv finite values.
void OperationalSpaceModelUnchecked(const RobotModel& model, const RobotData& data, int frame,
                                    const Eigen::Vector3d& p_LP,
                                    const Eigen::Ref<const Eigen::VectorXd>& v,
                                    const OperationalSpaceOptions& options,
                                    OperationalSpaceModel& os);

}  // namespace finemotion::control::detail
