// The contact figure's 3D section: its geometry against closed forms (planar cuts of cubes and
// prisms, projected cylinders, boxes and cones), the zone cuts against an exact 2D
// intersection of the cut half-spaces, and the SVG read back with tinyxml2: well formed, one
// marker per contact where the contact projects, the zone polygons or the "empty" legend, and
// no non-finite number.

#include "contact/contact_figure.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "contact/rotation_zone.h"
#include "geometry/convex_region.h"
#include "io/svg_plot.h"
#include "io/task_loader.h"
#include "tests/support/xml.h"

namespace finemotion::contact {
namespace {

using Eigen::Vector2d;
using Eigen::Vector3d;

constexpr double kPi = std::numbers::pi;
constexpr double kDeg = kPi / 180;
// Cuts of unit-sized solids: each coordinate is a handful of roundings away from its closed
// form.
constexpr double kCutTol = 1e-14;
// Peg outlines on centimetre parts: a rotation and a projection, a few ulps of 0.06 m.
constexpr double kOutlineTol = 1e-15;
// Zone cuts on the centimetre box: the exact 2D area and the cut of the once-rounded
// polyhedron differ by the rounding of its vertices (1e-16 relative) times the perimeter.
constexpr double kZoneAreaRelTol = 1e-9;
// The SVG writes pixels with three decimals.
constexpr double kPixelTol = 6e-4;

// The axis-aligned box [lo, hi] as a polyhedron; vertex i has x, y, z from bits 0, 1, 2;
// faces counter-clockwise seen from outside.
geometry::ConvexPolyhedron Cuboid(const Vector3d& lo, const Vector3d& hi) {
  geometry::ConvexPolyhedron p;
  for (int i = 0; i < 8; ++i) {
    p.vertices.emplace_back(i & 1 ? hi.x() : lo.x(), i & 2 ? hi.y() : lo.y(),
                            i & 4 ? hi.z() : lo.z());
  }
  p.faces = {{0, 4, 6, 2}, {1, 3, 7, 5}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 2, 3, 1}, {4, 5, 7, 6}};
  p.empty = false;
  p.volume = (hi - lo).prod();
  return p;
}

// A plane through the origin with unit normal n and a right-handed frame e_s x e_z = n.
SectionPlane PlaneWithNormal(const Vector3d& n, const Vector3d& e_z_hint) {
  SectionPlane plane;
  plane.normal = n.normalized();
  plane.e_z = (e_z_hint - e_z_hint.dot(plane.normal) * plane.normal).normalized();
  plane.e_s = plane.e_z.cross(plane.normal);
  return plane;
}

// The cut has exactly the expected vertices (in any rotation of the order), counter-clockwise.
void ExpectPolygon(const SectionPolygon& cut, const std::vector<Vector2d>& expected, double area) {
  ASSERT_FALSE(cut.empty);
  ASSERT_EQ(cut.vertices.size(), expected.size());
  for (const Vector2d& e : expected) {
    int matches = 0;
    for (const Vector2d& v : cut.vertices) matches += (v - e).norm() <= kCutTol;
    EXPECT_EQ(matches, 1) << "expected vertex " << e.transpose();
  }
  EXPECT_NEAR(cut.area, area, kCutTol);
  EXPECT_GT(cut.area, 0);  // counter-clockwise
}

TEST(SectionPlane, RightHandedAndThroughTheHoleAxis) {
  for (const Vector3d& axis : {Vector3d(0, 1, 0), Vector3d(0, -1, 0), Vector3d(1, 0, 0),
                               Vector3d(3, -4, 0), Vector3d(1, 1, 1), Vector3d(0.2, -0.1, -5)}) {
    const SectionPlane plane = MakeSectionPlane(axis);
    EXPECT_NEAR((plane.e_s.cross(plane.e_z) - plane.normal).norm(), 0, kCutTol) << axis;
    EXPECT_EQ(plane.e_z, Vector3d::UnitZ());
    EXPECT_NEAR(plane.normal.z(), 0, kCutTol);
    // The normal is the horizontal part of the axis, pointing its way.
    const Vector3d horizontal(axis.x(), axis.y(), 0);
    EXPECT_NEAR((plane.normal - horizontal.normalized()).norm(), 0, kCutTol) << axis;
  }
  // The default axis of a peg leaning towards -x is -y: s along +x, as in the planar figure.
  EXPECT_NEAR((MakeSectionPlane(Vector3d(0, -1, 0)).e_s - Vector3d::UnitX()).norm(), 0, kCutTol);
  // A vertical axis has no horizontal direction: the x-z plane, seen from -y.
  const SectionPlane vertical = MakeSectionPlane(Vector3d(0, 0, 2));
  EXPECT_EQ(vertical.e_s, Vector3d::UnitX());
  EXPECT_EQ(vertical.normal, -Vector3d::UnitY());
  const Vector3d p(1, 2, 3);
  EXPECT_EQ(ToSection(vertical, p), Vector2d(1, 3));
  EXPECT_EQ(SectionOffset(vertical, p), -2);
}

TEST(ConvexHull2, DropsInteriorCollinearAndRepeatedPoints) {
  const std::vector<Vector2d> hull =
      ConvexHull2({{0, 0}, {1, 0}, {2, 0}, {2, 1}, {2, 2}, {1, 1}, {0, 2}, {0, 2}, {0.5, 1.5}});
  const std::vector<Vector2d> expected = {{0, 0}, {2, 0}, {2, 2}, {0, 2}};
  EXPECT_EQ(hull, expected);  // counter-clockwise from the lowest-leftmost point
  EXPECT_EQ(ConvexHull2({{0, 0}, {1, 1}, {2, 2}}).size(), 2u);  // no area: the two ends
}

TEST(SlicePolyhedron, CubeCutThroughItsCentre) {
  const geometry::ConvexPolyhedron cube = Cuboid(Vector3d(-1, -1, -1), Vector3d(1, 1, 1));
  // Along a face normal: the unit square's double, area 4.
  ExpectPolygon(SlicePolyhedron(cube, MakeSectionPlane(Vector3d(0, 1, 0))),
                {{-1, -1}, {1, -1}, {1, 1}, {-1, 1}}, 4);
  // Vertical through two opposite edges: a rectangle 2 sqrt(2) wide.
  const double d = std::sqrt(2.0);
  ExpectPolygon(SlicePolyhedron(cube, MakeSectionPlane(Vector3d(1, 1, 0))),
                {{-d, -1}, {d, -1}, {d, 1}, {-d, 1}}, 4 * d);
  // Perpendicular to the main diagonal: the regular hexagon of side sqrt(2) through the six
  // edge midpoints, area 3 sqrt(3).
  const SectionPlane diagonal = PlaneWithNormal(Vector3d(1, 1, 1), Vector3d::UnitZ());
  std::vector<Vector2d> hexagon;
  for (const Vector3d& m : {Vector3d(1, -1, 0), Vector3d(1, 0, -1), Vector3d(0, 1, -1),
                            Vector3d(-1, 1, 0), Vector3d(-1, 0, 1), Vector3d(0, -1, 1)}) {
    hexagon.push_back(ToSection(diagonal, m));
    EXPECT_NEAR(hexagon.back().norm(), d, kCutTol);
  }
  ExpectPolygon(SlicePolyhedron(cube, diagonal), hexagon, 3 * std::sqrt(3.0));
}

TEST(SlicePolyhedron, OffCentreCutsOfAPrism) {
  // A zone-like prism along y: the triangle (0, 0), (2, 0), (0, 1) in x-z, y from -3 to 3,
  // moved by (0.3, y0, -0.2). Every cut across y is that triangle, whatever y0 puts the plane.
  const Vector3d shift(0.3, 0, -0.2);
  for (const double y0 : {0.0, 2.5, -2.9}) {
    geometry::ConvexPolyhedron prism;
    for (const double y : {-3.0, 3.0}) {
      for (const Vector3d& t : {Vector3d(0, 0, 0), Vector3d(2, 0, 0), Vector3d(0, 0, 1)}) {
        prism.vertices.push_back(t + Vector3d(0, y + y0, 0) + shift);
      }
    }
    prism.faces = {{0, 2, 1}, {3, 4, 5}, {0, 1, 4, 3}, {1, 2, 5, 4}, {0, 3, 5, 2}};
    prism.empty = false;
    ExpectPolygon(SlicePolyhedron(prism, MakeSectionPlane(Vector3d(0, -1, 0))),
                  {{0.3, -0.2}, {2.3, -0.2}, {0.3, 0.8}}, 1);
  }
}

TEST(SlicePolyhedron, MissesTouchesAndFaces) {
  const SectionPlane y_plane = MakeSectionPlane(Vector3d(0, -1, 0));  // y = 0
  // Entirely on one side: nothing.
  EXPECT_TRUE(SlicePolyhedron(Cuboid(Vector3d(-1, 0.5, -1), Vector3d(1, 2, 1)), y_plane).empty);
  EXPECT_TRUE(SlicePolyhedron(Cuboid(Vector3d(-1, -2, -1), Vector3d(1, -1e-3, 1)), y_plane).empty);
  // An empty polyhedron cuts to nothing.
  EXPECT_TRUE(SlicePolyhedron(geometry::ConvexPolyhedron{}, y_plane).empty);
  // A face in the plane is its own cut (from either side).
  ExpectPolygon(SlicePolyhedron(Cuboid(Vector3d(-1, 0, -0.5), Vector3d(2, 1, 1.5)), y_plane),
                {{-1, -0.5}, {2, -0.5}, {2, 1.5}, {-1, 1.5}}, 6);
  ExpectPolygon(SlicePolyhedron(Cuboid(Vector3d(0, -4, 0), Vector3d(1, 0, 1)), y_plane),
                {{0, 0}, {1, 0}, {1, 1}, {0, 1}}, 1);
  // Touching along an edge (x + y = 0 against the unit cube at the origin) or at a vertex
  // (x + y + z = 0): no area.
  const geometry::ConvexPolyhedron corner_cube = Cuboid(Vector3d(0, 0, 0), Vector3d(1, 1, 1));
  EXPECT_TRUE(SlicePolyhedron(corner_cube, MakeSectionPlane(Vector3d(1, 1, 0))).empty);
  EXPECT_TRUE(
      SlicePolyhedron(corner_cube, PlaneWithNormal(Vector3d(1, 1, 1), Vector3d::UnitZ())).empty);
}

// The zone's cut computed independently: each half-space (and box face) restricted to the
// plane is a half-plane in (s, z), intersected exactly by geometry::IntersectHalfPlanes.
geometry::ConvexPolygon ExactCut(const SpatialRotationZone& zone, const geometry::Box3& box,
                                 const SectionPlane& plane) {
  std::vector<geometry::HalfSpace> all = zone.half_spaces;
  for (int i = 0; i < 3; ++i) {
    all.push_back({Vector3d::Unit(i), box.max[i]});
    all.push_back({-Vector3d::Unit(i), -box.min[i]});
  }
  std::vector<geometry::HalfPlane> half_planes;
  for (const geometry::HalfSpace& h : all) {
    const Vector2d normal(h.normal.dot(plane.e_s), h.normal.dot(plane.e_z));
    if (normal.norm() == 0) {
      if (!(0 < h.offset)) return {};  // excludes the whole plane
      continue;                        // holds the whole plane
    }
    half_planes.push_back({normal, h.offset});
  }
  return geometry::IntersectHalfPlanes(half_planes, {Vector2d(-1, -1), Vector2d(1, 1)});
}

// The task's peg tilted by theta about y (leaning towards -x) in Whitney's two-point contact:
// l tan(theta) = 2R - r (cos + sec)(theta), bottom centre at (R - r cos(theta), 0, -l).
std::vector<double> TwoPointPose(const io::Task& task, double theta) {
  const double r = task.peg.radius, R = task.hole->radius;
  const double l = (2 * R - r * (std::cos(theta) + 1 / std::cos(theta))) / std::tan(theta);
  return {R - r * std::cos(theta), 0, -l, 0, -theta, 0};
}

io::Task LoadShippedTask(const char* name) {
  return io::LoadTask(std::string(FINEMOTION_SOURCE_DIR) + "/data/tasks/" + name);
}

TEST(SlicePolyhedron, ZoneCutsMatchTheExactPlanarIntersection) {
  const io::Task task = LoadShippedTask("cylinder_peg_in_hole.yaml");
  int compared = 0;
  for (const double theta : {0.1 * kDeg, 0.2 * kDeg, 0.3 * kDeg}) {
    for (const Vector3d& axis :
         {Vector3d(0, 0, 0), Vector3d(0, -1, 0), Vector3d(0.3, -1, 0), Vector3d(0, -1, 0.2)}) {
      const ContactReport report =
          MakeContactReport(task, TwoPointPose(task, theta), 1e-9, std::nullopt,
                            axis.norm() > 0 ? std::optional<Vector3d>(axis) : std::nullopt);
      ASSERT_TRUE(report.spatial_zones);
      const SpatialRotationZones& zones = *report.spatial_zones;
      const SectionPlane plane = MakeSectionPlane(zones.axis);
      for (const SpatialRotationZone* zone : {&zones.positive, &zones.negative}) {
        const SectionPolygon cut = SlicePolyhedron(zone->polyhedron, plane);
        const geometry::ConvexPolygon exact = ExactCut(*zone, zones.box, plane);
        EXPECT_EQ(cut.empty, exact.empty) << theta << " " << axis.transpose();
        if (cut.empty || exact.empty) continue;
        EXPECT_NEAR(cut.area, exact.area, kZoneAreaRelTol * exact.area);
        ++compared;
      }
    }
  }
  // Not wedged at these tilts (l > mu D): the clockwise zone is there every time.
  EXPECT_GE(compared, 12);
}

TEST(PegSilhouette, CylinderWithItsAxisInThePlaneIsItsRectangle) {
  const geometry::Peg peg{geometry::PegShape::kCylinder, 10e-3, 60e-3, 0.2};
  const SectionPlane plane = MakeSectionPlane(Vector3d(0, -1, 0));  // s = x
  for (const double theta : {0.0, 0.2 * kDeg, 30 * kDeg}) {
    const Vector3d c(1e-3, 4e-3, -5e-3);  // 4 mm off the plane: the projection is the same
    Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
    X.linear() = Eigen::AngleAxisd(-theta, Vector3d::UnitY()).toRotationMatrix();
    X.translation() = c;
    // Axis (-sin, 0, cos), its in-plane perpendicular (cos, 0, sin).
    const Vector2d b(c.x(), c.z()), p(-std::sin(theta), std::cos(theta)),
        u(std::cos(theta), std::sin(theta));
    const double r = peg.radius, L = peg.length;
    const std::vector<Vector2d> expected = {b - r * u, b + r * u, b + r * u + L * p,
                                            b - r * u + L * p};
    const std::vector<Vector2d> outline = PegSilhouette(peg, X, plane);
    ASSERT_EQ(outline.size(), 4u) << theta;
    for (const Vector2d& e : expected) {
      int matches = 0;
      for (const Vector2d& v : outline) matches += (v - e).norm() <= kOutlineTol;
      EXPECT_EQ(matches, 1) << theta << ": " << e.transpose();
    }
  }
}

TEST(PegSilhouette, CylinderSeenEndOnIsItsInscribedPolygon) {
  // Axis along the plane's normal: a disc of radius r, sampled at 256 points.
  const geometry::Peg peg{geometry::PegShape::kCylinder, 10e-3, 60e-3, 0.2};
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::AngleAxisd(kPi / 2, Vector3d::UnitX()).toRotationMatrix();  // axis -y
  X.translation() = Vector3d(2e-3, 0, 7e-3);
  const std::vector<Vector2d> outline = PegSilhouette(peg, X, MakeSectionPlane(Vector3d(0, -1, 0)));
  ASSERT_EQ(outline.size(), 256u);
  double twice_area = 0;
  for (std::size_t i = 0; i < outline.size(); ++i) {
    EXPECT_NEAR((outline[i] - Vector2d(2e-3, 7e-3)).norm(), peg.radius, kOutlineTol);
    const Vector2d& a = outline[i];
    const Vector2d& b = outline[(i + 1) % outline.size()];
    twice_area += a.x() * b.y() - a.y() * b.x();
  }
  const double inscribed = 128 * peg.radius * peg.radius * std::sin(2 * kPi / 256);
  EXPECT_NEAR(twice_area / 2, inscribed, 1e-12 * inscribed);
}

TEST(PegSilhouette, BoxTurnedAboutItsAxisIsWiderByItsDiagonal) {
  const geometry::Peg peg{geometry::PegShape::kBox, 10e-3, 60e-3, 0.2};
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::AngleAxisd(kPi / 4, Vector3d::UnitZ()).toRotationMatrix();
  const std::vector<Vector2d> outline = PegSilhouette(peg, X, MakeSectionPlane(Vector3d(0, 1, 0)));
  const double w = peg.radius * std::sqrt(2.0);
  ASSERT_EQ(outline.size(), 4u);
  for (const Vector2d& e :
       {Vector2d(-w, 0), Vector2d(w, 0), Vector2d(w, peg.length), Vector2d(-w, peg.length)}) {
    int matches = 0;
    for (const Vector2d& v : outline) matches += (v - e).norm() <= kOutlineTol;
    EXPECT_EQ(matches, 1) << e.transpose();
  }
}

Vector2d Turn(const Vector2d& v, double angle) {
  return {std::cos(angle) * v.x() - std::sin(angle) * v.y(),
          std::sin(angle) * v.x() + std::cos(angle) * v.y()};
}

TEST(ProjectedConeEdges, InPlaneOutOfPlaneAndEndOn) {
  const SectionPlane plane = MakeSectionPlane(Vector3d(0, -1, 0));  // s = x, normal -y
  const double phi = std::atan(0.3);
  // Four edges, two in the plane at +-phi about the axis n = (-1, 0, 0), two out of it that
  // project onto n: the wedge is +-phi about (-1, 0).
  const Vector3d n(-1, 0, 0);
  const std::vector<Vector3d> four = {
      n + std::tan(phi) * Vector3d(0, 0, 1), n - std::tan(phi) * Vector3d(0, 0, 1),
      n + std::tan(phi) * Vector3d(0, 1, 0), n - std::tan(phi) * Vector3d(0, 1, 0)};
  const std::vector<Vector2d> wedge = ProjectedConeEdges(four, plane);
  ASSERT_EQ(wedge.size(), 2u);
  // Counter-clockwise from the first to the second: about (-1, 0) the first is turned -phi.
  EXPECT_NEAR((wedge[0] - Turn(Vector2d(-1, 0), -phi)).norm(), 0, 1e-15);
  EXPECT_NEAR((wedge[1] - Turn(Vector2d(-1, 0), phi)).norm(), 0, 1e-15);

  // A circular cone whose axis leans out of the plane by beta projects to the wedge of
  // half-angle psi with sin(psi) = sin(phi) / cos(beta) about the axis's projection (the
  // planes through the normal tangent to the cone). 4096 inscribed edges come within
  // phi (1 - cos(pi / 4096)) of it.
  const double beta = 40 * kDeg;
  FrictionCone cone;
  cone.axis = Vector3d(std::cos(beta), -std::sin(beta), 0);
  cone.half_angle = phi;
  const std::vector<Vector2d> leaning =
      ProjectedConeEdges(PolyhedralConeEdges(cone, 4096, ConeFit::kInscribed), plane);
  ASSERT_EQ(leaning.size(), 2u);
  const double psi = std::asin(std::sin(phi) / std::cos(beta));
  EXPECT_NEAR(std::atan2(leaning[0].y(), leaning[0].x()), -psi, 1e-7);
  EXPECT_NEAR(std::atan2(leaning[1].y(), leaning[1].x()), psi, 1e-7);

  // A cone holding the normal direction (leaning further than 90 deg - phi) covers more than
  // a half-plane: no edges. So does one made only of edges along the normal.
  cone.axis = Vector3d(std::cos(80 * kDeg), -std::sin(80 * kDeg), 0);
  EXPECT_TRUE(
      ProjectedConeEdges(PolyhedralConeEdges(cone, 8, ConeFit::kCircumscribed), plane).empty());
  EXPECT_TRUE(ProjectedConeEdges({Vector3d(0, 1, 0), Vector3d(0, -2, 0)}, plane).empty());
}

// Pixel position of a section point in the 700 x 700 figure: the same axes as the figure.
Vector2d Pixel(const io::Task& task, const Vector2d& section_point) {
  const geometry::Box2 box = ContactZoneBox(task);
  io::SvgWriter writer(700, 700);
  const io::SvgPlot plot(writer, io::PlotAxis{box.min.x(), box.max.x(), 1e3, ""},
                         io::PlotAxis{box.min.y(), box.max.y(), 1e3, ""}, "");
  return plot.ToPixel(section_point.x(), section_point.y());
}

std::vector<Vector2d> PolygonPoints(const tinyxml2::XMLElement* polygon) {
  std::vector<Vector2d> points;
  std::istringstream in(polygon->Attribute("points"));
  double x = 0, y = 0;
  char comma = 0;
  while (in >> x >> comma >> y) points.emplace_back(x, y);
  return points;
}

int CountPolygons(const tinyxml2::XMLDocument& doc, const char* stroke) {
  int count = 0;
  for (const auto* p : test_support::Elements(doc, "polygon")) {
    count += std::string(p->Attribute("stroke")) == stroke;
  }
  return count;
}

void ExpectFinite(const std::string& svg) {
  EXPECT_EQ(svg.find("nan"), std::string::npos);
  EXPECT_EQ(svg.find("inf"), std::string::npos);
}

constexpr const char* kCcwStroke = "#2166ac";
constexpr const char* kCwStroke = "#b2182b";

TEST(SpatialContactSvg, TwoPointCylinderReadsLikeFigure4) {
  const io::Task task = LoadShippedTask("cylinder_peg_in_hole.yaml");
  const double theta = 0.2 * kDeg;
  const ContactReport report = MakeContactReport(task, TwoPointPose(task, theta), 1e-9);
  ASSERT_EQ(report.contacts.size(), 2u);
  const std::string svg = ContactReportSvg(report, task);
  ExpectFinite(svg);
  const auto doc = test_support::ParseXml(svg);
  // One marker per contact, each where its contact projects: the mouth edge at (-R, 0), the
  // bottom rim on the wall at (R, -l + r sin(theta)) (s along +x for this tilt).
  const auto circles = test_support::Elements(*doc, "circle");
  ASSERT_EQ(circles.size(), 2u);
  const double r = task.peg.radius, R = task.hole->radius;
  const double l = -TwoPointPose(task, theta)[2];
  for (const Vector2d& expected : {Vector2d(-R, 0), Vector2d(R, -l + r * std::sin(theta))}) {
    const Vector2d px = Pixel(task, expected);
    int matches = 0;
    for (const auto* c : circles) {
      matches +=
          (Vector2d(c->DoubleAttribute("cx"), c->DoubleAttribute("cy")) - px).norm() <= kPixelTol;
      EXPECT_STREQ(c->Attribute("fill"), "none");  // hollow
    }
    EXPECT_EQ(matches, 1) << expected.transpose();
  }
  // Not wedged (l > mu D): only the clockwise zone, which turns the peg back upright.
  EXPECT_EQ(CountPolygons(*doc, kCcwStroke), 0);
  EXPECT_EQ(CountPolygons(*doc, kCwStroke), 1);
  EXPECT_NE(svg.find("Z+ empty"), std::string::npos);
  EXPECT_NE(svg.find("cw zone Z-"), std::string::npos);
  EXPECT_NE(svg.find("s [mm] along (1, 0, 0)"), std::string::npos);
  EXPECT_NE(svg.find("z [mm]"), std::string::npos);
  // Both contacts lie in the plane: no distance labels.
  EXPECT_EQ(svg.find("labels:"), std::string::npos);
  // The hole part's section: the bore's walls at s = +-R down to the bottom.
  bool bore = false;
  for (const auto* p : test_support::Elements(*doc, "polygon")) {
    int corners = 0;
    for (const Vector2d& v : PolygonPoints(p)) {
      for (const Vector2d& e : {Vector2d(R, -task.hole->depth), Vector2d(-R, -task.hole->depth)}) {
        corners += (v - Pixel(task, e)).norm() <= kPixelTol;
      }
    }
    bore = bore || corners == 2;
  }
  EXPECT_TRUE(bore);
}

TEST(SpatialContactSvg, WedgedPegHasBothZonesEmpty) {
  // 0.5 deg: the contacts are l = 4.58 mm apart in depth, l < mu D = 6.01 mm: wedged.
  const io::Task task = LoadShippedTask("cylinder_peg_in_hole.yaml");
  const ContactReport report = MakeContactReport(task, TwoPointPose(task, 0.5 * kDeg), 1e-9);
  const std::string svg = ContactReportSvg(report, task);
  ExpectFinite(svg);
  const auto doc = test_support::ParseXml(svg);
  EXPECT_EQ(test_support::Elements(*doc, "circle").size(), 2u);
  EXPECT_EQ(CountPolygons(*doc, kCcwStroke), 0);
  EXPECT_EQ(CountPolygons(*doc, kCwStroke), 0);
  EXPECT_NE(svg.find("Z+ empty"), std::string::npos);
  EXPECT_NE(svg.find("Z- empty"), std::string::npos);
}

TEST(SpatialContactSvg, OffPlaneContactsAreLabelledWithTheirDistance) {
  // The same two-point pose with the moment axis x: the section is the y-z plane and both
  // contacts (at x = +-R) lie R off it, on either side.
  const io::Task task = LoadShippedTask("cylinder_peg_in_hole.yaml");
  const ContactReport report = MakeContactReport(task, TwoPointPose(task, 0.2 * kDeg), 1e-9,
                                                 std::nullopt, Vector3d(1, 0, 0));
  const std::string svg = ContactReportSvg(report, task);
  ExpectFinite(svg);
  const auto doc = test_support::ParseXml(svg);
  EXPECT_EQ(test_support::Elements(*doc, "circle").size(), 2u);
  EXPECT_NE(svg.find("+10.02 mm"), std::string::npos);
  EXPECT_NE(svg.find("-10.02 mm"), std::string::npos);
  EXPECT_NE(svg.find("labels: signed distance from the plane"), std::string::npos);
  // The wall contact's normal is -x, along the view: its cone projects to a half-plane.
  EXPECT_NE(svg.find("cone end-on"), std::string::npos);
}

TEST(SpatialContactSvg, SquareHoleCutAcrossItsDiagonalAndAPlate) {
  // A hand-made report (the square hole and the plate have no exact contact model here yet):
  // a box peg resting upright on the hole bottom, yawed 45 deg with the moment axis (1, 1, 0),
  // so the section runs along the square bore's diagonal, where the bore is R sqrt(2) wide.
  const io::Task box_task = LoadShippedTask("box_peg_in_hole.yaml");
  const double R = box_task.hole->radius, D = box_task.hole->depth;
  ContactReport report;
  report.dimension = 3;
  report.source = box_task.source;
  report.mu = box_task.friction.high;
  report.X_HP.linear() = Eigen::AngleAxisd(kPi / 4, Vector3d::UnitZ()).toRotationMatrix();
  report.X_HP.translation() = Vector3d(0, 0, -D);
  const double w = box_task.peg.radius * std::sqrt(2.0);
  for (const Vector3d& corner : {Vector3d(w, 0, -D), Vector3d(0, w, -D), Vector3d(-w, 0, -D)}) {
    ContactPoint c;
    c.p_HC = corner;
    c.nhat_H = Vector3d::UnitZ();
    c.peg_feature = "peg.corner";
    c.hole_feature = "hole.bottom";
    report.contacts.push_back(c);
  }
  report.state = ClassifyContacts(report.contacts, 3);
  const geometry::Box2 b2 = ContactZoneBox(box_task);
  const geometry::Box3 box{Vector3d(b2.min.x(), b2.min.x(), b2.min.y()),
                           Vector3d(b2.max.x(), b2.max.x(), b2.max.y())};
  report.spatial_zones =
      CalcSpatialRotationZones(report.contacts, report.mu, 0, Vector3d(1, 1, 0), box);
  std::string svg = ContactReportSvg(report, box_task);
  ExpectFinite(svg);
  auto doc = test_support::ParseXml(svg);
  EXPECT_EQ(test_support::Elements(*doc, "circle").size(), 3u);
  // The plane's normal is (1, 1, 0) / sqrt(2): the corners at (w, 0) and (0, w) lie
  // w / sqrt(2) = r in front of it, the one at (-w, 0) as far behind.
  EXPECT_NE(svg.find("+10 mm"), std::string::npos);
  EXPECT_NE(svg.find("-10 mm"), std::string::npos);
  const double d = R * std::sqrt(2.0);
  // Whether some polygon has every corner among its vertices (a profile without chamfer
  // repeats the mouth corners, so each corner is looked for, not counted).
  const auto has_corners = [&](const tinyxml2::XMLDocument& document, const io::Task& task,
                               const std::vector<Vector2d>& corners) {
    for (const auto* p : test_support::Elements(document, "polygon")) {
      const std::vector<Vector2d> points = PolygonPoints(p);
      const bool all = std::all_of(corners.begin(), corners.end(), [&](const Vector2d& e) {
        return std::any_of(points.begin(), points.end(), [&](const Vector2d& v) {
          return (v - Pixel(task, e)).norm() <= kPixelTol;
        });
      });
      if (all) return true;
    }
    return false;
  };
  EXPECT_TRUE(has_corners(*doc, box_task, {{d, -D}, {-d, -D}, {d, 0}, {-d, 0}}));
  // Zones for a flat face on the bottom with moment about a horizontal axis: both exist.
  EXPECT_EQ(CountPolygons(*doc, kCcwStroke) + CountPolygons(*doc, kCwStroke), 2);

  // The plate of the stacking task: its section is the rectangle [-R, R] x [-depth, 0].
  const io::Task plate_task = LoadShippedTask("stacking.yaml");
  report.source = plate_task.source;
  report.X_HP = Eigen::Isometry3d::Identity();
  report.spatial_zones.reset();
  report.contacts.clear();
  report.state = ClassifyContacts(report.contacts, 3);
  svg = ContactReportSvg(report, plate_task);
  ExpectFinite(svg);
  doc = test_support::ParseXml(svg);
  EXPECT_TRUE(test_support::Elements(*doc, "circle").empty());
  const double Rp = plate_task.base->radius, Dp = plate_task.base->depth;
  EXPECT_TRUE(has_corners(*doc, plate_task, {{-Rp, -Dp}, {Rp, -Dp}, {Rp, 0}, {-Rp, 0}}));
  EXPECT_EQ(CountPolygons(*doc, kCcwStroke) + CountPolygons(*doc, kCwStroke), 0);
}

}  // namespace
}  // namespace finemotion::contact
