#include "planner/strategy.h"

#include <algorithm>
#include <array>
#include <stdexcept>

#include "io/detail/json.h"
#include "planner/entry_analysis.h"
#include "planner/strategies.h"

namespace finemotion::planner {
namespace {

using StrategyFunction = PlanResult (*)(const io::Task&, const PlanOptions&);

struct Entry {
  StrategyInfo info;
  StrategyFunction plan;
};

// clang-format off
constexpr std::array<Entry, 8> kStrategies = {{
    {{"stacking", "guarded move, then zero moment about the face centroid (paper 4.1)", false},
     detail::PlanStacking},
    {{"direct", "guarded compliant insertion: the peg fits the mouth or a chamfer captures it",
      false}, detail::PlanDirect},
    {{"one_point", "tilt, land the corner in the mouth, pivot about the mouth edge (PHYSICS 6)",
      false}, detail::PlanOnePoint},
    {{"two_point", "zero moment about a robust O inside the two-point zone (paper Fig. 4)",
      false}, detail::PlanTwoPoint},
    {{"position_only", "baseline: straight down under position control", true},
     detail::PlanPositionOnly},
    {{"passive_compliance", "baseline: an RCC, soft stiffness about the tip with m_D = 0",
      true}, detail::PlanPassiveCompliance},
    {{"spiral_search", "baseline: an Archimedean spiral under a constant push", true},
     detail::PlanSpiralSearch},
    {{"tilted_peg", "baseline: tilt, slide the corner until it drops in, pivot upright, insert",
      true}, detail::PlanTiltedPeg},
}};
// clang-format on

const Entry* Find(std::string_view name) {
  for (const Entry& e : kStrategies) {
    if (e.info.name == name) return &e;
  }
  return nullptr;
}

// The order auto tries for a peg-in-hole task: the least demanding strategy the entry
// analysis allows first, each taken only when its certificate holds.
std::vector<std::string_view> AutoOrder(const io::Task& task) {
  if (task.kind == io::TaskKind::kStacking) return {"stacking"};
  const EntryAnalysis a = AnalyzeEntry(task);
  switch (a.classification) {
    case EntryClass::kDirect: return {"direct", "one_point", "two_point"};
    case EntryClass::kOnePoint: return {"direct", "one_point", "two_point"};
    // Two-point contact is what the task's uncertainty produces here: the strategy built for
    // it comes first, a chamfer-guided direct entry next.
    case EntryClass::kTwoPoint: return {"two_point", "direct"};
    case EntryClass::kSearch: return {"direct"};
  }
  return {};
}

}  // namespace

std::string_view ToString(PlanStatus status) {
  switch (status) {
    case PlanStatus::kPlanned: return "planned";
    case PlanStatus::kInfeasible: return "infeasible";
    case PlanStatus::kInvalidTask: return "invalid_task";
  }
  return "unknown";
}

std::span<const StrategyInfo> Strategies() {
  static const std::vector<StrategyInfo> infos = [] {
    std::vector<StrategyInfo> v;
    for (const Entry& e : kStrategies) v.push_back(e.info);
    return v;
  }();
  return infos;
}

namespace detail {

void RecordSearch(const RobustResult& robust, Certificate& cert) {
  cert.margin = robust.margin;
  cert.guaranteed = robust.margin > 0;
  cert.rounds = robust.rounds;
  cert.converged = robust.converged;
  cert.recheck_samples = robust.recheck_samples;
  cert.recheck_min = robust.recheck_min;
  cert.recheck_violations = robust.recheck_min < robust.margin ? 1 : 0;
}

PlanResult NotPlanned(PlanStatus status, std::string_view strategy, std::string reason) {
  PlanResult result;
  result.status = status;
  result.strategy = std::string(strategy);
  result.reason = std::move(reason);
  // Appended piece by piece: GCC 12 warns (-Wrestrict, a false positive) on a chain of
  // temporaries here.
  result.summary = std::string(strategy);
  result.summary += ": ";
  result.summary += ToString(status);
  result.summary += " (";
  result.summary += result.reason;
  result.summary += ")";
  return result;
}

}  // namespace detail

std::string CertificateJson(const Certificate& c) {
  io::detail::Json j;
  j["kind"] = c.kind;
  j["quantity"] = c.quantity;
  j["unit"] = c.unit;
  j["margin"] = io::detail::JsonNumber(c.margin);
  j["guaranteed"] = c.guaranteed;
  io::detail::Json worst = io::detail::Json::object();
  for (const auto& [name, value] : c.worst_case) worst[name] = io::detail::JsonNumber(value);
  j["worst_case"] = worst;
  io::detail::Json choice = io::detail::Json::object();
  for (const auto& [name, value] : c.choice) choice[name] = io::detail::JsonNumber(value);
  j["choice"] = choice;
  io::detail::Json box = io::detail::Json::object();
  for (const auto& [name, range] : c.uncertainty) {
    box[name] = {io::detail::JsonNumber(range.first), io::detail::JsonNumber(range.second)};
  }
  j["uncertainty"] = box;
  j["nominal_choice"] = c.nominal_choice;
  if (c.nominal_margin) {
    j["nominal_margin"] = io::detail::JsonNumber(*c.nominal_margin);
  } else {
    j["nominal_margin"] = nullptr;
  }
  io::detail::Json search;
  search["rounds"] = c.rounds;
  search["converged"] = c.converged;
  search["recheck_samples"] = c.recheck_samples;
  search["recheck_min"] = io::detail::JsonNumber(c.recheck_min);
  search["recheck_violations"] = c.recheck_violations;
  j["search"] = search;
  j["assumptions"] = c.assumptions;
  return j.dump();
}

PlanResult PlanTask(const io::Task& task, const PlanOptions& options) {
  if (options.strategy != "auto") {
    const Entry* e = Find(options.strategy);
    if (e == nullptr) {
      std::string names;
      for (const Entry& x : kStrategies) {
        if (!names.empty()) names += ", ";
        names += x.info.name;
      }
      throw std::invalid_argument("unknown strategy '" + options.strategy + "'; choose auto, " +
                                  names);
    }
    return e->plan(task, options);
  }
  std::vector<std::string> tried;
  for (std::string_view name : AutoOrder(task)) {
    PlanResult result = Find(name)->plan(task, options);
    if (result.status == PlanStatus::kPlanned) return result;
    std::string line(name);
    line += ": ";
    line += result.reason;
    tried.push_back(std::move(line));
  }
  if (options.allow_search && task.kind == io::TaskKind::kPegInHole) {
    PlanResult result = Find("spiral_search")->plan(task, options);
    if (result.status == PlanStatus::kPlanned) {
      result.summary = "No strategy with a guarantee applies, so the plan searches for the hole. " +
                       result.summary;
      return result;
    }
    tried.push_back("spiral_search: " + result.reason);
  }
  std::string reason = "no strategy can be guaranteed";
  if (!options.allow_search) reason += " and search is disabled";
  for (const std::string& t : tried) reason += "; " + t;
  return detail::NotPlanned(PlanStatus::kInfeasible, "auto", reason);
}

}  // namespace finemotion::planner
