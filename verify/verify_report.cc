#include "verify/verify_report.h"

#include <algorithm>
#include <iomanip>
#include <sstream>

#include "io/detail/json.h"
#include "io/format.h"

namespace finemotion::verify {
namespace {

using io::detail::Json;
using io::detail::JsonNumber;

constexpr control::FailureReason kReasons[] = {
    control::FailureReason::kMissed,     control::FailureReason::kJammed,
    control::FailureReason::kWedged,     control::FailureReason::kSlipped,
    control::FailureReason::kForceLimit, control::FailureReason::kTimeout,
    control::FailureReason::kUnstable};

Json DistributionJson(const Distribution& d) {
  return Json{{"count", d.count},
              {"median", JsonNumber(d.median)},
              {"p95", JsonNumber(d.p95)},
              {"max", JsonNumber(d.max)}};
}

Json OutcomeJson(const TrialOutcome& o) {
  Json phase_time = Json::array(), visited = Json::array();
  for (double t : o.phase_time) phase_time.push_back(JsonNumber(t));
  for (bool v : o.phase_visited) visited.push_back(v);
  return Json{
      {"trial", o.trial},
      {"success", o.success},
      {"reason", o.success ? Json(nullptr) : Json(std::string(control::ToString(o.reason)))},
      {"time_s", JsonNumber(o.time)},
      {"max_force_n", JsonNumber(o.max_force)},
      {"final_depth_m", JsonNumber(o.final_depth)},
      {"phase_time_s", phase_time},
      {"phase_visited", visited}};
}

Json WorldJson(const SampledWorld& w) {
  Json pose = Json::array();
  for (double v : w.offset_pose) pose.push_back(JsonNumber(v));
  return Json{
      {"trial", w.trial},
      {"offset_m", {JsonNumber(w.offset.x()), JsonNumber(w.offset.y())}},
      {"tilt_rad", JsonNumber(w.tilt)},
      {"tilt_direction_rad", JsonNumber(w.tilt_direction)},
      {"yaw_rad", JsonNumber(w.yaw)},
      {"mu", JsonNumber(w.mu)},
      {"sensor_seed", w.sensor_seed},
      {"mass_scale", JsonNumber(w.mass_scale)},
      {"com_offset_m",
       {JsonNumber(w.com_offset.x()), JsonNumber(w.com_offset.y()), JsonNumber(w.com_offset.z())}},
      {"offset_pose", pose}};
}

}  // namespace

std::string ReplayLine(const SampledWorld& w, const std::string& task, const std::string& plan) {
  std::ostringstream line;
  line << std::setprecision(17) << "finemotion simulate " << task << " --plan " << plan
       << " --offset \"";
  for (std::size_t k = 0; k < w.offset_pose.size(); ++k) line << (k ? " " : "") << w.offset_pose[k];
  line << "\" --mu " << w.mu << " --seed " << w.sensor_seed;
  if (w.mass_scale != 1) line << " --estimate-mass " << w.mass_scale;
  if (!w.com_offset.isZero(0)) {
    line << " --estimate-com \"" << w.com_offset.x() << " " << w.com_offset.y() << " "
         << w.com_offset.z() << "\"";
  }
  return line.str();
}

StrategySummary Summarise(const StrategyOutcomes& outcomes) {
  StrategySummary s;
  s.strategy = outcomes.strategy;
  s.trials = static_cast<long>(outcomes.trials.size());
  std::vector<double> times, forces;
  std::vector<long> count(std::size(kReasons), 0);
  for (const TrialOutcome& o : outcomes.trials) {
    forces.push_back(o.max_force);
    if (o.success) {
      ++s.successes;
      times.push_back(o.time);
      continue;
    }
    for (std::size_t k = 0; k < std::size(kReasons); ++k) {
      if (o.reason == kReasons[k]) ++count[k];
    }
  }
  for (std::size_t k = 0; k < std::size(kReasons); ++k) {
    if (count[k] > 0)
      s.failures.emplace_back(std::string(control::ToString(kReasons[k])), count[k]);
  }
  s.wilson95 = WilsonInterval(s.successes, s.trials);
  s.time_to_success = verify::Summarise(times);
  s.peak_force = verify::Summarise(forces);
  for (std::size_t p = 0; p < outcomes.phase_names.size(); ++p) {
    StrategySummary::Phase phase;
    phase.name = outcomes.phase_names[p];
    std::vector<double> t;
    for (const TrialOutcome& o : outcomes.trials) {
      if (o.phase_visited[p]) t.push_back(o.phase_time[p]);
    }
    phase.visits = static_cast<long>(t.size());
    phase.time = verify::Summarise(std::move(t));
    s.phases.push_back(std::move(phase));
  }
  // Failures in trial order, then successes from the slowest (ties by trial index).
  std::vector<const TrialOutcome*> order;
  for (const TrialOutcome& o : outcomes.trials) order.push_back(&o);
  std::stable_sort(order.begin(), order.end(), [](const TrialOutcome* a, const TrialOutcome* b) {
    if (a->success != b->success) return !a->success;
    if (!a->success) return false;  // failures keep trial order
    return a->time > b->time;
  });
  for (std::size_t k = 0; k < order.size() && static_cast<int>(k) < kWorstTrials; ++k) {
    s.worst_trials.push_back(order[k]->trial);
  }
  return s;
}

std::string CampaignReportJson(const CampaignResult& result) {
  Json j;
  j["format"] = "finemotion.verify/1";
  j["task"] = result.task_source;
  const CampaignOptions& o = result.options;
  j["seed"] = o.seed;
  j["model_error"] = {{"mass_fraction", JsonNumber(o.model_error.mass)},
                      {"com_m", JsonNumber(o.model_error.com)}};
  j["dimension"] = result.dimension;
  // Reports of the native engine (the default) keep the bytes they had before MuJoCo.
  if (o.engine != sim::Engine::kNative) j["engine"] = std::string(sim::ToString(o.engine));
  // Likewise reports of the free object (the default) carry no robot.
  if (o.robot != "free") j["robot"] = o.robot;
  const long first = result.first_trial, count = static_cast<long>(result.worlds.size());
  j["shard"] = {{"index", o.shard.index},
                {"count", o.shard.count},
                {"first_trial", first},
                {"end_trial", first + count},
                {"campaign_trials", o.trials}};
  Json strategies = Json::array();
  for (const StrategyOutcomes& outcomes : result.strategies) {
    const StrategySummary s = Summarise(outcomes);
    Json e;
    e["strategy"] = s.strategy;
    e["plan"] = outcomes.plan_source;
    e["trials"] = s.trials;
    e["successes"] = s.successes;
    e["success_rate"] = JsonNumber(static_cast<double>(s.successes) / s.trials);
    e["wilson95"] = {JsonNumber(s.wilson95.low), JsonNumber(s.wilson95.high)};
    Json failures = Json::object();
    for (const auto& [reason, n] : s.failures) failures[reason] = n;
    e["failures"] = failures;
    e["time_s"] = DistributionJson(s.time_to_success);
    e["peak_force_n"] = DistributionJson(s.peak_force);
    Json phases = Json::array();
    for (const StrategySummary::Phase& p : s.phases) {
      phases.push_back(
          {{"name", p.name}, {"visits", p.visits}, {"time_s", DistributionJson(p.time)}});
    }
    e["phases"] = phases;
    Json worst = Json::array();
    for (std::uint64_t t : s.worst_trials) {
      const TrialOutcome& to = outcomes.trials[t - first];
      const SampledWorld& w = result.worlds[t - first];
      worst.push_back(
          {{"trial", t},
           {"outcome", to.success ? "success" : "failure"},
           {"reason", to.success ? Json(nullptr) : Json(std::string(control::ToString(to.reason)))},
           {"time_s", JsonNumber(to.time)},
           {"offset_pose", WorldJson(w)["offset_pose"]},
           {"mu", JsonNumber(w.mu)},
           {"sensor_seed", w.sensor_seed}});
    }
    e["worst_trials"] = worst;
    Json rows = Json::array();
    for (const TrialOutcome& t : outcomes.trials) rows.push_back(OutcomeJson(t));
    e["phase_names"] = outcomes.phase_names;
    e["outcomes"] = rows;
    strategies.push_back(e);
  }
  // The first strategy's figures at the top level, as the one a user asked about; the rest
  // side by side in "strategies".
  for (const char* key :
       {"trials", "successes", "success_rate", "wilson95", "failures", "time_s"}) {
    j[key] = strategies[0][key];
  }
  j["strategies"] = strategies;
  Json worlds = Json::array();
  for (const SampledWorld& w : result.worlds) worlds.push_back(WorldJson(w));
  j["worlds"] = worlds;
  const double total = static_cast<double>(count) * static_cast<double>(result.strategies.size());
  j["timing"] = {{"wall_s", JsonNumber(result.wall_seconds)},
                 {"trials_per_second",
                  JsonNumber(result.wall_seconds > 0 ? total / result.wall_seconds : 0.0)}};
  return io::detail::DumpJson(j);
}

std::string CampaignReportText(const CampaignResult& result) {
  std::ostringstream out;
  const CampaignOptions& o = result.options;
  const long first = result.first_trial, count = static_cast<long>(result.worlds.size());
  out << "verify: " << result.task_source << ", " << count << " trials";
  if (count != o.trials) {
    out << " (" << first << " to " << first + count - 1 << " of " << o.trials << ", shard "
        << o.shard.index << "/" << o.shard.count << ")";
  }
  out << ", seed " << o.seed << " (model error: mass ±"
      << io::FormatSignificant(100 * o.model_error.mass) << " %, centre of mass "
      << io::FormatLength(o.model_error.com) << ")";
  if (o.engine != sim::Engine::kNative) out << ", " << sim::ToString(o.engine) << " engine";
  if (o.robot != "free") out << ", held by " << o.robot;
  out << "\n\n";
  out << std::left << std::setw(20) << "strategy" << std::setw(10) << "success" << std::setw(20)
      << "95 % interval" << std::setw(18) << "time median/p95" << std::setw(21)
      << "peak force med/p95"
      << "failures\n";
  for (const StrategyOutcomes& outcomes : result.strategies) {
    const StrategySummary s = Summarise(outcomes);
    std::ostringstream rate, interval, time, force, failures;
    rate << io::FormatSignificant(100.0 * s.successes / s.trials, 4) << " %";
    interval << "[" << io::FormatSignificant(100 * s.wilson95.low, 4) << ", "
             << io::FormatSignificant(100 * s.wilson95.high, 4) << "] %";
    if (s.time_to_success.count > 0) {
      time << io::FormatSignificant(s.time_to_success.median, 3) << "/"
           << io::FormatSignificant(s.time_to_success.p95, 3) << " s";
    } else {
      time << "-";
    }
    force << io::FormatSignificant(s.peak_force.median, 3) << "/"
          << io::FormatSignificant(s.peak_force.p95, 3) << " N";
    for (const auto& [reason, count] : s.failures) {
      failures << (failures.tellp() > 0 ? ", " : "") << reason << " " << count;
    }
    if (s.failures.empty()) failures << "none";
    out << std::setw(20) << s.strategy << std::setw(10) << rate.str() << std::setw(20)
        << interval.str() << std::setw(18) << time.str() << std::setw(21) << force.str()
        << failures.str() << "\n";
  }
  for (const StrategyOutcomes& outcomes : result.strategies) {
    const StrategySummary s = Summarise(outcomes);
    bool any_failure = false;
    for (std::uint64_t t : s.worst_trials) any_failure |= !outcomes.trials[t - first].success;
    if (!any_failure) continue;
    const std::string plan =
        outcomes.plan_source == "planned" ? std::string("PLAN.json") : outcomes.plan_source;
    out << "\n" << s.strategy << ": failed trials, to replay";
    if (outcomes.plan_source == "planned") {
      out << " (PLAN.json from 'finemotion plan " << result.task_source << " --strategy "
          << s.strategy << " -o PLAN.json')";
    }
    out << ":\n";
    for (std::uint64_t t : s.worst_trials) {
      const TrialOutcome& to = outcomes.trials[t - first];
      if (to.success) continue;
      out << "  trial " << t << " (" << control::ToString(to.reason)
          << "): " << ReplayLine(result.worlds[t - first], result.task_source, plan) << "\n";
    }
  }
  return out.str();
}

}  // namespace finemotion::verify
