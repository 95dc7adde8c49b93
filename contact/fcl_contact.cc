#include "contact/fcl_contact.h"

#include <fcl/geometry/bvh/BVH_model.h>
#include <fcl/math/bv/OBBRSS.h>
#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/collision_object.h>
#include <fcl/narrowphase/distance.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <map>
#include <memory>
#include <numeric>
#include <set>
#include <span>
#include <stdexcept>
#include <string>
#include <unordered_map>
#include <unordered_set>
#include <utility>
#include <vector>

#include "contact/analytic_contact.h"
#include "geometry/demand.h"

namespace finemotion::contact {
namespace {

using Eigen::Isometry3d;
using Eigen::Matrix3d;
using Eigen::Vector3d;
using Bvh = fcl::BVHModel<fcl::OBBRSSd>;

// Two faces whose normals differ by less than this (rad) are coplanar: the two triangles of
// a planar quad agree to ~1e-16 in double, but to ~4e-6 once an STL file has rounded the
// corners to float (1e-9 m on 0.25 mm facets); a 256-gon folds by 2.5e-2.
constexpr double kFlatFold = 1e-5;
// A vertex's neighbour counts as deeper only when it lies deeper by more than this fraction
// of its distance (rad): neighbours level to float rounding of STL coordinates tie.
constexpr double kTieAngle = 1e-5;
// A point this close (m) to a sharp edge's plane lies on it: far below any physical length,
// far above the rounding of points clipped by several planes on centimetre parts.
constexpr double kOnPlane = 1e-10;
// Level points of a face closer together than this (m) are one point (the same corner
// found on several triangles), farther apart a segment or polygon of contact.
constexpr double kSamePoint = 1e-10;
// Slack on the normal-cone tests of edges (a cosine): a common normal exactly along a face's
// normal (an edge lying in a face's plane) still counts.
constexpr double kConeSlack = 1e-9;
// Segment parameters this close to 0 or 1 are at the segment's end: the end vertex's own
// tests apply (vertex-face, or the vertex's normal cone).
constexpr double kParamEnd = 1e-9;
// Edges whose directions have a sine below this are parallel: their common normal is
// undefined and their contact is their end vertices'.
constexpr double kParallelSine = 1e-9;
// Closest points nearer than this (m) touch: the direction between them is noise, and the
// contact is found over the faces on either side.
constexpr double kTouching = 1e-13;
// Neighbouring feature-pair contacts are linked when closer than this many local edge
// spacings: every face in range gives one, so consecutive ones along a tessellated contact
// are one facet apart; the peg's and the hole's facets differ in size, and a face whose
// deepest point lies on a sharp boundary gives none, leaving two.
constexpr double kLinkSpacings = 2.5;
// On a curved face or curve, a level set narrower than this many link radii is the tie of
// two neighbouring facets of a symmetric tessellation, not a ring or arc of contact.
constexpr double kCurvedLevelLinks = 4.0;
// Points of a face-to-face contact kept per face beyond its deepest: enough for the face's
// points together to span the contact polygon, few enough to keep clustering cheap.
constexpr int kExtraFacePoints = 2;
// A local minimum merges into a deeper neighbour unless it lies this many tessellation
// tolerances below the saddle between them: ripples of a tessellated smooth contact reach
// about one tolerance (peg and hole together).
constexpr double kPersistenceTolerances = 2.0;
// The bounding-volume test keeps a pair whose volumes are within the margin plus this
// (m), so that rounding in FCL's RSS distance never drops a pair just inside the margin.
constexpr double kBroadphaseSlack = 1e-9;
// FCL collision request size for MeshesIntersect: one contact answers the question.
constexpr int kOneContact = 1;

enum class FeatureKind { kPatch, kCurve, kCorner };

struct Feature {
  FeatureKind kind = FeatureKind::kPatch;
  bool flat = false;  // patch: planar; curve: straight; corner: false
};

struct Edge {
  int v0 = 0;  // v0 -> v1 is the edge's direction in face f0, v1 -> v0 in f1
  int v1 = 0;
  int f0 = -1;
  int f1 = -1;
  bool flat = false;               // coplanar faces
  bool convex = false;             // the solid's interior angle at the edge is below 180 deg
  bool sharp = false;              // fold above sharp_edge_angle: a feature curve
  Vector3d t0 = Vector3d::Zero();  // unit, in f0's plane, perpendicular to the edge, into f0
  Vector3d t1 = Vector3d::Zero();  // the same for f1
  double scale = 0;                // m: local edge spacing (shortest edge of f0 and f1)
  int feature = -1;
  std::string name;
};

// How a face's region (its prism: the points whose foot on the face's plane lies on the
// face) ends at one of its edges.
enum class Bound {
  kSmooth,        // a coplanar or smooth neighbour continues it: a deepest point on this
                  // side is the neighbour's as much (prisms of a smooth fold leave a gap of
                  // t fold at distance t, or overlap, which changes a gap by t fold^2 / 8)
  kSharpConvex,   // beyond it the edge is the feature, so a deepest point on this side is
                  // the edge's contact, not the face's
  kSharpConcave,  // bounds the prism in front of the face only: behind it lies the
                  // material of both faces
};

// A half-space bounding the region over a face: normal . (x - point) >= 0.
struct RegionPlane {
  Vector3d normal = Vector3d::Zero();
  Vector3d point = Vector3d::Zero();
  Bound bound = Bound::kSmooth;
};

// One mesh with everything the queries need, in the mesh's own frame.
struct MeshData {
  TriangleMesh mesh;
  std::shared_ptr<Bvh> bvh;
  std::vector<Vector3d> face_normal;
  std::vector<std::array<int, 3>> face_edges;  // edge k joins triangle corners k and k + 1
  std::vector<std::array<RegionPlane, 3>> region;
  std::vector<std::array<bool, 3>> corner_on_sharp;  // the face's vertex k is on a sharp
                                                     // convex edge (of any face)
  std::vector<double> face_scale;
  std::vector<int> face_feature;
  std::vector<std::string> face_name;
  std::vector<Edge> edges;
  std::vector<std::vector<int>> neighbours;      // per vertex
  std::vector<std::vector<int>> sharp_edges_at;  // per vertex: its sharp edges
  std::vector<double> vertex_scale;
  std::vector<int> vertex_feature;
  std::vector<std::string> vertex_name;
  std::vector<Feature> features;
  double tessellation_tolerance = 0;  // estimate from the smooth folds
  double flatness = 0;  // m: largest departure of a planar patch's vertices from its plane
};

int FindRoot(std::vector<int>& parent, int i) {
  while (parent[i] != i) {
    parent[i] = parent[parent[i]];
    i = parent[i];
  }
  return i;
}

// The parametric name of an edge between faces named a and b (AnalyticContact's names).
std::string CurveName(const std::string& prefix, std::string a, std::string b) {
  if (a > b) std::swap(a, b);
  static const std::map<std::pair<std::string, std::string>, std::string> kNames = {
      {{"hole.top", "hole.wall"}, "hole.edge.mouth"},
      {{"hole.chamfer", "hole.wall"}, "hole.edge.mouth"},
      {{"hole.chamfer", "hole.top"}, "hole.edge.chamfer"},
      {{"hole.bottom", "hole.wall"}, "hole.edge.bottom"},
      {{"peg.face.bottom", "peg.side"}, "peg.rim.bottom"},
      {{"peg.face.top", "peg.side"}, "peg.rim.top"},
      {{"peg.side", "peg.side"}, "peg.edge.side"},
  };
  const auto it = kNames.find({a, b});
  return it != kNames.end() ? it->second : prefix + ".edge";
}

std::string CornerName(const std::string& prefix, const std::set<std::string>& faces) {
  auto has = [&](const char* name) { return faces.count(name) > 0; };
  if (has("peg.face.bottom")) return "peg.corner.bottom";
  if (has("peg.face.top")) return "peg.corner.top";
  if (has("hole.top") && has("hole.chamfer")) return "hole.corner.chamfer";
  if (has("hole.wall") && (has("hole.top") || has("hole.chamfer"))) return "hole.corner.mouth";
  if (has("hole.bottom")) return "hole.corner.bottom";
  return prefix + ".corner";
}

MeshData BuildMeshData(const TriangleMesh& mesh, const std::string& prefix,
                       const FclContactOptions& options) {
  MeshData data;
  data.mesh = mesh;
  const bool named = !mesh.triangle_features.empty();
  const std::string anonymous = prefix + ".mesh";
  const int num_faces = static_cast<int>(mesh.triangles.size());
  const int num_vertices = static_cast<int>(mesh.vertices.size());
  auto vertex = [&](int i) -> const Vector3d& { return mesh.vertices[i]; };

  data.face_normal.resize(num_faces);
  data.face_scale.resize(num_faces);
  data.face_edges.resize(num_faces);
  for (int f = 0; f < num_faces; ++f) {
    const auto& t = mesh.triangles[f];
    data.face_normal[f] =
        (vertex(t[1]) - vertex(t[0])).cross(vertex(t[2]) - vertex(t[0])).normalized();
    data.face_scale[f] =
        std::min({(vertex(t[1]) - vertex(t[0])).norm(), (vertex(t[2]) - vertex(t[1])).norm(),
                  (vertex(t[0]) - vertex(t[2])).norm()});
  }

  // Edges from half-edges; DescribeMeshDefect guaranteed each appears once each way.
  std::map<std::pair<int, int>, int> edge_of;  // (min, max) vertex -> edge index
  for (int f = 0; f < num_faces; ++f) {
    const auto& t = mesh.triangles[f];
    for (int k = 0; k < 3; ++k) {
      const int a = t[k];
      const int b = t[(k + 1) % 3];
      const auto key = std::minmax(a, b);
      const auto [it, inserted] =
          edge_of.try_emplace({key.first, key.second}, static_cast<int>(data.edges.size()));
      if (inserted) {
        Edge edge;
        edge.v0 = a;
        edge.v1 = b;
        edge.f0 = f;
        data.edges.push_back(edge);
      } else {
        data.edges[it->second].f1 = f;
      }
      data.face_edges[f][k] = it->second;
    }
  }

  data.neighbours.resize(num_vertices);
  data.vertex_scale.assign(num_vertices, std::numeric_limits<double>::infinity());
  const double cos_sharp = std::cos(options.sharp_edge_angle);
  for (Edge& edge : data.edges) {
    FM_DEMAND(edge.f1 >= 0, "closed mesh expected");
    const Vector3d& n0 = data.face_normal[edge.f0];
    const Vector3d& n1 = data.face_normal[edge.f1];
    const Vector3d along = vertex(edge.v1) - vertex(edge.v0);
    edge.t0 = n0.cross(along).normalized();
    edge.t1 = n1.cross(-along).normalized();
    // atan2 of sine and cosine: acos near 1 would turn rounding of 1e-16 into 1e-8 rad.
    const double fold = std::atan2(n0.cross(n1).norm(), n0.dot(n1));
    const double cos_fold = std::cos(fold);
    edge.flat = fold <= kFlatFold;
    // Convex when f1 bends away behind f0: its inward direction points below f0's plane.
    edge.convex = !edge.flat && edge.t1.dot(n0) < 0;
    edge.sharp = !edge.flat && cos_fold < cos_sharp;
    edge.scale = std::min(data.face_scale[edge.f0], data.face_scale[edge.f1]);
    data.neighbours[edge.v0].push_back(edge.v1);
    data.neighbours[edge.v1].push_back(edge.v0);
    const double length = along.norm();
    data.vertex_scale[edge.v0] = std::min(data.vertex_scale[edge.v0], length);
    data.vertex_scale[edge.v1] = std::min(data.vertex_scale[edge.v1], length);
    // Tessellation estimate: a fold of angle phi between facets of width h stands for a
    // surface of curvature phi / h, which the facets miss by h^2 curvature / 8.
    if (!edge.flat && !edge.sharp) {
      const double width = std::min(2 * data.face_scale[edge.f0], 2 * data.face_scale[edge.f1]);
      const auto height = [&](int f) {
        const auto& t = mesh.triangles[f];
        const double area =
            0.5 * (vertex(t[1]) - vertex(t[0])).cross(vertex(t[2]) - vertex(t[0])).norm();
        return 2 * area / length;
      };
      const double h = std::min({width, height(edge.f0), height(edge.f1)});
      data.tessellation_tolerance = std::max(data.tessellation_tolerance, h * fold / 8);
    }
  }

  // Regions over the faces.
  data.region.resize(num_faces);
  for (int f = 0; f < num_faces; ++f) {
    const auto& t = mesh.triangles[f];
    for (int k = 0; k < 3; ++k) {
      const Edge& edge = data.edges[data.face_edges[f][k]];
      const bool is_f0 = edge.f0 == f;
      const Vector3d& mine = is_f0 ? edge.t0 : edge.t1;
      RegionPlane& plane = data.region[f][k];
      plane.point = vertex(t[k]);
      // The prism's side, not the bisector with the neighbour: bisectors of a long thin
      // triangle's two edges meet far from the face at heights outside it.
      plane.normal = mine;
      plane.bound = !edge.sharp   ? Bound::kSmooth
                    : edge.convex ? Bound::kSharpConvex
                                  : Bound::kSharpConcave;
    }
  }

  // A face touching a sharp convex edge only at a corner (a triangle of a split quad) must
  // not report a deepest point there as its own: it is the edge's.
  std::vector<char> on_sharp_convex(num_vertices, 0);
  for (const Edge& edge : data.edges) {
    if (edge.sharp && edge.convex) on_sharp_convex[edge.v0] = on_sharp_convex[edge.v1] = 1;
  }
  data.corner_on_sharp.resize(num_faces);
  for (int f = 0; f < num_faces; ++f) {
    for (int k = 0; k < 3; ++k) data.corner_on_sharp[f][k] = on_sharp_convex[mesh.triangles[f][k]];
  }

  // Feature patches: faces joined across edges that are not sharp.
  std::vector<int> parent(num_faces);
  std::iota(parent.begin(), parent.end(), 0);
  for (const Edge& edge : data.edges) {
    if (!edge.sharp) parent[FindRoot(parent, edge.f0)] = FindRoot(parent, edge.f1);
  }
  std::map<int, int> patch_of_root;
  data.face_feature.resize(num_faces);
  for (int f = 0; f < num_faces; ++f) {
    const auto [it, inserted] =
        patch_of_root.try_emplace(FindRoot(parent, f), static_cast<int>(data.features.size()));
    if (inserted) data.features.push_back(Feature{FeatureKind::kPatch, true});
    data.face_feature[f] = it->second;
  }
  std::vector<Vector3d> patch_normal(data.features.size(), Vector3d::Zero());
  for (int f = 0; f < num_faces; ++f) {
    Feature& patch = data.features[data.face_feature[f]];
    Vector3d& first = patch_normal[data.face_feature[f]];
    if (first.isZero()) {
      first = data.face_normal[f];
    } else if (std::atan2(first.cross(data.face_normal[f]).norm(), first.dot(data.face_normal[f])) >
               kFlatFold) {
      patch.flat = false;
    }
  }
  for (int f = 0; f < num_faces; ++f) {
    const int patch = data.face_feature[f];
    if (!data.features[patch].flat) continue;
    const Vector3d& normal = patch_normal[patch];
    for (int v : mesh.triangles[f]) {
      data.flatness =
          std::max(data.flatness, std::abs(normal.dot(vertex(v) - vertex(mesh.triangles[f][0]))));
    }
  }
  data.face_name.resize(num_faces);
  for (int f = 0; f < num_faces; ++f) {
    data.face_name[f] = named ? mesh.triangle_features[f] : anonymous;
  }

  // Feature curves: sharp edges joined at vertices where exactly two sharp edges between
  // the same two patches meet.
  std::vector<std::vector<int>>& sharp_at = data.sharp_edges_at;
  sharp_at.assign(num_vertices, {});
  for (int e = 0; e < static_cast<int>(data.edges.size()); ++e) {
    if (data.edges[e].sharp) {
      sharp_at[data.edges[e].v0].push_back(e);
      sharp_at[data.edges[e].v1].push_back(e);
    }
  }
  auto patches = [&](int e) {
    return std::minmax(data.face_feature[data.edges[e].f0], data.face_feature[data.edges[e].f1]);
  };
  std::vector<int> edge_parent(data.edges.size());
  std::iota(edge_parent.begin(), edge_parent.end(), 0);
  for (int v = 0; v < num_vertices; ++v) {
    if (sharp_at[v].size() == 2 && patches(sharp_at[v][0]) == patches(sharp_at[v][1])) {
      edge_parent[FindRoot(edge_parent, sharp_at[v][0])] = FindRoot(edge_parent, sharp_at[v][1]);
    }
  }
  std::map<int, int> curve_of_root;
  std::map<int, Vector3d> curve_direction;
  for (int e = 0; e < static_cast<int>(data.edges.size()); ++e) {
    Edge& edge = data.edges[e];
    if (!edge.sharp) {
      edge.feature = data.face_feature[edge.f0];
      edge.name = data.face_name[edge.f0];
      continue;
    }
    const auto [it, inserted] =
        curve_of_root.try_emplace(FindRoot(edge_parent, e), static_cast<int>(data.features.size()));
    if (inserted) data.features.push_back(Feature{FeatureKind::kCurve, true});
    edge.feature = it->second;
    edge.name =
        named ? CurveName(prefix, data.face_name[edge.f0], data.face_name[edge.f1]) : anonymous;
    const Vector3d direction = (vertex(edge.v1) - vertex(edge.v0)).normalized();
    const auto [d, first] = curve_direction.try_emplace(edge.feature, direction);
    if (!first && d->second.cross(direction).norm() > kFlatFold) {
      data.features[edge.feature].flat = false;
    }
  }

  // Vertices: inside a patch, on a curve, or a corner of their own.
  std::vector<std::set<std::string>> names_at(num_vertices);
  std::vector<int> any_face(num_vertices, -1);
  for (int f = 0; f < num_faces; ++f) {
    for (int v : mesh.triangles[f]) {
      names_at[v].insert(data.face_name[f]);
      any_face[v] = f;
    }
  }
  data.vertex_feature.resize(num_vertices);
  data.vertex_name.resize(num_vertices);
  for (int v = 0; v < num_vertices; ++v) {
    const auto& sharp = sharp_at[v];
    if (sharp.empty()) {
      FM_DEMAND(any_face[v] >= 0, "every vertex of a closed mesh is in a triangle");
      data.vertex_feature[v] = data.face_feature[any_face[v]];
      data.vertex_name[v] = data.face_name[any_face[v]];
    } else if (sharp.size() <= 2 &&
               data.edges[sharp.front()].feature == data.edges[sharp.back()].feature) {
      data.vertex_feature[v] = data.edges[sharp.front()].feature;
      data.vertex_name[v] = data.edges[sharp.front()].name;
    } else {
      data.vertex_feature[v] = static_cast<int>(data.features.size());
      data.features.push_back(Feature{FeatureKind::kCorner, false});
      data.vertex_name[v] = named ? CornerName(prefix, names_at[v]) : anonymous;
    }
  }

  // FCL's bounding-volume tree.
  std::vector<fcl::Vector3d> points(mesh.vertices.begin(), mesh.vertices.end());
  std::vector<fcl::Triangle> triangles;
  triangles.reserve(num_faces);
  for (const auto& t : mesh.triangles) {
    triangles.emplace_back(static_cast<std::size_t>(t[0]), static_cast<std::size_t>(t[1]),
                           static_cast<std::size_t>(t[2]));
  }
  data.bvh = std::make_shared<Bvh>();
  FM_DEMAND(data.bvh->beginModel(num_faces, num_vertices) == fcl::BVH_OK, "FCL beginModel");
  FM_DEMAND(data.bvh->addSubModel(points, triangles) == fcl::BVH_OK, "FCL addSubModel");
  FM_DEMAND(data.bvh->endModel() == fcl::BVH_OK, "FCL endModel");
  return data;
}

// One feature pair with a gap below the margin, in H.
struct RawContact {
  Vector3d p_H = Vector3d::Zero();   // on the hole part's mesh
  Vector3d n_H = Vector3d::UnitZ();  // unit, hole part -> peg
  double gap = 0;
  int hole_feature = -1;  // the cluster key
  double link = 0;        // m: link radius (kLinkSpacings local spacings)
  const std::string* peg_name = nullptr;
  const std::string* hole_name = nullptr;
  bool normal_on_peg = false;
  double spread = 0;  // m: how far the minimum it stands for may lie (MeshContactCluster)
};

// The point of triangle abc nearest to p (Ericson, Real-Time Collision Detection, 5.1.5).
Vector3d ClosestOnTriangle(const Vector3d& p, const Vector3d& a, const Vector3d& b,
                           const Vector3d& c) {
  const Vector3d ab = b - a;
  const Vector3d ac = c - a;
  const Vector3d ap = p - a;
  const double d1 = ab.dot(ap);
  const double d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return a;
  const Vector3d bp = p - b;
  const double d3 = ab.dot(bp);
  const double d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return b;
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return a + (d1 / (d1 - d3)) * ab;
  const Vector3d cp = p - c;
  const double d5 = ab.dot(cp);
  const double d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return c;
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return a + (d2 / (d2 - d6)) * ac;
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && d4 - d3 >= 0 && d5 - d6 >= 0) {
    return b + ((d4 - d3) / ((d4 - d3) + (d5 - d6))) * (c - b);
  }
  const double denom = 1 / (va + vb + vc);
  return a + ab * (vb * denom) + ac * (vc * denom);
}

// Closest points of segments p1-q1 (parameter s) and p2-q2 (t) (Ericson, Real-Time
// Collision Detection, 5.1.9). Both segments have positive length.
void ClosestSegmentPoints(const Vector3d& p1, const Vector3d& q1, const Vector3d& p2,
                          const Vector3d& q2, double& s, double& t, Vector3d& c1, Vector3d& c2) {
  const Vector3d d1 = q1 - p1;
  const Vector3d d2 = q2 - p2;
  const Vector3d r = p1 - p2;
  const double a = d1.squaredNorm();
  const double e = d2.squaredNorm();
  const double f = d2.dot(r);
  const double c = d1.dot(r);
  const double b = d1.dot(d2);
  const double denom = a * e - b * b;
  s = denom > kParallelSine * kParallelSine * a * e ? std::clamp((b * f - c * e) / denom, 0.0, 1.0)
                                                    : 0.0;
  t = (b * s + f) / e;
  if (t < 0) {
    t = 0;
    s = std::clamp(-c / a, 0.0, 1.0);
  } else if (t > 1) {
    t = 1;
    s = std::clamp((b - c) / a, 0.0, 1.0);
  }
  c1 = p1 + s * d1;
  c2 = p2 + t * d2;
}

// A point of one part inside the other leaves it the shallowest way: of two penetrating
// feature pairs whose witnesses on either part coincide (within their link radius) but whose
// normals differ (a different way out, not the next facet of the same contact), the deeper
// one is dropped. This removes the far side of a wall (a rim point 3 um into the wall is
// also 10 mm below the top surface it lies under) and, as AnalyticContact does, keeps one
// contact for a point pressed into an inside corner. Returns which to drop.
std::vector<char> DeeperWaysOut(const std::vector<RawContact>& raw, double cos_distinct) {
  std::vector<char> drop(raw.size(), 0);
  std::vector<int> penetrating;
  for (int i = 0; i < static_cast<int>(raw.size()); ++i) {
    if (raw[i].gap < 0) penetrating.push_back(i);
  }
  for (int i : penetrating) {
    const Vector3d peg_i = raw[i].p_H + raw[i].gap * raw[i].n_H;
    for (int j : penetrating) {
      if (!(raw[j].gap > raw[i].gap) || raw[i].n_H.dot(raw[j].n_H) >= cos_distinct) continue;
      const double reach = std::max(raw[i].link, raw[j].link);
      const Vector3d peg_j = raw[j].p_H + raw[j].gap * raw[j].n_H;
      if ((peg_i - peg_j).squaredNorm() <= reach * reach ||
          (raw[i].p_H - raw[j].p_H).squaredNorm() <= reach * reach) {
        drop[i] = 1;
        break;
      }
    }
  }
  return drop;
}

void DropDeeperWaysOut(std::vector<RawContact>& raw, double cos_distinct) {
  const std::vector<char> drop = DeeperWaysOut(raw, cos_distinct);
  std::size_t kept = 0;
  for (std::size_t i = 0; i < raw.size(); ++i) {
    if (!drop[i]) raw[kept++] = raw[i];
  }
  raw.resize(kept);
}

// A point of a clipped triangle, with where on the mesh it lies.
struct ClipVertex {
  Vector3d x = Vector3d::Zero();
  int kind = 0;       // 0: a vertex of the mesh; 1: on an edge; 2: inside a face
  int index = 0;      // that vertex, edge or face
  int out_edge = -1;  // the mesh edge the polygon runs along to the next vertex; -1 if a
                      // clipping plane
};

// A triangle clipped by at most 5 planes: at most 8 vertices.
struct ClipPolygon {
  std::array<ClipVertex, 8> v;
  int n = 0;
};

// Sutherland-Hodgman: keeps normal . x >= offset. `face` names the interior of the polygon.
void ClipByPlane(const ClipPolygon& in, const Vector3d& normal, double offset, int face,
                 ClipPolygon& out) {
  out.n = 0;
  for (int i = 0; i < in.n; ++i) {
    const ClipVertex& a = in.v[i];
    const ClipVertex& b = in.v[(i + 1) % in.n];
    const double da = normal.dot(a.x) - offset;
    const double db = normal.dot(b.x) - offset;
    if (da >= 0) out.v[out.n++] = a;
    if ((da >= 0) != (db >= 0)) {
      ClipVertex cut;
      cut.x = a.x + (da / (da - db)) * (b.x - a.x);
      cut.kind = a.out_edge >= 0 ? 1 : 2;
      cut.index = a.out_edge >= 0 ? a.out_edge : face;
      // Leaving: the polygon goes on along the plane; entering: along a's edge.
      cut.out_edge = da >= 0 ? -1 : a.out_edge;
      out.v[out.n++] = cut;
    }
  }
}

// A point of the other part over a face's region, with its height over the face's plane.
struct FaceCandidate {
  ClipVertex point;
  double s = 0;
  bool on_sharp = false;  // on the region's side at a sharp convex edge
  // Not inside the other part deeper than it must be (Query::WayOut, computed on demand:
  // -1 not yet, 0 no, 1 yes).
  mutable signed char way_out = -1;
  int triangle = 0;  // of the other part, that the point lies on
};

// Whether a mesh element is on a sharp convex edge (the only sharp edges that can hold a
// contact of their own; a concave one lies between two faces that hold it).
bool IsConvexSharpElement(const MeshData& mesh, int kind, int index) {
  if (kind == 1) return mesh.edges[index].sharp && mesh.edges[index].convex;
  if (kind == 0) {
    for (int e : mesh.sharp_edges_at[index]) {
      if (mesh.edges[e].convex) return true;
    }
  }
  return false;
}

// Whether a mesh element is on a sharp edge: a sharp edge, or a vertex on a feature curve
// or corner.
bool IsSharpElement(const MeshData& mesh, int kind, int index) {
  if (kind == 1) return mesh.edges[index].sharp;
  if (kind == 0) return mesh.features[mesh.vertex_feature[index]].kind != FeatureKind::kPatch;
  return false;
}

double ElementScale(const MeshData& mesh, int kind, int index) {
  return kind == 0   ? mesh.vertex_scale[index]
         : kind == 1 ? mesh.edges[index].scale
                     : mesh.face_scale[index];
}
int ElementFeature(const MeshData& mesh, int kind, int index) {
  return kind == 0   ? mesh.vertex_feature[index]
         : kind == 1 ? mesh.edges[index].feature
                     : mesh.face_feature[index];
}
const std::string& ElementName(const MeshData& mesh, int kind, int index) {
  return kind == 0   ? mesh.vertex_name[index]
         : kind == 1 ? mesh.edges[index].name
                     : mesh.face_name[index];
}

// A minimum kept by KeepMinima, with the nodes level with it (within `tie`: a plateau, a
// face flat on a face) and those within `spread` of it in its basin (where the true minimum
// of a tessellated contact may lie).
struct GraphMinimum {
  int node = 0;
  std::vector<int> level;
  std::vector<int> basin;
};

// Topological persistence on a graph: of `nodes` (each with value(n), joined to
// neighbours(n, visit) that have values), every local minimum lying at least `persistence`
// below the saddle where its basin meets a deeper one, and the deepest of each connected
// set. Ripples smaller than `persistence` (a tessellation's) do not make minima; slopes do
// not either (a face whose neighbour is deeper only holds the way down to the minimum).
template <typename Value, typename Neighbours>
std::vector<GraphMinimum> KeepMinima(std::vector<int> nodes, const Value& value,
                                     const Neighbours& neighbours, double persistence, double tie,
                                     double spread) {
  std::sort(nodes.begin(), nodes.end(), [&](int a, int b) {
    return std::make_pair(value(a), a) < std::make_pair(value(b), b);
  });
  std::unordered_map<int, int> parent;      // processed nodes only
  std::unordered_map<int, int> deepest_of;  // root -> its basin's deepest node
  const auto find = [&](int n) {
    while (parent[n] != n) n = parent[n] = parent[parent[n]];
    return n;
  };
  std::vector<int> minima;
  for (int n : nodes) {
    parent[n] = n;
    deepest_of[n] = n;
    neighbours(n, [&](int h) {
      if (parent.count(h) == 0) return;
      int a = find(n);
      int b = find(h);
      if (a == b) return;
      if (value(deepest_of[a]) > value(deepest_of[b])) std::swap(a, b);  // b is younger
      if (value(n) - value(deepest_of[b]) >= persistence) minima.push_back(deepest_of[b]);
      parent[b] = a;
    });
  }
  for (int n : nodes) {
    if (find(n) == n) minima.push_back(deepest_of[n]);
  }
  // The nodes within `limit` of the minimum's value, connected to it through such nodes.
  const auto region = [&](int m, double limit) {
    std::vector<int> found;
    std::unordered_set<int> seen;
    std::vector<int> stack{m};
    while (!stack.empty()) {
      const int n = stack.back();
      stack.pop_back();
      if (!seen.insert(n).second) continue;
      found.push_back(n);
      neighbours(n, [&](int h) {
        if (value(h) <= value(m) + limit) stack.push_back(h);
      });
    }
    return found;
  };
  std::vector<GraphMinimum> result;
  for (int m : minima) {
    result.push_back({m, region(m, tie), region(m, std::max(tie, spread))});
  }
  return result;
}

// Per-query state: the pose and lazily transformed vertices.
class Query {
 public:
  Query(const MeshData& peg, const MeshData& hole, const Isometry3d& X_HP, double margin,
        double flat_gap_tolerance, double tessellation_tolerance, double cos_distinct)
      : peg_(peg),
        hole_(hole),
        R_HP_(X_HP.linear()),
        X_HP_(X_HP),
        X_PH_(X_HP.inverse()),
        margin_(margin),
        tie_(flat_gap_tolerance + peg.flatness + hole.flatness),
        persistence_(kPersistenceTolerances * tessellation_tolerance),
        spread_tolerance_(tessellation_tolerance),
        cos_distinct_(cos_distinct),
        peg_in_H_(peg.mesh.vertices.size()),
        peg_done_(peg.mesh.vertices.size(), 0),
        hole_in_P_(hole.mesh.vertices.size()),
        hole_done_(hole.mesh.vertices.size(), 0) {}

