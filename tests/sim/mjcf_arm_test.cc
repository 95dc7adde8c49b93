// The arm in the MJCF export (export-mjcf --robot) against MuJoCo's own dynamics, an
// independent implementation: for every built-in arm on the standard mount, the exported model
// loads without an error or a warning, its start keyframe puts the peg at the start pose, and at
// random joint states MuJoCo's mass matrix (mj_fullM), bias forces (qfrc_bias = C(q, q̇) q̇ +
// g(q)) and peg pose equal control::CalcMassMatrix, CalcBias + CalcGravity and the forward
// kinematics of sim::MountPeg's model, to 1e-9 relative. The standard mount itself: a level
// base, the peg upright at the start pose from the ready posture.

#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <cstring>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "control/robot_dynamics.h"
#include "control/robot_loader.h"
#include "io/task_loader.h"
#include "sim/arm_mount.h"
#include "sim/arm_plant.h"
#include "sim/free_body.h"
#include "sim/mjcf_export.h"
#include "tests/support/mujoco_model_test.h"

namespace finemotion::sim {
namespace {

constexpr double kRelTol = 1e-9;

io::Task Task(const std::string& name) {
  return io::LoadTask(std::string(FINEMOTION_SOURCE_DIR) + "/data/tasks/" + name);
}

struct Case {
  std::string robot;
  std::string task;
};

class MjcfArm : public testing::MujocoModelTest, public ::testing::WithParamInterface<Case> {};

TEST_P(MjcfArm, MujocosJointSpaceModelIsTheControllersModel) {
  const io::Task task = Task(GetParam().task);
  const ArmMount mount = StandardMount(control::LoadRobot(GetParam().robot), task);
  MjcfOptions options;
  options.arm = mount;
  ASSERT_NO_FATAL_FAILURE(Load(ExportMjcf(task, options)));
  const control::RobotModel model =
      MountPeg(mount.robot, mount.X_NB, mount.X_EP, MakePegBody(task.peg, task.dimension));
  ASSERT_EQ(m_->nq, model.nq);
  ASSERT_EQ(m_->nv, model.nv);
  ASSERT_EQ(m_->nu, model.nv);  // a motor per joint
  const int peg = mj_name2id(m_, mjOBJ_BODY, "peg");
  ASSERT_GE(peg, 0);
  control::RobotData data = control::MakeData(model);

  // The keyframe "start": the peg upright, its bottom centre 5 mm above the nominal mouth.
  ASSERT_EQ(m_->nkey, 1);
  mj_resetDataKeyframe(m_, d_, 0);
  mj_forward(m_, d_);
  const Eigen::Vector3d up =
      task.dimension == 2 ? Eigen::Vector3d::UnitY() : Eigen::Vector3d::UnitZ();
  const Eigen::Map<const Eigen::Vector3d> p_start(d_->xpos + 3 * peg);
  EXPECT_LT((p_start - 5e-3 * up).norm(), 1e-9);
  const Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> R_start(d_->xmat + 9 * peg);
  EXPECT_LT((R_start - Eigen::Matrix3d::Identity()).norm(), 1e-8);

  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> angle(-1.5, 1.5), rate(-2, 2);
  for (int trial = 0; trial < 20; ++trial) {
    SCOPED_TRACE(trial);
    Eigen::VectorXd q(model.nq), v(model.nv);
    for (int i = 0; i < model.nq; ++i) q(i) = angle(rng);
    for (int i = 0; i < model.nv; ++i) v(i) = rate(rng);
    for (int i = 0; i < model.nq; ++i) d_->qpos[i] = q(i);
    for (int i = 0; i < model.nv; ++i) d_->qvel[i] = v(i);
    mj_forward(m_, d_);
    std::vector<mjtNum> M(model.nv * model.nv);
    mj_fullM(m_, M.data(), d_->qM);
    control::CalcForwardKinematics(model, q, data);
    control::CalcMassMatrix(model, data);
    control::CalcBias(model, data, v);
    control::CalcGravity(model, data);
    const Eigen::Map<const Eigen::MatrixXd> M_mujoco(M.data(), model.nv, model.nv);
    const Eigen::MatrixXd A = data.mass_matrix;
    EXPECT_LT((M_mujoco - A).norm(), kRelTol * A.norm()) << "MuJoCo\n"
                                                         << M_mujoco << "\nours\n"
                                                         << A;
    const Eigen::Map<const Eigen::VectorXd> bias_mujoco(d_->qfrc_bias, model.nv);
    const Eigen::VectorXd bias = data.bias + data.gravity;
    EXPECT_LT((bias_mujoco - bias).norm(), kRelTol * bias.norm())
        << "MuJoCo " << bias_mujoco.transpose() << "\nours   " << bias.transpose();
    const Eigen::Isometry3d X_NP = control::CalcLinkPose(model, data, model.tip_frame);
    const Eigen::Map<const Eigen::Vector3d> p(d_->xpos + 3 * peg);
    const Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> R(d_->xmat + 9 * peg);
    EXPECT_LT((p - X_NP.translation()).norm(), 1e-12);
    EXPECT_LT((R - X_NP.linear()).norm(), 1e-12);
  }
  // A second of steps under zero torque from the start: no runtime warning (the arm falls, no
  // contact buffer overflows, no bad acceleration).
  mj_resetDataKeyframe(m_, d_, 0);
  for (int i = 0; i < 100; ++i) mj_step(m_, d_);
  EXPECT_EQ(FirstWarning(), "");
}

INSTANTIATE_TEST_SUITE_P(BuiltInArms, MjcfArm,
                         ::testing::Values(Case{"arm7", "cylinder_peg_in_hole.yaml"},
                                           Case{"puma560", "box_peg_in_hole.yaml"},
                                           Case{"planar3r", "planar_peg_in_hole.yaml"}),
                         [](const auto& info) { return info.param.robot; });

// The standard mount: the base level, and the ready posture holding the peg upright at the
// start pose (exactly, for the built-ins: their ready postures point the flange straight down).
TEST(StandardMount, TheBaseIsLevelAndTheReadyPostureHoldsThePegUpright) {
  for (const Case& c :
       {Case{"arm7", "cylinder_peg_in_hole.yaml"}, Case{"puma560", "box_peg_in_hole.yaml"},
        Case{"planar3r", "planar_peg_in_hole.yaml"}}) {
    SCOPED_TRACE(c.robot);
    const io::Task task = Task(c.task);
    const ArmMount mount = StandardMount(control::LoadRobot(c.robot), task);
    EXPECT_TRUE(mount.X_NB.linear().isIdentity(0));
    const control::RobotModel model =
        MountPeg(mount.robot, mount.X_NB, mount.X_EP, MakePegBody(task.peg, task.dimension));
    control::RobotData data = control::MakeData(model);
    control::CalcForwardKinematics(model, mount.q_seed, data);
    const Eigen::Isometry3d X_NP = control::CalcLinkPose(model, data, model.tip_frame);
    const Eigen::Vector3d up =
        task.dimension == 2 ? Eigen::Vector3d::UnitY() : Eigen::Vector3d::UnitZ();
    EXPECT_LT((X_NP.translation() - 5e-3 * up).norm(), 1e-12);
    EXPECT_LT((X_NP.linear() * up - up).norm(), 1e-12);  // the peg's axis straight up
  }
}

TEST(StandardMount, RefusesAnArmOfTheOtherDimension) {
  EXPECT_THROW(StandardMount(control::LoadRobot("arm7"), Task("planar_peg_in_hole.yaml")),
               std::invalid_argument);
  EXPECT_THROW(StandardMount(control::LoadRobot("planar3r"), Task("cylinder_peg_in_hole.yaml")),
               std::invalid_argument);
  EXPECT_THROW(StandardMount(control::LoadRobot("free"), Task("cylinder_peg_in_hole.yaml")),
               std::invalid_argument);
}

}  // namespace
}  // namespace finemotion::sim
