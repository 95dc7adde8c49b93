#include "planner/entry_report.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>

#include "geometry/demand.h"
#include "io/csv_writer.h"
#include "io/detail/json.h"
#include "io/format.h"
#include "io/svg_plot.h"
#include "planner/zone_map_figure.h"

namespace finemotion::planner {
namespace {

using io::FormatAngle;
using io::FormatLength;
using io::FormatSignificant;
using io::detail::Json;
using io::detail::JsonNumber;

constexpr double kRadToDeg = 180.0 / std::numbers::pi;

Json TwoPointJson(const TwoPointContact& c) {
  Json j;
  j["tilt_rad"] = JsonNumber(c.tilt);
  j["depth_m"] = JsonNumber(c.depth);
  j["contact_length_m"] = JsonNumber(c.contact_length);
  j["corner_depth_m"] = JsonNumber(c.corner_depth);
  j["corner_in_hole"] = c.corner_in_hole;
  return j;
}

Json OnePointJson(const OnePointEntry& e) {
  Json j;
  j["tilt_rad"] = JsonNumber(e.tilt);
  j["window_tilt_rad"] = JsonNumber(e.window_tilt);
  j["window_m"] = JsonNumber(e.window);
  j["delta_max_m"] = JsonNumber(e.delta_max);
  j["beyond_entry_angle"] = e.beyond_entry_angle;
  return j;
}

Json NumberArray(const std::vector<double>& values) {
  Json j = Json::array();
  for (double v : values) j.push_back(JsonNumber(v));
  return j;
}

// The index of the task's own theta_u in the map (the layer figures and text show), or of
// the closest one when the user gave a list without it.
int TaskLayer(const ZoneMap& map, double theta_u) {
  int best = 0;
  for (int t = 1; t < static_cast<int>(map.spec.theta_unc.size()); ++t) {
    if (std::abs(map.spec.theta_unc[t] - theta_u) < std::abs(map.spec.theta_unc[best] - theta_u)) {
      best = t;
    }
  }
  return best;
}

Json ZoneMapJson(const ZoneMap& map) {
  const ZoneMapSpec& s = map.spec;
  Json j;
  j["theta_unc_rad"] = NumberArray(s.theta_unc);
  j["clearance_m"] = {{"min", JsonNumber(s.clearance_min)},
                      {"max", JsonNumber(s.clearance_max)},
                      {"cells", s.clearance_cells}};
  j["position_uncertainty_m"] = {
      {"min", JsonNumber(s.delta_min)}, {"max", JsonNumber(s.delta_max)}, {"cells", s.delta_cells}};
  Json layers = Json::array();
  for (int t = 0; t < static_cast<int>(s.theta_unc.size()); ++t) {
    const std::vector<std::int64_t> counts = map.CountClasses(t);
    const ZoneCurves& c = map.curves[t];
    Json layer;
    layer["theta_unc_rad"] = JsonNumber(s.theta_unc[t]);
    Json count_json;
    for (EntryClass k :
         {EntryClass::kDirect, EntryClass::kOnePoint, EntryClass::kTwoPoint, EntryClass::kSearch}) {
      count_json[std::string(ToString(k))] = counts[static_cast<int>(k)];
    }
    layer["cell_counts"] = count_json;
    layer["curves"] = {{"clearance_m", NumberArray(c.clearance)},
                       {"direct_m", NumberArray(c.direct)},
                       {"one_point_m", NumberArray(c.one_point)},
                       {"two_point_m", NumberArray(c.two_point)}};
    layers.push_back(layer);
  }
  j["layers"] = layers;
  return j;
}

std::string TaskTitle(const EntryAnalysis& a) {
  std::string title = a.dimension == 2 ? "planar peg-in-hole: " : "3D peg-in-hole: ";
  const std::string hole = a.hole_shape == geometry::HoleShape::kSlot
                               ? "slot"
                               : std::string(geometry::ToString(a.hole_shape)) + " hole";
  title += std::string(geometry::ToString(a.peg_shape)) + " peg r = " + FormatLength(a.peg_radius) +
           " in a " + hole + " R = " + FormatLength(a.hole_radius);
  return title;
}

}  // namespace

std::string EntryReportJson(const EntryAnalysis& a, const ZoneMap* map, const std::string& source) {
  Json doc;
  doc["format"] = kZonesFormat;
  Json task;
  task["source"] = source;
  task["dimension"] = a.dimension;
  task["peg"] = {{"shape", std::string(geometry::ToString(a.peg_shape))},
                 {"radius_m", JsonNumber(a.peg_radius)}};
  task["hole"] = {{"shape", std::string(geometry::ToString(a.hole_shape))},
                  {"radius_m", JsonNumber(a.hole_radius)},
                  {"depth_m", JsonNumber(a.hole_depth)}};
  task["uncertainty"] = {{"position_m", JsonNumber(a.position_uncertainty)},
                         {"orientation_rad", JsonNumber(a.orientation_uncertainty)}};
  doc["task"] = task;

  doc["entry_angle_rad"] = JsonNumber(a.entry_angle);
  doc["clearance"] = {{"radial_m", JsonNumber(a.radial_clearance)},
                      {"ratio", JsonNumber(a.clearance_ratio)}};
  doc["friction"] = {{"mu", JsonNumber(a.mu_low)},
                     {"mu_high", JsonNumber(a.mu_high)},
                     {"friction_angle_rad", JsonNumber(a.friction_angle)},
                     {"mu_prime_first_order", JsonNumber(a.mu_prime_first_order)},
                     {"mu_prime_exact", JsonNumber(a.mu_prime_exact)}};
  doc["direct"] = {{"window_m", JsonNumber(a.direct_window)}};
  Json one_point = OnePointJson(a.one_point);
  one_point["without_uncertainty"] = OnePointJson(a.one_point_no_uncertainty);
  doc["one_point"] = one_point;
  doc["two_point"] = {{"bound_m", JsonNumber(a.two_point_bound)}};
  doc["classification"] = std::string(ToString(a.classification));

  const WhitneyChecks& w = a.whitney;
  Json whitney;
  whitney["check_depth_m"] = JsonNumber(w.check_depth);
  whitney["two_point_at_check_depth"] = TwoPointJson(w.at_check_depth);
  whitney["two_point_at_tilt_uncertainty"] =
      w.at_tilt_uncertainty ? TwoPointJson(*w.at_tilt_uncertainty) : Json(nullptr);
  if (w.wedging) {
    whitney["wedging"] = {{"max_depth_m", JsonNumber(w.wedging->max_depth)},
                          {"onset_tilt_rad", JsonNumber(w.wedging->onset_tilt)},
                          {"possible_at_tilt_uncertainty", w.can_wedge_at_tilt_uncertainty}};
  } else {
    whitney["wedging"] = nullptr;
  }
  if (w.jamming) {
    Json vertices = Json::array();
    for (const Eigen::Vector2d& v : w.jamming->vertices) {
      vertices.push_back({JsonNumber(v.x()), JsonNumber(v.y())});
    }
    whitney["jamming"] = {{"mu", JsonNumber(w.jamming->mu)},
                          {"lambda", JsonNumber(w.jamming->lambda)},
                          {"vertices", vertices}};
  } else {
    whitney["jamming"] = nullptr;
  }
  doc["whitney"] = whitney;

  if (a.chamfer) {
    doc["chamfer"] = {{"width_m", JsonNumber(a.chamfer->width)},
                      {"angle_rad", JsonNumber(a.chamfer->angle)},
                      {"capture_window_m", JsonNumber(a.chamfer->capture_window)},
                      {"captures", a.chamfer->captures},
                      {"slides", a.chamfer->slides}};
  }
  if (a.yaw_window) doc["yaw_window_rad"] = JsonNumber(*a.yaw_window);

  Json notes = Json::array();
  for (const ModelNote& n : a.notes) {
    notes.push_back({{"quantity", n.quantity}, {"status", n.status}, {"why", n.why}});
  }
  doc["notes"] = notes;
  doc["warnings"] = a.warnings;
  if (map != nullptr) doc["zone_map"] = ZoneMapJson(*map);
  return io::detail::DumpJson(doc);
}

namespace {

constexpr std::size_t kTextWidth = 96;  // columns of the text report before wrapping
// A space the wrapping must not break at (between a number and its unit, say); it is
// printed as a space.
constexpr char kNoBreak = '\x1f';

// Columns a UTF-8 string takes: its code points (µ, ° and ± are two bytes, one column).
std::size_t Columns(const std::string& text) {
  return static_cast<std::size_t>(std::count_if(text.begin(), text.end(), [](char c) {
    return (static_cast<unsigned char>(c) & 0xC0) != 0x80;
  }));
}

std::string Nb(std::string text) {
  std::replace(text.begin(), text.end(), ' ', kNoBreak);
  return text;
}
std::string Len(double meters) { return Nb(FormatLength(meters)); }
std::string Ang(double radians) { return Nb(FormatAngle(radians)); }

// Appends `text` wrapped at word boundaries to kTextWidth columns: the first line starts
// with `first`, the others with `rest` (usually spaces of the same width).
void AppendWrapped(std::ostringstream& out, const std::string& first, const std::string& rest,
                   const std::string& text) {
  std::istringstream words(text);
  std::string word;
  std::string line = first;
  bool line_empty = true;
  while (words >> word) {
    if (!line_empty && Columns(line) + 1 + Columns(word) > kTextWidth) {
      std::replace(line.begin(), line.end(), kNoBreak, ' ');
      out << line << "\n";
      line = rest;
      line_empty = true;
    }
    line += (line_empty ? "" : " ") + word;
    line_empty = false;
  }
  std::replace(line.begin(), line.end(), kNoBreak, ' ');
  out << line << "\n";
}

std::string Advice(const EntryAnalysis& a) {
  const char* down = a.dimension == 2 ? "-y" : "-z";
  switch (a.classification) {
    case EntryClass::kDirect:
      return "a guarded move straight down the hole axis enters with no contact at the mouth.";
    case EntryClass::kOnePoint:
      return "tilt the peg by " + FormatAngle(a.one_point.tilt) +
             " toward the side it is offset to, lower its lowest corner into the mouth until "
             "its side touches the mouth edge K, set O := K, and upright it about K with zero "
             "axial force (PHYSICS.md section 6, reconstructed).";
    case EntryClass::kTwoPoint:
      return std::string("expect two-point contact: keep both contacts, push along ") + down +
             " with zero lateral force and moment control about the tilt axis, with O in the "
             "cw or ccw zone of the needed rotation (finemotion contact).";
    case EntryClass::kSearch:
      return "the tip may miss the mouth: search for the hole (spiral or tilted-peg search), "
             "or bring the position uncertainty below R.";
  }
  FM_DEMAND(false, "unknown EntryClass");
}

char ClassChar(EntryClass k) {
  switch (k) {
    case EntryClass::kDirect: return 'D';
    case EntryClass::kOnePoint: return '1';
    case EntryClass::kTwoPoint: return '2';
    case EntryClass::kSearch: return 'S';
  }
  FM_DEMAND(false, "unknown EntryClass");
}

void AppendCharacterMap(std::ostringstream& out, const ZoneMap& map, const EntryAnalysis& a) {
  // A coarse copy of the map at the task's theta_u: one character per cell.
  ZoneMapSpec spec = map.spec;
  const int layer = TaskLayer(map, a.orientation_uncertainty);
  spec.theta_unc = {map.spec.theta_unc[layer]};
  spec.clearance_cells = 60;
  spec.delta_cells = 16;
  spec.curve_samples = 2;
  const ZoneMap small = CalcZoneMap(spec);
  const auto [x_unit, x_scale] = ZoneAxisUnit(spec.clearance_max);
  const auto [y_unit, y_scale] = ZoneAxisUnit(spec.delta_max);

  // The task's cell, if it is inside the map.
  const auto cell_of = [](double v, double lo, double hi, int n) {
    const double f = (v - lo) / (hi - lo);
    return f < 0 || f >= 1 ? -1 : static_cast<int>(f * n);
  };
  const int task_i =
      cell_of(a.radial_clearance, spec.clearance_min, spec.clearance_max, spec.clearance_cells);
  const int task_j =
      cell_of(a.position_uncertainty, spec.delta_min, spec.delta_max, spec.delta_cells);

  out << "\nzone map at theta_u = " << FormatAngle(spec.theta_unc[0])
      << "  (D direct, 1 one-point, 2 two-point, S search, * the task)\n";
  out << "  position uncertainty [" << y_unit << "]\n";
  const std::string top_label = FormatSignificant(spec.delta_max * y_scale, 3);
  const std::size_t label_width = std::max<std::size_t>(top_label.size(), 1);
  for (int j = spec.delta_cells - 1; j >= 0; --j) {
    std::string label = j == spec.delta_cells - 1 ? top_label
                        : j == 0                  ? FormatSignificant(spec.delta_min * y_scale, 3)
                                                  : "";
    out << "  " << std::string(label_width - std::min(label_width, label.size()), ' ') << label
        << " |";
    for (int i = 0; i < spec.clearance_cells; ++i) {
      out << (i == task_i && j == task_j ? '*' : ClassChar(small.At(0, j, i)));
    }
    out << "\n";
  }
  out << "  " << std::string(label_width, ' ') << " +" << std::string(spec.clearance_cells, '-')
      << "\n";
  const std::string left = FormatSignificant(spec.clearance_min * x_scale, 3);
  const std::string right = FormatSignificant(spec.clearance_max * x_scale, 3);
  const std::string title = "radial clearance c_r [" + x_unit + "]";
  const int gap =
      spec.clearance_cells - static_cast<int>(left.size() + right.size() + title.size());
  out << "  " << std::string(label_width, ' ') << "  " << left
      << std::string(std::max(1, gap / 2), ' ') << title
      << std::string(std::max(1, gap - gap / 2), ' ') << right << "\n";
}

}  // namespace

std::string EntryReportText(const EntryAnalysis& a, const ZoneMap* map, const std::string& source) {
  std::ostringstream out;
  const double theta_u = a.orientation_uncertainty;
  out << "finemotion zones: " << source << "\n";
  AppendWrapped(
      out, "  ", "    ",
      TaskTitle(a) + ", depth " + Len(a.hole_depth) + (a.chamfer ? ", chamfered" : ", sharp edge"));
  AppendWrapped(out, "  ", "    ",
                "uncertainty: position ±" + Len(a.position_uncertainty) + ", orientation ±" +
                    Ang(theta_u) + "; friction mu = " + FormatSignificant(a.mu_low) +
                    (a.mu_high != a.mu_low ? " .. " + FormatSignificant(a.mu_high) : ""));
  out << "\n";

  constexpr std::size_t kNameWidth = 22;
  const auto row = [&out](const std::string& name, const std::string& value) {
    const std::string pad(name.size() < kNameWidth ? kNameWidth - name.size() : 1, ' ');
    AppendWrapped(out, "  " + name + pad, std::string(kNameWidth + 2, ' '), value);
  };
  row("clearance", "c_r = " + Len(a.radial_clearance) +
                       ", ratio c = (R - r)/R = " + FormatSignificant(a.clearance_ratio));
  row("entry angle", "theta_e = " + Ang(a.entry_angle));
  row("friction angle", "phi = atan(mu) = " + Ang(a.friction_angle));
  row("with theta_u", "mu' = " + FormatSignificant(a.mu_prime_first_order) +
                          " (first order, eq. 22); " + Nb("tan(phi - theta_u) = ") +
                          FormatSignificant(a.mu_prime_exact) + Nb(" (exact, used)"));
  row("direct entry", Nb("|delta| <= ") + Len(a.direct_window));
  row("one-point entry (R)",
      Nb("|delta| <= ") + Len(a.one_point.delta_max) + ": tilt " + Ang(a.one_point.tilt) +
          ", window " +
          Nb("W(" + FormatSignificant(a.one_point.window_tilt * kRadToDeg) + "°) = ") +
          Len(a.one_point.window));
  row("", "without theta_u: " + Nb("|delta| <= ") + Len(a.one_point_no_uncertainty.delta_max) +
              ", tilt " + Ang(a.one_point_no_uncertainty.tilt));
  row("two-point", "|delta| < R = " + Len(a.two_point_bound) + " (the tip lands over the mouth)");
  if (a.chamfer) {
    row("chamfer", Len(a.chamfer->width) + " at " + Ang(a.chamfer->angle) +
                       ": captures |delta| <= " + Len(a.chamfer->capture_window) +
                       (a.chamfer->captures ? " (the task's does)" : " (the task's does not)") +
                       (a.chamfer->slides ? "; the peg slides down it (tan alpha > mu)"
                                          : "; the peg sticks on it (tan alpha <= mu)"));
  }
  if (a.yaw_window) row("yaw window", "|psi| <= " + Ang(*a.yaw_window));
  out << "\n";
  row("classification",
      std::string(ToString(a.classification)) + "  (delta = " + Len(a.position_uncertainty) + ")");
  AppendWrapped(out, "    -> ", "       ", Advice(a));

  const WhitneyChecks& w = a.whitney;
  out << "\nWhitney cross-checks (mu = " << FormatSignificant(a.mu_high) << ")\n";
  const auto check = [&out](const std::string& text) { AppendWrapped(out, "  ", "    ", text); };
  check("two-point contact at depth " + Len(w.check_depth) + ": tilt " +
        Ang(w.at_check_depth.tilt) + ", contact length " + Len(w.at_check_depth.contact_length));
  if (w.at_tilt_uncertainty && w.at_tilt_uncertainty->corner_in_hole) {
    check("a peg tilted by theta_u meets two-point contact at depth " +
          Len(w.at_tilt_uncertainty->depth) +
          " (l/D = " + FormatSignificant(w.at_tilt_uncertainty->depth / (2 * a.hole_radius)) + ")");
  }
  if (w.wedging) {
    check("wedging possible for two-point contact shallower than mu D = " +
          Len(w.wedging->max_depth) +
          ", i.e. an initial tilt above c/mu = " + Ang(w.wedging->onset_tilt) +
          (w.can_wedge_at_tilt_uncertainty ? ": the task's tilt can wedge" : ""));
  }
  if (w.jamming) {
    std::string vertices;
    for (const Eigen::Vector2d& v : w.jamming->vertices) {
      vertices += " (" + FormatSignificant(v.x()) + ", " + FormatSignificant(v.y()) + ")";
    }
    check("jamming diagram at depth " + Len(w.check_depth) +
          ": lambda = " + FormatSignificant(w.jamming->lambda) +
          ", no jam inside the parallelogram " + Nb("(F_x/F_z, M/(r F_z))") + " =" + vertices);
  }
  if (!w.wedging) out << "  no friction: no wedging, no jamming\n";

  for (const std::string& warning : a.warnings) {
    out << "\n";
    AppendWrapped(out, "warning: ", "         ", warning);
  }
  bool header = false;
  for (const ModelNote& n : a.notes) {
    if (n.status == "exact") continue;
    if (!header) out << "\nmodel notes\n";
    header = true;
    AppendWrapped(out, "  ", "      ", n.quantity + " is " + n.status + ": " + n.why);
  }
  if (map != nullptr) AppendCharacterMap(out, *map, a);
  return out.str();
}

std::string ZoneMapCsv(const ZoneMap& map) {
  io::CsvWriter csv({"theta_unc_rad", "clearance_m", "position_uncertainty_m", "class"});
  const ZoneMapSpec& s = map.spec;
  for (int t = 0; t < static_cast<int>(s.theta_unc.size()); ++t) {
    for (int j = 0; j < s.delta_cells; ++j) {
      for (int i = 0; i < s.clearance_cells; ++i) {
        csv.AddRow({s.theta_unc[t], map.ClearanceAt(i), map.DeltaAt(j),
                    std::string(ToString(map.At(t, j, i)))});
      }
    }
  }
  return csv.str();
}

std::string ZoneMapSvg(const ZoneMap& map, const EntryAnalysis& a, const std::string& source) {
  io::SvgWriter svg(760, 540);
  svg.Title("finemotion entry zones: " + source);
  io::SvgPlot plot(svg, ZoneClearanceAxis(map.spec), ZoneDeltaAxis(map.spec),
                   "Entry zones, r = " + FormatLength(a.peg_radius) +
                       ", μ = " + FormatSignificant(a.mu_low) + " (" + source + ")");
  std::vector<io::LegendEntry> legend;
  DrawZoneRegions(plot, map, TaskLayer(map, a.orientation_uncertainty), legend);
  plot.DrawAxes();
  for (int t = 0; t < static_cast<int>(map.curves.size()); ++t) {
    DrawZoneCurves(plot, map, t, legend);
  }
  plot.Marker(a.radial_clearance, a.position_uncertainty,
              "task: " + std::string(ToString(a.classification)), ZoneStroke("black", 2.0));
  // The one-point curves rise from the origin: the top-left corner is theirs to leave free.
  plot.Legend(legend, io::LegendCorner::kTopLeft);
  return svg.Finish();
}

}  // namespace finemotion::planner
