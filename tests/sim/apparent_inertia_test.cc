// The apparent inertia at the peg against closed forms (the peg alone: a cylinder and a planar
// lamina), against the dense textbook formula (the arm),
// and against the physical law that holding the peg never makes it lighter: Λ_arm ⪰ Λ_peg,
// so every diagonal entry of the arm's Λ0 is at least the peg's.

#include "sim/apparent_inertia.h"

#include <gtest/gtest.h>

#include <Eigen/LU>
#include <string>

#include "control/robot_dynamics.h"
#include "control/robot_loader.h"
#include "io/task_loader.h"
#include "sim/arm_plant.h"
#include "sim/free_body.h"

namespace finemotion::sim {
namespace {

io::Task LoadShippedTask(const std::string& name) {
  return io::LoadTask(std::string(FINEMOTION_SOURCE_DIR) + "/data/tasks/" + name);
}

// Every built-in arm, with a shipped task of its dimension.
struct ArmCase {
  const char* robot;
  const char* task;
};
constexpr ArmCase kArms[] = {{"arm7", "cylinder_peg_in_hole.yaml"},
                             {"puma560", "cylinder_peg_in_hole.yaml"},
                             {"planar3r", "planar_peg_in_hole.yaml"}};

TEST(ApparentInertia, ThePegAloneIsTheClosedFormOfItsSpatialInertia) {
  const io::Task task = LoadShippedTask("cylinder_peg_in_hole.yaml");
  const ApparentInertia a =
      ApparentInertiaAtPeg(StandardMount(control::LoadRobot("arm7"), task), task);
  const double m = task.peg.mass, r = task.peg.radius, L = task.peg.length, h = L / 2;
  const double I_xy = m * (3 * r * r + L * L) / 12;  // about the centre of mass
  // The diagonal of the spatial inertia at the tip's centre P, h below the centre of mass:
  // the mass along every axis, and the parallel-axis moments about P.
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(a.peg_mass(i), m, 1e-12 * m);
  EXPECT_NEAR(a.peg_rotational.x(), I_xy + m * h * h, 1e-12 * I_xy);
  EXPECT_NEAR(a.peg_rotational.y(), I_xy + m * h * h, 1e-12 * I_xy);
  EXPECT_NEAR(a.peg_rotational.z(), m * r * r / 2, 1e-12 * m * r * r);
}

TEST(ApparentInertia, APlanarPegFillsOnlyItsPlane) {
  const io::Task task = LoadShippedTask("planar_peg_in_hole.yaml");
  const ApparentInertia a =
      ApparentInertiaAtPeg(StandardMount(control::LoadRobot("planar3r"), task), task);
  const double m = task.peg.mass, w = 2 * task.peg.radius, L = task.peg.length, h = L / 2;
  const double I = m * (w * w + L * L) / 12;
  EXPECT_NEAR(a.peg_mass.x(), m, 1e-12 * m);
  EXPECT_NEAR(a.peg_mass.y(), m, 1e-12 * m);
  EXPECT_NEAR(a.peg_rotational.z(), I + m * h * h, 1e-12 * I);
  EXPECT_EQ(a.peg_mass.z(), 0);
  EXPECT_EQ(a.arm_mass.z(), 0);
  EXPECT_EQ(a.arm_rotational.x(), 0);
  EXPECT_EQ(a.arm_rotational.y(), 0);
}

// The arm's figures (the controller's factored, scaled LDLᵀ of J0 A⁻¹ J0ᵀ) against the
// textbook formula written densely: Λ0 = (J0 A⁻¹ J0ᵀ)⁻¹ with Eigen's inverses.
TEST(ApparentInertia, TheArmIsTheDenseInverseOfItsInverseInertia) {
  const io::Task task = LoadShippedTask("cylinder_peg_in_hole.yaml");
  for (const char* robot : {"arm7", "puma560"}) {
    SCOPED_TRACE(robot);
    const ArmMount mount = StandardMount(control::LoadRobot(robot), task);
    const ApparentInertia a = ApparentInertiaAtPeg(mount, task);
    const control::RobotModel model =
        MountPeg(mount.robot, mount.X_NB, mount.X_EP, MakePegBody(task.peg, 3));
    control::RobotData data = control::MakeData(model);
    control::CalcJointSpaceModel(model, mount.q_seed, control::VectorX::Zero(model.nv), data);
    control::Jacobian J(6, model.nv);
    control::CalcJacobian(model, data, model.tip_frame, Eigen::Vector3d::Zero(), J);
    const Eigen::MatrixXd A = data.mass_matrix;
    const Eigen::MatrixXd J0 = J;
    const Eigen::MatrixXd lambda = (J0 * A.inverse() * J0.transpose()).inverse();
    for (int i = 0; i < 3; ++i) {
      EXPECT_NEAR(a.arm_mass(i), lambda(i, i), 1e-9 * a.arm_mass(i));
      EXPECT_NEAR(a.arm_rotational(i), lambda(i + 3, i + 3), 1e-9 * a.arm_rotational(i));
    }
  }
}

TEST(ApparentInertia, HoldingThePegNeverMakesItLighter) {
  for (const ArmCase& c : kArms) {
    SCOPED_TRACE(c.robot);
    const io::Task task = LoadShippedTask(c.task);
    const ApparentInertia a =
        ApparentInertiaAtPeg(StandardMount(control::LoadRobot(c.robot), task), task);
    for (int i = 0; i < 3; ++i) {
      EXPECT_GE(a.arm_mass(i), a.peg_mass(i) * (1 - 1e-12));
      EXPECT_GE(a.arm_rotational(i), a.peg_rotational(i) * (1 - 1e-12));
    }
    // Strictly heavier along the insertion axis: the links move with the peg.
    const int up = task.dimension == 2 ? 1 : 2;
    EXPECT_GT(a.arm_mass(up), 1.5 * a.peg_mass(up));
  }
}

// Near a singularity the inertia along the direction the arm is losing grows without bound;
// clear of one it stays of the order of the links' masses. The ready postures must stand
// clear: along the insertion axis the peg meets less than the whole arm's mass. (puma560's
// former posture, 2.7° from its elbow singularity, met 1770 kg against its 23.5 kg.)
TEST(ApparentInertia, TheReadyPosturesStandClearOfSingularities) {
  for (const ArmCase& c : kArms) {
    SCOPED_TRACE(c.robot);
    const io::Task task = LoadShippedTask(c.task);
    const control::RobotModel robot = control::LoadRobot(c.robot);
    double total = task.peg.mass;
    for (const control::Body& body : robot.bodies) total += body.mass;
    const ApparentInertia a = ApparentInertiaAtPeg(StandardMount(robot, task), task);
    EXPECT_LT(a.arm_mass(task.dimension == 2 ? 1 : 2), total);
  }
}

}  // namespace
}  // namespace finemotion::sim
