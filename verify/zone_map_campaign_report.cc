#include "verify/zone_map_campaign_report.h"

#include <iomanip>
#include <numbers>
#include <sstream>
#include <vector>

#include "io/detail/json.h"
#include "io/format.h"
#include "io/svg_plot.h"
#include "io/svg_writer.h"
#include "planner/zone_map_figure.h"

namespace finemotion::verify {
namespace {

using io::FormatSignificant;
using io::detail::Json;
using io::detail::JsonNumber;

constexpr double kRadToDeg = 180.0 / std::numbers::pi;
constexpr double kMetresToMicrometres = 1e6;

// The prediction rule and the success rule in words, as both reports state them.
constexpr const char* kPrediction =
    "the one-point strategy succeeds iff the analytic class is direct or one_point";

Json IntervalJson(const MeasuredCell& c) {
  if (c.trials == 0) return nullptr;
  const Interval w = c.Wilson95();
  return {JsonNumber(w.low), JsonNumber(w.high)};
}

Json CellJson(const MeasuredCell& c) {
  Json failures = Json::object();
  for (const auto& [reason, n] : c.failures) failures[reason] = n;
  return Json{{"theta_unc_rad", JsonNumber(c.theta_unc)},
              {"clearance_m", JsonNumber(c.clearance)},
              {"position_uncertainty_m", JsonNumber(c.delta)},
              {"analytic_class", std::string(planner::ToString(c.analytic))},
              {"predicted_success", c.predicted_success},
              {"planned", c.planned},
              {"no_plan_reason", c.planned ? Json(nullptr) : Json(c.no_plan_reason)},
              {"plan_position_uncertainty_m", JsonNumber(c.plan_delta)},
              {"seed", c.seed},
              {"trials", c.trials},
              {"successes", c.successes},
              {"wilson95", IntervalJson(c)},
              {"failures", failures},
              {"measured_success", c.measured_success},
              {"agrees", c.Agrees()}};
}

double Share(long part, long whole) {
  return whole > 0 ? static_cast<double>(part) / static_cast<double>(whole) : 0.0;
}

std::string Percent(long part, long whole) {
  return FormatSignificant(100 * Share(part, whole), 4) + " %";
}

std::string Micrometres(double metres) {
  return FormatSignificant(metres * kMetresToMicrometres, 4);
}

std::string Degrees(double radians) { return FormatSignificant(radians * kRadToDeg, 4); }

// One character per cell: whether analytic and measured say success.
char CellChar(const MeasuredCell& c) {
  if (c.Agrees()) return c.measured_success ? '#' : '.';
  return c.predicted_success ? '!' : '?';
}

std::string MeasuredText(const MeasuredCell& c) {
  if (!c.planned) return "no plan";
  return std::to_string(c.successes) + "/" + std::to_string(c.trials);
}

std::string IntervalText(const MeasuredCell& c) {
  if (c.trials == 0) return "-";
  const Interval w = c.Wilson95();
  // Appended piecewise: g++ 12 gives a false -Wrestrict on "literal" + std::string.
  std::string text("[");
  text.append(FormatSignificant(100 * w.low, 4)).append(", ");
  return text.append(FormatSignificant(100 * w.high, 4)).append("] %");
}

std::string FailuresText(const MeasuredCell& c) {
  if (!c.planned) return c.no_plan_reason;
  std::string text;
  for (const auto& [reason, n] : c.failures) {
    text += (text.empty() ? "" : ", ") + reason + " " + std::to_string(n);
  }
  return text.empty() ? "none" : text;
}

void AppendCharacterMap(std::ostringstream& out, const ZoneMapCampaignResult& r, int layer) {
  const planner::ZoneMapSpec& s = r.map.spec;
  out << "\nmap at theta_u = " << Degrees(s.theta_unc[layer])
      << "°: rows delta [µm] (top: largest), columns c_r [µm]\n"
      << "  # both success, . both failure, ! analytic success but measured failure,"
         " ? measured success but analytic failure\n";
  for (int j = s.delta_cells - 1; j >= 0; --j) {
    out << "  " << std::setw(8) << Micrometres(r.map.DeltaAt(j)) << " |";
    for (int i = 0; i < s.clearance_cells; ++i) {
      out << ' ' << CellChar(r.cells[(layer * s.delta_cells + j) * s.clearance_cells + i]);
    }
    out << "\n";
  }
  out << "  " << std::string(8, ' ') << " +" << std::string(2 * s.clearance_cells, '-') << "\n";
  out << "  " << std::string(8, ' ') << "   c_r from " << Micrometres(r.map.ClearanceAt(0))
      << " to " << Micrometres(r.map.ClearanceAt(s.clearance_cells - 1)) << " µm\n";
}

}  // namespace

std::string ZoneMapCampaignJson(const ZoneMapCampaignResult& r) {
  const planner::ZoneMapSpec& s = r.map.spec;
  const ZoneMapCampaignOptions& o = r.options;
  Json j;
  j["format"] = kZoneMapMeasuredFormat;
  j["task"] = r.task_source;
  j["strategy"] = "one_point";
  j["seed"] = o.seed;
  j["model_error"] = {{"mass_fraction", JsonNumber(o.model_error.mass)},
                      {"com_m", JsonNumber(o.model_error.com)}};
  j["trials_per_cell"] = o.trials_per_cell;
  j["measured_success"] = {{"share", JsonNumber(kMeasuredSuccessShare)},
                           {"successes_needed", SuccessesNeeded(o.trials_per_cell)}};
  j["prediction"] = kPrediction;
  j["grid"] = {{"theta_unc_rad", Json::array()},
               {"clearance_m",
                {{"min", JsonNumber(s.clearance_min)},
                 {"max", JsonNumber(s.clearance_max)},
                 {"cells", s.clearance_cells}}},
               {"position_uncertainty_m",
                {{"min", JsonNumber(s.delta_min)},
                 {"max", JsonNumber(s.delta_max)},
                 {"cells", s.delta_cells}}}};
  Json layers = Json::array();
  for (int t = 0; t < static_cast<int>(s.theta_unc.size()); ++t) {
    j["grid"]["theta_unc_rad"].push_back(JsonNumber(s.theta_unc[t]));
    layers.push_back({{"theta_unc_rad", JsonNumber(s.theta_unc[t])},
                      {"cells", r.Cells(t)},
                      {"agreeing", r.Agreeing(t)},
                      {"share", JsonNumber(Share(r.Agreeing(t), r.Cells(t)))}});
  }
  j["agreement"] = {{"cells", r.Cells()},
                    {"agreeing", r.Agreeing()},
                    {"share", JsonNumber(Share(r.Agreeing(), r.Cells()))},
                    {"layers", layers}};
  Json cells = Json::array(), disagreeing = Json::array();
  for (std::size_t k = 0; k < r.cells.size(); ++k) {
    cells.push_back(CellJson(r.cells[k]));
    if (!r.cells[k].Agrees()) disagreeing.push_back(k);
  }
  j["disagreeing_cells"] = disagreeing;
  j["cells"] = cells;
  const long trials = r.TrialsRun();
  j["timing"] = {
      {"wall_s", JsonNumber(r.wall_seconds)},
      {"trials", trials},
      {"trials_per_second",
       JsonNumber(r.wall_seconds > 0 ? static_cast<double>(trials) / r.wall_seconds : 0.0)}};
  return io::detail::DumpJson(j);
}

std::string ZoneMapCampaignText(const ZoneMapCampaignResult& r) {
  const planner::ZoneMapSpec& s = r.map.spec;
  const ZoneMapCampaignOptions& o = r.options;
  std::ostringstream out;
  out << "verify --zone-map: " << r.task_source << ", " << s.clearance_cells << " x "
      << s.delta_cells << " cells x " << s.theta_unc.size() << " theta_u, " << o.trials_per_cell
      << " trials per cell, seed " << o.seed << " (model error: mass ±"
      << FormatSignificant(100 * o.model_error.mass) << " %, centre of mass "
      << io::FormatLength(o.model_error.com) << ")\n";
  out << "  each cell: the one-point plan for its clearance and uncertainty; a measured success"
         " when at least "
      << SuccessesNeeded(o.trials_per_cell) << " of " << o.trials_per_cell
      << " trials succeed\n  predicted: " << kPrediction << "\n";
  out << "  cell centres: c_r " << Micrometres(r.map.ClearanceAt(0)) << " to "
      << Micrometres(r.map.ClearanceAt(s.clearance_cells - 1)) << " µm, delta "
      << Micrometres(r.map.DeltaAt(0)) << " to " << Micrometres(r.map.DeltaAt(s.delta_cells - 1))
      << " µm, theta_u";
  for (double t : s.theta_unc) out << " " << Degrees(t) << "°";
  out << "\n\nagreement: " << r.Agreeing() << " of " << r.Cells() << " cells ("
      << Percent(r.Agreeing(), r.Cells()) << ")\n";
  if (s.theta_unc.size() > 1) {
    for (int t = 0; t < static_cast<int>(s.theta_unc.size()); ++t) {
      out << "  theta_u = " << Degrees(s.theta_unc[t]) << "°: " << r.Agreeing(t) << " of "
          << r.Cells(t) << " (" << Percent(r.Agreeing(t), r.Cells(t)) << ")\n";
    }
  }
  for (int t = 0; t < static_cast<int>(s.theta_unc.size()); ++t) AppendCharacterMap(out, r, t);

  const long disagreeing = r.Cells() - r.Agreeing();
  out << "\ncells that disagree: " << disagreeing << "\n";
  if (disagreeing > 0) {
    // Padded by hand: setw counts bytes, and µ, δ, θ and ° are two bytes each.
    out << "  c_r [µm]  δ [µm]    θ_u [°]   analytic   measured  95 % interval       failures\n";
    for (const MeasuredCell& c : r.cells) {
      if (c.Agrees()) continue;
      out << std::left << "  " << std::setw(9) << Micrometres(c.clearance) << " " << std::setw(9)
          << Micrometres(c.delta) << " " << std::setw(9) << Degrees(c.theta_unc) << " "
          << std::setw(10) << planner::ToString(c.analytic) << " " << std::setw(9)
          << MeasuredText(c) << " " << std::setw(19) << IntervalText(c) << " " << FailuresText(c)
          << "\n";
    }
  }
  return out.str();
}

std::string ZoneMapCampaignSvg(const ZoneMapCampaignResult& r) {
  constexpr double kPanelWidth = 640;
  constexpr double kPanelHeight = 540;
  constexpr const char* kMeasuredColour = "#1a7837";
  constexpr double kMeasuredOpacity = 0.35;  // the analytic class shows through
  constexpr const char* kDisagreeColour = "#d6001c";
  const planner::ZoneMapSpec& s = r.map.spec;
  const int layers = static_cast<int>(s.theta_unc.size());
  io::SvgWriter svg(kPanelWidth * layers, kPanelHeight);
  svg.Title("finemotion measured entry zones: " + r.task_source);
  const double dc = (s.clearance_max - s.clearance_min) / s.clearance_cells;
  const double dd = (s.delta_max - s.delta_min) / s.delta_cells;
  const io::SvgStyle measured{.stroke = kMeasuredColour,
                              .stroke_width = 1.5,
                              .fill = kMeasuredColour,
                              .fill_opacity = kMeasuredOpacity};
  const io::SvgStyle disagree = planner::ZoneStroke(kDisagreeColour, 2.0);
  for (int t = 0; t < layers; ++t) {
    io::SvgPlot plot(svg, planner::ZoneClearanceAxis(s), planner::ZoneDeltaAxis(s),
                     "Measured entry zones, θ_u = " + Degrees(s.theta_unc[t]) +
                         "°: " + std::to_string(r.Agreeing(t)) + " of " +
                         std::to_string(r.Cells(t)) + " cells agree",
                     {kPanelWidth * t, 0, kPanelWidth, kPanelHeight});
    std::vector<io::LegendEntry> legend;
    planner::DrawZoneRegions(plot, r.map, t, legend);
    plot.DrawAxes();
    planner::DrawZoneCurves(plot, r.map, t, legend);
    svg.BeginGroup("measured-success");
    for (const MeasuredCell& c : r.cells) {
      if (c.layer != t || !c.measured_success) continue;
      const double x0 = s.clearance_min + c.column * dc, y0 = s.delta_min + c.row * dd;
      plot.Rect(x0, y0, x0 + dc, y0 + dd, measured);
    }
    svg.EndGroup();
    svg.BeginGroup("disagreements");
    for (const MeasuredCell& c : r.cells) {
      if (c.layer != t || c.Agrees()) continue;
      plot.Marker(c.clearance, c.delta, "", disagree);
    }
    svg.EndGroup();
    plot.Marker(r.analysis.radial_clearance, r.analysis.position_uncertainty, "task",
                planner::ZoneStroke("black", 2.0));
    legend.push_back({"measured success (≥ " +
                          std::to_string(SuccessesNeeded(r.options.trials_per_cell)) + " of " +
                          std::to_string(r.options.trials_per_cell) + ")",
                      measured, true});
    legend.push_back({"analytic and measured disagree", disagree, false});
    plot.Legend(legend, io::LegendCorner::kTopLeft);
  }
  return svg.Finish();
}

}  // namespace finemotion::verify