  std::vector<RawContact> Run() {
    std::vector<std::pair<int, int>> pairs;  // (hole face, peg face)
    CollectPairs(pairs);
    if (pairs.empty()) return {};
    by_hole_face_ = Partners(pairs, hole_.mesh.triangles.size(), /*hole_faces=*/true);
    by_peg_face_ = Partners(pairs, peg_.mesh.triangles.size(), /*hole_faces=*/false);
    // For every face of either part that has the other part in range: the other part's
    // deepest point over the face's region.
    ForEachFace(/*hole_faces=*/true);
    ForEachFace(/*hole_faces=*/false);
    // Convex edge against convex edge: what no face region sees, the gaps between the
    // prisms of convex edges (a rim across a mouth edge; a mouth vertex in front of a fold
    // of the peg's side). Concave and flat edges never hold a contact of their own.
    std::unordered_set<std::uint64_t> seen;
    for (const auto& [hole_face, peg_face] : pairs) {
      for (int e : peg_.face_edges[peg_face]) {
        if (!peg_.edges[e].convex) continue;
        for (int f : hole_.face_edges[hole_face]) {
          if (!hole_.edges[f].convex) continue;
          const std::uint64_t key =
              (static_cast<std::uint64_t>(static_cast<std::uint32_t>(e)) << 32) |
              static_cast<std::uint32_t>(f);
          if (seen.insert(key).second) EdgeEdge(e, f);
        }
      }
    }
    KeepCurveMinima();
    return std::move(raw_);
  }

