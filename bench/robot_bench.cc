// Robot model, one evaluation: kinematics + basic Jacobian at the tip + A + b + g, ours
// (control/robot_dynamics.h) beside the same through KDL (ChainFkSolverPos_recursive,
// ChainJntToJacSolver, ChainDynParam), on the same chain built from the same constants.
// The controller's budget (DESIGN.md: < 1 µs for model + operational-space model + law on
// arm7) starts here.

#include <benchmark/benchmark.h>

#include <kdl/chaindynparam.hpp>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainjnttojacsolver.hpp>
#include <random>

#include "control/robot_dynamics.h"
#include "control/robot_loader.h"
#include "tests/control/kdl_chain.h"

namespace {

using namespace finemotion;

// A fixed set of states visited in turn, so that neither side sees one state only.
constexpr int kStates = 64;

std::vector<Eigen::VectorXd> States(int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-2.5, 2.5);
  std::vector<Eigen::VectorXd> states(kStates, Eigen::VectorXd(n));
  for (auto& s : states) {
    for (int i = 0; i < n; ++i) s(i) = u(rng);
  }
  return states;
}

void BM_RobotModel(benchmark::State& state, const char* robot) {
  const control::RobotModel model = control::LoadRobot(robot);
  control::RobotData data = control::MakeData(model);
  const auto qs = States(model.nv, 1);
  const auto qds = States(model.nv, 2);
  std::vector<control::VectorX> q(qs.begin(), qs.end()), qd(qds.begin(), qds.end());
  control::Jacobian J;
  int k = 0;
  for (auto _ : state) {
    control::CalcJointSpaceModel(model, q[k], qd[k], data);
    control::CalcJacobian(model, data, model.tip_frame, Eigen::Vector3d::Zero(), J);
    benchmark::DoNotOptimize(data.mass_matrix.data());
    benchmark::DoNotOptimize(J.data());
    k = (k + 1) % kStates;
  }
}

void BM_RobotModelKdl(benchmark::State& state, const char* robot) {
  const control::RobotModel model = control::LoadRobot(robot);
  const KDL::Chain chain = test_support::MakeKdlChain(model);
  const KDL::Vector gravity(model.gravity_W.x(), model.gravity_W.y(), model.gravity_W.z());
  KDL::ChainDynParam dyn(chain, gravity);
  KDL::ChainJntToJacSolver jac_solver(chain);
  KDL::ChainFkSolverPos_recursive fk_solver(chain);
  const int n = model.nv;
  const auto qs = States(n, 1);
  const auto qds = States(n, 2);
  std::vector<KDL::JntArray> q(kStates, KDL::JntArray(n)), qd(kStates, KDL::JntArray(n));
  for (int s = 0; s < kStates; ++s) {
    q[s].data = qs[s];
    qd[s].data = qds[s];
  }
  KDL::JntSpaceInertiaMatrix M(n);
  KDL::JntArray coriolis(n), grav(n);
  KDL::Jacobian J(n);
  KDL::Frame tip;
  int k = 0;
  for (auto _ : state) {
    fk_solver.JntToCart(q[k], tip);
    jac_solver.JntToJac(q[k], J);
    dyn.JntToMass(q[k], M);
    dyn.JntToCoriolis(q[k], qd[k], coriolis);
    dyn.JntToGravity(q[k], grav);
    benchmark::DoNotOptimize(M.data.data());
    benchmark::DoNotOptimize(J.data.data());
    benchmark::DoNotOptimize(coriolis.data.data());
    benchmark::DoNotOptimize(grav.data.data());
    k = (k + 1) % kStates;
  }
}

BENCHMARK_CAPTURE(BM_RobotModel, puma560, "puma560")->Name("BM_RobotModel/puma560");
BENCHMARK_CAPTURE(BM_RobotModel, arm7, "arm7")->Name("BM_RobotModel/arm7");
BENCHMARK_CAPTURE(BM_RobotModelKdl, puma560, "puma560")->Name("BM_RobotModelKdl/puma560");
BENCHMARK_CAPTURE(BM_RobotModelKdl, arm7, "arm7")->Name("BM_RobotModelKdl/arm7");

}  // namespace
