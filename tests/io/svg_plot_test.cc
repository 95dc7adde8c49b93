#include "io/svg_plot.h"

#include <gtest/gtest.h>
#include <tinyxml2.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "tests/support/xml.h"

namespace finemotion::io {
namespace {

using test_support::Elements;
using test_support::ParseXml;

// The writer rounds coordinates to 0.001 px, so a parsed coordinate is within half of that
// of the exact value.
constexpr double kWrittenPixelTol = 5e-4;
// ToPixel itself is a couple of floating-point operations on values of a few hundred px.
constexpr double kPixelTol = 1e-9;

constexpr double kCanvasWidth = 640;
constexpr double kCanvasHeight = 480;
// The plot area, from the documented margins: what every data-drawing test checks against.
constexpr double kPlotLeft = SvgPlot::kMarginLeft;
constexpr double kPlotRight = kCanvasWidth - SvgPlot::kMarginRight;
constexpr double kPlotTop = SvgPlot::kMarginTop;
constexpr double kPlotBottom = kCanvasHeight - SvgPlot::kMarginBottom;

std::vector<std::string> Texts(const tinyxml2::XMLDocument& document) {
  std::vector<std::string> texts;
  for (const auto* element : Elements(document, "text")) {
    texts.push_back(element->GetText() == nullptr ? "" : element->GetText());
  }
  return texts;
}

std::vector<Eigen::Vector2d> ParsePoints(const char* points) {
  std::vector<Eigen::Vector2d> parsed;
  std::istringstream in(points == nullptr ? "" : points);
  double x = 0;
  double y = 0;
  char comma = 0;
  while (in >> x >> comma >> y) parsed.emplace_back(x, y);
  return parsed;
}

// The rectangle of the <clipPath> that `element`'s nearest clip group refers to.
const tinyxml2::XMLElement* ClipRectOf(const tinyxml2::XMLDocument& document,
                                       const tinyxml2::XMLElement* element) {
  for (const tinyxml2::XMLNode* node = element->Parent(); node != nullptr; node = node->Parent()) {
    const auto* group = node->ToElement();
    if (group == nullptr || group->Attribute("clip-path") == nullptr) continue;
    const std::string reference = group->Attribute("clip-path");  // "url(#id)"
    const std::string id = reference.substr(5, reference.size() - 6);
    for (const auto* clip : Elements(document, "clipPath")) {
      if (clip->Attribute("id") != nullptr && id == clip->Attribute("id")) {
        return clip->FirstChildElement("rect");
      }
    }
  }
  return nullptr;
}

void ExpectPlotArea(const tinyxml2::XMLElement* rect) {
  ASSERT_NE(rect, nullptr);
  EXPECT_NEAR(rect->DoubleAttribute("x"), kPlotLeft, kWrittenPixelTol);
  EXPECT_NEAR(rect->DoubleAttribute("y"), kPlotTop, kWrittenPixelTol);
  EXPECT_NEAR(rect->DoubleAttribute("width"), kPlotRight - kPlotLeft, kWrittenPixelTol);
  EXPECT_NEAR(rect->DoubleAttribute("height"), kPlotBottom - kPlotTop, kWrittenPixelTol);
}

PlotAxis Axis(double min, double max, double scale = 1, std::string title = "") {
  return PlotAxis{.min = min, .max = max, .scale = scale, .title = std::move(title)};
}

// ---------------------------------------------------------------------------------------
// NiceTicks

// Hand-computed: the finest 1-2-5 step giving at most 8 ticks. Ticks are compared exactly:
// each is computed from its index, so it is the double nearest the decimal written here.
TEST(NiceTicksTest, HandComputedCases) {
  using V = std::vector<double>;
  // [0, 60 µm]: step 5e-6 would give 13 ticks, 1e-5 gives 7.
  EXPECT_EQ(SvgPlot::NiceTicks(0, 60e-6), (V{0, 1e-5, 2e-5, 3e-5, 4e-5, 5e-5, 6e-5}));
  // [0, 1]: 0.1 would give 11.
  EXPECT_EQ(SvgPlot::NiceTicks(0, 1), (V{0, 0.2, 0.4, 0.6, 0.8, 1}));
  // Negative and mixed ranges.
  EXPECT_EQ(SvgPlot::NiceTicks(-3, 7), (V{-2, 0, 2, 4, 6}));
  EXPECT_EQ(SvgPlot::NiceTicks(-1, -0.1), (V{-1, -0.8, -0.6, -0.4, -0.2}));
  EXPECT_EQ(SvgPlot::NiceTicks(-0.3, 0.3), (V{-0.3, -0.2, -0.1, 0, 0.1, 0.2, 0.3}));
  // Tiny: [0, 3 nm] with step 5e-10 (2e-10 would give 16).
  EXPECT_EQ(SvgPlot::NiceTicks(0, 3e-9), (V{0, 5e-10, 1e-9, 1.5e-9, 2e-9, 2.5e-9, 3e-9}));
  // Large and offset from zero.
  EXPECT_EQ(SvgPlot::NiceTicks(0, 2.5e6), (V{0, 5e5, 1e6, 1.5e6, 2e6, 2.5e6}));
  EXPECT_EQ(SvgPlot::NiceTicks(1000, 1001), (V{1000, 1000.2, 1000.4, 1000.6, 1000.8, 1001}));
  // Ends that are not multiples of the step.
  EXPECT_EQ(SvgPlot::NiceTicks(0.11, 0.19), (V{0.12, 0.14, 0.16, 0.18}));
}

// In floating point 0.7 / 0.1 = 6.999999999999999 and -0.7 / 0.1 = -6.999999999999999: the
// range ends are multiples of the step only up to rounding, and must still get their ticks.
TEST(NiceTicksTest, EndsIncludedDespiteRounding) {
  EXPECT_EQ(SvgPlot::NiceTicks(0.3, 0.7), (std::vector<double>{0.3, 0.4, 0.5, 0.6, 0.7}));
  EXPECT_EQ(SvgPlot::NiceTicks(-0.7, -0.1),
            (std::vector<double>{-0.7, -0.6, -0.5, -0.4, -0.3, -0.2, -0.1}));
  EXPECT_EQ(SvgPlot::NiceTicks(0.3, 0.7, 9),
            (std::vector<double>{0.3, 0.35, 0.4, 0.45, 0.5, 0.55, 0.6, 0.65, 0.7}));
}

TEST(NiceTicksTest, MaxTicksChangesTheStep) {
  using V = std::vector<double>;
  EXPECT_EQ(SvgPlot::NiceTicks(0, 1, 11), (V{0, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 1}));
  EXPECT_EQ(SvgPlot::NiceTicks(0, 1, 3), (V{0, 0.5, 1}));
  EXPECT_EQ(SvgPlot::NiceTicks(0, 1, 2), (V{0, 1}));
}

// With few ticks allowed the fitting step can leave a single tick; two are always given.
TEST(NiceTicksTest, NeverFewerThanTwoTicks) {
  EXPECT_EQ(SvgPlot::NiceTicks(0.11, 0.19, 2), (std::vector<double>{0.12, 0.14, 0.16, 0.18}));
}

struct StepParts {
  int mantissa;
  int exponent;
};

// Splits a step into m x 10^k with m in {1, 2, 5}; fails the test if it is not nice.
StepParts NiceStepParts(double step) {
  // Relative tolerance on the step: ticks carry one rounding each, so their difference is
  // exact to about 1e-15 relative; 1e-9 accepts that and still rejects a step of 1.5.
  constexpr double kStepRelTol = 1e-9;
  const int exponent = static_cast<int>(std::floor(std::log10(step) + kStepRelTol));
  const double mantissa = step / std::pow(10.0, exponent);
  for (const int m : {1, 2, 5}) {
    if (std::abs(mantissa - m) < kStepRelTol * m) return {m, exponent};
  }
  ADD_FAILURE() << "step " << step << " is not 1, 2 or 5 x 10^k";
  return {0, exponent};
}

// Property test over seeded random ranges of all magnitudes and signs.
TEST(NiceTicksTest, PropertiesOnRandomRanges) {
  // Tick positions relative to the step; the same slack NiceTicks allows at the ends.
  constexpr double kRelTol = 1e-9;
  std::mt19937 random(7);
  std::uniform_real_distribution<double> exponent(-12, 6);
  std::uniform_real_distribution<double> unit(-1, 1);
  std::uniform_int_distribution<int> max_ticks_choice(2, 12);
  for (int trial = 0; trial < 3000; ++trial) {
    const double scale = std::pow(10.0, exponent(random));
    double min = unit(random) * scale;
    double max = unit(random) * scale;
    if (min == max) continue;
    if (min > max) std::swap(min, max);
    const int max_ticks = max_ticks_choice(random);
    SCOPED_TRACE(::testing::Message()
                 << "range [" << min << ", " << max << "], max_ticks " << max_ticks);

    const std::vector<double> ticks = SvgPlot::NiceTicks(min, max, max_ticks);
    ASSERT_GE(ticks.size(), 2u);
    // At most max_ticks; below 6 allowed ticks, keeping two can need up to 5.
    EXPECT_LE(static_cast<int>(ticks.size()), std::max(max_ticks, 5));

    const double step = ticks[1] - ticks[0];
    const StepParts parts = NiceStepParts(step);
    for (std::size_t i = 1; i < ticks.size(); ++i) {
      EXPECT_NEAR(ticks[i] - ticks[i - 1], step, kRelTol * step);
    }
    for (const double tick : ticks) {
      EXPECT_NEAR(tick / step, std::round(tick / step),
                  kRelTol * std::max(1.0, std::abs(tick / step)))
          << "tick " << tick << " is not a multiple of the step";
      EXPECT_GE(tick, min - kRelTol * step);
      EXPECT_LE(tick, max + kRelTol * step);
    }
    // Covers the range: no multiple of the step inside it is missing at either end.
    EXPECT_LT(ticks.front() - step, min - kRelTol * step);
    EXPECT_GT(ticks.back() + step, max + kRelTol * step);
    // The finest such step: the next finer 1-2-5 step would exceed max_ticks. (Not claimed
    // when fewer than 6 ticks are allowed: there the two-tick rule can pick the finer step.)
    if (max_ticks >= 6) {
      // 1 x 10^k -> 5 x 10^(k-1), 2 -> 1, 5 -> 2.
      const double finer = parts.mantissa == 5 ? 0.4 * step : 0.5 * step;
      const double finer_count =
          std::floor(max / finer + kRelTol) - std::ceil(min / finer - kRelTol) + 1;
      EXPECT_GT(finer_count, max_ticks) << "step " << step << " is coarser than needed";
    }
  }
}

TEST(NiceTicksTest, BadRangeIsAnInternalError) {
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(SvgPlot::NiceTicks(1, 1), std::logic_error);
  EXPECT_THROW(SvgPlot::NiceTicks(2, 1), std::logic_error);
  EXPECT_THROW(SvgPlot::NiceTicks(kNaN, 1), std::logic_error);
  EXPECT_THROW(SvgPlot::NiceTicks(0, std::numeric_limits<double>::infinity()), std::logic_error);
  EXPECT_THROW(SvgPlot::NiceTicks(0, 1, 1), std::logic_error);
}

// ---------------------------------------------------------------------------------------
// Layout and data

TEST(SvgPlotTest, ToPixelMapsDataCornersToPlotCorners) {
  SvgWriter svg(kCanvasWidth, kCanvasHeight);
  const SvgPlot plot(svg, Axis(-2, 3), Axis(10, 20), "");
  const Eigen::Vector2d bottom_left = plot.ToPixel(-2, 10);
  const Eigen::Vector2d top_right = plot.ToPixel(3, 20);
  EXPECT_NEAR(bottom_left.x(), kPlotLeft, kPixelTol);
  EXPECT_NEAR(bottom_left.y(), kPlotBottom, kPixelTol);  // data y up, pixel y down
  EXPECT_NEAR(top_right.x(), kPlotRight, kPixelTol);
  EXPECT_NEAR(top_right.y(), kPlotTop, kPixelTol);
  const Eigen::Vector2d centre = plot.ToPixel(0.5, 15);
  EXPECT_NEAR(centre.x(), (kPlotLeft + kPlotRight) / 2, kPixelTol);
  EXPECT_NEAR(centre.y(), (kPlotTop + kPlotBottom) / 2, kPixelTol);
  // Linear beyond the range too: data outside maps outside the plot area.
  EXPECT_NEAR(plot.ToPixel(8, 10).x(), kPlotRight + (kPlotRight - kPlotLeft), kPixelTol);
}

TEST(SvgPlotTest, PolylineAtDataCornersLandsOnPlotCornersInsideTheClip) {
  SvgWriter svg(kCanvasWidth, kCanvasHeight);
  SvgPlot plot(svg, Axis(0, 60e-6, 1e6), Axis(0, 1), "");
  plot.Polyline({{0, 0}, {60e-6, 1}, {0, 1}, {60e-6, 0}}, {.stroke = "black"});
  const auto document = ParseXml(svg.Finish());

  const auto polylines = Elements(*document, "polyline");
  ASSERT_EQ(polylines.size(), 1u);
  const auto points = ParsePoints(polylines[0]->Attribute("points"));
  ASSERT_EQ(points.size(), 4u);
  const std::vector<Eigen::Vector2d> expected = {{kPlotLeft, kPlotBottom},
                                                 {kPlotRight, kPlotTop},
                                                 {kPlotLeft, kPlotTop},
                                                 {kPlotRight, kPlotBottom}};
  for (std::size_t i = 0; i < expected.size(); ++i) {
    EXPECT_NEAR(points[i].x(), expected[i].x(), kWrittenPixelTol) << "point " << i;
    EXPECT_NEAR(points[i].y(), expected[i].y(), kWrittenPixelTol) << "point " << i;
  }
  ExpectPlotArea(ClipRectOf(*document, polylines[0]));
}

TEST(SvgPlotTest, PolygonAndMarkerAreClippedToThePlotArea) {
  SvgWriter svg(kCanvasWidth, kCanvasHeight);
  SvgPlot plot(svg, Axis(0, 1), Axis(0, 1), "");
  // Reaches well outside the axis range; the clip, not the data, keeps it in the frame.
  plot.Polygon({{-1, -1}, {2, 0.5}, {0.5, 2}}, {.fill = "#ff7f0e"});
  plot.Marker(0.25, 0.75, "task", {.stroke = "black"});
  const auto document = ParseXml(svg.Finish());

  const auto polygons = Elements(*document, "polygon");
  ASSERT_EQ(polygons.size(), 1u);
  ExpectPlotArea(ClipRectOf(*document, polygons[0]));

  const auto circles = Elements(*document, "circle");
  ASSERT_EQ(circles.size(), 1u);
  const Eigen::Vector2d at = plot.ToPixel(0.25, 0.75);
  EXPECT_NEAR(circles[0]->DoubleAttribute("cx"), at.x(), kWrittenPixelTol);
  EXPECT_NEAR(circles[0]->DoubleAttribute("cy"), at.y(), kWrittenPixelTol);
  ExpectPlotArea(ClipRectOf(*document, circles[0]));
  EXPECT_EQ(Texts(*document), std::vector<std::string>{"task"});
}

TEST(SvgPlotTest, RectIsCutToTheAxisRange) {
  SvgWriter svg(kCanvasWidth, kCanvasHeight);
  SvgPlot plot(svg, Axis(0, 10), Axis(0, 10), "");
  plot.Rect(2, 3, 4, 5, {.fill = "red"});      // inside
  plot.Rect(4, 5, 2, 3, {.fill = "red"});      // same, corners swapped
  plot.Rect(-5, 8, 5, 20, {.fill = "green"});  // sticks out left and top
  plot.Rect(11, 0, 12, 1, {.fill = "blue"});   // entirely outside: not drawn
  plot.Rect(3, 3, 3, 5, {.fill = "blue"});     // zero width: not drawn
  const auto document = ParseXml(svg.Finish());

  std::vector<const tinyxml2::XMLElement*> drawn;
  for (const auto* rect : Elements(*document, "rect")) {
    if (rect->Parent()->ToElement() != nullptr &&
        std::string_view(rect->Parent()->ToElement()->Name()) == "clipPath") {
      continue;  // the plot's own clip rectangle
    }
    drawn.push_back(rect);
  }
  ASSERT_EQ(drawn.size(), 3u);
  const double px_per_unit_x = (kPlotRight - kPlotLeft) / 10;
  const double px_per_unit_y = (kPlotBottom - kPlotTop) / 10;
  for (int i = 0; i < 2; ++i) {
    EXPECT_NEAR(drawn[i]->DoubleAttribute("x"), kPlotLeft + 2 * px_per_unit_x, kWrittenPixelTol);
    EXPECT_NEAR(drawn[i]->DoubleAttribute("y"), kPlotBottom - 5 * px_per_unit_y, kWrittenPixelTol);
    EXPECT_NEAR(drawn[i]->DoubleAttribute("width"), 2 * px_per_unit_x, kWrittenPixelTol);
    EXPECT_NEAR(drawn[i]->DoubleAttribute("height"), 2 * px_per_unit_y, kWrittenPixelTol);
  }
  EXPECT_NEAR(drawn[2]->DoubleAttribute("x"), kPlotLeft, kWrittenPixelTol);
  EXPECT_NEAR(drawn[2]->DoubleAttribute("y"), kPlotTop, kWrittenPixelTol);
  EXPECT_NEAR(drawn[2]->DoubleAttribute("width"), 5 * px_per_unit_x, kWrittenPixelTol);
  EXPECT_NEAR(drawn[2]->DoubleAttribute("height"), 2 * px_per_unit_y, kWrittenPixelTol);
}

TEST(SvgPlotTest, DrawAxesLabelsTicksAndTitles) {
  SvgWriter svg(kCanvasWidth, kCanvasHeight);
  SvgPlot plot(svg, Axis(0, 60e-6, 1e6, "radial clearance c_r [\u00b5m]"),
               Axis(0, 1, 1, "P(entry) <est> & \"q\""), "Entry zones");
  plot.DrawAxes();
  const auto document = ParseXml(svg.Finish());

  // Golden list: x ticks every 10 µm shown as plain integers, y every 0.2 without binary
  // noise, then the two axis titles and the figure title, escaped text read back intact.
  EXPECT_EQ(Texts(*document),
            (std::vector<std::string>{"0", "10", "20", "30", "40", "50", "60", "0", "0.2", "0.4",
                                      "0.6", "0.8", "1", "radial clearance c_r [\u00b5m]",
                                      "P(entry) <est> & \"q\"", "Entry zones"}));
  const auto texts = Elements(*document, "text");
  // The first and last x labels sit under the plot-area corners.
  EXPECT_NEAR(texts[0]->DoubleAttribute("x"), kPlotLeft, kWrittenPixelTol);
  EXPECT_NEAR(texts[6]->DoubleAttribute("x"), kPlotRight, kWrittenPixelTol);
  EXPECT_GT(texts[0]->DoubleAttribute("y"), kPlotBottom);
  // y labels left of the frame, the top one level with the top edge (within the baseline
  // drop of a third of a font size).
  constexpr double kBaselineDropTol = 5;
  EXPECT_LT(texts[12]->DoubleAttribute("x"), kPlotLeft);
  EXPECT_NEAR(texts[12]->DoubleAttribute("y"), kPlotTop, kBaselineDropTol);
  // The y title reads bottom to top.
  EXPECT_EQ(std::string(texts[14]->Attribute("transform")).rfind("rotate(-90 ", 0), 0u);

  // The frame is the plot area.
  bool frame_found = false;
  for (const auto* rect : Elements(*document, "rect")) {
    if (rect->Attribute("stroke") != nullptr &&
        std::string_view(rect->Attribute("stroke")) == "black") {
      ExpectPlotArea(rect);
      frame_found = true;
    }
  }
  EXPECT_TRUE(frame_found);
  // A grid line and a tick mark per tick: 7 + 6 of each.
  EXPECT_EQ(Elements(*document, "line").size(), 2u * (7 + 6));
}

TEST(SvgPlotTest, CategoricalAxisNamesEachCategoryAtItsValueWithoutGrid) {
  SvgWriter svg(kCanvasWidth, kCanvasHeight);
  const std::vector<std::string> names = {"one_point", "spiral_search", "tilted_peg"};
  SvgPlot plot(svg, Axis(-0.5, 2.5), Axis(0, 1), "");
  plot.SetXCategories(names);
  plot.DrawAxes();
  const auto document = ParseXml(svg.Finish());
  const std::vector<std::string> texts = Texts(*document);
  ASSERT_GE(texts.size(), 3u);
  EXPECT_EQ(std::vector<std::string>(texts.begin(), texts.begin() + 3), names);
  // Category k at value k: the plot's three equal thirds have their centres there.
  const double third = (kPlotRight - kPlotLeft) / 3;
  const auto text_elements = Elements(*document, "text");
  for (int k = 0; k < 3; ++k) {
    EXPECT_NEAR(text_elements[k]->DoubleAttribute("x"), kPlotLeft + (k + 0.5) * third,
                kWrittenPixelTol);
  }
  // No vertical grid line: 3 x ticks, and the y axis's 6 ticks (0, 0.2, ..., 1) with their
  // grid lines.
  EXPECT_EQ(Elements(*document, "line").size(), 3u + 2u * 6);
  // A category outside the range is a caller bug.
  SvgWriter other(kCanvasWidth, kCanvasHeight);
  SvgPlot narrow(other, Axis(-0.5, 1.5), Axis(0, 1), "");
  EXPECT_THROW(narrow.SetXCategories(names), std::logic_error);
}

TEST(SvgPlotTest, TickLabelsHaveNoSignedZeroOrNoise) {
  SvgWriter svg(kCanvasWidth, kCanvasHeight);
  SvgPlot plot(svg, Axis(-0.3, 0.3), Axis(0, 3e-9, 1e9), "");
  plot.DrawAxes();
  const auto document = ParseXml(svg.Finish());
  EXPECT_EQ(Texts(*document),
            (std::vector<std::string>{"-0.3", "-0.2", "-0.1", "0", "0.1", "0.2", "0.3", "0", "0.5",
                                      "1", "1.5", "2", "2.5", "3"}));
}

// Ticks 0.2 apart near 1000 need five significant digits, more than a fixed default.
TEST(SvgPlotTest, TickLabelsResolveTheStepFarFromZero) {
  SvgWriter svg(kCanvasWidth, kCanvasHeight);
  SvgPlot plot(svg, Axis(1000, 1001), Axis(-1e-3, 0, 1e3), "");
  plot.DrawAxes();
  const auto document = ParseXml(svg.Finish());
  const std::vector<std::string> texts = Texts(*document);
  ASSERT_GE(texts.size(), 6u);
  EXPECT_EQ(std::vector<std::string>(texts.begin(), texts.begin() + 6),
            (std::vector<std::string>{"1000", "1000.2", "1000.4", "1000.6", "1000.8", "1001"}));
  EXPECT_EQ(std::vector<std::string>(texts.begin() + 6, texts.end()),
            (std::vector<std::string>{"-1", "-0.8", "-0.6", "-0.4", "-0.2", "0"}));
}

// Ticks are nice in the shown unit: radians shown in degrees get 2° steps, placed where
// those angles fall in radians.
TEST(SvgPlotTest, TicksAreNiceInTheShownUnit) {
  constexpr double kDegreesPerRadian = 180 / 3.14159265358979323846;
  SvgWriter svg(kCanvasWidth, kCanvasHeight);
  SvgPlot plot(svg, Axis(0, 1), Axis(0, 0.3, kDegreesPerRadian), "");
  plot.DrawAxes();
  const auto document = ParseXml(svg.Finish());
  const std::vector<std::string> texts = Texts(*document);
  ASSERT_EQ(texts.size(), 6u + 9u);
  EXPECT_EQ(std::vector<std::string>(texts.begin() + 6, texts.end()),
            (std::vector<std::string>{"0", "2", "4", "6", "8", "10", "12", "14", "16"}));
  // The 16° tick mark: 16° is 16 / (0.3 rad in degrees) of the way up the plot area.
  const double expected_y = kPlotBottom - 16 / (0.3 * kDegreesPerRadian) * (kPlotBottom - kPlotTop);
  bool tick_found = false;
  for (const auto* line : Elements(*document, "line")) {
    if (line->DoubleAttribute("x2") == kPlotLeft && line->DoubleAttribute("x1") < kPlotLeft &&
        std::abs(line->DoubleAttribute("y1") - expected_y) < kWrittenPixelTol) {
      tick_found = true;
    }
  }
  EXPECT_TRUE(tick_found) << "no y tick mark at " << expected_y << " px";
}

TEST(SvgPlotTest, LegendBoxInTheTopRightWithOneRowPerEntry) {
  SvgWriter svg(kCanvasWidth, kCanvasHeight);
  SvgPlot plot(svg, Axis(0, 1), Axis(0, 1), "");
  plot.Legend({{.label = "enters", .style = {.fill = "#2ca02c"}, .swatch = true},
               {.label = "trace <F_z>", .style = {.stroke = "#1f77b4", .dash = "4 2"}}});
  const auto document = ParseXml(svg.Finish());

  const tinyxml2::XMLElement* box = nullptr;
  const tinyxml2::XMLElement* swatch = nullptr;
  for (const auto* rect : Elements(*document, "rect")) {
    const char* fill = rect->Attribute("fill");
    if (fill != nullptr && std::string_view(fill) == "white") box = rect;
    if (fill != nullptr && std::string_view(fill) == "#2ca02c") swatch = rect;
  }
  ASSERT_NE(box, nullptr);
  ASSERT_NE(swatch, nullptr);
  const double box_left = box->DoubleAttribute("x");
  const double box_top = box->DoubleAttribute("y");
  const double box_right = box_left + box->DoubleAttribute("width");
  const double box_bottom = box_top + box->DoubleAttribute("height");
  // Semi-opaque, inside the plot area, in its top-right quadrant.
  EXPECT_GT(box->DoubleAttribute("fill-opacity"), 0);
  EXPECT_LT(box->DoubleAttribute("fill-opacity"), 1);
  EXPECT_LE(box_right, kPlotRight);
  EXPECT_GE(box_top, kPlotTop);
  EXPECT_GT(box_left, (kPlotLeft + kPlotRight) / 2);
  EXPECT_LT(box_bottom, (kPlotTop + kPlotBottom) / 2);

  EXPECT_EQ(Texts(*document), (std::vector<std::string>{"enters", "trace <F_z>"}));
  const auto texts = Elements(*document, "text");
  const auto lines = Elements(*document, "line");
  ASSERT_EQ(lines.size(), 1u);
  EXPECT_STREQ(lines[0]->Attribute("stroke"), "#1f77b4");
  EXPECT_STREQ(lines[0]->Attribute("stroke-dasharray"), "4 2");
  // Rows top to bottom, each sample beside its label, everything inside the box.
  EXPECT_LT(texts[0]->DoubleAttribute("y"), texts[1]->DoubleAttribute("y"));
  for (const auto* element : {texts[0], texts[1]}) {
    EXPECT_GT(element->DoubleAttribute("y"), box_top);
    EXPECT_LT(element->DoubleAttribute("y"), box_bottom);
    EXPECT_GT(element->DoubleAttribute("x"), box_left);
  }
  EXPECT_GT(swatch->DoubleAttribute("x"), box_left);
  EXPECT_LT(swatch->DoubleAttribute("y"), texts[0]->DoubleAttribute("y"));
  EXPECT_GT(lines[0]->DoubleAttribute("y1"), texts[0]->DoubleAttribute("y"));
  EXPECT_LT(lines[0]->DoubleAttribute("y1"), texts[1]->DoubleAttribute("y"));
}

TEST(SvgPlotTest, LegendGoesToTheCornerAskedFor) {
  for (LegendCorner corner :
       {LegendCorner::kTopLeft, LegendCorner::kBottomLeft, LegendCorner::kBottomRight}) {
    SvgWriter svg(kCanvasWidth, kCanvasHeight);
    SvgPlot plot(svg, Axis(0, 1), Axis(0, 1), "");
    plot.Legend({{.label = "enters", .style = {.fill = "#2ca02c"}, .swatch = true}}, corner);
    const auto document = ParseXml(svg.Finish());
    const tinyxml2::XMLElement* box = nullptr;
    for (const auto* rect : Elements(*document, "rect")) {
      const char* fill = rect->Attribute("fill");
      if (fill != nullptr && std::string_view(fill) == "white") box = rect;
    }
    ASSERT_NE(box, nullptr);
    const double centre_x = box->DoubleAttribute("x") + box->DoubleAttribute("width") / 2;
    const double centre_y = box->DoubleAttribute("y") + box->DoubleAttribute("height") / 2;
    const bool left = corner != LegendCorner::kBottomRight;
    const bool top = corner == LegendCorner::kTopLeft;
    EXPECT_EQ(centre_x < (kPlotLeft + kPlotRight) / 2, left);
    EXPECT_EQ(centre_y < (kPlotTop + kPlotBottom) / 2, top);
    EXPECT_GE(box->DoubleAttribute("x"), kPlotLeft);
    EXPECT_LE(box->DoubleAttribute("y") + box->DoubleAttribute("height"), kPlotBottom);
  }
}

TEST(SvgPlotTest, WholeFigureIsWellFormed) {
  SvgWriter svg(kCanvasWidth, kCanvasHeight);
  svg.Title("figure & <title>");
  SvgPlot plot(svg, Axis(0, 60e-6, 1e6, "c_r [\u00b5m]"),
               Axis(0, 0.5, 180 / 3.14159265358979, "tilt [\u00b0]"), "zones");
  plot.Rect(0, 0, 30e-6, 0.25, {.fill = "#2ca02c", .fill_opacity = 0.5});
  plot.Polyline({{0, 0}, {60e-6, 0.5}}, {.stroke = "black"});
  plot.Marker(59e-6, 0.49, "task", {.stroke = "red"});
  plot.DrawAxes();
  plot.Legend({{.label = "enters", .style = {.fill = "#2ca02c"}, .swatch = true}});
  const auto document = ParseXml(svg.Finish());
  EXPECT_STREQ(document->RootElement()->Name(), "svg");
  EXPECT_STREQ(document->RootElement()->Attribute("xmlns"), "http://www.w3.org/2000/svg");
}

TEST(SvgPlotTest, InvalidSetupIsAnInternalError) {
  SvgWriter svg(kCanvasWidth, kCanvasHeight);
  EXPECT_THROW(SvgPlot(svg, Axis(1, 1), Axis(0, 1), ""), std::logic_error);
  EXPECT_THROW(SvgPlot(svg, Axis(0, 1), Axis(2, 1), ""), std::logic_error);
  EXPECT_THROW(SvgPlot(svg, Axis(0, 1, 0), Axis(0, 1), ""), std::logic_error);
  SvgWriter small(SvgPlot::kMarginLeft + SvgPlot::kMarginRight, kCanvasHeight);
  EXPECT_THROW(SvgPlot(small, Axis(0, 1), Axis(0, 1), ""), std::logic_error);

  SvgPlot plot(svg, Axis(0, 1), Axis(0, 1), "");
  EXPECT_THROW(plot.ToPixel(std::numeric_limits<double>::quiet_NaN(), 0), std::logic_error);
  EXPECT_THROW(plot.Polyline({{0, 0}, {std::numeric_limits<double>::infinity(), 0}}, {}),
               std::logic_error);
}

}  // namespace
}  // namespace finemotion::io