 private:
  // The pairs grouped by the face of one part (counting sort): for each face, the other
  // part's triangles in range.
  struct PartnerLists {
    std::vector<int> start;  // per face, into partner; one past the end at the back
    std::vector<int> partner;
    std::span<const int> Of(int face) const {
      return {partner.data() + start[face], partner.data() + start[face + 1]};
    }
  };
  static PartnerLists Partners(const std::vector<std::pair<int, int>>& pairs, std::size_t num_faces,
                               bool hole_faces) {
    PartnerLists lists;
    lists.start.assign(num_faces + 1, 0);
    for (const auto& pair : pairs) ++lists.start[(hole_faces ? pair.first : pair.second) + 1];
    for (std::size_t f = 0; f < num_faces; ++f) lists.start[f + 1] += lists.start[f];
    lists.partner.resize(pairs.size());
    std::vector<int> fill(lists.start.begin(), lists.start.end() - 1);
    for (const auto& pair : pairs) {
      const int face = hole_faces ? pair.first : pair.second;
      lists.partner[fill[face]++] = hole_faces ? pair.second : pair.first;
    }
    return lists;
  }

  // Runs FaceMinimum on every face of one part with the other in range, then keeps the
  // local minima over the part's surface.
  void ForEachFace(bool hole_faces) {
    const MeshData& faces = hole_faces ? hole_ : peg_;
    const PartnerLists& lists = hole_faces ? by_hole_face_ : by_peg_face_;
    const std::size_t num_faces = faces.mesh.triangles.size();
    values_.clear();
    pending_.clear();
    for (std::size_t f = 0; f < num_faces; ++f) {
      const std::span<const int> others = lists.Of(static_cast<int>(f));
      if (!others.empty()) FaceMinimum(hole_faces, static_cast<int>(f), others);
    }
    // A face's deepest point is a contact only where it is a local minimum over the surface
    // (of faces joined by smooth edges), with its ripples removed: a face whose neighbour is
    // deeper only holds the slope down to the minimum (or a quad's diagonal cutting it off).
    std::unordered_map<int, std::vector<int>> faces_of_group;
    for (const auto& [key, value] : values_) {
      faces_of_group[static_cast<int>(static_cast<std::uint32_t>(key))].push_back(
          static_cast<int>(key >> 32));
    }
    // Where each face's point lies (its first), for the spread of the minima.
    std::unordered_map<std::uint64_t, Vector3d> point_of;
    for (const Pending& p : pending_)
      point_of.try_emplace(FaceKey(p.face, p.group), p.candidate.point.x);
    std::unordered_map<std::uint64_t, double> kept;  // (face, group) -> spread
    for (const auto& [group, list] : faces_of_group) {
      const int g = group;
      const auto value = [&](int f) { return values_.at(FaceKey(f, g)); };
      const auto neighbours = [&](int f, const auto& visit) {
        for (int k = 0; k < 3; ++k) {
          const Edge& edge = faces.edges[faces.face_edges[f][k]];
          if (edge.sharp) continue;
          const int h = edge.f0 == f ? edge.f1 : edge.f0;
          if (values_.count(FaceKey(h, g)) > 0) visit(h);
        }
      };
      for (const GraphMinimum& m :
           KeepMinima(list, value, neighbours, persistence_, tie_, spread_tolerance_)) {
        double spread = 0;
        const auto here = point_of.find(FaceKey(m.node, g));
        for (int f : m.basin) {
          const auto there = point_of.find(FaceKey(f, g));
          if (here != point_of.end() && there != point_of.end()) {
            spread = std::max(spread, (there->second - here->second).norm());
          }
        }
        for (int f : m.level) {
          double& entry = kept[FaceKey(f, g)];
          entry = std::max(entry, spread);
        }
      }
    }
    for (const Pending& p : pending_) {
      const auto it = kept.find(FaceKey(p.face, p.group));
      if (it != kept.end()) Report(hole_faces, p.face, p.candidate, it->second);
    }
  }

