#include "planner/plan_report.h"

#include <cmath>
#include <iomanip>
#include <sstream>

#include "control/plan_file.h"
#include "geometry/demand.h"
#include "io/detail/json.h"

namespace finemotion::planner {
namespace {

// A number for people: 4 significant digits, no trailing noise.
std::string Num(double x) {
  if (x == 0) return "0";
  std::ostringstream s;
  s << std::setprecision(4) << x;
  return s.str();
}

// Built with streams throughout: GCC 12 warns (-Wrestrict, a false positive) on
// "literal" + std::string chains.
std::string Vec(const Eigen::Vector3d& v, const char* unit, double scale = 1) {
  std::ostringstream s;
  s << "(" << Num(v.x() * scale) << ", " << Num(v.y() * scale) << ", " << Num(v.z() * scale) << ") "
    << unit;
  return s.str();
}

std::string Mm(const Eigen::Vector3d& v) { return Vec(v, "mm", 1e3); }

std::string Sigma(const Eigen::Vector3d& s) {
  return std::to_string(int(s.x())) + std::to_string(int(s.y())) + std::to_string(int(s.z()));
}

std::string Axis(const Eigen::Vector3d& a) {
  static const char* plus[3] = {"+x", "+y", "+z"};
  static const char* minus[3] = {"-x", "-y", "-z"};
  for (int i = 0; i < 3; ++i) {
    if (a(i) == 1) return plus[i];
    if (a(i) == -1) return minus[i];
  }
  return Vec(a, "");
}

std::string GuardText(const control::Guard& g) {
  std::ostringstream s;
  using K = control::Guard::Kind;
  switch (g.kind) {
    case K::kForce:
      s << "force along " << Axis(g.axis)
        << (g.comparison == control::Guard::Comparison::kAbove ? " > " : " < ") << Num(g.threshold)
        << " N";
      break;
    case K::kMoment:
      s << "moment about " << Axis(g.axis)
        << (g.comparison == control::Guard::Comparison::kAbove ? " > " : " < ") << Num(g.threshold)
        << " N m";
      break;
    case K::kDisplacement:
      s << "moved " << Num(g.distance * 1e3) << " mm along " << Axis(g.axis);
      break;
    case K::kRotation:
      s << "turned " << Num(g.angle * 180 / M_PI) << " deg about " << Axis(g.axis);
      break;
    case K::kZeroMoment: s << "|moment| < " << Num(g.tolerance) << " N m"; break;
    case K::kContactState: s << "contact " << g.state; break;
    case K::kTimeout: s << "after " << Num(g.after) << " s"; break;
  }
  if (g.dwell > 0) s << " for " << Num(g.dwell * 1e3) << " ms";
  s << " -> " << g.next;
  if (g.reason != control::FailureReason::kNone) s << " (" << control::ToString(g.reason) << ")";
  return s.str();
}

std::string PointText(const control::Phase& p) {
  const control::ReferencePointRule& o = p.spec.reference_point;
  std::ostringstream s;
  switch (o.kind) {
    case control::ReferencePointRule::Kind::kObjectFixed: s << "peg " << Mm(o.p_LO0); break;
    case control::ReferencePointRule::Kind::kWorldFixed: s << "world " << Mm(o.p_WO0); break;
    case control::ReferencePointRule::Kind::kMovingInObject:
      s << "moving from peg " << Mm(o.p_LO0);
      break;
  }
  return s.str();
}

std::string Wrap(const std::string& text, int width, const std::string& indent) {
  std::istringstream words(text);
  std::string word, line, out;
  while (words >> word) {
    if (!line.empty() && static_cast<int>(line.size() + 1 + word.size()) > width) {
      out += indent;
      out += line;
      out += "\n";
      line.clear();
    }
    line += (line.empty() ? "" : " ") + word;
  }
  if (!line.empty()) {
    out += indent;
    out += line;
    out += "\n";
  }
  return out;
}

std::string CertificateText(const Certificate& c) {
  std::ostringstream s;
  const bool metres = c.unit == "m";
  auto value = [&](double v) {
    std::ostringstream t;
    if (metres) {
      t << Num(v * 1e3) << " mm";
    } else {
      t << Num(v) << " " << c.unit;
    }
    return t.str();
  };
  s << "Certificate (" << c.kind << "): " << c.quantity << ". ";
  if (c.kind != "none") {
    s << "Worst-case margin " << value(c.margin)
      << (c.guaranteed ? " (guaranteed)" : " (not a guarantee)");
    if (!c.worst_case.empty()) {
      s << " at";
      for (const auto& [name, v] : c.worst_case) s << " " << name << " = " << Num(v) << ";";
    }
    if (c.nominal_margin) {
      s << " the nominal choice (" << c.nominal_choice << ") keeps " << value(*c.nominal_margin)
        << ".";
    }
    if (c.recheck_samples > 0) {
      s << " Checked by " << c.rounds << " exchange rounds ("
        << (c.converged ? "converged" : "stopped") << ") and a dense re-check of "
        << c.recheck_samples << " samples, smallest " << value(c.recheck_min) << ", "
        << c.recheck_violations << " below the margin.";
    }
  }
  for (const std::string& a : c.assumptions) s << " Assumes: " << a << ".";
  return s.str();
}

}  // namespace

std::string PlanReportText(const PlanResult& result, const std::string& task_source,
                           const std::vector<std::string>& warnings) {
  std::ostringstream out;
  out << "finemotion plan: " << task_source << "\n";
  out << "strategy: " << result.strategy << " (" << ToString(result.status) << ")\n";
  if (result.status != PlanStatus::kPlanned) {
    std::string reason = "reason: ";
    reason += result.reason;
    out << Wrap(reason, 96, "");
    if (result.certificate) out << "\n" << Wrap(CertificateText(*result.certificate), 96, "");
    return out.str();
  }
  out << "\n" << Wrap(result.summary, 96, "") << "\n";
  for (const std::string& w : warnings)
    out << Wrap(std::string("warning: ").append(w), 96, "") << "\n";
  const control::Plan& plan = result.plan;
  out << "phases (W: nominal hole frame; O in the peg frame or in W; sigma 1 = position "
         "control, 0 = force/moment control, over x y z):\n";
  for (const control::Phase& p : plan.phases) {
    out << "  " << p.name << ": O " << PointText(p) << ", sigma_f " << Sigma(p.spec.sigma_f)
        << ", sigma_tau " << Sigma(p.spec.sigma_tau) << "\n";
    out << "      p_D " << (p.position_relative ? "+" : "") << Mm(p.spec.position.start);
    if (p.spec.position.kind == control::VectorTrajectory::Kind::kLinear) {
      out << " moving " << Vec(p.spec.position.velocity, "mm/s", 1e3);
    }
    out << ", f_D " << Vec(p.spec.force.start, "N") << ", m_D " << Vec(p.spec.moment.start, "N m")
        << "\n";
    for (const control::Guard& g : p.guards) out << "      until " << GuardText(g) << "\n";
  }
  out << "limits: force " << Num(plan.limits.force) << " N, moment " << Num(plan.limits.moment)
      << " N m, time " << Num(plan.limits.time) << " s; controller " << Num(plan.controller.rate_hz)
      << " Hz\n\n";
  if (result.certificate) out << Wrap(CertificateText(*result.certificate), 96, "");
  return out.str();
}

std::string PlanFileJson(const PlanResult& result) {
  FM_DEMAND(result.status == PlanStatus::kPlanned, "PlanFileJson: no plan");
  control::Plan plan = result.plan;
  if (result.certificate) plan.certificate = CertificateJson(*result.certificate);
  return control::WritePlanJson(plan);
}

std::string PlanReportJson(const PlanResult& result, const std::string& task_source,
                           const std::vector<std::string>& warnings) {
  using io::detail::Json;
  Json j;
  j["format"] = "finemotion.plan_report/1";
  j["task"] = task_source;
  j["status"] = std::string(ToString(result.status));
  j["strategy"] = result.strategy;
  j["reason"] = result.reason;
  j["summary"] = result.summary;
  j["warnings"] = warnings;
  j["certificate"] =
      result.certificate ? Json::parse(CertificateJson(*result.certificate)) : Json(nullptr);
  j["plan"] =
      result.status == PlanStatus::kPlanned ? Json::parse(PlanFileJson(result)) : Json(nullptr);
  return io::detail::DumpJson(j);
}

}  // namespace finemotion::planner
