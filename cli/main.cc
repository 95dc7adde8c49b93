// The finemotion command. This is the only file that includes CLI11 (slow to compile); each
// subcommand's logic lives in its own *_command.cc and is called with plain option structs.
// Errors are mapped to exit codes here, in one place (cli/exit_codes.h).

#include <CLI/CLI.hpp>
#include <algorithm>
#include <exception>
#include <iostream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "cli/contact_command.h"
#include "cli/exit_codes.h"
#include "cli/export_mjcf_command.h"
#include "cli/mpi_ranks.h"
#include "cli/plan_command.h"
#include "cli/robot_command.h"
#include "cli/schema_command.h"
#include "cli/simulate_command.h"
#include "cli/verify_command.h"
#include "cli/zones_command.h"
#include "io/atomic_file.h"
#include "io/input_error.h"

namespace {

using namespace finemotion;

constexpr const char* kZonesFooter = R"(
What it reports (docs/entry-zones.md explains every number and its source):
  entry angle theta_e = acos(r/R), radial clearance c_r and ratio c, friction degraded by
  the orientation uncertainty (mu', eq. 22, and the exact tan(phi - theta_u)), the direct
  window, the one-point window and zone (reconstructed, PHYSICS.md section 6), and the
  class of the task's position uncertainty: direct, one_point, two_point or search.
  Whitney's two-point geometry, wedging and jamming diagram are given as cross-checks.

Examples:
  finemotion zones data/tasks/planar_peg_in_hole.yaml
  finemotion zones data/tasks/cylinder_peg_in_hole.yaml --json -o zones.json
  finemotion zones T.yaml --svg zones.svg --csv cells.csv --theta-unc "0, 0.5 deg, 1 deg"

Values with units: plain numbers are SI (m, rad); strings may carry a unit, e.g.
  "20 um", "0.05 mm", "0.5 deg". Output files are written atomically: on any error no file
  is created or changed.
Exit codes: 0 done; 2 bad input or usage (one line says why); 3 internal error.)";

CLI::App* AddZones(CLI::App& app, cli::ZonesOptions& options) {
  CLI::App* zones = app.add_subcommand(
      "zones",
      "Entry zones of a peg-in-hole task: can it work, and with which strategy? Reads the "
      "task file and prints the entry analysis (text, or JSON with --json) and a zone map "
      "over (radial clearance, position uncertainty) for several orientation uncertainties.");
  zones->add_option("TASK", options.task_path, "task file (YAML, finemotion: 1)")
      ->required()
      ->type_name("TASK.yaml");
  zones->add_flag("--json", options.json, "print one JSON object (finemotion.zones/1)");
  zones
      ->add_option("-o,--output", options.output_path, "write the report to FILE instead of stdout")
      ->type_name("FILE");
  zones
      ->add_option("--csv", options.csv_path,
                   "write the map's cells to FILE: theta_unc_rad, clearance_m, "
                   "position_uncertainty_m, class")
      ->type_name("FILE");
  zones
      ->add_option("--svg", options.svg_path,
                   "draw the map to FILE (SVG): the classes at the task's theta_u, one "
                   "boundary per theta_u, the task marked")
      ->type_name("FILE");
  zones
      ->add_option("--theta-unc", options.theta_unc,
                   "orientation uncertainties of the map, comma-separated angles "
                   "(default: 0, 0.5 deg, 1 deg, 2 deg and the task's)")
      ->type_name("LIST");
  zones->add_option("--grid", options.grid, "map cells per axis")
      ->check(CLI::Range(2, 4096))
      ->capture_default_str();
  zones
      ->add_option("--depth", options.depth,
                   "depth of the Whitney two-point and jamming checks (default: the hole "
                   "depth)")
      ->type_name("LENGTH");
  zones
      ->add_option("--max-clearance", options.max_clearance,
                   "right end of the clearance axis (default: 3 c_r)")
      ->type_name("LENGTH");
  zones
      ->add_option("--max-uncertainty", options.max_uncertainty,
                   "top of the position-uncertainty axis (default: above the task's and "
                   "the one-point zones)")
      ->type_name("LENGTH");
  zones->footer(kZonesFooter);
  return zones;
}

constexpr const char* kContactFooter = R"(
Frames (docs/notation.md): the hole frame H has its origin at the centre of the mouth, its
axis (y in 2D, z in 3D) pointing out of the hole; the peg frame P has its origin at the
centre of the peg's bottom face, its axis along the peg away from the tip. A planar pose is
"x y theta" (theta counter-clockwise from H to P); a 3D pose is "x y z roll pitch yaw"
with R = Rz(yaw) Ry(pitch) Rx(roll). Values may carry units; plain numbers are SI.

What it reports (docs/contact.md): every contact within the margin (point on the hole
part, normal from the hole part into the peg, gap, the features that meet), the contact
state, and the ccw and cw rotation zones: where the reference point O must be for every
reaction in the friction cones to turn the peg that way (planar: polygons; 3D: polyhedra
for moments about --axis). The figure (--svg) is the plane of the task, or in 3D a section
through the hole axis across the moment axis.

Examples:
  finemotion contact data/tasks/planar_peg_in_hole.yaml --pose "0.0054 mm, -20 mm, 0.06 deg"
  finemotion contact data/tasks/planar_peg_in_hole.yaml --pose "0 -30mm 0" --json
  finemotion contact T.yaml --pose "0.01 mm -5 mm 1 deg" --margin 1um --svg contact.svg
  finemotion contact data/tasks/cylinder_peg_in_hole.yaml --pose "0.02mm 0 -11mm 0 -0.2deg 0" --json
  finemotion contact data/tasks/stacking.yaml --pose "0 0 0 0 1deg 0"
Exit codes: 0 done; 2 bad input or usage (one line says why); 3 internal error.)";

