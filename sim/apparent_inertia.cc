#include "sim/apparent_inertia.h"

#include <Eigen/Cholesky>
#include <stdexcept>
#include <vector>

#include "control/robot_dynamics.h"
#include "sim/arm_plant.h"
#include "sim/free_body.h"

namespace finemotion::sim {
namespace {

using Matrix6d = Eigen::Matrix<double, 6, 6>;

// J0 A⁻¹ J0ᵀ with a pivot below this share of its largest diagonal entry is singular (the rule
// of `finemotion robot`, docs/control.md).
constexpr double kSingularTolerance = 1e-12;

Eigen::Matrix3d Skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d s;
  s << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return s;
}

// The task rows of a twist (v_P, ω): all six, or (vx, vy, ωz) for a planar task.
std::vector<int> TaskRows(int dimension) {
  return dimension == 2 ? std::vector<int>{0, 1, 5} : std::vector<int>{0, 1, 2, 3, 4, 5};
}

// The diagonal of Λ over the task rows into (mass, rotational) by axis.
void FromLambda(const Eigen::MatrixXd& lambda, const std::vector<int>& rows, Eigen::Vector3d& mass,
                Eigen::Vector3d& rotational) {
  for (int k = 0; k < static_cast<int>(rows.size()); ++k) {
    (rows[k] < 3 ? mass : rotational)(rows[k] % 3) = lambda(k, k);
  }
}

}  // namespace

ApparentInertia ApparentInertiaAtPeg(const ArmMount& mount, const io::Task& task) {
  const RigidBodyParams peg = MakePegBody(task.peg, task.dimension);
  const control::RobotModel model = MountPeg(mount.robot, mount.X_NB, mount.X_EP, peg);
  control::RobotData data = control::MakeData(model);
  const control::VectorX v = control::VectorX::Zero(model.nv);
  control::CalcJointSpaceModel(model, mount.q_seed, v, data);
  control::Jacobian J(6, model.nv);
  control::CalcJacobian(model, data, model.tip_frame, Eigen::Vector3d::Zero(), J);
  const Eigen::Isometry3d X_NP = control::CalcLinkPose(model, data, model.tip_frame);

  const std::vector<int> rows = TaskRows(task.dimension);
  const int m = static_cast<int>(rows.size());
  ApparentInertia out;

  // The arm: Λ0 = (J0 A⁻¹ J0ᵀ)⁻¹ on the task rows, both factors checked.
  const Eigen::MatrixXd A = data.mass_matrix;
  const Eigen::LLT<Eigen::MatrixXd> llt(A);
  Eigen::MatrixXd J_task(m, model.nv);
  for (int k = 0; k < m; ++k) J_task.row(k) = J.row(rows[k]);
  const Eigen::MatrixXd arm_inv = J_task * llt.solve(J_task.transpose());
  const Eigen::LDLT<Eigen::MatrixXd> task_ldlt(arm_inv);
  const double scale = arm_inv.diagonal().maxCoeff();
  if (llt.info() != Eigen::Success || task_ldlt.info() != Eigen::Success ||
      !(task_ldlt.vectorD().minCoeff() > kSingularTolerance * scale)) {
    throw std::invalid_argument("the task-space inertia of " + model.name +
                                " does not exist at its ready posture (a singular posture)");
  }
  FromLambda(task_ldlt.solve(Eigen::MatrixXd::Identity(m, m)), rows, out.arm_mass,
             out.arm_rotational);

  // The peg alone, in the same pose: its spatial inertia at P in N's axes, in the coordinates
  // (v_P, ω) of J0's rows. With c the centre of mass relative to P, the kinetic energy
  // ½ m |v_P + ω × c|² + ½ ωᵀ I_c ω gives [[m 1, −m [c]×], [m [c]×, I_c − m [c]×[c]×]].
  const Eigen::Matrix3d& R = X_NP.linear();
  const Eigen::Vector3d c = R * peg.p_PCm;
  const Eigen::Matrix3d I_c = R * peg.inertia_P.asDiagonal() * R.transpose();
  const Eigen::Matrix3d C = Skew(c);
  Matrix6d M;
  M.topLeftCorner<3, 3>() = peg.mass * Eigen::Matrix3d::Identity();
  M.topRightCorner<3, 3>() = -peg.mass * C;
  M.bottomLeftCorner<3, 3>() = peg.mass * C;
  M.bottomRightCorner<3, 3>() = I_c - peg.mass * C * C;
  Eigen::MatrixXd M_task(m, m);
  for (int i = 0; i < m; ++i) {
    for (int j = 0; j < m; ++j) M_task(i, j) = M(rows[i], rows[j]);
  }
  FromLambda(M_task, rows, out.peg_mass, out.peg_rotational);
  return out;
}

}  // namespace finemotion::sim
