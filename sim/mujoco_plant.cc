#include "sim/mujoco_plant.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <vector>

#include "contact/contact_state.h"
#include "sim/arm_plant.h"
#include "sim/free_body.h"
#include "sim/free_body_plant.h"
#include "sim/mjcf_export.h"

#if FINEMOTION_WITH_MUJOCO
#include <mujoco/mujoco.h>

#include <mutex>
#endif

namespace finemotion::sim {

#if FINEMOTION_WITH_MUJOCO
namespace {

// MuJoCo's contact points of one planar contact lie at the slab's two faces (z = ±r), its
// positions are midpoints between the surfaces, and multiccd's extra points (below) sit up to
// r · 1e-3 off the face's plane (15 um at the stacking peg's 15 mm radius): points within
// 30 um of each other, or of the plane, are one point of one face.
constexpr double kMujocoMergeDistance = 3e-5;  // m
// MuJoCo's multi-point convex collision (multiccd: a cylinder's rim on a box) finds its extra
// points by turning the geoms by 1e-3 rad, and their normals keep that tilt; normals within
// 3 mrad count as one face's, so that a peg standing on its face is a face contact and not
// three points.
constexpr double kMujocoNormalTol = 3e-3;  // rad

// MuJoCo reports warnings through one global hook, and without one prints them and appends
// them to MUJOCO_LOG.TXT in the working folder. This module's hook keeps the last message of
// the calling thread (loading is serialised below; a step's warnings are also counted in
// mjData::warning, which is what the plant reads).
thread_local std::string last_warning;
void KeepWarning(const char* message) { last_warning = message; }

void InstallWarningHook() {
  static std::once_flag once;
  std::call_once(once, [] {
    // A hook someone else installed (a test that catches warnings) stays theirs.
    if (mju_user_warning == nullptr) mju_user_warning = KeepWarning;
  });
}

// mj_loadXML's compiler is not documented as thread-safe in 2.2.2: one load at a time. A load
// costs about a millisecond, a rollout hundreds.
std::mutex load_mutex;

struct Loaded {
  mjModel* model = nullptr;
  std::string message;  // MuJoCo's error, or a warning
};

Loaded Load(const std::string& xml) {
  InstallWarningHook();
  std::lock_guard<std::mutex> lock(load_mutex);
  // mjVFS holds 2000 file slots of names and sizes (hundreds of kilobytes): never on the stack.
  auto vfs = std::make_unique<mjVFS>();
  mj_defaultVFS(vfs.get());
  constexpr const char* kName = "scene.xml";
  Loaded loaded;
  if (mj_makeEmptyFileVFS(vfs.get(), kName, static_cast<int>(xml.size())) != 0) {
    loaded.message = "MuJoCo's virtual file system refused the scene";
    return loaded;
  }
  const int index = mj_findFileVFS(vfs.get(), kName);
  std::memcpy(vfs->filedata[index], xml.data(), xml.size());
  char error[1024] = "";
  last_warning.clear();
  loaded.model = mj_loadXML(kName, vfs.get(), error, sizeof error);
  mj_deleteVFS(vfs.get());
  if (loaded.model == nullptr) {
    loaded.message = error[0] != '\0' ? error : "mj_loadXML failed";
  } else if (error[0] != '\0') {
    loaded.message = error;  // the compiler's warning
  } else if (!last_warning.empty()) {
    loaded.message = last_warning;
  }
  return loaded;
}

}  // namespace

struct MujocoPlant::Mujoco {
  mjModel* m = nullptr;
  mjData* d = nullptr;
  int peg_body = -1;
  int peg_geom = -1;
  ~Mujoco() {
    if (d != nullptr) mj_deleteData(d);
    if (m != nullptr) mj_deleteModel(m);
  }
};

bool MujocoAvailable() { return true; }
std::string MujocoVersion() { return mj_versionString(); }

std::string CheckMjcf(const std::string& xml) {
  Loaded loaded = Load(xml);
  if (loaded.model != nullptr) mj_deleteModel(loaded.model);
  return loaded.message;
}

MujocoPlant::MujocoPlant(const io::Task& task, const Eigen::Isometry3d& X_NT, double mu,
                         const Eigen::Isometry3d& X_NP_start, const MujocoPlantOptions& options,
                         std::uint64_t seed)
    : mj_(std::make_unique<Mujoco>()), options_(options), sensor_(options.sensor, seed) {
  planar_ = task.dimension == 2;
  p_PCm_ = MakePegBody(task.peg, task.dimension).p_PCm;
  MjcfOptions export_options;
  export_options.X_NT = X_NT;
  export_options.mu = mu;
  export_options.X_NP_start = X_NP_start;
  export_options.p_PS = options.p_PS;
  export_options.R_PS = options.R_PS;
  export_options.timestep = options.timestep;
  export_options.ring_segments = options.ring_segments;
  export_options.comments = false;
  export_options.arm = options.arm;
  if (options.arm) {
    arm_model_ = MountPeg(options.arm->robot, options.arm->X_NB, options.arm->X_EP,
                          MakePegBody(task.peg, task.dimension));
    arm_data_ = control::MakeData(*arm_model_);
  }
  Loaded loaded = Load(ExportMjcf(task, export_options));
  if (loaded.model == nullptr) {
    throw std::invalid_argument("MuJoCo refused the scene: " + loaded.message);
  }
  mj_->m = loaded.model;
  mj_->d = mj_makeData(mj_->m);
  mj_->peg_body = mj_name2id(mj_->m, mjOBJ_BODY, "peg");
  mj_->peg_geom = mj_name2id(mj_->m, mjOBJ_GEOM, "peg");
  // Planar: the start pose; an arm: the joint coordinates that put the peg there.
  if (mj_->m->nkey > 0) mj_resetDataKeyframe(mj_->m, mj_->d, 0);
  sensor_.Reset(0, Vector6::Zero());
}

MujocoPlant::~MujocoPlant() = default;

control::Vector6 MujocoPlant::ArmTwist() const {
  return PegTwist(*arm_model_, Eigen::Map<const Eigen::VectorXd>(mj_->d->qpos, arm_model_->nq),
                  Eigen::Map<const Eigen::VectorXd>(mj_->d->qvel, arm_model_->nv), arm_data_);
}

Eigen::Isometry3d MujocoPlant::X_NP() const {
  const mjtNum* q = mj_->d->qpos;
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  if (arm_model_) {
    control::CalcForwardKinematics(*arm_model_,
                                   Eigen::Map<const Eigen::VectorXd>(q, arm_model_->nq), arm_data_);
    return control::CalcLinkPose(*arm_model_, arm_data_, arm_model_->tip_frame);
  }
  if (planar_) {
    X.translation() = Eigen::Vector3d(q[0], q[1], 0);
    X.linear() = Eigen::AngleAxisd(q[2], Eigen::Vector3d::UnitZ()).toRotationMatrix();
  } else {
    X.translation() = Eigen::Vector3d(q[0], q[1], q[2]);
    X.linear() = Eigen::Quaterniond(q[3], q[4], q[5], q[6]).normalized().toRotationMatrix();
  }
  return X;
}

// The free joint's linear velocity is that of the body frame's origin (P) in the world, its
// angular velocity is in the body frame.
Eigen::Vector3d MujocoPlant::v_NP() const {
  if (arm_model_) return ArmTwist().head<3>();
  const mjtNum* v = mj_->d->qvel;
  return planar_ ? Eigen::Vector3d(v[0], v[1], 0) : Eigen::Vector3d(v[0], v[1], v[2]);
}

Eigen::Vector3d MujocoPlant::w_N() const {
  if (arm_model_) return ArmTwist().tail<3>();
  const mjtNum* v = mj_->d->qvel;
  if (planar_) return Eigen::Vector3d(0, 0, v[2]);
  return X_NP().linear() * Eigen::Vector3d(v[3], v[4], v[5]);
}

double MujocoPlant::time() const { return mj_->d->time; }

void MujocoPlant::Read(control::PlantReading& reading) {
  reading.time = mj_->d->time;
  if (arm_model_) {
    reading.q = Eigen::Map<const Eigen::VectorXd>(mj_->d->qpos, arm_model_->nq);
    reading.v = Eigen::Map<const Eigen::VectorXd>(mj_->d->qvel, arm_model_->nv);
  } else if (planar_) {
    reading.q.resize(3);
    reading.v.resize(3);
    for (int i = 0; i < 3; ++i) {
      reading.q(i) = mj_->d->qpos[i];
      reading.v(i) = mj_->d->qvel[i];
    }
  } else {
    reading.q.resize(7);
    reading.v.resize(6);
    for (int i = 0; i < 7; ++i) reading.q(i) = mj_->d->qpos[i];
    reading.v << v_NP(), w_N();
  }
  reading.wrench_S = sensor_.output();
  reading.contact_state = contact_state_;
  if (diverged_) reading.q(0) = std::numeric_limits<double>::quiet_NaN();
}

void MujocoPlant::ReadContacts() {
  const mjModel* m = mj_->m;
  const mjData* d = mj_->d;
  const Eigen::Vector3d p_NP = X_NP().translation();
  // The contacts of the step just taken were found at its start pose: moments about P there.
  contact::Wrench on_peg;
  std::vector<contact::ContactPoint> active;
  penetration_ = 0;
  for (int i = 0; i < d->ncon; ++i) {
    const mjContact& c = d->contact[i];
    if (c.exclude != 0 || c.efc_address < 0) continue;
    const bool peg1 = c.geom1 == mj_->peg_geom, peg2 = c.geom2 == mj_->peg_geom;
    if (!peg1 && !peg2) continue;
    mjtNum f_C[6];
    mj_contactForce(m, d, i, f_C);
    const Eigen::Map<const Eigen::Matrix<mjtNum, 3, 3, Eigen::RowMajor>> frame(c.frame);
    // f_C is the force geom1 exerts on geom2 in the contact frame (rows: normal from geom1 to
    // geom2, two tangents): on the peg with that sign when it is geom2.
    Eigen::Vector3d f = frame.transpose() * Eigen::Vector3d(f_C[0], f_C[1], f_C[2]);
    Eigen::Vector3d n = frame.row(0).transpose();
    if (peg1) {
      f = -f;
      n = -n;
    }
    const Eigen::Vector3d p(c.pos[0], c.pos[1], c.pos[2]);
    on_peg.force += f;
    on_peg.moment += (p - p_NP).cross(f);
    penetration_ = std::max(penetration_, -c.dist);
    if (f_C[0] > 0) {
      contact::ContactPoint point;
      point.p_HC = planar_ ? Eigen::Vector3d(p.x(), p.y(), 0) : p;
      point.nhat_H = n;
      for (const contact::ContactPoint& earlier : active) {
        if (earlier.nhat_H.dot(n) > std::cos(kMujocoNormalTol)) point.nhat_H = earlier.nhat_H;
      }
      active.push_back(point);
    }
  }
  // The contacts were found at the step's start pose and the moments are taken about P's
  // origin after the step, as the native plant does (sim::FreeBodyPlant): the two differ by
  // |v| h, under a micrometre a step.
  max_penetration_ = std::max(max_penetration_, penetration_);
  contact_wrench_P_N_ = on_peg;
  max_contact_force_ = std::max(max_contact_force_, on_peg.force.norm());
  contact_state_ = contact::ToString(
      contact::ClassifyContacts(active, planar_ ? 2 : 3, kMujocoMergeDistance).state);
}

void MujocoPlant::Advance(const Eigen::Ref<const Eigen::VectorXd>& tau, double period) {
  if (diverged_) return;
  if (!tau.allFinite()) {
    diverged_ = true;
    return;
  }
  mjModel* m = mj_->m;
  mjData* d = mj_->d;
  if (tau.size() != m->nv) {
    throw std::invalid_argument("MujocoPlant: " + std::to_string(tau.size()) +
                                " generalized forces for " + std::to_string(m->nv) + " joints");
  }
  const int steps = std::max(1, static_cast<int>(std::lround(period / options_.timestep)));
  // MuJoCo's step is the model's timestep; a period that is not a whole number of them is
  // rounded to the nearest (1 ms at 0.2 ms: exactly five).
  for (int k = 0; k < steps; ++k) {
    if (arm_model_) {
      // A motor per joint, gear 1: the control is the joint torque.
      for (int i = 0; i < m->nu; ++i) d->ctrl[i] = tau(i);
    } else if (planar_) {
      // The joints are P's x, y and the turn about z at P: Γ is their generalized force.
      for (int i = 0; i < 3; ++i) d->qfrc_applied[i] = tau(i);
    } else {
      // Γ is a force at P and a moment about P (in N); MuJoCo applies xfrc_applied at the
      // centre of mass: the same wrench moved there.
      const Eigen::Isometry3d X = X_NP();
      const Eigen::Vector3d f = tau.head<3>();
      const Eigen::Vector3d p_NCm = X * p_PCm_;
      const Eigen::Vector3d m_Cm = tau.segment<3>(3) + (X.translation() - p_NCm).cross(f);
      mjtNum* x = d->xfrc_applied + 6 * mj_->peg_body;
      for (int i = 0; i < 3; ++i) {
        x[i] = f(i);
        x[3 + i] = m_Cm(i);
      }
    }
    const int bad_before = d->warning[mjWARN_BADQACC].number + d->warning[mjWARN_BADQPOS].number +
                           d->warning[mjWARN_BADQVEL].number;
    mj_step(m, d);
    const int bad_after = d->warning[mjWARN_BADQACC].number + d->warning[mjWARN_BADQPOS].number +
                          d->warning[mjWARN_BADQVEL].number;
    bool finite = true;
    double speed2 = 0;
    for (int i = 0; i < m->nv; ++i) finite = finite && std::isfinite(d->qvel[i]);
    if (arm_model_) {
      speed2 = finite ? v_NP().squaredNorm() : 0;
    } else {
      for (int i = 0; i < (planar_ ? 2 : 3); ++i) speed2 += d->qvel[i] * d->qvel[i];
    }
    if (bad_after != bad_before || !finite || std::sqrt(speed2) > kRunawaySpeed) {
      // MuJoCo resets the state itself on a bad acceleration: either way the run is over.
      diverged_ = true;
      return;
    }
    if (d->solver_iter >= m->opt.iterations) ++failed_solves_;
    ReadContacts();
    const Eigen::Isometry3d X = X_NP();
    sensor_.Update(d->time, SensorWrench(contact_wrench_P_N_, X.translation(), X * options_.p_PS,
                                         X.linear() * options_.R_PS));
  }
}

#else  // no MuJoCo in this build

namespace {
[[noreturn]] void NoMujoco() {
  throw std::invalid_argument(
      "this build has no MuJoCo engine (configured with FINEMOTION_WITH_MUJOCO=OFF, or "
      "libmujoco-dev was missing: scripts/setup.sh installs it)");
}
}  // namespace

struct MujocoPlant::Mujoco {};
bool MujocoAvailable() { return false; }
std::string MujocoVersion() { return ""; }
std::string CheckMjcf(const std::string&) { NoMujoco(); }
MujocoPlant::MujocoPlant(const io::Task&, const Eigen::Isometry3d&, double,
                         const Eigen::Isometry3d&, const MujocoPlantOptions& options,
                         std::uint64_t seed)
    : options_(options), sensor_(options.sensor, seed) {
  NoMujoco();
}
MujocoPlant::~MujocoPlant() = default;
Eigen::Isometry3d MujocoPlant::X_NP() const { NoMujoco(); }
Eigen::Vector3d MujocoPlant::v_NP() const { NoMujoco(); }
Eigen::Vector3d MujocoPlant::w_N() const { NoMujoco(); }
double MujocoPlant::time() const { NoMujoco(); }
void MujocoPlant::Read(control::PlantReading&) { NoMujoco(); }
void MujocoPlant::Advance(const Eigen::Ref<const Eigen::VectorXd>&, double) { NoMujoco(); }
void MujocoPlant::ReadContacts() { NoMujoco(); }

#endif

}  // namespace finemotion::sim