CLI::App* AddContact(CLI::App& app, cli::ContactOptions& options) {
  CLI::App* contact = app.add_subcommand(
      "contact",
      "Contacts at one pose of the peg: points, normals, gaps, features, the contact state, "
      "friction cones and the cw/ccw rotation zones of the paper's Fig. 4 (3D: volumes).");
  contact->add_option("TASK", options.task_path, "task file (YAML, finemotion: 1)")
      ->required()
      ->type_name("TASK.yaml");
  contact
      ->add_option("--pose", options.pose,
                   "pose of the peg in the hole frame: \"x y theta\" (2D) or \"x y z roll "
                   "pitch yaw\" (3D)")
      ->required()
      ->type_name("POSE");
  contact
      ->add_option("--margin", options.margin,
                   "report contacts with a gap below this length (default 1 nm)")
      ->type_name("LENGTH");
  contact
      ->add_option("--applied-force", options.applied_force,
                   "force the robot applies, \"fx fy\" in N (planar): adds the "
                   "less conservative force-balance zones")
      ->type_name("FORCE");
  contact
      ->add_option("--axis", options.axis,
                   "moment axis of the 3D zones, \"ax ay az\" in the hole frame (default: "
                   "the axis that undoes the peg's tilt)")
      ->type_name("AXIS");
  contact->add_flag("--json", options.json, "print one JSON object (finemotion.contact/1)");
  contact
      ->add_option("-o,--output", options.output_path, "write the report to FILE instead of stdout")
      ->type_name("FILE");
  contact
      ->add_option("--svg", options.svg_path,
                   "draw hole, peg, contacts, cones and zones to FILE (3D: a section through the "
                   "hole axis)")
      ->type_name("FILE");
  contact->footer(kContactFooter);
  return contact;
}

constexpr const char* kRobotFooter = R"(
Frames (docs/control.md): W is the robot's base. The Jacobian J0 maps joint rates to the
velocity (v, w) of the point, given in the link's frame, expressed in W: rows vx vy vz, then
wx wy wz. b is the Coriolis and centrifugal part only; g the gravity part:
A(q) qdd + b(q, qd) + g(q) = torques. Lambda = (J0 A^-1 J0^T)^-1 over the task space (6 rows,
or vx vy wz for planar models); where J0 is singular it is reported as such, never as NaN.

Models: free (free rigid body, q = x y z qw qx qy qz), free2d (q = x y theta), planar3r,
puma560, arm7, a DH robot file (*.yaml) or a URDF (*.urdf).

Examples:
  finemotion robot puma560 --q "0 45deg -90deg 0 30deg 0"
  finemotion robot arm7 --q "0 -0.3 0 -2 0 1.7 0.8" --qd "0.1 0 0 0 0 0 0" --json
  finemotion robot data/robots/two_link_planar.urdf --q "30 deg, 60 deg" --link tip
Exit codes: 0 done; 2 bad input or usage (one line says why); 3 internal error.)";

CLI::App* AddRobot(CLI::App& app, cli::RobotOptions& options) {
  CLI::App* robot = app.add_subcommand(
      "robot",
      "Check a robot model: mass matrix A(q), Coriolis/centrifugal b(q, qd), gravity g(q), "
      "the basic Jacobian at a point of a link and the task-space inertia Lambda.");
  robot->add_option("MODEL", options.model, "built-in robot name, DH robot file or URDF")
      ->required()
      ->type_name("MODEL_OR_URDF");
  robot->add_option("--q", options.q, "configuration, one value per coordinate (units allowed)")
      ->required()
      ->type_name("\"q1 ...\"");
  robot->add_option("--qd", options.qd, "joint rates in rad/s or m/s (default 0)")
      ->type_name("\"qd1 ...\"");
  robot->add_option("--link", options.link, "link of the Jacobian (default: the last link)")
      ->type_name("NAME");
  robot->add_option("--point", options.point, "point in the link frame (default: its origin)")
      ->type_name("\"x y z\"");
  robot->add_option("--gravity", options.gravity, "gravity vector in m/s^2 (default: the model's)")
      ->type_name("\"gx gy gz\"");
  robot->add_flag("--json", options.json, "print one JSON object (finemotion.robot/1)");
  robot->footer(kRobotFooter);
  return robot;
}

