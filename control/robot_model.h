#pragma once
// Robot models, Pinocchio-style: a RobotModel holds the constants (kinematic tree, inertias,
// gravity), a RobotData the buffers every algorithm writes (control/robot_dynamics.h), made
// once by MakeData(model) and never resized, so that no algorithm touches the heap.
//
// Frames (docs/control.md, docs/notation.md): W is the world (the robot's base). Every moving
// joint j has a joint frame J fixed to its parent body whose z axis is the joint axis; its
// body frame B is J rotated about z by q_j (revolute) or translated along z by q_j
// (prismatic). Links are named frames L fixed to a body (or to W) by a constant X_BL: the
// DH frame of a link, a URDF link, a link merged into its parent by a fixed joint. Inertias
// are stored about B's origin, in B, so that the recursive algorithms work in local frames
// (Featherstone) without a change of frame per call.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <string>
#include <string_view>
#include <vector>

namespace finemotion::control {

// Most velocity coordinates a model may have. 12 holds the 7-DOF arm with room for a
// gripper, a rail and a wrist, or two 6-DOF arms; the fixed-size storage (12 × 12 doubles for
// A) stays a few kilobytes, and every vector and matrix below lives on the stack or in Data.
inline constexpr int kMaxDof = 12;

using VectorX = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxDof, 1>;
using MatrixX = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxDof, kMaxDof>;
// A basic Jacobian: 6 × nv, rows (v, ω).
using Jacobian = Eigen::Matrix<double, 6, Eigen::Dynamic, 0, 6, kMaxDof>;
using Vector6 = Eigen::Matrix<double, 6, 1>;

enum class JointType { kRevolute, kPrismatic };
std::string_view ToString(JointType type);

// Mass properties as users give them: mass (kg), centre of mass c (m) and the inertia about
// the centre of mass (kg m²), both in the frame they are attached to.
struct MassProperties {
  double mass = 0;
  Eigen::Vector3d com = Eigen::Vector3d::Zero();
  Eigen::Matrix3d inertia_com = Eigen::Matrix3d::Zero();
};

// One moving joint and the rigid body it carries (links merged into it included).
struct Body {
  std::string joint_name;
  JointType type = JointType::kRevolute;
  int parent = -1;  // parent body, -1 for the world; always < this body's index
  // X_PJ: the joint frame in the parent body frame (in W when parent is -1).
  Eigen::Matrix3d R_PJ = Eigen::Matrix3d::Identity();
  Eigen::Vector3d p_PJ = Eigen::Vector3d::Zero();
  // Spatial inertia about B's origin, in B: mass m, first moment h = m c, rotational
  // inertia about B's origin I_o = I_c − m [c]×[c]×.
  double mass = 0;
  Eigen::Vector3d h = Eigen::Vector3d::Zero();
  Eigen::Matrix3d I_o = Eigen::Matrix3d::Zero();
};

// A named frame fixed to a body (body -1: fixed to W).
struct LinkFrame {
  std::string name;
  int body = -1;
  Eigen::Matrix3d R_BL = Eigen::Matrix3d::Identity();
  Eigen::Vector3d p_BL = Eigen::Vector3d::Zero();
};

enum class RobotKind {
  kTree,      // revolute and prismatic joints in a tree: nq = nv = bodies.size()
  kFreeBody,  // one spatial rigid body, free: nq = 7 (p_WB, unit quaternion w x y z), nv = 6
};

struct RobotModel {
  std::string name;
  std::string source;  // where the model came from (built-in name, file), for reports
  RobotKind kind = RobotKind::kTree;
  int nq = 0;                     // configuration coordinates
  int nv = 0;                     // velocity coordinates (= joints for a tree)
  std::vector<Body> bodies;       // parents first
  std::vector<LinkFrame> frames;  // frames[0] is the base (fixed to W); then every link
  int tip_frame = 0;              // the last link: the default frame of a Jacobian
  // Acceleration of gravity in W (m/s²): −9.81 along z, or along −y for planar models.
  Eigen::Vector3d gravity_W = Eigen::Vector3d(0, 0, -9.81);
  // Planar: every revolute axis is parallel to W's z and every prismatic axis is normal to
  // it, so each body moves in a plane z = const and the task space is (x, y, θz).
  bool planar = false;

  // The frame called `name`; throws std::invalid_argument naming the known frames.
  int FindFrame(std::string_view name) const;
  // Operational-space rows of a basic Jacobian: {0..5}, or {0, 1, 5} (vx, vy, ωz) if planar.
  int TaskDimension() const { return planar ? 3 : 6; }
};

// ----- Building models (used by the loaders; a user's code may call them too) -----

// An empty tree model with its base frame, named `base_frame_name`.
RobotModel MakeEmptyTree(std::string name, std::string base_frame_name);

// Adds a moving joint and its child link. `parent_frame` is an existing frame (link); the
// joint frame J is X_LpJ relative to it and the joint moves about / along J's z axis; the
// child link frame is L = B X_BL; `mass` is given in L. Returns the new link frame's index.
// Throws std::invalid_argument for a duplicate name, a bad parent, more than kMaxDof joints,
// non-finite values, a negative mass or an inertia that no body can have.
int AddJoint(RobotModel& model, std::string joint_name, JointType type, int parent_frame,
             const Eigen::Isometry3d& X_LpJ, std::string link_name, const Eigen::Isometry3d& X_BL,
             const MassProperties& mass);

// Adds a link fixed to `parent_frame` at X_LpL and merges its mass into the parent's body
// (a link fixed to the base adds no dynamics). Returns the new frame's index.
int AddFixedLink(RobotModel& model, std::string link_name, int parent_frame,
                 const Eigen::Isometry3d& X_LpL, const MassProperties& mass);

// Sets nq, nv, tip_frame (the last frame added) and `planar`, and gravity to its default
// (−9.81 along −y if planar, else along −z) unless `gravity_W` is given.
void FinishModel(RobotModel& model, const Eigen::Vector3d* gravity_W = nullptr);

// The free rigid body (kFreeBody): `mass` about the body frame B, which is the object frame
// ("object"). Gravity along −z. Throws std::invalid_argument for mass ≤ 0 or a bad inertia.
RobotModel MakeFreeBody(const MassProperties& mass, std::string name = "free");
// The planar free body (x, y, θ): prismatic x, prismatic y, revolute z, the mass on the last
// (massless intermediate bodies); gravity along −y. `mass.inertia_com(2, 2)` is the inertia
// about z; the rest of the inertia does not enter planar motion.
RobotModel MakeFreeBody2d(const MassProperties& mass, std::string name = "free2d");

}  // namespace finemotion::control