  // Contacts of the hole part's sharp curves (a mouth edge) against the peg: of the points
  // found on them (edge against edge, and over the peg's faces), those at local minima along
  // the curve of the distance to the peg as a whole — as AnalyticContact's "hole edge
  // against the peg". A crossing where the rim passes just above the mouth edge is one only
  // if the peg's face beside it does not come closer further along the edge.
  void KeepCurveMinima() {
    // A curve point inside the peg leaves it the shallowest way (a mouth edge 0.2 um into
    // the side is also 22 mm above the bottom face whose prism it lies in).
    {
      std::vector<RawContact> sources;
      for (const CurveSource& c : curve_sources_) sources.push_back(c.raw);
      const std::vector<char> dropped = DeeperWaysOut(sources, cos_distinct_);
      std::size_t kept = 0;
      for (std::size_t i = 0; i < curve_sources_.size(); ++i) {
        if (!dropped[i]) curve_sources_[kept++] = curve_sources_[i];
      }
      curve_sources_.resize(kept);
    }
    // Each source on a curve edge: its own edge, or both curve edges at its vertex.
    std::unordered_map<int, double> value_of_edge;
    const auto edges_of = [&](const CurveSource& c, const auto& visit) {
      if (c.edge >= 0) {
        visit(c.edge);
        return;
      }
      for (int e : hole_.sharp_edges_at[c.vertex]) {
        if (hole_.edges[e].feature == c.raw.hole_feature ||
            hole_.features[c.raw.hole_feature].kind == FeatureKind::kCorner) {
          visit(e);
        }
      }
    };
    for (const CurveSource& c : curve_sources_) {
      edges_of(c, [&](int e) {
        const auto [it, inserted] = value_of_edge.try_emplace(e, c.raw.gap);
        if (!inserted) it->second = std::min(it->second, c.raw.gap);
      });
    }
    std::vector<int> nodes;
    nodes.reserve(value_of_edge.size());
    for (const auto& [e, v] : value_of_edge) nodes.push_back(e);
    const auto value = [&](int e) { return value_of_edge.at(e); };
    const auto neighbours = [&](int e, const auto& visit) {
      for (int v : {hole_.edges[e].v0, hole_.edges[e].v1}) {
        for (int h : hole_.sharp_edges_at[v]) {
          if (h != e && hole_.edges[h].feature == hole_.edges[e].feature &&
              value_of_edge.count(h) > 0) {
            visit(h);
          }
        }
      }
    };
    // Where each edge's deepest source lies, for the spread of the minima.
    std::unordered_map<int, Vector3d> point_of;
    for (const CurveSource& c : curve_sources_) {
      edges_of(c, [&](int e) {
        if (c.raw.gap <= value_of_edge.at(e)) point_of[e] = c.raw.p_H;
      });
    }
    std::unordered_map<int, double> kept;  // edge -> spread
    for (const GraphMinimum& m :
         KeepMinima(nodes, value, neighbours, persistence_, tie_, spread_tolerance_)) {
      double spread = 0;
      for (int e : m.basin)
        spread = std::max(spread, (point_of.at(e) - point_of.at(m.node)).norm());
      for (int e : m.level) {
        double& entry = kept[e];
        entry = std::max(entry, spread);
      }
    }
    // The deepest source of each kept edge stands for it: another one there (the same
    // edge over another face of the peg) is no minimum.
    for (CurveSource& c : curve_sources_) {
      bool keep = false;
      edges_of(c, [&](int e) {
        if (const auto it = kept.find(e);
            it != kept.end() && c.raw.gap <= value_of_edge.at(e) + tie_) {
          keep = true;
          c.raw.spread = std::max(c.raw.spread, it->second);
        }
      });
      if (keep && c.report) raw_.push_back(c.raw);
    }
  }

