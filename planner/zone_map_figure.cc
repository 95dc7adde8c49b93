#include "planner/zone_map_figure.h"

#include <algorithm>
#include <iterator>
#include <numbers>

#include "io/format.h"

namespace finemotion::planner {
namespace {

constexpr double kRadToDeg = 180.0 / std::numbers::pi;

// Colours of the classes (regions) and of the theta_u curves (a colour-blind-safe set).
constexpr const char* kDirectFill = "#a6dba0";
constexpr const char* kOnePointFill = "#92c5de";
constexpr const char* kTwoPointFill = "#fddbc7";
constexpr const char* kSearchFill = "#d9d9d9";
constexpr const char* kCurveColours[] = {"#1b9e77", "#d95f02", "#7570b3", "#e7298a",
                                         "#66a61e", "#e6ab02", "#a6761d", "#666666"};

io::SvgStyle Fill(const char* colour) {
  io::SvgStyle style;
  style.fill = colour;
  return style;
}

// The region between two curves (lower and upper over the same clearance samples), with
// the upper one capped at `cap` (the top of the plot), as a closed polygon.
std::vector<Eigen::Vector2d> Band(const std::vector<double>& x, const std::vector<double>& lower,
                                  const std::vector<double>& upper, double cap) {
  std::vector<Eigen::Vector2d> points;
  for (std::size_t k = 0; k < x.size(); ++k) {
    points.emplace_back(x[k], std::min(lower[k], cap));
  }
  for (std::size_t k = x.size(); k-- > 0;) {
    points.emplace_back(x[k], std::min(upper[k], cap));
  }
  return points;
}

}  // namespace

std::pair<std::string, double> ZoneAxisUnit(double max_m) {
  if (max_m < 2e-3) return {"µm", 1e6};
  if (max_m < 2.0) return {"mm", 1e3};
  return {"m", 1.0};
}

io::PlotAxis ZoneClearanceAxis(const ZoneMapSpec& s) {
  const auto [unit, scale] = ZoneAxisUnit(s.clearance_max);
  return {s.clearance_min, s.clearance_max, scale, "radial clearance c_r = R - r [" + unit + "]"};
}

io::PlotAxis ZoneDeltaAxis(const ZoneMapSpec& s) {
  const auto [unit, scale] = ZoneAxisUnit(s.delta_max);
  return {s.delta_min, s.delta_max, scale, "position uncertainty δ [" + unit + "]"};
}

io::SvgStyle ZoneStroke(const char* colour, double width, const char* dash) {
  io::SvgStyle style;
  style.stroke = colour;
  style.stroke_width = width;
  style.dash = dash;
  return style;
}

void DrawZoneRegions(io::SvgPlot& plot, const ZoneMap& map, int layer,
                     std::vector<io::LegendEntry>& legend) {
  const ZoneMapSpec& s = map.spec;
  const ZoneCurves& c = map.curves[layer];
  const double cap = s.delta_max;
  const std::vector<double> floor(c.clearance.size(), s.delta_min);
  const std::vector<double> ceiling(c.clearance.size(), cap);
  plot.Polygon(Band(c.clearance, floor, c.direct, cap), Fill(kDirectFill));
  plot.Polygon(Band(c.clearance, c.direct, c.one_point, cap), Fill(kOnePointFill));
  plot.Polygon(Band(c.clearance, c.one_point, c.two_point, cap), Fill(kTwoPointFill));
  plot.Polygon(Band(c.clearance, c.two_point, ceiling, cap), Fill(kSearchFill));

  const std::string at = " (θ_u = " + io::FormatSignificant(s.theta_unc[layer] * kRadToDeg) + "°)";
  legend.push_back({"direct entry" + at, Fill(kDirectFill), true});
  legend.push_back({"one-point entry (R)" + at, Fill(kOnePointFill), true});
  legend.push_back({"two-point contact" + at, Fill(kTwoPointFill), true});
  if (c.two_point.front() < cap) legend.push_back({"search" + at, Fill(kSearchFill), true});
}

void DrawZoneCurves(io::SvgPlot& plot, const ZoneMap& map, int layer,
                    std::vector<io::LegendEntry>& legend) {
  const ZoneCurves& curve = map.curves[layer];
  const char* colour = kCurveColours[layer % std::size(kCurveColours)];
  std::vector<Eigen::Vector2d> one_point;
  std::vector<Eigen::Vector2d> direct;
  for (std::size_t k = 0; k < curve.clearance.size(); ++k) {
    one_point.emplace_back(curve.clearance[k], curve.one_point[k]);
    direct.emplace_back(curve.clearance[k], curve.direct[k]);
  }
  plot.Polyline(one_point, ZoneStroke(colour, 2.0));
  plot.Polyline(direct, ZoneStroke(colour, 1.5, "5 3"));
  legend.push_back({"θ_u = " + io::FormatSignificant(curve.theta_unc * kRadToDeg) +
                        "°: one-point (solid), direct (dashed)",
                    ZoneStroke(colour, 2.0), false});
}

}  // namespace finemotion::planner
