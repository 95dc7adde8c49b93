#pragma once
// The strategy planner (DESIGN.md, PHYSICS.md §5–7, docs/planning.md): from a task to a plan
// a controller can run, with the evidence that it is robust.
//
// Every strategy answers through one interface: a status (planned, infeasible, invalid
// task), the plan (control/plan.h), a certificate (what was guaranteed, over which
// uncertainty, with the worst case and the nominal choice's figure for comparison) and a
// one-paragraph summary. PlanTask picks the strategy the entry analysis calls for ("auto")
// or runs the one named.

#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "control/plan.h"
#include "io/task.h"
#include "planner/robust_max_min.h"

namespace finemotion::planner {

enum class PlanStatus {
  kPlanned,      // a plan, with its certificate
  kInfeasible,   // no plan of this strategy can be guaranteed for the task (reason says why)
  kInvalidTask,  // the strategy does not apply to this kind of task (reason says why)
};
std::string_view ToString(PlanStatus status);

// What a plan guarantees, and how that was established.
struct Certificate {
  std::string kind;         // "moment_margin" | "zone_distance" | "none"
  std::string quantity;     // what `margin` measures, in words
  std::string unit;         // of margin and nominal_margin ("m", "N m", …)
  double margin = 0;        // the worst case over the uncertainty of the plan's choice
  bool guaranteed = false;  // margin > 0
  // The worst case: named parameters (value in SI, with the unit in the name's suffix).
  std::vector<std::pair<std::string, double>> worst_case;
  std::string nominal_choice;            // what a plan without the robust choice would use
  std::optional<double> nominal_margin;  // its worst case over the same uncertainty
  // The choice made (e.g. O in the peg frame), named as worst_case.
  std::vector<std::pair<std::string, double>> choice;
  // Over the box of uncertainty: its sides (name → [low, high]).
  std::vector<std::pair<std::string, std::pair<double, double>>> uncertainty;
  int rounds = 0;  // outer solves of the max–min
  bool converged = false;
  int recheck_samples = 0;               // dense re-check
  double recheck_min = 0;                // its smallest value (≥ margin)
  int recheck_violations = 0;            // re-check samples below `margin` (0 by construction)
  std::vector<std::string> assumptions;  // what the guarantee rests on, in plain words
};

// The certificate as one JSON object (the plan's "certificate" and the report's).
std::string CertificateJson(const Certificate& certificate);

struct PlanResult {
  PlanStatus status = PlanStatus::kInvalidTask;
  std::string strategy;  // the one that ran (auto resolved)
  control::Plan plan;    // meaningful iff kPlanned
  std::optional<Certificate> certificate;
  std::string summary;  // one paragraph for people
  std::string reason;   // why, when not kPlanned
};

struct PlanOptions {
  std::string strategy = "auto";  // "auto" or a name of Strategies()
  bool allow_search = true;       // auto may choose spiral_search when nothing else can work
  RobustOptions robust;
};

struct StrategyInfo {
  std::string_view name;
  std::string_view description;
  bool baseline = false;  // a comparison strategy, never chosen by auto
};

// Every strategy, in the order `finemotion plan --help` lists them.
std::span<const StrategyInfo> Strategies();

// Throws std::invalid_argument for an unknown strategy name.
PlanResult PlanTask(const io::Task& task, const PlanOptions& options = {});

}  // namespace finemotion::planner
