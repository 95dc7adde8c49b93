#include "verify/zone_map_campaign.h"

#include <chrono>
#include <cmath>
#include <stdexcept>

#include "planner/strategy.h"
#include "verify/campaign.h"
#include "verify/random_stream.h"
#include "verify/verify_report.h"

namespace finemotion::verify {
namespace {

constexpr const char* kStrategy = "one_point";

// The task of one cell: the user's, with the cell's clearance and uncertainties. Everything
// else (peg, depth, chamfer, friction range, robot, controller, limits, success) is kept.
io::Task CellTask(const io::Task& task, const MeasuredCell& cell) {
  io::Task t = task;
  t.hole->radius = task.peg.radius + cell.clearance;
  t.uncertainty.position = cell.delta;
  t.uncertainty.orientation = cell.theta_unc;
  return t;
}

bool PredictsSuccess(planner::EntryClass c) {
  return c == planner::EntryClass::kDirect || c == planner::EntryClass::kOnePoint;
}

}  // namespace

long SuccessesNeeded(long trials) {
  // In integers: the least k with 100 k >= 99 M, free of 0.99 M's rounding.
  constexpr long kPercent = 100;
  const auto share = static_cast<long>(std::lround(kMeasuredSuccessShare * kPercent));
  return (share * trials + kPercent - 1) / kPercent;
}

Interval MeasuredCell::Wilson95() const { return WilsonInterval(successes, trials); }

long ZoneMapCampaignResult::Agreeing(int layer) const {
  long n = 0;
  for (const MeasuredCell& c : cells) n += (layer < 0 || c.layer == layer) && c.Agrees();
  return n;
}

long ZoneMapCampaignResult::Cells(int layer) const {
  long n = 0;
  for (const MeasuredCell& c : cells) n += layer < 0 || c.layer == layer;
  return n;
}

long ZoneMapCampaignResult::TrialsRun() const {
  long n = 0;
  for (const MeasuredCell& c : cells) n += c.trials;
  return n;
}

ZoneMapCampaignResult RunZoneMapCampaign(const io::Task& task,
                                         const ZoneMapCampaignOptions& options,
                                         const ZoneMapProgress& progress,
                                         const std::string& task_source) {
  if (task.kind != io::TaskKind::kPegInHole) {
    throw std::invalid_argument("the measured zone map needs a peg_in_hole task");
  }
  // The analytic zones are planar (a 3D task's one-point window is approximate,
  // docs/entry-zones.md), and a 3D trial costs several times a planar one.
  if (task.dimension != 2) {
    throw std::invalid_argument("the measured zone map is for planar tasks (dimension 2) only");
  }
  if (options.grid < 2) throw std::invalid_argument("the grid needs at least 2 cells per axis");
  if (options.trials_per_cell < 1) {
    throw std::invalid_argument("a cell needs at least one trial");
  }
  if (options.threads < 0) throw std::invalid_argument("threads must be >= 0 (0: every core)");
  std::string why;
  if (!options.model_error.IsValid(&why)) throw std::invalid_argument(why);

  const auto start = std::chrono::steady_clock::now();
  ZoneMapCampaignResult result;
  result.options = options;
  result.task_source = task_source;
  result.analysis = planner::AnalyzeEntry(task);
  if (result.options.theta_unc.empty()) {
    result.options.theta_unc = {result.analysis.orientation_uncertainty};
  }
  // The analytic map's grid and ranges (c_r over [0, 3 c_r], δ over [0, 1.25 x the widest
  // one-point zone]); cells are measured at their centres, so never at zero clearance.
  const planner::ZoneMapSpec spec =
      planner::MakeZoneMapSpec(result.analysis, options.grid, result.options.theta_unc);
  result.map = planner::CalcZoneMap(spec);    // validates the spec (θ_u range, grid limit)
  result.options.theta_unc = spec.theta_unc;  // sorted, without repeats

  const long total = static_cast<long>(result.map.cells.size());
  result.cells.reserve(total);
  for (int t = 0; t < static_cast<int>(spec.theta_unc.size()); ++t) {
    for (int j = 0; j < spec.delta_cells; ++j) {
      for (int i = 0; i < spec.clearance_cells; ++i) {
        MeasuredCell cell;
        cell.layer = t;
        cell.row = j;
        cell.column = i;
        cell.clearance = result.map.ClearanceAt(i);
        cell.delta = result.map.DeltaAt(j);
        cell.theta_unc = spec.theta_unc[t];
        cell.analytic = result.map.At(t, j, i);
        cell.predicted_success = PredictsSuccess(cell.analytic);
        // A seed per cell from its index alone: the first output of the counter-based
        // stream (campaign seed, cell index), so no cell's worlds depend on another's.
        const auto index = static_cast<std::uint64_t>(result.cells.size());
        cell.seed = TrialStream(options.seed, index).NextBits();

        const io::Task cell_task = CellTask(task, cell);
        planner::PlanOptions plan_options;
        plan_options.strategy = kStrategy;
        cell.plan_delta = cell.delta;
        planner::PlanResult plan = planner::PlanTask(cell_task, plan_options);
        if (plan.status != planner::PlanStatus::kPlanned && !cell.predicted_success) {
          // The planner refuses a δ beyond the zone, as it should. The map still measures the
          // cell: the plan for the zone's edge runs in the cell's wider worlds, so the
          // boundary is tested from outside as well as from inside. (The one-point plan aims
          // the corner at the middle of the window whatever δ is: the edge's plan is the
          // widest the strategy has.)
          const planner::EntryThresholds zone = planner::CalcEntryThresholds(
              spec.hole_shape, spec.peg_radius, spec.peg_radius + cell.clearance, spec.mu,
              cell.theta_unc);
          if (zone.one_point > 0) {
            io::Task edge_task = cell_task;
            edge_task.uncertainty.position = kBeyondZonePlanShare * zone.one_point;
            planner::PlanResult edge = planner::PlanTask(edge_task, plan_options);
            if (edge.status == planner::PlanStatus::kPlanned) {
              plan = std::move(edge);
              cell.plan_delta = edge_task.uncertainty.position;
            }
          }
        }
        cell.planned = plan.status == planner::PlanStatus::kPlanned;
        if (!cell.planned) {
          cell.no_plan_reason = plan.reason;
        } else {
          CampaignOptions campaign;
          campaign.trials = options.trials_per_cell;
          campaign.seed = cell.seed;
          campaign.threads = options.threads;
          campaign.model_error = options.model_error;
          const CampaignResult run =
              RunCampaign(cell_task, {{plan.strategy, "planned", plan.plan}}, campaign);
          const StrategySummary summary = Summarise(run.strategies.front());
          cell.trials = summary.trials;
          cell.successes = summary.successes;
          cell.failures = summary.failures;
          cell.measured_success = cell.successes >= SuccessesNeeded(cell.trials);
        }
        result.cells.push_back(std::move(cell));
        if (progress) progress(static_cast<long>(result.cells.size()), total);
      }
    }
  }
  result.wall_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

}  // namespace finemotion::verify
