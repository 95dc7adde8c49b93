// Loaders: the hand-written two-link URDF against the textbook closed forms, the DH files
// (standard vs modified give the same PUMA when written both ways), and every error case.

#include "control/robot_loader.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iterator>
#include <string>

#include "control/robot_dynamics.h"
#include "io/input_error.h"
#include "io/task.h"
#include "tests/support/scratch_dir.h"

namespace finemotion::control {
namespace {

using ::testing::HasSubstr;

// The closed forms are a few products of O(1) numbers.
constexpr double kClosedFormTol = 1e-12;

const std::string kTwoLinkPath = FINEMOTION_SOURCE_DIR "/data/robots/two_link_planar.urdf";

TEST(Urdf, TwoLinkPlanarMatchesTheTextbook) {
  const RobotModel model = LoadUrdfFile(kTwoLinkPath);
  ASSERT_EQ(model.nv, 2);
  EXPECT_TRUE(model.planar);
  EXPECT_EQ(model.frames[model.tip_frame].name, "tip");
  // The values written in the file's comment.
  const double l1 = 1.0, l2 = 0.8, m1 = 2.0, m2 = 1.5, I1 = 0.05, I2 = 0.02, g = 9.81;
  RobotData data = MakeData(model);
  for (const auto& [q1, q2] : {std::pair{0.3, 1.1}, std::pair{-2.0, 0.4}, std::pair{1.0, -2.5}}) {
    const Eigen::Vector2d q(q1, q2), qd(0.7, -1.3);
    CalcJointSpaceModel(model, q, qd, data);
    const double c2 = std::cos(q2);
    Eigen::Matrix2d A;
    A(0, 0) = I1 + I2 + m1 * l1 * l1 + m2 * (l1 * l1 + l2 * l2 + 2 * l1 * l2 * c2);
    A(0, 1) = A(1, 0) = I2 + m2 * (l2 * l2 + l1 * l2 * c2);
    A(1, 1) = I2 + m2 * l2 * l2;
    EXPECT_LT((data.mass_matrix - A).cwiseAbs().maxCoeff(), kClosedFormTol);
    const Eigen::Vector2d gravity(
        (m1 + m2) * g * l1 * std::cos(q1) + m2 * g * l2 * std::cos(q1 + q2),
        m2 * g * l2 * std::cos(q1 + q2));
    EXPECT_LT((data.gravity - gravity).cwiseAbs().maxCoeff(), kClosedFormTol);
    // Coriolis and centrifugal: h = m2 l1 l2 sin q2.
    const double h = m2 * l1 * l2 * std::sin(q2);
    const Eigen::Vector2d bias(-h * (2 * qd(0) * qd(1) + qd(1) * qd(1)), h * qd(0) * qd(0));
    EXPECT_LT((data.bias - bias).cwiseAbs().maxCoeff(), kClosedFormTol);
    Jacobian J;
    CalcJacobian(model, data, model.tip_frame, Eigen::Vector3d::Zero(), J);
    Eigen::Matrix<double, 6, 2> expected = Eigen::Matrix<double, 6, 2>::Zero();
    expected(0, 0) = -l1 * std::sin(q1) - l2 * std::sin(q1 + q2);
    expected(0, 1) = -l2 * std::sin(q1 + q2);
    expected(1, 0) = l1 * std::cos(q1) + l2 * std::cos(q1 + q2);
    expected(1, 1) = l2 * std::cos(q1 + q2);
    expected(5, 0) = expected(5, 1) = 1;
    EXPECT_LT((J - expected).cwiseAbs().maxCoeff(), kClosedFormTol);
  }
}

std::string LoadError(const std::string& xml) {
  try {
    ParseUrdf(xml, "bad.urdf");
  } catch (const io::InputError& e) {
    return e.what();
  }
  return "no error";
}

std::string Robot(const std::string& body) {
  return "<?xml version=\"1.0\"?><robot name=\"r\"><link name=\"base\"/>" + body + "</robot>";
}

const std::string kMovingLink =
    "<link name=\"a\"><inertial><mass value=\"1\"/><inertia ixx=\"0.1\" ixy=\"0\" ixz=\"0\" "
    "iyy=\"0.1\" iyz=\"0\" izz=\"0.1\"/></inertial></link>";

std::string Joint(const std::string& name, const std::string& type, const std::string& parent,
                  const std::string& child) {
  return "<joint name=\"" + name + "\" type=\"" + type + "\"><parent link=\"" + parent +
         "\"/><child link=\"" + child +
         "\"/><axis xyz=\"0 0 1\"/><limit lower=\"-1\" upper=\"1\" effort=\"1\" "
         "velocity=\"1\"/></joint>";
}

TEST(Urdf, ErrorsNameTheElement) {
  EXPECT_THAT(LoadError("<robot name=\"r\"><link name=\"a\">"), HasSubstr("not a valid URDF"));
  EXPECT_THAT(LoadError(Robot("<link name=\"a\"/>" + Joint("j1", "revolute", "base", "a"))),
              HasSubstr("link 'a': no <inertial>"));
  EXPECT_THAT(LoadError(Robot(kMovingLink + Joint("j1", "floating", "base", "a"))),
              HasSubstr("joint 'j1': type floating is not supported"));
  EXPECT_THAT(LoadError(Robot(kMovingLink + Joint("j1", "planar", "base", "a"))),
              HasSubstr("joint 'j1': type planar is not supported"));
  // A closed chain: link a would have two parents (refused before urdfdom links the cycle).
  EXPECT_THAT(
      LoadError(Robot(kMovingLink + "<link name=\"b\"/>" + Joint("j1", "revolute", "base", "a") +
                      Joint("j2", "fixed", "a", "b") + Joint("j3", "fixed", "b", "a"))),
      HasSubstr("not a valid URDF: link 'a' is its own ancestor: the joints close a chain"));
  // Two parents without a cycle reach urdfdom, which takes them; the tree builder refuses.
  EXPECT_THAT(
      LoadError(Robot(kMovingLink + "<link name=\"b\"/>" + Joint("j1", "revolute", "base", "a") +
                      Joint("j2", "fixed", "base", "b") + Joint("j3", "fixed", "b", "a"))),
      HasSubstr("joint 'j3': closes a kinematic loop"));
  EXPECT_THAT(LoadError(Robot("<link name=\"b\"/>" + Joint("j1", "fixed", "base", "b"))),
              HasSubstr("no moving joint"));
  // Found with fuzz/urdf_loader_fuzzer.cc: a joint whose child is its parent, or joints that
  // close a chain with no second parent, made urdfdom link a cycle of shared pointers, fail
  // and leak it. Both are refused before urdfdom reads the file; in a comment they are text.
  EXPECT_THAT(LoadError(Robot(kMovingLink + Joint("j1", "revolute", "base", "a") +
                              Joint("side", "continuous", "a", "a"))),
              HasSubstr("bad.urdf: not a valid URDF: joint 'side': its child link 'a' is its "
                        "parent (a URDF is a tree)"));
  EXPECT_THAT(LoadError(Robot(kMovingLink + "<link name=\"b\"/>" +
                              Joint("j1", "revolute", "a", "b") + Joint("j2", "fixed", "b", "a"))),
              HasSubstr("not a valid URDF: link 'a' is its own ancestor"));
  EXPECT_EQ(LoadError(Robot("<!-- " + Joint("x", "fixed", "a", "a") + " -->" + kMovingLink +
                            Joint("j1", "revolute", "base", "a"))),
            "no error");
  // Found with the fuzz target after the first fix, which scanned the text by hand: a CDATA
  // opener inside the XML declaration hid the self-loop from the scan (it skipped to the end
  // of the file) but not from urdfdom's parser. The graph is now read with that very parser.
  EXPECT_THAT(LoadError("<?xml versio<![CDATA[n=\"1.0\"?>\n" +
                        Robot(kMovingLink + Joint("j1", "revolute", "base", "a") +
                              Joint("side", "continuous", "a", "a"))),
              HasSubstr("joint 'side': its child link 'a' is its parent"));
  EXPECT_EQ(LoadError(Robot("<![CDATA[" + Joint("x", "fixed", "a", "a") + "]]>" + kMovingLink +
                            Joint("j1", "revolute", "base", "a"))),
            "no error");
  try {
    LoadUrdfFile("/nonexistent/robot.urdf");
    ADD_FAILURE();
  } catch (const io::InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("/nonexistent/robot.urdf: file not found"));
  }
}

// Found with fuzz/urdf_loader_fuzzer.cc: urdfdom's XML parser recursed once per nested
// element and overflowed the stack on 10^5 of them; a chain of 10^5 fixed links did the same
// in our own tree builder. Both are refused before they can.
TEST(Urdf, DeepNestingAndHugeFilesAreRefusedNotAStackOverflow) {
  std::string nested = "<robot name=\"r\">";
  for (int i = 0; i < 100000; ++i) nested += "<a>";
  for (int i = 0; i < 100000; ++i) nested += "</a>";
  nested += "</robot>";
  EXPECT_THAT(LoadError(nested),
              HasSubstr("bad.urdf: not a valid URDF: elements nested 100001 deep"));

  std::string chain;
  for (int i = 1; i <= 2000; ++i) {
    // Appended: g++ 12 gives a false -Wrestrict on "literal" + std::to_string(...).
    const std::string link = std::string("l").append(std::to_string(i));
    const std::string parent =
        i == 1 ? std::string("base") : std::string("l").append(std::to_string(i - 1));
    chain.append("<link name=\"").append(link).append("\"/>");
    chain += Joint(std::string("j").append(link), "fixed", parent, link);
  }
  EXPECT_THAT(LoadError(Robot(chain)), HasSubstr("bad.urdf: 2001 links: at most 1000"));
}

// urdfdom logs "mass [nan] is not a float" and still returns the model, with the mass 0: the
// loader took it as a massless link (found in tests/cli/bad_input_matrix_test.cc).
TEST(Urdf, AnErrorUrdfdomLogsRejectsTheFile) {
  std::ifstream in(kTwoLinkPath);
  std::string xml((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::size_t at = xml.find("<mass value=\"2\"/>");
  ASSERT_NE(at, std::string::npos);
  xml.replace(at, 18, "<mass value=\"nan\"/>");
  EXPECT_THAT(LoadError(xml), HasSubstr("bad.urdf: not a valid URDF: Inertial: mass [nan] is "
                                        "not a float"));
}

// fuzz/urdf_loader_fuzzer.cc's input, verbatim: its stray 0x80 and 0xff bytes made TinyXML
// (under urdfdom) read past the end of its buffer, a heap-buffer-overflow under ASan. Text that
// is not UTF-8 is refused before it is parsed.
TEST(Urdf, TextThatIsNotUtf8IsRefusedBeforeParsing) {
  const std::string crash(
      "<?xml version=\"1.0\"?>\n<!-- A planar two-link arm in the x-y plane (j\200ints========="
      "==================================================== about z), written by hand for the\n"
      "     textbook check (tests/control/urdf_loader_test.clan<!--ar\">\n />\n  <joint name=\""
      "shoulder\" type=\"revolute\">\n      A12 = I2 + m2 (l2^2\240+ l1 l2 cos q2),  A22 <inert"
      "ial>l2^2\n     and with gravity g along -y\n     \377\377\377\377\377\377\377\377\377"
      "\377\377<?xml version=\"1.0\"?>\n<!-- A planar two-link arm in the x-y plane (j\200ints="
      "============================================================ about z), written by hand f"
      "or the\n     textbook check (tests/control/urdf_loader_test.cc, tests/cli/robot_cli_test"
      ".c\236):\n     l    l2 cos(q1 + q2),  g2 = m2 g l2 cos(q1 + q2). -->\n<robot name=\"twkl"
      "n_oi_plan<!}}}}}}}}}}}}}}}}}}}}}}}}}}}}}}}}}}}}}}}}}}}}}}}--ar\">\n />\n  <joint n\377"
      "\377\377\377\377\377ame=\"shoulder\" type=\"revolute\">\n      A24 = I\" + m2 (l2^2\240+"
      " l1 l2 cos q2),  A22 <inertial>l2\377\377\377\377\377\377\377\377\377\377\377\377\377"
      "\377\377\377\377\377\377\377\377\377\377\377\377\377\377 \350\350\350\350^2\n     and wi"
      "th gravit\350\350",
      957);
  EXPECT_THAT(LoadError(crash), HasSubstr("bad.urdf: not a valid URDF: byte 68 is not UTF-8"));
  EXPECT_THAT(LoadError(Robot(kMovingLink) + std::string(1, '\0')), HasSubstr("is a NUL"));
  EXPECT_THAT(LoadError("<robot name=\"\xc3\"/>"), HasSubstr("byte 13 is not UTF-8"));
  // Well-formed UTF-8 passes on to urdfdom: a link named in Greek.
  EXPECT_EQ(ParseUrdf(Robot(kMovingLink + Joint("\u03b1", "revolute", "base", "a")), "r.urdf").nv,
            1);
}

// What opens no element does not count towards the depth: comments, CDATA, declarations,
// empty-element tags and a '>' inside a quoted value.
TEST(Urdf, MarkupThatOpensNoElementIsNotNesting) {
  std::ifstream in(kTwoLinkPath);
  std::string xml((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::string noise = "<!-- ";
  for (int i = 0; i < 200; ++i) noise += "<x>";
  noise += " --><![CDATA[";
  for (int i = 0; i < 200; ++i) noise += "<y>";
  noise += "]]>";
  for (int i = 0; i < 200; ++i) noise += "<empty note=\"a > b\"/>";
  const std::size_t at = xml.find("<link name=\"base\"/>");
  ASSERT_NE(at, std::string::npos);
  xml.insert(at, noise);
  EXPECT_EQ(ParseUrdf(xml, "noisy.urdf").nv, 2);
}

TEST(Urdf, TreesAndFixedLinksAreSupported) {
  const std::string xml = Robot(kMovingLink + Joint("j1", "revolute", "base", "a") +
                                "<link name=\"b\"><inertial><mass value=\"2\"/><inertia "
                                "ixx=\"0.1\" ixy=\"0\" ixz=\"0\" iyy=\"0.1\" iyz=\"0\" "
                                "izz=\"0.1\"/></inertial></link>" +
                                Joint("j2", "fixed", "a", "b"));
  const RobotModel model = ParseUrdf(xml, "r.urdf");
  EXPECT_EQ(model.nv, 1);
  EXPECT_DOUBLE_EQ(model.bodies[0].mass, 3.0);  // b merged into a
  EXPECT_EQ(model.frames[model.FindFrame("b")].body, 0);
}

std::string DhError(const std::string& yaml) {
  try {
    ParseDhRobot(yaml, "r.yaml");
  } catch (const io::InputError& e) {
    return e.what();
  }
  return "no error";
}

const std::string kDhHead = "finemotion_robot: 1\nname: r\nconvention: modified\nlinks:\n";

TEST(DhFile, ErrorsNameFileLineAndField) {
  EXPECT_THAT(DhError("finemotion_robot: 2\nname: r\n"),
              HasSubstr("not a supported robot format version"));
  EXPECT_THAT(DhError("finemotion_robot: 1\nname: r\nconvention: craig\nlinks: []\n"),
              HasSubstr("r.yaml:3: convention"));
  EXPECT_THAT(DhError(kDhHead + "  - {name: l1, joint: revolute, mass: -1 kg}\n"),
              HasSubstr("links[0].mass: -1 kg must not be negative"));
  EXPECT_THAT(DhError(kDhHead + "  - {name: l1, joint: revolute, mass: 1 kg, com: [0, 0]}\n"),
              HasSubstr("links[0].com: expects 3 numbers"));
  EXPECT_THAT(DhError(kDhHead + "  - {name: l1, joint: ball, mass: 1 kg}\n"),
              HasSubstr("links[0].joint"));
  EXPECT_THAT(DhError(kDhHead + "  - {name: l1, joint: revolute, mass: 1 kg, lenght: 1}\n"),
              HasSubstr("unknown key"));
  EXPECT_THAT(DhError(kDhHead + "  - {name: l1, joint: revolute, mass: 1 kg, inertia: {xx: 1, "
                                "yy: 0.1, zz: 0.1}}\n"),
              HasSubstr("not that of a physical body"));
  EXPECT_THAT(DhError(kDhHead + "  - {name: l1, joint: revolute, mass: 1 kg}\n  - {name: l1, "
                                "joint: revolute, mass: 1 kg}\n"),
              HasSubstr("the name is taken"));
}

// Absurd magnitudes are typos: unchecked, their products overflowed the dynamics (the
// robot command printed infinities, or failed on them with an internal error).
TEST(RobotFiles, AbsurdMagnitudesAreRefused) {
  EXPECT_THAT(DhError(kDhHead + "  - {name: l1, joint: revolute, a: 1e300 m, mass: 1 kg}\n"),
              HasSubstr("r.yaml:5: links[0]: joint 'l1': an offset beyond 10 m"));
  EXPECT_THAT(DhError(kDhHead + "  - {name: l1, joint: revolute, mass: 1e30 kg}\n"),
              HasSubstr("links[0]: link 'l1': a mass beyond 10000 kg"));
  EXPECT_THAT(DhError("finemotion_robot: 1\nname: r\nconvention: standard\ngravity: [0, 0, "
                      "1e308]\nlinks:\n  - {name: l1, joint: revolute, mass: 1 kg}\n"),
              HasSubstr("r.yaml:4: gravity: beyond 1000 m/s^2"));
  EXPECT_THAT(LoadError(Robot("<link name=\"a\"><inertial><mass value=\"1e300\"/><inertia "
                              "ixx=\"0.1\" ixy=\"0\" ixz=\"0\" iyy=\"0.1\" iyz=\"0\" "
                              "izz=\"0.1\"/></inertial></link>" +
                              Joint("j1", "revolute", "base", "a"))),
              HasSubstr("a mass beyond 10000 kg"));
  std::string far = Joint("j1", "revolute", "base", "a");
  far.insert(far.find("<axis"), "<origin xyz=\"1e300 0 0\"/>");
  EXPECT_THAT(LoadError(Robot(kMovingLink + far)), HasSubstr("joint 'j1': an offset beyond 10 m"));
}

// The same PUMA kinematics written in standard DH (Corke's mdl_puma560: a2 = 0.4318,
// d3 = 0.15005, a3 = 0.0203, d4 = 0.4318) and in modified DH must give the same tip
// position of link 6's origin... their frames differ, so compare the wrist centre, which
// both put at the intersection of axes 4-6.
TEST(DhFile, StandardAndModifiedPlaceTheWristCentreAlike) {
  const std::string standard = R"(finemotion_robot: 1
name: p_std
convention: standard
links:
  - {name: l1, joint: revolute, a: 0, alpha: 90 deg, d: 0, mass: 1 kg}
  - {name: l2, joint: revolute, a: 0.4318, alpha: 0, d: 0, mass: 1 kg}
  - {name: l3, joint: revolute, a: 0.0203, alpha: -90 deg, d: 0.15005, mass: 1 kg}
  - {name: l4, joint: revolute, a: 0, alpha: 90 deg, d: 0.4318, mass: 1 kg}
)";
  const std::string modified = R"(finemotion_robot: 1
name: p_mod
convention: modified
links:
  - {name: l1, joint: revolute, alpha: 0, a: 0, d: 0, mass: 1 kg}
  - {name: l2, joint: revolute, alpha: 90 deg, a: 0, d: 0, mass: 1 kg}
  - {name: l3, joint: revolute, alpha: 0, a: 0.4318, d: 0.15005, mass: 1 kg}
  - {name: l4, joint: revolute, alpha: -90 deg, a: 0.0203, d: 0.4318, mass: 1 kg}
)";
  const RobotModel a = ParseDhRobot(standard, "std.yaml");
  const RobotModel b = ParseDhRobot(modified, "mod.yaml");
  RobotData da = MakeData(a), db = MakeData(b);
  const Eigen::Vector4d q(0.3, -0.7, 1.1, 0.4);
  CalcForwardKinematics(a, q, da);
  CalcForwardKinematics(b, q, db);
  // Standard: link 4's origin is the wrist centre (a4 = 0, d4 on axis 4 reached by frame 3);
  // modified: link 4's origin is on axis 4 at the same point.
  const Eigen::Vector3d p_std = CalcLinkPose(a, da, a.FindFrame("l3")).translation() +
                                CalcLinkPose(a, da, a.FindFrame("l3")).linear().col(2) * 0.4318;
  const Eigen::Vector3d p_mod = CalcLinkPose(b, db, b.FindFrame("l4")).translation();
  EXPECT_LT((p_std - p_mod).norm(), kClosedFormTol);
}

TEST(BuiltIns, AllLoad) {
  for (std::string_view name : BuiltInRobotNames()) {
    const RobotModel model = LoadRobot(name);
    EXPECT_GT(model.nv, 0) << name;
  }
  EXPECT_EQ(LoadRobot("puma560").nv, 6);
  EXPECT_EQ(LoadRobot("arm7").nv, 7);
  EXPECT_EQ(LoadRobot("planar3r").nv, 3);
  EXPECT_THROW(LoadRobot("puma600"), io::InputError);
}

TEST(BuiltIns, TaskFileRobotsAreBuiltIns) {
  // io cannot include control/, so io::TaskRobotNames keeps its own list; every name in it
  // must load here, "free" standing for free2d in a planar task.
  for (int dimension : {2, 3}) {
    for (std::string_view name : io::TaskRobotNames(dimension)) {
      SCOPED_TRACE(std::string(name) + " in " + std::to_string(dimension) + "D");
      const std::string_view built_in = dimension == 2 && name == "free" ? "free2d" : name;
      EXPECT_NE(std::find(BuiltInRobotNames().begin(), BuiltInRobotNames().end(), built_in),
                BuiltInRobotNames().end());
      EXPECT_GT(LoadRobot(built_in).nv, 0);
    }
  }
}

TEST(BuiltIns, BuiltInsAreTheDataFiles) {
  for (const char* name : {"planar3r", "puma560", "arm7"}) {
    const RobotModel built_in = LoadRobot(name);
    const RobotModel file =
        LoadDhRobotFile(FINEMOTION_SOURCE_DIR "/data/robots/" + std::string(name) + ".yaml");
    ASSERT_EQ(built_in.nv, file.nv);
    for (int i = 0; i < file.nv; ++i) {
      EXPECT_EQ(built_in.bodies[i].I_o, file.bodies[i].I_o) << name;
      EXPECT_EQ(built_in.bodies[i].p_PJ, file.bodies[i].p_PJ) << name;
    }
  }
}

}  // namespace
}  // namespace finemotion::control
