// A campaign's report does not depend on the thread count (timing aside), its trials are
// paired across strategies, its counts add up, and a plan that does not fit the task is
// refused before any trial runs.

#include "verify/campaign.h"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "io/input_error.h"
#include "io/task_loader.h"
#include "planner/strategy.h"
#include "tests/support/sample_scale.h"
#include "verify/report_merge.h"
#include "verify/verify_report.h"

namespace finemotion::verify {
namespace {

const std::filesystem::path kSourceDir = FINEMOTION_SOURCE_DIR;

StrategyRun Planned(const io::Task& task, const std::string& name) {
  planner::PlanOptions options;
  options.strategy = name;
  const planner::PlanResult r = planner::PlanTask(task, options);
  EXPECT_EQ(r.status, planner::PlanStatus::kPlanned) << name << ": " << r.reason;
  return {r.strategy, "planned", r.plan};
}

nlohmann::json WithoutTiming(const std::string& text) {
  nlohmann::json j = nlohmann::json::parse(text);
  j.erase("timing");
  return j;
}

TEST(Campaign, ReportIsTheSameForAnyThreadCount) {
  const io::Task task = io::LoadTask(kSourceDir / "data/tasks/planar_peg_in_hole.yaml");
  const std::vector<StrategyRun> runs = {Planned(task, "auto"), Planned(task, "position_only")};
  CampaignOptions options;
  // Twelve trials, six in the sanitizer build (a rollout costs ten times as much there);
  // three shards either way.
  options.trials = test_support::kSampleDivisor > 1 ? 6 : 12;
  options.seed = 11;
  options.threads = 1;
  const CampaignResult one = RunCampaign(task, runs, options);
  options.threads = 2;
  const CampaignResult two = RunCampaign(task, runs, options);
  const std::string a = CampaignReportJson(one), b = CampaignReportJson(two);
  EXPECT_EQ(WithoutTiming(a).dump(), WithoutTiming(b).dump());
  EXPECT_EQ(CampaignReportText(one), CampaignReportText(two));

  // Three shards merge into the same report; any order of the parts.
  std::vector<CampaignResult> parts;
  std::vector<std::string> paths;
  for (int k : {3, 1, 2}) {
    options.shard = {k, 3};
    const CampaignResult part = RunCampaign(task, runs, options);
    EXPECT_EQ(static_cast<long>(part.worlds.size()), options.trials / 3);
    // Written and read back, as `finemotion merge` does.
    paths.push_back("shard" + std::to_string(k) + ".json");
    parts.push_back(ReadCampaignReport(CampaignReportJson(part), paths.back()));
  }
  const std::string merged = CampaignReportJson(MergeCampaigns(parts, paths));
  EXPECT_EQ(WithoutTiming(merged).dump(), WithoutTiming(a).dump());
  // A missing shard, or one of another campaign, is refused.
  EXPECT_THROW(MergeCampaigns({parts[0], parts[1]}, {paths[0], paths[1]}), io::InputError);
  CampaignResult other = parts[2];
  other.options.seed = 12;
  EXPECT_THROW(MergeCampaigns({parts[0], parts[1], other}, paths), io::InputError);
  EXPECT_THROW(MergeCampaigns({parts[0], parts[1], parts[1]}, paths), io::InputError);

  // Counts add up; both strategies saw the same worlds (by trial index).
  const nlohmann::json j = nlohmann::json::parse(a);
  EXPECT_EQ(j.at("format"), "finemotion.verify/1");
  ASSERT_EQ(j.at("strategies").size(), 2u);
  for (const auto& s : j.at("strategies")) {
    long failed = 0;
    for (const auto& [reason, count] : s.at("failures").items()) failed += count.get<long>();
    EXPECT_EQ(s.at("successes").get<long>() + failed, options.trials);
    const double rate = s.at("success_rate").get<double>();
    EXPECT_LE(s.at("wilson95")[0].get<double>(), rate);
    EXPECT_GE(s.at("wilson95")[1].get<double>(), rate);
  }
  EXPECT_EQ(j.at("trials"), j.at("strategies")[0].at("trials"));
  for (std::size_t s = 0; s < one.strategies.size(); ++s) {
    for (long i = 0; i < options.trials; ++i) EXPECT_EQ(one.strategies[s].trials[i].trial, i);
  }
}

// `mpirun -n P finemotion verify --shard K/N` hands rank r piece r of the shard: every way
// of splitting small campaigns must partition the shard's trials, in order, with no piece
// empty while N·P <= T.
TEST(Shard, PiecesPartitionTheShard) {
  constexpr long kMaxTrials = 40;
  constexpr int kMaxParts = 7;
  for (long trials = 1; trials <= kMaxTrials; ++trials) {
    for (int count = 1; count <= trials; ++count) {
      for (int index = 1; index <= count; ++index) {
        const Shard shard{index, count};
        for (int parts = 1; parts <= kMaxParts; ++parts) {
          long next = shard.Begin(trials);
          for (int part = 0; part < parts; ++part) {
            const Shard piece = shard.Piece(part, parts);
            ASSERT_EQ(piece.Begin(trials), next)
                << "T " << trials << " shard " << index << "/" << count << " piece " << part;
            next = piece.End(trials);
            if (static_cast<long>(count) * parts <= trials) {
              EXPECT_LT(piece.Begin(trials), piece.End(trials))
                  << "T " << trials << " shard " << index << "/" << count << " piece " << part;
            }
          }
          EXPECT_EQ(next, shard.End(trials))
              << "T " << trials << " shard " << index << "/" << count << " parts " << parts;
        }
      }
    }
  }
}

// What rank 0 of an MPI campaign does with the ranks' results: the pieces of a shard, written
// and read back, merge into the very report of that shard run in one process.
TEST(Campaign, PiecesOfAShardMergeIntoTheShardsReport) {
  const io::Task task = io::LoadTask(kSourceDir / "data/tasks/planar_peg_in_hole.yaml");
  const std::vector<StrategyRun> runs = {Planned(task, "auto")};
  CampaignOptions options;
  options.trials = 6;
  options.seed = 4;
  options.threads = 1;
  const Shard shard{2, 3};
  options.shard = shard;
  const std::string whole = CampaignReportJson(RunCampaign(task, runs, options));
  constexpr int kRanks = 2;
  std::vector<CampaignResult> pieces;
  std::vector<std::string> names;
  for (int rank = 0; rank < kRanks; ++rank) {
    options.shard = shard.Piece(rank, kRanks);
    names.push_back("rank " + std::to_string(rank));
    pieces.push_back(
        ReadCampaignReport(CampaignReportJson(RunCampaign(task, runs, options)), names.back()));
  }
  const CampaignResult merged = MergeCampaigns(pieces, names, shard);
  EXPECT_EQ(merged.options.shard.index, shard.index);
  EXPECT_EQ(merged.options.shard.count, shard.count);
  EXPECT_EQ(WithoutTiming(CampaignReportJson(merged)).dump(), WithoutTiming(whole).dump());
  // Pieces of another shard, or a piece missing, are refused.
  EXPECT_THROW(MergeCampaigns(pieces, names, Shard{1, 3}), io::InputError);
  EXPECT_THROW(MergeCampaigns({pieces[0]}, {names[0]}, shard), io::InputError);
  EXPECT_THROW(MergeCampaigns({pieces[1]}, {names[1]}, shard), io::InputError);
}

TEST(Campaign, WithoutUncertaintyOrModelErrorEveryTrialIsTheNominalRun) {
  io::Task task = io::LoadTask(kSourceDir / "data/tasks/planar_peg_in_hole.yaml");
  task.uncertainty = {};
  task.friction.high = task.friction.low;
  const StrategyRun run = Planned(task, "auto");
  CampaignOptions options;
  options.trials = 4;
  options.model_error = {0, 0};
  const CampaignResult result = RunCampaign(task, {run}, options);
  for (const TrialOutcome& o : result.strategies[0].trials) {
    EXPECT_TRUE(o.success);
    // Only the sensor's noise differs between trials.
    EXPECT_NEAR(o.time, result.strategies[0].trials[0].time, 0.05);
  }
}

TEST(Campaign, RefusesBadOptionsAndPlansForAnotherTask) {
  const io::Task planar = io::LoadTask(kSourceDir / "data/tasks/planar_peg_in_hole.yaml");
  const io::Task spatial = io::LoadTask(kSourceDir / "data/tasks/cylinder_peg_in_hole.yaml");
  const StrategyRun run = Planned(planar, "auto");
  CampaignOptions options;
  options.trials = 0;
  EXPECT_THROW(RunCampaign(planar, {run}, options), std::invalid_argument);
  options.trials = 2;
  EXPECT_THROW(RunCampaign(planar, {}, options), std::invalid_argument);
  options.model_error.mass = 1.5;
  EXPECT_THROW(RunCampaign(planar, {run}, options), std::invalid_argument);
  options.model_error = {};
  options.shard = {3, 2};
  EXPECT_THROW(RunCampaign(planar, {run}, options), std::invalid_argument);
  options.shard = {1, 3};  // more shards than the 2 trials
  EXPECT_THROW(RunCampaign(planar, {run}, options), std::invalid_argument);
  options.shard = {};
  EXPECT_ANY_THROW(RunCampaign(spatial, {run}, options));
}

}  // namespace
}  // namespace finemotion::verify
