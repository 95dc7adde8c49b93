#include "control/robot_dynamics.h"

// Spatial algebra in body frames (Featherstone, "Rigid Body Dynamics Algorithms", 2008):
// motion vectors are (ω, v) and force vectors (n, f), both at the body origin in body axes.
// Every joint moves about or along its own z axis, so a motion subspace S is a unit vector
// and S·F picks one component: that is most of the speed. World-frame quantities (J0, J̇0 v)
// come from the world poses of the kinematics pass.
//
// CalcJointSpaceModel, the one call a controller makes each step, runs instead in the world
// frame (JointSpaceModelWorld): spatial vectors at W's origin need no frame change between
// a body and its parent, so the CRBA's off-diagonal terms are 6-dots and its composites plain
// sums, and the bias RNEA's accelerations are also J̇0 q̇ for CalcPointKinematics.

#include <cmath>
#include <stdexcept>
#include <string>
#include <type_traits>

#include "control/detail/unchecked_dynamics.h"
#include "geometry/demand.h"

namespace finemotion::control {
namespace {

using Eigen::Matrix3d;
using Eigen::Vector3d;

// A quaternion is accepted when its norm is 1 within this: enough for 9 typed digits, tight
// enough that the rotation matrix it gives is orthonormal to 1e-9.
constexpr double kUnitQuaternionTol = 1e-9;

void CheckVector(const Eigen::Ref<const Eigen::VectorXd>& x, int size, const char* name,
                 const RobotModel& model) {
  if (x.size() != size) {
    throw std::invalid_argument(std::string(name) + " has " + std::to_string(x.size()) +
                                " values; " + model.name + " needs " + std::to_string(size));
  }
  if (!x.allFinite()) {
    throw std::invalid_argument(std::string(name) + " has a non-finite value");
  }
}

void CheckFrame(const RobotModel& model, int frame) {
  if (frame < 0 || frame >= static_cast<int>(model.frames.size())) {
    throw std::invalid_argument("frame index " + std::to_string(frame) + " is not a link of " +
                                model.name);
  }
}

Matrix3d Skew(const Vector3d& v) {
  Matrix3d s;
  s << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return s;
}

// Motion vector of the parent, moved to the child frame (X = (R_PB, p_PB)).
inline void MotionToChild(const Matrix3d& R, const Vector3d& p, const Vector3d& w_P,
                          const Vector3d& v_P, Vector3d& w_B, Vector3d& v_B) {
  w_B.noalias() = R.transpose() * w_P;
  v_B.noalias() = R.transpose() * (v_P + w_P.cross(p));
}

// Force vector of the child, moved to the parent frame.
inline void ForceToParent(const Matrix3d& R, const Vector3d& p, const Vector3d& n_B,
                          const Vector3d& f_B, Vector3d& n_P, Vector3d& f_P) {
  f_P.noalias() = R * f_B;
  n_P.noalias() = R * n_B;
  n_P += p.cross(f_P);
}

inline double SubspaceDot(JointType type, const Vector3d& n, const Vector3d& f) {
  return type == JointType::kRevolute ? n.z() : f.z();
}

// Composite inertia of the child (m, h, I about its origin), moved to the parent frame and
// added to (m_P, h_P, I_P): h' = R h + m p and
// I' = R I Rᵀ − [p]×[R h]× − [R h]×[p]× − m [p]×[p]×, with [a]×[b]× = b aᵀ − (a·b) 1.
inline void AddInertiaToParent(const Matrix3d& R, const Vector3d& p, double m, const Vector3d& h,
                               const Matrix3d& I, double& m_P, Vector3d& h_P, Matrix3d& I_P) {
  const Vector3d Rh = R * h;
  const double p_dot_Rh = p.dot(Rh);
  const double p_dot_p = p.squaredNorm();
  I_P.noalias() += R * I * R.transpose();
  I_P.noalias() -= Rh * p.transpose() + p * Rh.transpose();
  I_P.noalias() -= m * (p * p.transpose());
  I_P.diagonal().array() += 2 * p_dot_Rh + m * p_dot_p;
  h_P += Rh + m * p;
  m_P += m;
}

// Free body: the spatial-inertia parts in W.
struct FreeBodyTerms {
  double m;
  Vector3d h_W;  // m r_c, r_c the centre of mass from B's origin, in W
  Matrix3d I_W;  // inertia about B's origin, in W
};

FreeBodyTerms FreeTerms(const RobotModel& model, const RobotData& data) {
  const Body& body = model.bodies[0];
  const Matrix3d& R = data.R_WB[0];
  return FreeBodyTerms{body.mass, R * body.h, R * body.I_o * R.transpose()};
}

void DemandKinematics(const RobotData& data) {
  FM_DEMAND(data.has_kinematics, "CalcForwardKinematics must run before this call");
}

// Composite mass and first moment of every subtree (no rotational inertia), for g.
void CalcCompositeFirstMoments(const RobotModel& model, RobotData& data) {
  const int n = static_cast<int>(model.bodies.size());
  for (int i = 0; i < n; ++i) {
    data.composite_mass[i] = model.bodies[i].mass;
    data.composite_h[i] = model.bodies[i].h;
  }
  for (int i = n - 1; i >= 0; --i) {
    const int parent = model.bodies[i].parent;
    if (parent < 0) continue;
    data.composite_h[parent] +=
        data.R_PB[i] * data.composite_h[i] + data.composite_mass[i] * data.p_PB[i];
    data.composite_mass[parent] += data.composite_mass[i];
  }
}

// g from the composites: the RNEA with v = v̇ = 0 and the base accelerating by −g gives
// f_i = I_i (0, a) with a the same free vector everywhere, so a subtree's force is its
// composite inertia times (0, a): n = h × a, f = m a.
void GravityFromComposites(const RobotModel& model, RobotData& data) {
  const int n = static_cast<int>(model.bodies.size());
  for (int i = 0; i < n; ++i) {
    const Vector3d a_B = data.R_WB[i].transpose() * (-model.gravity_W);
    const Vector3d& h = data.composite_h[i];
    data.gravity(i) = model.bodies[i].type == JointType::kRevolute
                          ? h.x() * a_B.y() - h.y() * a_B.x()
                          : data.composite_mass[i] * a_B.z();
  }
}

// RNEA over the tree; a0 is the base's linear acceleration (−g for gravity, 0 for b).
// vdot may be null (v̇ = 0).
void Rnea(const RobotModel& model, RobotData& data, const Eigen::Ref<const Eigen::VectorXd>& v,
          const double* vdot, const Vector3d& a0, VectorX& out) {
  const int n = static_cast<int>(model.bodies.size());
  for (int i = 0; i < n; ++i) {
    const Body& body = model.bodies[i];
    Vector3d w_P = Vector3d::Zero(), v_P = Vector3d::Zero(), dw_P = Vector3d::Zero(), dv_P = a0;
    if (body.parent >= 0) {
      w_P = data.v_B[body.parent].head<3>();
      v_P = data.v_B[body.parent].tail<3>();
      dw_P = data.a_B[body.parent].head<3>();
      dv_P = data.a_B[body.parent].tail<3>();
    }
    Vector3d w, vl, dw, dv;
    MotionToChild(data.R_PB[i], data.p_PB[i], w_P, v_P, w, vl);
    MotionToChild(data.R_PB[i], data.p_PB[i], dw_P, dv_P, dw, dv);
    const double qd = v(i);
    const double qdd = vdot != nullptr ? vdot[i] : 0.0;
    if (body.type == JointType::kRevolute) {
      // v × (e_z q̇, 0) = (ω × e_z q̇, v × e_z q̇), with the body's own ω (ω × e_z is the same).
      w.z() += qd;
      dw += Vector3d(w.y() * qd, -w.x() * qd, qdd);
      dv += Vector3d(vl.y() * qd, -vl.x() * qd, 0);
    } else {
      vl.z() += qd;
      dv += Vector3d(w.y() * qd, -w.x() * qd, qdd);
    }
    data.v_B[i] << w, vl;
    data.a_B[i] << dw, dv;
    // f = I a + v ×* (I v), with I (ω, v) = (I_o ω + h × v, m v − h × ω).
    const Vector3d n_a = body.I_o * dw + body.h.cross(dv);
    const Vector3d f_a = body.mass * dv - body.h.cross(dw);
    const Vector3d n_v = body.I_o * w + body.h.cross(vl);
    const Vector3d f_v = body.mass * vl - body.h.cross(w);
    data.f_B[i] << n_a + w.cross(n_v) + vl.cross(f_v), f_a + w.cross(f_v);
  }
  for (int i = n - 1; i >= 0; --i) {
    const Body& body = model.bodies[i];
    const Vector3d n_B = data.f_B[i].head<3>();
    const Vector3d f_B = data.f_B[i].tail<3>();
    out(i) = SubspaceDot(body.type, n_B, f_B);
    if (body.parent >= 0) {
      Vector3d n_P, f_P;
      ForceToParent(data.R_PB[i], data.p_PB[i], n_B, f_B, n_P, f_P);
      data.f_B[body.parent].head<3>() += n_P;
      data.f_B[body.parent].tail<3>() += f_P;
    }
  }
}

void MassMatrixTree(const RobotModel& model, RobotData& data) {
  const int n = static_cast<int>(model.bodies.size());
  for (int i = 0; i < n; ++i) {
    data.composite_mass[i] = model.bodies[i].mass;
    data.composite_h[i] = model.bodies[i].h;
    data.composite_I[i] = model.bodies[i].I_o;
  }
  for (int i = n - 1; i >= 0; --i) {
    const Body& body = model.bodies[i];
    const Vector3d& h = data.composite_h[i];
    // F = I_c S: revolute S = (e_z, 0) → (I e_z, −h × e_z); prismatic S = (0, e_z) →
    // (h × e_z, m e_z).
    Vector3d n_F, f_F;
    if (body.type == JointType::kRevolute) {
      n_F = data.composite_I[i].col(2);
      f_F = Vector3d(-h.y(), h.x(), 0);
    } else {
      n_F = Vector3d(h.y(), -h.x(), 0);
      f_F = Vector3d(0, 0, data.composite_mass[i]);
    }
    data.mass_matrix(i, i) = SubspaceDot(body.type, n_F, f_F);
    for (int j = i; model.bodies[j].parent >= 0;) {
      Vector3d n_P, f_P;
      ForceToParent(data.R_PB[j], data.p_PB[j], n_F, f_F, n_P, f_P);
      n_F = n_P;
      f_F = f_P;
      j = model.bodies[j].parent;
      const double a = SubspaceDot(model.bodies[j].type, n_F, f_F);
      data.mass_matrix(i, j) = a;
      data.mass_matrix(j, i) = a;
    }
    if (body.parent >= 0) {
      AddInertiaToParent(data.R_PB[i], data.p_PB[i], data.composite_mass[i], h, data.composite_I[i],
                         data.composite_mass[body.parent], data.composite_h[body.parent],
                         data.composite_I[body.parent]);
    }
  }
}

// A spatial inertia about W's origin, in W, as the 10 scalars of RobotData::composite_W:
// mass, first moment h = m c, rotational inertia. Scalars on purpose: the backward pass adds
// a child's composite into its parent's right before reading that, and scalar stores forward
// to scalar loads (Eigen's mixed packet/scalar accesses of 3-vectors stall there).
enum InertiaEntry { kMass, kHx, kHy, kHz, kIxx, kIyy, kIzz, kIxy, kIxz, kIyz, kInertiaEntries };
using SpatialInertia = std::array<double, kInertiaEntries>;
static_assert(std::is_same_v<SpatialInertia, decltype(RobotData::composite_W)::value_type>);

// I x for a motion vector x = (ω, v): (I ω + h × v, m v − h × ω).
EIGEN_STRONG_INLINE void InertiaTimes(const SpatialInertia& I, const double* x, double* out) {
  const double hx = I[kHx], hy = I[kHy], hz = I[kHz];
  const double wx = x[0], wy = x[1], wz = x[2], vx = x[3], vy = x[4], vz = x[5];
  out[0] = I[kIxx] * wx + I[kIxy] * wy + I[kIxz] * wz + (hy * vz - hz * vy);
  out[1] = I[kIxy] * wx + I[kIyy] * wy + I[kIyz] * wz + (hz * vx - hx * vz);
  out[2] = I[kIxz] * wx + I[kIyz] * wy + I[kIzz] * wz + (hx * vy - hy * vx);
  out[3] = I[kMass] * vx - (hy * wz - hz * wy);
  out[4] = I[kMass] * vy - (hz * wx - hx * wz);
  out[5] = I[kMass] * vz - (hx * wy - hy * wx);
}

EIGEN_STRONG_INLINE double Dot6(const double* a, const double* b) {
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + a[3] * b[3] + a[4] * b[4] + a[5] * b[5];
}

// The body's inertia about W's origin, in W: h = R h_B + m o and the parallel-axis move of
// AddInertiaToParent, I = R I_o Rᵀ − [o]×[R h_B]× − [R h_B]×[o]× − m [o]×[o]×.
//
// With h_W = R h_B + m o, the off-diagonal terms Rh oᵀ + o Rhᵀ + m o oᵀ are h_W oᵀ + o Rhᵀ:
// two products per entry instead of four.
SpatialInertia BodyInertiaInWorld(const Body& body, const Matrix3d& R, const Vector3d& o) {
  const double m = body.mass;
  const Vector3d Rh = R * body.h;
  const Vector3d h = Rh + m * o;
  const Matrix3d T = R * body.I_o;
  const double diag = 2 * o.dot(Rh) + m * o.squaredNorm();
  auto entry = [&](int a, int b) {
    return T.row(a).dot(R.row(b)) - (h(a) * o(b) + o(a) * Rh(b)) + (a == b ? diag : 0.0);
  };
  return SpatialInertia{m,           h.x(),       h.y(),       h.z(),       entry(0, 0),
                        entry(1, 1), entry(2, 2), entry(0, 1), entry(0, 2), entry(1, 2)};
}

// The joint-space model of a tree in the world frame: every spatial quantity is at W's origin
// in W, so no pass changes frames. Forward, per body (FK ran): the motion subspace S_i (from
// the joint axis z_i through the origin o_i), the body's inertia moved to W once, and the
// RNEA of b (v̇ = 0, no gravity): v_i = v_parent + S_i q̇_i, a_i = a_parent + v_i × S_i q̇_i,
// f_i = I_i a_i + v_i ×* I_i v_i. Backward: b_i = S_i · f_i with f summed into the parent;
// the CRBA, whose composite inertias are then plain sums, F_i = I_i^c S_i and
// A_ij = S_j · F_i along the ancestors j; and g_i = S_i · I_i^c (0, −g) from the same
// composites (the RNEA with v = v̇ = 0 and the base accelerating by −g).
void JointSpaceModelWorld(const RobotModel& model, const Eigen::Ref<const Eigen::VectorXd>& v,
                          RobotData& data) {
  const int n = static_cast<int>(model.bodies.size());
  for (int i = 0; i < n; ++i) {
    const Body& body = model.bodies[i];
    const Matrix3d& R = data.R_WB[i];
    const Vector3d& o = data.p_WB[i];
    double* S = data.S_W[i].data();
    const double zx = R(0, 2), zy = R(1, 2), zz = R(2, 2);
    if (body.type == JointType::kRevolute) {
      S[0] = zx, S[1] = zy, S[2] = zz;
      S[3] = o.y() * zz - o.z() * zy, S[4] = o.z() * zx - o.x() * zz;
      S[5] = o.x() * zy - o.y() * zx;
    } else {
      S[0] = S[1] = S[2] = 0;
      S[3] = zx, S[4] = zy, S[5] = zz;
    }
    const SpatialInertia& I = data.composite_W[i] = BodyInertiaInWorld(body, R, o);
    // RNEA forward pass.
    const double qd = v(i);
    double* vel = data.v_W[i].data();
    double* acc = data.a_W[i].data();
    double s[6];  // S q̇
    for (int k = 0; k < 6; ++k) s[k] = S[k] * qd;
    if (body.parent < 0) {
      for (int k = 0; k < 6; ++k) vel[k] = s[k], acc[k] = 0;  // v × S q̇ = S q̇ × S q̇ = 0
    } else {
      const double* vp = data.v_W[body.parent].data();
      const double* ap = data.a_W[body.parent].data();
      for (int k = 0; k < 6; ++k) vel[k] = vp[k] + s[k];
      // a = a_parent + v × S q̇, with (ω, v) × (ω', v') = (ω × ω', ω × v' + v × ω').
      acc[0] = ap[0] + vel[1] * s[2] - vel[2] * s[1];
      acc[1] = ap[1] + vel[2] * s[0] - vel[0] * s[2];
      acc[2] = ap[2] + vel[0] * s[1] - vel[1] * s[0];
      acc[3] = ap[3] + (vel[1] * s[5] - vel[2] * s[4]) + (vel[4] * s[2] - vel[5] * s[1]);
      acc[4] = ap[4] + (vel[2] * s[3] - vel[0] * s[5]) + (vel[5] * s[0] - vel[3] * s[2]);
      acc[5] = ap[5] + (vel[0] * s[4] - vel[1] * s[3]) + (vel[3] * s[1] - vel[4] * s[0]);
    }
    double Iv[6];
    InertiaTimes(I, vel, Iv);
    double* f = data.f_W[i].data();
    InertiaTimes(I, acc, f);
    // f += v ×* (n, f'), with (ω, v) ×* (n, f') = (ω × n + v × f', ω × f').
    f[0] += (vel[1] * Iv[2] - vel[2] * Iv[1]) + (vel[4] * Iv[5] - vel[5] * Iv[4]);
    f[1] += (vel[2] * Iv[0] - vel[0] * Iv[2]) + (vel[5] * Iv[3] - vel[3] * Iv[5]);
    f[2] += (vel[0] * Iv[1] - vel[1] * Iv[0]) + (vel[3] * Iv[4] - vel[4] * Iv[3]);
    f[3] += vel[1] * Iv[5] - vel[2] * Iv[4];
    f[4] += vel[2] * Iv[3] - vel[0] * Iv[5];
    f[5] += vel[0] * Iv[4] - vel[1] * Iv[3];
  }
  // Gravity as the base's linear acceleration, −g.
  const double a0[3] = {-model.gravity_W.x(), -model.gravity_W.y(), -model.gravity_W.z()};
  double* A = data.mass_matrix.data();
  const int ld = static_cast<int>(data.mass_matrix.rows());
  for (int i = n - 1; i >= 0; --i) {
    const int parent = model.bodies[i].parent;
    const double* S = data.S_W[i].data();
    const SpatialInertia& Ic = data.composite_W[i];
    // RNEA backward pass.
    const double* f = data.f_W[i].data();
    data.bias(i) = Dot6(S, f);
    // Gravity: the composite's force for the acceleration (0, a), a = −g, which is
    // (h × a, m a): InertiaTimes with ω = 0 written out (the compiler may not drop the
    // products with zero, which are NaN for an infinite inertia).
    const double fg[6] = {Ic[kHy] * a0[2] - Ic[kHz] * a0[1],
                          Ic[kHz] * a0[0] - Ic[kHx] * a0[2],
                          Ic[kHx] * a0[1] - Ic[kHy] * a0[0],
                          Ic[kMass] * a0[0],
                          Ic[kMass] * a0[1],
                          Ic[kMass] * a0[2]};
    data.gravity(i) = Dot6(S, fg);
    // CRBA: the composite inertia times S, projected on S_i and each ancestor's S_j.
    double F[6];
    InertiaTimes(Ic, S, F);
    A[i + i * ld] = Dot6(S, F);
    for (int j = parent; j >= 0; j = model.bodies[j].parent) {
      const double a = Dot6(data.S_W[j].data(), F);
      A[i + j * ld] = a;
      A[j + i * ld] = a;
    }
    if (parent >= 0) {
      double* fp = data.f_W[parent].data();
      for (int k = 0; k < 6; ++k) fp[k] += f[k];
      SpatialInertia& Ip = data.composite_W[parent];
      for (int k = 0; k < kInertiaEntries; ++k) Ip[k] += Ic[k];
    }
  }
  data.world_v = v;
  data.has_world_motion = true;
}

void FreeMassMatrix(const RobotModel& model, RobotData& data) {
  const FreeBodyTerms t = FreeTerms(model, data);
  data.mass_matrix.setZero();
  data.mass_matrix.topLeftCorner<3, 3>().diagonal().setConstant(t.m);
  data.mass_matrix.topRightCorner<3, 3>() = -Skew(t.h_W);
  data.mass_matrix.bottomLeftCorner<3, 3>() = Skew(t.h_W);
  data.mass_matrix.bottomRightCorner<3, 3>() = t.I_W;
}

}  // namespace

RobotData MakeData(const RobotModel& model) {
  FM_DEMAND(model.nv >= 0 && model.nv <= kMaxDof, "model has more than kMaxDof velocities");
  FM_DEMAND(static_cast<int>(model.bodies.size()) <= kMaxDof, "model has more than kMaxDof bodies");
  RobotData data;
  data.nv = model.nv;
  for (int i = 0; i < kMaxDof; ++i) {
    data.R_PB[i].setIdentity();
    data.p_PB[i].setZero();
    data.R_WB[i].setIdentity();
    data.p_WB[i].setZero();
    data.v_B[i].setZero();
    data.a_B[i].setZero();
    data.f_B[i].setZero();
    data.composite_mass[i] = 0;
    data.composite_h[i].setZero();
    data.composite_I[i].setZero();
    data.S_W[i].setZero();
    data.v_W[i].setZero();
    data.a_W[i].setZero();
    data.f_W[i].setZero();
    data.composite_W[i].fill(0);
  }
  data.world_v.setZero(model.nv);
  data.mass_matrix.setZero(model.nv, model.nv);
  data.bias.setZero(model.nv);
  data.gravity.setZero(model.nv);
  data.tau.setZero(model.nv);
  return data;
}

void CalcForwardKinematics(const RobotModel& model, const Eigen::Ref<const Eigen::VectorXd>& q,
                           RobotData& data) {
  CheckVector(q, model.nq, "q", model);
  detail::ForwardKinematicsUnchecked(model, q, data);
}

void detail::ForwardKinematicsUnchecked(const RobotModel& model,
                                        const Eigen::Ref<const Eigen::VectorXd>& q,
                                        RobotData& data) {
  FM_DEMAND(data.nv == model.nv, "RobotData was made for another model");
  data.has_world_motion = false;  // a_W, v_W belong to the previous q
  if (model.kind == RobotKind::kFreeBody) {
    const Eigen::Quaterniond quat(q(3), q(4), q(5), q(6));
    if (std::abs(quat.norm() - 1) > kUnitQuaternionTol) {
      throw std::invalid_argument("q: the quaternion (w x y z) of " + model.name +
                                  " must have norm 1");
    }
    data.R_WB[0] = data.R_PB[0] = quat.toRotationMatrix();
    data.p_WB[0] = data.p_PB[0] = q.head<3>();
    data.has_kinematics = true;
    return;
  }
  const int n = static_cast<int>(model.bodies.size());
  for (int i = 0; i < n; ++i) {
    const Body& body = model.bodies[i];
    Matrix3d& R = data.R_PB[i];
    if (body.type == JointType::kRevolute) {
      const double c = std::cos(q(i));
      const double s = std::sin(q(i));
      R.col(0) = c * body.R_PJ.col(0) + s * body.R_PJ.col(1);
      R.col(1) = c * body.R_PJ.col(1) - s * body.R_PJ.col(0);
      R.col(2) = body.R_PJ.col(2);
      data.p_PB[i] = body.p_PJ;
    } else {
      R = body.R_PJ;
      data.p_PB[i] = body.p_PJ + q(i) * body.R_PJ.col(2);
    }
    if (body.parent < 0) {
      data.R_WB[i] = R;
      data.p_WB[i] = data.p_PB[i];
    } else {
      data.R_WB[i].noalias() = data.R_WB[body.parent] * R;
      data.p_WB[i] = data.p_WB[body.parent];
      data.p_WB[i].noalias() += data.R_WB[body.parent] * data.p_PB[i];
    }
  }
  data.has_kinematics = true;
}

Eigen::Isometry3d CalcLinkPose(const RobotModel& model, const RobotData& data, int frame) {
  CheckFrame(model, frame);
  const LinkFrame& link = model.frames[frame];
  Eigen::Isometry3d X_WL = Eigen::Isometry3d::Identity();
  X_WL.linear() = link.R_BL;
  X_WL.translation() = link.p_BL;
  if (link.body >= 0) {
    DemandKinematics(data);
    // X_WB X_BL by its blocks (an Isometry product is a call to a 4 × 4 kernel).
    const Matrix3d& R_WB = data.R_WB[link.body];
    X_WL.linear().noalias() = R_WB * link.R_BL;
    X_WL.translation().noalias() = R_WB * link.p_BL;
    X_WL.translation() += data.p_WB[link.body];
  }
  return X_WL;
}

namespace {

// True when data's world-frame velocities and accelerations were computed for this q̇ (the
// same values, bit for bit) at the current kinematics.
bool HasWorldMotionFor(const RobotModel& model, const RobotData& data, const double* v) {
  if (!data.has_world_motion || model.kind != RobotKind::kTree) return false;
  for (int i = 0; i < model.nv; ++i) {
    if (data.world_v(i) != v[i]) return false;
  }
  return true;
}

// J0 and J̇0 v at P in one walk along the link's ancestors (either output may be null): the
// world-frame recursion keeps ω, α (angular velocity and acceleration of the body) and the
// velocity and acceleration of its origin, all with v̇ = 0; J's columns come from the same
// axes and origins. Arguments are checked by the callers.
void PointKinematics(const RobotModel& model, const RobotData& data, const LinkFrame& link,
                     const Vector3d& p_WP, const double* v, Jacobian* J, Vector6* jdot_v) {
  if (jdot_v != nullptr) jdot_v->setZero();
  if (J != nullptr) {
    // Zero only the columns off the link's path (none for a chain's tip): a whole-matrix
    // setZero of a runtime-sized J is a memset call.
    J->resize(6, model.nv);
    std::array<bool, kMaxDof> on_path{};
    for (int j = link.body; j >= 0 && model.kind == RobotKind::kTree; j = model.bodies[j].parent) {
      on_path[j] = true;
    }
    for (int j = 0; j < model.nv; ++j) {
      if (!on_path[j]) J->col(j).setZero();
    }
  }
  if (link.body < 0) return;  // a frame fixed to the base does not move
  if (model.kind == RobotKind::kFreeBody) {
    const Vector3d r = p_WP - data.p_WB[0];
    if (J != nullptr) {
      J->block<3, 3>(0, 0).setIdentity();
      J->block<3, 3>(0, 3) = -Skew(r);
      J->block<3, 3>(3, 3).setIdentity();
    }
    if (jdot_v != nullptr) {
      const Vector3d w(v[3], v[4], v[5]);
      jdot_v->head<3>() = w.cross(w.cross(r));
    }
    return;
  }
  if (jdot_v != nullptr && HasWorldMotionFor(model, data, v)) {
    // CalcJointSpaceModel's forward pass already holds the body's spatial velocity (ω, v_O)
    // and velocity-product acceleration (α, a_O) at W's origin: the point's classical
    // acceleration is a_O + α × P + ω × (v_O + ω × P). J's columns are one cross each.
    const int k = link.body;
    if (J != nullptr) {
      for (int j = k; j >= 0; j = model.bodies[j].parent) {
        const Vector3d z = data.R_WB[j].col(2);
        if (model.bodies[j].type == JointType::kRevolute) {
          J->col(j) << z.cross(p_WP - data.p_WB[j]), z;
        } else {
          J->col(j) << z, Vector3d::Zero();
        }
      }
    }
    const Vector3d w = data.v_W[k].head<3>();
    const Vector3d alpha = data.a_W[k].head<3>();
    const Vector3d v_P = data.v_W[k].tail<3>() + w.cross(p_WP);
    *jdot_v << data.a_W[k].tail<3>() + alpha.cross(p_WP) + w.cross(v_P), alpha;
    return;
  }
  // The ancestors of the link's body, root first.
  std::array<int, kMaxDof> path{};
  int count = 0;
  for (int j = link.body; j >= 0; j = model.bodies[j].parent) path[count++] = j;
  Vector3d w = Vector3d::Zero(), dw = Vector3d::Zero(), o = Vector3d::Zero(), vo = Vector3d::Zero(),
           ao = Vector3d::Zero();
  for (int k = count - 1; k >= 0; --k) {
    const int j = path[k];
    const Vector3d z = data.R_WB[j].col(2);
    const bool revolute = model.bodies[j].type == JointType::kRevolute;
    if (J != nullptr) {
      if (revolute) {
        J->col(j) << z.cross(p_WP - data.p_WB[j]), z;
      } else {
        J->col(j) << z, Vector3d::Zero();
      }
    }
    if (jdot_v == nullptr) continue;
    const Vector3d r = data.p_WB[j] - o;
    ao += dw.cross(r) + w.cross(w.cross(r));
    vo += w.cross(r);
    const double qd = v[j];
    if (revolute) {
      dw += w.cross(z) * qd;  // the axis turns with the parent
      w += z * qd;
    } else {
      ao += 2 * qd * w.cross(z);  // Coriolis of the slide
      vo += z * qd;
    }
    o = data.p_WB[j];
  }
  if (jdot_v != nullptr) {
    const Vector3d r = p_WP - o;
    *jdot_v << ao + dw.cross(r) + w.cross(w.cross(r)), dw;
  }
}

// P in W, after the checks every point query makes.
Vector3d CheckedPoint(const RobotModel& model, const RobotData& data, int frame,
                      const Vector3d& p_LP) {
  CheckFrame(model, frame);
  if (!p_LP.allFinite()) throw std::invalid_argument("point: non-finite value");
  const LinkFrame& link = model.frames[frame];
  if (link.body < 0) return link.p_BL + link.R_BL * p_LP;
  DemandKinematics(data);
  return data.p_WB[link.body] + data.R_WB[link.body] * (link.p_BL + link.R_BL * p_LP);
}

}  // namespace

void CalcJacobian(const RobotModel& model, const RobotData& data, int frame,
                  const Eigen::Vector3d& p_LP, Jacobian& J) {
  const Vector3d p_WP = CheckedPoint(model, data, frame, p_LP);
  PointKinematics(model, data, model.frames[frame], p_WP, nullptr, &J, nullptr);
}

Vector6 CalcJacobianDotTimesV(const RobotModel& model, RobotData& data, int frame,
                              const Eigen::Vector3d& p_LP,
                              const Eigen::Ref<const Eigen::VectorXd>& v) {
  const Vector3d p_WP = CheckedPoint(model, data, frame, p_LP);
  CheckVector(v, model.nv, "v", model);
  Vector6 result;
  PointKinematics(model, data, model.frames[frame], p_WP, v.data(), nullptr, &result);
  return result;
}

void CalcPointKinematics(const RobotModel& model, const RobotData& data, int frame,
                         const Eigen::Vector3d& p_LP, const Eigen::Ref<const Eigen::VectorXd>& v,
                         Jacobian& J, Vector6& jdot_v, Eigen::Vector3d& p_WP) {
  CheckVector(v, model.nv, "v", model);
  detail::PointKinematicsUnchecked(model, data, frame, p_LP, v, J, jdot_v, p_WP);
}

void detail::PointKinematicsUnchecked(const RobotModel& model, const RobotData& data, int frame,
                                      const Eigen::Vector3d& p_LP,
                                      const Eigen::Ref<const Eigen::VectorXd>& v, Jacobian& J,
                                      Vector6& jdot_v, Eigen::Vector3d& p_WP) {
  p_WP = CheckedPoint(model, data, frame, p_LP);
  PointKinematics(model, data, model.frames[frame], p_WP, v.data(), &J, &jdot_v);
}

void CalcMassMatrix(const RobotModel& model, RobotData& data) {
  DemandKinematics(data);
  if (model.kind == RobotKind::kFreeBody) {
    FreeMassMatrix(model, data);
    return;
  }
  MassMatrixTree(model, data);
}

void CalcBias(const RobotModel& model, RobotData& data,
              const Eigen::Ref<const Eigen::VectorXd>& v) {
  CheckVector(v, model.nv, "v", model);
  DemandKinematics(data);
  if (model.kind == RobotKind::kFreeBody) {
    const FreeBodyTerms t = FreeTerms(model, data);
    const Vector3d w = v.tail<3>();
    // Euler's equations about the body-fixed point B: f = ω × (ω × h), τ = ω × (I_B ω).
    data.bias << w.cross(w.cross(t.h_W)), w.cross(t.I_W * w);
    return;
  }
  Rnea(model, data, v, nullptr, Vector3d::Zero(), data.bias);
}

void CalcGravity(const RobotModel& model, RobotData& data) {
  DemandKinematics(data);
  if (model.kind == RobotKind::kFreeBody) {
    const FreeBodyTerms t = FreeTerms(model, data);
    data.gravity << -t.m * model.gravity_W, t.h_W.cross(-model.gravity_W);
    return;
  }
  CalcCompositeFirstMoments(model, data);
  GravityFromComposites(model, data);
}

void CalcInverseDynamics(const RobotModel& model, RobotData& data,
                         const Eigen::Ref<const Eigen::VectorXd>& v,
                         const Eigen::Ref<const Eigen::VectorXd>& vdot) {
  CheckVector(v, model.nv, "v", model);
  CheckVector(vdot, model.nv, "vdot", model);
  DemandKinematics(data);
  if (model.kind == RobotKind::kFreeBody) {
    FreeMassMatrix(model, data);
    CalcBias(model, data, v);
    CalcGravity(model, data);
    data.tau.noalias() = data.mass_matrix * vdot;
    data.tau += data.bias + data.gravity;
    return;
  }
  Rnea(model, data, v, vdot.data(), -model.gravity_W, data.tau);
}

void CalcJointSpaceModel(const RobotModel& model, const Eigen::Ref<const Eigen::VectorXd>& q,
                         const Eigen::Ref<const Eigen::VectorXd>& v, RobotData& data) {
  CheckVector(v, model.nv, "v", model);
  CheckVector(q, model.nq, "q", model);
  detail::JointSpaceModelUnchecked(model, q, v, data);
}

void detail::JointSpaceModelUnchecked(const RobotModel& model,
                                      const Eigen::Ref<const Eigen::VectorXd>& q,
                                      const Eigen::Ref<const Eigen::VectorXd>& v, RobotData& data) {
  ForwardKinematicsUnchecked(model, q, data);
  if (model.kind == RobotKind::kFreeBody) {
    FreeMassMatrix(model, data);
    CalcBias(model, data, v);
    CalcGravity(model, data);
    return;
  }
  JointSpaceModelWorld(model, v, data);  // FK ran above: A, b and g in two passes
}

void IntegrateConfiguration(const RobotModel& model, const Eigen::Ref<const Eigen::VectorXd>& q,
                            const Eigen::Ref<const Eigen::VectorXd>& v, double dt,
                            Eigen::Ref<Eigen::VectorXd> q_next) {
  CheckVector(q, model.nq, "q", model);
  CheckVector(v, model.nv, "v", model);
  if (q_next.size() != model.nq) {
    throw std::invalid_argument("q_next has " + std::to_string(q_next.size()) + " values; " +
                                model.name + " needs " + std::to_string(model.nq));
  }
  if (model.kind != RobotKind::kFreeBody) {
    q_next = q + dt * v;
    return;
  }
  const Eigen::Quaterniond quat(q(3), q(4), q(5), q(6));
  const Vector3d w = v.tail<3>();
  const double rate = w.norm();
  const Eigen::Quaterniond turn = rate > 0  // dt may be negative (a backward step)
                                      ? Eigen::Quaterniond(Eigen::AngleAxisd(rate * dt, w / rate))
                                      : Eigen::Quaterniond::Identity();
  const Eigen::Quaterniond next = (turn * quat).normalized();  // ω is in W: pre-multiply
  q_next.head<3>() = q.head<3>() + dt * v.head<3>();
  q_next(3) = next.w();
  q_next(4) = next.x();
  q_next(5) = next.y();
  q_next(6) = next.z();
}

}  // namespace finemotion::control
