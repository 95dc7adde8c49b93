// The bad-input matrix of every subcommand, end to end (DESIGN.md "The command line" and
// "Reliability rules"): each row runs the finemotion binary on one bad input (a missing,
// unreadable, empty or binary file, a wrong format version, a broken validation rule, a
// non-finite or absurd number, conflicting options) and expects exit code 2, exactly one line
// on stderr that names the problem, nothing on stdout, no output file created or changed
// (outputs that exist beforehand keep their bytes) and no file left behind.

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "tests/cli/cli_fixture.h"

namespace finemotion::test_support {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using ::testing::StartsWith;

// What an input file of a row is.
enum class FileKind {
  kText,        // a file holding `text` (after `edits`)
  kUnreadable,  // the same, then chmod 000
  kDirectory,   // a directory by that name
};

struct InputFile {
  std::string name;  // in the row's scratch folder
  // The contents: literal text, "@PATH" for a file of the source tree, or "#shard1" /
  // "#shard2" for the halves of a small campaign the suite runs once (ShardReports()).
  std::string text;
  // Replacements applied in turn to the text, each of which must find its target.
  std::vector<std::pair<std::string, std::string>> edits = {};
  FileKind kind = FileKind::kText;
};

// One row. In `args`, {d} is the row's scratch folder. Every row finds {d}/keep.out and
// {d}/keep.svg there with known contents (outputs it must leave as they are), and {d}/new.out
// must not exist after it.
struct Row {
  std::string name;  // <subcommand>_<what>, the test's name
  std::string args;
  std::vector<InputFile> files;
  std::string expect;  // a part of the one line on stderr
};

std::ostream& operator<<(std::ostream& out, const Row& row) { return out << row.name; }

// A valid planar task, for edits.
const std::string kTask = kPlanarTaskYaml;

// The shipped planar task and a plan made for it: simulate and verify --plan accept the pair.
const std::string kPlanarTask = "data/tasks/planar_peg_in_hole.yaml";
const std::string kPlan = "@data/plans/planar_one_point.json";
const std::string kUrdf = "@data/robots/two_link_planar.urdf";
const std::string kDhRobot = "@data/robots/planar3r.yaml";

// An ELF header and some NULs and high bytes: what a binary passed by mistake starts with.
const std::string kBinary(
    "\x7f"
    "ELF\x02\x01\x01\0\0\0\0\0\0\0\0\0\x03\0>\0\x01\0\0\0\xff\xfe\x80",
    28);

InputFile Task(std::vector<std::pair<std::string, std::string>> edits = {}) {
  return {"task.yaml", kTask, std::move(edits)};
}
InputFile Plan(std::vector<std::pair<std::string, std::string>> edits = {}) {
  return {"plan.json", kPlan, std::move(edits)};
}

// ---------------------------------------------------------------------------------------
// The rows.

// The rows every subcommand that reads a file of `what` gets: `command` names the file
// {d}/FILE (or {d}/nonesuch for the missing one).
void AddFileRows(std::vector<Row>& rows, const std::string& prefix,
                 const std::string& command_before, const std::string& file,
                 const std::string& command_after, const std::string& good_text,
                 const std::string& version_from, const std::string& version_to,
                 const std::string& version_expect,
                 const std::vector<InputFile>& other_files = {}) {
  const auto run = [&](const std::string& path) {
    return command_before + " '{d}/" + path + "'" + command_after;
  };
  const auto with = [&](InputFile f) {
    std::vector<InputFile> files = other_files;
    files.push_back(std::move(f));
    return files;
  };
  const std::string ext = file.substr(file.find('.'));
  rows.push_back(
      {prefix + "_missing_file", run("nonesuch" + ext), other_files, "nonesuch" + ext + ": "});
  rows.push_back(
      {prefix + "_directory", run(file), with({file, "", {}, FileKind::kDirectory}), file + ": "});
  rows.push_back({prefix + "_unreadable_file", run(file),
                  with({file, good_text, {}, FileKind::kUnreadable}), file + ": "});
  rows.push_back({prefix + "_empty_file", run(file), with({file, ""}), file});
  rows.push_back({prefix + "_binary_garbage", run(file), with({file, kBinary}), file});
  rows.push_back({prefix + "_wrong_format_version", run(file),
                  with({file, good_text, {{version_from, version_to}}}), version_expect});
}

std::vector<Row> Rows() {
  std::vector<Row> rows;
  const std::string keep = " -o '{d}/keep.out'";
  const std::string keep_svg = " --svg '{d}/keep.svg'";

  // Task files, through every subcommand that reads one.
  struct TaskCommand {
    std::string name, before, after;
    std::vector<InputFile> files;
  };
  const std::vector<TaskCommand> task_commands = {
      {"zones", "zones", keep + keep_svg, {}},
      {"contact", "contact", " --pose '0 -1 mm 0'" + keep + keep_svg, {}},
      {"plan", "plan", keep + " --report '{d}/new.out'", {}},
      {"simulate", "simulate", " --plan '{d}/plan.json'" + keep + keep_svg, {Plan()}},
      {"verify", "verify", " --trials 2" + keep + keep_svg, {}},
      {"verify_zone_map", "verify", " --zone-map --grid 2 --trials-per-cell 1" + keep, {}},
  };
  for (const TaskCommand& c : task_commands) {
    AddFileRows(rows, c.name, c.before, "task.yaml", c.after, kTask, "finemotion: 1",
                "finemotion: 2", "finemotion: 2 is not a supported task format version", c.files);
  }

  // Task file rules: at least one row per group of docs/task-file.md, spread over the
  // subcommands (the loader is the same; the row shows each command reports it alike).
  const auto task_row = [&](const std::string& name, const std::string& command,
                            const std::string& after, InputFile task, const std::string& expect,
                            std::vector<InputFile> more = {}) {
    more.push_back(std::move(task));
    rows.push_back({name, command + " '{d}/task.yaml'" + after, std::move(more), expect});
  };
  const std::string zones_after = keep + keep_svg;
  task_row("zones_yaml_syntax_error", "zones", zones_after,
           Task({{"contact: {friction: 0.3}", "contact: {friction: [0.3}"}}), "invalid YAML");
  task_row("zones_stray_comma", "zones", zones_after, {"task.yaml", ",\n" + kTask},
           "',' outside a [list] or {map}");
  task_row("zones_two_documents", "zones", zones_after, {"task.yaml", kTask + "---\n" + kTask},
           "more than one YAML document");
  task_row("zones_not_a_map", "zones", zones_after, {"task.yaml", "- finemotion: 1\n"},
           "expects a map of sections");
  task_row("zones_missing_version", "zones", zones_after, Task({{"finemotion: 1\n", ""}}),
           "finemotion: missing required key");
  task_row("zones_unknown_key", "zones", zones_after, Task({{"mass: 0.2 kg", "mas: 0.2 kg"}}),
           "peg.mas: unknown key; did you mean 'mass'?");
  task_row("zones_duplicate_key", "zones", zones_after,
           Task({{"task: peg_in_hole\n", "task: peg_in_hole\ntask: stacking\n"}}),
           "task: duplicate key");
  task_row("zones_missing_section", "zones", zones_after,
           Task({{"contact: {friction: 0.3}\n", ""}}), "contact: missing required key");
  task_row("zones_bad_choice", "zones", zones_after,
           Task({{"task: peg_in_hole", "task: peg_in_hol"}}), "did you mean 'peg_in_hole'?");
  task_row("zones_bad_dimension", "zones", zones_after, Task({{"dimension: 2", "dimension: 4"}}),
           "dimension: 4 is neither 2 (planar) nor 3 (spatial)");
  task_row("zones_shape_of_other_dimension", "zones", zones_after,
           Task({{"shape: rectangle", "shape: cylinder"}}),
           "peg.shape: cylinder is a 3D shape but dimension is 2");
  task_row("zones_hole_not_wider", "zones", zones_after,
           Task({{"radius: 10.02 mm", "radius: 10 mm"}}),
           "hole.radius: 10 mm must exceed peg.radius (10 mm)");
  task_row("zones_zero_size", "zones", zones_after, Task({{"length: 60 mm", "length: 0 mm"}}),
           "peg.length: 0 mm must be positive");
  task_row("zones_chamfer_too_deep", "zones", zones_after,
           Task({{"depth: 30 mm}", "depth: 30 mm, chamfer: 40 mm}"}}), "it must leave a bore");
  task_row("zones_negative_friction", "zones", zones_after,
           Task({{"friction: 0.3", "friction: -0.1"}}),
           "contact.friction: -0.1 must not be negative");
  task_row("zones_absurd_friction", "zones", zones_after,
           Task({{"friction: 0.3", "friction: 1e16"}}), "contact.friction: 1e16 exceeds 10");
  task_row("zones_friction_range_reversed", "zones", zones_after,
           Task({{"friction: 0.3", "friction: [0.4, 0.2]"}}), "must not exceed high");
  task_row("zones_orientation_right_angle", "zones", zones_after,
           Task({{"orientation: 0.5 deg", "orientation: 90 deg"}}),
           "uncertainty.orientation: 90 deg must be less than 90 deg");
  task_row("zones_wrong_unit", "zones", zones_after, Task({{"length: 60 mm", "length: 60 N"}}),
           "peg.length: '60 N': expects a length");
  task_row("zones_unknown_unit", "zones", zones_after, Task({{"length: 60 mm", "length: 60 mmm"}}),
           "unknown unit 'mmm'");
  task_row("zones_nan", "zones", zones_after, Task({{"friction: 0.3", "friction: .nan"}}),
           "contact.friction: '.nan': not a finite number");
  task_row("zones_inf", "zones", zones_after, Task({{"depth: 30 mm", "depth: .inf"}}),
           "hole.depth: '.inf': not a finite number");
  task_row("zones_overflow", "zones", zones_after, Task({{"mass: 0.2 kg", "mass: 1e400 kg"}}),
           "peg.mass: '1e400 kg': out of the range of a double");
  task_row("zones_absurd_size", "zones", zones_after,
           Task({{"radius: 10 mm", "radius: 1e30 m"}, {"radius: 10.02 mm", "radius: 2e30 m"}}),
           "peg.radius: 1e30 m");
  task_row("zones_stacking_task", "zones", zones_after, {"task.yaml", "@data/tasks/stacking.yaml"},
           "zones analyses peg_in_hole tasks");
  task_row("contact_robot_of_other_dimension", "contact", " --pose '0 -1mm 0'" + keep,
           Task({{"contact: {friction: 0.3}\n", "contact: {friction: 0.3}\nrobot: puma560\n"}}),
           "robot: 'puma560' is a robot for dimension-3 tasks");
  task_row("plan_missing_urdf", "plan", keep,
           {"task.yaml",
            "@data/tasks/cylinder_peg_in_hole.yaml",
            {{"finemotion: 1\n", "finemotion: 1\nrobot: nonesuch.urdf\n"}}},
           "robot: 'nonesuch.urdf': file not found");
  task_row("plan_control_rate_too_high", "plan", keep,
           Task({{"contact: {friction: 0.3}\n",
                  "contact: {friction: 0.3}\ncontroller: {rate: 1000 kHz}\n"}}),
           "controller.rate: 1000 kHz exceeds 100 kHz");
  task_row("plan_unstable_integral_gain", "plan", keep,
           Task({{"contact: {friction: 0.3}\n",
                  "contact: {friction: 0.3}\ncontroller: {ki_position: 1e9}\n"}}),
           "controller.ki_position: ");
  task_row(
      "simulate_zero_limit", "simulate", " --plan '{d}/plan.json'" + keep,
      Task({{"contact: {friction: 0.3}\n", "contact: {friction: 0.3}\nlimits: {time: 0 s}\n"}}),
      "limits.time: 0 s must be positive", {Plan()});
  task_row(
      "verify_success_deeper_than_hole", "verify", " --trials 2" + keep,
      Task({{"contact: {friction: 0.3}\n", "contact: {friction: 0.3}\nsuccess: {depth: 40 mm}\n"}}),
      "success.depth: 40 mm exceeds hole.depth");
  task_row("verify_base_in_peg_in_hole", "verify", " --trials 2" + keep,
           Task({{"contact: {friction: 0.3}\n",
                  "contact: {friction: 0.3}\nbase: {shape: plate, radius: 1, depth: 1}\n"}}),
           "base: a peg_in_hole task has no base");

  // Options of each command.
  const std::string zones = "zones " + kPlanarTask;
  rows.push_back({"zones_grid_too_small", zones + " --grid 1" + keep, {}, "--grid"});
  rows.push_back({"zones_theta_unc_wrong_unit",
                  zones + " --theta-unc '0, 5 N'" + keep,
                  {},
                  "--theta-unc: '5 N'"});
  rows.push_back({"zones_theta_unc_right_angle",
                  zones + " --theta-unc '95 deg'" + keep,
                  {},
                  "--theta-unc: '95 deg' must be in [0, 90 deg)"});
  rows.push_back({"zones_depth_negative",
                  zones + " --depth -3mm" + keep,
                  {},
                  "--depth: '-3mm' must be positive"});
  rows.push_back({"zones_max_clearance_nan",
                  zones + " --max-clearance nan" + keep,
                  {},
                  "--max-clearance: 'nan'"});
  rows.push_back({"zones_max_uncertainty_absurd",
                  zones + " --max-uncertainty 1e30m" + keep,
                  {},
                  "--max-uncertainty: '1e30m'"});
  rows.push_back({"zones_unknown_option", zones + " --bogus" + keep, {}, "--bogus"});
  rows.push_back({"zones_output_folder_missing",
                  zones + " -o '{d}/no/such/folder/z.json'" + keep_svg,
                  {},
                  "no/such/folder"});

  const std::string contact = "contact " + kPlanarTask;
  rows.push_back({"contact_no_pose", contact + keep, {}, "--pose"});
  rows.push_back({"contact_pose_too_short",
                  contact + " --pose '0 0'" + keep,
                  {},
                  "--pose: '0 0': a 2D pose is x y theta (3 values), got 2"});
  rows.push_back({"contact_pose_nan",
                  contact + " --pose '0 nan 0'" + keep,
                  {},
                  "--pose: 'nan': not a finite number"});
  rows.push_back({"contact_pose_absurd", contact + " --pose '1e30 m, 0, 0'" + keep, {}, "--pose"});
  rows.push_back({"contact_margin_negative",
                  contact + " --pose '0 -1mm 0' --margin -1um" + keep,
                  {},
                  "--margin: '-1um' must not be negative"});
  rows.push_back({"contact_axis_in_2d",
                  contact + " --pose '0 -1mm 0' --axis '0 0 1'" + keep,
                  {},
                  "--axis: planar zones are about z"});
  rows.push_back({"contact_applied_force_in_3d",
                  "contact data/tasks/cylinder_peg_in_hole.yaml --pose '0 0 -1mm 0 0 0' "
                  "--applied-force '1 2'" +
                      keep,
                  {},
                  "--applied-force: force-balance zones are planar"});
  rows.push_back({"contact_zero_axis",
                  "contact data/tasks/cylinder_peg_in_hole.yaml --pose '0 0 -1mm 0 0 0' "
                  "--axis '0 0 0'" +
                      keep,
                  {},
                  "--axis: '0 0 0': an axis is three numbers, not all zero"});

  const std::string plan = "plan " + kPlanarTask;
  rows.push_back({"plan_unknown_strategy",
                  plan + " --strategy nonesuch" + keep,
                  {},
                  "--strategy: 'nonesuch' is not a strategy"});
  rows.push_back({"plan_strategy_for_other_task",
                  plan + " --strategy stacking" + keep,
                  {},
                  "--strategy: 'stacking'"});
  rows.push_back({"plan_report_folder_missing",
                  plan + keep + " --report '{d}/no/such/folder/r.txt'",
                  {},
                  "no/such/folder"});

  // Plan files: simulate and verify --plan read them.
  AddFileRows(rows, "simulate_plan", "simulate " + kPlanarTask + " --plan", "plan.json",
              keep + keep_svg, kPlan, "finemotion.plan/1", "finemotion.plan/2",
              "format: \"finemotion.plan/2\": must be \"finemotion.plan/1\"");
  AddFileRows(rows, "verify_plan", "verify " + kPlanarTask + " --trials 2 --plan", "plan.json",
              keep + keep_svg, kPlan, "finemotion.plan/1", "finemotion.plan/2",
              "must be \"finemotion.plan/1\"");
  const auto plan_row = [&](const std::string& name, InputFile plan_file,
                            const std::string& expect) {
    rows.push_back({name,
                    "simulate " + kPlanarTask + " --plan '{d}/plan.json'" + keep,
                    {std::move(plan_file)},
                    expect});
  };
  plan_row("simulate_plan_malformed_json", Plan({{"\"phases\": [", "\"phases\": [,"}}),
           "malformed JSON");
  plan_row("simulate_plan_not_an_object", {"plan.json", "[1, 2]"},
           "a plan file holds one JSON object");
  plan_row("simulate_plan_unknown_key", Plan({{"\"strategy\"", "\"strateg\": 1, \"strategy\""}}),
           "strateg: unknown key; did you mean 'strategy'?");
  plan_row("simulate_plan_duplicate_key",
           Plan({{"\"strategy\": \"one_point\"", "\"strategy\": \"a\", \"strategy\": \"b\""}}),
           "strategy: duplicate key");
  plan_row("simulate_plan_missing_field", Plan({{"\"limits\":", "\"limitz\":"}}), "limitz");
  plan_row("simulate_plan_wrong_type", Plan({{"\"force_n\": 20", "\"force_n\": \"20 N\""}}),
           "limits.force_n: \"20 N\": must be a number");
  plan_row("simulate_plan_number_overflow", Plan({{"\"force_n\": 20", "\"force_n\": 1e400"}}),
           "limits.force_n");
  plan_row("simulate_plan_absurd_force_set_point",
           Plan({{"\"value_n\": [0, -0.5, 0]", "\"value_n\": [0, -1e300, 0]"}}),
           "force.value_n[1]: -1e+300: beyond 1000000 N");
  plan_row("simulate_plan_absurd_limit", Plan({{"\"time_s\": 10", "\"time_s\": 1e300"}}),
           "limits.time_s");
  plan_row("simulate_plan_unknown_phase", Plan({{"\"next\": \"descend\"", "\"next\": \"descnd\""}}),
           "phases[0].guards[1].next: \"descnd\": names no phase");
  plan_row("simulate_plan_failure_without_reason",
           Plan({{", \"next\": \"failure\", \"reason\": \"missed\"}", ", \"next\": \"failure\"}"}}),
           "reason: missing");
  plan_row("simulate_plan_axis_not_unit", Plan({{"\"axis\": [0, -1, 0]", "\"axis\": [0, -2, 0]"}}),
           "axis: [0, -2, 0]: must be a unit vector");
  plan_row("simulate_plan_rotation_not_orthonormal",
           Plan({{"[0.9603057759212876, -0.2789494877790845, 0]", "[1, 1, 0]"}}),
           "phases[0].orientation.R_WL_start");
  plan_row("simulate_plan_sigma_not_switch",
           Plan({{"\"sigma_f\": [1, 0, 1]", "\"sigma_f\": [0.5, 0, 1]"}}), "phases[1].sigma_f");
  plan_row("simulate_plan_for_another_task",
           Plan({{"\"radius_m\": 0.01002", "\"radius_m\": 0.0101"}}),
           "task.hole.radius_m: 0.0101 m does not match hole.radius");
  plan_row("simulate_plan_deeply_nested",
           {"plan.json", std::string(100000, '[') + std::string(100000, ']')},
           "nested deeper than 100 levels");

  const std::string simulate = "simulate " + kPlanarTask + " --plan " + kPlan.substr(1);
  rows.push_back({"simulate_no_plan", "simulate " + kPlanarTask + keep, {}, "--plan"});
  rows.push_back(
      {"simulate_offset_too_short", simulate + " --offset '1 2'" + keep, {}, "--offset"});
  rows.push_back({"simulate_offset_inf",
                  simulate + " --offset 'inf 0 0'" + keep,
                  {},
                  "--offset: 'inf': not a finite number"});
  rows.push_back(
      {"simulate_offset_absurd", simulate + " --offset '1e30 m, 0, 0'" + keep, {}, "--offset"});
  rows.push_back({"simulate_engine_unknown",
                  simulate + " --engine nonesuch" + keep,
                  {},
                  "--engine: 'nonesuch'"});
  rows.push_back({"simulate_clearance_negative",
                  simulate + " --clearance -1mm" + keep,
                  {},
                  "--clearance: '-1mm' must be a positive length"});
  rows.push_back({"simulate_clearance_absurd",
                  simulate + " --clearance 1e30m" + keep,
                  {},
                  "--clearance: '1e30m' exceeds 10 m"});
  rows.push_back({"simulate_clearance_for_another_plan",
                  simulate + " --clearance 0.5mm" + keep,
                  {},
                  "the plan was made for another task"});
  rows.push_back(
      {"plan_clearance_nan", plan + " --clearance nan" + keep, {}, "--clearance: 'nan'"});
  rows.push_back({"plan_clearance_wrong_unit",
                  plan + " --clearance '0.5 N'" + keep,
                  {},
                  "--clearance: '0.5 N'"});
  rows.push_back({"plan_clearance_of_stacking",
                  "plan data/tasks/stacking.yaml --clearance 1mm" + keep,
                  {},
                  "stacking task, which has no hole clearance"});
  rows.push_back(
      {"simulate_mu_negative", simulate + " --mu -1" + keep, {}, "--mu: '-1' must be >= 0"});
  rows.push_back({"simulate_mu_nan", simulate + " --mu .nan" + keep, {}, "--mu: '.nan'"});
  rows.push_back({"simulate_estimate_mass_zero",
                  simulate + " --estimate-mass 0" + keep,
                  {},
                  "--estimate-mass: '0' must be a factor in (0, 10]"});
  rows.push_back({"simulate_estimate_com_far",
                  simulate + " --estimate-com '2 m 0 0'" + keep,
                  {},
                  "--estimate-com: '2 m 0 0' must be within 1 m"});
  rows.push_back({"simulate_seed_not_a_number", simulate + " --seed x" + keep, {}, "--seed"});

  // verify: conflicting and out-of-range options, checkpoints, shards, the zone map.
  const std::string verify = "verify " + kPlanarTask;
  rows.push_back({"verify_plan_and_strategy",
                  verify + " --plan " + kPlan.substr(1) + " --strategy spiral_search" + keep,
                  {},
                  "--strategy: give --plan or --strategy, not both"});
  rows.push_back({"verify_resume_without_checkpoint",
                  verify + " --trials 2 --resume",
                  {},
                  "--resume: needs --checkpoint FILE or -o FILE"});
  rows.push_back({"verify_resume_corrupt_checkpoint",
                  verify + " --trials 2 --resume -o '{d}/keep.out'",
                  {{"keep.out.checkpoint", kBinary}},
                  "keep.out.checkpoint"});
  rows.push_back({"verify_resume_other_campaign",
                  verify + " --trials 4 --seed 9 --resume -o '{d}/keep.out'",
                  {{"keep.out.checkpoint", "#shard1"}},
                  "cannot resume this campaign"});
  rows.push_back({"verify_shard_index_above_count",
                  verify + " --trials 4 --shard 3/2" + keep,
                  {},
                  "--shard: '3/2' must have 1 <= K <= N"});
  rows.push_back({"verify_shard_zero",
                  verify + " --trials 4 --shard 0/2" + keep,
                  {},
                  "--shard: '0/2' must have 1 <= K <= N"});
  rows.push_back({"verify_shard_malformed",
                  verify + " --trials 4 --shard half" + keep,
                  {},
                  "--shard: 'half' must be K/N"});
  rows.push_back({"verify_more_shards_than_trials",
                  verify + " --trials 2 --shard 1/3" + keep,
                  {},
                  "more shards than the 2 trials"});
  rows.push_back({"verify_trials_zero",
                  verify + " --trials 0" + keep,
                  {},
                  "--trials: 0 must be between 1 and"});
  rows.push_back({"verify_trials_absurd", verify + " --trials 1e30" + keep, {}, "--trials"});
  rows.push_back({"verify_threads_negative",
                  verify + " --trials 2 --threads -1" + keep,
                  {},
                  "--threads: -1 must be between 0"});
  rows.push_back({"verify_checkpoint_every_zero",
                  verify + " --trials 2 --checkpoint-every 0" + keep,
                  {},
                  "--checkpoint-every: must be a positive number of seconds"});
  rows.push_back({"verify_checkpoint_every_nan",
                  verify + " --trials 2 --checkpoint-every nan" + keep,
                  {},
                  "--checkpoint-every"});
  rows.push_back({"verify_mass_error_too_large",
                  verify + " --trials 2 --mass-error 1.5" + keep,
                  {},
                  "mass error"});
  rows.push_back({"verify_mass_error_nan",
                  verify + " --trials 2 --mass-error nan" + keep,
                  {},
                  "--mass-error"});
  rows.push_back({"verify_com_error_wrong_unit",
                  verify + " --trials 2 --com-error '1 kg'" + keep,
                  {},
                  "--com-error: '1 kg'"});
  rows.push_back({"verify_com_error_absurd",
                  verify + " --trials 2 --com-error 1e30m" + keep,
                  {},
                  "--com-error"});
  rows.push_back({"verify_unknown_strategy",
                  verify + " --trials 2 --strategy nonesuch" + keep,
                  {},
                  "--strategy: 'nonesuch' is not a strategy"});
  rows.push_back({"verify_grid_without_zone_map", verify + " --grid 4" + keep, {}, "--zone-map"});
  rows.push_back(
      {"verify_zone_map_with_trials", verify + " --zone-map --trials 5" + keep, {}, "--trials"});
  rows.push_back({"verify_zone_map_with_shard",
                  verify + " --zone-map --shard 1/2" + keep,
                  {},
                  "--zone-map: cannot be combined with --shard"});
  rows.push_back({"verify_zone_map_with_resume",
                  verify + " --zone-map --resume" + keep,
                  {},
                  "--zone-map: cannot be combined with --resume"});
  rows.push_back({"verify_zone_map_grid_too_large",
                  verify + " --zone-map --grid 1000" + keep,
                  {},
                  "--grid: 1000 must be between 2 and 64"});
  rows.push_back({"verify_zone_map_spatial_task",
                  "verify data/tasks/cylinder_peg_in_hole.yaml --zone-map" + keep,
                  {},
                  "planar peg_in_hole tasks"});
  rows.push_back({"verify_zone_map_theta_unc_nan",
                  verify + " --zone-map --grid 2 --theta-unc nan" + keep,
                  {},
                  "--theta-unc: 'nan'"});

  // merge: the shard reports of one campaign, and nothing else.
  AddFileRows(rows, "merge", "merge", "a.json", " '{d}/b.json'" + keep, "#shard1",
              "finemotion.verify/1", "finemotion.verify/2",
              "format: 'finemotion.verify/2' must be finemotion.verify/1", {{"b.json", "#shard2"}});
  rows.push_back({"merge_no_reports", "merge" + keep, {}, "REPORT"});
  rows.push_back(
      {"merge_gap", "merge '{d}/a.json'" + keep, {{"a.json", "#shard1"}}, "in no report"});
  rows.push_back({"merge_overlap",
                  "merge '{d}/a.json' '{d}/b.json' '{d}/a2.json'" + keep,
                  {{"a.json", "#shard1"}, {"b.json", "#shard2"}, {"a2.json", "#shard1"}},
                  "a2.json"});
  rows.push_back({"merge_not_a_report",
                  "merge '{d}/a.json' '{d}/b.json'" + keep,
                  {{"a.json", kPlan}, {"b.json", "#shard2"}},
                  "a.json"});
  rows.push_back(
      {"merge_seed_not_whole",
       "merge '{d}/a.json' '{d}/b.json'" + keep,
       {{"a.json", "#shard1", {{"\"seed\": 1,", "\"seed\": 1e30,"}}}, {"b.json", "#shard2"}},
       "a.json: seed: must be a whole number"});
  rows.push_back(
      {"merge_number_overflow",
       "merge '{d}/a.json' '{d}/b.json'" + keep,
       {{"a.json", "#shard1", {{"\"seed\": 1,", "\"seed\": 1e400,"}}}, {"b.json", "#shard2"}},
       "a.json: is not JSON"});
  rows.push_back({"merge_malformed_json",
                  "merge '{d}/a.json' '{d}/b.json'" + keep,
                  {{"a.json", "{\"format\": "}, {"b.json", "#shard2"}},
                  "a.json"});

  // export-mjcf.
  AddFileRows(rows, "export_mjcf", "export-mjcf", "task.yaml", keep, kTask, "finemotion: 1",
              "finemotion: 2", "finemotion: 2 is not a supported task format version");
  const std::string export_mjcf = "export-mjcf " + kPlanarTask;
  rows.push_back({"export_mjcf_offset_nan",
                  export_mjcf + " --offset '0 nan 0'" + keep,
                  {},
                  "--offset: 'nan': not a finite number"});
  rows.push_back({"export_mjcf_offset_3d_in_2d",
                  export_mjcf + " --offset '0 0 0 0 0 0'" + keep,
                  {},
                  "--offset: '0 0 0 0 0 0': a 2D pose is x y theta (3 values), got 6"});
  rows.push_back({"export_mjcf_offset_absurd",
                  export_mjcf + " --offset '1e30 m, 0, 0'" + keep,
                  {},
                  "--offset: '1e30 m': beyond 10 m"});
  rows.push_back({"export_mjcf_mu_negative",
                  export_mjcf + " --mu -0.2" + keep,
                  {},
                  "--mu: '-0.2' must be >= 0"});
  rows.push_back({"export_mjcf_mu_absurd",
                  export_mjcf + " --mu 1e30" + keep,
                  {},
                  "--mu: '1e30' exceeds 10, beyond any Coulomb coefficient"});
  rows.push_back({"export_mjcf_mu_with_unit", export_mjcf + " --mu '0.3 N'" + keep, {}, "--mu"});
  rows.push_back({"export_mjcf_ring_too_few",
                  export_mjcf + " --ring 4" + keep,
                  {},
                  "--ring: 4 must be between 8 and 1024 boxes"});
  rows.push_back({"export_mjcf_ring_not_a_number", export_mjcf + " --ring x" + keep, {}, "--ring"});
  rows.push_back({"export_mjcf_output_folder_missing",
                  export_mjcf + " -o '{d}/no/such/folder/scene.xml'",
                  {},
                  "no/such/folder"});
  rows.push_back({"export_mjcf_unknown_option", export_mjcf + " --bogus" + keep, {}, "--bogus"});
  rows.push_back({"export_mjcf_robot_of_a_free_task",
                  export_mjcf + " --robot" + keep,
                  {},
                  "--robot: the task's robot is free"});

  // A task held by an arm: the zone map is the free object's.
  const std::string arm_task = "data/tasks/arm7_peg_in_hole.yaml";
  rows.push_back({"verify_zone_map_of_an_arm_task",
                  "verify " + arm_task + " --zone-map" + keep,
                  {},
                  "--zone-map: measures the zones of the free object"});

  // schema.
  rows.push_back({"schema_no_name", "schema" + keep, {}, "NAME: missing; choose plan, task"});
  rows.push_back({"schema_unknown_name",
                  "schema report" + keep,
                  {},
                  "NAME: unknown schema 'report'; choose plan, task"});
  rows.push_back({"schema_output_folder_missing",
                  "schema plan -o '{d}/no/such/folder/s.json'",
                  {},
                  "no/such/folder"});
  rows.push_back({"schema_extra_argument", "schema plan task" + keep, {}, "task"});

  // robot: built-in names, DH robot files and URDF files, and the state options.
  AddFileRows(rows, "robot_urdf", "robot", "arm.urdf", " --q '0 0'", kUrdf,
              "<robot name=", "<robt name=", "not a valid URDF");
  AddFileRows(rows, "robot_dh", "robot", "arm.yaml", " --q '0 0 0'", kDhRobot,
              "finemotion_robot: 1", "finemotion_robot: 2",
              "finemotion_robot: 2 is not a supported robot format version");
  const auto urdf_row = [&](const std::string& name,
                            std::vector<std::pair<std::string, std::string>> edits,
                            const std::string& expect) {
    rows.push_back(
        {name, "robot '{d}/arm.urdf' --q '0 0'", {{"arm.urdf", kUrdf, std::move(edits)}}, expect});
  };
  urdf_row("robot_urdf_floating_joint", {{"type=\"continuous\"", "type=\"floating\""}},
           "joint 'elbow': type floating is not supported");
  urdf_row(
      "robot_urdf_no_inertial",
      {{"<inertial>\n      <origin xyz=\"0.8 0 0\" rpy=\"0 0 0\"/>\n      <mass value=\"1.5\"/>\n"
        "      <inertia ixx=\"0.02\" ixy=\"0\" ixz=\"0\" iyy=\"0.02\" iyz=\"0\" izz=\"0.02\"/>\n"
        "    </inertial>",
        ""}},
      "link 'forearm': no <inertial>");
  urdf_row("robot_urdf_zero_axis",
           {{"<axis xyz=\"0 0 1\"/>\n    <limit", "<axis xyz=\"0 0 0\"/>\n    <limit"}},
           "joint 'shoulder': <axis> must be a non-zero vector");
  urdf_row("robot_urdf_negative_mass", {{"<mass value=\"2\"/>", "<mass value=\"-2\"/>"}},
           "negative");
  urdf_row("robot_urdf_nan_mass", {{"<mass value=\"2\"/>", "<mass value=\"nan\"/>"}},
           "mass [nan] is not a float");
  urdf_row("robot_urdf_absurd_mass", {{"<mass value=\"2\"/>", "<mass value=\"1e300\"/>"}},
           "arm.urdf");
  urdf_row("robot_urdf_missing_link", {{"<child link=\"forearm\"/>", "<child link=\"forarm\"/>"}},
           "not a valid URDF");
  const auto dh_row = [&](const std::string& name,
                          std::vector<std::pair<std::string, std::string>> edits,
                          const std::string& expect) {
    rows.push_back({name,
                    "robot '{d}/arm.yaml' --q '0 0 0'",
                    {{"arm.yaml", kDhRobot, std::move(edits)}},
                    expect});
  };
  dh_row("robot_dh_unknown_key", {{"convention:", "conventoin:"}},
         "conventoin: unknown key; did you mean 'convention'?");
  dh_row("robot_dh_negative_mass", {{"mass: 2 kg", "mass: -2 kg"}},
         "links[0].mass: -2 kg must not be negative");
  dh_row("robot_dh_mass_nan", {{"mass: 2 kg", "mass: .nan"}}, "not a finite number");
  dh_row("robot_dh_absurd_length", {{"a: 0.4 m", "a: 1e300 m"}}, "an offset beyond 10 m");
  dh_row("robot_dh_absurd_mass", {{"mass: 2 kg", "mass: 1e30 kg"}}, "a mass beyond 10000 kg");
  dh_row("robot_dh_absurd_gravity",
         {{"convention: standard\n", "convention: standard\ngravity: [0, 0, 1e308]\n"}},
         "gravity: beyond 1000 m/s^2");
  rows.push_back(
      {"robot_unknown_model", "robot nonesuch --q 0", {}, "nonesuch: neither a built-in robot"});
  rows.push_back({"robot_no_q", "robot arm7", {}, "--q"});
  rows.push_back(
      {"robot_q_count", "robot arm7 --q '0 0 0'", {}, "--q: '0 0 0': 3 values; expects 7"});
  rows.push_back({"robot_q_nan",
                  "robot arm7 --q '0 0 0 0 0 0 nan'",
                  {},
                  "--q: '0 0 0 0 0 0 nan': value 7: not a finite number"});
  rows.push_back({"robot_q_wrong_unit",
                  "robot arm7 --q '0 0 0 0 0 0 1 mm'",
                  {},
                  "--q: '0 0 0 0 0 0 1 mm': value 7"});
  rows.push_back({"robot_q_absurd",
                  "robot '{d}/slide.yaml' --q '1e30 m, 0'",
                  {{"slide.yaml",
                    "finemotion_robot: 1\nname: slide\nconvention: standard\nlinks:\n"
                    "  - {name: l1, joint: prismatic, mass: 1}\n"
                    "  - {name: l2, joint: revolute, a: 1, mass: 1}\n"}},
                  "--q: '1e30 m, 0': value 1 exceeds 10 m"});
  rows.push_back({"robot_qd_overflow",
                  "robot arm7 --q '0 0 0 0 0 0 0' --qd '1e300 1e300 0 0 0 0 0'",
                  {},
                  "overflow"});
  rows.push_back({"robot_unknown_link",
                  "robot arm7 --q '0 0 0 0 0 0 0' --link hand",
                  {},
                  "--link: no link 'hand'"});
  rows.push_back({"robot_gravity_inf",
                  "robot arm7 --q '0 0 0 0 0 0 0' --gravity '0 0 -inf'",
                  {},
                  "--gravity"});
  rows.push_back({"robot_gravity_absurd",
                  "robot arm7 --q '0 0 0 0 0 0 0' --gravity '0 0 1e300'",
                  {},
                  "--gravity"});
  rows.push_back(
      {"robot_point_absurd", "robot arm7 --q '0 0 0 0 0 0 0' --point '1e300 0 0'", {}, "--point"});
  rows.push_back(
      {"robot_quaternion_not_unit", "robot free --q '0 0 0 2 0 0 0'", {}, "unit quaternion"});

  // No subcommand, an unknown one.
  rows.push_back({"no_subcommand", "", {}, "subcommand"});
  rows.push_back({"unknown_subcommand",
                  "frobnicate",
                  {},
                  "'frobnicate' is not a command; choose zones contact robot"});
  return rows;
}

// ---------------------------------------------------------------------------------------
// The run.

// The two halves of a two-trial campaign on the planar task, made once (the merge and
// --resume rows read them).
const std::pair<std::string, std::string>& ShardReports() {
  static const std::pair<std::string, std::string> reports = [] {
    const fs::path dir =
        fs::temp_directory_path() / ("fm_bad_input_matrix_shards_" + std::to_string(::getpid()));
    fs::create_directories(dir);
    std::pair<std::string, std::string> texts;
    for (int k = 1; k <= 2; ++k) {
      const fs::path out = dir / ("shard" + std::to_string(k) + ".json");
      const std::string command = "cd '" FINEMOTION_SOURCE_DIR "' && '" FINEMOTION_BIN
                                  "' verify data/tasks/planar_peg_in_hole.yaml --trials 2 "
                                  "--shard " +
                                  std::to_string(k) + "/2 -o '" + out.string() + "' > /dev/null";
      EXPECT_EQ(std::system(command.c_str()), 0) << command;
      (k == 1 ? texts.first : texts.second) = ReadFile(out);
    }
    fs::remove_all(dir);
    return texts;
  }();
  return reports;
}

std::string Replace(std::string text, const std::string& from, const std::string& to) {
  for (std::size_t at = 0; (at = text.find(from, at)) != std::string::npos; at += to.size()) {
    text.replace(at, from.size(), to);
  }
  return text;
}

std::set<std::string> FilesIn(const fs::path& dir) {
  std::set<std::string> names;
  for (const auto& entry : fs::recursive_directory_iterator(dir)) {
    names.insert(fs::relative(entry.path(), dir).string());
  }
  return names;
}

class BadInputMatrix : public CliTest, public ::testing::WithParamInterface<Row> {
 protected:
  // A folder of the row's own: the parameterised test's name holds a '/'.
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("fm_bad_input_" + GetParam().name + "_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override {
    // A chmod 000 file must be readable again to be removed by a user who is not root.
    for (const auto& entry : fs::recursive_directory_iterator(dir_)) {
      fs::permissions(entry.path(), fs::perms::owner_all, fs::perm_options::add);
    }
    CliTest::TearDown();
  }

