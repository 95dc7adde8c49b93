#include "io/csv_writer.h"

#include <gtest/gtest.h>

#include <climits>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

namespace finemotion::io {
namespace {

using Rows = std::vector<std::vector<std::string>>;

// An RFC 4180 reader written independently of CsvWriter, to check that what is written reads
// back as the same fields (a quoted field may hold commas, doubled quotes and line breaks).
Rows ParseCsv(const std::string& text) {
  Rows rows;
  std::vector<std::string> row;
  std::string field;
  bool quoted = false;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (quoted) {
      if (c == '"' && i + 1 < text.size() && text[i + 1] == '"') {
        field += '"';
        ++i;
      } else if (c == '"') {
        quoted = false;
      } else {
        field += c;
      }
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      row.push_back(field);
      field.clear();
    } else if (c == '\n') {
      row.push_back(field);
      field.clear();
      rows.push_back(row);
      row.clear();
    } else {
      field += c;
    }
  }
  EXPECT_FALSE(quoted) << "unterminated quoted field";
  EXPECT_TRUE(row.empty() && field.empty()) << "last line without a newline";
  return rows;
}

TEST(CsvEscapeTest, QuotesOnlyWhenNeeded) {
  EXPECT_EQ(CsvEscape("plain"), "plain");
  EXPECT_EQ(CsvEscape(""), "");
  EXPECT_EQ(CsvEscape(" spaced "), " spaced ");  // RFC 4180: spaces are part of the field
  EXPECT_EQ(CsvEscape("a,b"), "\"a,b\"");
  EXPECT_EQ(CsvEscape("say \"hi\""), "\"say \"\"hi\"\"\"");
  EXPECT_EQ(CsvEscape("two\nlines"), "\"two\nlines\"");
  EXPECT_EQ(CsvEscape("cr\rlf"), "\"cr\rlf\"");
}

TEST(CsvWriterTest, WholeDocument) {
  CsvWriter csv({"name", "depth_m", "steps"});
  csv.AddRow({std::string("peg, round"), 0.1, 12LL});
  csv.AddRow({std::string("hole"), 1e-5, -3LL});
  EXPECT_EQ(csv.columns(), 3u);
  EXPECT_EQ(csv.str(),
            "name,depth_m,steps\n"
            "\"peg, round\",0.1,12\n"
            "hole,1e-05,-3\n");
}

TEST(CsvWriterTest, IntegersPrintAsIntegers) {
  CsvWriter csv({"n"});
  csv.AddRow({0LL});
  csv.AddRow({LLONG_MAX});
  csv.AddRow({LLONG_MIN});
  EXPECT_EQ(csv.str(), "n\n0\n9223372036854775807\n-9223372036854775808\n");
}

TEST(CsvWriterTest, DoublesUseShortestRoundTrip) {
  CsvWriter csv({"x"});
  csv.AddRow({2.0});
  csv.AddRow({-0.0});
  csv.AddRow({0.1 + 0.2});
  csv.AddRow({1.0 / 3.0});
  EXPECT_EQ(csv.str(), "x\n2\n0\n0.30000000000000004\n0.3333333333333333\n");
}

TEST(CsvWriterTest, HeaderIsEscapedToo) {
  CsvWriter csv({"force [N], x", "ok"});
  EXPECT_EQ(csv.str(), "\"force [N], x\",ok\n");
}

// One empty cell in a one-column file would otherwise be a blank line, which readers drop.
TEST(CsvWriterTest, LoneEmptyFieldKeepsItsRow) {
  CsvWriter csv({"note"});
  csv.AddRow({std::string()});
  csv.AddRow({std::string("x")});
  const Rows rows = ParseCsv(csv.str());
  ASSERT_EQ(rows.size(), 3u);
  EXPECT_EQ(rows[1], std::vector<std::string>{""});
  EXPECT_EQ(rows[2], std::vector<std::string>{"x"});
}

TEST(CsvWriterTest, AwkwardTextReadsBackAsWritten) {
  const std::vector<std::string> texts = {
      "plain", "", "a,b", "\"", "\"\"", "line\nbreak", "mixed, \"quoted\"\nand more", "\u00b5m"};
  CsvWriter csv({"text", "index"});
  for (std::size_t i = 0; i < texts.size(); ++i) {
    csv.AddRow({texts[i], static_cast<long long>(i)});
  }
  const Rows rows = ParseCsv(csv.str());
  ASSERT_EQ(rows.size(), texts.size() + 1);
  EXPECT_EQ(rows[0], (std::vector<std::string>{"text", "index"}));
  for (std::size_t i = 0; i < texts.size(); ++i) {
    EXPECT_EQ(rows[i + 1], (std::vector<std::string>{texts[i], std::to_string(i)}));
  }
}

TEST(CsvWriterTest, WrongCellCountIsAnInternalError) {
  CsvWriter csv({"a", "b"});
  EXPECT_THROW(csv.AddRow({1.0}), std::logic_error);
  EXPECT_THROW(csv.AddRow({1.0, 2.0, 3.0}), std::logic_error);
  EXPECT_THROW(csv.AddRow({}), std::logic_error);
  EXPECT_EQ(csv.str(), "a,b\n");  // a rejected row leaves nothing behind
}

TEST(CsvWriterTest, NonFiniteIsAnInternalError) {
  CsvWriter csv({"a", "b"});
  EXPECT_THROW(csv.AddRow({1.0, std::numeric_limits<double>::quiet_NaN()}), std::logic_error);
  EXPECT_THROW(csv.AddRow({std::numeric_limits<double>::infinity(), 1.0}), std::logic_error);
  EXPECT_EQ(csv.str(), "a,b\n");
}

TEST(CsvWriterTest, EmptyHeaderIsAnInternalError) {
  EXPECT_THROW(CsvWriter(std::vector<std::string>{}), std::logic_error);
}

}  // namespace
}  // namespace finemotion::io
