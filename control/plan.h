#pragma once
// The plan: the contract between planning and execution (DESIGN.md "The plan file";
// docs/plan-file.md). A plan is the task's digest plus an ordered list of phases; each phase
// is a TaskSpecification (control/task_specification.h) with optional gains and the guards
// that end it. planner/ fills these values, control/plan_file.h reads and writes them, the
// plan executor runs them.
//
// Frames (docs/notation.md): W is the nominal hole frame (origin at the centre of the mouth,
// y (2D) / z (3D) out of the hole); L is the peg frame P (origin at the centre of the peg's
// bottom face); O is the reference point of the phase's specification. Units SI.

#include <Eigen/Core>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "control/hybrid_controller.h"
#include "control/task_specification.h"
#include "geometry/parts.h"
#include "io/task.h"

namespace finemotion::control {

// The format string every plan file carries.
inline constexpr std::string_view kPlanFormat = "finemotion.plan/1";
// The two terminal targets of a guard (a phase may not be named either).
inline constexpr std::string_view kSuccessTarget = "success";
inline constexpr std::string_view kFailureTarget = "failure";

// The gains of the hybrid controller a plan may set. The struct lives in io/task.h because a
// task file's `controller` section sets them too, and io is below control.
using ControllerGains = io::ControllerGains;

// Writes every gain of `gains` into `options`, leaving its other fields alone.
void ApplyGains(const ControllerGains& gains, HybridControllerOptions& options);

// Why a plan judged a rollout failed (a guard with next == "failure" names one).
enum class FailureReason {
  kNone,        // not a failure guard
  kMissed,      // the peg missed the hole (or the plate)
  kJammed,      // stuck by moments that cannot be balanced (Whitney's jamming)
  kWedged,      // stuck by two-point contact forces (Whitney's wedging)
  kSlipped,     // stacking: the peg slid on the base beyond the tolerance
  kForceLimit,  // a force or moment beyond the plan's limits
  kTimeout,     // the phase ran out of time
  kUnstable,    // the controller faulted or the motion diverged
};
// "missed", "jammed", …, "unstable"; "none" for kNone.
std::string_view ToString(FailureReason reason);
// The reason named `name` (never kNone); nullopt for any other text.
std::optional<FailureReason> ParseFailureReason(std::string_view name);

// The names a contact_state guard may use: those of contact::ContactState's ToString (none,
// one_point, two_point, three_point, line, face). control/ may not include contact/, so the
// list is kept here and a test checks it against contact's.
std::span<const std::string_view> ContactStateNames();

// A stop condition of a phase, checked every control step; in a phase, the first guard that
// fires (in order) wins. Wrench components are those of the sensed wrench moved to O, in W;
// times are from the phase's start.
struct Guard {
  enum class Kind {
    kForce,         // f · axis compared with threshold (N), held for dwell
    kMoment,        // m_O · axis compared with threshold (N m), held for dwell
    kDisplacement,  // d = (p_WO − p_WO at phase entry) · axis reaches distance: d ≥ distance
                    // when distance ≥ 0, d ≤ distance when distance < 0 (m)
    kRotation,      // φ = (rotation vector of R_WL R_WL at phase entryᵀ) · axis reaches angle:
                    // φ ≥ angle when angle ≥ 0, φ ≤ angle when angle < 0 (rad)
    kZeroMoment,    // |m_O · axis| (or |m_O| when !has_axis) < tolerance, held for dwell
    kContactState,  // the recognised contact state is `state`, held for dwell
    kTimeout,       // phase time ≥ after
  };
  enum class Comparison { kAbove, kBelow };  // kForce, kMoment: value > or < threshold

  Kind kind = Kind::kTimeout;
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();  // unit, in W; not kContactState, kTimeout
  bool has_axis = true;                             // false only for a kZeroMoment on |m_O|
  Comparison comparison = Comparison::kAbove;       // kForce, kMoment
  double threshold = 0;                             // N (kForce) or N m (kMoment)
  double distance = 0;                              // m, kDisplacement, signed
  double angle = 0;                                 // rad, kRotation, signed
  double tolerance = 0;                             // N m, kZeroMoment, > 0
  std::string state;                                // kContactState: a ContactStateNames() entry
  double dwell = 0;  // s, ≥ 0: how long the condition must hold (kForce, kMoment, kZeroMoment,
                     // kContactState)
  double after = 0;  // s, ≥ 0, kTimeout
  std::string next;  // a phase name, kSuccessTarget or kFailureTarget
  FailureReason reason = FailureReason::kNone;  // set iff next == kFailureTarget
};
std::string_view ToString(Guard::Kind kind);  // "force", "moment", …, "timeout"

struct Phase {
  std::string name;  // unique in the plan; not "success" or "failure"
  // All times in `spec` (t0 of trajectories and rules) are from the phase's start.
  TaskSpecification spec;
  // p_D's start and end (spec.position) are offsets from O's position at phase entry.
  bool position_relative = false;
  // θ_D's R_WL_start is replaced by the object's orientation at phase entry.
  bool orientation_from_current = false;
  std::optional<ControllerGains> gains;  // nullopt: the plan's controller gains
  std::vector<Guard> guards;             // at least one; checked in order
  std::string certificate;  // a JSON text kept verbatim (opaque to control/); empty: none
};

// What the plan assumes about the task; ValidatePlanForTask (control/plan_file.h) checks it
// against the Task a run uses.
struct PlanTaskDigest {
  io::TaskKind kind = io::TaskKind::kPegInHole;
  int dimension = 2;
  geometry::Peg peg;
  std::optional<geometry::Hole> hole;   // set iff kind == kPegInHole
  std::optional<geometry::Plate> base;  // set iff kind == kStacking
  io::Friction friction;
  std::string source;  // the task file the plan was made for (informative)
};

// When a rollout counts as a success (the executor checks them when a guard says so).
struct SuccessCriteria {
  double depth = 0;       // m: depth of the peg's bottom centre below the mouth (peg_in_hole)
  double tilt = 0;        // rad: tolerance on the angle between peg and hole axes
  double sliding = 0;     // m: stacking, lateral slide tolerance of the peg on the base
  double flush_tilt = 0;  // rad: stacking, tilt below which the faces count as flush
};

// Beyond these a rollout fails whatever the guards say.
struct PlanLimits {
  double force = 0;   // N, > 0: norm of the sensed force
  double moment = 0;  // N m, > 0: norm of the sensed moment at O
  double time = 0;    // s, > 0: total time of all phases
};

struct ControllerSettings {
  double rate_hz = 1000;  // control rate (1/s); the period is 1 / rate_hz
  ControllerGains gains;
};

struct Plan {
  std::string format = std::string(kPlanFormat);
  std::string strategy;  // e.g. "stacking", "one_point", "two_point", "guarded_insertion"
  PlanTaskDigest task;
  SuccessCriteria success;
  PlanLimits limits;
  ControllerSettings controller;
  std::vector<Phase> phases;  // the first is the start phase
  std::string certificate;    // plan-level JSON text, verbatim; empty: none
};

// The index of the phase called `name`; −1 when there is none.
int PhaseIndex(const Plan& plan, std::string_view name);

// The gains phase `index` runs with: its own, else the plan's.
const ControllerGains& PhaseGains(const Plan& plan, int index);

}  // namespace finemotion::control
