#include "sim/rollout.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "contact/analytic_contact.h"
#include "control/plan_file.h"
#include "sim/arm_plant.h"
#include "sim/mujoco_plant.h"

namespace finemotion::sim {
namespace {

// The hole (base) axis: y in the plane, z in space.
Eigen::Vector3d Axis(int dimension) {
  return dimension == 2 ? Eigen::Vector3d::UnitY() : Eigen::Vector3d::UnitZ();
}

double Lateral(const Eigen::Vector3d& p, int dimension) {
  return dimension == 2 ? std::abs(p.x()) : std::hypot(p.x(), p.y());
}

double TiltOf(const Eigen::Matrix3d& R_TP, int dimension) {
  const Eigen::Vector3d axis = Axis(dimension);
  const double c = std::clamp((R_TP * axis).dot(axis), -1.0, 1.0);
  return std::acos(c);
}

}  // namespace

std::string_view ToString(Engine engine) { return engine == Engine::kMujoco ? "mujoco" : "native"; }

std::optional<Engine> ParseEngine(std::string_view name) {
  if (name == "native") return Engine::kNative;
  if (name == "mujoco") return Engine::kMujoco;
  return std::nullopt;
}

namespace {

// The plant a rollout drives, with what its trace and its truth read (in N unless named).
class RolloutPlant {
 public:
  virtual ~RolloutPlant() = default;
  virtual control::Plant& plant() = 0;
  virtual Eigen::Isometry3d X_NP() const = 0;
  virtual Eigen::Vector3d v_NP() const = 0;  // velocity of P's origin
  virtual Eigen::Vector3d w_N() const = 0;
  virtual const contact::Wrench& contact_wrench_P_N() const = 0;
  virtual std::string_view contact_state() const = 0;
  virtual double max_contact_force() const = 0;
  virtual int failed_solves() const = 0;
  virtual double max_penetration() const { return 0; }
};

class FreeRollout final : public RolloutPlant {
 public:
  FreeRollout(const io::Task& task, const RolloutOptions& options,
              const Eigen::Isometry3d& X_NP_start)
      : scene_(task, SceneOptionsOf(options)),
        plant_(AtRest(scene_, X_NP_start), options.plant, options.seed) {}
  control::Plant& plant() override { return plant_; }
  Eigen::Isometry3d X_NP() const override { return scene_.state_N().X_HP(); }
  Eigen::Vector3d v_NP() const override {
    const FreeBodyState s = scene_.state_N();
    return s.v_HCm_H - s.w_HP_H.cross(s.q_HP * scene_.body().body().p_PCm);
  }
  Eigen::Vector3d w_N() const override { return scene_.state_N().w_HP_H; }
  const contact::Wrench& contact_wrench_P_N() const override { return plant_.contact_wrench_P_N(); }
  std::string_view contact_state() const override { return plant_.contact_state(); }
  double max_contact_force() const override { return plant_.max_contact_force(); }
  int failed_solves() const override { return plant_.failed_solves(); }
  const RigidBodyParams& body() const { return scene_.body().body(); }

 private:
  // The scene with the peg put at rest at X_NP (before the plant reads its start state).
  static Scene& AtRest(Scene& scene, const Eigen::Isometry3d& X_NP) {
    scene.Reset(FreeBodyState::AtRest(X_NP));
    return scene;
  }
  static SceneOptions SceneOptionsOf(const RolloutOptions& options) {
    SceneOptions s;
    s.mu = options.mu;
    s.X_NT = options.X_NT;
    return s;
  }
  Scene scene_;
  FreeBodyPlant plant_;
};

class MujocoRollout final : public RolloutPlant {
 public:
  MujocoRollout(const io::Task& task, const RolloutOptions& options,
                const Eigen::Isometry3d& X_NP_start, double mu)
      : plant_(task, options.X_NT, mu, X_NP_start, PlantOptionsOf(options), options.seed) {}
  control::Plant& plant() override { return plant_; }
  Eigen::Isometry3d X_NP() const override { return plant_.X_NP(); }
  Eigen::Vector3d v_NP() const override { return plant_.v_NP(); }
  Eigen::Vector3d w_N() const override { return plant_.w_N(); }
  const contact::Wrench& contact_wrench_P_N() const override { return plant_.contact_wrench_P_N(); }
  std::string_view contact_state() const override { return plant_.contact_state(); }
  double max_contact_force() const override { return plant_.max_contact_force(); }
  int failed_solves() const override { return plant_.failed_solves(); }
  double max_penetration() const override { return plant_.max_penetration(); }

