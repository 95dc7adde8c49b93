#pragma once
// The outputs of `finemotion zones`: JSON for machines, text for people, CSV of the map's
// cells, an SVG figure of the map. Key names are a public contract (docs/entry-zones.md).

#include <string>

#include "planner/entry_analysis.h"
#include "planner/zone_map.h"

namespace finemotion::planner {

// Format tag of the JSON document.
inline constexpr const char* kZonesFormat = "finemotion.zones/1";

// One JSON object (format finemotion.zones/1). `map` may be null (no zone_map member).
// `source` names the task file.
std::string EntryReportJson(const EntryAnalysis& analysis, const ZoneMap* map,
                            const std::string& source);

// A report for people, every number with its unit, and a character map of the zones at
// the task's theta_u.
std::string EntryReportText(const EntryAnalysis& analysis, const ZoneMap* map,
                            const std::string& source);

// theta_unc_rad,clearance_m,position_uncertainty_m,class — one row per cell.
std::string ZoneMapCsv(const ZoneMap& map);

// The zone map as an SVG figure: the classes at the task's theta_u as filled regions, the
// one-point boundary (solid) and direct boundary (dashed) for every theta_u, the task's own
// point marked. Axes in µm or mm.
std::string ZoneMapSvg(const ZoneMap& map, const EntryAnalysis& analysis,
                       const std::string& source);

}  // namespace finemotion::planner
