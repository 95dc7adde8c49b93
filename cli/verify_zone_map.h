#pragma once
// `finemotion verify TASK.yaml --zone-map [--grid N] [--trials-per-cell M] [--theta-unc LIST]`:
// the measured entry-zone map (verify/zone_map_campaign.h) in place of one campaign, with
// verify's --seed, --threads, --mass-error, --com-error, --json, -o and --svg.

#include <ostream>

#include "cli/verify_command.h"

namespace finemotion::cli {

// Checks every input before any trial runs (io::InputError, exit 2): a planar peg-in-hole
// task, grid >= 2, trials per cell >= 1, and none of the single campaign's options
// (--plan, --strategy, --shard, --checkpoint, --resume). Writes -o and --svg in one atomic
// step; returns 0 when the sweep ran, whatever its agreement.
int RunVerifyZoneMap(const VerifyOptions& options, std::ostream& out);

}  // namespace finemotion::cli