  // The other part's triangles `others` clipped to the region over face f (of the hole part
  // if on_hole, else of the peg; in that face's frame), and their deepest point below the
  // face's plane. Reported if it lies inside the region (not on the side of a sharp convex
  // edge, where the edge is the contact) and below the margin; for a planar face, with up to
  // kExtraFacePoints more points level with it, so that a face-to-face contact is spanned.
  void FaceMinimum(bool on_hole, int f, std::span<const int> others) {
    const MeshData& face_mesh = on_hole ? hole_ : peg_;
    const MeshData& other_mesh = on_hole ? peg_ : hole_;
    const Vector3d& n = face_mesh.face_normal[f];
    const double offset = n.dot(face_mesh.mesh.vertices[face_mesh.mesh.triangles[f][0]]);
    const auto& region = face_mesh.region[f];
    bool has_concave = false;
    for (const RegionPlane& plane : region) has_concave |= plane.bound == Bound::kSharpConcave;

    std::vector<FaceCandidate>& candidates = candidates_;
    candidates.clear();
    for (int t : others) {
      ClipPolygon polygon;
      polygon.n = 3;
      const auto& tri = other_mesh.mesh.triangles[t];
      for (int k = 0; k < 3; ++k) {
        ClipVertex& c = polygon.v[k];
        c.x = on_hole ? PegInH(tri[k]) : HoleInP(tri[k]);
        c.kind = 0;
        c.index = tri[k];
        c.out_edge = other_mesh.face_edges[t][k];
      }
      // In front of the face, every side bounds the region; behind it, a sharp concave side
      // does not (both faces' material is there).
      for (int pass = 0; pass < (has_concave ? 2 : 1); ++pass) {
        ClipPolygon current = polygon;
        ClipPolygon next;
        for (const RegionPlane& plane : region) {
          if (pass == 1 && plane.bound == Bound::kSharpConcave) continue;
          ClipByPlane(current, plane.normal, plane.normal.dot(plane.point), t, next);
          std::swap(current, next);
        }
        if (has_concave) {
          const double sign = pass == 0 ? 1.0 : -1.0;
          ClipByPlane(current, sign * n, sign * offset, t, next);
          std::swap(current, next);
        }
        for (int i = 0; i < current.n; ++i) {
          FaceCandidate c;
          c.point = current.v[i];
          c.triangle = t;
          c.s = n.dot(c.point.x) - offset;
          for (const RegionPlane& plane : region) {
            if (plane.bound == Bound::kSharpConvex &&
                std::abs(plane.normal.dot(c.point.x - plane.point)) <= kOnPlane) {
              c.on_sharp = true;
            }
          }
          for (int k = 0; k < 3 && !c.on_sharp; ++k) {
            if (!face_mesh.corner_on_sharp[f][k]) continue;
            const Vector3d from =
                c.point.x - face_mesh.mesh.vertices[face_mesh.mesh.triangles[f][k]];
            c.on_sharp = (from - from.dot(n) * n).norm() <= kOnPlane;
          }
          candidates.push_back(c);
        }
      }
    }
    if (candidates.empty()) return;
    // A point inside the other part is reported only where it leaves that part the
    // shallowest way (IsWayOut); the faces' values stay the part's true heights, which the
    // minima over the surface are taken of.
    current_on_hole_ = on_hole;
    current_face_ = f;
    BodyMinimum(face_mesh, other_mesh, f, candidates);
    // Each sharp curve or corner of the other part on its own (a rim against a wall, a mouth
    // edge against a side), as AnalyticContact's feature pairs: a rim's closest point to a
    // wall is a contact even where the side above it comes closer still (nearly upright, a
    // micrometre apart): tilted a little the other way, it touches first.
    curve_members_.clear();
    for (const FaceCandidate& c : candidates) {
      if (!IsConvexSharpElement(other_mesh, c.point.kind, c.point.index)) continue;
      if (!on_hole && !WayOut(c)) continue;
      // The peg's curves by feature (each hole face gives one value per curve, and the
      // faces' graph decides); the hole's by edge and vertex, since the decision is taken
      // along the curve, which needs a value on each of its edges under the face.
      const int group = on_hole ? ElementFeature(other_mesh, c.point.kind, c.point.index)
                                : (c.point.kind == 1 ? c.point.index : -2 - c.point.index);
      curve_members_[group].push_back(&c);
      // A vertex is an end of each curve through it too (a box's corner ends its edges).
      if (c.point.kind == 0) {
        for (int e : other_mesh.sharp_edges_at[c.point.index]) {
          if (!other_mesh.edges[e].convex) continue;
          const int through = on_hole ? other_mesh.edges[e].feature : e;
          if (through != group) curve_members_[through].push_back(&c);
        }
      }
    }
    curve_best_.clear();
    for (const auto& [group, members] : curve_members_) {
      const FaceCandidate* best = members.front();
      for (const FaceCandidate* c : members) {
        if (c->s < best->s) best = c;
      }
      // A curve lying flat along the face (a box's edge along a wall) touches it along a
      // segment: only its end vertices stand for it, not where a triangulation edge crosses.
      const FaceCandidate* end = nullptr;
      double spread = 0;
      for (const FaceCandidate* c : members) {
        if (c->s > best->s + tie_) continue;
        spread = std::max(spread, (c->point.x - best->point.x).norm());
        if (c->point.kind == 0 && (end == nullptr || c->s < end->s)) end = c;
      }
      curve_best_[group] = {best, spread > kSamePoint ? end : best};
    }
    for (const auto& [group, chosen] : curve_best_) {
      const auto [best, shown] = chosen;
      const bool report = shown != nullptr && shown->s < margin_ && Reportable(*shown);
      if (!on_hole) {
        // A hole curve over a peg face: decided along the curve (KeepCurveMinima), whose
        // values are the curve's signed distances to the peg (not of points inside the peg
        // that leave it through another face: those were left out above).
        AddCurveSource(BuildRaw(false, f, report ? *shown : *best, 0),
                       report ? shown->point : best->point, report);
        continue;
      }
      values_[FaceKey(f, group)] = best->s;
      // Kept even where it is the whole part's deepest point too: the two are decided over
      // the surface separately, and a rim's own minimum must not vanish into the body's
      // basin of a deeper contact elsewhere on the same wall.
      if (report) Keep(f, *shown, group);
    }
  }

  // IsWayOut for the face FaceMinimum is at, cached in the candidate.
  bool WayOut(const FaceCandidate& c) const {
    if (c.way_out < 0) c.way_out = IsWayOut(c, current_on_hole_, current_face_) ? 1 : 0;
    return c.way_out == 1;
  }
  bool Reportable(const FaceCandidate& c) const { return !c.on_sharp && WayOut(c); }

  // Whether candidate c (a point of the other part behind face f, if c.s < 0) leaves the
  // part this face's way: not if another face lies nearer to it (a rim point 2 um into the
  // wall is also 0.2 mm below the top surface whose prism it lies in; a bottom point 1 um
  // inside the peg is also 5 mm behind the side facets).
  bool IsWayOut(const FaceCandidate& c, bool on_hole, int f) const {
    if (!(c.s < 0)) return true;
    const MeshData& face_mesh = on_hole ? hole_ : peg_;
    // Is any other face nearer to it than this one (a triangle, not its plane: behind a
    // bore's fold, the neighbour's plane passes closer than the neighbour does)? Asked of
    // the whole mesh through its tree, not of the faces paired with the point's triangle: a
    // peg side 2 um behind a parallel wall facet is no pair of it (they are 2 um apart,
    // beyond a small margin), though the wall is its way out.
    return !AnyFaceNearer(face_mesh, c.point.x, -c.s - tie_, f);
  }

  // Whether a face of `mesh` other than `skip` lies nearer than `radius` to x (mesh frame):
  // a descent of its OBB tree pruned by the point's distance to each box.
  static bool AnyFaceNearer(const MeshData& mesh, const Vector3d& x, double radius, int skip) {
    if (!(radius > 0)) return false;
    std::vector<int> stack{0};
    while (!stack.empty()) {
      const auto& node = mesh.bvh->getBV(stack.back());
      stack.pop_back();
      const fcl::OBBd& box = node.bv.obb;
      const Vector3d local = box.axis.transpose() * (x - box.To);
      const Vector3d outside = (local.cwiseAbs() - box.extent).cwiseMax(0.0);
      if (outside.squaredNorm() >= radius * radius) continue;
      if (!node.isLeaf()) {
        stack.push_back(node.leftChild());
        stack.push_back(node.rightChild());
        continue;
      }
      const int g = node.primitiveId();
      if (g == skip) continue;
      const auto& t = mesh.mesh.triangles[g];
      const Vector3d nearest = ClosestOnTriangle(
          x, mesh.mesh.vertices[t[0]], mesh.mesh.vertices[t[1]], mesh.mesh.vertices[t[2]]);
      if ((nearest - x).squaredNorm() < radius * radius) return true;
    }
    return false;
  }

