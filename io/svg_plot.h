#pragma once
// An x-y chart on an SvgWriter: a plot area with axes, "nice" ticks (1, 2, 5 x 10^k) and
// their labels, axis titles, a legend, and data drawn in data coordinates. Used for the
// entry-zone map (docs/entry-zones.md) and, later, force and moment traces.

#include <Eigen/Core>
#include <string>
#include <vector>

#include "io/svg_writer.h"

namespace finemotion::io {

struct PlotAxis {
  double min = 0;
  double max = 1;     // demanded > min
  double scale = 1;   // tick labels show value * scale (e.g. 1e6 for m shown in µm)
  std::string title;  // e.g. "radial clearance c_r [µm]"
};

struct LegendEntry {
  std::string label;
  SvgStyle style;       // a line sample is drawn with stroke; a swatch with fill
  bool swatch = false;  // true: a filled square (for regions); false: a line sample
};

// Which corner of the plot area a legend goes into: the one the data leave empty.
enum class LegendCorner { kTopRight, kTopLeft, kBottomRight, kBottomLeft };

class SvgPlot {
 public:
  // Margins in px between the canvas edge and the plot area: room for the y tick labels and
  // the rotated y title (left), the x tick labels and x title (bottom), the figure title (top).
  static constexpr double kMarginLeft = 70;
  static constexpr double kMarginRight = 20;
  static constexpr double kMarginTop = 40;
  static constexpr double kMarginBottom = 55;

  // The plot area is the writer's canvas minus margins for labels (left, right, top, bottom).
  SvgPlot(SvgWriter& writer, PlotAxis x, PlotAxis y, std::string title);
  // The same in a panel of the canvas (px; origin top left), for several plots in one figure.
  struct Panel {
    double x = 0;
    double y = 0;
    double width = 0;
    double height = 0;
  };
  SvgPlot(SvgWriter& writer, PlotAxis x, PlotAxis y, std::string title, const Panel& panel);

  // Data -> pixel coordinates.
  Eigen::Vector2d ToPixel(double x, double y) const;

  // Makes x a categorical axis (a bar chart's): category k sits at x = k, where its tick and
  // its name go instead of numeric ticks, and it gets no grid line (a bar is its own guide).
  // Demands every k within the x range. Call before DrawAxes.
  void SetXCategories(std::vector<std::string> names);
  void DrawAxes();  // frame, ticks, tick labels, axis titles, figure title, light grid
  void Polyline(const std::vector<Eigen::Vector2d>& data_points, const SvgStyle& style);
  void Polygon(const std::vector<Eigen::Vector2d>& data_points, const SvgStyle& style);
  // A filled rectangle between data corners (x0, y0) and (x1, y1), e.g. a map cell.
  void Rect(double x0, double y0, double x1, double y1, const SvgStyle& style);
  void Marker(double x, double y, const std::string& label, const SvgStyle& style);
  // Legend box in a corner of the plot area (top-right unless told).
  void Legend(const std::vector<LegendEntry>& entries,
              LegendCorner corner = LegendCorner::kTopRight);

  // Tick values 1, 2 or 5 x 10^k apart covering [min, max], at most about `max_ticks`.
  static std::vector<double> NiceTicks(double min, double max, int max_ticks = 8);

 private:
  SvgWriter& writer_;
  PlotAxis x_;
  PlotAxis y_;
  std::vector<std::string> x_categories_;  // empty: a numeric x axis
  std::string title_;
  Panel panel_;                         // the part of the canvas this plot owns, px
  double left_, right_, top_, bottom_;  // plot area in px
  std::string clip_id_;                 // clip rectangle of the plot area, for data
};

}  // namespace finemotion::io
