// The 3D contact figure: a section through the hole axis (contact_figure.h, docs/contact.md).
//
// Why a section and which one: the 3D zones are prisms along the moment axis a (PHYSICS.md
// §7), so a plane perpendicular to a shows them completely as their cross-sections, and each
// zone face (g x a) . (O - P) = 0 cuts that plane in the line through P along g's projection:
// the projected cone edges drawn at the contacts are the lines that bound the drawn zones,
// exactly as in the planar figure. The hole part is cut by the same plane (it is symmetric
// about every plane through its axis, the square hole about the two through its sides and
// diagonals); the peg is projected onto it so that contacts off the plane still lie on it.

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <optional>
#include <string>
#include <vector>

#include "contact/contact_figure.h"
#include "contact/friction_cone.h"
#include "geometry/demand.h"
#include "io/format.h"
#include "io/svg_plot.h"

namespace finemotion::contact {
namespace {

using figure_detail::HolePartProfile;
using figure_detail::Style;

// Contact labels: the size of SvgPlot's marker labels, beside and below the marker.
constexpr double kLabelFontPx = 11;
constexpr double kLabelOffsetPx = 7;
constexpr double kLabelLinePx = 13;  // between stacked labels
// Markers closer than this stack their labels: about the width of a label ("+10.02 mm"),
// so that the stacks of neighbours do not run into each other.
constexpr double kLabelMergePx = 60;
// A unit axis whose horizontal part is shorter than this has no horizontal direction to cut
// along (1e-9 rad from vertical: the direction of the rest would be rounding noise).
constexpr double kVerticalAxisTol = 1e-9;
// Zone vertices are exact values rounded once (relative error 1e-16) and the plane's frame is
// rounded too; points closer to the plane than this fraction of the polyhedron's size are on
// it, so a cut through a vertex or a face is not lost, and it is still far below a pixel.
constexpr double kOnPlaneRelTol = 1e-12;
// Contacts farther than this from the section plane are labelled with their distance: below
// it the projection moves a point by less than the position accuracy anyone draws at.
constexpr double kOffPlaneLabel = 1e-6;  // m
// Samples per rim of a cylinder; a multiple of 4 puts samples on the rim's extremes across
// and along the projected axis (see PegSilhouette).
constexpr int kRimSamples = 256;
// A cone edge whose projection is shorter than this (it is a unit vector) points along the
// normal and has no drawable direction.
constexpr double kEdgeAlongNormalTol = 1e-9;
// A projected cone whose largest angular gap exceeds pi by less than this is a half-plane.
constexpr double kHalfPlaneTol = 1e-9;  // rad
// Components shown as 0 in the axis and caption labels: below this they are rounding noise
// of normalising a vector, not a direction anyone chose.
constexpr double kShowAsZero = 5e-13;

double Cross2(const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return a.x() * b.y() - a.y() * b.x();
}

// Drops vertices of a convex polygon lying within `tol` of the line through their
// neighbours: rounding leaves nearly collinear points where a cut crosses a face's edges.
std::vector<Eigen::Vector2d> DropCollinear(std::vector<Eigen::Vector2d> polygon, double tol) {
  bool changed = true;
  while (changed && polygon.size() >= 3) {
    changed = false;
    for (std::size_t i = 0; i < polygon.size(); ++i) {
      const Eigen::Vector2d& prev = polygon[(i + polygon.size() - 1) % polygon.size()];
      const Eigen::Vector2d& next = polygon[(i + 1) % polygon.size()];
      const double base = (next - prev).norm();
      const double height =
          base > 0 ? std::abs(Cross2(next - prev, polygon[i] - prev)) / base : 0.0;
      if (height <= tol) {
        polygon.erase(polygon.begin() + static_cast<std::ptrdiff_t>(i));
        changed = true;
        break;
      }
    }
  }
  return polygon;
}

double PolygonArea(const std::vector<Eigen::Vector2d>& polygon) {
  double twice = 0;
  for (std::size_t i = 0; i < polygon.size(); ++i) {
    twice += Cross2(polygon[i], polygon[(i + 1) % polygon.size()]);
  }
  return twice / 2;
}

double ShownComponent(double v) { return std::abs(v) < kShowAsZero ? 0.0 : v; }

std::string FormatDirection(const Eigen::Vector3d& v) {
  std::string text = "(";
  for (int i = 0; i < 3; ++i) {
    if (i > 0) text += ", ";
    text += io::FormatSignificant(ShownComponent(v[i]), 3);
  }
  return text + ")";
}

// The caption's first line: which plane the figure is, in terms of the axis a.
std::string PlaneCaption(const SectionPlane& plane, const Eigen::Vector3d& a) {
  const Eigen::Vector3d unit = a.normalized();
  const double vertical = std::abs(unit.z());
  // The same test as MakeSectionPlane's, so caption and plane agree.
  if (std::hypot(unit.x(), unit.y()) <= kVerticalAxisTol) {
    return "section: a = " + FormatDirection(a) + " is vertical; the x-z plane, seen from -y";
  }
  if (vertical < kShowAsZero) {
    return "section: through the hole axis, normal n = a = " + FormatDirection(plane.normal) +
           ", seen from +n";
  }
  return "section: through the hole axis, n = " + FormatDirection(plane.normal) +
         " = a's horizontal part";
}

// 1 / max(|cos psi|, |sin psi|) for a square hole (sides along x and y) cut along e_s: where
// the cut crosses the bore's and the chamfer's square outlines.
double LateralScale(const io::Task& task, const SectionPlane& plane) {
  if (!task.hole || task.hole->shape != geometry::HoleShape::kSquare) return 1.0;
  return 1.0 / std::max(std::abs(plane.e_s.x()), std::abs(plane.e_s.y()));
}

}  // namespace

SectionPlane MakeSectionPlane(const Eigen::Vector3d& axis) {
  FM_DEMAND(axis.allFinite() && axis.norm() > 0, "a section plane needs a finite, non-zero axis");
  const Eigen::Vector3d a = axis.normalized();
  const Eigen::Vector3d horizontal(a.x(), a.y(), 0);
  SectionPlane plane;  // x-z, seen from -y: the vertical axis's fallback
  if (horizontal.norm() <= kVerticalAxisTol) return plane;
  plane.normal = horizontal.normalized();
  plane.e_z = Eigen::Vector3d::UnitZ();
  plane.e_s = plane.e_z.cross(plane.normal);  // unit: both are, and perpendicular
  return plane;
}

Eigen::Vector2d ToSection(const SectionPlane& plane, const Eigen::Vector3d& p_H) {
  return {plane.e_s.dot(p_H), plane.e_z.dot(p_H)};
}

double SectionOffset(const SectionPlane& plane, const Eigen::Vector3d& p_H) {
  return plane.normal.dot(p_H);
}

std::vector<Eigen::Vector2d> ConvexHull2(std::vector<Eigen::Vector2d> points) {
  // Andrew's monotone chain: sorted by x then y, a lower and an upper chain that only turn
  // left; "<= 0" pops collinear points too.
  std::sort(points.begin(), points.end(), [](const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
  });
  points.erase(std::unique(points.begin(), points.end()), points.end());
  if (points.size() < 3) return points;
  std::vector<Eigen::Vector2d> hull(2 * points.size());
  std::size_t k = 0;
  for (const Eigen::Vector2d& p : points) {
    while (k >= 2 && Cross2(hull[k - 1] - hull[k - 2], p - hull[k - 2]) <= 0) --k;
    hull[k++] = p;
  }
  const std::size_t lower = k + 1;
  for (std::size_t i = points.size() - 1; i-- > 0;) {
    while (k >= lower && Cross2(hull[k - 1] - hull[k - 2], points[i] - hull[k - 2]) <= 0) --k;
    hull[k++] = points[i];
  }
  hull.resize(k - 1);  // the last point is the first again
  return hull;
}

SectionPolygon SlicePolyhedron(const geometry::ConvexPolyhedron& polyhedron,
                               const SectionPlane& plane) {
  SectionPolygon cut;
  if (polyhedron.empty || polyhedron.vertices.empty()) return cut;
  Eigen::AlignedBox3d bounds;
  double farthest = 0;
  for (const Eigen::Vector3d& v : polyhedron.vertices) {
    bounds.extend(v);
    farthest = std::max(farthest, v.norm());
  }
  // The distances below are computed from coordinates as large as `farthest`: their rounding
  // scales with it as much as with the polyhedron's own size.
  const double tol = kOnPlaneRelTol * std::max(bounds.diagonal().norm(), farthest);

  std::vector<double> distance;
  for (const Eigen::Vector3d& v : polyhedron.vertices) distance.push_back(SectionOffset(plane, v));
  std::vector<Eigen::Vector2d> points;
  for (std::size_t i = 0; i < distance.size(); ++i) {
    if (std::abs(distance[i]) <= tol) points.push_back(ToSection(plane, polyhedron.vertices[i]));
  }
  for (const std::vector<int>& face : polyhedron.faces) {
    for (std::size_t k = 0; k < face.size(); ++k) {
      // Each edge is met twice (once per face); taking its ends in index order computes the
      // same crossing both times.
      const auto i = static_cast<std::size_t>(std::min(face[k], face[(k + 1) % face.size()]));
      const auto j = static_cast<std::size_t>(std::max(face[k], face[(k + 1) % face.size()]));
      FM_DEMAND(j < distance.size(), "polyhedron face refers to a missing vertex");
      const double di = distance[i], dj = distance[j];
      if ((di < -tol && dj > tol) || (di > tol && dj < -tol)) {
        const double t = di / (di - dj);
        const Eigen::Vector3d& vi = polyhedron.vertices[i];
        const Eigen::Vector3d& vj = polyhedron.vertices[j];
        points.push_back(ToSection(plane, vi + t * (vj - vi)));
      }
    }
  }
  // Merge points closer than tol (a vertex on the plane met again as an edge crossing just
  // beyond tolerance, or a crossing computed from two nearly equal edges).
  std::vector<Eigen::Vector2d> distinct;
  for (const Eigen::Vector2d& p : points) {
    const bool seen = std::any_of(distinct.begin(), distinct.end(),
                                  [&](const Eigen::Vector2d& q) { return (p - q).norm() <= tol; });
    if (!seen) distinct.push_back(p);
  }
  const std::vector<Eigen::Vector2d> hull = DropCollinear(ConvexHull2(distinct), tol);
  if (hull.size() < 3) return cut;  // missed, or touched along an edge or at a vertex
  cut.vertices = hull;
  cut.empty = false;
  cut.area = PolygonArea(hull);
  return cut;
}

std::vector<Eigen::Vector2d> ProjectedConeEdges(const std::vector<Eigen::Vector3d>& edges,
                                                const SectionPlane& plane) {
  std::vector<double> angles;
  for (const Eigen::Vector3d& g : edges) {
    const Eigen::Vector2d q = ToSection(plane, g.normalized());
    if (q.norm() > kEdgeAlongNormalTol) angles.push_back(std::atan2(q.y(), q.x()));
  }
  if (angles.empty()) return {};
  std::sort(angles.begin(), angles.end());
  // The projected cone is the complement of the largest angular gap between its edges' angles
  // when that gap exceeds pi; otherwise it holds a half-plane.
  std::size_t gap_end = 0;  // the edge after the largest gap (counter-clockwise)
  double largest = angles.front() + 2 * std::numbers::pi - angles.back();
  for (std::size_t i = 1; i < angles.size(); ++i) {
    if (angles[i] - angles[i - 1] > largest) {
      largest = angles[i] - angles[i - 1];
      gap_end = i;
    }
  }
  if (largest <= std::numbers::pi + kHalfPlaneTol) return {};
  const double first = angles[gap_end];
  const double second = angles[(gap_end + angles.size() - 1) % angles.size()];
  return {Eigen::Vector2d(std::cos(first), std::sin(first)),
          Eigen::Vector2d(std::cos(second), std::sin(second))};
}

std::vector<Eigen::Vector2d> PegSilhouette(const geometry::Peg& peg, const Eigen::Isometry3d& X_HP,
                                           const SectionPlane& plane) {
  FM_DEMAND(peg.shape == geometry::PegShape::kCylinder || peg.shape == geometry::PegShape::kBox,
            "the 3D figure draws cylinder and box pegs");
  const double r = peg.radius, L = peg.length;
  std::vector<Eigen::Vector2d> points;
  if (peg.shape == geometry::PegShape::kBox) {
    // A box is the hull of its corners, and so is its projection.
    for (const double h : {0.0, L}) {
      for (const double x : {-r, r}) {
        for (const double y : {-r, r})
          points.push_back(ToSection(plane, X_HP * Eigen::Vector3d(x, y, h)));
      }
    }
    return DropCollinear(ConvexHull2(points), kOnPlaneRelTol * (r + L));
  }
  // The outline of a projected cylinder is its two projected rims (ellipses) joined by two
  // segments parallel to the projected axis, touching the ellipses at the rim points along
  // u1 = axis x normal (in the plane, perpendicular to the projected axis): sampling from u1
  // at a multiple of 4 points hits them (t = 0 and pi), so those segments are exact.
  const Eigen::Vector3d axis = X_HP.linear().col(2);
  Eigen::Vector3d u1 = axis.cross(plane.normal);
  // An axis along the normal projects to a circle: any rim direction will do.
  if (u1.norm() < kEdgeAlongNormalTol) u1 = X_HP.linear().col(0);
  u1.normalize();
  const Eigen::Vector3d u2 = axis.cross(u1);
  for (const double h : {0.0, L}) {
    const Eigen::Vector3d centre = X_HP * Eigen::Vector3d(0, 0, h);
    for (int k = 0; k < kRimSamples; ++k) {
      const double t = 2 * std::numbers::pi * k / kRimSamples;
      points.push_back(ToSection(plane, centre + r * (std::cos(t) * u1 + std::sin(t) * u2)));
    }
  }
  // A rim seen edge-on projects to a segment, and rims seen end-on onto each other: rounding
  // leaves points a hair off those lines and circles, which are not corners.
  return DropCollinear(ConvexHull2(points), kOnPlaneRelTol * (r + L));
}

std::string SpatialContactSvg(const ContactReport& r, const io::Task& task) {
  FM_DEMAND(r.dimension == 3, "the section figure is for 3D tasks");
  const geometry::Box2 box = ContactZoneBox(task);  // the 3D zones' box in (lateral, z)
  const double half = box.max.x();
  const std::optional<SpatialRotationZones>& zones = r.spatial_zones;
  const Eigen::Vector3d a = zones ? zones->axis : DefaultMomentAxis(r.X_HP);
  const SectionPlane plane = MakeSectionPlane(a);

  io::SvgWriter svg(700, 700);
  svg.Title("finemotion contact: " + r.source);
  io::SvgPlot plot(
      svg,
      io::PlotAxis{box.min.x(), box.max.x(), 1e3, "s [mm] along " + FormatDirection(plane.e_s)},
      io::PlotAxis{box.min.y(), box.max.y(), 1e3, "z [mm], the hole axis"},
      "Contact state: " + std::string(ToString(r.state.state)) + ", section through the hole axis");
  for (const auto& polygon : HolePartProfile(task, half, LateralScale(task, plane))) {
    plot.Polygon(polygon, Style("#555555", 1.0, "#cccccc"));
  }
  plot.Polygon(PegSilhouette(task.peg, r.X_HP, plane), Style("black", 1.5, "#fee08b", 0.6));

  SectionPolygon ccw, cw;
  if (zones) {
    ccw = SlicePolyhedron(zones->positive.polyhedron, plane);
    cw = SlicePolyhedron(zones->negative.polyhedron, plane);
    if (!ccw.empty) plot.Polygon(ccw.vertices, Style("#2166ac", 1.5, "#4393c3", 0.35));
    if (!cw.empty) plot.Polygon(cw.vertices, Style("#b2182b", 1.5, "#f4a582", 0.45));
  }

  // Contacts with their projected cones (the polyhedral ones the zones are built from) and
  // normals. Cone edges are drawn as rays of one length, being directions of an unbounded
  // wedge; the normal is projected with its length, so its foreshortening shows how far it
  // leans out of the plane.
  const double ray = 0.25 * half;
  bool any_offset = false;
  bool any_end_on = false;  // a cone whose projection has no edges to draw
  // Contacts whose markers are closer than kLabelMergePx share one stack of labels.
  const double merge = kLabelMergePx * (box.max.x() - box.min.x()) /
                       (svg.width() - io::SvgPlot::kMarginLeft - io::SvgPlot::kMarginRight);
  std::vector<Eigen::Vector2d> spots;            // each contact's projection
  std::vector<std::vector<std::string>> labels;  // the label lines at each contact's marker
  for (std::size_t i = 0; i < r.contacts.size(); ++i) {
    const ContactPoint& c = r.contacts[i];
    const Eigen::Vector2d p = ToSection(plane, c.p_HC);
    std::string label;
    const double offset = SectionOffset(plane, c.p_HC);
    if (std::abs(offset) > kOffPlaneLabel) {
      label = offset > 0 ? "+" : "";  // FormatLength signs only negative lengths
      label += io::FormatLength(offset);
      any_offset = true;
    }
    if (zones) {
      const std::vector<Eigen::Vector2d> edges = ProjectedConeEdges(
          PolyhedralConeEdges(zones->cones[i], zones->cone_edges, zones->fit), plane);
      for (const Eigen::Vector2d& e : edges) {
        plot.Polyline({p, p + ray * e}, Style("#1a9850", 1.5));
      }
      if (edges.empty()) {
        label += label.empty() ? "cone end-on" : ", cone end-on";
        any_end_on = true;
      }
    }
    const Eigen::Vector2d n = ToSection(plane, c.nhat_H);
    plot.Polyline({p, p + 0.6 * ray * n}, Style("#1a9850", 1.0, "none", 1.0, "3 2"));
    // Contacts in front of and behind the plane can project to one spot, or close: their
    // labels are stacked at the first one's marker instead of written over each other.
    std::size_t first = 0;
    while (first < spots.size() && (spots[first] - p).norm() > merge) ++first;
    spots.push_back(p);
    labels.emplace_back();
    if (!label.empty()) labels[first].push_back(label);
  }
  for (std::size_t i = 0; i < spots.size(); ++i) {
    plot.Marker(spots[i].x(), spots[i].y(), "", Style("black", 2.0));
    // Labels go below and outward, away from the hole axis: contacts lie on the hole part
    // near the bore, so that side is inside the view, in the hole part's material, clear of
    // the contacts across the bore and of the cones, which open into the peg.
    const Eigen::Vector2d px = plot.ToPixel(spots[i].x(), spots[i].y());
    const bool left = spots[i].x() < 0;
    io::SvgTextStyle text;
    text.size = kLabelFontPx;
    text.anchor = left ? "end" : "start";
    for (std::size_t k = 0; k < labels[i].size(); ++k) {
      const double x = px.x() + (left ? -kLabelOffsetPx : kLabelOffsetPx);
      const double y =
          px.y() + kLabelOffsetPx + kLabelFontPx + kLabelLinePx * static_cast<double>(k);
      // A pale backing keeps the text legible over zone edges and grid lines; its width is
      // estimated at 0.6 em per character (there are no font metrics here), a little generous.
      const double width = 0.6 * kLabelFontPx * static_cast<double>(labels[i][k].size());
      svg.Rect(left ? x - width : x, y - kLabelFontPx, width, kLabelLinePx,
               Style("none", 0, "white", 0.75));
      svg.Text(x, y, labels[i][k], text);
    }
  }

  std::vector<io::LegendEntry> legend;
  legend.push_back({"hole part (cut)", Style("#555555", 1.0, "#cccccc"), true});
  legend.push_back({"peg (projected)", Style("black", 1.0, "#fee08b", 0.6), true});
  if (zones) {
    const auto zone_label = [](const SpatialRotationZone& zone, const SectionPolygon& cut,
                               const char* name, const char* sense) {
      if (zone.polyhedron.empty) {
        return std::string(name) + " empty: no O turns the peg " + sense;
      }
      if (cut.empty) return std::string(name) + " (" + sense + ") misses the section";
      return std::string(sense) + " zone " + name + " (O here turns the peg " + sense + ")";
    };
    legend.push_back({zone_label(zones->positive, ccw, "Z+", "ccw"),
                      Style("#2166ac", 1, "#4393c3", 0.35), true});
    legend.push_back(
        {zone_label(zones->negative, cw, "Z-", "cw"), Style("#b2182b", 1, "#f4a582", 0.45), true});
    legend.push_back({"friction cone edges (" + std::to_string(zones->cone_edges) + "-edge cone)",
                      Style("#1a9850", 1.5), false});
  }
  legend.push_back({"contact normal", Style("#1a9850", 1.0, "none", 1, "3 2"), false});

  // The caption, as a legend without samples in the other corner: SvgPlot's margins hold no
  // room for text under the axes.
  const io::SvgStyle no_sample = Style("none", 0);
  std::vector<io::LegendEntry> caption;
  caption.push_back({PlaneCaption(plane, a), no_sample, false});
  caption.push_back(
      {"hole part: cut by the plane; peg: projected onto it along n", no_sample, false});
  if (zones) {
    caption.push_back({std::string("contacts, normals, cones (") +
                           (zones->fit == ConeFit::kCircumscribed ? "circumscribed" : "inscribed") +
                           "): projected along n",
                       no_sample, false});
    // Only a plane perpendicular to a cuts the zone faces (g x a) . (O - P) = 0 along the
    // lines through P along g's projection.
    caption.push_back({std::abs(a.normalized().z()) < kShowAsZero
                           ? "zones: cut by the plane, bounded by the cone edges' lines"
                           : "zones: cut by the plane (not perpendicular to a)",
                       no_sample, false});
  }
  if (any_offset) {
    caption.push_back(
        {"labels: signed distance from the plane along n (stacked when close)", no_sample, false});
  }
  if (any_end_on) {
    caption.push_back(
        {"cone end-on: it holds +n or -n, so its projection has no edges", no_sample, false});
  }

  plot.DrawAxes();
  plot.Legend(legend, io::LegendCorner::kTopRight);
  plot.Legend(caption, io::LegendCorner::kBottomLeft);
  return svg.Finish();
}

}  // namespace finemotion::contact