  static std::uint64_t FaceKey(int face, int feature) {
    return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(face)) << 32) |
           static_cast<std::uint32_t>(feature);
  }

  // The deepest point of the other part as a whole over face f.
  void BodyMinimum(const MeshData& face_mesh, const MeshData& other_mesh, int f,
                   const std::vector<FaceCandidate>& candidates) {
    double deepest = std::numeric_limits<double>::infinity();
    for (const FaceCandidate& c : candidates) deepest = std::min(deepest, c.s);
    values_[FaceKey(f, kWholeBody)] = deepest;
    if (!(deepest < margin_)) return;
    // The deepest points: level with the deepest within the meshes' flatness, and not on
    // the side of a sharp convex edge (there the edge is the contact).
    std::vector<const FaceCandidate*> level;
    double spread = 0;  // m: extent of the level set, points on sharp sides included
    const Vector3d* first = nullptr;
    for (const FaceCandidate& c : candidates) {
      if (c.s > deepest + tie_) continue;
      if (first == nullptr) first = &c.point.x;
      spread = std::max(spread, (c.point.x - *first).norm());
      if (Reportable(c)) level.push_back(&c);
    }
    if (spread > kSamePoint) {
      // A level segment or polygon (a side flush with a wall, a face on a face): keep its
      // corners, the other part's vertices on sharp edges (a rim's, a box's corners). Where
      // it crosses a triangulation edge or a facet's side is inside the contact, not at its
      // end (and where it meets this face's sharp side, the edge's contact takes over).
      std::erase_if(level, [&](const FaceCandidate* c) {
        return c->point.kind != 0 || !IsSharpElement(other_mesh, 0, c->point.index);
      });
    }
    if (level.empty()) return;
    const FaceCandidate* best = level.front();
    for (const FaceCandidate* c : level) {
      if (c->s < best->s) best = c;
    }
    Keep(f, *best, kWholeBody);
    if (!face_mesh.features[face_mesh.face_feature[f]].flat) return;
    std::vector<const FaceCandidate*> chosen{best};
    for (int extra = 0; extra < kExtraFacePoints; ++extra) {
      const FaceCandidate* farthest = nullptr;
      double farthest_distance = kSamePoint;
      for (const FaceCandidate* c : level) {
        double nearest = std::numeric_limits<double>::infinity();
        for (const FaceCandidate* k : chosen) {
          nearest = std::min(nearest, (c->point.x - k->point.x).norm());
        }
        if (nearest > farthest_distance) {
          farthest_distance = nearest;
          farthest = c;
        }
      }
      if (farthest == nullptr) break;
      chosen.push_back(farthest);
      Keep(f, *farthest, kWholeBody);
    }
  }

  // Holds a face's reported point until all faces' minima are known (see ForEachFace).
  void Keep(int f, const FaceCandidate& c, int group) {
    Pending p;
    p.face = f;
    p.candidate = c;
    p.group = group;
    pending_.push_back(p);
  }

  void Report(bool on_hole, int f, const FaceCandidate& c, double spread) {
    const RawContact raw = BuildRaw(on_hole, f, c, spread);
    // A point of one of the hole part's sharp curves over a peg face: decided along the
    // curve (KeepCurveMinima), like the curve's other contacts.
    if (!on_hole && IsConvexSharpElement(hole_, c.point.kind, c.point.index)) {
      AddCurveSource(raw, c.point, true);
    } else {
      raw_.push_back(raw);
    }
  }

  void AddCurveSource(const RawContact& raw, const ClipVertex& at, bool report) {
    curve_sources_.push_back(
        {raw, at.kind == 1 ? at.index : -1, at.kind == 0 ? at.index : -1, report});
  }

  RawContact BuildRaw(bool on_hole, int f, const FaceCandidate& c, double spread) const {
    const MeshData& other_mesh = on_hole ? peg_ : hole_;
    const ClipVertex& at = c.point;
    RawContact raw;
    raw.gap = c.s;
    raw.spread = spread;
    if (on_hole) {
      // The peg's point at over hole face f: the contact point is its foot on the face.
      const Vector3d& n = hole_.face_normal[f];
      raw.p_H = at.x - c.s * n;
      raw.n_H = n;
      raw.hole_feature = hole_.face_feature[f];
      raw.hole_name = &hole_.face_name[f];
      raw.peg_name = &ElementName(other_mesh, at.kind, at.index);
      raw.link = kLinkSpacings *
                 std::max(hole_.face_scale[f], ElementScale(other_mesh, at.kind, at.index));
      raw.normal_on_peg = false;
    } else {
      // The hole part's point at (in P) over peg face f: it is the contact point, and the
      // normal is the peg face's, reversed.
      raw.p_H = X_HP_ * at.x;
      raw.n_H = R_HP_ * -peg_.face_normal[f];
      raw.hole_feature = ElementFeature(other_mesh, at.kind, at.index);
      raw.hole_name = &ElementName(other_mesh, at.kind, at.index);
      raw.peg_name = &peg_.face_name[f];
      raw.link =
          kLinkSpacings * std::max(peg_.face_scale[f], ElementScale(other_mesh, at.kind, at.index));
      raw.normal_on_peg = true;
    }
    return raw;
  }

  // Every (hole triangle, peg triangle) whose bounding volumes come within the margin. Inner
  // nodes are tested with their OBBs grown by half the margin each (a cheap, conservative
  // test), after their bounding spheres; leaf pairs also with FCL's RSS distance, a tighter
  // lower bound on the triangles' distance.
  void CollectPairs(std::vector<std::pair<int, int>>& pairs) const {
    const Matrix3d R = X_HP_.linear();
    const Vector3d T = X_HP_.translation();
    const double limit = margin_ + kBroadphaseSlack;
    const Vector3d grow = Vector3d::Constant(limit / 2);
    // The peg's boxes placed in H, each computed once per query (left uninitialised until
    // needed: most queries touch few nodes).
    struct Placed {
      Matrix3d axis;
      Vector3d centre;
      double radius;  // of the box's bounding sphere
    };
    const std::size_t num_nodes = static_cast<std::size_t>(peg_.bvh->getNumBVs());
    const std::unique_ptr<Placed[]> placed(new Placed[num_nodes]);
    std::vector<char> is_placed(num_nodes, 0);
    std::vector<std::pair<int, int>> stack{{0, 0}};
    while (!stack.empty()) {
      const auto [a, b] = stack.back();
      stack.pop_back();
      const auto& node_a = hole_.bvh->getBV(a);
      const auto& node_b = peg_.bvh->getBV(b);
      const fcl::OBBd& obb_a = node_a.bv.obb;
      const fcl::OBBd& obb_b = node_b.bv.obb;
      Placed& box_b = placed[static_cast<std::size_t>(b)];
      if (!is_placed[static_cast<std::size_t>(b)]) {
        box_b.axis = R * obb_b.axis;
        box_b.centre = R * obb_b.To + T;
        box_b.radius = obb_b.extent.norm();
        is_placed[static_cast<std::size_t>(b)] = 1;
      }
      const Vector3d between = box_b.centre - obb_a.To;
      const double reach = obb_a.extent.norm() + box_b.radius + limit;
      if (between.squaredNorm() > reach * reach) continue;
      const Matrix3d B = obb_a.axis.transpose() * box_b.axis;
      const Vector3d T_ab = obb_a.axis.transpose() * between;
      if (fcl::obbDisjoint(B, T_ab, Vector3d(obb_a.extent + grow), Vector3d(obb_b.extent + grow))) {
        continue;
      }
      const bool leaf_a = node_a.isLeaf();
      const bool leaf_b = node_b.isLeaf();
      if (leaf_a && leaf_b) {
        // fcl::distance(R, T, b1, b2) places b2 by (R, T) in b1's frame: the peg by X_HP.
        if (fcl::distance(R, T, node_a.bv, node_b.bv) <= limit) {
          pairs.emplace_back(node_a.primitiveId(), node_b.primitiveId());
        }
      } else if (leaf_b || (!leaf_a && node_a.bv.size() >= node_b.bv.size())) {
        stack.emplace_back(node_a.leftChild(), b);
        stack.emplace_back(node_a.rightChild(), b);
      } else {
        stack.emplace_back(a, node_b.leftChild());
        stack.emplace_back(a, node_b.rightChild());
      }
    }
  }

  const Vector3d& PegInH(int v) {
    if (!peg_done_[v]) {
      peg_in_H_[v] = X_HP_ * peg_.mesh.vertices[v];
      peg_done_[v] = 1;
    }
    return peg_in_H_[v];
  }
  const Vector3d& HoleInP(int y) {
    if (!hole_done_[y]) {
      hole_in_P_[y] = X_PH_ * hole_.mesh.vertices[y];
      hole_done_[y] = 1;
    }
    return hole_in_P_[y];
  }

  // Whether vertex v of `mesh` (its own frame) is at least as far as all its neighbours in
  // direction d (unit, mesh frame): d lies in the vertex's normal cone.
  static bool IsExtreme(const MeshData& mesh, int v, const Vector3d& d) {
    const Vector3d& x = mesh.mesh.vertices[v];
    for (int w : mesh.neighbours[v]) {
      const Vector3d step = mesh.mesh.vertices[w] - x;
      if (d.dot(step) > kTieAngle * step.norm()) return false;
    }
    return true;
  }

  // Whether unit direction u (the edge's mesh frame) lies in the normal cone of the edge.
  // Exactly, not up to the tessellation's angle: at a rim crossing a mouth edge the cone's
  // side is where the nearest point of the peg passes from its rim to its face, which
  // decides whether the crossing is a local minimum at all.
  static bool InCone(const MeshData& mesh, const Edge& edge, const Vector3d& u) {
    // Not over either face, and outward: at a nearly flat fold the first two conditions
    // alone would also admit the inward normal.
    return u.dot(edge.t0) <= kConeSlack && u.dot(edge.t1) <= kConeSlack &&
           u.dot(mesh.face_normal[edge.f0] + mesh.face_normal[edge.f1]) > 0;
  }

  // Peg edge ei against hole edge fi, both convex: their closest points, kept when the
  // direction between them lies in the peg edge's normal cone (or its end vertex's, when an
  // end is closest).
  void EdgeEdge(int ei, int fi) {
    const Edge& e = peg_.edges[ei];
    const Edge& f = hole_.edges[fi];
    const Vector3d& q0 = PegInH(e.v0);
    const Vector3d& q1 = PegInH(e.v1);
    const Vector3d& p0 = hole_.mesh.vertices[f.v0];
    const Vector3d& p1 = hole_.mesh.vertices[f.v1];
    double se = 0;
    double tf = 0;
    Vector3d qc;
    Vector3d pc;
    ClosestSegmentPoints(q0, q1, p0, p1, se, tf, qc, pc);
    const bool e_inside = se > kParamEnd && se < 1 - kParamEnd;
    const bool f_inside = tf > kParamEnd && tf < 1 - kParamEnd;
    const Vector3d cross = (q1 - q0).cross(p1 - p0);
    Vector3d m;
    double s = 0;
    if (e_inside && f_inside &&
        cross.norm() > kParallelSine * (q1 - q0).norm() * (p1 - p0).norm()) {
      // Crossing or passing edges: their common normal, pointing out of the hole part.
      m = cross.normalized();
      if (m.dot(hole_.face_normal[f.f0] + hole_.face_normal[f.f1]) < 0) m = -m;
      s = m.dot(qc - pc);
    } else {
      // An end vertex involved, or parallel edges: only separated points have a direction.
      const double d = (qc - pc).norm();
      if (d <= kTouching) return;
      m = (qc - pc) / d;
      s = d;
    }
    if (!(s < margin_)) return;
    // As AnalyticContact's "hole edge against the peg": a point of the hole edge whose
    // nearest point of the peg lies on the peg edge (the direction lies in the peg edge's
    // normal cone, or is extreme at its end vertex), a local minimum along the hole edge of
    // its distance to the peg. That the peg point's nearest hole point be on the hole edge
    // too is not needed: a rim crossing just above a mouth edge is such a contact although
    // the top surface beside the edge lies closer to the rim.
    const int hole_vertex = f_inside ? -1 : (tf < 0.5 ? f.v0 : f.v1);
    const Vector3d out_of_peg_P = R_HP_.transpose() * -m;
    int peg_vertex = -1;
    if (e_inside) {
      if (!InCone(peg_, e, out_of_peg_P)) return;
    } else {
      peg_vertex = se < 0.5 ? e.v0 : e.v1;
      if (!IsExtreme(peg_, peg_vertex, out_of_peg_P)) return;
    }
    RawContact c;
    c.p_H = pc;
    c.n_H = m;
    c.gap = s;
    c.hole_feature = hole_vertex >= 0 ? hole_.vertex_feature[hole_vertex] : f.feature;
    const double hole_scale = hole_vertex >= 0 ? hole_.vertex_scale[hole_vertex] : f.scale;
    const double peg_scale = peg_vertex >= 0 ? peg_.vertex_scale[peg_vertex] : e.scale;
    c.link = kLinkSpacings * std::max(hole_scale, peg_scale);
    c.peg_name = peg_vertex >= 0 ? &peg_.vertex_name[peg_vertex] : &e.name;
    c.hole_name = hole_vertex >= 0 ? &hole_.vertex_name[hole_vertex] : &f.name;
    // The normal is the hole part's surface's only where the hole side is a smooth fold
    // inside a face patch; at a hole edge or corner it depends on the peg as much
    // (AnalyticContact widens those cones too).
    c.normal_on_peg = hole_.features[c.hole_feature].kind != FeatureKind::kPatch;
    if (hole_.edges[fi].sharp) {
      curve_sources_.push_back({c, hole_vertex >= 0 ? -1 : fi, hole_vertex, true});
    } else {
      raw_.push_back(c);
    }
  }

  const MeshData& peg_;
  const MeshData& hole_;
  Matrix3d R_HP_;
  Isometry3d X_HP_;
  Isometry3d X_PH_;
  double margin_;
  double tie_;               // m: points this close to the deepest are level with it
  double persistence_;       // m: minima shallower than this below their saddle are ripples
  double spread_tolerance_;  // m: where the gap is within this of a minimum's, the true
                             // minimum may lie
  double cos_distinct_;      // normals further apart than this are different ways out
  std::vector<Vector3d> peg_in_H_;
  std::vector<char> peg_done_;
  std::vector<Vector3d> hole_in_P_;
  std::vector<char> hole_done_;
  std::vector<RawContact> raw_;
  std::vector<FaceCandidate> candidates_;  // scratch of FaceMinimum
  bool current_on_hole_ = false;           // the face FaceMinimum is at
  int current_face_ = 0;
  // Pending::group of a face's deepest point of the whole other part (else the group is a
  // feature of the other part: one of its sharp curves or corners).
  static constexpr int kWholeBody = -1;
  struct Pending {
    int face = 0;
    FaceCandidate candidate;
    int group = kWholeBody;
  };
  std::unordered_map<std::uint64_t, double> values_;  // (face, group): deepest height there
  // Scratch of FaceMinimum: per group of curve points, its members, and its deepest and the
  // one it shows (null: none).
  std::unordered_map<int, std::vector<const FaceCandidate*>> curve_members_;
  std::unordered_map<int, std::pair<const FaceCandidate*, const FaceCandidate*>> curve_best_;
  // A contact found on a sharp curve of the hole part, at its edge or at its vertex.
  struct CurveSource {
    RawContact raw;
    int edge = -1;
    int vertex = -1;
    bool report = true;  // else it only gives the curve its value there
  };
  std::vector<CurveSource> curve_sources_;
  PartnerLists by_hole_face_;     // per hole face: the peg triangles in range
  PartnerLists by_peg_face_;      // per peg face: the hole triangles in range
  std::vector<Pending> pending_;  // points to report once all faces are scanned
};

