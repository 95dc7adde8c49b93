#include "io/svg_plot.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <utility>

#include "geometry/demand.h"
#include "io/format.h"

namespace finemotion::io {
namespace {

// Ticks may sit this far outside [min, max], in units of the tick step, and still count as
// inside: max / step carries rounding error (0.7 / 0.1 = 6.999999999999999), and a billionth of a
// step is far below a pixel.
constexpr double kTickTolerance = 1e-9;

// Tick density: labels like "0.00012" at 11 px are about 45 px wide, so x ticks closer than
// 70 px would crowd; y labels only need a line height plus air.
constexpr double kMinXTickSpacingPx = 70;
constexpr double kMinYTickSpacingPx = 35;
constexpr int kMaxTicksPerAxis = 10;

constexpr double kTickLengthPx = 5;
constexpr double kTickFontPx = 11;
constexpr double kAxisTitleFontPx = 13;
constexpr double kFigureTitleFontPx = 15;
// Baseline offsets: x tick labels below the tick marks; y tick labels left of them, lowered
// by about a third of the font size so the digits centre on the tick.
constexpr double kXTickLabelBaselinePx = kTickLengthPx + 13;
constexpr double kYTickLabelGapPx = kTickLengthPx + 3;
constexpr double kYTickLabelDropPx = kTickFontPx / 3;
constexpr double kXTitleFromBottomPx = 14;  // baseline above the canvas bottom
constexpr double kYTitleFromLeftPx = 16;    // baseline of the rotated title from the left
constexpr double kFigureTitleBaselinePx = 26;

constexpr const char* kGridColour = "#e6e6e6";
constexpr const char* kFrameColour = "black";

constexpr double kMarkerRadiusPx = 4;
constexpr double kMarkerLabelOffsetPx = 7;

constexpr double kLegendFontPx = 11;
constexpr double kLegendInsetPx = 10;  // from the plot-area frame
constexpr double kLegendPaddingPx = 8;
constexpr double kLegendRowPx = 18;
constexpr double kLegendSampleWidthPx = 22;
constexpr double kLegendSwatchPx = 12;
constexpr double kLegendGapPx = 6;  // between sample and label
// There is no font metrics engine here: an average sans-serif glyph is about 0.55 em wide,
// so 0.6 em per character keeps labels inside the box.
constexpr double kGlyphWidthEm = 0.6;
constexpr double kLegendOpacity = 0.85;  // the data under the box stays faintly visible

// 10^n; exact for |n| <= 22 (every such power of ten is a double), so that a tick computed
// as i * m * 10^k below is the double nearest to the decimal number it stands for.
double PowerOfTen(int n) {
  constexpr int kLargestExactPower = 22;
  if (std::abs(n) > kLargestExactPower) return std::pow(10.0, n);
  double power = 1;
  for (int i = 0; i < std::abs(n); ++i) power *= 10;
  return n >= 0 ? power : 1 / power;
}

struct TickStep {
  int mantissa;  // 1, 2 or 5
  int exponent;  // the step is mantissa x 10^exponent
};

// Each tick is computed from its integer index, not by accumulating steps, so 0 is exactly
// 0 and 0.6 is the double nearest 0.6, not 0.6000000000000001.
double TickValue(double index, const TickStep& step) {
  const double multiple = index * step.mantissa;
  return step.exponent >= 0 ? multiple * PowerOfTen(step.exponent)
                            : multiple / PowerOfTen(-step.exponent);
}

// The index range of multiples of `step` inside [min, max] (with kTickTolerance).
std::pair<double, double> TickIndexRange(double min, double max, const TickStep& step) {
  const double s = TickValue(1, step);
  return {std::ceil(min / s - kTickTolerance), std::floor(max / s + kTickTolerance)};
}

double TickCount(double min, double max, const TickStep& step) {
  const auto [first, last] = TickIndexRange(min, max, step);
  return last - first + 1;
}

// Significant digits for tick labels: enough to resolve one step at the largest label.
// Ticks are multiples of m x 10^k, so digits down to 10^k suffice; more would show rounding
// noise (0.30000000000000004), fewer would merge neighbours (1000.2 and 1000.4).
int LabelDigits(const std::vector<double>& ticks) {
  constexpr int kFallbackDigits = 4;  // a lone tick has no step to resolve
  constexpr int kMaxDigits = 15;      // beyond that a double holds only noise
  // log10 of a power of ten can come out a hair below the integer; this nudges it back
  // without moving a genuine 9.99 across the decade.
  constexpr double kLog10Nudge = 1e-6;
  if (ticks.size() < 2) return kFallbackDigits;
  const double step = std::abs(ticks[1] - ticks[0]);
  double largest = 0;
  for (const double tick : ticks) largest = std::max(largest, std::abs(tick));
  const int digits = static_cast<int>(std::floor(std::log10(largest) + kLog10Nudge) -
                                      std::floor(std::log10(step) + kLog10Nudge)) +
                     1;
  return std::clamp(digits, 1, kMaxDigits);
}

int MaxTicksFor(double length_px, double min_spacing_px) {
  return std::clamp(static_cast<int>(length_px / min_spacing_px) + 1, 2, kMaxTicksPerAxis);
}

// Code points, not bytes: "µm" is two characters wide, not three.
double EstimateTextWidth(const std::string& text, double font_px) {
  std::size_t characters = 0;
  for (const char c : text) {
    if ((static_cast<unsigned char>(c) & 0xC0) != 0x80) ++characters;
  }
  return static_cast<double>(characters) * kGlyphWidthEm * font_px;
}

// Tick values in shown units (value * scale) for the axis range; a negative scale flips it.
std::vector<double> ShownTicks(const PlotAxis& axis, int max_ticks) {
  const double a = axis.min * axis.scale;
  const double b = axis.max * axis.scale;
  return SvgPlot::NiceTicks(std::min(a, b), std::max(a, b), max_ticks);
}

// An axis's ticks: where they go (data units) and what they say.
struct AxisTicks {
  std::vector<double> values;
  std::vector<std::string> labels;
  bool grid = true;  // categories get none
};

// `categories` non-empty: category k at the value k.
AxisTicks TicksOf(const PlotAxis& axis, int max_ticks, const std::vector<std::string>& categories) {
  AxisTicks ticks;
  if (!categories.empty()) {
    ticks.grid = false;
    for (std::size_t k = 0; k < categories.size(); ++k) {
      ticks.values.push_back(static_cast<double>(k));
      ticks.labels.push_back(categories[k]);
    }
    return ticks;
  }
  const std::vector<double> shown = ShownTicks(axis, max_ticks);
  const int digits = LabelDigits(shown);
  for (const double label : shown) {
    ticks.values.push_back(label / axis.scale);
    ticks.labels.push_back(FormatSignificant(label, digits));
  }
  return ticks;
}

void DemandAxis(const PlotAxis& axis) {
  FM_DEMAND(std::isfinite(axis.min) && std::isfinite(axis.max), "plot axis range not finite");
  FM_DEMAND(axis.max > axis.min, "plot axis needs max > min");
  FM_DEMAND(std::isfinite(axis.scale) && axis.scale != 0, "plot axis scale must be non-zero");
}

}  // namespace

SvgPlot::SvgPlot(SvgWriter& writer, PlotAxis x, PlotAxis y, std::string title)
    : SvgPlot(writer, std::move(x), std::move(y), std::move(title),
              Panel{0, 0, writer.width(), writer.height()}) {}

SvgPlot::SvgPlot(SvgWriter& writer, PlotAxis x, PlotAxis y, std::string title, const Panel& panel)
    : writer_(writer),
      x_(std::move(x)),
      y_(std::move(y)),
      title_(std::move(title)),
      panel_(panel),
      left_(panel.x + kMarginLeft),
      right_(panel.x + panel.width - kMarginRight),
      top_(panel.y + kMarginTop),
      bottom_(panel.y + panel.height - kMarginBottom) {
  DemandAxis(x_);
  DemandAxis(y_);
  FM_DEMAND(right_ > left_ && bottom_ > top_, "SVG canvas too small for a plot");
  clip_id_ = writer_.DefineClipRect(left_, top_, right_ - left_, bottom_ - top_);
}

Eigen::Vector2d SvgPlot::ToPixel(double x, double y) const {
  FM_DEMAND(std::isfinite(x) && std::isfinite(y), "non-finite data point");
  const double u = (x - x_.min) / (x_.max - x_.min);
  const double v = (y - y_.min) / (y_.max - y_.min);
  // Data y points up, pixel y down.
  return {left_ + u * (right_ - left_), bottom_ - v * (bottom_ - top_)};
}

void SvgPlot::SetXCategories(std::vector<std::string> names) {
  FM_DEMAND(names.empty() || (x_.min <= 0 && static_cast<double>(names.size() - 1) <= x_.max),
            "the x range must hold every category");
  x_categories_ = std::move(names);
}

void SvgPlot::DrawAxes() {
  // Ticks are nice in the units the labels show (value * scale), so a degree axis over
  // radian data still gets 5°, 10°, ... ; for power-of-ten scales this is the same as nice
  // data values. Labels print the nice values themselves, not tick * scale, which would
  // bring back noise such as 1e-5 * 1e6 = 10.000000000000002.
  const AxisTicks x_ticks =
      TicksOf(x_, MaxTicksFor(right_ - left_, kMinXTickSpacingPx), x_categories_);
  const AxisTicks y_ticks = TicksOf(y_, MaxTicksFor(bottom_ - top_, kMinYTickSpacingPx), {});
  std::vector<double> x_pixels;
  for (const double value : x_ticks.values) x_pixels.push_back(ToPixel(value, y_.min).x());
  std::vector<double> y_pixels;
  for (const double value : y_ticks.values) y_pixels.push_back(ToPixel(x_.min, value).y());

  writer_.BeginGroup("axes");
  const SvgStyle grid{.stroke = kGridColour};
  if (x_ticks.grid) {
    for (const double px : x_pixels) writer_.Line(px, top_, px, bottom_, grid);
  }
  if (y_ticks.grid) {
    for (const double py : y_pixels) writer_.Line(left_, py, right_, py, grid);
  }
  // The frame after the grid so grid lines at the range ends do not paint over it.
  writer_.Rect(left_, top_, right_ - left_, bottom_ - top_, SvgStyle{.stroke = kFrameColour});

  const SvgStyle tick{.stroke = kFrameColour};
  const SvgTextStyle x_label_style{.size = kTickFontPx, .anchor = "middle"};
  for (std::size_t i = 0; i < x_pixels.size(); ++i) {
    writer_.Line(x_pixels[i], bottom_, x_pixels[i], bottom_ + kTickLengthPx, tick);
    writer_.Text(x_pixels[i], bottom_ + kXTickLabelBaselinePx, x_ticks.labels[i], x_label_style);
  }
  const SvgTextStyle y_label_style{.size = kTickFontPx, .anchor = "end"};
  for (std::size_t i = 0; i < y_pixels.size(); ++i) {
    writer_.Line(left_ - kTickLengthPx, y_pixels[i], left_, y_pixels[i], tick);
    writer_.Text(left_ - kYTickLabelGapPx, y_pixels[i] + kYTickLabelDropPx, y_ticks.labels[i],
                 y_label_style);
  }

  const double centre_x = (left_ + right_) / 2;
  const double centre_y = (top_ + bottom_) / 2;
  if (!x_.title.empty()) {
    writer_.Text(centre_x, panel_.y + panel_.height - kXTitleFromBottomPx, x_.title,
                 {.size = kAxisTitleFontPx, .anchor = "middle"});
  }
  if (!y_.title.empty()) {
    // -90: reads bottom to top, the usual orientation of a y-axis title.
    writer_.Text(panel_.x + kYTitleFromLeftPx, centre_y, y_.title,
                 {.size = kAxisTitleFontPx, .anchor = "middle", .rotate_deg = -90});
  }
  if (!title_.empty()) {
    writer_.Text(centre_x, panel_.y + kFigureTitleBaselinePx, title_,
                 {.size = kFigureTitleFontPx, .anchor = "middle", .bold = true});
  }
  writer_.EndGroup();
}

void SvgPlot::Polyline(const std::vector<Eigen::Vector2d>& data_points, const SvgStyle& style) {
  if (data_points.empty()) return;
  std::vector<Eigen::Vector2d> pixels;
  pixels.reserve(data_points.size());
  for (const Eigen::Vector2d& p : data_points) pixels.push_back(ToPixel(p.x(), p.y()));
  // A trace may leave the axis range; the clip group cuts it at the frame instead of
  // drawing over the tick labels.
  writer_.BeginClipGroup(clip_id_);
  writer_.Polyline(pixels, style);
  writer_.EndGroup();
}

void SvgPlot::Polygon(const std::vector<Eigen::Vector2d>& data_points, const SvgStyle& style) {
  if (data_points.empty()) return;
  std::vector<Eigen::Vector2d> pixels;
  pixels.reserve(data_points.size());
  for (const Eigen::Vector2d& p : data_points) pixels.push_back(ToPixel(p.x(), p.y()));
  writer_.BeginClipGroup(clip_id_);
  writer_.Polygon(pixels, style);
  writer_.EndGroup();
}

void SvgPlot::Rect(double x0, double y0, double x1, double y1, const SvgStyle& style) {
  FM_DEMAND(std::isfinite(x0) && std::isfinite(y0) && std::isfinite(x1) && std::isfinite(y1),
            "non-finite rectangle corner");
  // A rectangle clips exactly to the axis range by itself, so it needs no clip group; that
  // keeps a map of thousands of cells free of as many wrapper groups.
  const double x_lo = std::max(std::min(x0, x1), x_.min);
  const double x_hi = std::min(std::max(x0, x1), x_.max);
  const double y_lo = std::max(std::min(y0, y1), y_.min);
  const double y_hi = std::min(std::max(y0, y1), y_.max);
  if (x_lo >= x_hi || y_lo >= y_hi) return;  // outside the range, or empty
  const Eigen::Vector2d top_left = ToPixel(x_lo, y_hi);
  const Eigen::Vector2d bottom_right = ToPixel(x_hi, y_lo);
  writer_.Rect(top_left.x(), top_left.y(), bottom_right.x() - top_left.x(),
               bottom_right.y() - top_left.y(), style);
}

void SvgPlot::Marker(double x, double y, const std::string& label, const SvgStyle& style) {
  const Eigen::Vector2d p = ToPixel(x, y);
  writer_.BeginClipGroup(clip_id_);
  writer_.Circle(p.x(), p.y(), kMarkerRadiusPx, style);
  if (!label.empty()) {
    // Put the label on the side of the point with more room so the clip does not cut it.
    const bool right_half = p.x() > (left_ + right_) / 2;
    const bool near_top = p.y() - top_ < 2 * kMarkerLabelOffsetPx + kTickFontPx;
    const double dx = right_half ? -kMarkerLabelOffsetPx : kMarkerLabelOffsetPx;
    const double dy = near_top ? kMarkerLabelOffsetPx + kTickFontPx : -kMarkerLabelOffsetPx;
    const std::string colour = style.stroke != "none" ? style.stroke : style.fill;
    writer_.Text(p.x() + dx, p.y() + dy, label,
                 {.size = kTickFontPx,
                  .anchor = right_half ? "end" : "start",
                  .fill = colour != "none" ? colour : "black"});
  }
  writer_.EndGroup();
}

void SvgPlot::Legend(const std::vector<LegendEntry>& entries, LegendCorner corner) {
  if (entries.empty()) return;
  double widest_label = 0;
  for (const LegendEntry& entry : entries) {
    widest_label = std::max(widest_label, EstimateTextWidth(entry.label, kLegendFontPx));
  }
  const double width = 2 * kLegendPaddingPx + kLegendSampleWidthPx + kLegendGapPx + widest_label;
  const double height = 2 * kLegendPaddingPx + kLegendRowPx * static_cast<double>(entries.size());
  const bool left = corner == LegendCorner::kTopLeft || corner == LegendCorner::kBottomLeft;
  const bool top = corner == LegendCorner::kTopLeft || corner == LegendCorner::kTopRight;
  const double box_x = left ? left_ + kLegendInsetPx : right_ - kLegendInsetPx - width;
  const double box_y = top ? top_ + kLegendInsetPx : bottom_ - kLegendInsetPx - height;

  writer_.BeginGroup("legend");
  writer_.Rect(box_x, box_y, width, height,
               {.stroke = "#999999", .fill = "white", .fill_opacity = kLegendOpacity});
  const double sample_x = box_x + kLegendPaddingPx;
  for (std::size_t i = 0; i < entries.size(); ++i) {
    const LegendEntry& entry = entries[i];
    const double row_centre =
        box_y + kLegendPaddingPx + kLegendRowPx * (static_cast<double>(i) + 0.5);
    if (entry.swatch) {
      writer_.Rect(sample_x + (kLegendSampleWidthPx - kLegendSwatchPx) / 2,
                   row_centre - kLegendSwatchPx / 2, kLegendSwatchPx, kLegendSwatchPx, entry.style);
    } else {
      SvgStyle line = entry.style;
      line.fill = "none";
      writer_.Line(sample_x, row_centre, sample_x + kLegendSampleWidthPx, row_centre, line);
    }
    writer_.Text(sample_x + kLegendSampleWidthPx + kLegendGapPx, row_centre + kLegendFontPx / 3,
                 entry.label, {.size = kLegendFontPx});
  }
  writer_.EndGroup();
}

std::vector<double> SvgPlot::NiceTicks(double min, double max, int max_ticks) {
  FM_DEMAND(std::isfinite(min) && std::isfinite(max) && max > min, "tick range needs min < max");
  FM_DEMAND(std::isfinite(max - min), "tick range too wide for a double");
  FM_DEMAND(max_ticks >= 2, "need room for at least two ticks");

  // Start a decade below the step that would give exactly max_ticks and walk up through
  // 1, 2, 5 x 10^k: the first step that fits is the finest, i.e. the most ticks allowed.
  constexpr std::array<int, 3> kMantissas = {1, 2, 5};
  const int first_exponent = static_cast<int>(std::floor(std::log10((max - min) / max_ticks))) - 1;
  // Three decades up the step is 1000x the start, which fits any range; the guard only
  // makes a bug here fail loudly instead of looping.
  constexpr int kDecadesToSearch = 4;
  TickStep previous{};
  for (int exponent = first_exponent; exponent < first_exponent + kDecadesToSearch; ++exponent) {
    for (const int mantissa : kMantissas) {
      TickStep step{mantissa, exponent};
      if (TickCount(min, max, step) > max_ticks) {
        previous = step;
        continue;
      }
      // With max_ticks < 6 the fitting step can leave a single tick (or none), which labels
      // nothing; the finer step then has at most 5, still "about" max_ticks.
      if (TickCount(min, max, step) < 2 && previous.mantissa != 0) step = previous;
      const auto [first, last] = TickIndexRange(min, max, step);
      std::vector<double> ticks;
      for (double index = first; index <= last; ++index) ticks.push_back(TickValue(index, step));
      return ticks;
    }
  }
  FM_DEMAND(false, "no tick step found");
  return {};
}

}  // namespace finemotion::io
