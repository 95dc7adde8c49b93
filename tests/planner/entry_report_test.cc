// The reports: the JSON carries the analysis' numbers exactly, under the contract's keys;
// the SVG is well-formed XML; the CSV has one row per cell; nothing is ever NaN.

#include "planner/entry_report.h"

#include <gtest/gtest.h>
#include <tinyxml2.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <numbers>
#include <sstream>

namespace finemotion::planner {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

io::Task PlanarTask(double mu, double delta, double theta_u, double chamfer = 0) {
  io::Task task;
  task.source = "planar.yaml";
  task.kind = io::TaskKind::kPegInHole;
  task.dimension = 2;
  task.peg = {geometry::PegShape::kRectangle, 10e-3, 60e-3, 0.2};
  task.hole = geometry::Hole{geometry::HoleShape::kSlot, 10.02e-3, 30e-3, chamfer, 45 * kDeg};
  task.friction = {mu, mu};
  task.uncertainty = {delta, theta_u};
  return task;
}

ZoneMap SmallMap(const EntryAnalysis& a) { return CalcZoneMap(MakeZoneMapSpec(a, 20, {})); }

TEST(EntryReportJson, CarriesTheContractKeysExactly) {
  const EntryAnalysis a = AnalyzeEntry(PlanarTask(0.3, 0.1e-3, 0.5 * kDeg));
  const ZoneMap map = SmallMap(a);
  const nlohmann::json j = nlohmann::json::parse(EntryReportJson(a, &map, "planar.yaml"));
  EXPECT_EQ(j.at("format"), kZonesFormat);
  // Shortest round-trip printing: the numbers read back bit for bit.
  EXPECT_EQ(j.at("entry_angle_rad").get<double>(), a.entry_angle);
  EXPECT_EQ(j.at("clearance").at("radial_m").get<double>(), a.radial_clearance);
  EXPECT_EQ(j.at("clearance").at("ratio").get<double>(), a.clearance_ratio);
  EXPECT_EQ(j.at("friction").at("mu").get<double>(), a.mu_low);
  EXPECT_EQ(j.at("friction").at("mu_prime_first_order").get<double>(), a.mu_prime_first_order);
  EXPECT_EQ(j.at("friction").at("mu_prime_exact").get<double>(), a.mu_prime_exact);
  EXPECT_EQ(j.at("one_point").at("tilt_rad").get<double>(), a.one_point.tilt);
  EXPECT_EQ(j.at("one_point").at("window_m").get<double>(), a.one_point.window);
  EXPECT_EQ(j.at("one_point").at("delta_max_m").get<double>(), a.one_point.delta_max);
  EXPECT_EQ(j.at("direct").at("window_m").get<double>(), a.direct_window);
  EXPECT_EQ(j.at("classification"), "one_point");
  EXPECT_EQ(j.at("zone_map").at("layers").size(), map.spec.theta_unc.size());
  EXPECT_EQ(j.at("whitney").at("jamming").at("vertices").size(), 4u);
}

TEST(EntryReportJson, FrictionlessTaskHasNullsNotNaN) {
  const EntryAnalysis a = AnalyzeEntry(PlanarTask(0.0, 0.1e-3, 0.0));
  const ZoneMap map = SmallMap(a);
  const std::string text = EntryReportJson(a, &map, "planar.yaml");
  EXPECT_EQ(text.find("NaN"), std::string::npos);
  EXPECT_EQ(text.find("nan"), std::string::npos);
  const nlohmann::json j = nlohmann::json::parse(text);
  EXPECT_TRUE(j.at("whitney").at("wedging").is_null());
  EXPECT_TRUE(j.at("whitney").at("jamming").is_null());
  EXPECT_TRUE(j.at("whitney").at("two_point_at_tilt_uncertainty").is_null());
}

TEST(EntryReportJson, ChamferSectionOnlyWithAChamfer) {
  const EntryAnalysis sharp = AnalyzeEntry(PlanarTask(0.3, 0.8e-3, 0.5 * kDeg));
  EXPECT_FALSE(nlohmann::json::parse(EntryReportJson(sharp, nullptr, "x")).contains("chamfer"));
  const EntryAnalysis chamfered = AnalyzeEntry(PlanarTask(0.3, 0.8e-3, 0.5 * kDeg, 1e-3));
  const nlohmann::json j = nlohmann::json::parse(EntryReportJson(chamfered, nullptr, "x"));
  EXPECT_DOUBLE_EQ(j.at("chamfer").at("capture_window_m").get<double>(), 1e-3 + 20e-6);
  EXPECT_TRUE(j.at("chamfer").at("captures").get<bool>());
  EXPECT_TRUE(j.at("chamfer").at("slides").get<bool>());  // tan 45 deg = 1 > 0.3
}

TEST(ZoneMapSvg, IsWellFormedXmlWithTheTaskMarked) {
  const EntryAnalysis a = AnalyzeEntry(PlanarTask(0.3, 0.1e-3, 0.5 * kDeg));
  const ZoneMap map = SmallMap(a);
  const std::string svg = ZoneMapSvg(map, a, "planar & <odd> name.yaml");
  tinyxml2::XMLDocument doc;
  ASSERT_EQ(doc.Parse(svg.c_str(), svg.size()), tinyxml2::XML_SUCCESS) << doc.ErrorStr();
  const tinyxml2::XMLElement* root = doc.RootElement();
  ASSERT_NE(root, nullptr);
  EXPECT_STREQ(root->Name(), "svg");
  EXPECT_NE(svg.find("task: one_point"), std::string::npos);
  EXPECT_NE(svg.find("planar &amp; &lt;odd&gt; name.yaml"), std::string::npos);
  EXPECT_NE(svg.find("µm"), std::string::npos);  // axes in micrometres at this scale
  EXPECT_EQ(svg.find("nan"), std::string::npos);
}

TEST(ZoneMapCsv, OneRowPerCell) {
  const EntryAnalysis a = AnalyzeEntry(PlanarTask(0.3, 0.1e-3, 0.5 * kDeg));
  const ZoneMap map = SmallMap(a);
  std::istringstream in(ZoneMapCsv(map));
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "theta_unc_rad,clearance_m,position_uncertainty_m,class");
  std::size_t rows = 0;
  while (std::getline(in, line)) ++rows;
  EXPECT_EQ(rows, map.cells.size());
}

TEST(EntryReportText, NamesTheClassAndUnits) {
  const EntryAnalysis a = AnalyzeEntry(PlanarTask(0.3, 0.1e-3, 0.5 * kDeg));
  const ZoneMap map = SmallMap(a);
  const std::string text = EntryReportText(a, &map, "planar.yaml");
  EXPECT_NE(text.find("classification        one_point"), std::string::npos) << text;
  EXPECT_NE(text.find("µm"), std::string::npos);
  EXPECT_NE(text.find("zone map at theta_u"), std::string::npos);
  EXPECT_NE(text.find('*'), std::string::npos);  // the task's cell
}

}  // namespace
}  // namespace finemotion::planner
