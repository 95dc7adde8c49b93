// The campaign figure read back with tinyxml2 (a reader independent of our writer): one
// marker per trial where its world is, coloured by its outcome; one bar per strategy whose
// height is its success rate, with its Wilson interval. The campaign is made by hand, so
// every expected figure is known without running a simulation.

#include "verify/campaign_svg.h"

#include <gtest/gtest.h>
#include <tinyxml2.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "io/task_loader.h"
#include "tests/support/xml.h"
#include "verify/statistics.h"

namespace finemotion::verify {
namespace {

using test_support::Elements;
using test_support::ParseXml;

const std::filesystem::path kSourceDir = FINEMOTION_SOURCE_DIR;

// The writer rounds to 0.001 px; a ratio of two such lengths of ~100 px is good to 1e-5.
constexpr double kPixelTol = 1e-3;
constexpr double kRatioTol = 1e-4;

// Wilson's score interval written out here again, from the formula (Wilson 1927), so the
// whiskers are checked against something other than verify/statistics.cc.
Interval Wilson(double k, double n) {
  constexpr double z = 1.959963984540054;
  const double p = k / n, z2 = z * z;
  const double centre = (p + z2 / (2 * n)) / (1 + z2 / n);
  const double half = z * std::sqrt(p * (1 - p) / n + z2 / (4 * n * n)) / (1 + z2 / n);
  return {centre - half, centre + half};
}

struct Fixture {
  io::Task task;
  CampaignResult result;
};

// Eight worlds spread over the task's bounds, and three strategies: the first succeeds in
// trials 0, 2, 4 and fails in the others (missed, missed, wedged, jammed, missed); the
// second never succeeds; the third always does.
Fixture HandMadeCampaign(int dimension) {
  Fixture f;
  f.task = io::LoadTask(kSourceDir / (dimension == 2 ? "data/tasks/planar_peg_in_hole.yaml"
                                                     : "data/tasks/cylinder_peg_in_hole.yaml"));
  constexpr int kTrials = 8;
  const double delta = f.task.uncertainty.position, theta = f.task.uncertainty.orientation;
  f.result.dimension = dimension;
  f.result.task_source = "hand-made";
  f.result.options.trials = kTrials;
  for (int i = 0; i < kTrials; ++i) {
    SampledWorld w;
    w.trial = static_cast<std::uint64_t>(i);
    // Distinct, unordered values inside the bounds: (3i mod 8) and (5i mod 8) permute 0..7.
    const double u = (3 * i % kTrials) / (kTrials - 1.0), v = (5 * i % kTrials) / (kTrials - 1.0);
    w.offset = {delta * (2 * u - 1), dimension == 2 ? 0.0 : delta * (2 * v - 1) * 0.7};
    w.tilt = dimension == 2 ? theta * (2 * v - 1) : theta * v;
    f.result.worlds.push_back(w);
  }
  using control::FailureReason;
  const std::vector<FailureReason> first = {
      FailureReason::kNone, FailureReason::kMissed, FailureReason::kNone,   FailureReason::kMissed,
      FailureReason::kNone, FailureReason::kWedged, FailureReason::kJammed, FailureReason::kMissed};
  for (const char* name : {"one_point", "position_only", "tilted_peg"}) {
    StrategyOutcomes s;
    s.strategy = name;
    for (int i = 0; i < kTrials; ++i) {
      TrialOutcome o;
      o.trial = static_cast<std::uint64_t>(i);
      const std::string n = name;
      o.reason = n == "one_point"       ? first[i]
                 : n == "position_only" ? FailureReason::kJammed
                                        : FailureReason::kNone;
      o.success = o.reason == FailureReason::kNone;
      s.trials.push_back(o);
    }
    f.result.strategies.push_back(s);
  }
  return f;
}

// The elements called `name` inside the group with id `id`.
std::vector<const tinyxml2::XMLElement*> InGroup(const tinyxml2::XMLDocument& doc,
                                                 const std::string& id, const std::string& name) {
  for (const auto* g : Elements(doc, "g")) {
    if (g->Attribute("id") != nullptr && id == g->Attribute("id")) {
      std::vector<const tinyxml2::XMLElement*> found;
      test_support::CollectElements(g, name, found);
      return found;
    }
  }
  ADD_FAILURE() << "no group " << id;
  return {};
}

std::vector<double> PolylineYs(const tinyxml2::XMLElement* polyline) {
  std::vector<double> ys;
  std::istringstream in(polyline->Attribute("points"));
  double x = 0, y = 0;
  char comma = 0;
  while (in >> x >> comma >> y) ys.push_back(y);
  return ys;
}

TEST(CampaignSvg, OneMarkerPerTrialColouredByOutcomeWhereItsWorldIs) {
  for (int dimension : {2, 3}) {
    SCOPED_TRACE(dimension);
    const Fixture f = HandMadeCampaign(dimension);
    const auto doc = ParseXml(CampaignSvg(f.result, f.task));
    const auto markers = InGroup(*doc, "trials", "circle");
    ASSERT_EQ(markers.size(), f.result.worlds.size());
    // Same colour, same outcome: the colour classes are the outcome classes of the first
    // strategy ({0, 2, 4} success, {1, 3, 7} missed, {5} wedged, {6} jammed).
    std::map<std::string, std::vector<int>> by_colour;
    for (int i = 0; i < static_cast<int>(markers.size()); ++i) {
      by_colour[markers[i]->Attribute("fill")].push_back(i);
    }
    std::vector<std::vector<int>> classes;
    for (const auto& [colour, trials] : by_colour) classes.push_back(trials);
    std::sort(classes.begin(), classes.end());
    EXPECT_EQ(classes, (std::vector<std::vector<int>>{{0, 2, 4}, {1, 3, 7}, {5}, {6}}));
    // x grows with dx; y (pixels, down) falls as the tilt (2D) or dy (3D) grows.
    for (std::size_t a = 0; a < markers.size(); ++a) {
      for (std::size_t b = 0; b < markers.size(); ++b) {
        const SampledWorld &wa = f.result.worlds[a], &wb = f.result.worlds[b];
        if (wa.offset.x() < wb.offset.x()) {
          EXPECT_LT(markers[a]->DoubleAttribute("cx"), markers[b]->DoubleAttribute("cx"));
        }
        const double ya = dimension == 2 ? wa.tilt : wa.offset.y();
        const double yb = dimension == 2 ? wb.tilt : wb.offset.y();
        if (ya < yb) {
          EXPECT_GT(markers[a]->DoubleAttribute("cy"), markers[b]->DoubleAttribute("cy"));
        }
      }
    }
  }
}

TEST(CampaignSvg, OneBarPerStrategyAsHighAsItsSuccessRateWithItsWilsonInterval) {
  const Fixture f = HandMadeCampaign(2);
  const auto doc = ParseXml(CampaignSvg(f.result, f.task));
  const auto bars = InGroup(*doc, "strategy-bars", "rect");
  ASSERT_EQ(bars.size(), 3u);
  // The bar panel's frame: the black-stroked plot area around the bars.
  const tinyxml2::XMLElement* frame = nullptr;
  for (const auto* rect : Elements(*doc, "rect")) {
    if (rect->Attribute("stroke") != nullptr && std::string(rect->Attribute("stroke")) == "black" &&
        rect->DoubleAttribute("x") < bars[0]->DoubleAttribute("x")) {
      frame = rect;  // the last such frame is the right panel's
    }
  }
  ASSERT_NE(frame, nullptr);
  const double bottom = frame->DoubleAttribute("y") + frame->DoubleAttribute("height");
  const double height = frame->DoubleAttribute("height");
  const double rates[] = {3.0 / 8, 0, 1};
  const auto whiskers = InGroup(*doc, "wilson-intervals", "polyline");
  ASSERT_EQ(whiskers.size(), 3u);
  for (int k = 0; k < 3; ++k) {
    SCOPED_TRACE(k);
    const auto* bar = bars[k];
    EXPECT_NEAR(bar->DoubleAttribute("y") + bar->DoubleAttribute("height"), bottom, kPixelTol);
    EXPECT_NEAR(bar->DoubleAttribute("height") / height, rates[k], kRatioTol);
    if (k > 0) {
      EXPECT_GT(bar->DoubleAttribute("x"), bars[k - 1]->DoubleAttribute("x"));
    }
    const std::vector<double> ys = PolylineYs(whiskers[k]);
    ASSERT_FALSE(ys.empty());
    const Interval expected = Wilson(rates[k] * 8, 8);
    EXPECT_NEAR((bottom - *std::max_element(ys.begin(), ys.end())) / height, expected.low,
                kRatioTol);
    EXPECT_NEAR((bottom - *std::min_element(ys.begin(), ys.end())) / height, expected.high,
                kRatioTol);
  }
  // The strategies are named under their bars.
  std::vector<std::string> texts;
  for (const auto* t : Elements(*doc, "text")) texts.push_back(t->GetText() ? t->GetText() : "");
  for (const char* name : {"one_point", "position_only", "tilted_peg"}) {
    EXPECT_NE(std::find(texts.begin(), texts.end(), name), texts.end()) << name;
  }
}

}  // namespace
}  // namespace finemotion::verify
