#include "tests/control/kdl_chain.h"

#include <stdexcept>

namespace finemotion::test_support {
namespace {

KDL::Frame ToKdl(const Eigen::Matrix3d& R, const Eigen::Vector3d& p) {
  return KDL::Frame(KDL::Rotation(R(0, 0), R(0, 1), R(0, 2), R(1, 0), R(1, 1), R(1, 2), R(2, 0),
                                  R(2, 1), R(2, 2)),
                    KDL::Vector(p.x(), p.y(), p.z()));
}

// Our body inertia (about B's origin, in B) as KDL's (mass, centre of mass, inertia about the
// centre of mass), in B.
KDL::RigidBodyInertia BodyInertia(const control::Body& body) {
  const Eigen::Vector3d c =
      body.mass > 0 ? Eigen::Vector3d(body.h / body.mass) : Eigen::Vector3d::Zero();
  Eigen::Matrix3d S;
  S << 0, -c.z(), c.y(), c.z(), 0, -c.x(), -c.y(), c.x(), 0;
  const Eigen::Matrix3d Ic = body.I_o + body.mass * S * S;
  return KDL::RigidBodyInertia(
      body.mass, KDL::Vector(c.x(), c.y(), c.z()),
      KDL::RotationalInertia(Ic(0, 0), Ic(1, 1), Ic(2, 2), Ic(0, 1), Ic(0, 2), Ic(1, 2)));
}

}  // namespace

KDL::Chain MakeKdlChain(const control::RobotModel& model) {
  if (model.kind != control::RobotKind::kTree) throw std::invalid_argument("not a joint chain");
  const int n = static_cast<int>(model.bodies.size());
  for (int i = 0; i < n; ++i) {
    if (model.bodies[i].parent != i - 1) throw std::invalid_argument("not a serial chain");
  }
  const control::LinkFrame& tip = model.frames[static_cast<std::size_t>(model.tip_frame)];
  if (tip.body != n - 1) throw std::invalid_argument("the tip link is not on the last body");
  KDL::Chain chain;
  chain.addSegment(KDL::Segment("base_to_joint1", KDL::Joint(KDL::Joint::None),
                                ToKdl(model.bodies[0].R_PJ, model.bodies[0].p_PJ)));
  for (int i = 0; i < n; ++i) {
    const control::Body& body = model.bodies[i];
    const KDL::Frame X_B_tip = i + 1 < n ? ToKdl(model.bodies[i + 1].R_PJ, model.bodies[i + 1].p_PJ)
                                         : ToKdl(tip.R_BL, tip.p_BL);
    const KDL::Joint joint(body.joint_name, body.type == control::JointType::kRevolute
                                                ? KDL::Joint::RotZ
                                                : KDL::Joint::TransZ);
    chain.addSegment(
        KDL::Segment(body.joint_name, joint, X_B_tip, X_B_tip.Inverse() * BodyInertia(body)));
  }
  return chain;
}

}  // namespace finemotion::test_support
