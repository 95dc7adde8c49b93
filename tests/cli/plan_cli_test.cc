// `finemotion plan` end to end: a plan for every shipped task (exit 0), written with -o and
// accepted by `simulate`, which succeeds with it at zero offset; the report in text and JSON
// (status, strategy, certificate with the nominal choice's margin for the planar two-point
// task); infeasible (exit 1, a reason, no file written); bad input (exit 2, one line, no
// file written).

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "tests/cli/cli_fixture.h"

namespace {

namespace fs = std::filesystem;
using finemotion::test_support::CliResult;
using finemotion::test_support::ReadFile;
using ::testing::HasSubstr;
using ::testing::StartsWith;

class PlanCli : public finemotion::test_support::CliTest {};

TEST_F(PlanCli, EveryShippedTaskGetsAPlanThatSimulateRunsToSuccess) {
  for (const char* name : {"planar_peg_in_hole", "planar_two_point", "cylinder_peg_in_hole",
                           "chamfered_peg_in_hole", "box_peg_in_hole", "stacking"}) {
    SCOPED_TRACE(name);
    const std::string task = std::string("data/tasks/") + name + ".yaml";
    const fs::path plan = dir_ / (std::string(name) + ".json");
    const CliResult r = Run("plan " + task + " -o '" + plan.string() + "'");
    ASSERT_EQ(r.exit_code, 0) << r.err << r.out;
    EXPECT_THAT(r.out, HasSubstr("(planned)"));
    EXPECT_THAT(r.out, HasSubstr("Certificate ("));
    ASSERT_TRUE(fs::exists(plan));
    const CliResult sim = Run("simulate " + task + " --plan '" + plan.string() + "' --json");
    EXPECT_EQ(sim.exit_code, 0) << sim.err;
    EXPECT_EQ(nlohmann::json::parse(sim.out).at("outcome"), "success");
  }
}

// --clearance: the task with its hole widened, as `verify --engine both --clearances` runs it.
// The plan is made for that hole (its task section says so), simulate runs it on the same
// variant, and refuses it for the task as written.
TEST_F(PlanCli, ClearanceOptionPlansAndSimulatesTheWidenedTask) {
  const std::string task = "data/tasks/planar_peg_in_hole.yaml";
  const fs::path plan = dir_ / "loose.json";
  const CliResult r = Run("plan " + task + " --clearance 0.5mm -o '" + plan.string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("at radial clearance 500 µm"));
  EXPECT_THAT(r.out, HasSubstr("strategy: direct"));  // 20 um: one_point
  const nlohmann::json written = nlohmann::json::parse(ReadFile(plan));
  EXPECT_DOUBLE_EQ(written.at("task").at("hole").at("radius_m").get<double>(), 0.0105);
  const CliResult sim = Run("simulate " + task + " --clearance '500 um' --plan '" + plan.string() +
                            "' --offset '0.1 mm, 0, 0.5 deg' --json");
  EXPECT_EQ(sim.exit_code, 0) << sim.err;
  EXPECT_EQ(nlohmann::json::parse(sim.out).at("outcome"), "success");
  const CliResult other = Run("simulate " + task + " --plan '" + plan.string() + "'");
  EXPECT_EQ(other.exit_code, 2);
  EXPECT_THAT(other.err, HasSubstr("the plan was made for another task"));
}

TEST_F(PlanCli, JsonReportCarriesTheCertificateAndTheNominalMargin) {
  const CliResult r = Run("plan data/tasks/planar_two_point.yaml --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j.at("format"), "finemotion.plan_report/1");
  EXPECT_EQ(j.at("status"), "planned");
  EXPECT_EQ(j.at("strategy"), "two_point");
  const nlohmann::json& c = j.at("certificate");
  EXPECT_EQ(c.at("kind"), "moment_margin");
  EXPECT_TRUE(c.at("guaranteed").get<bool>());
  EXPECT_GT(c.at("margin").get<double>(), c.at("nominal_margin").get<double>());
  EXPECT_EQ(c.at("search").at("recheck_violations"), 0);
  EXPECT_GE(c.at("search").at("recheck_samples").get<int>(), 10000);
  // The plan is embedded, with the same certificate.
  EXPECT_EQ(j.at("plan").at("format"), "finemotion.plan/1");
  EXPECT_EQ(j.at("plan").at("certificate"), c);
}

// A task held by an arm: the plan is still the free object's, and the report says how far
// that is from the arm (sim/apparent_inertia.h; the figures are checked there).
TEST_F(PlanCli, AnArmTaskWarnsThatThePlanIsTheFreeObjects) {
  const CliResult text = Run("plan data/tasks/arm7_peg_in_hole.yaml");
  ASSERT_EQ(text.exit_code, 0) << text.err;
  EXPECT_NE(text.out.find("warning: the plan is made for the peg as a free object"),
            std::string::npos)
      << text.out;
  const CliResult json = Run("plan data/tasks/arm7_peg_in_hole.yaml --json");
  ASSERT_EQ(json.exit_code, 0) << json.err;
  const nlohmann::json j = nlohmann::json::parse(json.out);
  ASSERT_EQ(j.at("warnings").size(), 1u);
  const std::string warning = j.at("warnings")[0];
  EXPECT_NE(warning.find("arm7 holds it"), std::string::npos) << warning;
  EXPECT_NE(warning.find("4.33 kg (the peg alone 0.2 kg, 22 times)"), std::string::npos) << warning;
  // The free object's own tasks carry none.
  const CliResult free = Run("plan data/tasks/planar_two_point.yaml --json");
  ASSERT_EQ(free.exit_code, 0) << free.err;
  EXPECT_TRUE(nlohmann::json::parse(free.out).at("warnings").empty());
  EXPECT_EQ(Run("plan data/tasks/planar_two_point.yaml").out.find("warning:"), std::string::npos);
}

// Planning does not need the arm: a robot that simulate would refuse is a warning, not an
// error (the plan is the free object's either way).
TEST_F(PlanCli, AnArmThatCannotRunTheTaskIsAWarningNotAnError) {
  const std::string source = FINEMOTION_SOURCE_DIR;
  const fs::path task = WriteTask("planar_urdf_on_3d.yaml",
                                  ReadFile(source + "/data/tasks/cylinder_peg_in_hole.yaml") +
                                      "robot: " + source + "/data/robots/two_link_planar.urdf\n");
  const CliResult r = Run("plan " + task.string() + " --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j.at("warnings").size(), 1u);
  const std::string warning = j.at("warnings")[0];
  EXPECT_NE(warning.find("cannot run it in simulate or verify"), std::string::npos) << warning;
  EXPECT_NE(warning.find("a planar arm cannot run a dimension-3 task"), std::string::npos)
      << warning;
}

TEST_F(PlanCli, InfeasibleExitsOneWithAReasonAndWritesNothing) {
  const fs::path task = WriteTask("far.yaml", R"(finemotion: 1
task: peg_in_hole
dimension: 2
peg: {shape: rectangle, radius: 10 mm, length: 60 mm, mass: 0.2 kg}
hole: {shape: slot, radius: 10.02 mm, depth: 30 mm}
contact: {friction: 0.3}
uncertainty: {position: 8 mm, orientation: 0.5 deg}
)");
  const fs::path plan = dir_ / "far.json";
  const CliResult r = Run("plan '" + task.string() + "' --no-search -o '" + plan.string() + "'");
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_THAT(r.out, HasSubstr("(infeasible)"));
  EXPECT_THAT(r.out, HasSubstr("search is disabled"));
  EXPECT_FALSE(fs::exists(plan));
  // With search allowed, the same task gets a spiral search.
  const CliResult s = Run("plan '" + task.string() + "' --json");
  EXPECT_EQ(s.exit_code, 0) << s.err;
  EXPECT_EQ(nlohmann::json::parse(s.out).at("strategy"), "spiral_search");
}

TEST_F(PlanCli, BadInputIsOneLineExitTwoAndNoFile) {
  const fs::path plan = dir_ / "p.json";
  for (const std::string& args : {std::string("plan data/tasks/stacking.yaml --strategy one_point"),
                                  std::string("plan data/tasks/stacking.yaml --strategy nonsense"),
                                  std::string("plan data/tasks/no_such_task.yaml")}) {
    SCOPED_TRACE(args);
    const CliResult r = Run(args + " -o '" + plan.string() + "'");
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_EQ(r.out, "");
    EXPECT_THAT(r.err, StartsWith("finemotion: error: "));
    EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << r.err;
    EXPECT_FALSE(fs::exists(plan));
  }
}

TEST_F(PlanCli, SameCommandTwiceGivesTheSameBytes) {
  const fs::path a = dir_ / "a.json", b = dir_ / "b.json";
  ASSERT_EQ(Run("plan data/tasks/planar_two_point.yaml -o '" + a.string() + "'").exit_code, 0);
  ASSERT_EQ(Run("plan data/tasks/planar_two_point.yaml -o '" + b.string() + "'").exit_code, 0);
  EXPECT_EQ(ReadFile(a), ReadFile(b));
}

}  // namespace
