#include "io/detail/json.h"

#include <gtest/gtest.h>

#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

namespace finemotion::io::detail {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

// Values whose shortest decimal text is long or unusual: thirds, pi, extremes, sub-normals,
// and the 0.1 + 0.2 case that naive printing at 15 digits gets wrong.
const std::vector<double>& AwkwardNumbers() {
  static const std::vector<double> numbers = {0.1,
                                              0.1 + 0.2,
                                              1.0 / 3.0,
                                              std::numbers::pi,
                                              -2.5,
                                              1e-300,
                                              6.02214076e23,
                                              std::numeric_limits<double>::max(),
                                              std::numeric_limits<double>::lowest(),
                                              std::numeric_limits<double>::min(),
                                              std::numeric_limits<double>::denorm_min(),
                                              20e-6};
  return numbers;
}

TEST(JsonTest, FiniteNumbersRoundTripExactly) {
  Json document = Json::object();
  Json list = Json::array();
  for (const double value : AwkwardNumbers()) list.push_back(JsonNumber(value));
  document["values"] = list;

  const Json back = Json::parse(DumpJson(document));
  ASSERT_EQ(back["values"].size(), AwkwardNumbers().size());
  for (std::size_t i = 0; i < AwkwardNumbers().size(); ++i) {
    EXPECT_EQ(back["values"][i].get<double>(), AwkwardNumbers()[i]) << "index " << i;
  }
}

TEST(JsonTest, DumpIsIndentedWithAFinalNewlineAndKeepsKeyOrder) {
  Json document = Json::object();
  document["zeta"] = JsonNumber(1.5);
  document["alpha"] = "text";
  EXPECT_EQ(DumpJson(document), "{\n  \"zeta\": 1.5,\n  \"alpha\": \"text\"\n}\n");
}

TEST(JsonTest, JsonNumberDemandsFinite) {
  EXPECT_THROW(JsonNumber(kNaN), std::logic_error);
  EXPECT_THROW(JsonNumber(kInf), std::logic_error);
  EXPECT_THROW(JsonNumber(-kInf), std::logic_error);
}

// nlohmann-json itself would print NaN as null; DumpJson must refuse instead, wherever the
// NaN hides. Each case builds the NaN past JsonNumber, as a careless caller would.
TEST(JsonTest, NonFiniteAnywhereInADocumentIsAnInternalError) {
  Json top_level = Json(kNaN);
  EXPECT_THROW(DumpJson(top_level), std::logic_error);

  Json in_object = Json::object();
  in_object["ok"] = JsonNumber(1.0);
  in_object["bad"] = kInf;
  EXPECT_THROW(DumpJson(in_object), std::logic_error);

  Json deep = Json::object();
  deep["a"]["b"] = Json::array({JsonNumber(1.0), Json::object({{"c", kNaN}})});
  EXPECT_THROW(DumpJson(deep), std::logic_error);

  // The same documents with the number made finite dump fine, so the throws above are
  // caused by the NaN and not by the shape.
  deep["a"]["b"][1]["c"] = 2.0;
  EXPECT_NO_THROW(DumpJson(deep));
}

TEST(JsonTest, IntegersAndStringsAreNotChecked) {
  Json document = Json::object();
  document["count"] = 3;
  document["name"] = "NaN";  // the word is fine; only numbers are checked
  EXPECT_EQ(DumpJson(document), "{\n  \"count\": 3,\n  \"name\": \"NaN\"\n}\n");
}

}  // namespace
}  // namespace finemotion::io::detail
