#include "sim/rollout_report.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <sstream>

#include "geometry/demand.h"
#include "io/csv_writer.h"
#include "io/detail/json.h"
#include "io/format.h"
#include "io/svg_plot.h"
#include "io/svg_writer.h"

namespace finemotion::sim {
namespace {

using io::detail::Json;
using io::detail::JsonNumber;

// Rotation angles as docs/notation.md writes a pose: R = Rz(yaw) Ry(pitch) Rx(roll).
Eigen::Vector3d RollPitchYaw(const Eigen::Matrix3d& R) {
  const double pitch = std::asin(std::clamp(-R(2, 0), -1.0, 1.0));
  const double roll = std::atan2(R(2, 1), R(2, 2));
  const double yaw = std::atan2(R(1, 0), R(0, 0));
  return {roll, pitch, yaw};
}

Json OffsetJson(const RolloutReport& r) {
  Json o = Json::object();
  if (r.offset.size() == 3) {
    o["dx_m"] = JsonNumber(r.offset[0]);
    o["dy_m"] = JsonNumber(r.offset[1]);
    o["dtheta_rad"] = JsonNumber(r.offset[2]);
  } else if (r.offset.size() == 6) {
    const char* keys[6] = {"dx_m", "dy_m", "dz_m", "droll_rad", "dpitch_rad", "dyaw_rad"};
    for (int i = 0; i < 6; ++i) o[keys[i]] = JsonNumber(r.offset[i]);
  }
  return o;
}

}  // namespace

std::string RolloutJson(const RolloutReport& report, const control::Plan& plan) {
  const RolloutResult& r = report.result;
  Json doc;
  doc["format"] = "finemotion.simulate/1";
  doc["task"] = report.task_source;
  doc["plan"] = report.plan_source;
  doc["strategy"] = plan.strategy;
  doc["engine"] = report.engine;
  doc["robot"] = report.robot;
  doc["seed"] = report.seed;
  doc["mu"] = JsonNumber(report.mu);
  doc["offset"] = OffsetJson(report);
  const Eigen::Vector3d& c = report.estimate_com_offset;
  doc["controller_model"] = {
      {"mass_scale", JsonNumber(report.estimate_mass_scale)},
      {"com_offset_m", {JsonNumber(c.x()), JsonNumber(c.y()), JsonNumber(c.z())}}};
  doc["outcome"] = r.success ? "success" : "failure";
  doc["reason"] = r.success ? Json(nullptr) : Json(std::string(control::ToString(r.reason)));
  doc["detail"] = r.detail;
  doc["time_s"] = JsonNumber(r.time);
  doc["max_force_n"] = JsonNumber(r.max_force);
  doc["max_sensed_force_n"] = JsonNumber(r.execution.max_force);
  doc["max_sensed_moment_nm"] = JsonNumber(r.execution.max_moment);
  Json names = Json::array();
  for (const std::string& name : r.phases) names.push_back(name);
  doc["phases"] = names;
  Json visits = Json::array();
  for (const control::PhaseVisit& visit : r.execution.phases) {
    Json v;
    v["name"] = plan.phases[visit.phase].name;
    v["start_s"] = JsonNumber(visit.start);
    v["end_s"] = JsonNumber(visit.end);
    v["guard"] = visit.guard;
    visits.push_back(v);
  }
  doc["phase_times"] = visits;
  Json final_state;
  final_state["depth_m"] = JsonNumber(r.final_depth);
  final_state["tilt_rad"] = JsonNumber(r.final_tilt);
  final_state["sliding_m"] = JsonNumber(r.final_sliding);
  doc["final"] = final_state;
  doc["failed_solves"] = r.failed_solves;
  // Only MuJoCo's contact penetrates (the native engine keeps the gaps above -0.1 um).
  if (report.engine == "mujoco") doc["max_penetration_m"] = JsonNumber(r.max_penetration);
  return io::detail::DumpJson(doc);
}

std::string RolloutText(const RolloutReport& report, const control::Plan& plan) {
  const RolloutResult& r = report.result;
  std::ostringstream out;
  out << "simulate: " << report.task_source << " with " << report.plan_source << " ("
      << plan.strategy << "), " << report.engine << " engine";
  if (report.robot != "free") out << ", held by " << report.robot;
  out << "\n";
  out << "  offset of the true hole:";
  if (report.offset.size() == 3) {
    out << " dx " << io::FormatLength(report.offset[0]) << ", dy "
        << io::FormatLength(report.offset[1]) << ", dtheta " << io::FormatAngle(report.offset[2]);
  } else if (report.offset.size() == 6) {
    out << " dx " << io::FormatLength(report.offset[0]) << ", dy "
        << io::FormatLength(report.offset[1]) << ", dz " << io::FormatLength(report.offset[2])
        << ", droll " << io::FormatAngle(report.offset[3]) << ", dpitch "
        << io::FormatAngle(report.offset[4]) << ", dyaw " << io::FormatAngle(report.offset[5]);
  }
  out << "\n  friction mu " << io::FormatSignificant(report.mu) << ", seed " << report.seed << "\n";
  if (report.estimate_mass_scale != 1 || !report.estimate_com_offset.isZero(0)) {
    const Eigen::Vector3d& c = report.estimate_com_offset;
    out << "  controller's model of the peg: mass x"
        << io::FormatSignificant(report.estimate_mass_scale) << ", centre of mass moved by ("
        << io::FormatLength(c.x()) << ", " << io::FormatLength(c.y()) << ", "
        << io::FormatLength(c.z()) << ")\n";
  }
  out << "outcome: " << (r.success ? "success" : "failure");
  if (!r.success) out << " (" << control::ToString(r.reason) << ")";
  out << "\n  " << r.detail << "\n";
  out << "  time " << io::FormatSignificant(r.time) << " s, max contact force "
      << io::FormatSignificant(r.max_force) << " N, max sensed force "
      << io::FormatSignificant(r.execution.max_force) << " N, max sensed moment "
      << io::FormatSignificant(r.execution.max_moment) << " N m\n";
  out << "phases:\n";
  for (const control::PhaseVisit& visit : r.execution.phases) {
    out << "  " << plan.phases[visit.phase].name << ": " << io::FormatSignificant(visit.start)
        << " s to " << io::FormatSignificant(visit.end) << " s";
    if (visit.guard >= 0) {
      const control::Guard& g = plan.phases[visit.phase].guards[visit.guard];
      out << ", " << control::ToString(g.kind) << " guard -> " << g.next;
    }
    out << "\n";
  }
  out << "final: depth " << io::FormatLength(r.final_depth) << " below the true mouth, tilt "
      << io::FormatAngle(r.final_tilt);
  if (r.final_sliding > 0) out << ", slid " << io::FormatLength(r.final_sliding);
  out << "\n";
  if (report.engine == "mujoco") {
    out << "  deepest contact penetration " << io::FormatLength(r.max_penetration)
        << " (MuJoCo's soft contact)\n";
  }
  if (r.failed_solves > 0) {
    out << "warning: " << r.failed_solves
        << " simulator steps did not solve their contact problem to tolerance\n";
  }
  return out.str();
}

std::string RolloutTraceCsv(const RolloutReport& report, const control::Plan& plan) {
  FM_DEMAND(!report.result.trace.empty(), "the rollout recorded no trace");
  const bool planar = report.dimension == 2;
  std::vector<std::string> header = {"time_s", "x_m", "y_m"};
  if (planar) {
    header.insert(header.end(), {"theta_rad", "vx_m_s", "vy_m_s", "omega_rad_s"});
  } else {
    header.insert(header.end(), {"z_m", "roll_rad", "pitch_rad", "yaw_rad", "vx_m_s", "vy_m_s",
                                 "vz_m_s", "wx_rad_s", "wy_rad_s", "wz_rad_s"});
  }
  const std::array<const char*, 6> w = {"fx_n", "fy_n", "fz_n", "mx_nm", "my_nm", "mz_nm"};
  const std::array<int, 3> planar_rows = {0, 1, 5};
  header.insert(header.end(), {"o_x_m", "o_y_m"});
  if (!planar) header.push_back("o_z_m");
  for (const char* prefix : {"command_", "contact_", "sensed_"}) {
    if (planar) {
      for (int i : planar_rows) header.push_back(std::string(prefix) + w[i]);
    } else {
      for (const char* name : w) header.push_back(std::string(prefix) + name);
    }
  }
  header.insert(header.end(), {"phase", "contact_state"});
  io::CsvWriter csv(header);
  for (const TraceSample& s : report.result.trace) {
    // Numbers first, then the two text cells (one push_back each: GCC 12 warns about
    // initializer lists of variants holding strings).
    std::vector<double> numbers = {s.time, s.p_NP.x(), s.p_NP.y()};
    const Eigen::Vector3d rpy = RollPitchYaw(s.R_NP);
    if (planar) {
      numbers.insert(numbers.end(), {rpy.z(), s.v_NP.x(), s.v_NP.y(), s.w.z()});
    } else {
      numbers.insert(numbers.end(), {s.p_NP.z(), rpy.x(), rpy.y(), rpy.z(), s.v_NP.x(), s.v_NP.y(),
                                     s.v_NP.z(), s.w.x(), s.w.y(), s.w.z()});
    }
    numbers.push_back(s.p_NO.x());
    numbers.push_back(s.p_NO.y());
    if (!planar) numbers.push_back(s.p_NO.z());
    for (const control::Vector6* v : {&s.command_O, &s.contact_O, &s.sensed_O}) {
      if (planar) {
        for (int i : planar_rows) numbers.push_back((*v)(i));
      } else {
        for (int i = 0; i < 6; ++i) numbers.push_back((*v)(i));
      }
    }
    std::vector<io::CsvCell> row;
    row.reserve(numbers.size() + 2);
    for (double x : numbers) row.emplace_back(x);
    row.push_back(plan.phases[s.phase].name);
    row.push_back(std::string(s.contact_state));
    csv.AddRow(row);
  }
  return csv.str();
}

namespace {

// The figure's plane: x-y in the plane, x-z (a section through the hole axis) in space.
Eigen::Vector2d InPlane(const Eigen::Vector3d& p, bool planar) {
  return planar ? Eigen::Vector2d(p.x(), p.y()) : Eigen::Vector2d(p.x(), p.z());
}

// The outline of the hole part (or base) in the figure's plane, in its own frame T.
std::vector<Eigen::Vector3d> PartOutline_T(const io::Task& task, double half_width) {
  const bool planar = task.dimension == 2;
  auto point = [&](double lateral, double axial) {
    return planar ? Eigen::Vector3d(lateral, axial, 0) : Eigen::Vector3d(lateral, 0, axial);
  };
  std::vector<Eigen::Vector3d> outline;
  if (task.kind == io::TaskKind::kStacking) {
    const double r = task.base->radius, d = task.base->depth;
    return {point(-r, 0), point(r, 0), point(r, -d), point(-r, -d), point(-r, 0)};
  }
  const geometry::Hole& hole = *task.hole;
  const double R = hole.radius, depth = hole.depth;
  const double c = hole.chamfer;
  const double drop = c > 0 ? c * std::tan(hole.chamfer_angle) : 0;
  const double below = depth + std::max(0.2 * depth, 2e-3);  // the block's body below the bottom
  outline = {point(-half_width, -below), point(-half_width, 0), point(-R - c, 0)};
  if (c > 0) outline.push_back(point(-R, -drop));
  outline.insert(outline.end(), {point(-R, -depth), point(R, -depth)});
  if (c > 0) outline.push_back(point(R, -drop));
  outline.insert(outline.end(), {point(R + c, 0), point(half_width, 0), point(half_width, -below),
                                 point(-half_width, -below)});
  return outline;
}

}  // namespace

std::string RolloutSvg(const RolloutReport& report, const io::Task& task) {
  const std::vector<TraceSample>& trace = report.result.trace;
  FM_DEMAND(!trace.empty(), "the rollout recorded no trace");
  const bool planar = report.dimension == 2;
  constexpr double kWidth = 1000, kHeight = 620, kScenePanel = 400;
  io::SvgWriter svg(kWidth, kHeight);
  svg.Title("finemotion simulate: " + report.task_source + " with " + report.plan_source);

  // The scene, to scale: from below the hole bottom to above the highest peg top.
  const geometry::Peg& peg = task.peg;
  double top = 0;
  for (const TraceSample& s : trace) {
    const Eigen::Vector3d axis = planar ? s.R_NP.col(1) : s.R_NP.col(2);
    top = std::max(top, InPlane(s.p_NP + peg.length * axis, planar).y());
  }
  const double depth = task.kind == io::TaskKind::kStacking ? task.base->depth : task.hole->depth;
  const double y_min = -(depth + std::max(0.2 * depth, 2e-3)) - 1e-3, y_max = top + 2e-3;
  const double plot_w = kScenePanel - io::SvgPlot::kMarginLeft - io::SvgPlot::kMarginRight;
  const double plot_h = kHeight - io::SvgPlot::kMarginTop - io::SvgPlot::kMarginBottom;
  const double half_x = 0.5 * (y_max - y_min) * plot_w / plot_h;  // equal scales
  io::SvgPlot scene(svg, {-half_x, half_x, 1e3, planar ? "x [mm]" : "x [mm] (section y = 0)"},
                    {y_min, y_max, 1e3, planar ? "y [mm]" : "z [mm]"}, "peg over the true hole",
                    {0, 0, kScenePanel, kHeight});
  scene.DrawAxes();
  // The true part: the nominal outline moved by the offset.
  std::vector<Eigen::Vector2d> part;
  for (const Eigen::Vector3d& p_T : PartOutline_T(task, 2 * half_x)) {
    part.push_back(InPlane(report.X_NT * p_T, planar));
  }
  scene.Polygon(part, {.stroke = "#555555", .stroke_width = 1.0, .fill = "#d9d9d9"});
  // About a dozen outlines, evenly in time, light to dark.
  constexpr int kOutlines = 12;
  const std::size_t n = trace.size();
  for (int k = 0; k < kOutlines; ++k) {
    const std::size_t i = kOutlines == 1 ? n - 1 : (n - 1) * k / (kOutlines - 1);
    const TraceSample& s = trace[i];
    const Eigen::Vector3d side = s.R_NP.col(0);  // in the section plane for small tilts
    const Eigen::Vector3d axis = planar ? s.R_NP.col(1) : s.R_NP.col(2);
    const double r = peg.radius, L = peg.length;
    std::vector<Eigen::Vector2d> outline = {InPlane(s.p_NP - r * side, planar),
                                            InPlane(s.p_NP + r * side, planar),
                                            InPlane(s.p_NP + r * side + L * axis, planar),
                                            InPlane(s.p_NP - r * side + L * axis, planar)};
    const int shade = 200 - (170 * k) / (kOutlines - 1);
    char colour[8];
    std::snprintf(colour, sizeof colour, "#%02x%02xff", shade / 2, shade);
    scene.Polygon(outline, {.stroke = colour, .stroke_width = 1.0});
  }

  // Force and moment over time (contact wrench on the peg at O).
  const double t_max = std::max(trace.back().time - trace.front().time, 1e-3);
  const double t0 = trace.front().time;
  const int axial = planar ? 1 : 2;
  double f_lo = 0, f_hi = 0, m_lo = 0, m_hi = 0;
  std::vector<Eigen::Vector2d> f_axial, f_lateral, moment;
  for (const TraceSample& s : trace) {
    const double fa = s.contact_O(axial);
    const double fl = s.contact_O(0);
    const double m = planar ? s.contact_O(5) : s.contact_O.tail<3>().norm();
    f_axial.emplace_back(s.time - t0, fa);
    f_lateral.emplace_back(s.time - t0, fl);
    moment.emplace_back(s.time - t0, m);
    f_lo = std::min({f_lo, fa, fl});
    f_hi = std::max({f_hi, fa, fl});
    m_lo = std::min(m_lo, m);
    m_hi = std::max(m_hi, m);
  }
  auto pad = [](double& lo, double& hi) {
    const double span = std::max(hi - lo, 1e-6);
    lo -= 0.05 * span;
    hi += 0.05 * span;
  };
  pad(f_lo, f_hi);
  pad(m_lo, m_hi);
  const double right_w = kWidth - kScenePanel, half_h = kHeight / 2;
  io::SvgPlot forces(svg, {0, t_max, 1, "time [s]"}, {f_lo, f_hi, 1, "force on the peg [N]"},
                     "contact force", {kScenePanel, 0, right_w, half_h});
  forces.DrawAxes();
  const io::SvgStyle axial_style{.stroke = "#1f77b4", .stroke_width = 1.5};
  const io::SvgStyle lateral_style{.stroke = "#d62728", .stroke_width = 1.5};
  forces.Polyline(f_axial, axial_style);
  forces.Polyline(f_lateral, lateral_style);
  forces.Legend({{planar ? "f_y (along the hole axis)" : "f_z (along the hole axis)", axial_style},
                 {"f_x (across)", lateral_style}});
  io::SvgPlot moments(
      svg, {0, t_max, 1, "time [s]"},
      {m_lo, m_hi, 1, planar ? "moment about O, z [N m]" : "|moment about O| [N m]"},
      "contact moment about O", {kScenePanel, half_h, right_w, half_h});
  moments.DrawAxes();
  moments.Polyline(moment, {.stroke = "#2ca02c", .stroke_width = 1.5});
  return svg.Finish();
}

}  // namespace finemotion::sim
