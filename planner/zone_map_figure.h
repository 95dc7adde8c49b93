#pragma once
// The pieces of a zone-map figure (the paper's Figure 3), shared by `finemotion zones --svg`
// (planner/entry_report.h) and the measured map of `finemotion verify --zone-map`
// (verify/zone_map_campaign_report.h), so that both draw the analytic zones alike.

#include <string>
#include <utility>
#include <vector>

#include "io/svg_plot.h"
#include "planner/zone_map.h"

namespace finemotion::planner {

// Unit and scale for an axis whose largest value is `max_m`: µm below 2 mm, mm below 2 m.
std::pair<std::string, double> ZoneAxisUnit(double max_m);

// The figure's axes over the map's ranges: radial clearance (x) and position uncertainty (y).
io::PlotAxis ZoneClearanceAxis(const ZoneMapSpec& spec);
io::PlotAxis ZoneDeltaAxis(const ZoneMapSpec& spec);

// Layer `layer`'s classes as filled regions (from its boundary curves, so they are as fine
// as the curves whatever the grid), with a swatch for each in `legend`. Draw before the axes
// so that the grid stays visible.
void DrawZoneRegions(io::SvgPlot& plot, const ZoneMap& map, int layer,
                     std::vector<io::LegendEntry>& legend);

// Layer `layer`'s one-point boundary (solid) and direct boundary (dashed), in the layer's
// colour, with one legend line.
void DrawZoneCurves(io::SvgPlot& plot, const ZoneMap& map, int layer,
                    std::vector<io::LegendEntry>& legend);

// A stroke-only style (for curves and markers).
io::SvgStyle ZoneStroke(const char* colour, double width, const char* dash = "");

}  // namespace finemotion::planner
