// The real-time path allocates nothing: every Calc* call on a prepared RobotData, counted
// by replacing the global operator new in this test binary (its own executable, so the
// replacement touches no other test). MakeData and the loaders may allocate; they run
// before counting starts.

#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <limits>
#include <new>
#include <string>

#include "control/hybrid_controller.h"
#include "control/robot_dynamics.h"
#include "control/robot_loader.h"

namespace {
std::atomic<long> g_allocations{0};
std::atomic<bool> g_counting{false};
}  // namespace

// The replacements pair malloc with free on purpose. GCC 12 at -O1 (the sanitizer build)
// inlines them into gtest's `new TestClass` and then warns that a pointer from operator new
// reaches free (-Wmismatched-new-delete), which is exactly the pairing replaced here.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
void* operator new(std::size_t size) {
  if (g_counting.load(std::memory_order_relaxed)) g_allocations.fetch_add(1);
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t size) { return operator new(size); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
#pragma GCC diagnostic pop

namespace finemotion::control {
namespace {

long CountAllocations(const auto& work) {
  g_allocations = 0;
  g_counting = true;
  work();
  g_counting = false;
  return g_allocations.load();
}

TEST(Allocation, CountingWorks) {
  // The counter itself must see an allocation, or the zero below would prove nothing.
  // (Through a volatile pointer: a new/delete pair may otherwise be elided.)
  static int* volatile sink = nullptr;
  EXPECT_GT(CountAllocations([] {
              sink = new int(3);
              delete sink;
            }),
            0);
}

TEST(Allocation, CalcCallsDoNotAllocate) {
  for (const char* name : {"arm7", "puma560", "planar3r", "free", "free2d"}) {
    const RobotModel model = LoadRobot(name);
    RobotData data = MakeData(model);
    // Fixed-size inputs, as a controller holds them: no heap on the caller's side either.
    VectorX q = VectorX::Constant(model.nq, 0.3);
    if (model.kind == RobotKind::kFreeBody) q.tail<4>() = Eigen::Vector4d(0.5, 0.5, 0.5, 0.5);
    const VectorX v = VectorX::Constant(model.nv, -0.4);
    const VectorX vdot = VectorX::Constant(model.nv, 0.2);
    Jacobian J;
    J.resize(6, model.nv);
    Vector6 jdot_v;
    VectorX q_next(model.nq);
    const long count = CountAllocations([&] {
      CalcJointSpaceModel(model, q, v, data);
      CalcForwardKinematics(model, q, data);
      CalcMassMatrix(model, data);
      CalcBias(model, data, v);
      CalcGravity(model, data);
      CalcInverseDynamics(model, data, v, vdot);
      CalcJacobian(model, data, model.tip_frame, Eigen::Vector3d(0.1, 0, 0.05), J);
      jdot_v = CalcJacobianDotTimesV(model, data, model.tip_frame, Eigen::Vector3d::Zero(), v);
      (void)CalcLinkPose(model, data, model.tip_frame);
      IntegrateConfiguration(model, q, v, 1e-3, q_next);
    });
    EXPECT_EQ(count, 0) << name;
    EXPECT_TRUE(data.mass_matrix.allFinite() && jdot_v.allFinite()) << name;
  }
}

TEST(Allocation, HybridControllerStepDoesNotAllocate) {
  // The whole control step: joint-space model, the task rules, the operational-space model
  // at O, the law, the null-space posture, the limits; also on the
  // regularised path (PUMA wrist singularity, q5 = 0) and the fault path.
  for (const char* name : {"arm7", "puma560", "planar3r", "free", "free2d"}) {
    const RobotModel model = LoadRobot(name);
    HybridControllerOptions options;
    options.max_joint_torque = VectorX::Constant(model.nv, 50.0);
    if (model.kind == RobotKind::kTree) {
      options.posture = VectorX::Zero(model.nq);
      options.posture_kp = 5;
    }
    HybridController controller(model, options);
    TaskSpecification task;
    task.reference_point.p_LO0 = Eigen::Vector3d(0.0, 0.03, 0.0);
    task.sigma_f = Eigen::Vector3d(1, 0, 1);
    task.sigma_tau = Eigen::Vector3d(1, 1, 0);
    task.force_frame.kind = FrameRule::Kind::kObjectFixed;
    task.position.kind = VectorTrajectory::Kind::kMinimumJerk;
    task.position.end = Eigen::Vector3d(0.1, 0.2, 0);
    task.position.duration = 1;
    task.force.start = Eigen::Vector3d(0, -5, 0);
    controller.SetTask(task);
    VectorX q = VectorX::Constant(model.nq, 0.3);
    if (model.kind == RobotKind::kFreeBody) q.tail<4>() = Eigen::Vector4d(0.5, 0.5, 0.5, 0.5);
    VectorX q_singular = q;
    if (std::string(name) == "puma560") q_singular(4) = 0;
    const VectorX v = VectorX::Constant(model.nv, -0.4);
    Vector6 wrench = Vector6::Constant(0.5);
    VectorX tau(model.nv);
    Vector6 bad = wrench;
    bad(0) = std::numeric_limits<double>::quiet_NaN();
    const long count = CountAllocations([&] {
      for (int k = 0; k < 10; ++k) controller.Step(k * 1e-3, q, v, wrench, tau);
      controller.Step(0.02, q_singular, v, wrench, tau);
      controller.Step(0.03, q, v, bad, tau);
      controller.Reset();
      controller.Step(0.04, q, v, wrench, tau);
    });
    EXPECT_EQ(count, 0) << name;
    EXPECT_TRUE(tau.allFinite()) << name;
  }
}

}  // namespace
}  // namespace finemotion::control
