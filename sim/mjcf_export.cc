#include "sim/mjcf_export.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <charconv>
#include <cmath>
#include <functional>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "control/robot_dynamics.h"
#include "io/svg_writer.h"  // io::XmlEscape: URDF names may hold any character
#include "sim/arm_plant.h"
#include "sim/free_body.h"

namespace finemotion::sim {
namespace {

constexpr double kDefaultStartHeight = 5e-3;  // m, sim::RolloutOptions::start_height
constexpr double kMaxTimestep = 1e-2;         // s: beyond it no contact of these parts holds
constexpr int kMinRingSegments = 8;
// The hole part's wall and bottom thickness: at least 10 mm and the bore's radius, so that a
// peg landing anywhere within the task's uncertainty (a fraction of a millimetre) lands on it.
constexpr double kMinWall = 10e-3;  // m
// The least mass (kg) and principal moment (kg m²) an arm's moving body gets in the export:
// MuJoCo's floor is mjMINVAL (1e-15); this one is far below any arm's, and above rounding.
constexpr double kMinInertial = 1e-12;

// Shortest text that reads back as the same double.
std::string Num(double x) {
  char buffer[32];
  const auto r = std::to_chars(buffer, buffer + sizeof buffer, x);
  return std::string(buffer, r.ptr);
}

std::string Vec(const Eigen::Vector3d& v) {
  std::string s = Num(v.x());
  s.append(" ").append(Num(v.y())).append(" ").append(Num(v.z()));
  return s;
}

// MuJoCo's quaternion order: w x y z.
std::string Quat(const Eigen::Matrix3d& R) {
  const Eigen::Quaterniond q = Eigen::Quaterniond(R).normalized();
  std::string s = Num(q.w());
  s.append(" ").append(Num(q.x())).append(" ").append(Num(q.y())).append(" ").append(Num(q.z()));
  return s;
}

// One side of the hole part in its cross-section: e_r the lateral direction away from the
// axis, e_t along the side, e_a the hole axis (out of the hole). Every piece is a box given
// by its centre, its axes (x, y; z = x × y) and half sizes, in T.
struct Box {
  std::string name;
  Eigen::Vector3d centre;
  Eigen::Vector3d x_axis, y_axis;
  Eigen::Vector3d half;
};

struct Side {
  Eigen::Vector3d e_r, e_t, e_a;
  double half_length = 0;  // m, along e_t
};

// The boxes of one side of a hole of radius R, depth D, chamfer (width c, height h), wall
// thickness w: the bore wall below the chamfer, the top surface beyond it, the chamfer face
// as a tilted box. The inner faces are exact; behind them the boxes overlap (harmless).
void AddSide(const std::string& prefix, const Side& s, double R, double D, double c, double h,
             double w, std::vector<Box>& boxes) {
  // Wall: r in [R, R + w], along the axis from -D to -h.
  boxes.push_back({prefix + ".wall", (R + w / 2) * s.e_r + (-(D + h) / 2) * s.e_a, s.e_r, s.e_t,
                   Eigen::Vector3d(w / 2, s.half_length, (D - h) / 2)});
  if (c <= 0) return;
  // Top beyond the chamfer: r in [R + c, R + w], from -h to 0.
  const double top_depth = std::max(h, w / 2);
  boxes.push_back({prefix + ".top", (R + c + (w - c) / 2) * s.e_r + (-top_depth / 2) * s.e_a, s.e_r,
                   s.e_t, Eigen::Vector3d((w - c) / 2, s.half_length, top_depth / 2)});
  // The chamfer face: from (R, -h) to (R + c, 0) in (r, a); its normal into the hole n =
  // (-sin α, cos α) with tan α = h / c; the box lies behind it (along -n), thickness w / 2.
  const double slope = std::hypot(c, h);
  const Eigen::Vector3d n = (-h / slope) * s.e_r + (c / slope) * s.e_a;
  const Eigen::Vector3d mid = (R + c / 2) * s.e_r + (-h / 2) * s.e_a;
  const double t = w / 2;
  boxes.push_back({prefix + ".chamfer", mid - (t / 2) * n, -n, s.e_t,
                   Eigen::Vector3d(t / 2, s.half_length, slope / 2)});
}

std::vector<Box> HolePieces(const io::Task& task, int ring_segments) {
  const geometry::Hole& hole = *task.hole;
  const double R = hole.radius, D = hole.depth, c = hole.chamfer;
  const double h = c > 0 ? c * std::tan(hole.chamfer_angle) : 0.0;
  const double w = std::max(kMinWall, R);
  std::vector<Box> boxes;
  const Eigen::Vector3d x = Eigen::Vector3d::UnitX(), y = Eigen::Vector3d::UnitY(),
                        z = Eigen::Vector3d::UnitZ();
  double bottom_half_z = R + w;  // across the bore, in the slab's thickness (planar)
  if (task.dimension == 2) {
    // The slab: the axis is y, the sides face ±x, the thickness is z.
    // The peg is 2 r thick in z, the walls 6 r: MuJoCo 2.2.2's box-box test reports false
    // contacts centimetres deep for a long box tilted by a degree between two walls whose
    // z faces lie near the peg's (measured: 13 of 25 planar trials at 0.1 mm clearance with
    // walls 4 r thick, 2 of 25 with 6 r); a convex mesh instead (the general MPR test) was
    // worse at the mouth edge.
    const double slab = 3 * task.peg.radius;
    bottom_half_z = slab;
    AddSide("hole.right", {x, z, y, slab}, R, D, c, h, w, boxes);
    AddSide("hole.left", {-x, -z, y, slab}, R, D, c, h, w, boxes);
    boxes.push_back({"hole.bottom", Eigen::Vector3d(0, -D - w / 2, 0), x, z,
                     Eigen::Vector3d(R + w, bottom_half_z, w / 2)});
    return boxes;
  }
  if (hole.shape == geometry::HoleShape::kSquare) {
    const Eigen::Vector3d sides[4] = {x, y, -x, -y};
    const char* names[4] = {"hole.px", "hole.py", "hole.nx", "hole.ny"};
    for (int k = 0; k < 4; ++k) {
      AddSide(names[k], {sides[k], z.cross(sides[k]), z, R + w}, R, D, c, h, w, boxes);
    }
  } else {
    // The ring: face k's centre at angle 2πk/N, apothem R. Half length (R + w) tan(π/N)
    // closes the ring out to its outer radius; nearer the axis a face runs on past its
    // polygon corner behind the next face, inside the next box.
    const double half = (R + w) * std::tan(std::numbers::pi / ring_segments);
    for (int k = 0; k < ring_segments; ++k) {
      const double phi = 2 * std::numbers::pi * k / ring_segments;
      const Eigen::Vector3d e_r(std::cos(phi), std::sin(phi), 0);
      AddSide("hole.ring" + std::to_string(k), {e_r, z.cross(e_r), z, half}, R, D, c, h, w, boxes);
    }
  }
  boxes.push_back({"hole.bottom", Eigen::Vector3d(0, 0, -D - w / 2), x, y,
                   Eigen::Vector3d(R + w, R + w, w / 2)});
  return boxes;
}

void Check(bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument("export-mjcf: " + what);
}

// The link a body carries: the first frame fixed to it (the child link of its joint; links
// merged into it by fixed joints come later).
const std::string& LinkName(const control::RobotModel& robot, int body) {
  for (const control::LinkFrame& frame : robot.frames) {
    if (frame.body == body) return frame.name;
  }
  return robot.bodies[body].joint_name;  // unreachable for a model of AddJoint
}

// An arm's checks, and its joint coordinates at the peg's start pose X_NP.
control::VectorX ArmStart(const io::Task& task, const ArmMount& arm, const Eigen::Isometry3d& X_NP,
                          const RigidBodyParams& peg) {
  const control::RobotModel& robot = arm.robot;
  Check(robot.kind == control::RobotKind::kTree && robot.nv > 0,
        "the arm " + robot.name + " is not a tree of joints");
  Check(robot.planar == (task.dimension == 2),
        std::string("the arm ") + robot.name + " is " + (robot.planar ? "planar" : "spatial") +
            " and the task of dimension " + std::to_string(task.dimension));
  Check(robot.frames[robot.tip_frame].body >= 0, "the arm's last link does not move");
  Check(arm.X_NB.matrix().allFinite() && arm.X_EP.matrix().allFinite(),
        "the arm's mount must be finite");
  Check(arm.q_seed.size() == robot.nq && arm.q_seed.allFinite(),
        "the arm's seed posture needs " + std::to_string(robot.nq) + " finite values");
  try {
    return SolvePegPose(MountPeg(robot, arm.X_NB, arm.X_EP, peg), X_NP, arm.q_seed);
  } catch (const std::invalid_argument&) {
    throw std::invalid_argument("export-mjcf: the arm " + robot.name +
                                " cannot put the peg at its start pose from its seed posture");
  }
}

// The arm's bodies, from the static base body at X_NB down to the peg welded to the last link
// (whose own elements peg_contents writes), nested as the model's tree.
std::string ArmBodies(const ArmMount& arm,
                      const std::function<std::string(const std::string&)>& peg_contents,
                      bool doc) {
  const control::RobotModel& robot = arm.robot;
  const control::LinkFrame& tip = robot.frames[robot.tip_frame];
  std::vector<std::vector<int>> children(robot.bodies.size());
  std::vector<int> roots;
  for (int j = 0; j < static_cast<int>(robot.bodies.size()); ++j) {
    const int parent = robot.bodies[j].parent;
    (parent < 0 ? roots : children[parent]).push_back(j);
  }
  std::ostringstream x;
  if (doc) {
    // No names in the comment: a URDF's name or path may hold "--", which ends no XML comment.
    x << "    <!-- The arm: each body is the body frame B of one joint (control/robot_model.h),\n"
         "         turning about (hinge) or sliding along (slide) its joint frame's z; inertials"
         " about the\n"
         "         centre of mass, from the robot model; no geoms: only the peg touches the hole,"
         " as in\n"
         "         the native simulator. The peg is welded to the last link, its top face on the"
         " flange. -->\n";
  }
  x << "    <body name=\"arm.base\" pos=\"" << Vec(arm.X_NB.translation()) << "\" quat=\""
    << Quat(arm.X_NB.rotation()) << "\">\n";
  const std::function<void(int, int)> emit = [&](int j, int depth) {
    const control::Body& b = robot.bodies[j];
    const std::string in(6 + 2 * depth, ' ');
    x << in << "<body name=\"arm." << io::XmlEscape(LinkName(robot, j)) << "\" pos=\""
      << Vec(b.p_PJ) << "\" quat=\"" << Quat(b.R_PJ) << "\">\n";
    x << in << "  <joint name=\"arm." << io::XmlEscape(b.joint_name) << "\" type=\""
      << (b.type == control::JointType::kRevolute ? "hinge" : "slide") << "\" axis=\"0 0 1\"/>\n";
    // Robot models keep the inertia about B's origin (I_o = I_c − m [c]×[c]×); MJCF takes it
    // about the centre of mass.
    const Eigen::Vector3d c = b.mass > 0 ? Eigen::Vector3d(b.h / b.mass) : Eigen::Vector3d::Zero();
    Eigen::Matrix3d cx;
    cx << 0, -c.z(), c.y(), c.z(), 0, -c.x(), -c.y(), c.x(), 0;
    const Eigen::Matrix3d I_c = b.I_o + b.mass * cx * cx;
    // In principal axes, found here: MuJoCo's own eigen-solver (mju_eig3, for fullinertia)
    // stops at about 1e-8 relative, which would be its joint-space model's error.
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> principal(I_c);
    Eigen::Matrix3d axes = principal.eigenvectors();
    if (axes.determinant() < 0) axes.col(2) = -axes.col(2);  // a rotation, not a reflection
    // MuJoCo refuses a moving body whose mass or a principal moment is (near) zero — PUMA's
    // link 1 has no mass, a rod no moment about its axis — so such a value is raised to
    // kMinInertial, which changes the joint-space model by less than 1e-12 relative.
    const double mass = std::max(b.mass, kMinInertial);
    const Eigen::Vector3d moments = principal.eigenvalues().cwiseMax(kMinInertial);
    if (doc && (mass != b.mass || moments != principal.eigenvalues())) {
      x << in << "  <!-- mass " << Num(b.mass) << " kg, principal moments "
        << Vec(principal.eigenvalues()) << " kg m^2 in the robot model; each below "
        << Num(kMinInertial) << " raised to it (MuJoCo needs them positive) -->\n";
    }
    x << in << "  <inertial pos=\"" << Vec(c) << "\" quat=\"" << Quat(axes) << "\" mass=\""
      << Num(mass) << "\" diaginertia=\"" << Vec(moments) << "\"/>\n";
    for (const int child : children[j]) emit(child, depth + 1);
    if (j == tip.body) {
      Eigen::Isometry3d X_BL = Eigen::Isometry3d::Identity();
      X_BL.linear() = tip.R_BL;
      X_BL.translation() = tip.p_BL;
      const Eigen::Isometry3d X_BP = X_BL * arm.X_EP;
      x << in << "  <body name=\"peg\" pos=\"" << Vec(X_BP.translation()) << "\" quat=\""
        << Quat(X_BP.rotation()) << "\">\n";
      x << peg_contents(in + "    ");
      x << in << "  </body>\n";
    }
    x << in << "</body>\n";
  };
  for (const int root : roots) emit(root, 0);
  x << "    </body>\n";
  return x.str();
}

// A motor per joint (control: the joint torque, or force for a slide), and the start keyframe.
std::string ArmActuatorsAndStart(const ArmMount& arm, const control::VectorX& q0, bool doc) {
  std::ostringstream x;
  if (doc) {
    x << "  <!-- One motor per joint, gear 1, unlimited: its control is the joint torque"
         " (N m; N for a slide)\n"
         "       the hybrid controller computes, Gamma = J0^T F. -->\n";
  }
  x << "  <actuator>\n";
  for (const control::Body& b : arm.robot.bodies) {
    x << "    <motor name=\"arm." << io::XmlEscape(b.joint_name) << "\" joint=\"arm."
      << io::XmlEscape(b.joint_name) << "\" gear=\"1\"/>\n";
  }
  x << "  </actuator>\n";
  x << "  <keyframe>\n    <key name=\"start\" qpos=\"";
  for (int i = 0; i < q0.size(); ++i) x << (i > 0 ? " " : "") << Num(q0(i));
  x << "\"/>\n  </keyframe>\n";
  return x.str();
}

}  // namespace

MjcfContactParams MjcfContact() { return MjcfContactParams(); }

std::string ExportMjcf(const io::Task& task, const MjcfOptions& options) {
  Check(options.timestep > 0 && options.timestep <= kMaxTimestep,
        "the timestep must be in (0, 0.01] s");
  Check(options.ring_segments >= kMinRingSegments, "a ring needs at least 8 boxes");
  Check(options.X_NT.matrix().allFinite(), "the hole pose must be finite");
  Check(options.p_PS.allFinite() && options.R_PS.allFinite(), "the sensor pose must be finite");
  const double mu = options.mu.value_or(0.5 * (task.friction.low + task.friction.high));
  Check(mu >= 0 && std::isfinite(mu), "mu must be finite and >= 0");
  const int dim = task.dimension;
  const RigidBodyParams body = MakePegBody(task.peg, dim);  // throws for a bad peg
  const MjcfContactParams k = MjcfContact();
  Check(k.time_constant >= 2 * options.timestep,
        "the timestep must be at most half the contact time constant (0.5 ms)");
  Eigen::Isometry3d X_NP = Eigen::Isometry3d::Identity();
  if (options.X_NP_start) {
    X_NP = *options.X_NP_start;
    Check(X_NP.matrix().allFinite(), "the start pose must be finite");
  } else {
    X_NP.translation() =
        kDefaultStartHeight * (dim == 2 ? Eigen::Vector3d::UnitY() : Eigen::Vector3d::UnitZ());
  }
  std::optional<control::VectorX> arm_start;
  if (options.arm) arm_start = ArmStart(task, *options.arm, X_NP, body);
  // An arm falls under its own model's gravity (turned with its base, as sim::MountPeg does),
  // so that MuJoCo's g(q) is the controller's.
  const Eigen::Vector3d g = options.gravity_N.value_or(
      options.arm ? Eigen::Vector3d(options.arm->X_NB.linear() * options.arm->robot.gravity_W)
      : dim == 2  ? Eigen::Vector3d(0, -9.81, 0)
                  : Eigen::Vector3d(0, 0, -9.81));
  Check(g.allFinite(), "gravity must be finite");

  std::vector<Box> pieces;
  if (task.kind == io::TaskKind::kPegInHole) {
    const geometry::Hole& hole = *task.hole;
    // A hole narrower than the peg is a fit no rigid peg enters, and a scene MuJoCo's soft
    // contact can still run (the 1 um demonstration, tests/sim/mujoco_plant_test.cc).
    Check(hole.radius > 0 && hole.depth > 0 && std::isfinite(hole.radius) &&
              std::isfinite(hole.depth),
          "the hole needs a positive finite radius and depth");
    Check(hole.chamfer >= 0 && (hole.chamfer == 0 || (hole.chamfer_angle > 0 &&
                                                      hole.chamfer_angle < std::numbers::pi / 2)),
          "a chamfer needs an angle in (0, 90) deg");
    pieces = HolePieces(task, options.ring_segments);
  }

  const Eigen::Vector3d axis = dim == 2 ? Eigen::Vector3d::UnitY() : Eigen::Vector3d::UnitZ();
  const double r = task.peg.radius, L = task.peg.length;
  std::ostringstream x;
  const bool doc = options.comments;
  // The task file's path as the model's name, with the characters an XML attribute cannot
  // hold as they are replaced.
  std::string name = task.source.empty() ? std::string("task") : task.source;
  for (char& ch : name) {
    if (ch == '"' || ch == '<' || ch == '>' || ch == '&' || ch == '\'' || ch == '-') ch = '_';
  }
  x << "<mujoco model=\"finemotion " << name << "\">\n";
  if (doc) {
    x << "  <!-- Written by finemotion export-mjcf (docs/simulator.md, \"The MuJoCo engine\").\n"
         "       SI units. World = the nominal hole frame N; body \"hole\" = the true hole frame"
         " T;\n"
         "       body \"peg\" = the peg frame P (origin at the centre of its bottom face). -->\n";
  }
  x << "  <compiler angle=\"radian\" autolimits=\"true\" inertiafromgeom=\"false\"/>\n";
  if (doc) {
    x << "  <!-- timestep " << Num(options.timestep)
      << " s: a stiff contact (time constant below) needs at least two steps per time"
         " constant.\n"
         "       cone=\"elliptic\": the exact Coulomb cone (the default pyramid is an"
         " approximation).\n"
         "       impratio: friction "
      << Num(k.impratio)
      << " times stiffer than the normal direction, so that soft friction\n"
         "       creeps less under a sticking load (MuJoCo's advice for elliptic cones).\n"
         "       noslip_iterations: a post-pass on the friction impulses that removes the"
         " remaining creep.\n"
         "       solver Newton, tolerance 1e-10: converged impulses, as our LCP's residual"
         " 1e-9.\n"
         "       multiccd: several contact points per convex pair (a cylinder's rim on a box),"
         " not one.\n"
         "       mpr_tolerance 1e-10 m (default 1e-6 m, the size of the finest clearances), up"
         " to 100\n"
         "       iterations: convex contacts located to well below the clearance. -->\n";
  }
  x << "  <option timestep=\"" << Num(options.timestep) << "\" gravity=\"" << Vec(g)
    << "\" cone=\"elliptic\" impratio=\"" << Num(k.impratio) << "\" noslip_iterations=\""
    << k.noslip_iterations
    << "\" solver=\"Newton\" iterations=\"100\" tolerance=\"1e-10\" mpr_tolerance=\"1e-10\""
       " mpr_iterations=\"100\">\n"
       "    <flag multiccd=\"enable\"/>\n"
       "  </option>\n";
  if (doc) {
    x << "  <!-- Room for the contacts of a peg in a ring of boxes (a few per box in reach, three"
         " rows\n"
         "       each); MuJoCo 2.2.2 allocates dense njmax x njmax matrices, so no more. -->\n";
  }
  x << "  <size njmax=\"600\" nconmax=\"200\"/>\n";
  if (doc) {
    x << "  <!-- Contacts. friction: sliding mu (torsional and rolling friction off, condim 3)."
         "\n"
         "       solref (time constant "
      << Num(k.time_constant) << " s, damping ratio " << Num(k.damping_ratio)
      << "): as stiff as the timestep allows, critically damped (no bounce).\n"
         "       solimp (dmin "
      << Num(k.dmin) << ", dmax " << Num(k.dmax) << ", width " << Num(k.width)
      << " m): the constraint is " << Num(100 * k.dmin) << " % hard at the surface and "
      << Num(100 * k.dmax) << " % from " << Num(k.width * 1e3)
      << " mm of penetration on,\n"
         "       which keeps the penetration under load below a micrometre.\n"
         "       margin 0: MuJoCo's contact force would act from `margin` away, a fit that"
         " loses margin\n"
         "       on each side; with 0 the force starts at contact. -->\n";
  }
  x << "  <default>\n    <geom condim=\"3\" friction=\"" << Num(mu) << " 0 0\" solref=\""
    << Num(k.time_constant) << " " << Num(k.damping_ratio) << "\" solimp=\"" << Num(k.dmin) << " "
    << Num(k.dmax) << " " << Num(k.width) << " 0.5 2\" margin=\"0\" gap=\"0\"/>\n  </default>\n";
  x << "  <worldbody>\n";
  x << "    <body name=\"" << (task.kind == io::TaskKind::kPegInHole ? "hole" : "base")
    << "\" pos=\"" << Vec(options.X_NT.translation()) << "\" quat=\""
    << Quat(options.X_NT.rotation()) << "\">\n";
  if (task.kind == io::TaskKind::kPegInHole) {
    if (doc) {
      x << "      <!-- The hole part as convex pieces: per side the bore wall, and with a"
           " chamfer the top\n"
           "           surface and the chamfer face as a tilted box; "
        << (dim == 3 && task.hole->shape == geometry::HoleShape::kRound
                ? "a round hole is a ring of " + std::to_string(options.ring_segments) +
                      " boxes\n           whose inner faces touch the bore circle. -->\n"
                : "then the bottom. -->\n");
    }
    for (const Box& b : pieces) {
      x << "      <geom name=\"" << b.name << "\" type=\"box\" size=\"" << Vec(b.half)
        << "\" pos=\"" << Vec(b.centre) << "\" xyaxes=\"" << Vec(b.x_axis) << " " << Vec(b.y_axis)
        << "\"/>\n";
    }
  } else {
    const geometry::Plate& plate = *task.base;
    if (dim == 2) {
      x << "      <geom name=\"base.top\" type=\"box\" size=\""
        << Vec(Eigen::Vector3d(plate.radius, plate.depth / 2, 3 * task.peg.radius)) << "\" pos=\""
        << Vec(Eigen::Vector3d(0, -plate.depth / 2, 0)) << "\"/>\n";
    } else {
      x << "      <geom name=\"base.top\" type=\"cylinder\" size=\"" << Num(plate.radius) << " "
        << Num(plate.depth / 2) << "\" pos=\"" << Vec(Eigen::Vector3d(0, 0, -plate.depth / 2))
        << "\"/>\n";
    }
  }
  x << "    </body>\n";

  // The peg's own elements, in P: its mass properties, its shape and the wrist site.
  const auto peg_contents = [&](const std::string& indent) {
    std::ostringstream p;
    if (doc) {
      p << indent
        << "<!-- Mass properties of a uniform solid (sim::MakePegBody), as the native"
           " simulator's. -->\n";
    }
    p << indent << "<inertial pos=\"" << Vec(body.p_PCm) << "\" mass=\"" << Num(body.mass)
      << "\" diaginertia=\"" << Vec(body.inertia_P) << "\"/>\n";
    if (task.peg.shape == geometry::PegShape::kCylinder) {
      p << indent << "<geom name=\"peg\" type=\"cylinder\" size=\"" << Num(r) << " " << Num(L / 2)
        << "\" pos=\"" << Vec((L / 2) * axis) << "\"/>\n";
    } else {
      const Eigen::Vector3d half =
          dim == 2 ? Eigen::Vector3d(r, L / 2, r) : Eigen::Vector3d(r, r, L / 2);
      p << indent << "<geom name=\"peg\" type=\"box\" size=\"" << Vec(half) << "\" pos=\""
        << Vec((L / 2) * axis) << "\"/>\n";
    }
    p << indent << "<site name=\"wrist\" pos=\"" << Vec(options.p_PS) << "\" quat=\""
      << Quat(options.R_PS) << "\"/>\n";
    return p.str();
  };

  if (options.arm) {
    x << ArmBodies(*options.arm, peg_contents, doc);
    x << "  </worldbody>\n";
    x << ArmActuatorsAndStart(*options.arm, *arm_start, doc);
    x << "</mujoco>\n";
    return x.str();
  }
  if (dim == 2) {
    // The joints' zero is P at N's origin, upright: q = (x, y, θ) of P, as MakeFreeBody2d.
    x << "    <body name=\"peg\">\n";
    if (doc) {
      x << "      <!-- Planar: the peg slides in x and y and turns about z at P, nothing else"
           " -->\n";
    }
    x << "      <joint name=\"peg.x\" type=\"slide\" axis=\"1 0 0\"/>\n"
         "      <joint name=\"peg.y\" type=\"slide\" axis=\"0 1 0\"/>\n"
         "      <joint name=\"peg.theta\" type=\"hinge\" axis=\"0 0 1\"/>\n";
  } else {
    x << "    <body name=\"peg\" pos=\"" << Vec(X_NP.translation()) << "\" quat=\""
      << Quat(X_NP.rotation()) << "\">\n";
    x << "      <freejoint name=\"peg\"/>\n";
  }
  x << peg_contents("      ");
  x << "    </body>\n  </worldbody>\n";
  if (dim == 2) {
    const Eigen::Matrix3d R = X_NP.rotation();
    x << "  <keyframe>\n    <key name=\"start\" qpos=\"" << Num(X_NP.translation().x()) << " "
      << Num(X_NP.translation().y()) << " " << Num(std::atan2(R(1, 0), R(0, 0)))
      << "\"/>\n  </keyframe>\n";
  }
  x << "</mujoco>\n";
  return x.str();
}

}  // namespace finemotion::sim