ContactPoint ToContactPoint(const RawContact& raw, const Vector3d& normal, double gap) {
  ContactPoint point;
  point.p_HC = raw.p_H;
  point.nhat_H = normal;
  point.gap = gap;
  point.peg_feature = *raw.peg_name;
  point.hole_feature = *raw.hole_name;
  point.normal_on_peg = raw.normal_on_peg;
  return point;
}

}  // namespace

struct FclContact::Impl {
  MeshData peg;
  MeshData hole;
  FclContactOptions options;
  double tolerance = 0;  // m, peg and hole part together
  fcl::CollisionObjectd peg_object;
  fcl::CollisionObjectd hole_object;

  Impl(const TriangleMesh& peg_P, const TriangleMesh& hole_H, const FclContactOptions& opts)
      : peg(BuildMeshData(peg_P, "peg", opts)),
        hole(BuildMeshData(hole_H, "hole", opts)),
        options(opts),
        tolerance(opts.tessellation_tolerance > 0
                      ? opts.tessellation_tolerance
                      : peg.tessellation_tolerance + hole.tessellation_tolerance),
        peg_object(peg.bvh),
        hole_object(hole.bvh) {}

  std::vector<MeshContactCluster> Clusters(const Isometry3d& X_HP, double margin) const;
};

std::string FclContactOptions::Validate() const {
  if (!(std::isfinite(tessellation_tolerance) && tessellation_tolerance >= 0)) {
    return "tessellation_tolerance must be >= 0 and finite";
  }
  if (!(cluster_normal_angle > 0 && cluster_normal_angle < std::numbers::pi / 2)) {
    return "cluster_normal_angle must lie in (0, pi/2) rad";
  }
  if (!(sharp_edge_angle > 0 && sharp_edge_angle < std::numbers::pi / 2)) {
    return "sharp_edge_angle must lie in (0, pi/2) rad";
  }
  if (!(std::isfinite(flat_gap_tolerance) && flat_gap_tolerance >= 0)) {
    return "flat_gap_tolerance must be >= 0 and finite";
  }
  return "";
}

namespace {

void RequireUsable(const TriangleMesh& mesh, const char* which, const FclContactOptions& options) {
  const std::string defect = DescribeMeshDefect(mesh);
  if (!defect.empty()) {
    throw std::invalid_argument(std::string("FclContact: the ") + which +
                                " mesh is not a closed outward-oriented surface: " + defect);
  }
  const std::string invalid = options.Validate();
  if (!invalid.empty()) throw std::invalid_argument("FclContact: " + invalid);
}

}  // namespace

FclContact::FclContact(const TriangleMesh& peg_P, const TriangleMesh& hole_H,
                       const FclContactOptions& options) {
  RequireUsable(peg_P, "peg", options);
  RequireUsable(hole_H, "hole part", options);
  impl_ = std::make_unique<const Impl>(peg_P, hole_H, options);
}

FclContact::~FclContact() = default;
FclContact::FclContact(FclContact&&) noexcept = default;
FclContact& FclContact::operator=(FclContact&&) noexcept = default;

double FclContact::tessellation_tolerance() const { return impl_->tolerance; }

