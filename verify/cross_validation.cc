#include "verify/cross_validation.h"

#include <algorithm>
#include <chrono>
#include <iomanip>
#include <sstream>
#include <stdexcept>

#include "io/detail/json.h"
#include "io/format.h"
#include "verify/verify_report.h"

namespace finemotion::verify {
namespace {

using io::detail::Json;
using io::detail::JsonNumber;

Json DistributionJson(const Distribution& d) {
  return Json{{"count", d.count},
              {"median", JsonNumber(d.median)},
              {"p95", JsonNumber(d.p95)},
              {"max", JsonNumber(d.max)}};
}

// `text` padded with spaces to `width` characters (UTF-8: "µm" is two bytes, one character),
// since std::setw counts bytes.
std::string Pad(const std::string& text, int width) {
  int characters = 0;
  for (const unsigned char c : text) characters += (c & 0xC0) != 0x80;
  return text + std::string(std::max(0, width - characters), ' ');
}

std::string Percent(long part, long whole) {
  std::ostringstream s;
  s << std::fixed << std::setprecision(1) << (whole > 0 ? 100.0 * part / whole : 0.0) << " %";
  return s.str();
}

}  // namespace

io::Task WithClearance(const io::Task& task, double clearance) {
  if (task.kind != io::TaskKind::kPegInHole || !task.hole) {
    throw std::invalid_argument("only a peg_in_hole task has a clearance to vary");
  }
  if (!(clearance > 0) || !std::isfinite(clearance)) {
    throw std::invalid_argument("a clearance must be positive and finite");
  }
  io::Task t = task;
  t.hole->radius = task.peg.radius + clearance;
  return t;
}

CrossValidation RunCrossValidation(const io::Task& task, const std::vector<double>& clearances,
                                   const PlanFor& plan_for, const CampaignOptions& options,
                                   const std::string& task_source, const CrossProgress& progress) {
  if (clearances.empty()) throw std::invalid_argument("cross-validation needs a clearance");
  const auto start = std::chrono::steady_clock::now();
  CrossValidation result;
  result.task_source = task_source;
  for (const double clearance : clearances) {
    const io::Task variant = WithClearance(task, clearance);
    const std::vector<StrategyRun> runs = plan_for(variant);
    ClearanceCampaigns c;
    c.clearance = clearance;
    const std::string label = io::FormatLength(clearance);
    CampaignOptions o = options;
    o.engine = sim::Engine::kNative;
    c.native = RunCampaign(variant, runs, o, progress ? progress(label + ", native: ") : nullptr,
                           task_source);
    o.engine = sim::Engine::kMujoco;
    c.mujoco = RunCampaign(variant, runs, o, progress ? progress(label + ", mujoco: ") : nullptr,
                           task_source);
    result.runs.push_back(std::move(c));
  }
  result.wall_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

Agreement CompareEngines(const StrategyOutcomes& native, const StrategyOutcomes& mujoco) {
  Agreement a;
  std::vector<double> dt, df;
  double sum_dt = 0, sum_df = 0;
  const std::size_t n = std::min(native.trials.size(), mujoco.trials.size());
  for (std::size_t i = 0; i < n; ++i) {
    const TrialOutcome& p = native.trials[i];
    const TrialOutcome& q = mujoco.trials[i];
    ++a.trials;
    a.native_successes += p.success;
    a.mujoco_successes += q.success;
    if (p.success == q.success) {
      ++a.agree;
      if (p.success || p.reason == q.reason) ++a.same_reason;
    }
    if (p.success && q.success) {
      ++a.both_succeeded;
      dt.push_back(std::abs(q.time - p.time));
      df.push_back(std::abs(q.max_force - p.max_force));
      sum_dt += q.time - p.time;
      sum_df += q.max_force - p.max_force;
    }
  }
  if (a.both_succeeded > 0) {
    a.mean_time_difference = sum_dt / a.both_succeeded;
    a.mean_force_difference = sum_df / a.both_succeeded;
  }
  a.time_difference = Summarise(std::move(dt));
  a.force_difference = Summarise(std::move(df));
  return a;
}

std::string CrossValidationJson(const CrossValidation& result) {
  Json j;
  j["format"] = "finemotion.cross_validation/1";
  j["task"] = result.task_source;
  if (!result.runs.empty()) {
    const CampaignOptions& o = result.runs.front().native.options;
    if (o.robot != "free") j["robot"] = o.robot;  // as verify reports: only an arm is named
    j["seed"] = o.seed;
    j["trials_per_clearance"] = o.trials;
    j["model_error"] = {{"mass_fraction", JsonNumber(o.model_error.mass)},
                        {"com_m", JsonNumber(o.model_error.com)}};
  }
  Json runs = Json::array();
  long trials = 0, agree = 0;
  for (const ClearanceCampaigns& c : result.runs) {
    Json run;
    run["clearance_m"] = JsonNumber(c.clearance);
    Json strategies = Json::array();
    for (std::size_t s = 0; s < c.native.strategies.size(); ++s) {
      const StrategyOutcomes& p = c.native.strategies[s];
      const StrategyOutcomes& q = c.mujoco.strategies[s];
      const Agreement a = CompareEngines(p, q);
      trials += a.trials;
      agree += a.agree;
      Json js;
      js["strategy"] = p.strategy;
      js["trials"] = a.trials;
      js["agree"] = a.agree;
      js["same_reason"] = a.same_reason;
      js["native_successes"] = a.native_successes;
      js["mujoco_successes"] = a.mujoco_successes;
      js["both_succeeded"] = a.both_succeeded;
      js["time_difference_s"] = DistributionJson(a.time_difference);
      js["mean_time_difference_s"] = JsonNumber(a.mean_time_difference);
      js["force_difference_n"] = DistributionJson(a.force_difference);
      js["mean_force_difference_n"] = JsonNumber(a.mean_force_difference);
      Json disagreements = Json::array();
      for (std::size_t i = 0; i < p.trials.size() && i < q.trials.size(); ++i) {
        if (p.trials[i].success == q.trials[i].success) continue;
        disagreements.push_back(
            {{"trial", p.trials[i].trial},
             {"native",
              p.trials[i].success ? "success" : std::string(control::ToString(p.trials[i].reason))},
             {"mujoco", q.trials[i].success ? "success"
                                            : std::string(control::ToString(q.trials[i].reason))}});
      }
      js["disagreements"] = disagreements;
      strategies.push_back(js);
    }
    run["strategies"] = strategies;
    runs.push_back(run);
  }
  j["clearances"] = runs;
  j["total"] = {{"trials", trials},
                {"agree", agree},
                {"agreement", JsonNumber(trials > 0 ? static_cast<double>(agree) / trials : 0.0)}};
  j["timing"] = {{"wall_s", JsonNumber(result.wall_seconds)}};
  return io::detail::DumpJson(j);
}

std::string CrossValidationText(const CrossValidation& result) {
  std::ostringstream out;
  out << "cross-validation: " << result.task_source << ", native against mujoco in the same worlds";
  if (!result.runs.empty()) {
    const CampaignOptions& o = result.runs.front().native.options;
    out << ", " << o.trials << " trials per clearance, seed " << o.seed;
    if (o.robot != "free") out << ", held by " << o.robot;
  }
  out << "\n\n";
  out << std::left << std::setw(12) << "clearance" << std::setw(18) << "strategy" << std::setw(8)
      << "trials" << std::setw(16) << "agree" << std::setw(14) << "success n/mj" << std::setw(24)
      << "|dt| median/max (s)" << std::setw(24) << "|dF| median/max (N)"
      << "mean dt, dF (mj - n)\n";
  long trials = 0, agree = 0;
  std::ostringstream disagreements;
  for (const ClearanceCampaigns& c : result.runs) {
    for (std::size_t s = 0; s < c.native.strategies.size(); ++s) {
      const StrategyOutcomes& p = c.native.strategies[s];
      const StrategyOutcomes& q = c.mujoco.strategies[s];
      const Agreement a = CompareEngines(p, q);
      trials += a.trials;
      agree += a.agree;
      out << Pad(io::FormatLength(c.clearance), 12) << std::setw(18) << p.strategy << std::setw(8)
          << a.trials << std::setw(16)
          << (std::to_string(a.agree) + " (" + Percent(a.agree, a.trials) + ")") << std::setw(14)
          << (std::to_string(a.native_successes) + "/" + std::to_string(a.mujoco_successes));
      if (a.both_succeeded > 0) {
        out << std::setw(24)
            << (io::FormatSignificant(a.time_difference.median, 3) + " / " +
                io::FormatSignificant(a.time_difference.max, 3))
            << std::setw(24)
            << (io::FormatSignificant(a.force_difference.median, 3) + " / " +
                io::FormatSignificant(a.force_difference.max, 3))
            << io::FormatSignificant(a.mean_time_difference, 3) << " s, "
            << io::FormatSignificant(a.mean_force_difference, 3) << " N";
      } else {
        out << "(no trial succeeded on both)";
      }
      out << "\n";
      // The variant is the task at this clearance: plan and simulate take it as --clearance,
      // to 17 digits so that the replay is the trial.
      std::ostringstream clearance;
      clearance << std::setprecision(17) << " --clearance " << c.clearance;
      const bool planned = p.plan_source == "planned";
      const std::string plan = planned ? std::string("PLAN.json") : p.plan_source;
      bool first = true;
      for (std::size_t i = 0; i < p.trials.size() && i < q.trials.size(); ++i) {
        const TrialOutcome& x = p.trials[i];
        const TrialOutcome& y = q.trials[i];
        if (x.success == y.success) continue;
        if (first && planned) {
          disagreements << "  PLAN.json for " << io::FormatLength(c.clearance) << " " << p.strategy
                        << ": finemotion plan " << result.task_source << clearance.str()
                        << " --strategy " << p.strategy << " -o PLAN.json\n";
        }
        first = false;
        disagreements << "  " << io::FormatLength(c.clearance) << " " << p.strategy << " trial "
                      << x.trial << ": native "
                      << (x.success ? "success" : control::ToString(x.reason)) << ", mujoco "
                      << (y.success ? "success" : control::ToString(y.reason)) << "\n"
                      << "    " << ReplayLine(c.native.worlds[i], result.task_source, plan)
                      << clearance.str() << " --engine native|mujoco\n";
      }
    }
  }
  out << "\nagreement: " << agree << " of " << trials << " paired trials ("
      << Percent(agree, trials) << ")\n";
  const std::string d = disagreements.str();
  if (!d.empty()) {
    out << "disagreements, each with the command that replays it on either engine "
           "(docs/simulator.md says why they differ):\n"
        << d;
  }
  return out.str();
}

}  // namespace finemotion::verify
