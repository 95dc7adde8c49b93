#include "verify/report_merge.h"

#include <algorithm>
#include <cstdint>
#include <limits>
#include <numeric>
#include <optional>
#include <type_traits>
#include <utility>

#include "io/detail/json.h"
#include "io/input_error.h"

namespace finemotion::verify {
namespace {

using io::detail::Json;

[[noreturn]] void Fail(const std::string& path, const std::string& field, const std::string& rule) {
  io::InputLocation where;
  where.file = path;
  where.field = field;
  throw io::InputError(where, rule);
}

// The value at `key` of `j`, of the type T, or a one-line error naming the field.
template <typename T>
T Get(const Json& j, const char* key, const std::string& path, const std::string& field) {
  const std::string name = field.empty() ? std::string(key) : field + "." + key;
  if (!j.is_object() || !j.contains(key)) Fail(path, name, "missing");
  const Json& value = j.at(key);
  if constexpr (std::is_integral_v<T> && !std::is_same_v<T, bool>) {
    // nlohmann converts any number to an integer type unchecked: 2.5 to 2, and 1e30 with
    // undefined behaviour (a report edited by hand; tests/cli/bad_input_matrix_test.cc).
    if (!value.is_number_integer()) Fail(path, name, "must be a whole number");
    const bool fits = value.is_number_unsigned() ? std::in_range<T>(value.get<std::uint64_t>())
                                                 : std::in_range<T>(value.get<std::int64_t>());
    if (!fits) Fail(path, name, "is out of range");
  }
  try {
    return value.get<T>();
  } catch (const Json::exception&) {
    Fail(path, name, "has the wrong type");
  }
}

TrialOutcome ReadOutcome(const Json& row, const std::string& path, const std::string& field) {
  TrialOutcome o;
  o.trial = Get<std::uint64_t>(row, "trial", path, field);
  o.success = Get<bool>(row, "success", path, field);
  if (!o.success) {
    const auto reason = control::ParseFailureReason(Get<std::string>(row, "reason", path, field));
    if (!reason) Fail(path, field + ".reason", "is not a failure reason");
    o.reason = *reason;
  }
  o.time = Get<double>(row, "time_s", path, field);
  o.max_force = Get<double>(row, "max_force_n", path, field);
  o.final_depth = Get<double>(row, "final_depth_m", path, field);
  o.phase_time = Get<std::vector<double>>(row, "phase_time_s", path, field);
  o.phase_visited = Get<std::vector<bool>>(row, "phase_visited", path, field);
  return o;
}

SampledWorld ReadWorld(const Json& row, const std::string& path, const std::string& field) {
  SampledWorld w;
  w.trial = Get<std::uint64_t>(row, "trial", path, field);
  const auto offset = Get<std::vector<double>>(row, "offset_m", path, field);
  if (offset.size() != 2) Fail(path, field + ".offset_m", "must have 2 values");
  w.offset = Eigen::Vector2d(offset[0], offset[1]);
  w.tilt = Get<double>(row, "tilt_rad", path, field);
  w.tilt_direction = Get<double>(row, "tilt_direction_rad", path, field);
  w.yaw = Get<double>(row, "yaw_rad", path, field);
  w.mu = Get<double>(row, "mu", path, field);
  w.sensor_seed = Get<std::uint64_t>(row, "sensor_seed", path, field);
  w.mass_scale = Get<double>(row, "mass_scale", path, field);
  const auto com = Get<std::vector<double>>(row, "com_offset_m", path, field);
  if (com.size() != 3) Fail(path, field + ".com_offset_m", "must have 3 values");
  w.com_offset = Eigen::Vector3d(com[0], com[1], com[2]);
  w.offset_pose = Get<std::vector<double>>(row, "offset_pose", path, field);
  return w;
}

}  // namespace

CampaignResult ReadCampaignReport(const std::string& text, const std::string& path) {
  Json j;
  try {
    j = Json::parse(text);
  } catch (const Json::exception& e) {
    // parse_error, or out_of_range for a number beyond a double (1e400).
    Fail(path, "", std::string("is not JSON: ") + e.what());
  }
  if (const std::string format = Get<std::string>(j, "format", path, "");
      format != "finemotion.verify/1") {
    std::string message = "'";
    message.append(format.substr(0, 60)).append("' must be finemotion.verify/1");
    Fail(path, "format", message);
  }
  CampaignResult r;
  r.task_source = Get<std::string>(j, "task", path, "");
  r.options.seed = Get<std::uint64_t>(j, "seed", path, "");
  const Json& model = j.contains("model_error") ? j["model_error"] : Json();
  r.options.model_error.mass = Get<double>(model, "mass_fraction", path, "model_error");
  r.options.model_error.com = Get<double>(model, "com_m", path, "model_error");
  r.dimension = Get<int>(j, "dimension", path, "");
  if (j.contains("engine")) {
    const std::optional<sim::Engine> engine =
        sim::ParseEngine(Get<std::string>(j, "engine", path, ""));
    if (!engine) Fail(path, "engine", "must be native or mujoco");
    r.options.engine = *engine;
  }
  if (j.contains("robot")) r.options.robot = Get<std::string>(j, "robot", path, "");
  const Json& shard = j.contains("shard") ? j["shard"] : Json();
  r.options.shard.index = Get<int>(shard, "index", path, "shard");
  r.options.shard.count = Get<int>(shard, "count", path, "shard");
  r.first_trial = Get<long>(shard, "first_trial", path, "shard");
  const long end = Get<long>(shard, "end_trial", path, "shard");
  if (!(r.first_trial >= 0 && end > r.first_trial)) Fail(path, "shard", "has an empty trial range");
  const Json& worlds = j.contains("worlds") ? j["worlds"] : Json();
  if (!worlds.is_array() || static_cast<long>(worlds.size()) != end - r.first_trial) {
    Fail(path, "worlds", "must hold one world per trial of the shard");
  }
  for (std::size_t i = 0; i < worlds.size(); ++i) {
    r.worlds.push_back(ReadWorld(worlds[i], path, "worlds[" + std::to_string(i) + "]"));
    if (r.worlds.back().trial != static_cast<std::uint64_t>(r.first_trial + static_cast<long>(i))) {
      Fail(path, "worlds[" + std::to_string(i) + "].trial", "is out of order");
    }
  }
  const Json& strategies = j.contains("strategies") ? j["strategies"] : Json();
  if (!strategies.is_array() || strategies.empty()) Fail(path, "strategies", "must be a list");
  for (std::size_t s = 0; s < strategies.size(); ++s) {
    const std::string field = "strategies[" + std::to_string(s) + "]";
    StrategyOutcomes o;
    o.strategy = Get<std::string>(strategies[s], "strategy", path, field);
    o.plan_source = Get<std::string>(strategies[s], "plan", path, field);
    o.phase_names = Get<std::vector<std::string>>(strategies[s], "phase_names", path, field);
    const Json& rows = strategies[s].contains("outcomes") ? strategies[s]["outcomes"] : Json();
    if (!rows.is_array() || rows.size() != worlds.size()) {
      Fail(path, field + ".outcomes", "must hold one outcome per trial of the shard");
    }
    for (std::size_t i = 0; i < rows.size(); ++i) {
      const std::string row = field + ".outcomes[" + std::to_string(i) + "]";
      o.trials.push_back(ReadOutcome(rows[i], path, row));
      const TrialOutcome& t = o.trials.back();
      if (t.trial != r.worlds[i].trial) Fail(path, row + ".trial", "does not match its world");
      if (t.phase_time.size() != o.phase_names.size() ||
          t.phase_visited.size() != o.phase_names.size()) {
        Fail(path, row, "must have one time and one flag per phase");
      }
    }
    r.strategies.push_back(std::move(o));
  }
  // The whole campaign's trial count: the first strategy's "trials" is the shard's.
  const Json& timing = j.contains("timing") ? j["timing"] : Json();
  r.wall_seconds = Get<double>(timing, "wall_s", path, "timing");
  r.options.trials = Get<long>(shard, "campaign_trials", path, "shard");
  return r;
}

CampaignResult MergeCampaigns(const std::vector<CampaignResult>& parts,
                              const std::vector<std::string>& paths, const Shard& into) {
  if (parts.empty()) throw std::invalid_argument("MergeCampaigns: nothing to merge");
  if (into.count < 1 || into.index < 1 || into.index > into.count) {
    throw std::invalid_argument("MergeCampaigns: the shard to merge into must be K/N, 1 <= K <= N");
  }
  const CampaignResult& a = parts[0];
  std::vector<std::size_t> order(parts.size());
  std::iota(order.begin(), order.end(), 0);
  for (std::size_t k = 1; k < parts.size(); ++k) {
    const CampaignResult& b = parts[k];
    auto differs = [&](const char* what) {
      Fail(paths[k], what, std::string("differs from ") + paths[0] + "'s: not the same campaign");
    };
    if (b.task_source != a.task_source) differs("task");
    if (b.options.seed != a.options.seed) differs("seed");
    if (b.options.trials != a.options.trials) differs("shard.campaign_trials");
    if (b.options.shard.count != a.options.shard.count) differs("shard.count");
    if (b.options.model_error.mass != a.options.model_error.mass ||
        b.options.model_error.com != a.options.model_error.com) {
      differs("model_error");
    }
    if (b.dimension != a.dimension) differs("dimension");
    if (b.options.engine != a.options.engine) differs("engine");
    if (b.options.robot != a.options.robot) differs("robot");
    if (b.strategies.size() != a.strategies.size()) differs("strategies");
    for (std::size_t s = 0; s < a.strategies.size(); ++s) {
      if (b.strategies[s].strategy != a.strategies[s].strategy ||
          b.strategies[s].plan_source != a.strategies[s].plan_source ||
          b.strategies[s].phase_names != a.strategies[s].phase_names) {
        differs("strategies");
      }
    }
  }
  std::sort(order.begin(), order.end(), [&](std::size_t x, std::size_t y) {
    return parts[x].first_trial < parts[y].first_trial;
  });
  CampaignResult merged;
  merged.options = a.options;
  merged.options.shard = into;
  merged.task_source = a.task_source;
  merged.dimension = a.dimension;
  merged.first_trial = into.Begin(a.options.trials);
  merged.strategies.resize(a.strategies.size());
  for (std::size_t s = 0; s < a.strategies.size(); ++s) {
    merged.strategies[s].strategy = a.strategies[s].strategy;
    merged.strategies[s].plan_source = a.strategies[s].plan_source;
    merged.strategies[s].phase_names = a.strategies[s].phase_names;
  }
  long next = merged.first_trial;
  for (std::size_t k : order) {
    const CampaignResult& part = parts[k];
    if (part.first_trial != next) {
      Fail(paths[k], "shard.first_trial",
           part.first_trial < next ? "overlaps another report's trials"
                                   : "leaves trials " + std::to_string(next) + " to " +
                                         std::to_string(part.first_trial - 1) + " in no report");
    }
    merged.worlds.insert(merged.worlds.end(), part.worlds.begin(), part.worlds.end());
    for (std::size_t s = 0; s < part.strategies.size(); ++s) {
      const auto& t = part.strategies[s].trials;
      merged.strategies[s].trials.insert(merged.strategies[s].trials.end(), t.begin(), t.end());
    }
    merged.wall_seconds += part.wall_seconds;
    next += static_cast<long>(part.worlds.size());
  }
  const long end = into.End(a.options.trials);
  if (next != end) {
    Fail(paths[order.back()], "shard.end_trial",
         next > end ? "holds trials beyond " + std::to_string(end - 1)
                    : "trials " + std::to_string(next) + " to " + std::to_string(end - 1) +
                          " are in no report");
  }
  return merged;
}

}  // namespace finemotion::verify
