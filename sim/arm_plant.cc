#include "sim/arm_plant.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "contact/contact_state.h"
#include "sim/free_body_plant.h"

namespace finemotion::sim {
namespace {

// The IK stops when the pose error is below these: far below the clearances that matter.
constexpr double kIkPositionTol = 1e-9;  // m
constexpr double kIkRotationTol = 1e-9;  // rad
constexpr int kIkIterations = 200;
// Damping of the least-squares step (m², rad²): small enough not to slow convergence near the
// solution, large enough to pass a singular configuration on the way.
constexpr double kIkDamping = 1e-6;

// The rotation vector of R (the log map).
Eigen::Vector3d RotationVector(const Eigen::Matrix3d& R) {
  const Eigen::AngleAxisd aa(R);
  return aa.angle() * aa.axis();
}

}  // namespace

control::RobotModel MountPeg(const control::RobotModel& robot, const Eigen::Isometry3d& X_NB,
                             const Eigen::Isometry3d& X_EP, const RigidBodyParams& peg) {
  if (robot.kind != control::RobotKind::kTree) {
    throw std::invalid_argument("MountPeg: " + robot.name + " is not an arm (a joint tree)");
  }
  control::RobotModel model = robot;
  // Joints and frames given in the robot's world now hang from N through X_NB.
  for (control::Body& body : model.bodies) {
    if (body.parent >= 0) continue;
    body.p_PJ = X_NB * body.p_PJ;
    body.R_PJ = X_NB.linear() * body.R_PJ;
  }
  for (control::LinkFrame& frame : model.frames) {
    if (frame.body >= 0) continue;
    frame.p_BL = X_NB * frame.p_BL;
    frame.R_BL = X_NB.linear() * frame.R_BL;
  }
  control::MassProperties mass;
  mass.mass = peg.mass;
  mass.com = peg.p_PCm;
  mass.inertia_com = peg.inertia_P.asDiagonal();
  control::AddFixedLink(model, "peg", robot.tip_frame, X_EP, mass);
  const Eigen::Vector3d gravity_N = X_NB.linear() * robot.gravity_W;
  control::FinishModel(model, &gravity_N);
  model.name = robot.name + "+peg";
  return model;
}

control::VectorX SolvePegPose(const control::RobotModel& model, const Eigen::Isometry3d& X_NP,
                              const control::VectorX& q_seed) {
  control::RobotData data = control::MakeData(model);
  Eigen::VectorXd q = q_seed;
  control::Jacobian J;
  for (int it = 0; it < kIkIterations; ++it) {
    control::CalcForwardKinematics(model, q, data);
    const Eigen::Isometry3d X = control::CalcLinkPose(model, data, model.tip_frame);
    control::Vector6 error;
    error << X_NP.translation() - X.translation(),
        RotationVector(X_NP.linear() * X.linear().transpose());
    if (error.head<3>().norm() < kIkPositionTol && error.tail<3>().norm() < kIkRotationTol) {
      return q;
    }
    control::CalcJacobian(model, data, model.tip_frame, Eigen::Vector3d::Zero(), J);
    const Eigen::MatrixXd Jd = J;
    const Eigen::MatrixXd JJt = Jd * Jd.transpose() + kIkDamping * Eigen::MatrixXd::Identity(6, 6);
    q += Jd.transpose() * JJt.ldlt().solve(Eigen::VectorXd(error));
  }
  throw std::invalid_argument("SolvePegPose: " + model.name +
                              " cannot reach the peg pose (no convergence)");
}

control::Vector6 PegTwist(const control::RobotModel& model,
                          const Eigen::Ref<const Eigen::VectorXd>& q,
                          const Eigen::Ref<const Eigen::VectorXd>& v, control::RobotData& data) {
  control::CalcForwardKinematics(model, q, data);
  control::Jacobian J;
  control::CalcJacobian(model, data, model.tip_frame, Eigen::Vector3d::Zero(), J);
  return J * v;
}

ArmPlant::ArmPlant(control::RobotModel model, std::shared_ptr<const contact::ContactModel> contacts,
                   const Eigen::Isometry3d& X_NT, double bounding_radius,
                   const Eigen::Ref<const Eigen::VectorXd>& q0, const ArmPlantOptions& options,
                   std::uint64_t seed)
    : model_(std::move(model)),
      data_(control::MakeData(model_)),
      contacts_(std::move(contacts)),
      X_NT_(X_NT),
      bounding_radius_(bounding_radius),
      options_(options),
      sensor_(options.sensor, seed),
      peg_frame_(model_.tip_frame) {
  if (contacts_ == nullptr) throw std::invalid_argument("ArmPlant: no contact model");
  if (q0.size() != model_.nq) {
    throw std::invalid_argument("ArmPlant: q0 has " + std::to_string(q0.size()) + " values; " +
                                model_.name + " needs " + std::to_string(model_.nq));
  }
  if (!(options_.sim_step > 0 && std::isfinite(options_.sim_step))) {
    throw std::invalid_argument("ArmPlant: sim_step must be positive and finite");
  }
  if (!(options_.mu >= 0 && std::isfinite(options_.mu))) {
    throw std::invalid_argument("ArmPlant: mu must be finite and non-negative");
  }
  options_.contact.planar = model_.planar;
  q_ = q0;
  v_ = Eigen::VectorXd::Zero(model_.nv);
  sensor_.Reset(0, Vector6::Zero());
}

Eigen::Isometry3d ArmPlant::X_TP() const {
  control::CalcForwardKinematics(model_, q_, data_);
  return X_NT_.inverse() * control::CalcLinkPose(model_, data_, peg_frame_);
}

void ArmPlant::Read(control::PlantReading& reading) {
  reading.time = time_;
  reading.q = q_;
  reading.v = v_;
  if (diverged_) reading.q(0) = std::numeric_limits<double>::quiet_NaN();
  reading.wrench_S = sensor_.output();
  reading.contact_state = contact_state_;
}

void ArmPlant::Advance(const Eigen::Ref<const Eigen::VectorXd>& tau, double period) {
  const int steps = std::max(1, static_cast<int>(std::lround(period / options_.sim_step)));
  for (int k = 0; k < steps; ++k) Step(tau, period / steps);
}

void ArmPlant::Step(const Eigen::Ref<const Eigen::VectorXd>& tau, double h) {
  if (diverged_) return;
  if (!tau.allFinite()) {
    diverged_ = true;
    return;
  }
  control::CalcJointSpaceModel(model_, q_, v_, data_);
  const Eigen::Isometry3d X_NP = control::CalcLinkPose(model_, data_, peg_frame_);
  const Eigen::Isometry3d X_TN = X_NT_.inverse();
  const Eigen::Isometry3d X_TP = X_TN * X_NP;
  const Eigen::MatrixXd A = data_.mass_matrix;
  const Eigen::LLT<Eigen::MatrixXd> A_llt(A);
  const Eigen::VectorXd f_free =
      h * (Eigen::VectorXd(tau) - Eigen::VectorXd(data_.bias) - Eigen::VectorXd(data_.gravity));

  // The margin rule of the free body: twice the farthest a point of the peg can move in the
  // step, from its twist and the free acceleration of the joints.
  control::Jacobian J_peg;
  control::CalcJacobian(model_, data_, peg_frame_, Eigen::Vector3d::Zero(), J_peg);
  const Eigen::MatrixXd Jp = J_peg;
  const control::Vector6 twist = Jp * v_;
  const control::Vector6 accel = Jp * A_llt.solve(f_free / h);
  const double rho = bounding_radius_;
  const double margin = options_.margin_speed_factor * h *
                            (twist.head<3>().norm() + twist.tail<3>().norm() * rho +
                             h * (accel.head<3>().norm() + accel.tail<3>().norm() * rho)) +
                        options_.margin_floor;

  if (!std::isfinite(margin) || !X_TP.matrix().allFinite()) {
    diverged_ = true;  // a state the contact model cannot take: the motion ran away
    return;
  }
  std::vector<contact::ContactPoint> found = contacts_->FindContacts(X_TP, margin);
  found.erase(std::remove_if(found.begin(), found.end(),
                             [&](const contact::ContactPoint& c) {
                               return c.gap < -options_.max_penetration;
                             }),
              found.end());
  std::vector<ContactJacobian> jacobians;
  jacobians.reserve(found.size());
  const Eigen::Isometry3d X_PT = X_TP.inverse();
  control::Jacobian J_c;
  for (const contact::ContactPoint& c : found) {
    ContactJacobian cj;
    cj.p_H = c.p_HC + c.gap * c.nhat_H;  // the peg's witness, in T
    cj.nhat_H = c.nhat_H;
    cj.mu = options_.mu;
    cj.phi = c.gap;
    // The velocity of the peg's material point at the witness, in T: the flange's point
    // Jacobian (rows v, in N) turned into T.
    control::CalcJacobian(model_, data_, peg_frame_, X_PT * cj.p_H, J_c);
    cj.J_point = X_TN.linear() * Eigen::MatrixXd(J_c.topRows<3>());
    jacobians.push_back(std::move(cj));
  }
  last_solve_ = SolveContactStep(A_llt, v_, f_free, jacobians, h, options_.contact, &warm_);
  if (last_solve_.status != ContactSolveStatus::kOk) ++failed_solves_;
  // Semi-implicit Euler: positions with the new velocities.
  const Eigen::VectorXd q_next = q_ + h * last_solve_.v_next;
  if (!q_next.allFinite() || !last_solve_.v_next.allFinite() ||
      (Jp * last_solve_.v_next).head<3>().norm() > kRunawaySpeed) {
    diverged_ = true;
    return;
  }
  v_ = last_solve_.v_next;
  q_ = q_next;
  time_ += h;

  // The mean contact wrench on the peg over the step, about P's origin, in N.
  Eigen::Vector3d force_T = Eigen::Vector3d::Zero(), moment_T = Eigen::Vector3d::Zero();
  std::vector<contact::ContactPoint> active;
  for (std::size_t i = 0; i < found.size(); ++i) {
    const ContactImpulse& impulse = last_solve_.impulses[i];
    force_T += impulse.impulse_H / h;
    moment_T += (jacobians[i].p_H - X_TP.translation()).cross(impulse.impulse_H / h);
    if (impulse.normal > 0) active.push_back(found[i]);
  }
  contact_wrench_P_N_.force = X_NT_.linear() * force_T;
  contact_wrench_P_N_.moment = X_NT_.linear() * moment_T;
  max_contact_force_ = std::max(max_contact_force_, force_T.norm());
  contact_state_ =
      contact::ToString(contact::ClassifyContacts(active, model_.planar ? 2 : 3).state);

  // The sensor at S: the wrench the peg exerts on the hole part, moved to S, in S.
  control::CalcForwardKinematics(model_, q_, data_);
  const Eigen::Isometry3d X_NP_next = control::CalcLinkPose(model_, data_, peg_frame_);
  sensor_.Update(time_,
                 SensorWrench(contact_wrench_P_N_, X_NP.translation(), X_NP_next * options_.p_PS,
                              X_NP_next.linear() * options_.R_PS));
}

}  // namespace finemotion::sim