constexpr const char* kSimulateFooter = R"(
One rollout (docs/simulator.md): the plan's phases run by the plan executor and the hybrid
controller at the plan's rate (1 kHz by default) on the free-object plant of the native
simulator (velocity-level time stepping, exact Coulomb friction as an LCP, exact contact
geometry). The true hole is displaced from the nominal one by --offset, which the plan does
not know; the wrist sensor reads the contact wrench. The run ends when a guard says success
or failure or a limit of the plan trips; a success guard is then checked against the truth
(depth below the true mouth and tilt; for stacking, flush and sliding).

Outcome keys (--json, finemotion.simulate/1): outcome (success | failure), reason (null or
missed, jammed, wedged, slipped, force_limit, timeout, unstable), time_s, max_force_n,
phases (names in the order visited), final.depth_m, final.tilt_rad, final.sliding_m.
The trace (--trace) has one row per control step: time, pose, twist, O, the commanded,
contact and sensed wrenches at O, phase and contact state.

Examples:
  finemotion simulate data/tasks/planar_peg_in_hole.yaml --plan data/plans/planar_one_point.json
  finemotion simulate data/tasks/planar_peg_in_hole.yaml --plan data/plans/planar_one_point.json \
      --offset "0.1 mm, 0, 0" --json --svg run.svg --trace run.csv
  finemotion simulate data/tasks/stacking.yaml --plan data/plans/stacking.json
  finemotion simulate data/tasks/planar_peg_in_hole.yaml --clearance 0.5mm --plan loose.json \
      --engine mujoco
Exit codes: 0 the rollout succeeded; 1 it failed (the reason is printed); 2 bad input or usage
(one line says why, nothing runs); 3 internal error.)";

CLI::App* AddSimulate(CLI::App& app, cli::SimulateOptions& options) {
  CLI::App* simulate = app.add_subcommand(
      "simulate",
      "Run a plan once in the native contact simulator, in a world whose true hole is "
      "displaced from the nominal one, and report how it ended.");
  simulate->add_option("TASK", options.task_path, "task file (YAML, finemotion: 1)")
      ->required()
      ->type_name("TASK.yaml");
  simulate->add_option("--plan", options.plan_path, "plan file (JSON, finemotion.plan/1)")
      ->required()
      ->type_name("PLAN.json");
  simulate
      ->add_option("--offset", options.offset,
                   "true hole pose in the nominal one: \"dx dy dtheta\" (2D) or \"dx dy dz "
                   "droll dpitch dyaw\" (3D), units allowed (default 0)")
      ->type_name("POSE");
  simulate
      ->add_option("--clearance", options.clearance,
                   "replace the hole's radial clearance: hole.radius = peg.radius + LENGTH, "
                   "as a trial of 'verify --engine both --clearances' runs (the plan must be "
                   "made for it: plan --clearance)")
      ->type_name("LENGTH");
  simulate->add_option("--seed", options.seed, "seed of the sensor noise")->capture_default_str();
  simulate
      ->add_option("--mu", options.mu,
                   "friction coefficient of this world (default: the middle of the task's range)")
      ->type_name("MU");
  simulate
      ->add_option("--estimate-mass", options.estimate_mass,
                   "the controller's peg mass (and inertia) as a factor of the true one, as a "
                   "verify trial samples it (default 1: the exact model)")
      ->type_name("FACTOR");
  simulate
      ->add_option("--estimate-com", options.estimate_com,
                   "the controller's error in the peg's centre of mass, \"x y z\" in the peg "
                   "frame, units allowed (default 0)")
      ->type_name("XYZ");
  simulate
      ->add_option("--engine", options.engine,
                   "physics engine: native (rigid contact, exact Coulomb friction) or mujoco "
                   "(MuJoCo 2.2.2's soft contact on the scene export-mjcf writes)")
      ->capture_default_str()
      ->type_name("native|mujoco");
  simulate->add_option("--trace", options.trace_path, "write the trace to FILE (CSV)")
      ->type_name("FILE.csv");
  simulate
      ->add_option("--svg", options.svg_path,
                   "draw the peg over the true hole and the contact wrench over time (SVG)")
      ->type_name("FILE");
  simulate->add_flag("--json", options.json, "print one JSON object (finemotion.simulate/1)");
  simulate
      ->add_option("-o,--output", options.output_path, "write the report to FILE instead of stdout")
      ->type_name("FILE");
  simulate->footer(kSimulateFooter);
  return simulate;
}

