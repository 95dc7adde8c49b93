#include "verify/campaign_svg.h"

#include <algorithm>
#include <cstddef>
#include <numbers>
#include <string>
#include <vector>

#include "geometry/demand.h"
#include "io/format.h"
#include "io/svg_plot.h"
#include "io/svg_writer.h"
#include "verify/statistics.h"

namespace finemotion::verify {
namespace {

constexpr double kRadToDeg = 180.0 / std::numbers::pi;
constexpr double kMetresToMicrometres = 1e6;

// Layout, px. The scatter is square-ish so that a uniform sample looks uniform; the bar
// panel grows with the number of strategies so that every name fits under its bar.
constexpr double kCanvasHeight = 480;
constexpr double kScatterWidth = 520;
constexpr double kMinBarSlotPx = 80;
constexpr double kMinBarPanelPx = 330;  // room for the panel's title
// Tick labels are 11 px; an average glyph is about 0.6 em wide (as in io/svg_plot.cc), plus
// some air between neighbouring names.
constexpr double kNameGlyphPx = 0.6 * 11;
constexpr double kNameAirPx = 14;
constexpr double kBarWidth = 0.6;      // of a category's slot
constexpr double kWhiskerWidth = 0.2;  // of a category's slot

// The samples lie within the task's bounds; a little room keeps edge points off the frame.
constexpr double kRangePadding = 1.05;
// A bound of zero (an exact task) would give an empty axis: show a small range around 0.
constexpr double kFallbackOffset = 1e-6;  // m
constexpr double kFallbackTilt = 1e-4;    // rad
// The legend box's rows and padding (as io/svg_plot.cc draws it), to keep room for it above
// the samples rather than over them.
constexpr double kLegendRowPx = 18;
constexpr double kLegendChromePx = 2 * 8 + 10;

constexpr double kMarkerOpacity = 0.75;  // overlapping points stay visible
constexpr const char* kSuccessColour = "#1a9850";
constexpr const char* kBarColour = "#92c5de";
constexpr const char* kWhiskerColour = "black";

struct Outcome {
  control::FailureReason reason;  // kNone: success
  const char* colour;
};
// Success, then the failure reasons in the enum's order (as the report lists them).
constexpr Outcome kOutcomes[] = {
    {control::FailureReason::kNone, kSuccessColour},
    {control::FailureReason::kMissed, "#d73027"},
    {control::FailureReason::kJammed, "#fc8d59"},
    {control::FailureReason::kWedged, "#7570b3"},
    {control::FailureReason::kSlipped, "#e7298a"},
    {control::FailureReason::kForceLimit, "#a6761d"},
    {control::FailureReason::kTimeout, "#666666"},
    {control::FailureReason::kUnstable, "#000000"},
};

std::size_t OutcomeIndex(const TrialOutcome& o) {
  const control::FailureReason reason = o.success ? control::FailureReason::kNone : o.reason;
  for (std::size_t k = 0; k < std::size(kOutcomes); ++k) {
    if (kOutcomes[k].reason == reason) return k;
  }
  FM_DEMAND(false, "a failed trial without a failure reason");
}

double HalfRange(double bound, double fallback) {
  return bound > 0 ? kRangePadding * bound : fallback;
}

void DrawScatter(io::SvgWriter& svg, const CampaignResult& result, const io::Task& task) {
  const StrategyOutcomes& first = result.strategies.front();
  std::vector<long> counts(std::size(kOutcomes), 0);
  for (const TrialOutcome& o : first.trials) ++counts[OutcomeIndex(o)];
  std::vector<io::LegendEntry> legend;
  for (std::size_t k = 0; k < std::size(kOutcomes); ++k) {
    if (counts[k] == 0) continue;
    const std::string name = kOutcomes[k].reason == control::FailureReason::kNone
                                 ? std::string("success")
                                 : std::string(control::ToString(kOutcomes[k].reason));
    legend.push_back({name + " (" + std::to_string(counts[k]) + ")",
                      io::SvgStyle{.fill = kOutcomes[k].colour}, true});
  }

  const bool planar = result.dimension == 2;
  const double x_half = HalfRange(task.uncertainty.position, kFallbackOffset);
  const double y_half = planar ? HalfRange(task.uncertainty.orientation, kFallbackTilt) : x_half;
  // Extend the y range upward by the legend's height, so the legend sits above the samples.
  const double plot_px = kCanvasHeight - io::SvgPlot::kMarginTop - io::SvgPlot::kMarginBottom;
  const double legend_px = kLegendChromePx + kLegendRowPx * static_cast<double>(legend.size());
  const double legend_share = std::min(0.5, legend_px / plot_px);
  const double y_max = y_half + 2 * y_half * legend_share / (1 - legend_share);
  const io::PlotAxis x{-x_half, x_half, kMetresToMicrometres, "lateral offset dx [µm]"};
  const io::PlotAxis y =
      planar ? io::PlotAxis{-y_half, y_max, kRadToDeg, "hole tilt [°]"}
             : io::PlotAxis{-y_half, y_max, kMetresToMicrometres, "lateral offset dy [µm]"};
  io::SvgPlot plot(svg, x, y, "Sampled worlds: " + first.strategy + "'s outcome",
                   {0, 0, kScatterWidth, kCanvasHeight});
  plot.DrawAxes();
  svg.BeginGroup("trials");
  for (std::size_t i = 0; i < first.trials.size(); ++i) {
    const SampledWorld& w = result.worlds[i];
    const double y_value = planar ? w.tilt : w.offset.y();
    plot.Marker(
        w.offset.x(), y_value, "",
        {.fill = kOutcomes[OutcomeIndex(first.trials[i])].colour, .fill_opacity = kMarkerOpacity});
  }
  svg.EndGroup();
  plot.Legend(legend, io::LegendCorner::kTopRight);
}

void DrawBars(io::SvgWriter& svg, const CampaignResult& result, double x0, double width) {
  std::vector<std::string> names;
  for (const StrategyOutcomes& s : result.strategies) names.push_back(s.strategy);
  const io::PlotAxis x{-0.5, static_cast<double>(names.size()) - 0.5, 1, "strategy"};
  const io::PlotAxis y{0, 1, 100, "success [%] with 95 % Wilson interval"};
  io::SvgPlot plot(svg, x, y,
                   "Success rate, " + std::to_string(result.worlds.size()) + " trials each",
                   {x0, 0, width, kCanvasHeight});
  plot.SetXCategories(names);
  plot.DrawAxes();
  // The bars are drawn in pixels, not with plot.Rect: a 0 % bar is then an empty <rect> on
  // the baseline instead of nothing, so that every strategy has its bar.
  svg.BeginGroup("strategy-bars");
  std::vector<Interval> intervals;
  for (std::size_t k = 0; k < result.strategies.size(); ++k) {
    const std::vector<TrialOutcome>& trials = result.strategies[k].trials;
    const long successes = std::count_if(trials.begin(), trials.end(),
                                         [](const TrialOutcome& o) { return o.success; });
    const long n = static_cast<long>(trials.size());
    intervals.push_back(WilsonInterval(successes, n));
    const double centre = static_cast<double>(k);
    const Eigen::Vector2d top_left =
        plot.ToPixel(centre - kBarWidth / 2, static_cast<double>(successes) / n);
    const Eigen::Vector2d bottom_right = plot.ToPixel(centre + kBarWidth / 2, 0);
    svg.Rect(top_left.x(), top_left.y(), bottom_right.x() - top_left.x(),
             bottom_right.y() - top_left.y(), {.stroke = "#2166ac", .fill = kBarColour});
  }
  svg.EndGroup();
  svg.BeginGroup("wilson-intervals");
  for (std::size_t k = 0; k < intervals.size(); ++k) {
    const double c = static_cast<double>(k), w = kWhiskerWidth / 2;
    const double lo = intervals[k].low, hi = intervals[k].high;
    // An I-beam: the low cap, the stem, the high cap.
    plot.Polyline({{c - w, lo}, {c + w, lo}, {c, lo}, {c, hi}, {c - w, hi}, {c + w, hi}},
                  {.stroke = kWhiskerColour, .stroke_width = 1.5});
  }
  svg.EndGroup();
}

}  // namespace

std::string CampaignSvg(const CampaignResult& result, const io::Task& task) {
  FM_DEMAND(!result.strategies.empty() && !result.worlds.empty(),
            "a campaign figure needs a strategy and a trial");
  std::size_t longest = 0;
  for (const StrategyOutcomes& s : result.strategies) {
    longest = std::max(longest, s.strategy.size());
  }
  const double slot =
      std::max(kMinBarSlotPx, kNameGlyphPx * static_cast<double>(longest) + kNameAirPx);
  const double bars_width =
      std::max(kMinBarPanelPx, io::SvgPlot::kMarginLeft + io::SvgPlot::kMarginRight +
                                   slot * static_cast<double>(result.strategies.size()));
  io::SvgWriter svg(kScatterWidth + bars_width, kCanvasHeight);
  svg.Title("finemotion verify: " + result.task_source);
  DrawScatter(svg, result, task);
  DrawBars(svg, result, kScatterWidth, bars_width);
  return svg.Finish();
}

}  // namespace finemotion::verify
