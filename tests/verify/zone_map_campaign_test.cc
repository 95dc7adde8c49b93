// The measured zone map on a tiny grid of the planar example: its cells where the analytic
// map puts them, classed as a hand computation from the closed forms (PHYSICS.md §6) says,
// planned exactly where the one-point zone holds, and an agreement that counts what the
// cells' own trials say; the same report for one and two threads; its text and figure list
// what the cells say; bad options refused.

#include "verify/zone_map_campaign.h"

#include <gtest/gtest.h>
#include <tinyxml2.h>

#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "io/task_loader.h"
#include "tests/support/sample_scale.h"
#include "tests/support/xml.h"
#include "verify/zone_map_campaign_report.h"

namespace finemotion::verify {
namespace {

using test_support::Elements;
using test_support::ParseXml;

const std::filesystem::path kSourceDir = FINEMOTION_SOURCE_DIR;

// Cell centres come from a division and a multiplication of SI values.
constexpr double kLengthTol = 1e-12;  // m

// The planar example: r = 10 mm, mu = 0.3, theta_u = 0.5 deg, c_r = 20 um, delta = 0.1 mm.
constexpr double kR = 10e-3, kMu = 0.3, kClearance = 20e-6, kDelta = 0.1e-3;
const double kThetaU = 0.5 * std::numbers::pi / 180;

// PHYSICS.md §6 written out again: the direct window and the one-point zone's delta_max.
double DirectWindow(double R) { return std::max(0.0, R - kR / std::cos(kThetaU)); }
double OnePointDeltaMax(double R) {
  const double window_tilt = std::atan(kMu) - 2 * kThetaU;
  const double entry_angle = std::acos(kR / R);
  const double w = window_tilt <= entry_angle
                       ? 2 * (R - kR * std::cos(window_tilt))
                       : 2 * std::sin(window_tilt) * std::sqrt(R * R - kR * kR);
  return w / 2;
}

TEST(ZoneMapCampaign, SuccessesNeededIsTheCeilingOf99Percent) {
  EXPECT_EQ(SuccessesNeeded(100), 99);
  EXPECT_EQ(SuccessesNeeded(200), 198);
  EXPECT_EQ(SuccessesNeeded(101), 100);  // 99.99
  EXPECT_EQ(SuccessesNeeded(50), 50);    // 49.5
  EXPECT_EQ(SuccessesNeeded(10), 10);
  EXPECT_EQ(SuccessesNeeded(1), 1);
}

TEST(ZoneMapCampaign, TinyGridMatchesTheHandTableAndAnyThreadCount) {
  const io::Task task = io::LoadTask(kSourceDir / "data/tasks/planar_peg_in_hole.yaml");
  ZoneMapCampaignOptions options;
  options.grid = 3;
  // Ten trials per cell; one in the sanitizer build (a rollout costs ten times as much).
  options.trials_per_cell = test_support::Samples(10);
  options.seed = 5;
  options.threads = 1;
  const ZoneMapCampaignResult one = RunZoneMapCampaign(task, options, {}, "planar");
  options.threads = 2;
  const ZoneMapCampaignResult two = RunZoneMapCampaign(task, options, {}, "planar");

  // The ranges of the analytic map: c_r over [0, 3 c_r]; delta over [0, 1.25 x the largest
  // of the task's delta and the one-point zone at the widest clearance].
  const double delta_top = 1.25 * std::max(kDelta, OnePointDeltaMax(kR + 3 * kClearance));
  // Hand table, rows from the smallest delta (62 um), columns from the smallest c_r (10 um):
  // 1 one-point, 2 two-point (no direct cell: the direct window at 50 um is 50 um, the lowest
  // row's delta 62 um).
  const char* kTable[] = {"111", "211", "222"};
  ASSERT_EQ(one.cells.size(), 9u);
  long expected_agreeing = 0;
  for (const MeasuredCell& c : one.cells) {
    SCOPED_TRACE("row " + std::to_string(c.row) + ", column " + std::to_string(c.column));
    EXPECT_NEAR(c.clearance, (c.column + 0.5) * kClearance, kLengthTol);
    EXPECT_NEAR(c.delta, (c.row + 0.5) * delta_top / 3, kLengthTol);
    EXPECT_DOUBLE_EQ(c.theta_unc, kThetaU);
    const double R = kR + c.clearance;
    const char hand = c.delta <= DirectWindow(R) ? 'D' : c.delta <= OnePointDeltaMax(R) ? '1' : '2';
    EXPECT_EQ(hand, kTable[c.row][c.column]);
    EXPECT_EQ(std::string(planner::ToString(c.analytic)), hand == 'D'   ? "direct"
                                                          : hand == '1' ? "one_point"
                                                                        : "two_point");
    const bool predicted = hand != '2';
    EXPECT_EQ(c.predicted_success, predicted);
    // Inside its zone the one-point planner plans for the cell's delta; beyond it, where it
    // refuses the cell's task, the cell runs the plan for the zone's edge in its wider worlds.
    EXPECT_TRUE(c.planned) << c.no_plan_reason;
    EXPECT_EQ(c.trials, options.trials_per_cell);
    if (predicted) {
      EXPECT_EQ(c.plan_delta, c.delta);
    } else {
      EXPECT_NEAR(c.plan_delta, kBeyondZonePlanShare * OnePointDeltaMax(R), kLengthTol);
      EXPECT_LT(c.plan_delta, c.delta);
    }
    long failed = 0;
    for (const auto& [reason, n] : c.failures) failed += n;
    EXPECT_EQ(c.successes + failed, c.trials);
    // Measured success: at least 99 % of the trials, i.e. every one of ten (or of one).
    const bool measured = c.planned && c.successes == c.trials;
    EXPECT_EQ(c.measured_success, measured);
    expected_agreeing += predicted == measured;
  }
  EXPECT_EQ(one.Cells(), 9);
  EXPECT_EQ(one.Agreeing(), expected_agreeing);
  EXPECT_EQ(one.TrialsRun(), 9 * options.trials_per_cell);

  // The same bytes for any thread count, timing aside.
  nlohmann::json a = nlohmann::json::parse(ZoneMapCampaignJson(one));
  nlohmann::json b = nlohmann::json::parse(ZoneMapCampaignJson(two));
  a.erase("timing");
  b.erase("timing");
  EXPECT_EQ(a.dump(), b.dump());
  EXPECT_EQ(ZoneMapCampaignText(one), ZoneMapCampaignText(two));
  EXPECT_EQ(ZoneMapCampaignSvg(one), ZoneMapCampaignSvg(two));

  // JSON: the agreement and the list of disagreeing cells say what the cells say.
  EXPECT_EQ(a.at("format"), "finemotion.zone_map_measured/1");
  EXPECT_EQ(a.at("agreement").at("agreeing"), expected_agreeing);
  EXPECT_DOUBLE_EQ(a.at("agreement").at("share").get<double>(), expected_agreeing / 9.0);
  ASSERT_EQ(a.at("cells").size(), 9u);
  std::vector<long> disagreeing;
  for (long k = 0; k < 9; ++k) {
    const auto& cell = a.at("cells")[k];
    if (cell.at("predicted_success") != cell.at("measured_success")) disagreeing.push_back(k);
    EXPECT_EQ(cell.at("wilson95").is_null(), !cell.at("planned").get<bool>());
  }
  EXPECT_EQ(a.at("disagreeing_cells").get<std::vector<long>>(), disagreeing);

  // Text: one line per disagreeing cell under its heading.
  const std::string text = ZoneMapCampaignText(one);
  const std::size_t heading =
      text.find("cells that disagree: " + std::to_string(disagreeing.size()));
  ASSERT_NE(heading, std::string::npos) << text;
  std::istringstream rest(text.substr(heading));
  std::string line;
  long rows = 0;
  while (std::getline(rest, line))
    rows += line.rfind("  ", 0) == 0 && line.find("c_r [") == std::string::npos;
  EXPECT_EQ(rows, static_cast<long>(disagreeing.size())) << text;

  // Figure: a shaded rectangle per measured success, a red ring per disagreement.
  const auto doc = ParseXml(ZoneMapCampaignSvg(one));
  long measured = 0;
  for (const MeasuredCell& c : one.cells) measured += c.measured_success;
  for (const auto* g : Elements(*doc, "g")) {
    if (g->Attribute("id") == nullptr) continue;
    std::vector<const tinyxml2::XMLElement*> found;
    if (std::string(g->Attribute("id")) == "measured-success") {
      test_support::CollectElements(g, "rect", found);
      EXPECT_EQ(static_cast<long>(found.size()), measured);
    } else if (std::string(g->Attribute("id")) == "disagreements") {
      test_support::CollectElements(g, "circle", found);
      EXPECT_EQ(found.size(), disagreeing.size());
    }
  }
}

TEST(ZoneMapCampaign, RefusesBadOptionsAndTasks) {
  const io::Task planar = io::LoadTask(kSourceDir / "data/tasks/planar_peg_in_hole.yaml");
  ZoneMapCampaignOptions options;
  options.grid = 1;
  EXPECT_THROW(RunZoneMapCampaign(planar, options), std::invalid_argument);
  options.grid = 3;
  options.trials_per_cell = 0;
  EXPECT_THROW(RunZoneMapCampaign(planar, options), std::invalid_argument);
  options.trials_per_cell = 1;
  options.theta_unc = {std::numbers::pi};  // beyond 90 deg
  EXPECT_THROW(RunZoneMapCampaign(planar, options), std::invalid_argument);
  options.theta_unc = {};
  options.model_error.mass = 1.5;
  EXPECT_THROW(RunZoneMapCampaign(planar, options), std::invalid_argument);
  options.model_error = {};
  EXPECT_THROW(RunZoneMapCampaign(io::LoadTask(kSourceDir / "data/tasks/cylinder_peg_in_hole.yaml"),
                                  options),
               std::invalid_argument);
  EXPECT_THROW(RunZoneMapCampaign(io::LoadTask(kSourceDir / "data/tasks/stacking.yaml"), options),
               std::invalid_argument);
}

}  // namespace
}  // namespace finemotion::verify