 private:
  static MujocoPlantOptions PlantOptionsOf(const RolloutOptions& options) {
    MujocoPlantOptions m;
    m.sensor = options.plant.sensor;
    m.p_PS = options.plant.p_PS;
    m.R_PS = options.plant.R_PS;
    m.arm = options.arm;
    return m;
  }
  MujocoPlant plant_;
};

class ArmRollout final : public RolloutPlant {
 public:
  ArmRollout(control::RobotModel model, const io::Task& task, const RolloutOptions& options,
             const control::VectorX& q0, double mu)
      : plant_(std::move(model), std::make_shared<contact::AnalyticContact>(task), options.X_NT,
               MakePegBody(task.peg, task.dimension).bounding_radius, q0, ArmOptionsOf(options, mu),
               options.seed),
        X_NT_(options.X_NT) {}
  control::Plant& plant() override { return plant_; }
  Eigen::Isometry3d X_NP() const override { return X_NT_ * plant_.X_TP(); }
  Eigen::Vector3d v_NP() const override { return Twist().head<3>(); }
  Eigen::Vector3d w_N() const override { return Twist().tail<3>(); }
  const contact::Wrench& contact_wrench_P_N() const override { return plant_.contact_wrench_P_N(); }
  std::string_view contact_state() const override { return plant_.contact_state(); }
  double max_contact_force() const override { return plant_.max_contact_force(); }
  int failed_solves() const override { return plant_.failed_solves(); }

