#include "control/plan_schema.h"

#include <array>
#include <initializer_list>
#include <numbers>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "control/plan.h"
#include "geometry/demand.h"
#include "geometry/parts.h"
#include "io/detail/json.h"
#include "io/format.h"
#include "io/task.h"

namespace finemotion::control {
namespace {

using io::detail::Json;

constexpr const char* kDraft = "https://json-schema.org/draft/2020-12/schema";

// The task loader's default chamfer angle (io/task_loader.cc), which a digest defaults to.
constexpr double kDefaultChamferAngle = std::numbers::pi / 4;

constexpr const char* kDescription =
    "A plan file of finemotion (docs/plan-file.md): the digest of the task it was made for, "
    "success criteria, hard limits, the controller's rate and gains, and the ordered phases "
    "of the hybrid position/force controller with the guards that end them. Numbers are SI "
    "and every quantity key ends in its unit. Every object is closed (no unknown keys) "
    "except the free-form certificates. This schema checks keys, types, kinds, shapes, "
    "signs and ranges; the plan reader (finemotion simulate and the other commands) checks "
    "the rest, which JSON Schema cannot express: rotations orthonormal with determinant 1 "
    "and axes of unit length (within 1e-9); phase names unique and every guard's next "
    "naming a phase, success or failure; the planar rules of a task of dimension 2 (z "
    "components of positions, rates and force axes 0, rotations and moment axes about z "
    "only); friction.low <= friction.high; success.depth_m not beyond the hole's depth; "
    "task.dimension written as a whole number (2, not 2.0); numbers finite (1e999 "
    "overflows); no key twice in one object.";

Json Ref(std::string_view def) { return Json{{"$ref", "#/$defs/" + std::string(def)}}; }

Json Strings(std::initializer_list<std::string_view> names) {
  Json out = Json::array();
  for (std::string_view name : names) out.push_back(name);
  return out;
}

// A number with its meaning and unit; `bounds` adds minimum / exclusiveMinimum / ...
Json Quantity(std::string_view description, Json bounds = Json::object()) {
  Json out = {{"type", "number"}, {"description", description}};
  for (auto& [key, value] : bounds.items()) out[key] = value;
  return out;
}
Json NonNegative(std::string_view description) { return Quantity(description, {{"minimum", 0}}); }
Json Positive(std::string_view description) {
  return Quantity(description, {{"exclusiveMinimum", 0}});
}

Json Described(Json schema, std::string_view description) {
  schema["description"] = description;
  return schema;
}

// An object that takes exactly `properties` (the reader rejects any other key).
Json Closed(std::string_view description, std::initializer_list<std::string_view> required,
            Json properties) {
  Json out = {{"type", "object"}, {"description", description}};
  if (required.size() > 0) out["required"] = Strings(required);
  out["properties"] = std::move(properties);
  out["additionalProperties"] = false;
  return out;
}

// ---------------------------------------------------------------------------------------
// Kinds: every kind is a closed object of its own in $defs ("<family>_<kind>"), and the
// family dispatches on "kind" with if/then, so that a validator reports the error inside
// the branch of the kind given (a oneOf would only say that no branch matched).

struct KindBranch {
  std::string kind;
  std::string description;
  std::vector<std::string> required;  // besides "kind"
  Json properties;                    // besides "kind"
  Json keywords = Json::object();     // further keywords of the branch (e.g. a oneOf)
};

void AddFamily(Json& defs, const std::string& family, std::string_view description,
               std::vector<KindBranch> branches, Json extra_properties = Json::object()) {
  Json kinds = Json::array();
  Json dispatch = Json::array();
  for (KindBranch& branch : branches) {
    kinds.push_back(branch.kind);
    Json required = Json::array({"kind"});
    for (const std::string& key : branch.required) required.push_back(key);
    Json properties = {{"kind", {{"const", branch.kind}}}};
    for (auto& [key, value] : branch.properties.items()) properties[key] = value;
    for (auto& [key, value] : extra_properties.items()) properties[key] = value;
    const std::string name = family + "_" + branch.kind;
    defs[name] = {{"type", "object"},
                  {"description", branch.description},
                  {"required", std::move(required)},
                  {"properties", std::move(properties)},
                  {"additionalProperties", false}};
    for (auto& [key, value] : branch.keywords.items()) defs[name][key] = value;
    dispatch.push_back({{"if",
                         {{"properties", {{"kind", {{"const", branch.kind}}}}},
                          {"required", Json::array({"kind"})}}},
                        {"then", Ref(name)}});
  }
  defs[family] = {{"type", "object"},
                  {"description", description},
                  {"required", Json::array({"kind"})},
                  {"properties", {{"kind", {{"enum", std::move(kinds)}}}}},
                  {"allOf", std::move(dispatch)}};
}

// A set-point trajectory (VectorTrajectory) whose keys end in `suffix` ("m", "n", "nm",
// "rad"), a quantity of `unit` ("m", "N", "N m", "rad"); with `zero_start` the rotation of
// θ_D, which starts at zero and has no value or start key.
void AddTrajectory(Json& defs, const std::string& family, std::string_view suffix,
                   std::string_view unit, std::string_view what, bool zero_start) {
  const std::string s(suffix), u(unit);
  const std::string value = "value_" + s, start = "start_" + s, end = "end_" + s,
                    velocity = "velocity_" + s + "_per_s";
  const Json t0 = Described({{"type", "number"}, {"default", 0}},
                            "start of the motion, s from the phase's start; default 0");
  std::vector<KindBranch> branches;
  {
    KindBranch b{"constant", std::string(what) + ": constant", {}, Json::object()};
    if (zero_start) {
      b.description += " (no rotation)";
    } else {
      b.required = {value};
      b.properties[value] = Described(Ref("vector3"), "the value, " + u);
    }
    branches.push_back(std::move(b));
  }
  {
    KindBranch b{"linear",
                 std::string(what) +
                     ": start + velocity (t - t0) for t in [t0, t0 + duration], "
                     "held outside",
                 {},
                 Json::object()};
    if (!zero_start) {
      b.required.push_back(start);
      b.properties[start] = Described(Ref("vector3"), "value at t0, " + u);
    }
    b.required.push_back(velocity);
    b.properties[velocity] = Described(Ref("vector3"), "rate, " + u + "/s");
    b.properties["t0_s"] = t0;
    b.properties["duration_s"] = NonNegative("how long the motion lasts, s; default: unbounded");
    branches.push_back(std::move(b));
  }
  {
    KindBranch b{"minimum_jerk",
                 std::string(what) +
                     ": start to end over [t0, t0 + duration] with zero velocity and "
                     "acceleration at both ends",
                 {},
                 Json::object()};
    if (!zero_start) {
      b.required.push_back(start);
      b.properties[start] = Described(Ref("vector3"), "value at t0, " + u);
    }
    b.required.push_back(end);
    b.properties[end] = Described(Ref("vector3"), "value at t0 + duration, " + u);
    b.required.push_back("duration_s");
    b.properties["t0_s"] = t0;
    b.properties["duration_s"] = Positive("how long the motion lasts, s");
    branches.push_back(std::move(b));
  }
  AddFamily(defs, family,
            std::string(what) +
                " as a function of the phase's time (VectorTrajectory); each "
                "kind takes exactly its own keys",
            std::move(branches));
}

void AddReferencePoint(Json& defs) {
  std::vector<KindBranch> branches;
  branches.push_back({"object_fixed",
                      "O is a point of the peg",
                      {"p_LO0_m"},
                      {{"p_LO0_m", Described(Ref("vector3"), "O in the peg frame L, m")}}});
  branches.push_back(
      {"world_fixed",
       "O is the peg point that is at p_WO0 now: it stays put in W while the peg moves",
       {"p_WO0_m"},
       {{"p_WO0_m", Described(Ref("vector3"), "O in W, m")}}});
  branches.push_back(
      {"moving_in_object",
       "O = p_LO0 + v_L (t - t0) in the peg frame for t in [t0, t0 + duration], held outside",
       {"p_LO0_m", "v_L_m_per_s"},
       {{"p_LO0_m", Described(Ref("vector3"), "O in the peg frame L at t0, m")},
        {"v_L_m_per_s", Described(Ref("vector3"), "O's velocity in the peg frame L, m/s")},
        {"t0_s", Described({{"type", "number"}, {"default", 0}},
                           "start of the motion, s from the phase's start; default 0")},
        {"duration_s", NonNegative("how long O moves, s; default: unbounded")}}});
  AddFamily(defs, "reference_point",
            "the reference point O (ReferencePointRule); each kind takes exactly its own keys",
            std::move(branches));
}

void AddFrame(Json& defs) {
  std::vector<KindBranch> branches;
  branches.push_back({"constant",
                      "S = S0",
                      {"S0"},
                      {{"S0", Described(Ref("rotation"), "maps W vectors into the frame")}}});
  branches.push_back({"object_fixed",
                      "the frame turns with the peg: R_WF = R_WL R_LF",
                      {"R_LF"},
                      {{"R_LF", Described(Ref("rotation"), "maps frame vectors to L")}}});
  branches.push_back(
      {"rotating_in_time",
       "R_WF = exp(axis rate (t - t0)) S0^T from t0",
       {"S0", "axis_W", "rate_rad_per_s"},
       {{"S0", Described(Ref("rotation"), "maps W vectors into the frame before t0")},
        {"axis_W", Described(Ref("vector3"), "axis of the turn in W, unit length")},
        {"rate_rad_per_s", Quantity("rate of the turn, rad/s")},
        {"t0_s", Described({{"type", "number"}, {"default", 0}},
                           "start of the turn, s from the phase's start; default 0")}}});
  AddFamily(defs, "frame",
            "a force or moment frame (FrameRule); S maps W vectors into the frame; each kind "
            "takes exactly its own keys",
            std::move(branches));
}

Json GuardKinds() {
  Json out = Json::array();
  for (int i = 0; i <= static_cast<int>(Guard::Kind::kTimeout); ++i) {
    out.push_back(ToString(static_cast<Guard::Kind>(i)));
  }
  return out;
}

// The guard families: the kind's own keys; every guard also takes next and reason (added by
// AddFamily) and the reason rule sits on the family.
void AddGuard(Json& defs) {
  const Json axis = Described(Ref("vector3"), "unit vector in W");
  const Json dwell = Described({{"type", "number"}, {"minimum", 0}, {"default", 0}},
                               "how long the condition must hold, s; default 0");
  // force and moment: exactly one of above_<unit> and below_<unit>.
  auto threshold = [&](std::string_view kind, std::string_view what, std::string_view unit,
                       std::string_view unit_name) {
    const std::string above = "above_" + std::string(unit), below = "below_" + std::string(unit);
    KindBranch b{std::string(kind),
                 std::string(what) + " · axis > above (or < below) for dwell_s; exactly one of " +
                     above + " and " + below,
                 {"axis"},
                 {{"axis", axis},
                  {above, Quantity("fires above this, " + std::string(unit_name))},
                  {below, Quantity("fires below this, " + std::string(unit_name))},
                  {"dwell_s", dwell}}};
    b.keywords["oneOf"] =
        Json::array({{{"required", Json::array({above})}}, {{"required", Json::array({below})}}});
    return b;
  };
  std::vector<KindBranch> branches;
  branches.push_back(threshold("force", "the sensed force f", "n", "N"));
  branches.push_back(threshold("moment", "the sensed moment m_O", "nm", "N m"));
  branches.push_back({"displacement",
                      "d = (p_WO - p_WO at entry) · axis reaches distance_m (d >= distance when "
                      "distance >= 0, d <= distance otherwise)",
                      {"axis", "distance_m"},
                      {{"axis", axis}, {"distance_m", Quantity("signed distance, m")}}});
  branches.push_back(
      {"rotation",
       "phi = (rotation vector of R_WL R_WL,entry^T) · axis reaches angle_rad (phi >= angle "
       "when angle >= 0, phi <= angle otherwise)",
       {"axis", "angle_rad"},
       {{"axis", axis},
        {"angle_rad",
         Quantity("signed angle, rad, |angle| < pi", {{"exclusiveMinimum", -std::numbers::pi},
                                                      {"exclusiveMaximum", std::numbers::pi}})}}});
  branches.push_back(
      {"zero_moment",
       "|m_O · axis| (or |m_O| without axis) < tolerance_nm for dwell_s",
       {"tolerance_nm"},
       {{"axis", Described(Ref("vector3"), "unit vector in W; leave out for the norm of m_O")},
        {"tolerance_nm", Positive("N m, > 0")},
        {"dwell_s", dwell}}});
  Json states = Json::array();
  for (std::string_view name : ContactStateNames()) states.push_back(name);
  branches.push_back(
      {"contact_state",
       "the recognised contact state is state for dwell_s",
       {"state"},
       {{"state",
         {{"enum", std::move(states)}, {"description", "a contact state (docs/contact.md)"}}},
        {"dwell_s", dwell}}});
  branches.push_back({"timeout",
                      "phase time >= after_s",
                      {"after_s"},
                      {{"after_s", NonNegative("s from the phase's start, >= 0")}}});
  defs["guard_next"] = {{"type", "string"},
                        {"minLength", 1},
                        {"description",
                         "the phase that follows, \"success\" or \"failure\" (the reader "
                         "checks that a phase of that name exists)"}};
  Json reasons = Json::array();
  for (int i = 1; i <= static_cast<int>(FailureReason::kUnstable); ++i) {
    reasons.push_back(ToString(static_cast<FailureReason>(i)));
  }
  defs["failure_reason"] = {
      {"enum", std::move(reasons)},
      {"description", "why the rollout failed; required iff next is \"failure\""}};
  AddFamily(defs, "guard",
            "a stop condition of the phase, checked in order every control step; each kind "
            "takes exactly its own keys, next and (for next \"failure\" only) reason",
            std::move(branches), {{"next", Ref("guard_next")}, {"reason", Ref("failure_reason")}});
  Json& guard = defs["guard"];
  guard["required"] = Json::array({"kind", "next"});
  guard["if"] = {{"properties", {{"next", {{"const", kFailureTarget}}}}},
                 {"required", Json::array({"next"})}};
  guard["then"] = {{"required", Json::array({"reason"})}};
  guard["else"] = {{"not", {{"required", Json::array({"reason"})}}}};
  // The kinds above are spelled out with their keys; they must be the code's, in its order.
  FM_DEMAND(guard["properties"]["kind"]["enum"] == GuardKinds(),
            "plan schema: guard kinds differ from Guard::Kind's names");
}

// The gains a plan may set, with their units; the names are the reader's (a test compares
// them with what WritePlanJson writes).
struct GainKey {
  const char* key;
  double ControllerGains::*member;
  const char* unit;
};
constexpr std::array<GainKey, 12> kGains = {{
    {"kp_position_per_s2", &ControllerGains::kp_position, "1/s^2"},
    {"kv_position_per_s", &ControllerGains::kv_position, "1/s"},
    {"kp_orientation_per_s2", &ControllerGains::kp_orientation, "1/s^2"},
    {"kv_orientation_per_s", &ControllerGains::kv_orientation, "1/s"},
    {"ki_position_per_s3", &ControllerGains::ki_position, "1/s^3"},
    {"ki_orientation_per_s3", &ControllerGains::ki_orientation, "1/s^3"},
    {"force_kp", &ControllerGains::force_kp, "dimensionless"},
    {"force_ki_per_s", &ControllerGains::force_ki, "1/s"},
    {"moment_kp", &ControllerGains::moment_kp, "dimensionless"},
    {"moment_ki_per_s", &ControllerGains::moment_ki, "1/s"},
    {"kvf_force_per_s", &ControllerGains::kvf_force, "1/s"},
    {"kvf_moment_per_s", &ControllerGains::kvf_moment, "1/s"},
}};

Json GainsSchema() {
  const ControllerGains defaults;
  Json properties = Json::object();
  for (const GainKey& gain : kGains) {
    properties[gain.key] =
        NonNegative(std::string(gain.unit) + ", >= 0; default " +
                    io::FormatNumber(defaults.*gain.member) + " (in a phase: the plan's)");
  }
  return Closed(
      "gains of the hybrid controller (control/hybrid_controller.h); omitted keys take the "
      "default, in a phase the plan's value",
      {}, std::move(properties));
}

Json TaskSchema() {
  Json kinds = Json::array();
  for (io::TaskKind kind : {io::TaskKind::kPegInHole, io::TaskKind::kStacking}) {
    kinds.push_back(io::ToString(kind));
  }
  constexpr std::array<geometry::PegShape, 3> kPegShapes = {
      geometry::PegShape::kRectangle, geometry::PegShape::kCylinder, geometry::PegShape::kBox};
  Json peg_shapes = Json::array();
  Json hole_shapes = Json::array();
  for (geometry::PegShape shape : kPegShapes) {
    peg_shapes.push_back(geometry::ToString(shape));
    hole_shapes.push_back(geometry::ToString(geometry::MatchingHole(shape)));
  }
  Json peg = Closed("the peg", {"shape", "radius_m", "length_m", "mass_kg"},
                    {{"shape", {{"enum", std::move(peg_shapes)}}},
                     {"radius_m", Positive("radius, half-width for a rectangle or box, m, > 0")},
                     {"length_m", Positive("m, > 0")},
                     {"mass_kg", Positive("kg, > 0")}});
  Json hole =
      Closed("the hole the peg goes into (peg_in_hole only)", {"shape", "radius_m", "depth_m"},
             {{"shape", {{"enum", std::move(hole_shapes)}}},
              {"radius_m", Positive("radius, half-width for a slot or square hole, m, > 0")},
              {"depth_m", Positive("m, > 0")},
              {"chamfer_m", Described({{"type", "number"}, {"minimum", 0}, {"default", 0}},
                                      "horizontal width of the chamfer, m, >= 0; default 0")},
              {"chamfer_angle_rad",
               Described({{"type", "number"},
                          {"exclusiveMinimum", 0},
                          {"exclusiveMaximum", std::numbers::pi / 2},
                          {"default", kDefaultChamferAngle}},
                         "chamfer face from the top surface, rad, in (0, pi/2); default pi/4")}});
  Json base = Closed("the plate the peg is put onto (stacking only)", {"radius_m", "depth_m"},
                     {{"radius_m", Positive("m, > 0")}, {"depth_m", Positive("m, > 0")}});
  Json friction =
      Closed("the Coulomb coefficients the plan assumes, 0 <= low <= high", {"low", "high"},
             {{"low", NonNegative(">= 0")}, {"high", NonNegative(">= low")}});
  Json out = Closed("what the plan was made for, compared with the task a run uses",
                    {"kind", "dimension", "peg", "friction"},
                    {{"kind", {{"enum", std::move(kinds)}}},
                     {"dimension", {{"type", "integer"}, {"enum", Json::array({2, 3})}}},
                     {"peg", std::move(peg)},
                     {"hole", std::move(hole)},
                     {"base", std::move(base)},
                     {"friction", std::move(friction)},
                     {"source", Described({{"type", "string"}},
                                          "the task file the plan was made for (informative)")}});
  Json rules = Json::array();
  // Exactly one of hole and base, by kind.
  rules.push_back(
      {{"if",
        {{"properties", {{"kind", {{"const", io::ToString(io::TaskKind::kPegInHole)}}}}},
         {"required", Json::array({"kind"})}}},
       {"then",
        {{"required", Json::array({"hole"})}, {"not", {{"required", Json::array({"base"})}}}}},
       {"else",
        {{"required", Json::array({"base"})}, {"not", {{"required", Json::array({"hole"})}}}}}});
  // The peg's shape fixes the dimension and the hole's shape.
  for (geometry::PegShape shape : kPegShapes) {
    rules.push_back(
        {{"if",
          {{"properties",
            {{"peg",
              {{"properties", {{"shape", {{"const", geometry::ToString(shape)}}}}},
               {"required", Json::array({"shape"})}}}}},
           {"required", Json::array({"peg"})}}},
         {"then",
          {{"properties",
            {{"dimension", {{"const", geometry::DimensionOf(shape)}}},
             {"hole",
              {{"properties",
                {{"shape",
                  {{"const", geometry::ToString(geometry::MatchingHole(shape))}}}}}}}}}}}});
  }
  out["allOf"] = std::move(rules);
  return out;
}

Json PhaseSchema() {
  Json orientation = Closed(
      "theta_D: R_WLd(t) = exp([r(t)]x) R_WL_start", {},
      {{"R_WL_start", Described(Ref("rotation"),
                                "orientation of L at t0; default identity; left out when "
                                "orientation_from_current is true")},
       {"rotation", Described(Ref("rotation_trajectory"), "r(t); default constant (none)")}});
  Json sigma_f = Described(Ref("sigma"),
                           "Sigma_f in the force frame: 1 position control, 0 force control; "
                           "default [1, 1, 1]");
  Json sigma_tau = Described(Ref("sigma"),
                             "Sigma_tau in the moment frame: 1 orientation control, 0 moment "
                             "control; default [1, 1, 1]");
  Json out = Closed(
      "one task specification of the hybrid controller, run until one of its guards fires",
      {"name", "guards"},
      {{"name",
        {{"type", "string"},
         {"minLength", 1},
         {"not", {{"enum", Json::array({kSuccessTarget, kFailureTarget})}}},
         {"description", "unique in the plan, not \"success\" or \"failure\""}}},
       {"reference_point",
        Described(Ref("reference_point"), "O; default object_fixed at [0, 0, 0]")},
       {"force_frame", Described(Ref("frame"), "S_f; default constant identity")},
       {"moment_frame", Described(Ref("frame"), "S_tau; default constant identity")},
       {"sigma_f", std::move(sigma_f)},
       {"sigma_tau", std::move(sigma_tau)},
       {"position", Described(Ref("trajectory_m"),
                              "p_D, position of O in W, m; default "
                              "constant [0, 0, 0]")},
       {"position_relative",
        {{"type", "boolean"},
         {"default", false},
         {"description", "p_D's values are offsets from O's position at phase entry"}}},
       {"orientation", std::move(orientation)},
       {"orientation_from_current",
        {{"type", "boolean"},
         {"default", false},
         {"description", "R_WL_start is the peg's orientation at phase entry"}}},
       {"force", Described(Ref("trajectory_n"),
                           "f_D, force the peg applies, N, in W; default "
                           "constant [0, 0, 0]")},
       {"moment", Described(Ref("trajectory_nm"),
                            "m_D, its moment about O, N m, in W; "
                            "default constant [0, 0, 0]")},
       {"gains", Described(Ref("gains"), "this phase's gains; omitted keys take the plan's")},
       {"guards",
        {{"type", "array"},
         {"minItems", 1},
         {"items", Ref("guard")},
         {"description", "at least one, checked in order; the first that fires wins"}}},
       {"certificate", Ref("certificate")}});
  // orientation.R_WL_start is left out when the phase starts from the current orientation.
  out["if"] = {{"properties", {{"orientation_from_current", {{"const", true}}}}},
               {"required", Json::array({"orientation_from_current"})}};
  out["then"] = {
      {"properties", {{"orientation", {{"not", {{"required", Json::array({"R_WL_start"})}}}}}}}};
  return out;
}

Json Defs() {
  Json defs = Json::object();
  defs["vector3"] = {{"type", "array"},
                     {"description", "3 numbers, in W unless the key says otherwise"},
                     {"items", {{"type", "number"}}},
                     {"minItems", 3},
                     {"maxItems", 3}};
  defs["rotation"] = {{"type", "array"},
                      {"description",
                       "3 x 3 rotation, row-major [[r00, r01, r02], [r10, r11, r12], [r20, r21, "
                       "r22]]; the reader checks that it is orthonormal with determinant 1"},
                      {"items", Ref("vector3")},
                      {"minItems", 3},
                      {"maxItems", 3}};
  defs["sigma"] = {{"type", "array"},
                   {"description", "a selection: 3 switches, each 0 or 1"},
                   {"items", {{"type", "number"}, {"enum", Json::array({0, 1})}}},
                   {"minItems", 3},
                   {"maxItems", 3}};
  defs["certificate"] = {
      {"type", "object"},
      {"description", "the planner's evidence, any JSON object, kept verbatim (free-form)"}};
  defs["gains"] = GainsSchema();
  AddReferencePoint(defs);
  AddFrame(defs);
  AddTrajectory(defs, "trajectory_m", "m", "m", "a position", false);
  AddTrajectory(defs, "trajectory_n", "n", "N", "a force", false);
  AddTrajectory(defs, "trajectory_nm", "nm", "N m", "a moment", false);
  AddTrajectory(defs, "rotation_trajectory", "rad", "rad", "a rotation vector from zero", true);
  AddGuard(defs);
  defs["phase"] = PhaseSchema();
  defs["task"] = TaskSchema();
  defs["success"] = Closed(
      "when a rollout that reaches a success guard counts as a success; the criteria of the "
      "task's kind are required and > 0, the others >= 0 and default 0",
      {},
      {{"depth_m", NonNegative("peg_in_hole: depth of the peg's bottom centre below the mouth, "
                               "m")},
       {"tilt_rad", NonNegative("peg_in_hole: tolerance on the angle between peg and hole "
                                "axes, rad")},
       {"sliding_m", NonNegative("stacking: tolerance on the lateral slide, m")},
       {"flush_tilt_rad", NonNegative("stacking: tilt below which the faces are flush, rad")}});
  defs["limits"] = Closed("beyond these a rollout fails whatever the guards say",
                          {"force_n", "moment_nm", "time_s"},
                          {{"force_n", Positive("norm of the sensed force, N, > 0")},
                           {"moment_nm", Positive("norm of the sensed moment at O, N m, > 0")},
                           {"time_s", Positive("total time of all phases, s, > 0")}});
  defs["controller"] = Closed("the controller's rate and gains", {},
                              {{"rate_hz", Described({{"type", "number"},
                                                      {"exclusiveMinimum", 0},
                                                      {"default", ControllerSettings{}.rate_hz}},
                                                     "control rate, 1/s, > 0")},
                               {"gains", Described(Ref("gains"), "the plan's gains")}});
  return defs;
}

// The success criteria required by the task's kind.
Json SuccessByKind() {
  auto required = [](std::string_view a, std::string_view b) {
    return Json{
        {"properties",
         {{"success",
           {{"required", Json::array({a, b})},
            {"properties", {{a, {{"exclusiveMinimum", 0}}}, {b, {{"exclusiveMinimum", 0}}}}}}}}}};
  };
  return {{"if",
           {{"properties",
             {{"task",
               {{"properties", {{"kind", {{"const", io::ToString(io::TaskKind::kStacking)}}}}},
                {"required", Json::array({"kind"})}}}}},
            {"required", Json::array({"task"})}}},
          {"then", required("sliding_m", "flush_tilt_rad")},
          {"else", required("depth_m", "tilt_rad")}};
}

}  // namespace

std::string PlanJsonSchema() {
  Json schema = {
      {"$schema", kDraft},
      {"$id", kPlanSchemaId},
      {"title", "finemotion plan file (" + std::string(kPlanFormat) + ")"},
      {"description", kDescription},
      {"type", "object"},
      {"required", Strings({"format", "strategy", "task", "success", "limits", "phases"})}};
  schema["properties"] = {
      {"format", {{"const", kPlanFormat}, {"description", "the format of the file"}}},
      {"strategy",
       {{"type", "string"},
        {"minLength", 1},
        {"description", "the strategy's name (stacking, one_point, two_point, ...)"}}},
      {"task", Ref("task")},
      {"success", Ref("success")},
      {"limits", Ref("limits")},
      {"controller", Described(Ref("controller"), "default: 1000 Hz and the default gains")},
      {"phases",
       {{"type", "array"},
        {"minItems", 1},
        {"items", Ref("phase")},
        {"description", "at least one phase; the first is the start phase"}}},
      {"certificate", Ref("certificate")}};
  schema["additionalProperties"] = false;
  schema["allOf"] = Json::array({SuccessByKind()});
  schema["$defs"] = Defs();
  return io::detail::DumpJson(schema);
}

}  // namespace finemotion::control
