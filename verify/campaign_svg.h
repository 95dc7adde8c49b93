#pragma once
// The figure of a campaign (`finemotion verify --svg`, docs/verify.md), two panels:
// - left, every trial's sampled world as a point, coloured by the first strategy's outcome
//   (success or its failure reason): in 2D the true hole's lateral offset dx [µm] against
//   its tilt [°], in 3D its offset dx against dy [µm];
// - right, every strategy's success rate as a bar, with its Wilson 95 % interval as an
//   error bar.
// The document's groups name what a reader (or a test) looks for: "trials" holds one marker
// per trial, "strategy-bars" one <rect> per strategy (in the campaign's order, bottom on the
// 0 % line), "wilson-intervals" one I-shaped <polyline> per strategy.

#include <string>

#include "io/task.h"
#include "verify/campaign.h"

namespace finemotion::verify {

// `task` is the campaign's: its uncertainty bounds give the scatter's axis ranges. Demands
// a result with at least one strategy and one trial.
std::string CampaignSvg(const CampaignResult& result, const io::Task& task);

}  // namespace finemotion::verify