 private:
  static ArmPlantOptions ArmOptionsOf(const RolloutOptions& options, double mu) {
    ArmPlantOptions a;
    a.mu = mu;
    a.sim_step = options.plant.sim_step;
    a.sensor = options.plant.sensor;
    a.p_PS = options.plant.p_PS;
    a.R_PS = options.plant.R_PS;
    return a;
  }
  control::Vector6 Twist() const { return PegTwist(plant_.model(), plant_.q(), plant_.v(), data_); }
  ArmPlant plant_;
  Eigen::Isometry3d X_NT_;
  mutable control::RobotData data_ = control::MakeData(plant_.model());  // Twist's buffers
};

}  // namespace

RolloutResult RunRollout(const io::Task& task, const control::Plan& plan,
                         const RolloutOptions& options) {
  control::ValidatePlanForTask(plan, task);
  const int dim = task.dimension;
  Eigen::Isometry3d X_NP_start = Eigen::Isometry3d::Identity();
  if (options.X_NP_start) {
    X_NP_start = *options.X_NP_start;
  } else {
    X_NP_start.translation() = options.start_height * Axis(dim);
  }
  const double mu = options.mu.value_or(0.5 * (task.friction.low + task.friction.high));
  RigidBodyParams estimate = MakePegBody(task.peg, dim);
  estimate.mass *= options.estimate_mass_scale;
  estimate.inertia_P *= options.estimate_mass_scale;
  estimate.p_PCm += options.estimate_com_offset;

  control::HybridControllerOptions controller_options;
  controller_options.p_LS = options.plant.p_PS;
  controller_options.R_LS = options.plant.R_PS;
  std::unique_ptr<RolloutPlant> world;
  control::RobotModel estimate_model;
  if (options.arm) {
    // The same arm, start configuration and controller model on either engine (MuJoCo's
    // export puts the peg at X_NP_start by the same SolvePegPose from the same seed).
    const ArmMount& mount = *options.arm;
    const control::RobotModel truth =
        MountPeg(mount.robot, mount.X_NB, mount.X_EP, MakePegBody(task.peg, dim));
    const control::VectorX q0 = SolvePegPose(truth, X_NP_start, mount.q_seed);
    estimate_model = MountPeg(mount.robot, mount.X_NB, mount.X_EP, estimate);
    if (estimate_model.nv > estimate_model.TaskDimension()) {
      controller_options.posture = q0;  // the redundant arm keeps its start posture
      controller_options.posture_kp = mount.posture_kp;
      controller_options.posture_kv = mount.posture_kv;
    }
    if (options.engine == Engine::kMujoco) {
      world = std::make_unique<MujocoRollout>(task, options, X_NP_start, mu);
    } else {
      world = std::make_unique<ArmRollout>(truth, task, options, q0, mu);
    }
  } else if (options.engine == Engine::kMujoco) {
    world = std::make_unique<MujocoRollout>(task, options, X_NP_start, mu);
    estimate_model = MakeFreeBodyModel(estimate);
  } else {
    world = std::make_unique<FreeRollout>(task, options, X_NP_start);
    estimate_model = MakeFreeBodyModel(estimate);
  }
  control::PlanExecutor executor(plan, estimate_model, controller_options);

  RolloutResult result;
  // Stacking: where the peg's origin was (in T) when it first touched the base.
  std::optional<Eigen::Vector3d> first_contact_T;
  const Eigen::Isometry3d X_TN = options.X_NT.inverse();
  const auto observe = [&](const control::PlantReading& reading, const control::VectorX&) {
    if (!first_contact_T && world->contact_state() != "none") {
      first_contact_T = X_TN * world->X_NP().translation();
    }
    if (!options.record_trace) return;
    const control::HybridStepSummary& s = executor.controller().summary();
    const Eigen::Isometry3d X_NP = world->X_NP();
    TraceSample sample;
    sample.time = reading.time;
    sample.p_NP = X_NP.translation();
    sample.R_NP = X_NP.linear();
    sample.w = world->w_N();
    sample.v_NP = world->v_NP();
    sample.p_NO = s.p_WO;
    if (s.command.size() == 6) {
      sample.command_O = s.command;
    } else if (s.command.size() == 3) {
      sample.command_O << s.command(0), s.command(1), 0, 0, 0, s.command(2);
    }
    const contact::Wrench& cw = world->contact_wrench_P_N();
    sample.contact_O << cw.force, cw.moment + (sample.p_NP - s.p_WO).cross(cw.force);
    sample.sensed_O = s.sensed_wrench_O;
    sample.phase = executor.phase();
    sample.contact_state = world->contact_state();
    result.trace.push_back(sample);
  };
  result.execution = control::RunPlan(executor, world->plant(), observe);
  const control::ExecutionResult& run = result.execution;

  for (const control::PhaseVisit& visit : run.phases) {
    result.phases.push_back(plan.phases[visit.phase].name);
  }
  result.time = run.time;
  result.max_force = world->max_contact_force();
  result.failed_solves = world->failed_solves();
  result.max_penetration = world->max_penetration();
  result.detail = run.detail;

  // The truth, in the true hole frame.
  const Eigen::Isometry3d X_TP = X_TN * world->X_NP();
  const Eigen::Matrix3d R_TP = X_TP.linear();
  const Eigen::Vector3d p_TP = X_TP.translation();
  const Eigen::Vector3d axis = Axis(dim);
  result.final_tilt = TiltOf(R_TP, dim);
  const std::string_view state = world->contact_state();
  if (task.kind == io::TaskKind::kPegInHole) {
    result.final_depth = -p_TP.dot(axis);
  } else if (first_contact_T) {
    const Eigen::Vector3d slide = p_TP - *first_contact_T;
    result.final_sliding = (slide - slide.dot(axis) * axis).norm();
  }
  using control::FailureReason;
  if (run.status != control::ExecutionStatus::kSucceeded) {
    result.success = false;
    result.reason = run.reason;
    // A plan that gave up where the truth shows the peg never entered the hole (or never
    // reached the base) missed it, whatever the plan believed (a stop on the top surface
    // looks like a jam to the force sensor).
    const bool stuck = run.reason == FailureReason::kJammed ||
                       run.reason == FailureReason::kWedged ||
                       run.reason == FailureReason::kTimeout;
    const bool outside = task.kind == io::TaskKind::kPegInHole
                             ? !(result.final_depth > 0 && Lateral(p_TP, dim) < task.hole->radius)
                             : !first_contact_T.has_value();
    if (stuck && outside) {
      result.reason = FailureReason::kMissed;
      result.detail += "; the truth: the peg is not in the hole, missed";
    }
    return result;
  }
  // The plan says success: does the truth agree?
  if (task.kind == io::TaskKind::kPegInHole) {
    const bool inside = result.final_depth > 0 && Lateral(p_TP, dim) < task.hole->radius;
    if (!inside) {
      result.reason = FailureReason::kMissed;
    } else if (result.final_depth >= plan.success.depth && result.final_tilt <= plan.success.tilt) {
      result.success = true;
    } else {
      result.reason = state == "two_point" ? FailureReason::kWedged : FailureReason::kJammed;
    }
  } else {
    const bool on_base = state != "none" && Lateral(p_TP, dim) < task.base->radius;
    if (!on_base) {
      result.reason = FailureReason::kMissed;
    } else if (result.final_sliding > plan.success.sliding) {
      result.reason = FailureReason::kSlipped;
    } else if (result.final_tilt > plan.success.flush_tilt) {
      result.reason = FailureReason::kJammed;
    } else {
      result.success = true;
    }
  }
  if (!result.success) {
    result.detail += "; the truth disagrees: " + std::string(control::ToString(result.reason));
  }
  return result;
}

}  // namespace finemotion::sim
