#include "contact/contact_figure.h"

#include <cmath>
#include <string>
#include <vector>

#include "contact/friction_cone.h"
#include "geometry/demand.h"
#include "io/svg_plot.h"

namespace finemotion::contact {

namespace figure_detail {

io::SvgStyle Style(const char* stroke, double width, const char* fill, double fill_opacity,
                   const char* dash) {
  io::SvgStyle s;
  s.stroke = stroke;
  s.stroke_width = width;
  s.fill = fill;
  s.fill_opacity = fill_opacity;
  s.dash = dash;
  return s;
}

std::vector<std::vector<Eigen::Vector2d>> HolePartProfile(const io::Task& task, double half,
                                                          double lateral_scale) {
  // Reaching 4 half-widths past the view, the material's outer edges stay off the figure.
  const double far = 4 * half;
  if (task.base) {
    const double R = task.base->radius * lateral_scale, D = task.base->depth;
    return {{{-R, -D}, {R, -D}, {R, 0}, {-R, 0}}};
  }
  const geometry::Hole& h = *task.hole;
  const double R = h.radius * lateral_scale, w = h.chamfer * lateral_scale, D = h.depth;
  const double c = h.chamfer > 0 ? h.chamfer * std::tan(h.chamfer_angle) : 0.0;
  return {{{-far, -D - far},
           {far, -D - far},
           {far, 0},
           {R + w, 0},
           {R, -c},
           {R, -D},
           {-R, -D},
           {-R, -c},
           {-R - w, 0},
           {-far, 0}}};
}

}  // namespace figure_detail

using figure_detail::HolePartProfile;
using figure_detail::Style;

std::string ContactReportSvg(const ContactReport& report, const io::Task& task) {
  return report.dimension == 2 ? PlanarContactSvg(report, task) : SpatialContactSvg(report, task);
}

std::string PlanarContactSvg(const ContactReport& r, const io::Task& task) {
  FM_DEMAND(r.dimension == 2, "the contact figure is planar");
  const geometry::Box2 box = r.zones ? r.zones->box : ContactZoneBox(task);
  const double half = box.max.x();
  io::SvgWriter svg(700, 700);
  svg.Title("finemotion contact: " + r.source);
  io::SvgPlot plot(svg, io::PlotAxis{box.min.x(), box.max.x(), 1e3, "x [mm]"},
                   io::PlotAxis{box.min.y(), box.max.y(), 1e3, "y [mm]"},
                   "Contact state: " + std::string(ToString(r.state.state)));
  for (const auto& polygon : HolePartProfile(task, half)) {
    plot.Polygon(polygon, Style("#555555", 1.0, "#cccccc"));
  }
  // The peg.
  const double pr = task.peg.radius, L = task.peg.length;
  std::vector<Eigen::Vector2d> peg;
  for (const Eigen::Vector2d& corner : {Eigen::Vector2d(-pr, 0), Eigen::Vector2d(pr, 0),
                                        Eigen::Vector2d(pr, L), Eigen::Vector2d(-pr, L)}) {
    peg.push_back((r.X_HP * Eigen::Vector3d(corner.x(), corner.y(), 0)).head<2>());
  }
  plot.Polygon(peg, Style("black", 1.5, "#fee08b", 0.6));
  if (r.zones) {
    if (!r.zones->ccw.polygon.empty) {
      plot.Polygon(r.zones->ccw.polygon.vertices, Style("#2166ac", 1.5, "#4393c3", 0.35));
    }
    if (!r.zones->cw.polygon.empty) {
      plot.Polygon(r.zones->cw.polygon.vertices, Style("#b2182b", 1.5, "#f4a582", 0.45));
    }
  }
  // Contacts, their cones and (one contact) the partitioning line.
  const double ray = 0.25 * half;
  for (const ContactPoint& c : r.contacts) {
    const FrictionCone cone = MakeFrictionCone(c, r.mu, r.theta_u);
    const Eigen::Vector2d p = c.p_HC.head<2>();
    for (const Eigen::Vector3d& e : PlanarConeEdges(cone)) {
      plot.Polyline({p, p + ray * e.head<2>()}, Style("#1a9850", 1.5));
    }
    plot.Polyline({p, p + 0.6 * ray * c.nhat_H.head<2>()},
                  Style("#1a9850", 1.0, "none", 1.0, "3 2"));
    plot.Marker(p.x(), p.y(), "", Style("black", 2.0));
  }
  if (r.partition && r.partition->status == PartitionStatus::kDefined) {
    const Eigen::Vector2d p = r.partition->point.head<2>();
    const Eigen::Vector2d d = r.contacts.front().nhat_H.head<2>().normalized();
    plot.Polyline({p - 4 * half * d, p + 4 * half * d}, Style("#762a83", 1.5, "none", 1.0, "6 3"));
  }
  std::vector<io::LegendEntry> legend;
  legend.push_back({"hole part", Style("#555555", 1.0, "#cccccc"), true});
  legend.push_back({"peg", Style("black", 1.0, "#fee08b", 0.6), true});
  if (r.zones) {
    legend.push_back(
        {"ccw zone (O here turns the peg ccw)", Style("#2166ac", 1, "#4393c3", 0.35), true});
    legend.push_back(
        {"cw zone (O here turns the peg cw)", Style("#b2182b", 1, "#f4a582", 0.45), true});
  }
  legend.push_back({"friction cone edges", Style("#1a9850", 1.5), false});
  if (r.partition)
    legend.push_back(
        {"partitioning line (one reaction)", Style("#762a83", 1.5, "none", 1, "6 3"), false});
  plot.DrawAxes();
  plot.Legend(legend, io::LegendCorner::kTopRight);
  return svg.Finish();
}

}  // namespace finemotion::contact
