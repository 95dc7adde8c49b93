#include "geometry/convex_region.h"

#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <CGAL/Gmpq.h>
#include <CGAL/Simple_cartesian.h>

#include <algorithm>
#include <cmath>

#include "geometry/demand.h"

namespace finemotion::geometry {
namespace {

using Kernel = CGAL::Exact_predicates_exact_constructions_kernel;
using FT = Kernel::FT;
using Point = Kernel::Point_2;

// normal . p - offset, exactly.
FT Value(const HalfPlane& h, const Point& p) {
  return FT(h.normal.x()) * p.x() + FT(h.normal.y()) * p.y() - FT(h.offset);
}

// Sutherland-Hodgman against one half-plane, on a convex polygon: exact, so a vertex on the
// line is on it, not a rounding error away.
std::vector<Point> Clip(const std::vector<Point>& polygon, const HalfPlane& h) {
  std::vector<Point> out;
  const std::size_t n = polygon.size();
  for (std::size_t i = 0; i < n; ++i) {
    const Point& p = polygon[i];
    const Point& q = polygon[(i + 1) % n];
    const FT vp = Value(h, p);
    const FT vq = Value(h, q);
    if (vp < 0) out.push_back(p);
    if ((vp < 0 && vq > 0) || (vp > 0 && vq < 0)) {
      const FT t = vp / (vp - vq);
      out.emplace_back(p.x() + t * (q.x() - p.x()), p.y() + t * (q.y() - p.y()));
    }
  }
  return out;
}

// The intersection of the half-planes (non-empty or not) is unbounded iff a direction d != 0
// has normal . d <= 0 for all of them; the extreme such directions are perpendicular to some
// normal, so testing those candidates decides it exactly.
bool Unbounded(const std::vector<HalfPlane>& half_planes) {
  if (half_planes.empty()) return true;
  for (const HalfPlane& candidate : half_planes) {
    for (int sign : {1, -1}) {
      const FT dx = FT(-candidate.normal.y()) * sign;
      const FT dy = FT(candidate.normal.x()) * sign;
      bool recedes = true;
      for (const HalfPlane& h : half_planes) {
        if (FT(h.normal.x()) * dx + FT(h.normal.y()) * dy > 0) {
          recedes = false;
          break;
        }
      }
      if (recedes) return true;
    }
  }
  return false;
}

}  // namespace

ConvexPolygon IntersectHalfPlanes(const std::vector<HalfPlane>& half_planes, const Box2& box) {
  FM_DEMAND(box.min.allFinite() && box.max.allFinite() && (box.min.array() < box.max.array()).all(),
            "the clipping box needs finite min < max");
  for (const HalfPlane& h : half_planes) {
    FM_DEMAND(h.normal.allFinite() && std::isfinite(h.offset), "non-finite half-plane");
    FM_DEMAND(h.normal.squaredNorm() > 0, "a half-plane needs a non-zero normal");
  }
  std::vector<Point> polygon = {Point(box.min.x(), box.min.y()), Point(box.max.x(), box.min.y()),
                                Point(box.max.x(), box.max.y()), Point(box.min.x(), box.max.y())};
  for (const HalfPlane& h : half_planes) {
    polygon = Clip(polygon, h);
    if (polygon.size() < 3) break;
  }

  // Drop repeated and collinear vertices (a half-plane through a vertex leaves both).
  std::vector<Point> clean;
  for (std::size_t i = 0; i < polygon.size() && polygon.size() >= 3; ++i) {
    const Point& prev = polygon[(i + polygon.size() - 1) % polygon.size()];
    const Point& next = polygon[(i + 1) % polygon.size()];
    if (polygon[i] == prev) continue;
    if (CGAL::orientation(prev, polygon[i], next) == CGAL::COLLINEAR) continue;
    clean.push_back(polygon[i]);
  }

  ConvexPolygon result;
  FT area2 = 0;
  for (std::size_t i = 0; i < clean.size(); ++i) {
    const Point& p = clean[i];
    const Point& q = clean[(i + 1) % clean.size()];
    area2 += p.x() * q.y() - q.x() * p.y();
  }
  result.empty = clean.size() < 3 || area2 <= 0;
  if (!result.empty) {
    result.area = CGAL::to_double(area2 / 2);
    for (const Point& p : clean)
      result.vertices.emplace_back(CGAL::to_double(p.x()), CGAL::to_double(p.y()));
  }
  result.bounded = !Unbounded(half_planes);
  return result;
}

bool SatisfiesAll(const std::vector<HalfPlane>& half_planes, const Eigen::Vector2d& point) {
  const Point p(point.x(), point.y());
  for (const HalfPlane& h : half_planes) {
    if (!(Value(h, p) < 0)) return false;
  }
  return true;
}

namespace {

// Plain exact rationals for 3D: clipping builds every point on the planes it cuts, so the
// lazy kernel's interval filter can never decide "on the plane" and re-evaluates deep
// construction DAGs; plain Gmpq is several times faster here, and just as exact.
using K3 = CGAL::Simple_cartesian<CGAL::Gmpq>;
using FT3 = K3::FT;
using Point3 = K3::Point_3;
using Face = std::vector<Point3>;

FT3 Value(const HalfSpace& h, const Point3& p) {
  return FT3(h.normal.x()) * p.x() + FT3(h.normal.y()) * p.y() + FT3(h.normal.z()) * p.z() -
         FT3(h.offset);
}

// The box as six faces, each counter-clockwise seen from outside.
std::vector<Face> BoxFaces(const Box3& b) {
  const auto P = [&](int i, int j, int k) {
    return Point3(i ? b.max.x() : b.min.x(), j ? b.max.y() : b.min.y(), k ? b.max.z() : b.min.z());
  };
  return {{P(0, 0, 0), P(0, 1, 0), P(1, 1, 0), P(1, 0, 0)},   // z = min, outward -z
          {P(0, 0, 1), P(1, 0, 1), P(1, 1, 1), P(0, 1, 1)},   // z = max
          {P(0, 0, 0), P(1, 0, 0), P(1, 0, 1), P(0, 0, 1)},   // y = min
          {P(0, 1, 0), P(0, 1, 1), P(1, 1, 1), P(1, 1, 0)},   // y = max
          {P(0, 0, 0), P(0, 0, 1), P(0, 1, 1), P(0, 1, 0)},   // x = min
          {P(1, 0, 0), P(1, 1, 0), P(1, 1, 1), P(1, 0, 1)}};  // x = max
}

// The cap a cut leaves: the points on the plane, ordered counter-clockwise seen from the
// side the normal points to (outside the kept part). They are the vertices of a convex
// polygon; it is projected along the normal's largest axis (exact), sorted by angle about
// its centroid with exact orientation tests, and lifted back.
Face OrderCap(std::vector<Point3> points, const HalfSpace& h) {
  std::vector<Point3> unique;
  for (const Point3& p : points) {
    if (std::find(unique.begin(), unique.end(), p) == unique.end()) unique.push_back(p);
  }
  if (unique.size() < 3) return {};
  int drop = 0;
  h.normal.cwiseAbs().maxCoeff(&drop);
  using Point2 = K3::Point_2;
  const auto project = [drop](const Point3& p) {
    return drop == 0   ? Point2(p.y(), p.z())
           : drop == 1 ? Point2(p.z(), p.x())
                       : Point2(p.x(), p.y());
  };
  FT3 cx = 0, cy = 0;
  for (const Point3& p : unique) {
    cx += project(p).x();
    cy += project(p).y();
  }
  const Point2 c(cx / static_cast<int>(unique.size()), cy / static_cast<int>(unique.size()));
  const auto upper = [&c](const Point2& p) {
    return p.y() > c.y() || (p.y() == c.y() && p.x() > c.x());
  };
  std::sort(unique.begin(), unique.end(), [&](const Point3& a3, const Point3& b3) {
    const Point2 a = project(a3), b = project(b3);
    if (upper(a) != upper(b)) return upper(a);
    return CGAL::orientation(c, a, b) == CGAL::LEFT_TURN;
  });
  // Counter-clockwise in the projection is counter-clockwise seen from +axis(drop); flip when
  // the normal points the other way.
  if (h.normal[drop] < 0) std::reverse(unique.begin(), unique.end());
  return unique;
}

std::vector<Face> ClipPolyhedron(const std::vector<Face>& faces, const HalfSpace& h) {
  std::vector<Face> out;
  std::vector<Point3> cap;
  for (const Face& face : faces) {
    Face clipped;
    const std::size_t n = face.size();
    for (std::size_t i = 0; i < n; ++i) {
      const Point3& p = face[i];
      const Point3& q = face[(i + 1) % n];
      const FT3 vp = Value(h, p);
      const FT3 vq = Value(h, q);
      if (vp <= 0) clipped.push_back(p);
      if (vp == 0) cap.push_back(p);
      if ((vp < 0 && vq > 0) || (vp > 0 && vq < 0)) {
        const FT3 t = vp / (vp - vq);
        const Point3 x(p.x() + t * (q.x() - p.x()), p.y() + t * (q.y() - p.y()),
                       p.z() + t * (q.z() - p.z()));
        clipped.push_back(x);
        cap.push_back(x);
      }
    }
    // A face lying in the plane itself is replaced by the cap.
    bool all_on_plane = !clipped.empty();
    for (const Point3& p : clipped) all_on_plane = all_on_plane && Value(h, p) == 0;
    if (clipped.size() >= 3 && !all_on_plane) out.push_back(std::move(clipped));
  }
  Face ordered = OrderCap(std::move(cap), h);
  if (ordered.size() >= 3 && !out.empty()) out.push_back(std::move(ordered));
  return out;
}

bool UnboundedCone(const std::vector<HalfSpace>& half_spaces) {
  // The recession cone {d : n . d <= 0 for all} is non-trivial iff one of these candidates is
  // in it: an extreme ray lies on two independent planes n_i . d = n_j . d = 0 (d parallel
  // to n_i x n_j), and a cone with a line through 0 contains a direction perpendicular to
  // every normal (n_i x n_j, or n_i x e_k when all normals are parallel).
  if (half_spaces.empty()) return true;
  using Vec = K3::Vector_3;
  const auto vec = [](const Eigen::Vector3d& v) { return Vec(v.x(), v.y(), v.z()); };
  std::vector<Vec> candidates;
  for (std::size_t i = 0; i < half_spaces.size(); ++i) {
    const Vec ni = vec(half_spaces[i].normal);
    for (std::size_t j = i + 1; j < half_spaces.size(); ++j) {
      candidates.push_back(CGAL::cross_product(ni, vec(half_spaces[j].normal)));
    }
    for (const Vec& e : {Vec(1, 0, 0), Vec(0, 1, 0), Vec(0, 0, 1)}) {
      candidates.push_back(CGAL::cross_product(ni, e));
    }
  }
  for (const Vec& d : candidates) {
    if (d == CGAL::NULL_VECTOR) continue;
    for (int sign : {1, -1}) {
      bool recedes = true;
      for (const HalfSpace& h : half_spaces) {
        if (vec(h.normal) * d * sign > 0) {
          recedes = false;
          break;
        }
      }
      if (recedes) return true;
    }
  }
  return false;
}

}  // namespace

ConvexPolyhedron IntersectHalfSpaces(const std::vector<HalfSpace>& half_spaces, const Box3& box) {
  FM_DEMAND(box.min.allFinite() && box.max.allFinite() && (box.min.array() < box.max.array()).all(),
            "the clipping box needs finite min < max");
  ConvexPolyhedron result;
  std::vector<HalfSpace> proper;
  for (const HalfSpace& h : half_spaces) {
    FM_DEMAND(h.normal.allFinite() && std::isfinite(h.offset), "non-finite half-space");
    if (h.normal.squaredNorm() == 0) {
      if (!(0 < h.offset)) return result;  // 0 < offset fails everywhere: empty
      continue;                            // holds everywhere
    }
    proper.push_back(h);
  }
  std::vector<Face> faces = BoxFaces(box);
  for (const HalfSpace& h : proper) {
    faces = ClipPolyhedron(faces, h);
    if (faces.size() < 4) break;
  }
  result.bounded = !UnboundedCone(proper);
  if (faces.size() < 4) return result;

  // Volume by the divergence theorem over fan triangles, exactly.
  FT3 six_volume = 0;
  for (const Face& f : faces) {
    for (std::size_t i = 1; i + 1 < f.size(); ++i) {
      six_volume +=
          CGAL::determinant(f[0] - CGAL::ORIGIN, f[i] - CGAL::ORIGIN, f[i + 1] - CGAL::ORIGIN);
    }
  }
  if (!(six_volume > 0)) return result;
  result.empty = false;
  result.volume = CGAL::to_double(six_volume / 6);
  std::vector<Point3> unique;
  for (const Face& f : faces) {
    std::vector<int> indices;
    for (const Point3& p : f) {
      auto it = std::find(unique.begin(), unique.end(), p);
      if (it == unique.end()) {
        unique.push_back(p);
        it = unique.end() - 1;
      }
      const int index = static_cast<int>(it - unique.begin());
      if (indices.empty() || indices.back() != index) indices.push_back(index);
    }
    if (indices.size() >= 3) result.faces.push_back(std::move(indices));
  }
  for (const Point3& p : unique) {
    result.vertices.emplace_back(CGAL::to_double(p.x()), CGAL::to_double(p.y()),
                                 CGAL::to_double(p.z()));
  }
  return result;
}

bool SatisfiesAll(const std::vector<HalfSpace>& half_spaces, const Eigen::Vector3d& point) {
  const Point3 p(point.x(), point.y(), point.z());
  for (const HalfSpace& h : half_spaces) {
    if (!(Value(h, p) < 0)) return false;
  }
  return true;
}

}  // namespace finemotion::geometry
