// `finemotion robot` end to end: the JSON contract, the two-link URDF against the textbook
// closed forms (through the binary), text output, and bad input → exit 2 with one line.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>

#include "tests/cli/cli_fixture.h"

namespace finemotion::test_support {
namespace {

using ::testing::HasSubstr;

// JSON numbers print with round-trip precision; the closed forms are a few products.
constexpr double kClosedFormTol = 1e-12;

class RobotCliTest : public CliTest {};

TEST_F(RobotCliTest, JsonKeysAreTheContract) {
  const CliResult r =
      Run("robot arm7 --q \"0.1 -0.3 0.2 -2 0.1 1.7 0.8\" --qd \"0.1 0 0 0.2 0 0 0\" --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto doc = nlohmann::json::parse(r.out);
  for (const char* key : {"format",  "robot",    "source",         "dof",         "nq",
                          "planar",  "joints",   "gravity_vector", "q",           "qd",
                          "link",    "point",    "point_world",    "mass_matrix", "bias",
                          "gravity", "jacobian", "task_space",     "singular",    "lambda"}) {
    EXPECT_TRUE(doc.contains(key)) << key;
  }
  EXPECT_EQ(doc["format"], "finemotion.robot/1");
  EXPECT_EQ(doc["dof"], 7);
  EXPECT_EQ(doc["mass_matrix"].size(), 7u);
  EXPECT_EQ(doc["jacobian"].size(), 6u);
  EXPECT_EQ(doc["jacobian"][0].size(), 7u);
  EXPECT_EQ(doc["singular"], false);
  EXPECT_EQ(doc["lambda"].size(), 6u);
}

TEST_F(RobotCliTest, TwoLinkUrdfReproducesTheTextbook) {
  const double q1 = 30 * M_PI / 180, q2 = 60 * M_PI / 180;
  const CliResult r =
      Run("robot data/robots/two_link_planar.urdf --q \"30 deg, 60 deg\" --link tip --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto doc = nlohmann::json::parse(r.out);
  const double l1 = 1.0, l2 = 0.8, m1 = 2.0, m2 = 1.5, I1 = 0.05, I2 = 0.02, g = 9.81;
  const double c2 = std::cos(q2);
  const auto& A = doc["mass_matrix"];
  EXPECT_NEAR(A[0][0].get<double>(),
              I1 + I2 + m1 * l1 * l1 + m2 * (l1 * l1 + l2 * l2 + 2 * l1 * l2 * c2), kClosedFormTol);
  EXPECT_NEAR(A[0][1].get<double>(), I2 + m2 * (l2 * l2 + l1 * l2 * c2), kClosedFormTol);
  EXPECT_NEAR(A[1][1].get<double>(), I2 + m2 * l2 * l2, kClosedFormTol);
  EXPECT_NEAR(doc["gravity"][0].get<double>(),
              (m1 + m2) * g * l1 * std::cos(q1) + m2 * g * l2 * std::cos(q1 + q2), kClosedFormTol);
  EXPECT_NEAR(doc["gravity"][1].get<double>(), m2 * g * l2 * std::cos(q1 + q2), kClosedFormTol);
  const auto& J = doc["jacobian"];
  EXPECT_NEAR(J[0][0].get<double>(), -l1 * std::sin(q1) - l2 * std::sin(q1 + q2), kClosedFormTol);
  EXPECT_NEAR(J[1][1].get<double>(), l2 * std::cos(q1 + q2), kClosedFormTol);
  EXPECT_NEAR(J[5][0].get<double>(), 1.0, kClosedFormTol);
  EXPECT_EQ(doc["planar"], true);
  EXPECT_EQ(doc["task_space"].size(), 3u);
  // Planar 2 DOF in a 3-dimensional task space (x, y, θ): never invertible.
  EXPECT_EQ(doc["singular"], true);
  EXPECT_TRUE(doc["lambda"].is_null());
}

TEST_F(RobotCliTest, SingularWristIsReportedNotNaN) {
  // PUMA 560 with q5 = 0: axes 4 and 6 line up.
  const CliResult r = Run("robot puma560 --q \"0 0.5 -1 0 0 0\" --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto doc = nlohmann::json::parse(r.out);
  EXPECT_EQ(doc["singular"], true);
  EXPECT_TRUE(doc["lambda"].is_null());
}

TEST_F(RobotCliTest, TextOutputHasUnits) {
  const CliResult r = Run("robot planar3r --q \"10 deg, 20 deg, 30 deg\"");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("mass matrix A(q)"));
  EXPECT_THAT(r.out, HasSubstr("N m"));
  EXPECT_THAT(r.out, HasSubstr("task-space inertia Lambda (3 x 3"));
}

TEST_F(RobotCliTest, FreeBodyTakesAQuaternion) {
  const CliResult r = Run("robot free --q \"0 0 0.1 1 0 0 0\" --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto doc = nlohmann::json::parse(r.out);
  EXPECT_EQ(doc["nq"], 7);
  EXPECT_EQ(doc["dof"], 6);
  EXPECT_EQ(doc["singular"], false);
}

TEST_F(RobotCliTest, BadInputExitsTwoWithOneLine) {
  struct Case {
    std::string args, expected;
  };
  const std::vector<Case> cases = {
      {"robot arm7 --q \"0 0 0\"", "--q"},
      {"robot arm7 --q \"0 0 0 0 0 0 nan\"", "--q"},
      {"robot arm7 --q \"0 0 0 0 0 0 0\" --link hand", "--link"},
      {"robot arm7 --q \"0 0 0 0 0 0 0\" --point \"1 2\"", "--point"},
      {"robot arm7 --q \"0 0 0 0 0 0 0\" --qd \"1\"", "--qd"},
      {"robot arm7 --q \"0 0 0 0 0 0 0\" --gravity \"0 0 x\"", "--gravity"},
      {"robot free --q \"0 0 0 2 0 0 0\"", "unit quaternion"},
      {"robot nosuchrobot --q \"0\"", "neither a built-in robot"},
      {"robot missing.urdf --q \"0\"", "missing.urdf: file not found"},
  };
  for (const Case& c : cases) {
    const CliResult r = Run(c.args);
    EXPECT_EQ(r.exit_code, 2) << c.args << "\n" << r.err;
    EXPECT_THAT(r.err, HasSubstr(c.expected)) << c.args;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << c.args << "\n" << r.err;
  }
}

TEST_F(RobotCliTest, UnsupportedUrdfNamesTheElement) {
  const auto path = WriteTask("float.urdf", R"(<?xml version="1.0"?>
<robot name="r"><link name="base"/>
<link name="a"><inertial><mass value="1"/><inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial></link>
<joint name="free_joint" type="floating"><parent link="base"/><child link="a"/></joint>
</robot>)");
  const CliResult r = Run("robot '" + path.string() + "' --q \"0\"");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("joint 'free_joint': type floating is not supported"));
}

}  // namespace
}  // namespace finemotion::test_support
