#pragma once
// The measured entry-zone map (issue 7, `finemotion verify --zone-map`, docs/entry-zones.md
// "Measured zones"): the paper's Figure 3, measured. Over a grid of (radial clearance c_r,
// position uncertainty δ) cells and a list of orientation uncertainties θ_u, each cell's
// task (the user's, with hole radius r + c_r, position uncertainty δ and orientation
// uncertainty θ_u) gets the one-point strategy's plan, which runs in M worlds sampled from
// that task's uncertainty (verify/campaign.h). The cell is a measured success when at least
// 99 % of its trials succeed, and that is set against the analytic map's prediction.
//
// The analytic prediction: "the one-point strategy succeeds" for the cells whose class is
// direct or one_point, "it fails" for two_point and search. The one-point zone |δ| ≤ δ_max
// contains the direct zone (the thresholds are nested, planner/entry_analysis.h), and the
// one-point plan is what runs in every cell.

#include <cstdint>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "io/task.h"
#include "planner/entry_analysis.h"
#include "planner/zone_map.h"
#include "verify/statistics.h"
#include "verify/world_sampler.h"

namespace finemotion::verify {

// A cell is a measured success when at least this share of its trials succeed.
inline constexpr double kMeasuredSuccessShare = 0.99;
// Beyond the one-point zone a cell runs the plan made for this share of δ_max: just inside
// the zone, where the planner plans.
inline constexpr double kBeyondZonePlanShare = 0.999;

struct ZoneMapCampaignOptions {
  int grid = 8;               // cells per axis, >= 2
  int trials_per_cell = 100;  // M, >= 1
  // rad; one layer each. Empty: the task's own θ_u only (a layer costs as much as the map).
  std::vector<double> theta_unc;
  std::uint64_t seed = 1;  // the campaign seed; each cell's seed is derived from it
  int threads = 0;         // 0: every core
  ModelError model_error;
};

// Successes needed among `trials` for a measured success: ⌈0.99 M⌉ (all of them for M < 100).
long SuccessesNeeded(long trials);

struct MeasuredCell {
  int layer = 0;         // index into theta_unc
  int row = 0;           // δ index
  int column = 0;        // c_r index
  double clearance = 0;  // m, c_r at the cell's centre
  double delta = 0;      // m, δ at the cell's centre
  double theta_unc = 0;  // rad
  planner::EntryClass analytic = planner::EntryClass::kSearch;
  bool predicted_success = false;  // analytic is direct or one_point
  bool planned = false;            // the one-point planner gave a plan
  std::string no_plan_reason;      // why not, when !planned
  // m: the δ the plan was made for. The cell's own inside the one-point zone; beyond it, where
  // the planner refuses the cell's task, the zone's edge (kBeyondZonePlanShare × δ_max), so
  // that the cell measures whether the widest one-point plan copes with the cell's wider
  // worlds: the zone's boundary tested from outside too.
  double plan_delta = 0;
  std::uint64_t seed = 0;  // the cell's campaign seed
  long trials = 0;         // M when planned, 0 otherwise
  long successes = 0;
  std::vector<std::pair<std::string, long>> failures;  // reason → count, in enum order
  bool measured_success = false;  // planned and successes >= SuccessesNeeded(M)
  bool Agrees() const { return predicted_success == measured_success; }
  Interval Wilson95() const;  // demands trials > 0
};

struct ZoneMapCampaignResult {
  ZoneMapCampaignOptions options;  // theta_unc filled in
  std::string task_source;
  planner::EntryAnalysis analysis;  // of the user's task
  planner::ZoneMap map;             // the analytic map on the same grid
  std::vector<MeasuredCell> cells;  // indexed as map.cells: (layer, row, column)
  double wall_seconds = 0;          // timing: not part of the deterministic report

  long Agreeing(int layer = -1) const;  // cells that agree, in one layer or (-1) all
  long Cells(int layer = -1) const;
  long TrialsRun() const;
};

// Called from the calling thread after each cell with the cells finished so far.
using ZoneMapProgress = std::function<void(long done, long total)>;

// Throws std::invalid_argument for bad options (grid < 2 or > planner's limit,
// trials_per_cell < 1, bad θ_u, bad model error) and for a task the map does not cover (not
// a planar peg-in-hole task). The result is the same for any thread count (wall time aside):
// cell k's trials come from the counter-based streams of its own seed, derived from
// (options.seed, k) alone.
ZoneMapCampaignResult RunZoneMapCampaign(const io::Task& task,
                                         const ZoneMapCampaignOptions& options,
                                         const ZoneMapProgress& progress = {},
                                         const std::string& task_source = "");

}  // namespace finemotion::verify