std::vector<MeshContactCluster> FclContact::Impl::Clusters(const Isometry3d& X_HP,
                                                           double margin) const {
  std::vector<RawContact> raw = Query(peg, hole, X_HP, margin, options.flat_gap_tolerance,
                                      tolerance, std::cos(options.cluster_normal_angle))
                                    .Run();
  // Deepest first; ties broken by position so that the result does not depend on the
  // traversal order.
  std::sort(raw.begin(), raw.end(), [](const RawContact& a, const RawContact& b) {
    return std::tie(a.gap, a.p_H.x(), a.p_H.y(), a.p_H.z(), a.n_H.x(), a.n_H.y()) <
           std::tie(b.gap, b.p_H.x(), b.p_H.y(), b.p_H.z(), b.n_H.x(), b.n_H.y());
  });
  const double persistence = kPersistenceTolerances * tolerance;
  const double cos_link = std::cos(options.cluster_normal_angle);
  // Gaps level to this are one flat contact: the option plus the meshes' own flatness
  // (float rounding of STL coordinates).
  const double flat_tie = options.flat_gap_tolerance + peg.flatness + hole.flatness;
  DropDeeperWaysOut(raw, cos_link);
  const int n = static_cast<int>(raw.size());

  // Union-find in order of depth: a root is always its cluster's deepest member.
  std::vector<int> parent(n);
  std::unordered_map<int, std::vector<int>> done_by_feature;
  // On a planar face of the hole part all members are linked (normals permitting): a convex
  // peg's distance to a plane has a single minimum (set), so they are one contact however
  // sparse its vertices. There the clusters' roots stand for their members.
  std::unordered_map<int, std::vector<int>> planar_roots;
  std::vector<int> roots;
  for (int i = 0; i < n; ++i) {
    const Feature& feature = hole.features[raw[i].hole_feature];
    const bool planar = feature.flat && feature.kind == FeatureKind::kPatch;
    std::vector<int>& candidates =
        planar ? planar_roots[raw[i].hole_feature] : done_by_feature[raw[i].hole_feature];
    roots.clear();
    for (int j : candidates) {
      if (raw[i].n_H.dot(raw[j].n_H) < cos_link) continue;
      const double reach = std::max(raw[i].link, raw[j].link);
      if (!planar && (raw[i].p_H - raw[j].p_H).squaredNorm() > reach * reach) continue;
      roots.push_back(FindRoot(parent, j));
    }
    std::sort(roots.begin(), roots.end());
    roots.erase(std::unique(roots.begin(), roots.end()), roots.end());
    if (roots.empty()) {
      parent[i] = i;
    } else {
      // i joins the deepest cluster it touches. It is the saddle between that one and each
      // other: one whose minimum lies less than `persistence` below it is a ripple.
      parent[i] = roots.front();
      for (std::size_t k = 1; k < roots.size(); ++k) {
        if (raw[i].gap - raw[roots[k]].gap < persistence) parent[roots[k]] = roots.front();
      }
    }
    if (!planar) {
      candidates.push_back(i);
    } else if (parent[i] == i) {
      candidates.push_back(i);
    } else if (roots.size() > 1) {
      std::erase_if(candidates, [&](int r) { return FindRoot(parent, r) != r; });
    }
  }

  std::map<int, std::vector<int>> members;  // root -> members, deepest first
  for (int i = 0; i < n; ++i) members[FindRoot(parent, i)].push_back(i);

  std::vector<MeshContactCluster> clusters;
  for (const auto& [root, list] : members) {
    const RawContact& deepest = raw[root];
    MeshContactCluster cluster;
    cluster.num_feature_pairs = static_cast<int>(list.size());
    Vector3d normal_sum = Vector3d::Zero();
    for (int i : list) {
      const double distance = (raw[i].p_H - deepest.p_H).norm();
      cluster.extent = std::max(cluster.extent, distance);
      if (raw[i].gap <= deepest.gap + tolerance) {
        cluster.spread = std::max(cluster.spread, distance + raw[i].spread);
      }
      // The deepest point's neighbours within its link radius (the facets around it, the
      // same point seen from both sides of an edge) that are as deep within the tessellation
      // tolerance: their mean normal is closer to the true surface's than one facet's, and
      // it stays that of the reported point (not of the middle of a long conforming
      // contact), so that p + gap n remains on the peg to within |gap| pi / segments.
      if (distance <= deepest.link && raw[i].gap <= deepest.gap + tolerance) {
        normal_sum += raw[i].n_H;
      }
    }
    const Vector3d normal = normal_sum.norm() > 0.5 ? normal_sum.normalized() : deepest.n_H;
    cluster.points.push_back(ToContactPoint(deepest, normal, deepest.gap));

    // The gap constant over a face or along a curve of the hole part: a face contact (a
    // face flat on a face, a side flush with a wall) or a ring (a centred peg against the
    // wall or the mouth edge). Report the points that span it, by farthest-point sampling
    // over the level members: up to 4 on a planar face, 2 along a straight edge, 3 on a
    // curved face or curve (as AnalyticContact reports a ring or an arc) — there only if
    // the level set is wider than a few facets, since a tessellation's symmetry alone
    // makes two neighbouring facets tie.
    const Feature& feature = hole.features[deepest.hole_feature];
    if (feature.kind != FeatureKind::kCorner) {
      const bool patch = feature.kind == FeatureKind::kPatch;
      const std::size_t max_points = !feature.flat ? 3 : patch ? 4 : 2;
      std::vector<int> level;
      for (int i : list) {
        if (raw[i].gap <= deepest.gap + flat_tie) level.push_back(i);
      }
      double diameter = 0;
      for (int i : level) diameter = std::max(diameter, (raw[i].p_H - deepest.p_H).norm());
      // Points closer than this to a chosen one add nothing to the support polygon (they are
      // duplicates from both sides of a boundary, or one tessellation step away).
      // Members of one cluster measure a point along normals up to cluster_normal_angle
      // apart, which moves its foot by up to |gap| tan(angle).
      double separation =
          std::max(0.1 * diameter,
                   kSamePoint + std::abs(deepest.gap) * std::tan(options.cluster_normal_angle));
      if (!feature.flat) separation = std::max(separation, kCurvedLevelLinks * deepest.link);
      std::vector<int> chosen{root};
      while (chosen.size() < max_points && diameter > separation) {
        int best = -1;
        double best_distance = separation;
        for (int i : level) {
          double nearest = std::numeric_limits<double>::infinity();
          for (int c : chosen) nearest = std::min(nearest, (raw[i].p_H - raw[c].p_H).norm());
          if (nearest > best_distance) {
            best_distance = nearest;
            best = i;
          }
        }
        if (best < 0) break;
        chosen.push_back(best);
        cluster.points.push_back(ToContactPoint(raw[best], normal, raw[best].gap));
      }
    }
    clusters.push_back(std::move(cluster));
  }
  return clusters;
}

std::vector<MeshContactCluster> FclContact::FindContactClusters(const Isometry3d& X_HP,
                                                                double margin) const {
  FM_DEMAND(X_HP.matrix().allFinite(), "non-finite peg pose");
  FM_DEMAND(std::isfinite(margin) && margin >= 0, "margin must be >= 0 and finite");
  return impl_->Clusters(X_HP, margin);
}

std::vector<ContactPoint> FclContact::FindContacts(const Isometry3d& X_HP, double margin) const {
  std::vector<ContactPoint> contacts;
  for (MeshContactCluster& cluster : FindContactClusters(X_HP, margin)) {
    for (ContactPoint& point : cluster.points) contacts.push_back(std::move(point));
  }
  SortContacts(contacts);
  return contacts;
}

bool FclContact::MeshesIntersect(const Isometry3d& X_HP) const {
  FM_DEMAND(X_HP.matrix().allFinite(), "non-finite peg pose");
  // Copies, so that concurrent queries never share a transform (construction from the
  // geometry would also recompute the geometry's own AABB, a write to shared data).
  fcl::CollisionObjectd peg_object = impl_->peg_object;
  peg_object.setTransform(X_HP);
  peg_object.computeAABB();
  const fcl::CollisionObjectd hole_object = impl_->hole_object;
  fcl::CollisionRequestd request(kOneContact, /*enable_contact=*/false);
  fcl::CollisionResultd result;
  fcl::collide(&hole_object, &peg_object, request, result);
  return result.isCollision();
}

std::optional<double> FclContact::MeshDistance(const Isometry3d& X_HP) const {
  // fcl::distance on intersecting meshes returns -1 with meaningless points: ask first.
  if (MeshesIntersect(X_HP)) return std::nullopt;
  fcl::CollisionObjectd peg_object = impl_->peg_object;
  peg_object.setTransform(X_HP);
  peg_object.computeAABB();
  const fcl::CollisionObjectd hole_object = impl_->hole_object;
  fcl::DistanceRequestd request;
  fcl::DistanceResultd result;
  const double distance = fcl::distance(&hole_object, &peg_object, request, result);
  if (!(distance >= 0)) return std::nullopt;
  return distance;
}

FclContact MakeFclContact(const io::Task& task, int segments) {
  using geometry::HoleShape;
  using geometry::PegShape;
  if (task.kind != io::TaskKind::kPegInHole || !task.hole || task.dimension != 3) {
    throw std::invalid_argument("MakeFclContact: only 3D peg-in-hole tasks have meshes (got a " +
                                std::to_string(task.dimension) + "D " +
                                std::string(io::ToString(task.kind)) + " task)");
  }
  const geometry::Peg& peg = task.peg;
  const geometry::Hole& hole = *task.hole;
  if (peg.shape == PegShape::kRectangle || hole.shape == HoleShape::kSlot) {
    throw std::invalid_argument("MakeFclContact: a " + std::string(geometry::ToString(peg.shape)) +
                                " peg in a " + std::string(geometry::ToString(hole.shape)) +
                                " hole is planar: it has no mesh");
  }
  const TriangleMesh peg_mesh = peg.shape == PegShape::kCylinder
                                    ? TessellateCylinderPeg(peg, segments)
                                    : TessellateBoxPeg(peg);
  const TriangleMesh hole_mesh = hole.shape == HoleShape::kRound
                                     ? TessellateRoundHoleBlock(hole, segments)
                                     : TessellateSquareHoleBlock(hole);
  FclContactOptions options;
  // The polygons' departure from the true circles; the chamfer's top circle is the largest.
  options.tessellation_tolerance =
      (peg.shape == PegShape::kCylinder ? TessellationTolerance(peg.radius, segments) : 0) +
      (hole.shape == HoleShape::kRound ? TessellationTolerance(hole.radius + hole.chamfer, segments)
                                       : 0);
  return FclContact(peg_mesh, hole_mesh, options);
}

}  // namespace finemotion::contact
