#pragma once
// The outputs of `finemotion verify --zone-map` (docs/entry-zones.md "Measured zones"):
// JSON for programs (finemotion.zone_map_measured/1), text for people (the agreement, a
// character map and the cells that disagree), and the measured map drawn over the analytic
// one as an SVG figure. Everything but JSON's "timing" is a function of the task, the
// options and the seed: the same bytes for any thread count.

#include <string>

#include "verify/zone_map_campaign.h"

namespace finemotion::verify {

inline constexpr const char* kZoneMapMeasuredFormat = "finemotion.zone_map_measured/1";

std::string ZoneMapCampaignJson(const ZoneMapCampaignResult& result);
std::string ZoneMapCampaignText(const ZoneMapCampaignResult& result);

// One panel per θ_u layer: the analytic classes as filled regions with their one-point and
// direct boundaries (as `finemotion zones --svg` draws them), every measured-success cell
// as a framed, shaded rectangle (group "measured-success", one <rect> each) and every cell
// where analytic and measured disagree ringed in red (group "disagreements", one <circle>
// each), and the task's own point.
std::string ZoneMapCampaignSvg(const ZoneMapCampaignResult& result);

}  // namespace finemotion::verify