constexpr const char* kPlanFooter = R"(
What it does: reads the task, picks a strategy (auto: the least demanding one the entry
analysis allows whose certificate holds, falling back to a search unless --no-search), and
prints a report: the strategy, a summary, the phases (reference point O, selections sigma_f
and sigma_tau over x y z with 1 = position control, set-points, the guards that end each
phase) and the certificate (what is guaranteed, the worst case, the nominal choice's figure
for comparison, how it was checked). docs/planning.md explains each strategy.
Every plan is made for the peg as a free object; for a task held by an arm (robot: arm7)
the report warns how much heavier the arm makes the peg (JSON: warnings).

Examples:
  finemotion plan data/tasks/planar_peg_in_hole.yaml -o plan.json
  finemotion simulate data/tasks/planar_peg_in_hole.yaml --plan plan.json
  finemotion plan data/tasks/planar_two_point.yaml --strategy two_point --json
  finemotion plan data/tasks/cylinder_peg_in_hole.yaml --strategy passive_compliance -o rcc.json
  finemotion plan data/tasks/planar_peg_in_hole.yaml --clearance 0.5mm -o loose.json

Output files are written atomically: on any error no file is created or changed.
Exit codes: 0 planned; 1 infeasible (the reason is printed); 2 bad input or usage (one line
says why, e.g. a strategy that does not apply to the task); 3 internal error.)";

CLI::App* AddPlan(CLI::App& app, cli::PlanOptions& options) {
  CLI::App* plan = app.add_subcommand(
      "plan",
      "Plan a force strategy for a task: the phases, reference points, frames, selections, "
      "set-points and stop conditions, robust to the task's uncertainty, with the certificate "
      "that says how robust. Writes the plan (finemotion.plan/1) with -o.");
  plan->add_option("TASK", options.task_path, "task file (YAML, finemotion: 1)")
      ->required()
      ->type_name("TASK.yaml");
  plan->add_option("-o,--output", options.output_path, "write the plan file (JSON) to FILE")
      ->type_name("FILE");
  plan->add_option("--strategy", options.strategy, "strategy:\n" + cli::StrategyHelp())
      ->capture_default_str()
      ->type_name("NAME");
  plan->add_option("--clearance", options.clearance,
                   "plan for the task with the hole's radial clearance replaced: hole.radius = "
                   "peg.radius + LENGTH (what 'verify --engine both --clearances' plans)")
      ->type_name("LENGTH");
  plan->add_flag("--no-search", options.no_search,
                 "auto never falls back to a search strategy (infeasible instead)");
  plan->add_flag("--json", options.json, "print one JSON object (finemotion.plan_report/1)");
  plan->add_option("--report", options.report_path, "write the report to FILE instead of stdout")
      ->type_name("FILE");
  plan->footer(kPlanFooter);
  return plan;
}

constexpr const char* kVerifyFooter = R"(
What it does: plans the task (or reads --plan), then runs the plan in N worlds sampled from
the task's uncertainty: the true hole's lateral offset (uniform within the position
uncertainty; in 3D over its disc), its tilt (uniform within the orientation uncertainty; in
3D toward any direction, and for a box a yaw too), the friction (uniform over the task's
range), the sensor's noise stream, and the controller's error in its model of the peg (mass
and centre of mass, --mass-error, --com-error). With several strategies every one runs in
the same worlds (paired trials). Trial i's world depends on (--seed, i) alone, so the report
is the same bytes for any --threads (its "timing" object aside).

The report: success rate with a 95 % Wilson interval, failures by reason (missed, jammed,
wedged, slipped, force_limit, timeout, unstable), time to success and peak contact force
(median, p95, max), per-phase visits and times, and the worst trials with a simulate line
that replays each, model error included (simulate --estimate-mass, --estimate-com). JSON keys
(finemotion.verify/1): trials, successes, success_rate, wilson95 [low, high], failures
{reason: count}, time_s {count, median, p95, max} for the first strategy, the same per
strategy in strategies[], and timing {wall_s, trials_per_second}. docs/verify.md explains
each figure. --svg FILE draws it: left, every trial's sampled world (2D: the lateral offset
dx against the hole's tilt; 3D: dx against dy) coloured by the first strategy's outcome;
right, a bar per strategy with its success rate and its Wilson 95 % interval.

