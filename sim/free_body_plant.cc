#include "sim/free_body_plant.h"

#include <cmath>
#include <limits>
#include <stdexcept>

namespace finemotion::sim {
Vector6 SensorWrench(const contact::Wrench& on_peg_P_N, const Eigen::Vector3d& p_NP,
                     const Eigen::Vector3d& p_NS, const Eigen::Matrix3d& R_NS) {
  const Eigen::Vector3d f = -on_peg_P_N.force;
  const Eigen::Vector3d m_S = -on_peg_P_N.moment + (p_NP - p_NS).cross(f);
  Vector6 w;
  w << R_NS.transpose() * f, R_NS.transpose() * m_S;
  return w;
}

bool Runaway(const FreeBodyState& s) {
  return !s.p_HP.allFinite() || !s.v_HCm_H.allFinite() || !s.w_HP_H.allFinite() ||
         !s.q_HP.coeffs().allFinite() || s.v_HCm_H.norm() > kRunawaySpeed;
}

control::RobotModel MakeFreeBodyModel(const RigidBodyParams& body) {
  control::MassProperties mass;
  mass.mass = body.mass;
  mass.com = body.p_PCm;
  mass.inertia_com = body.inertia_P.asDiagonal();
  return body.dimension == 2 ? control::MakeFreeBody2d(mass, "free2d")
                             : control::MakeFreeBody(mass, "free");
}

FreeBodyPlant::FreeBodyPlant(Scene& scene, const FreeBodyPlantOptions& options, std::uint64_t seed)
    : scene_(scene), options_(options), sensor_(options.sensor, seed) {
  if (!(options_.sim_step > 0 && std::isfinite(options_.sim_step))) {
    throw std::invalid_argument("sim_step must be positive and finite");
  }
  planar_ = scene_.body().body().dimension == 2;
  last_step_.state_N = scene_.state_N();
  sensor_.Reset(last_step_.state_N.time, Vector6::Zero());
}

void FreeBodyPlant::Read(control::PlantReading& reading) {
  const FreeBodyState s = scene_.state_N();
  const Eigen::Matrix3d R_NP = s.q_HP.toRotationMatrix();
  // The velocity of P's origin from that of the centre of mass.
  const Eigen::Vector3d v_NP = s.v_HCm_H - s.w_HP_H.cross(R_NP * scene_.body().body().p_PCm);
  reading.time = s.time;
  if (planar_) {
    reading.q.resize(3);
    reading.v.resize(3);
    reading.q << s.p_HP.x(), s.p_HP.y(), std::atan2(R_NP(1, 0), R_NP(0, 0));
    reading.v << v_NP.x(), v_NP.y(), s.w_HP_H.z();
  } else {
    reading.q.resize(7);
    reading.v.resize(6);
    reading.q << s.p_HP, s.q_HP.w(), s.q_HP.x(), s.q_HP.y(), s.q_HP.z();
    reading.v << v_NP, s.w_HP_H;
  }
  reading.wrench_S = sensor_.output();
  reading.contact_state = contact_state_;
  if (diverged_) reading.q(0) = std::numeric_limits<double>::quiet_NaN();
}

void FreeBodyPlant::Advance(const Eigen::Ref<const Eigen::VectorXd>& tau, double period) {
  AppliedWrench wrench;  // at P's origin, in N
  if (planar_) {
    wrench.f_H = Eigen::Vector3d(tau(0), tau(1), 0);
    wrench.m_O_H = Eigen::Vector3d(0, 0, tau(2));
  } else {
    wrench.f_H = tau.head<3>();
    wrench.m_O_H = tau.tail<3>();
  }
  const int steps = std::max(1, static_cast<int>(std::lround(period / options_.sim_step)));
  const double h = period / steps;
  if (diverged_ || !wrench.f_H.allFinite() || !wrench.m_O_H.allFinite()) {
    diverged_ = true;
    return;
  }
  for (int k = 0; k < steps; ++k) {
    const FreeBodyState before = scene_.state_N();
    last_step_ = scene_.Step(wrench, h);
    if (Runaway(last_step_.state_N)) {
      diverged_ = true;  // keep the last sane state; the controller sees a fault
      scene_.Reset(before);
      last_step_.state_N = before;
      return;
    }
    const FreeBodyStepResult& r = last_step_.true_frame;
    if (r.status != ContactSolveStatus::kOk) ++failed_solves_;
    const contact::Wrench on_peg_T = CalcContactWrench(r, r.state.p_HP, h);
    const Eigen::Matrix3d R_NT = scene_.X_NT().rotation();
    contact_wrench_P_N_.force = R_NT * on_peg_T.force;
    contact_wrench_P_N_.moment = R_NT * on_peg_T.moment;
    max_contact_force_ = std::max(max_contact_force_, on_peg_T.force.norm());
    contact_state_ = contact::ToString(r.active_state.state);
    const FreeBodyState& s = last_step_.state_N;
    const Eigen::Matrix3d R_NP = s.q_HP.toRotationMatrix();
    sensor_.Update(s.time, SensorWrench(contact_wrench_P_N_, s.p_HP, s.p_HP + R_NP * options_.p_PS,
                                        R_NP * options_.R_PS));
  }
}

}  // namespace finemotion::sim
