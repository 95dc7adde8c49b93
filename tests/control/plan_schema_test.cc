// The published plan schema (control/plan_schema.h) against an independent validator,
// Python's jsonschema (tests/tools/validate_json_schema.py, run as a subprocess): the schema
// is a valid draft 2020-12 schema; every shipped plan and every plan WritePlanJson writes
// (all kinds of guard, trajectory, reference point and frame) validates; and a matrix of
// broken plans is rejected by the schema and by ParsePlan alike. The rules the schema leaves
// to the reader (its description lists them) are checked to be exactly that: accepted by
// the schema, rejected by the reader.

#include "control/plan_schema.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <numbers>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "control/plan_file.h"
#include "io/detail/json.h"
#include "io/input_error.h"

namespace finemotion::control {
namespace {

namespace fs = std::filesystem;
using io::detail::Json;
using ::testing::HasSubstr;

std::string DataPath(const std::string& relative) {
  return std::string(FINEMOTION_SOURCE_DIR) + "/" + relative;
}

std::string ReadText(const fs::path& path) {
  std::ifstream file(path, std::ios::binary);
  std::ostringstream text;
  text << file.rdbuf();
  return text.str();
}

void WriteText(const fs::path& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

struct Validation {
  int exit_code = -1;
  std::string out;  // one line per invalid file
};

// Runs the validator script on `schema` and `instances`.
Validation Validate(const fs::path& schema, const std::vector<fs::path>& instances) {
  std::string command = "'" FINEMOTION_PYTHON3 "' '" FINEMOTION_SOURCE_DIR
                        "/tests/tools/validate_json_schema.py' '" +
                        schema.string() + "'";
  for (const fs::path& instance : instances) command += " '" + instance.string() + "'";
  command += " 2>&1";
  Validation v;
  FILE* pipe = ::popen(command.c_str(), "r");
  if (pipe == nullptr) return v;
  char buffer[4096];
  for (size_t n; (n = std::fread(buffer, 1, sizeof buffer, pipe)) > 0;) v.out.append(buffer, n);
  const int status = ::pclose(pipe);
  v.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return v;
}

class PlanSchema : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() /
           ("fm_plan_schema_" + std::string(info->name()) + "_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
    schema_ = dir_ / "plan.schema.json";
    WriteText(schema_, PlanJsonSchema());
  }
  void TearDown() override { fs::remove_all(dir_); }

  // Writes `text` to a file of the scratch folder.
  fs::path Instance(const std::string& name, const std::string& text) {
    const fs::path path = dir_ / name;
    WriteText(path, text);
    return path;
  }

  fs::path dir_;
  fs::path schema_;
};

TEST_F(PlanSchema, IsAValidDraft202012Schema) {
  const std::string text = PlanJsonSchema();
  ASSERT_TRUE(Json::accept(text));
  EXPECT_TRUE(text.ends_with("}\n"));
  EXPECT_TRUE(text.starts_with("{\n  \"$schema\""));  // two-space indentation
  const Json schema = Json::parse(text);
  EXPECT_EQ(schema.at("$schema"), "https://json-schema.org/draft/2020-12/schema");
  EXPECT_EQ(schema.at("$id"), kPlanSchemaId);
  EXPECT_THAT(schema.at("title").get<std::string>(), HasSubstr("finemotion.plan/1"));
  // The description names what only the reader checks.
  EXPECT_THAT(schema.at("description").get<std::string>(), HasSubstr("orthonormal"));
  EXPECT_EQ(schema.at("properties").at("format").at("const"), "finemotion.plan/1");
  EXPECT_EQ(PlanJsonSchema(), text);  // deterministic

  const Validation v = Validate(schema_, {});
  EXPECT_EQ(v.exit_code, 0) << v.out;
  // The check can fail: a schema with a keyword of the wrong type is refused.
  const Validation broken = Validate(Instance("broken.schema.json", R"({"type": 5})"), {});
  EXPECT_EQ(broken.exit_code, 1) << broken.out;
  EXPECT_THAT(broken.out, HasSubstr("not a valid draft 2020-12 schema"));
}

// Every object of the schema but the certificates is closed, as the reader is.
void ExpectClosed(const Json& node, const std::string& where) {
  if (node.is_array()) {
    for (size_t i = 0; i < node.size(); ++i) ExpectClosed(node[i], where + "/" + std::to_string(i));
    return;
  }
  if (!node.is_object()) return;
  // A family of kinds dispatches on "kind" to its branches (if/then), which are closed.
  const bool dispatches = node.contains("allOf") && node.at("allOf").at(0).contains("then");
  if (node.contains("properties") && node.value("type", "") == "object" && !dispatches) {
    EXPECT_EQ(node.value("additionalProperties", Json(true)), Json(false)) << where;
  }
  for (const auto& [key, value] : node.items()) ExpectClosed(value, where + "/" + key);
}

TEST_F(PlanSchema, EveryObjectIsClosedButCertificates) {
  const Json schema = Json::parse(PlanJsonSchema());
  ExpectClosed(schema, "");
  const Json& certificate = schema.at("$defs").at("certificate");
  EXPECT_EQ(certificate.at("type"), "object");
  EXPECT_FALSE(certificate.contains("additionalProperties"));
}

// The names the schema lists come from the code.
TEST_F(PlanSchema, EnumsAreTheCodesNames) {
  const Json defs = Json::parse(PlanJsonSchema()).at("$defs");
  std::vector<std::string> reasons;
  for (int i = 1; i <= static_cast<int>(FailureReason::kUnstable); ++i) {
    reasons.emplace_back(ToString(static_cast<FailureReason>(i)));
  }
  EXPECT_EQ(defs.at("failure_reason").at("enum"), Json(reasons));
  std::vector<std::string> states(ContactStateNames().begin(), ContactStateNames().end());
  EXPECT_EQ(defs.at("guard_contact_state").at("properties").at("state").at("enum"), Json(states));
  std::vector<std::string> kinds;
  for (int i = 0; i <= static_cast<int>(Guard::Kind::kTimeout); ++i) {
    kinds.emplace_back(ToString(static_cast<Guard::Kind>(i)));
  }
  EXPECT_EQ(defs.at("guard").at("properties").at("kind").at("enum"), Json(kinds));
}

TEST_F(PlanSchema, ShippedPlansValidate) {
  std::vector<fs::path> plans;
  for (const auto& entry : fs::directory_iterator(DataPath("data/plans"))) {
    if (entry.path().extension() == ".json") plans.push_back(entry.path());
  }
  ASSERT_GE(plans.size(), 4u);
  for (const fs::path& plan : plans) EXPECT_NO_THROW(ReadPlan(plan.string())) << plan;
  const Validation v = Validate(schema_, plans);
  EXPECT_EQ(v.exit_code, 0) << v.out;
  EXPECT_EQ(v.out, "");
}

TEST_F(PlanSchema, DocumentedExampleValidates) {
  const std::string doc = ReadText(DataPath("docs/plan-file.md"));
  const std::string fence = "```json\n";
  const size_t begin = doc.find(fence);
  ASSERT_NE(begin, std::string::npos);
  const size_t end = doc.find("```", begin + fence.size());
  ASSERT_NE(end, std::string::npos);
  const std::string json = doc.substr(begin + fence.size(), end - begin - fence.size());
  ASSERT_NO_THROW(ParsePlan(json, "docs/plan-file.md"));
  const Validation v = Validate(schema_, {Instance("example.json", json)});
  EXPECT_EQ(v.exit_code, 0) << v.out;
}

// ---------------------------------------------------------------------------------------
// Plans written by WritePlanJson with every kind of guard, trajectory, reference point and
// frame, for each task shape.

Guard MakeGuard(Guard::Kind kind, std::string next, FailureReason reason = FailureReason::kNone) {
  Guard g;
  g.kind = kind;
  g.next = std::move(next);
  g.reason = reason;
  return g;
}

std::vector<Guard> EveryGuard(const std::string& next) {
  Guard force_above = MakeGuard(Guard::Kind::kForce, next);
  force_above.axis = Eigen::Vector3d(0, 0, -1);
  force_above.threshold = 0.3;
  force_above.dwell = 0.01;
  Guard force_below = force_above;
  force_below.comparison = Guard::Comparison::kBelow;
  force_below.next = "failure";
  force_below.reason = FailureReason::kMissed;
  Guard moment_above = MakeGuard(Guard::Kind::kMoment, "failure", FailureReason::kForceLimit);
  moment_above.axis = Eigen::Vector3d(1, 0, 0);
  moment_above.threshold = 0.5;
  Guard moment_below = moment_above;
  moment_below.comparison = Guard::Comparison::kBelow;
  moment_below.threshold = -0.5;
  Guard displacement = MakeGuard(Guard::Kind::kDisplacement, "success");
  displacement.axis = Eigen::Vector3d(0, 0, -1);
  displacement.distance = -0.002;
  Guard rotation = MakeGuard(Guard::Kind::kRotation, next);
  rotation.axis = Eigen::Vector3d(0, 1, 0);
  rotation.angle = -3.1;
  Guard zero_norm = MakeGuard(Guard::Kind::kZeroMoment, next);
  zero_norm.has_axis = false;
  zero_norm.tolerance = 1e-3;
  Guard zero_axis = zero_norm;
  zero_axis.has_axis = true;
  zero_axis.axis = Eigen::Vector3d(0, 0, 1);
  zero_axis.dwell = 0.05;
  std::vector<Guard> guards = {force_above,  force_below, moment_above, moment_below,
                               displacement, rotation,    zero_norm,    zero_axis};
  for (std::string_view state : ContactStateNames()) {
    Guard g = MakeGuard(Guard::Kind::kContactState, "failure", FailureReason::kWedged);
    g.state = state;
    g.dwell = 0.1;
    guards.push_back(g);
  }
  for (int i = 1; i <= static_cast<int>(FailureReason::kUnstable); ++i) {
    Guard timeout = MakeGuard(Guard::Kind::kTimeout, "failure", static_cast<FailureReason>(i));
    timeout.after = 3;
    guards.push_back(timeout);
  }
  return guards;
}

VectorTrajectory Trajectory(VectorTrajectory::Kind kind, bool zero_start, double duration) {
  VectorTrajectory tr;
  tr.kind = kind;
  if (!zero_start) tr.start = Eigen::Vector3d(0.1, -0.2, 0.3);
  tr.velocity = Eigen::Vector3d(0, 0, -0.005);
  tr.end = Eigen::Vector3d(0, 0.01, 0);
  tr.t0 = 0.25;
  tr.duration = duration;
  return tr;
}

// Three phases, cycling through the kinds so that each appears at least once; phase i's
// guards lead to phase i + 1.
std::vector<Phase> EveryKindPhases() {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  const Eigen::Matrix3d tilt =
      Eigen::AngleAxisd(0.3, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  std::vector<Phase> phases(3);
  for (int i = 0; i < 3; ++i) {
    Phase& p = phases[static_cast<size_t>(i)];
    p.name = "phase_" + std::to_string(i);
    TaskSpecification& s = p.spec;
    const auto kind = static_cast<VectorTrajectory::Kind>(i);
    // A linear trajectory with and without a bounded duration, a minimum-jerk one with.
    const double duration = i == 0 ? kInf : 1.5;
    s.position = Trajectory(kind, false, duration);
    s.force = Trajectory(static_cast<VectorTrajectory::Kind>((i + 1) % 3), false, 2);
    s.moment = Trajectory(static_cast<VectorTrajectory::Kind>((i + 2) % 3), false, 2);
    s.orientation.rotation = Trajectory(kind, true, 0.7);
    s.reference_point.kind = static_cast<ReferencePointRule::Kind>(i);
    s.reference_point.p_LO0 = Eigen::Vector3d(0, 0, 0.01);
    s.reference_point.p_WO0 = Eigen::Vector3d(-0.01, 0, 0);
    s.reference_point.v_L = Eigen::Vector3d(0, 0, -1e-3);
    s.reference_point.duration = i == 2 ? 2.0 : kInf;
    s.force_frame.kind = static_cast<FrameRule::Kind>(i);
    s.force_frame.S0 = tilt;
    s.force_frame.R_LF = tilt.transpose();
    s.force_frame.axis_W = Eigen::Vector3d(0, 0, -1);
    s.force_frame.rate = 0.25;
    s.moment_frame.kind = static_cast<FrameRule::Kind>((i + 1) % 3);
    s.moment_frame.S0 = tilt.transpose();
    s.sigma_f = Eigen::Vector3d(1, 0, 1);
    s.sigma_tau = Eigen::Vector3d(0, 1, 0);
    s.orientation.R_WL_start = tilt;
    p.position_relative = i == 1;
    p.orientation_from_current = i == 2;
    if (i > 0) {
      p.gains = ControllerGains{};
      p.gains->force_ki = 0;
    }
    p.guards = EveryGuard(i < 2 ? "phase_" + std::to_string(i + 1) : "success");
    if (i == 1) p.certificate = R"({"worst":{"theta_u_rad":0.0087,"mu":0.3},"n":[1,2]})";
  }
  return phases;
}

std::vector<Plan> EveryKindPlans() {
  Plan base;
  base.strategy = "every_kind";
  base.task.dimension = 3;
  base.task.friction = io::Friction{0.1, 0.4};
  base.task.source = "every_kind.yaml";
  base.limits = PlanLimits{20, 1, 10};
  base.controller.rate_hz = 2000;
  base.controller.gains.kp_position = 1.0 / 7;
  base.controller.gains.ki_position = 1.0 / 3;  // below k_p k_v = 40 / 7: a stable loop
  base.phases = EveryKindPhases();
  base.certificate = R"({"strategy_margin":0.5})";

  std::vector<Plan> plans;
  Plan cylinder = base;
  cylinder.task.kind = io::TaskKind::kPegInHole;
  cylinder.task.peg = geometry::Peg{geometry::PegShape::kCylinder, 0.01, 0.06, 0.2};
  cylinder.task.hole = geometry::Hole{geometry::HoleShape::kRound, 0.01002, 0.03, 0.001, 0.7};
  cylinder.success = SuccessCriteria{0.02, 0.01, 0, 0};
  plans.push_back(cylinder);
  Plan box = cylinder;
  box.task.peg.shape = geometry::PegShape::kBox;
  box.task.hole->shape = geometry::HoleShape::kSquare;
  box.success = SuccessCriteria{0.02, 0.01, 0.001, 0};  // a criterion of the other kind kept
  plans.push_back(box);
  Plan stacking = base;
  stacking.task.kind = io::TaskKind::kStacking;
  stacking.task.peg = geometry::Peg{geometry::PegShape::kBox, 0.015, 0.05, 0.3};
  stacking.task.base = geometry::Plate{0.04, 0.01};
  stacking.success = SuccessCriteria{0, 0, 0.001, 0.002};
  plans.push_back(stacking);
  return plans;
}

TEST_F(PlanSchema, WrittenPlansOfEveryKindValidate) {
  std::vector<fs::path> files;
  std::set<std::string> guard_kinds, trajectory_kinds, reference_kinds, frame_kinds;
  int i = 0;
  for (const Plan& plan : EveryKindPlans()) {
    const std::string text = WritePlanJson(plan);
    ASSERT_NO_THROW(ParsePlan(text, "every_kind")) << text;
    const Json j = Json::parse(text);
    for (const Json& phase : j.at("phases")) {
      for (const Json& guard : phase.at("guards")) guard_kinds.insert(guard.at("kind"));
      for (const char* key : {"position", "force", "moment"}) {
        trajectory_kinds.insert(std::string(key) + ":" +
                                phase.at(key).at("kind").get<std::string>());
      }
      trajectory_kinds.insert("rotation:" +
                              phase.at("orientation").at("rotation").at("kind").get<std::string>());
      reference_kinds.insert(phase.at("reference_point").at("kind"));
      frame_kinds.insert(phase.at("force_frame").at("kind"));
      frame_kinds.insert(phase.at("moment_frame").at("kind"));
    }
    files.push_back(Instance("written_" + std::to_string(i++) + ".json", text));
  }
  // The plans do hold every kind.
  EXPECT_EQ(guard_kinds.size(), 7u);
  EXPECT_EQ(trajectory_kinds.size(), 12u);
  EXPECT_EQ(reference_kinds.size(), 3u);
  EXPECT_EQ(frame_kinds.size(), 3u);
  const Validation v = Validate(schema_, files);
  EXPECT_EQ(v.exit_code, 0) << v.out;
  EXPECT_EQ(v.out, "");
}

// The schema's gains are the keys WritePlanJson writes (the reader's table).
TEST_F(PlanSchema, GainsAreTheReadersKeys) {
  const Json written = Json::parse(WritePlanJson(EveryKindPlans()[0]));
  std::vector<std::string> written_keys;
  for (const auto& [key, value] : written.at("controller").at("gains").items()) {
    written_keys.push_back(key);
  }
  std::vector<std::string> schema_keys;
  const Json schema = Json::parse(PlanJsonSchema());
  for (const auto& [key, value] : schema.at("$defs").at("gains").at("properties").items()) {
    schema_keys.push_back(key);
  }
  EXPECT_EQ(schema_keys, written_keys);
}

// ---------------------------------------------------------------------------------------
// Broken plans: the one-point example with one thing wrong. Both the reader and the schema
// must reject each.

struct Mutation {
  const char* name;
  const char* pointer;  // JSON pointer to change
  const char* value;    // the new value as JSON text; nullptr removes the pointer's value
};

const Mutation kRejectedByBoth[] = {
    {"unknown top-level key", "/strateg", R"("x")"},
    {"unknown phase key", "/phases/1/_comment", R"("x")"},
    {"unknown guard key", "/phases/0/guards/0/dwel_s", "0.1"},
    {"wrong format", "/format", R"("finemotion.plan/2")"},
    {"missing format", "/format", nullptr},
    {"format not a string", "/format", "1"},
    {"missing strategy", "/strategy", nullptr},
    {"empty strategy", "/strategy", R"("")"},
    {"missing limit", "/limits/force_n", nullptr},
    {"missing task", "/task", nullptr},
    {"missing guards", "/phases/0/guards", nullptr},
    {"no guards", "/phases/0/guards", "[]"},
    {"no phases", "/phases", "[]"},
    {"phases not an array", "/phases", "{}"},
    {"phase not an object", "/phases/0", "[]"},
    {"missing phase name", "/phases/0/name", nullptr},
    {"empty phase name", "/phases/0/name", R"("")"},
    {"reserved phase name", "/phases/3/name", R"("success")"},
    {"missing next", "/phases/0/guards/1/next", nullptr},
    {"empty next", "/phases/0/guards/1/next", R"("")"},
    {"negative dwell", "/phases/0/guards/0/dwell_s", "-0.01"},
    {"negative timeout", "/phases/0/guards/1/after_s", "-1"},
    {"number as string", "/phases/0/guards/1/after_s", R"("1")"},
    {"constant trajectory with a velocity", "/phases/3/force/velocity_n_per_s", "[0, 0, 0]"},
    {"trajectory key of another kind", "/phases/3/force/end_n", "[0, 0, 0]"},
    {"trajectory key of another unit", "/phases/3/force",
     R"({"kind": "constant", "value_m": [0, 0, 0]})"},
    {"unknown trajectory kind", "/phases/3/force/kind", R"("cubic")"},
    {"trajectory without kind", "/phases/3/force", R"({"value_n": [0, -1, 0]})"},
    {"minimum jerk without duration", "/phases/3/position",
     R"({"kind": "minimum_jerk", "start_m": [0, 0, 0], "end_m": [0, -0.01, 0]})"},
    {"minimum jerk zero duration", "/phases/3/position",
     R"({"kind": "minimum_jerk", "start_m": [0, 0, 0], "end_m": [0, -0.01, 0], "duration_s": 0})"},
    {"linear negative duration", "/phases/3/position",
     R"({"kind": "linear", "start_m": [0, 0, 0], "velocity_m_per_s": [0, 0, 0], "duration_s": -1})"},
    {"linear without velocity", "/phases/3/position",
     R"({"kind": "linear", "start_m": [0, 0, 0]})"},
    {"rotation trajectory with a start", "/phases/1/orientation",
     R"({"rotation": {"kind": "linear", "start_rad": [0, 0, 0], "velocity_rad_per_s": [0, 0, 1]}})"},
    {"failure without reason", "/phases/0/guards/0/reason", nullptr},
    {"reason without failure", "/phases/0/guards/1/reason", R"("timeout")"},
    {"unknown reason", "/phases/0/guards/0/reason", R"("stuck")"},
    {"unknown guard kind", "/phases/0/guards/1/kind", R"("deadline")"},
    {"guard key of another kind", "/phases/0/guards/1/dwell_s", "0.1"},
    {"above and below", "/phases/0/guards/0/below_n", "2"},
    {"neither above nor below", "/phases/0/guards/0/above_n", nullptr},
    {"moment threshold on a force guard", "/phases/0/guards/0",
     R"({"kind": "force", "axis": [0, -1, 0], "above_nm": 1, "next": "descend"})"},
    {"unknown contact state", "/phases/2/guards/0/state", R"("edge")"},
    {"zero tolerance", "/phases/2/guards/0",
     R"({"kind": "zero_moment", "tolerance_nm": 0, "next": "insert"})"},
    {"rotation beyond pi", "/phases/2/guards/1/angle_rad", "4"},
    {"rotation guard without angle", "/phases/2/guards/1/angle_rad", nullptr},
    {"vector of 2 numbers", "/phases/0/guards/0/axis", "[0, -1]"},
    {"vector of 4 numbers", "/phases/0/guards/0/axis", "[0, -1, 0, 0]"},
    {"vector with a string", "/phases/0/guards/0/axis", R"([0, "-1", 0])"},
    {"rotation not 3x3", "/phases/0/orientation/R_WL_start/2", "[0, 1]"},
    {"rotation of 2 rows", "/phases/0/orientation/R_WL_start", "[[1, 0, 0], [0, 1, 0]]"},
    {"R_WL_start with orientation_from_current", "/phases/1/orientation",
     R"({"R_WL_start": [[1, 0, 0], [0, 1, 0], [0, 0, 1]]})"},
    {"sigma not 0/1", "/phases/1/sigma_f/1", "0.5"},
    {"sigma as bool", "/phases/1/sigma_f/1", "true"},
    {"bool as number", "/phases/1/position_relative", "1"},
    {"non-numeric gain", "/phases/1/gains/kvf_force_per_s", R"("400")"},
    {"negative gain", "/phases/1/gains/kvf_force_per_s", "-1"},
    {"unknown gain", "/controller/gains", R"({"kp": 1})"},
    {"zero rate", "/controller/rate_hz", "0"},
    {"unknown controller key", "/controller/period_s", "0.001"},
    {"negative limit", "/limits/time_s", "-1"},
    {"zero limit", "/limits/moment_nm", "0"},
    {"certificate not an object", "/certificate", "[1]"},
    {"phase certificate not an object", "/phases/0/certificate", R"("x")"},
    {"unknown reference kind", "/phases/3/reference_point/kind", R"("tip")"},
    {"reference key of another kind", "/phases/3/reference_point/p_WO0_m", "[0, 0, 0]"},
    {"moving reference without velocity", "/phases/3/reference_point",
     R"({"kind": "moving_in_object", "p_LO0_m": [0, 0, 0]})"},
    {"moving reference negative duration", "/phases/3/reference_point",
     R"({"kind": "moving_in_object", "p_LO0_m": [0, 0, 0], "v_L_m_per_s": [0, 0, 0], "duration_s": -1})"},
    {"unknown frame kind", "/phases/3/force_frame", R"({"kind": "tilted"})"},
    {"frame key of another kind", "/phases/3/force_frame",
     R"({"kind": "constant", "S0": [[1, 0, 0], [0, 1, 0], [0, 0, 1]], "rate_rad_per_s": 0})"},
    {"frame without its rotation", "/phases/3/force_frame", R"({"kind": "object_fixed"})"},
    {"dimension 4", "/task/dimension", "4"},
    {"dimension not whole", "/task/dimension", "2.5"},
    {"dimension as string", "/task/dimension", R"("2")"},
    {"unknown task kind", "/task/kind", R"("screwing")"},
    {"stacking with a hole", "/task/kind", R"("stacking")"},
    {"peg shape of another dimension", "/task/peg/shape", R"("cylinder")"},
    {"unknown peg shape", "/task/peg/shape", R"("hexagon")"},
    {"hole shape for another peg", "/task/hole/shape", R"("round")"},
    {"base on a peg-in-hole task", "/task/base", R"({"radius_m": 0.04, "depth_m": 0.01})"},
    {"missing hole", "/task/hole", nullptr},
    {"zero peg radius", "/task/peg/radius_m", "0"},
    {"negative peg mass", "/task/peg/mass_kg", "-0.2"},
    {"negative chamfer", "/task/hole/chamfer_m", "-0.001"},
    {"chamfer angle pi/2", "/task/hole/chamfer_angle_rad", "1.5707963267948966"},
    {"zero chamfer angle", "/task/hole/chamfer_angle_rad", "0"},
    {"negative friction", "/task/friction/low", "-0.1"},
    {"missing friction", "/task/friction", nullptr},
    {"source not a string", "/task/source", "1"},
    {"missing success depth", "/success/depth_m", nullptr},
    {"zero success tilt", "/success/tilt_rad", "0"},
    {"negative criterion of the other kind", "/success/sliding_m", "-0.001"},
    {"unknown success key", "/success/depth", "0.02"},
};

// `good` with `m` applied; fails the test when that changes nothing (a pointer that no
// longer means what the table says).
Json Mutate(const Json& good, const Mutation& m) {
  Json document = good;
  const Json::json_pointer pointer(m.pointer);
  if (m.value == nullptr) {
    EXPECT_TRUE(document.contains(pointer)) << m.name;
    document[pointer.parent_pointer()].erase(pointer.back());
  } else {
    document[pointer] = Json::parse(m.value);
  }
  EXPECT_NE(document.dump(), good.dump()) << m.name;  // dump: 2.0 == 2 as values
  return document;
}

TEST_F(PlanSchema, BrokenPlansAreRejectedByReaderAndSchema) {
  ASSERT_GE(std::size(kRejectedByBoth), 12u);
  const std::string text = ReadText(DataPath("data/plans/planar_one_point.json"));
  const Json good = Json::parse(text);
  ASSERT_NO_THROW(ParsePlan(text, "good.json"));
  std::vector<fs::path> files = {Instance("good.json", text)};
  for (size_t i = 0; i < std::size(kRejectedByBoth); ++i) {
    const Mutation& m = kRejectedByBoth[i];
    const std::string mutated = Mutate(good, m).dump(2);
    EXPECT_THROW(ParsePlan(mutated, m.name), io::InputError) << m.name << " (the reader)";
    files.push_back(Instance("bad_" + std::to_string(i) + ".json", mutated));
  }
  // One run for all: the validator prints one line per invalid file.
  const Validation v = Validate(schema_, files);
  EXPECT_EQ(v.exit_code, 1) << v.out;
  EXPECT_THAT(v.out, ::testing::Not(HasSubstr(files[0].string() + ":"))) << "good.json";
  for (size_t i = 0; i < std::size(kRejectedByBoth); ++i) {
    EXPECT_THAT(v.out, HasSubstr(files[i + 1].string() + ": invalid"))
        << kRejectedByBoth[i].name << " (the schema)";
  }
}

// JSON-level rules (duplicate keys, infinities) that JSON Schema's data model cannot hold:
// the validator script reads as strictly as the reader.
TEST_F(PlanSchema, JsonLevelRulesAreRejectedByReaderAndValidator) {
  const std::string text = ReadText(DataPath("data/plans/planar_one_point.json"));
  const std::string strategy = "\"strategy\": \"one_point\",";
  ASSERT_NE(text.find(strategy), std::string::npos);
  std::string duplicate = text;
  duplicate.insert(text.find(strategy), strategy + "\n  ");
  std::string overflow = text;
  const std::string force = "\"force_n\": 20";
  ASSERT_NE(text.find(force), std::string::npos);
  overflow.replace(text.find(force), force.size(), "\"force_n\": 1e999");
  std::string huge = text;  // a whole number beyond a double's range
  huge.replace(text.find(force), force.size(), "\"force_n\": 1" + std::string(400, '0'));
  for (const std::string* bad : {&duplicate, &overflow, &huge}) {
    EXPECT_THROW(ParsePlan(*bad, "bad.json"), io::InputError);
  }
  const Validation v =
      Validate(schema_, {Instance("duplicate.json", duplicate), Instance("overflow.json", overflow),
                         Instance("huge.json", huge)});
  EXPECT_EQ(v.exit_code, 1) << v.out;
  EXPECT_THAT(v.out, HasSubstr("duplicate.json: invalid: not a JSON file: duplicate key"));
  EXPECT_THAT(v.out, HasSubstr("overflow.json: invalid: not a JSON file: number 1e999"));
  EXPECT_THAT(v.out, HasSubstr("huge.json: invalid: not a JSON file: number 1000"));
}

// What the schema's description leaves to the reader: each of these passes the schema and
// fails ParsePlan. Should the schema learn one, move it to kRejectedByBoth.
const Mutation kOnlyTheReaderRejects[] = {
    {"rotation not orthonormal", "/phases/0/orientation/R_WL_start/0/0", "1"},
    {"non-unit axis", "/phases/0/guards/0/axis", "[0, -2, 0]"},
    {"guard names no phase", "/phases/0/guards/1/next", R"("desend")"},
    {"duplicate phase name", "/phases/1/name", R"("approach")"},
    {"planar force axis out of plane", "/phases/0/guards/0/axis", "[0, 0, -1]"},
    {"planar moment axis", "/phases/2/guards/1/axis", "[1, 0, 0]"},
    {"friction range reversed", "/task/friction/low", "0.5"},
    {"success deeper than the hole", "/success/depth_m", "0.04"},
    {"dimension written as 2.0", "/task/dimension", "2.0"},
};

TEST_F(PlanSchema, RulesLeftToTheReaderPassTheSchema) {
  const std::string text = ReadText(DataPath("data/plans/planar_one_point.json"));
  const Json good = Json::parse(text);
  std::vector<fs::path> files;
  for (size_t i = 0; i < std::size(kOnlyTheReaderRejects); ++i) {
    const Mutation& m = kOnlyTheReaderRejects[i];
    // nlohmann keeps 2.0 a floating-point number and prints it as "2.0".
    const std::string mutated = Mutate(good, m).dump(2);
    EXPECT_THROW(ParsePlan(mutated, m.name), io::InputError) << m.name << " (the reader)";
    files.push_back(Instance("reader_only_" + std::to_string(i) + ".json", mutated));
  }
  const Validation v = Validate(schema_, files);
  EXPECT_EQ(v.exit_code, 0) << v.out;
}

}  // namespace
}  // namespace finemotion::control