Engines (docs/simulator.md): --engine native (the default: rigid contact, exact Coulomb
friction), mujoco (MuJoCo 2.2.2's soft contact on the scene export-mjcf writes), or both:
cross-validation, every trial run on both engines in the same sampled world, at the task's
clearance or at each of --clearances (re-planned at each). It prints per clearance and
strategy how many paired trials agree (both succeed or both fail), the successes on each
engine, the median and largest |difference| of the time to success (s) and of the peak
contact force (N) where both succeed, their signed means (mujoco - native), and every
disagreement; -o / --json give finemotion.cross_validation/1.
  finemotion verify data/tasks/cylinder_peg_in_hole.yaml --engine both --trials 50 \
      --clearances "0.1 mm, 0.3 mm, 1 mm"

--zone-map measures the entry zones (the paper's Figure 3) instead: over --grid N x N cells
of (radial clearance, position uncertainty) — the ranges of 'finemotion zones' — and each
--theta-unc, every cell's task (hole radius r + c_r, uncertainty delta and theta_u) gets the
one-point plan, run in --trials-per-cell M worlds; the cell is a measured success when at
least 99 % succeed (no plan: a failure). The analytic prediction is success for the classes
direct and one_point. The report gives the agreement (the share of cells where both say the
same), a character map and every cell that disagrees; JSON (finemotion.zone_map_measured/1)
with -o or --json, and --svg draws the measured cells over the analytic zones. Planar
peg_in_hole tasks only; the same bytes for any --threads (JSON timing aside).
docs/entry-zones.md, "Measured zones", explains it.

Examples:
  finemotion verify data/tasks/planar_peg_in_hole.yaml --trials 1000
  finemotion verify data/tasks/planar_two_point.yaml --strategy all --trials 200 -o report.json
  finemotion verify data/tasks/planar_two_point.yaml --strategy all --trials 200 --svg run.svg
  finemotion verify data/tasks/cylinder_peg_in_hole.yaml --plan plan.json --trials 100 --json
  finemotion verify data/tasks/planar_peg_in_hole.yaml --trials 1000 --shard 1/2 -o a.json
  finemotion verify data/tasks/planar_peg_in_hole.yaml --trials 1000 --shard 2/2 -o b.json
  finemotion merge a.json b.json -o all.json
  finemotion verify data/tasks/cylinder_peg_in_hole.yaml --trials 10000 -o r.json --resume
  finemotion verify data/tasks/planar_peg_in_hole.yaml --zone-map --svg measured.svg -o map.json
  mpirun -n 8 finemotion verify data/tasks/planar_peg_in_hole.yaml --trials 100000 -o r.json
Over MPI (docs/scaling.md): the ranks split the trials (of the --shard, if given), rank 0
writes the report a single process writes; --resume and --checkpoint need a single process.
Long campaigns: with -o (or --checkpoint FILE) the finished trials are written to
r.json.checkpoint every few seconds; after an interruption (even SIGKILL) the same command
with --resume goes on from there, and the report is the one an uninterrupted run writes.
Output files are written atomically: on any error no file is created or changed.
Exit codes: 0 the campaign ran; 2 bad input or usage (one line says why, nothing runs);
3 internal error.)";

CLI::App* AddVerify(CLI::App& app, cli::VerifyOptions& options) {
  CLI::App* verify = app.add_subcommand(
      "verify",
      "Run a plan in many worlds sampled from the task's uncertainty and report how often it "
      "succeeds (with a 95 % interval), how it fails, and how it compares with the baselines.");
  verify->add_option("TASK", options.task_path, "task file (YAML, finemotion: 1)")
      ->required()
      ->type_name("TASK.yaml");
  verify->add_option("--plan", options.plan_path, "plan file (JSON, finemotion.plan/1)")
      ->type_name("PLAN.json");
  verify
      ->add_option("--strategy", options.strategy,
                   "strategy to plan and verify (when no --plan); all: the planned one and "
                   "every baseline, side by side:\n" +
                       cli::StrategyHelp())
      ->capture_default_str()
      ->type_name("NAME");
  CLI::Option* trials = verify->add_option("--trials", options.trials, "number of sampled worlds")
                            ->capture_default_str()
                            ->type_name("N");
  verify->add_option("--seed", options.seed, "campaign seed")->capture_default_str();
  verify->add_option("--threads", options.threads, "worker threads (0: every core)")
      ->capture_default_str()
      ->type_name("T");
  verify
      ->add_option("--shard", options.shard,
                   "run the K-th (1-based) of N equal parts of the campaign; merge the parts' "
                   "reports with 'finemotion merge'")
      ->type_name("K/N");
  verify
      ->add_option("--mass-error", options.mass_error,
                   "the controller's mass estimate is off by a uniform fraction within +-this")
      ->capture_default_str()
      ->type_name("FRACTION");
  verify
      ->add_option("--com-error", options.com_error,
                   "and its centre of mass by up to this (uniform in a ball; units allowed)")
      ->capture_default_str()
      ->type_name("LENGTH");
  verify
      ->add_option("--checkpoint", options.checkpoint_path,
                   "write the finished trials to FILE as the campaign runs (default: the -o "
                   "file + .checkpoint); removed at the end")
      ->type_name("FILE");
  verify
      ->add_option("--checkpoint-every", options.checkpoint_interval, "seconds between checkpoints")
      ->capture_default_str()
      ->type_name("SECONDS");
  verify->add_flag("--resume", options.resume,
                   "continue from the checkpoint (an interrupted campaign resumed gives the "
                   "report an uninterrupted one gives)");
  verify
      ->add_option("--engine", options.engine,
                   "physics engine: native, mujoco, or both (cross-validation: every trial on "
                   "both engines in the same worlds; prints the agreement table, JSON "
                   "finemotion.cross_validation/1)")
      ->capture_default_str()
      ->type_name("native|mujoco|both");
  verify
      ->add_option("--clearances", options.clearances,
                   "--engine both: radial clearances to run, each re-planned (--trials each; "
                   "default: the task's own), e.g. \"0.1 mm, 0.3 mm, 1 mm\"")
      ->type_name("LIST");
  verify->add_flag("--json", options.json, "print the JSON report (finemotion.verify/1)");
  verify->add_option("-o,--output", options.output_path, "also write the JSON report to FILE")
      ->type_name("FILE");
  verify
      ->add_option("--svg", options.svg_path,
                   "draw the campaign: the sampled offsets coloured by the first strategy's "
                   "outcome, and every strategy's success rate with its 95 % interval (with "
                   "--zone-map: the measured cells over the analytic zones)")
      ->type_name("FILE");
  // The measured zone map: its cells run their own trials, so --trials has no meaning there.
  CLI::Option* zone_map =
      verify
          ->add_flag("--zone-map", options.zone_map.enabled,
                     "instead of one campaign, measure the entry-zone map: per (clearance, "
                     "position uncertainty, theta_u) cell the one-point plan in M trials, "
                     "against the analytic zones")
          ->excludes(trials);
  verify->add_option("--grid", options.zone_map.grid, "--zone-map: cells per axis")
      ->capture_default_str()
      ->type_name("N")
      ->needs(zone_map);
  verify
      ->add_option("--trials-per-cell", options.zone_map.trials_per_cell,
                   "--zone-map: trials per cell; a cell is a measured success when >= 99 % "
                   "succeed")
      ->capture_default_str()
      ->type_name("M")
      ->needs(zone_map);
  verify
      ->add_option("--theta-unc", options.zone_map.theta_unc,
                   "--zone-map: orientation uncertainties, one layer each (default: the task's)")
      ->type_name("LIST")
      ->needs(zone_map);
  verify->footer(kVerifyFooter);
  return verify;
}

constexpr const char* kMergeFooter = R"(
What it does: reads the reports of the shards of one campaign (verify --shard K/N, same
task, seed, trial count, model error and strategies), checks that their trials neither
overlap nor leave a gap, and writes the report one run of the whole campaign would have
written: the same bytes, its "timing" object aside (the shards' wall times summed). Each
report carries every trial's world and outcome, which is what makes this exact.

Examples:
  finemotion merge a.json b.json -o all.json
  finemotion merge shards/*.json --json > all.json
Output files are written atomically: on any error no file is created or changed.
Exit codes: 0 merged; 2 bad input (one line names the report and what does not fit);
3 internal error.)";

CLI::App* AddMerge(CLI::App& app, cli::MergeOptions& options) {
  CLI::App* merge = app.add_subcommand(
      "merge", "Merge the reports of a campaign's shards (verify --shard) into one report.");
  merge->add_option("REPORT", options.inputs, "shard reports (JSON, finemotion.verify/1)")
      ->required()
      ->type_name("REPORT.json ...");
  merge->add_option("-o,--output", options.output_path, "write the merged report to FILE")
      ->type_name("FILE");
  merge->add_flag("--json", options.json, "print the merged JSON report");
  merge->footer(kMergeFooter);
  return merge;
}

constexpr const char* kSchemaFooter = R"(
What a schema is for: a JSON Schema (draft 2020-12) states what a file of a format may hold
(every key, its type and unit, the required ones, kinds and their own keys, signs and
ranges), so that a program in any language can check a file before it reads one, and an
editor can complete and check keys as they are typed. The plan schema is the contract of
the plan file for robot drivers (docs/plan-file.md "Schema"). It cannot say everything:
rotations orthonormal, axes of unit length, guards naming phases that exist, the planar
rules; finemotion's own reader (simulate and the other commands) checks those too.

Examples:
  finemotion schema plan
  finemotion schema plan -o plan.schema.json
  python3 -m jsonschema -i data/plans/stacking.json plan.schema.json
  check-jsonschema --schemafile plan.schema.json data/plans/*.json
Output files are written atomically: on any error no file is created or changed.
Exit codes: 0 done; 2 bad input or usage (one line says why); 3 internal error.)";

CLI::App* AddSchema(CLI::App& app, cli::SchemaOptions& options) {
  CLI::App* schema = app.add_subcommand(
      "schema",
      "Print the JSON Schema of a finemotion file format, to validate files with any JSON "
      "Schema validator.");
  std::string names_help = "the schema to print";
  for (const cli::SchemaEntry& entry : cli::Schemas()) {
    names_help += "; " + std::string(entry.name) + ": " + std::string(entry.about);
  }
  // Not ->required(): RunSchema's message for a missing NAME lists the names.
  schema->add_option("NAME", options.name, names_help)->type_name(cli::SchemaNames());
  schema
      ->add_option("-o,--output", options.output_path, "write the schema to FILE instead of stdout")
      ->type_name("FILE");
  schema->footer(kSchemaFooter);
  return schema;
}

constexpr const char* kExportMjcfFooter = R"(
What it writes (docs/simulator.md, "The MuJoCo engine"): one MJCF file (MuJoCo 2.2.2) of the
task's scene in SI units, the world being the nominal hole frame. The hole part is a static
body of convex boxes: per side the bore wall, with a chamfer the top surface and the chamfer
face as a tilted box, then the bottom; a round hole is a ring of --ring boxes whose inner
faces touch the bore circle (the fit is exact across a face and looser by at most
R (1/cos(pi/N) - 1) at its corners: 12 um for R = 10 mm and 64 boxes). The peg is a body with
the task's size and the native simulator's mass properties, a free joint (planar tasks: slide
x, slide y, hinge z, so the motion stays in the plane), and a site "wrist" at its frame.
With --robot the task's arm (robot: planar3r, puma560, arm7 or a URDF) holds the peg instead:
its bodies and joints with the robot model's inertias, a motor per joint (the control is the
joint torque), the peg welded to its last link, the base level where the ready posture holds
the peg at the start pose (docs/simulator.md, "Arms"), and a keyframe "start" with the joint
coordinates of that pose.
Contact, timestep and solver settings are the ones '--engine mujoco' runs with, each
explained in a comment: elliptic friction cones, impratio, noslip iterations, solref /
solimp, zero margin, a 0.2 ms step. Load it with mj_loadXML or MuJoCo's simulate viewer.

Examples:
  finemotion export-mjcf data/tasks/cylinder_peg_in_hole.yaml -o scene.xml
  finemotion export-mjcf data/tasks/planar_peg_in_hole.yaml --offset "0.1 mm, 0, 0.2 deg" --check
  finemotion export-mjcf data/tasks/box_peg_in_hole.yaml --mu 0.4 > box.xml
  finemotion export-mjcf data/tasks/arm7_peg_in_hole.yaml --robot --check -o arm7.xml
The file is written atomically: on any error no file is created or changed.
Exit codes: 0 written; 2 bad input or usage (one line says why, no file); 3 internal error
(--check: MuJoCo did not load it cleanly).)";

CLI::App* AddExportMjcf(CLI::App& app, cli::ExportMjcfOptions& options) {
  CLI::App* e = app.add_subcommand(
      "export-mjcf",
      "Write the task's scene as an MJCF model for MuJoCo: the hole part as convex boxes, the "
      "peg, and the contact and solver settings the MuJoCo engine uses.");
  e->add_option("TASK", options.task_path, "task file (YAML, finemotion: 1)")
      ->required()
      ->type_name("TASK.yaml");
  e->add_option("-o,--output", options.output_path, "write the model to FILE instead of stdout")
      ->type_name("FILE.xml");
  e->add_option("--offset", options.offset,
                "true hole pose in the nominal one, as simulate takes it (default 0)")
      ->type_name("POSE");
  e->add_option("--mu", options.mu,
                "friction coefficient of every contact (default: the middle of the task's range)")
      ->type_name("MU");
  e->add_option("--ring", options.ring_segments, "boxes in the ring of a round hole")
      ->capture_default_str()
      ->type_name("N");
  e->add_flag("--robot", options.robot,
              "the task's arm (its robot:) holds the peg, on the standard mount, with a motor "
              "per joint");
  e->add_flag("--check", options.check,
              "load the model in MuJoCo before writing it; any error or warning fails");
  e->footer(kExportMjcfFooter);
  return e;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "finemotion plans, emits and verifies force strategies for robotic fine-motion "
      "assembly (peg-in-hole, stacking), after Shekhar & Khatib's operational-space hybrid "
      "position/force control with a movable reference point.",
      "finemotion"};
  app.set_version_flag("--version", std::string("finemotion ") + FINEMOTION_VERSION);
  app.require_subcommand(1);
  app.footer("Run 'finemotion <command> --help' for a command's options and examples.");
  cli::ZonesOptions zones_options;
  const CLI::App* zones = AddZones(app, zones_options);
  cli::ContactOptions contact_options;
  const CLI::App* contact = AddContact(app, contact_options);
  cli::RobotOptions robot_options;
  const CLI::App* robot = AddRobot(app, robot_options);
  cli::PlanOptions plan_options;
  const CLI::App* plan = AddPlan(app, plan_options);
  cli::SimulateOptions simulate_options;
  const CLI::App* simulate = AddSimulate(app, simulate_options);
  cli::VerifyOptions verify_options;
  const CLI::App* verify = AddVerify(app, verify_options);
  cli::MergeOptions merge_options;
  const CLI::App* merge = AddMerge(app, merge_options);
  cli::SchemaOptions schema_options;
  const CLI::App* schema = AddSchema(app, schema_options);
  cli::ExportMjcfOptions export_mjcf_options;
  const CLI::App* export_mjcf = AddExportMjcf(app, export_mjcf_options);
  // Under mpirun every rank meets the same error (verify's ranks agree on the first one,
  // cli/mpi_ranks.h): rank 0 alone prints it, the others only exit with its code. A stream
  // without a buffer writes nothing.
  std::ostream no_output(nullptr);
  std::ostream& err = cli::DetectMpiLaunch().rank == 0 ? std::cerr : no_output;

  try {
    app.parse(argc, argv);
    if (zones->parsed()) return cli::RunZones(zones_options, std::cout);
    if (contact->parsed()) return cli::RunContact(contact_options, std::cout);
    if (robot->parsed()) return cli::RunRobot(robot_options, std::cout);
    if (plan->parsed()) return cli::RunPlan(plan_options, std::cout);
    if (simulate->parsed()) return cli::RunSimulate(simulate_options, std::cout);
    if (verify->parsed()) return cli::RunVerify(verify_options, std::cout);
    if (merge->parsed()) return cli::RunMerge(merge_options, std::cout);
    if (schema->parsed()) return cli::RunSchema(schema_options, std::cout);
    if (export_mjcf->parsed()) return cli::RunExportMjcf(export_mjcf_options, std::cout);
  } catch (const CLI::ParseError& e) {
    // --help and --version arrive as "errors" with exit code 0.
    if (e.get_exit_code() == 0) return app.exit(e);
    // A mistyped command: CLI11 says only "A subcommand is required".
    const std::vector<const CLI::App*> commands =
        std::as_const(app).get_subcommands([](const CLI::App*) { return true; });
    const bool known = std::any_of(commands.begin(), commands.end(), [&](const CLI::App* c) {
      return argc > 1 && c->get_name() == argv[1];
    });
    if (argc > 1 && argv[1][0] != '-' && !known) {
      std::string message = "'";
      message.append(argv[1]).append("' is not a command; choose");
      for (const CLI::App* command : commands) message.append(" ").append(command->get_name());
      // Through InputError, which keeps what is echoed on one line.
      err << "finemotion: error: " << io::InputError({}, message).what()
          << " (see 'finemotion --help')\n";
      return cli::kExitBadInput;
    }
    err << "finemotion: error: " << e.what() << " (see 'finemotion "
        << (zones->parsed()         ? "zones "
            : contact->parsed()     ? "contact "
            : robot->parsed()       ? "robot "
            : plan->parsed()        ? "plan "
            : simulate->parsed()    ? "simulate "
            : verify->parsed()      ? "verify "
            : merge->parsed()       ? "merge "
            : schema->parsed()      ? "schema "
            : export_mjcf->parsed() ? "export-mjcf "
                                    : "")
        << "--help')\n";
    return cli::kExitBadInput;
  } catch (const std::invalid_argument& e) {  // io::InputError and bad library arguments
    err << "finemotion: error: " << e.what() << "\n";
    return cli::kExitBadInput;
  } catch (const io::OutputError& e) {
    err << "finemotion: error: " << e.what() << "\n";
    return cli::kExitBadInput;
  } catch (const std::exception& e) {
    err << "finemotion: internal error: " << e.what()
        << " (please report it with the command and the task file)\n";
    return cli::kExitInternal;
  }
  return cli::kExitOk;
}
