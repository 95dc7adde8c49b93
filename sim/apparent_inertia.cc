#include "sim/apparent_inertia.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include "control/operational_space.h"
#include "control/robot_dynamics.h"
#include "sim/arm_plant.h"
#include "sim/free_body.h"
#include "sim/free_body_plant.h"

namespace finemotion::sim {
namespace {

// The diagonal of Λ0 at the origin of `model`'s tip frame, at rest in configuration q, from
// the controller's own operational-space model: six task rows (v, ω), or (vx, vy, ωz) for a
// planar model. Throws std::invalid_argument unless Λ0 exists there (kOk).
void LambdaDiagonalAtTip(const control::RobotModel& model,
                         const Eigen::Ref<const Eigen::VectorXd>& q, Eigen::Vector3d& mass,
                         Eigen::Vector3d& rotational) {
  control::RobotData data = control::MakeData(model);
  const control::VectorX v = control::VectorX::Zero(model.nv);
  control::CalcJointSpaceModel(model, q, v, data);
  control::OperationalSpaceModel os = control::MakeOperationalSpaceModel(model);
  control::CalcOperationalSpaceModel(model, data, model.tip_frame, Eigen::Vector3d::Zero(), v,
                                     control::OperationalSpaceOptions(), os);
  if (os.status != control::OperationalSpaceStatus::kOk) {
    throw std::invalid_argument("the task-space inertia of " + model.name +
                                " does not exist at its ready posture (a singular posture)");
  }
  if (os.dim == 6) {
    mass = os.lambda.diagonal().head<3>();
    rotational = os.lambda.diagonal().tail<3>();
  } else {
    mass << os.lambda(0, 0), os.lambda(1, 1), 0;
    rotational << 0, 0, os.lambda(2, 2);
  }
}

}  // namespace

ApparentInertia ApparentInertiaAtPeg(const ArmMount& mount, const io::Task& task) {
  const RigidBodyParams peg = MakePegBody(task.peg, task.dimension);
  const control::RobotModel arm = MountPeg(mount.robot, mount.X_NB, mount.X_EP, peg);
  ApparentInertia out;
  LambdaDiagonalAtTip(arm, mount.q_seed, out.arm_mass, out.arm_rotational);

  // The peg alone in the same pose: the free object the controller models for a free task
  // (MakeFreeBodyModel), whose Λ0 at P is the peg's spatial inertia there.
  control::RobotData data = control::MakeData(arm);
  control::CalcForwardKinematics(arm, mount.q_seed, data);
  const Eigen::Isometry3d X_NP = control::CalcLinkPose(arm, data, arm.tip_frame);
  const control::RobotModel free = MakeFreeBodyModel(peg);
  Eigen::VectorXd q(free.nq);
  if (task.dimension == 2) {
    q << X_NP.translation().x(), X_NP.translation().y(),
        std::atan2(X_NP.linear()(1, 0), X_NP.linear()(0, 0));
  } else {
    const Eigen::Quaterniond r(X_NP.linear());
    q << X_NP.translation(), r.w(), r.x(), r.y(), r.z();
  }
  LambdaDiagonalAtTip(free, q, out.peg_mass, out.peg_rotational);
  return out;
}

}  // namespace finemotion::sim