  // The text of an input file: literal, from the source tree, or a shard report; edited.
  std::string TextOf(const InputFile& file) {
    std::string text = file.text;
    if (text.starts_with("@")) {
      text = ReadFile(fs::path(FINEMOTION_SOURCE_DIR) / text.substr(1));
      EXPECT_FALSE(text.empty()) << file.text;
    } else if (text == "#shard1") {
      text = ShardReports().first;
    } else if (text == "#shard2") {
      text = ShardReports().second;
    }
    for (const auto& [from, to] : file.edits) {
      EXPECT_NE(text.find(from), std::string::npos)
          << "the edit of " << file.name << " finds no '" << from << "'";
      text = Replace(text, from, to);
    }
    return text;
  }
};

constexpr const char kKept[] = "kept: an output that existed before the run\n";
constexpr const char kKeptSvg[] = "<svg>kept</svg>\n";

TEST_P(BadInputMatrix, ExitsTwoWithOneLineAndWritesNothing) {
  const Row& row = GetParam();
  for (const InputFile& file : row.files) {
    const fs::path path = dir_ / file.name;
    if (file.kind == FileKind::kDirectory) {
      fs::create_directories(path);
      continue;
    }
    std::ofstream(path, std::ios::binary) << TextOf(file);
    if (file.kind == FileKind::kUnreadable) {
      fs::permissions(path, fs::perms::none);
      // Root reads any file whatever its mode (CI runs as root): there the row cannot show
      // anything, and its directory twin covers a path that cannot be read.
      if (std::FILE* probe = std::fopen(path.c_str(), "rb")) {
        std::fclose(probe);
        GTEST_SKIP() << "chmod 000 does not stop this user (root) from reading " << file.name;
      }
    }
  }
  std::ofstream(dir_ / "keep.out", std::ios::binary) << kKept;
  std::ofstream(dir_ / "keep.svg", std::ios::binary) << kKeptSvg;
  const std::set<std::string> before = FilesIn(dir_);

  const CliResult r = Run(Replace(row.args, "{d}", dir_.string()));

  EXPECT_EQ(r.exit_code, 2) << row.args << "\nstderr: " << r.err << "\nstdout: " << r.out;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << "one line: " << r.err;
  EXPECT_THAT(r.err, StartsWith("finemotion: error: "));
  EXPECT_THAT(r.err, HasSubstr(row.expect));
  EXPECT_THAT(r.err, ::testing::Not(HasSubstr("internal error")));
  EXPECT_TRUE(r.out.empty()) << "stdout: " << r.out;
  EXPECT_EQ(ReadFile(dir_ / "keep.out"), kKept);
  EXPECT_EQ(ReadFile(dir_ / "keep.svg"), kKeptSvg);
  EXPECT_FALSE(fs::exists(dir_ / "new.out"));
  // No temporary, checkpoint or partial file: what was there, plus the captured streams.
  std::set<std::string> after = FilesIn(dir_);
  after.erase("stdout.txt");
  after.erase("stderr.txt");
  EXPECT_EQ(after, before);
}

INSTANTIATE_TEST_SUITE_P(Rows, BadInputMatrix, ::testing::ValuesIn(Rows()),
                         [](const auto& info) { return info.param.name; });

// The matrix covers every subcommand.
TEST(BadInputMatrixCoverage, EverySubcommandHasRows) {
  std::set<std::string> commands;
  for (const Row& row : Rows()) commands.insert(row.args.substr(0, row.args.find(' ')));
  for (const char* command : {"zones", "contact", "plan", "simulate", "verify", "merge",
                              "export-mjcf", "schema", "robot"}) {
    EXPECT_TRUE(commands.count(command)) << command;
  }
}

}  // namespace
}  // namespace finemotion::test_support
