#include "control/plan.h"

#include <array>

#include "geometry/demand.h"

namespace finemotion::control {
namespace {

// contact::ContactState's names in its order (contact/contact_state.cc). Duplicated because
// control/ sits beside contact/, not above it; tests/control/plan_contact_names_test.cc
// fails when the two lists drift apart.
constexpr std::array<std::string_view, 6> kContactStateNames = {
    "none", "one_point", "two_point", "three_point", "line", "face"};

constexpr std::array<FailureReason, 7> kFailureReasons = {
    FailureReason::kMissed,  FailureReason::kJammed,     FailureReason::kWedged,
    FailureReason::kSlipped, FailureReason::kForceLimit, FailureReason::kTimeout,
    FailureReason::kUnstable};

}  // namespace

void ApplyGains(const ControllerGains& gains, HybridControllerOptions& options) {
  options.kp_position = gains.kp_position;
  options.kv_position = gains.kv_position;
  options.ki_position = gains.ki_position;
  options.ki_orientation = gains.ki_orientation;
  options.kp_orientation = gains.kp_orientation;
  options.kv_orientation = gains.kv_orientation;
  options.force_kp = gains.force_kp;
  options.force_ki = gains.force_ki;
  options.moment_kp = gains.moment_kp;
  options.moment_ki = gains.moment_ki;
  options.kvf_force = gains.kvf_force;
  options.kvf_moment = gains.kvf_moment;
}

std::string_view ToString(FailureReason reason) {
  switch (reason) {
    case FailureReason::kNone: return "none";
    case FailureReason::kMissed: return "missed";
    case FailureReason::kJammed: return "jammed";
    case FailureReason::kWedged: return "wedged";
    case FailureReason::kSlipped: return "slipped";
    case FailureReason::kForceLimit: return "force_limit";
    case FailureReason::kTimeout: return "timeout";
    case FailureReason::kUnstable: return "unstable";
  }
  FM_DEMAND(false, "unknown FailureReason");
}

std::optional<FailureReason> ParseFailureReason(std::string_view name) {
  for (FailureReason reason : kFailureReasons) {
    if (ToString(reason) == name) return reason;
  }
  return std::nullopt;
}

std::span<const std::string_view> ContactStateNames() { return kContactStateNames; }

std::string_view ToString(Guard::Kind kind) {
  switch (kind) {
    case Guard::Kind::kForce: return "force";
    case Guard::Kind::kMoment: return "moment";
    case Guard::Kind::kDisplacement: return "displacement";
    case Guard::Kind::kRotation: return "rotation";
    case Guard::Kind::kZeroMoment: return "zero_moment";
    case Guard::Kind::kContactState: return "contact_state";
    case Guard::Kind::kTimeout: return "timeout";
  }
  FM_DEMAND(false, "unknown Guard::Kind");
}

int PhaseIndex(const Plan& plan, std::string_view name) {
  for (size_t i = 0; i < plan.phases.size(); ++i) {
    if (plan.phases[i].name == name) return static_cast<int>(i);
  }
  return -1;
}

const ControllerGains& PhaseGains(const Plan& plan, int index) {
  FM_DEMAND(index >= 0 && index < static_cast<int>(plan.phases.size()), "phase index out of range");
  const Phase& phase = plan.phases[static_cast<size_t>(index)];
  return phase.gains ? *phase.gains : plan.controller.gains;
}

}  // namespace finemotion::control
