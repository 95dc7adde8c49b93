// `finemotion schema` end to end: the plan schema on stdout and in a file (the same bytes as
// control::PlanJsonSchema()), one-line errors with exit 2 for a missing or unknown name and
// an unwritable file, nothing written on bad input, --help that teaches.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "control/plan_schema.h"
#include "io/task_schema.h"
#include "tests/cli/cli_fixture.h"

namespace {

namespace fs = std::filesystem;
using finemotion::test_support::CliResult;
using finemotion::test_support::ReadFile;
using ::testing::HasSubstr;
using ::testing::StartsWith;

class SchemaCli : public finemotion::test_support::CliTest {
 protected:
  // A one-line usage error: exit 2, nothing on stdout, one line on stderr.
  void ExpectOneLineError(const CliResult& r, const std::string& part) {
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_EQ(r.out, "");
    EXPECT_THAT(r.err, StartsWith("finemotion: error: "));
    EXPECT_THAT(r.err, HasSubstr(part));
    ASSERT_FALSE(r.err.empty());
    EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << r.err;
  }
};

TEST_F(SchemaCli, PlanPrintsThePlanSchema) {
  const CliResult r = Run("schema plan");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out, finemotion::control::PlanJsonSchema());
  EXPECT_EQ(r.err, "");
}

TEST_F(SchemaCli, TaskPrintsTheTaskSchema) {
  const CliResult r = Run("schema task");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out, finemotion::io::TaskJsonSchema());
  EXPECT_EQ(r.err, "");
}

TEST_F(SchemaCli, OutputWritesTheFile) {
  const fs::path out = dir_ / "plan.schema.json";
  const CliResult r = Run("schema plan -o '" + out.string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out, "");
  EXPECT_EQ(ReadFile(out), finemotion::control::PlanJsonSchema());
  // An existing file is replaced whole.
  const CliResult again = Run("schema plan --output '" + out.string() + "'");
  ASSERT_EQ(again.exit_code, 0) << again.err;
  EXPECT_EQ(ReadFile(out), finemotion::control::PlanJsonSchema());
}

TEST_F(SchemaCli, UnknownNameIsOneLineListingTheNames) {
  const fs::path out = dir_ / "never.json";
  const CliResult r = Run("schema nonsense -o '" + out.string() + "'");
  ExpectOneLineError(r, "unknown schema 'nonsense'; choose plan");
  EXPECT_FALSE(fs::exists(out));
}

TEST_F(SchemaCli, MissingNameIsOneLineListingTheNames) {
  ExpectOneLineError(Run("schema"), "choose plan");
}

TEST_F(SchemaCli, UnwritableOutputIsOneLine) {
  ExpectOneLineError(Run("schema plan -o '" + (dir_ / "no_such_folder" / "s.json").string() + "'"),
                     "no_such_folder");
}

TEST_F(SchemaCli, HelpTeachesValidation) {
  const CliResult r = Run("schema --help");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("plan"));
  EXPECT_THAT(r.out, HasSubstr("python3 -m jsonschema"));
  EXPECT_THAT(r.out, HasSubstr("check-jsonschema"));
  EXPECT_THAT(r.out, HasSubstr("Exit codes"));
  // The top-level help lists the command.
  const CliResult top = Run("--help");
  EXPECT_THAT(top.out, HasSubstr("schema"));
}

}  // namespace
