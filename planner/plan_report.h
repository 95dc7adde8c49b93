#pragma once
// The report of `finemotion plan`: for people, the status, the summary, a table of the
// phases (O, Σ_f, Σ_τ, set-points, guards, with units) and the certificate in one paragraph;
// for machines, one JSON object "finemotion.plan_report/1" with the same and the plan.
// `warnings` are what the caller knows and the planner does not (e.g. that the task's robot is
// not the free object the plan is made for): a "warning:" paragraph each after the summary, and
// the JSON key `warnings` (always present, a list of strings).

#include <string>
#include <vector>

#include "planner/strategy.h"

namespace finemotion::planner {

std::string PlanReportText(const PlanResult& result, const std::string& task_source,
                           const std::vector<std::string>& warnings = {});
std::string PlanReportJson(const PlanResult& result, const std::string& task_source,
                           const std::vector<std::string>& warnings = {});

// The plan file's text: the plan with the certificate embedded (control::WritePlanJson).
// Demands result.status == kPlanned.
std::string PlanFileJson(const PlanResult& result);

}  // namespace finemotion::planner
