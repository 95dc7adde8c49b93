#pragma once
// Reading campaign reports back and merging the shards of one campaign (`finemotion merge`,
// docs/verify.md). A report carries every trial's world and outcome, so the merge rebuilds
// the campaign's outcomes in trial order and writes the report with the same code as a
// single run: the merged report is the very bytes one run would have written (its "timing"
// aside, which sums the shards' wall times).

#include <string>
#include <vector>

#include "verify/campaign.h"

namespace finemotion::verify {

// A report (finemotion.verify/1) read back. Throws io::InputError naming `path` and the
// field for anything that is not such a report.
CampaignResult ReadCampaignReport(const std::string& text, const std::string& path);

// The shards of one campaign merged: the same task, seed, trial count, model error, shard
// count and strategies (with the same phases), trial ranges that do not overlap and
// together cover every trial of `into` (by default the whole campaign; a shard K/N when the
// parts are its pieces, Shard::Piece). The result is that of `into`, its wall time the sum of
// the parts'. Throws io::InputError naming the offending report (`paths[i]`) otherwise.
CampaignResult MergeCampaigns(const std::vector<CampaignResult>& parts,
                              const std::vector<std::string>& paths, const Shard& into = {});

}  // namespace finemotion::verify
