// Mesh-based contact: the tessellations of the parametric parts (closed, outward, on the
// true surfaces), STL input and output, and FclContact — closed-form poses against the
// tessellated parts, cross-checks against FCL's own distance and collision queries, and a
// differential test against the analytic cylinder model.

#include "contact/fcl_contact.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <numbers>
#include <optional>
#include <random>
#include <set>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "contact/analytic_contact.h"
#include "contact/stl_mesh.h"
#include "contact/tessellation.h"
#include "geometry/pose.h"
#include "io/input_error.h"
#include "io/task_loader.h"
#include "tests/support/sample_scale.h"
#include "tests/support/scratch_dir.h"

namespace finemotion::contact {
namespace {

namespace fs = std::filesystem;
using Eigen::Isometry3d;
using Eigen::Vector3d;
using ::testing::HasSubstr;

constexpr double kPi = std::numbers::pi;
constexpr double kDeg = kPi / 180.0;
// Rounding of coordinates and volumes of centimetre parts: a few ulps.
constexpr double kRoundoff = 1e-15;
// Relative rounding of a signed volume summed over ~2000 tetrahedra of centimetre size.
constexpr double kVolumeRoundoff = 1e-12;

geometry::Peg Cylinder(double r = 10e-3, double L = 40e-3) {
  return {geometry::PegShape::kCylinder, r, L, 0.2};
}
geometry::Peg Box(double r = 10e-3, double L = 40e-3) {
  return {geometry::PegShape::kBox, r, L, 0.2};
}
geometry::Hole RoundHole(double R = 10.02e-3, double depth = 30e-3, double chamfer = 0,
                         double angle = 45 * kDeg) {
  return {geometry::HoleShape::kRound, R, depth, chamfer, angle};
}
geometry::Hole SquareHole(double R = 10.02e-3, double depth = 30e-3, double chamfer = 0,
                          double angle = 45 * kDeg) {
  return {geometry::HoleShape::kSquare, R, depth, chamfer, angle};
}

// Area of the regular n-gon inscribed in a circle of radius r.
double PolygonArea(double r, int n) { return 0.5 * n * r * r * std::sin(2 * kPi / n); }
// Frustum between similar sections of areas a1, a2, height h.
double Frustum(double a1, double a2, double h) { return h / 3 * (a1 + std::sqrt(a1 * a2) + a2); }

// An implementation of "closed and consistently oriented" independent of
// DescribeMeshDefect: every undirected edge is used by exactly two triangles, once each way.
::testing::AssertionResult IsWatertight(const TriangleMesh& mesh) {
  std::map<std::pair<int, int>, std::vector<int>> uses;  // sorted edge -> +1 / -1 per use
  for (const auto& t : mesh.triangles) {
    for (int k = 0; k < 3; ++k) {
      const int a = t[k];
      const int b = t[(k + 1) % 3];
      uses[{std::min(a, b), std::max(a, b)}].push_back(a < b ? 1 : -1);
    }
  }
  for (const auto& [edge, directions] : uses) {
    if (directions.size() != 2 || directions[0] + directions[1] != 0) {
      return ::testing::AssertionFailure()
             << "edge " << edge.first << "-" << edge.second << " used " << directions.size()
             << " times, directions sum " << (directions.empty() ? 0 : directions[0]) << "...";
    }
  }
  return ::testing::AssertionSuccess();
}

Vector3d Normal(const TriangleMesh& mesh, int f) {
  const auto& t = mesh.triangles[f];
  const Vector3d& a = mesh.vertices[t[0]];
  return (mesh.vertices[t[1]] - a).cross(mesh.vertices[t[2]] - a).normalized();
}

double Rho(const Vector3d& p) { return std::hypot(p.x(), p.y()); }

// ---------------------------------------------------------------------------------------
// Tessellation

TEST(TessellationTest, ToleranceIsTheSagittaOfTheInscribedPolygon) {
  EXPECT_NEAR(TessellationTolerance(1.0, 4), 1 - std::cos(kPi / 4), kRoundoff);
  EXPECT_NEAR(TessellationTolerance(2.0, 3), 2 * (1 - std::cos(kPi / 3)), kRoundoff);
  // 256-gon on 10 mm: 0.753 um (the number tessellation.h quotes).
  EXPECT_NEAR(TessellationTolerance(10e-3, 256), 7.5298e-7, 1e-10);
  // Measured: the middle of a polygon edge is the point farthest inside the circle.
  const int n = 256;
  const double r = 10e-3;
  const TriangleMesh peg = TessellateCylinderPeg(Cylinder(r), n);
  double deepest = 0;
  for (int k = 0; k < n; ++k) {
    const Vector3d a(r * std::cos(2 * kPi * k / n), r * std::sin(2 * kPi * k / n), 0);
    const Vector3d b(r * std::cos(2 * kPi * (k + 1) / n), r * std::sin(2 * kPi * (k + 1) / n), 0);
    deepest = std::max(deepest, r - Rho(0.5 * (a + b)));
  }
  EXPECT_NEAR(deepest, TessellationTolerance(r, n), kRoundoff);
}

TEST(TessellationTest, CylinderPegIsClosedOutwardAndOnTheTrueSurface) {
  for (int n : {3, 8, 17, 256}) {
    SCOPED_TRACE("segments " + std::to_string(n));
    const double r = 10e-3, L = 40e-3;
    const TriangleMesh mesh = TessellateCylinderPeg(Cylinder(r, L), n);
    EXPECT_TRUE(IsWatertight(mesh));
    EXPECT_EQ(DescribeMeshDefect(mesh), "");
    // Discs of nested rings: about 3 n triangles each, no vertex shared by many (a fan's
    // centre would be in all n).
    std::map<int, int> end_triangles_at;
    int side = 0;
    for (std::size_t f = 0; f < mesh.triangles.size(); ++f) {
      if (mesh.triangle_features[f] == "peg.side") {
        ++side;
      } else {
        for (int v : mesh.triangles[f]) ++end_triangles_at[v];
      }
    }
    EXPECT_EQ(side, 2 * n);
    for (const auto& [v, count] : end_triangles_at) EXPECT_LE(count, 16) << "vertex " << v;
    EXPECT_LE(mesh.triangles.size(), static_cast<std::size_t>(2 * n + 2 * 3 * n));
    // Divergence theorem: exactly the prism's volume; inside the true cylinder by at most
    // the side area times the tolerance.
    const double volume = SignedVolume(mesh);
    EXPECT_NEAR(volume, PolygonArea(r, n) * L, kVolumeRoundoff * volume);
    const double true_volume = kPi * r * r * L;
    EXPECT_GT(true_volume, volume);
    EXPECT_LT(true_volume - volume, 2 * kPi * r * L * TessellationTolerance(r, n));
    for (const Vector3d& v : mesh.vertices) {
      // On an end face (inside the rim) or on the rims themselves.
      const bool on_end = std::abs(v.z()) < kRoundoff || std::abs(v.z() - L) < kRoundoff;
      EXPECT_TRUE(on_end) << v.transpose();
      EXPECT_LE(Rho(v), r + kRoundoff) << v.transpose();
    }
    for (int f = 0; f < static_cast<int>(mesh.triangles.size()); ++f) {
      const Vector3d nrm = Normal(mesh, f);
      const std::string& name = mesh.triangle_features[f];
      if (name == "peg.face.bottom") {
        EXPECT_NEAR(nrm.z(), -1, kRoundoff);
      } else if (name == "peg.face.top") {
        EXPECT_NEAR(nrm.z(), 1, kRoundoff);
      } else {
        ASSERT_EQ(name, "peg.side");
        const auto& t = mesh.triangles[f];
        const Vector3d centroid =
            (mesh.vertices[t[0]] + mesh.vertices[t[1]] + mesh.vertices[t[2]]) / 3;
        EXPECT_NEAR(nrm.z(), 0, kRoundoff);
        EXPECT_GT(nrm.dot(Vector3d(centroid.x(), centroid.y(), 0)), 0);  // away from the axis
        // Every point of a side facet lies inside the true side, by at most the tolerance.
        EXPECT_GE(r - Rho(centroid), 0);
        EXPECT_LE(r - Rho(centroid), TessellationTolerance(r, n) + kRoundoff);
      }
    }
  }
}

TEST(TessellationTest, BoxPegIsClosedOutwardAndExact) {
  const double r = 10e-3, L = 40e-3;
  const TriangleMesh mesh = TessellateBoxPeg(Box(r, L));
  EXPECT_TRUE(IsWatertight(mesh));
  EXPECT_EQ(DescribeMeshDefect(mesh), "");
  EXPECT_EQ(mesh.triangles.size(), 12u);
  EXPECT_NEAR(SignedVolume(mesh), 4 * r * r * L, kVolumeRoundoff * r * r * L);
  for (const Vector3d& v : mesh.vertices) {
    EXPECT_NEAR(std::abs(v.x()), r, kRoundoff);
    EXPECT_NEAR(std::abs(v.y()), r, kRoundoff);
    EXPECT_TRUE(std::abs(v.z()) < kRoundoff || std::abs(v.z() - L) < kRoundoff);
  }
}

struct HoleCase {
  int segments;
  double chamfer;
  double angle;
};

class TessellationRoundHoleTest : public ::testing::TestWithParam<HoleCase> {};

TEST_P(TessellationRoundHoleTest, BlockIsClosedOutwardAndOnTheTrueSurfaces) {
  const HoleCase c = GetParam();
  const double R = 10.02e-3, depth = 30e-3;
  const geometry::Hole hole = RoundHole(R, depth, c.chamfer, c.angle);
  const TriangleMesh mesh = TessellateRoundHoleBlock(hole, c.segments);
  EXPECT_TRUE(IsWatertight(mesh));
  EXPECT_EQ(DescribeMeshDefect(mesh), "");

  const HoleBlockExtents block = HoleBlockExtentsOf(hole);
  EXPECT_NEAR(block.half_width, R + c.chamfer + std::max(4 * R, 10e-3), kRoundoff);
  EXPECT_NEAR(block.floor, std::max(R, 5e-3), kRoundoff);
  const double W = block.half_width;
  const double bottom = depth + block.floor;
  const double h_c = c.chamfer * std::tan(c.angle);
  const int n = c.segments;

  // Volume: the block minus the polygonal bore and chamfer frustum, exactly; the true block
  // differs by at most the bore's and chamfer's areas times the tessellation tolerance.
  const double a_bore = PolygonArea(R, n);
  const double a_mouth = PolygonArea(R + c.chamfer, n);
  const double exact = 4 * W * W * bottom - a_bore * (depth - h_c) - Frustum(a_mouth, a_bore, h_c);
  const double volume = SignedVolume(mesh);
  EXPECT_NEAR(volume, exact, kVolumeRoundoff * volume);
  const double true_volume = 4 * W * W * bottom - kPi * R * R * (depth - h_c) -
                             Frustum(kPi * (R + c.chamfer) * (R + c.chamfer), kPi * R * R, h_c);
  const double bore_area = 2 * kPi * R * depth + kPi * R * R + 2 * kPi * (R + c.chamfer) * h_c;
  EXPECT_GT(volume, true_volume);  // the polygonal bore is narrower
  EXPECT_LT(volume - true_volume, bore_area * TessellationTolerance(R + c.chamfer, n));

  // Every vertex lies on one of the block's true surfaces.
  const double tan_a = std::tan(c.angle);
  for (const Vector3d& v : mesh.vertices) {
    const double rho = Rho(v);
    const bool top = std::abs(v.z()) < kRoundoff && rho >= R + c.chamfer - kRoundoff;
    const bool chamfer = c.chamfer > 0 && v.z() <= kRoundoff && v.z() >= -h_c - kRoundoff &&
                         std::abs(rho - (R + c.chamfer + v.z() / tan_a)) < 1e-14;
    const bool wall =
        std::abs(rho - R) < kRoundoff && v.z() <= -h_c + kRoundoff && v.z() >= -depth - kRoundoff;
    const bool hole_bottom = std::abs(v.z() + depth) < kRoundoff && rho <= R + kRoundoff;
    const bool outer =
        (std::abs(std::abs(v.x()) - W) < kRoundoff || std::abs(std::abs(v.y()) - W) < kRoundoff) &&
        std::abs(v.x()) <= W + kRoundoff && std::abs(v.y()) <= W + kRoundoff;
    const bool underside = std::abs(v.z() + bottom) < kRoundoff;
    EXPECT_TRUE(top || chamfer || wall || hole_bottom || (outer && v.z() <= 0) || underside)
        << v.transpose();
  }

  // Faces carry their parametric names, and their normals point out of the material.
  std::map<std::string, int> count;
  for (int f = 0; f < static_cast<int>(mesh.triangles.size()); ++f) {
    const std::string& name = mesh.triangle_features[f];
    ++count[name];
    const Vector3d nrm = Normal(mesh, f);
    const auto& t = mesh.triangles[f];
    const Vector3d centroid = (mesh.vertices[t[0]] + mesh.vertices[t[1]] + mesh.vertices[t[2]]) / 3;
    const Vector3d radial = Vector3d(centroid.x(), centroid.y(), 0).normalized();
    if (name == "hole.top" || name == "hole.bottom") {
      EXPECT_NEAR(nrm.z(), 1, kRoundoff) << name;
    } else if (name == "hole.wall") {
      EXPECT_NEAR(nrm.z(), 0, kRoundoff);
      EXPECT_LT(nrm.dot(radial), -std::cos(2 * kPi / n));  // toward the axis
      EXPECT_GE(R - Rho(centroid), 0);  // the mesh wall stands inside the true wall
      EXPECT_LE(R - Rho(centroid), TessellationTolerance(R, n) + kRoundoff);
    } else if (name == "hole.chamfer") {
      // A facet of the polygonal frustum rises w tan(alpha) over its apothems' difference
      // w cos(pi / n): slightly steeper than the cone.
      EXPECT_NEAR(nrm.z(), std::cos(std::atan(std::tan(c.angle) / std::cos(kPi / n))), 1e-14);
      EXPECT_LT(nrm.dot(radial), 0);
    } else {
      ASSERT_EQ(name, "hole.outer");
    }
  }
  EXPECT_EQ(count["hole.wall"], 2 * n);
  EXPECT_GE(count["hole.bottom"], n);
  EXPECT_EQ(count["hole.chamfer"], c.chamfer > 0 ? 2 * n : 0);
  EXPECT_GE(count["hole.top"], n + 4);
}

INSTANTIATE_TEST_SUITE_P(TessellationCases, TessellationRoundHoleTest,
                         ::testing::Values(HoleCase{3, 0, 0}, HoleCase{7, 0, 0}, HoleCase{8, 0, 0},
                                           HoleCase{256, 0, 0}, HoleCase{256, 1e-3, 45 * kDeg},
                                           HoleCase{64, 0.5e-3, 30 * kDeg},
                                           HoleCase{9, 2e-3, 60 * kDeg}));

TEST(TessellationTest, SquareHoleBlockIsClosedOutwardAndExact) {
  for (double chamfer : {0.0, 1e-3}) {
    SCOPED_TRACE("chamfer " + std::to_string(chamfer));
    const double R = 10.02e-3, depth = 30e-3, angle = 45 * kDeg;
    const geometry::Hole hole = SquareHole(R, depth, chamfer, angle);
    const TriangleMesh mesh = TessellateSquareHoleBlock(hole);
    EXPECT_TRUE(IsWatertight(mesh));
    EXPECT_EQ(DescribeMeshDefect(mesh), "");
    const HoleBlockExtents block = HoleBlockExtentsOf(hole);
    const double W = block.half_width;
    const double h_c = chamfer * std::tan(angle);
    const double a_bore = 4 * R * R;
    const double a_mouth = 4 * (R + chamfer) * (R + chamfer);
    const double exact =
        4 * W * W * (depth + block.floor) - a_bore * (depth - h_c) - Frustum(a_mouth, a_bore, h_c);
    EXPECT_NEAR(SignedVolume(mesh), exact, kVolumeRoundoff * exact);
    for (int f = 0; f < static_cast<int>(mesh.triangles.size()); ++f) {
      if (mesh.triangle_features[f] != "hole.wall") continue;
      const Vector3d nrm = Normal(mesh, f);
      const auto& t = mesh.triangles[f];
      const Vector3d& v = mesh.vertices[t[0]];
      // A wall of the square bore: |x| = R facing -x sign(x), or |y| = R likewise.
      const bool x_wall = std::abs(std::abs(nrm.x()) - 1) < kRoundoff;
      const double coordinate = x_wall ? v.x() : v.y();
      EXPECT_NEAR(std::abs(coordinate), R, kRoundoff);
      EXPECT_NEAR(x_wall ? nrm.x() : nrm.y(), -std::copysign(1.0, coordinate), kRoundoff);
    }
  }
}

TEST(TessellationTest, RejectsInvalidParts) {
  EXPECT_THROW(TessellateCylinderPeg(Cylinder(0)), std::invalid_argument);
  EXPECT_THROW(TessellateCylinderPeg(Cylinder(10e-3, -1)), std::invalid_argument);
  EXPECT_THROW(TessellateCylinderPeg(Cylinder(), 2), std::invalid_argument);
  EXPECT_THROW(TessellateCylinderPeg(Box()), std::invalid_argument);
  EXPECT_THROW(TessellateBoxPeg(Cylinder()), std::invalid_argument);
  EXPECT_THROW(TessellateBoxPeg(Box(std::nan(""))), std::invalid_argument);
  EXPECT_THROW(TessellateRoundHoleBlock(SquareHole()), std::invalid_argument);
  EXPECT_THROW(TessellateRoundHoleBlock(RoundHole(10e-3, 0)), std::invalid_argument);
  EXPECT_THROW(TessellateRoundHoleBlock(RoundHole(), 2), std::invalid_argument);
  EXPECT_THROW(TessellateRoundHoleBlock(RoundHole(10e-3, 30e-3, 1e-3, 0)), std::invalid_argument);
  EXPECT_THROW(TessellateRoundHoleBlock(RoundHole(10e-3, 30e-3, 1e-3, 90 * kDeg)),
               std::invalid_argument);
  EXPECT_THROW(TessellateRoundHoleBlock(RoundHole(10e-3, 30e-3, -1e-3)), std::invalid_argument);
  // A chamfer reaching the bottom leaves no wall.
  EXPECT_THROW(TessellateRoundHoleBlock(RoundHole(10e-3, 1e-3, 2e-3, 45 * kDeg)),
               std::invalid_argument);
  EXPECT_THROW(TessellateSquareHoleBlock(RoundHole()), std::invalid_argument);
  try {
    TessellateCylinderPeg(Cylinder(-1e-3));
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("peg.radius"));
  }
}

TEST(TessellationTest, DefectsAreDescribed) {
  const TriangleMesh good = TessellateBoxPeg(Box());
  ASSERT_EQ(DescribeMeshDefect(good), "");
  TriangleMesh flipped = good;
  std::swap(flipped.triangles[3][0], flipped.triangles[3][1]);
  EXPECT_THAT(DescribeMeshDefect(flipped), HasSubstr("edge"));
  EXPECT_FALSE(IsWatertight(flipped));
  TriangleMesh open = good;
  open.triangles.pop_back();
  open.triangle_features.pop_back();
  EXPECT_THAT(DescribeMeshDefect(open), HasSubstr("no opposite half-edge"));
  TriangleMesh inside_out = good;
  for (auto& t : inside_out.triangles) std::swap(t[0], t[1]);
  EXPECT_TRUE(IsWatertight(inside_out));  // closed, but its normals point in
  EXPECT_THAT(DescribeMeshDefect(inside_out), HasSubstr("not positive"));
  TriangleMesh out_of_range = good;
  out_of_range.triangles[0][2] = 99;
  EXPECT_THAT(DescribeMeshDefect(out_of_range), HasSubstr("refers to vertex 99"));
  TriangleMesh repeated = good;
  repeated.triangles[0][1] = repeated.triangles[0][0];
  EXPECT_THAT(DescribeMeshDefect(repeated), HasSubstr("repeats a vertex"));
  TriangleMesh flat = good;
  flat.vertices[flat.triangles[0][2]] =
      0.5 * (flat.vertices[flat.triangles[0][0]] + flat.vertices[flat.triangles[0][1]]);
  EXPECT_THAT(DescribeMeshDefect(flat), HasSubstr("zero area"));
  TriangleMesh names = good;
  names.triangle_features.pop_back();
  EXPECT_THAT(DescribeMeshDefect(names), HasSubstr("names"));
}

// ---------------------------------------------------------------------------------------
// STL

// Float rounding of a coordinate of size x in a binary STL: half an ulp of float.
double FloatRounding(double x) { return std::abs(x) * 6e-8 + 1e-30; }

// Each test gets a fresh folder of its own, so tests can run in parallel (ctest -j).
class StlFileTest : public ::testing::Test {
 protected:
  test_support::ScratchDir scratch_{"finemotion_stl"};
  const fs::path root_ = scratch_.path();
};

void ExpectSameSurface(const TriangleMesh& read, const TriangleMesh& original) {
  ASSERT_EQ(read.triangles.size(), original.triangles.size());
  EXPECT_EQ(read.vertices.size(), original.vertices.size());  // welded back together
  EXPECT_TRUE(read.triangle_features.empty());
  for (std::size_t f = 0; f < read.triangles.size(); ++f) {
    for (int k = 0; k < 3; ++k) {
      const Vector3d& a = read.vertices[read.triangles[f][k]];
      const Vector3d& b = original.vertices[original.triangles[f][k]];
      for (int c = 0; c < 3; ++c) ASSERT_NEAR(a[c], b[c], FloatRounding(b[c])) << f;
    }
  }
  EXPECT_EQ(DescribeMeshDefect(read), "");
}

TEST(StlTest, BinaryRoundTrip) {
  const TriangleMesh original = TessellateRoundHoleBlock(RoundHole(10.02e-3, 30e-3, 1e-3), 64);
  const std::string bytes = ToBinaryStl(original);
  EXPECT_EQ(bytes.size(), 84 + 50 * original.triangles.size());
  EXPECT_NE(bytes.substr(0, 5), "solid");
  ExpectSameSurface(ParseStl(bytes, "memory"), original);
  // Written and read back in millimetres.
  const TriangleMesh back = ParseStl(ToBinaryStl(original, 1e-3), "memory", 1e-3);
  ExpectSameSurface(back, original);
}

TEST_F(StlFileTest, FileRoundTrip) {
  const TriangleMesh original = TessellateCylinderPeg(Cylinder(), 32);
  const fs::path path = root_ / "peg.stl";
  WriteBinaryStl(original, path, 1e-3);
  EXPECT_EQ(fs::file_size(path), 84 + 50 * original.triangles.size());
  ExpectSameSurface(ReadStl(path, 1e-3), original);
}

constexpr const char* kTetrahedronAscii = R"(solid tetra made by hand
  facet normal 0 0 -1
    outer loop
      vertex 0 0 0
      vertex 0 1 0
      vertex 1 0 0
    endloop
  endfacet
  facet normal 0 -1 0
    outer loop
      vertex 0 0 0
      vertex 1 0 0
      vertex 0 0 1
    endloop
  endfacet
  facet normal -1 0 0
    outer loop
      vertex 0 0 0
      vertex 0 0 1
      vertex 0 1 0
    endloop
  endfacet
  facet normal 0.577 0.577 0.577
    outer loop
      vertex +1.0 0 0
      vertex 0 1E0 0
      vertex 0 0 1e+0
    endloop
  endfacet
endsolid tetra
)";

TEST(StlTest, AsciiParse) {
  const TriangleMesh mesh = ParseStl(kTetrahedronAscii, "tetra.stl", 2e-3);
  EXPECT_EQ(mesh.vertices.size(), 4u);
  EXPECT_EQ(mesh.triangles.size(), 4u);
  EXPECT_EQ(DescribeMeshDefect(mesh), "");
  EXPECT_NEAR(SignedVolume(mesh), std::pow(2e-3, 3) / 6, kRoundoff * 1e-6);
  // Several solids in one file (some exporters write one per part) and CRLF line ends.
  std::string twice = std::string(kTetrahedronAscii) + kTetrahedronAscii;
  std::string crlf;
  for (char c : twice) {
    if (c == '\n') crlf += '\r';
    crlf += c;
  }
  EXPECT_EQ(ParseStl(crlf, "twice.stl").triangles.size(), 8u);
}

TEST(StlTest, AsciiFileFromTheDataFolder) {
  const fs::path path = fs::path(FINEMOTION_SOURCE_DIR) / "data/meshes/tetrahedron_ascii.stl";
  const TriangleMesh mesh = ReadStl(path, 1e-3);
  EXPECT_EQ(mesh.triangles.size(), 4u);
  EXPECT_EQ(DescribeMeshDefect(mesh), "");
  EXPECT_NEAR(SignedVolume(mesh), std::pow(10e-3, 3) / 6, 1e-18);
}

TEST(StlTest, BinaryWhoseHeaderSaysSolid) {
  std::string bytes = ToBinaryStl(TessellateBoxPeg(Box()));
  bytes.replace(0, 5, "solid");  // as some CAD exporters write
  EXPECT_EQ(ParseStl(bytes, "cad.stl").triangles.size(), 12u);
}

TEST(StlTest, FacetWithoutAreaIsDropped) {
  const std::string text =
      "solid s\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 0 0 0\nvertex 1 0 0\n"
      "endloop\nendfacet\n" +
      std::string(kTetrahedronAscii).substr(std::string("solid tetra made by hand\n").size());
  EXPECT_EQ(ParseStl(text, "s.stl").triangles.size(), 4u);
}

struct Malformed {
  std::string name;
  std::string bytes;
  std::string reason;  // a part of the message
};

TEST(StlTest, MalformedFilesAreRejectedWithFileAndReason) {
  const std::string binary = ToBinaryStl(TessellateBoxPeg(Box()));
  std::string nan_binary = binary;
  const float nan = std::nanf("");
  std::memcpy(&nan_binary[84 + 12], &nan, 4);  // first vertex of the first facet
  std::string zero_facets = binary.substr(0, 84);
  zero_facets[80] = zero_facets[81] = zero_facets[82] = zero_facets[83] = '\0';
  const std::string ascii = kTetrahedronAscii;
  auto replace = [&](const std::string& from, const std::string& to) {
    std::string s = ascii;
    s.replace(s.find(from), from.size(), to);
    return s;
  };
  const std::vector<Malformed> cases = {
      {"empty", "", "not an STL file"},
      {"short", "hello", "not an STL file"},
      {"truncated binary", binary.substr(0, binary.size() - 7), "truncated binary STL"},
      {"overlong binary", binary + "xx", "overlong binary STL"},
      {"binary without facets", zero_facets, "no facets"},
      {"non-finite binary", nan_binary, "non-finite"},
      {"truncated ascii", ascii.substr(0, ascii.find("endloop")), "end of the file"},
      {"missing endloop", replace("endloop", "endloops"), "expected 'endloop'"},
      {"bad number", replace("vertex 0 1 0", "vertex 0 1x 0"), "expected a number"},
      {"missing coordinate", replace("vertex 0 1 0", "vertex 0 1"), "expected a number"},
      {"nan coordinate", replace("vertex 0 1 0", "vertex 0 nan 0"), "not finite"},
      {"four vertices", replace("vertex 0 1 0\n", "vertex 0 1 0\nvertex 1 1 1\n"),
       "expected 'endloop'"},
      {"no endsolid", ascii.substr(0, ascii.find("endsolid")), "expected 'facet' or 'endsolid'"},
      {"junk after endsolid", ascii + "garbage\n", "after 'endsolid'"},
      {"ascii without facets", "solid empty\nendsolid empty\n", "no facets"},
  };
  for (const Malformed& c : cases) {
    SCOPED_TRACE(c.name);
    try {
      ParseStl(c.bytes, "part.stl");
      ADD_FAILURE() << "accepted";
    } catch (const io::InputError& e) {
      EXPECT_THAT(e.what(), HasSubstr("part.stl"));
      EXPECT_THAT(e.what(), HasSubstr(c.reason));
    }
  }
  // ASCII errors name the line.
  try {
    ParseStl(replace("vertex 0 1 0", "vertex 0 1x 0"), "part.stl");
  } catch (const io::InputError& e) {
    EXPECT_EQ(e.where().line, 5);
  }
  EXPECT_THROW(ParseStl(ascii, "part.stl", 0), std::invalid_argument);
  EXPECT_THROW(ParseStl(ascii, "part.stl", std::nan("")), std::invalid_argument);
}

TEST_F(StlFileTest, MissingFileIsReported) {
  try {
    ReadStl(root_ / "nothing.stl");
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("nothing.stl"));
    EXPECT_THAT(e.what(), HasSubstr("cannot open"));
  }
}

// ---------------------------------------------------------------------------------------
// FclContact

// The parts of the differential test and most closed-form cases: a 20 mm peg in a hole with
// 20 um radial clearance, both as 256-gons.
constexpr double kPegRadius = 10e-3;
constexpr double kPegLength = 40e-3;
constexpr double kHoleRadius = 10.02e-3;
constexpr double kHoleDepth = 30e-3;
constexpr int kSegments = kDefaultSegments;
// Exact mesh geometry (planes of the box, the square hole, the bottoms) at centimetre
// coordinates: gaps agree with closed forms to rounding.
constexpr double kExact = 1e-12;

Isometry3d Pose(double x, double y, double z, double roll = 0, double pitch = 0, double yaw = 0) {
  return geometry::ToIsometry(geometry::PoseRpy{x, y, z, roll, pitch, yaw});
}

// The tessellation tolerances of the peg and the hole (tessellation.h): a mesh gap lies in
// [true gap - tol_hole, true gap + tol_peg].
struct Tolerances {
  double peg = 0;
  double hole = 0;
  double Sum() const { return peg + hole; }
};

class FclContactTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    round_ =
        new FclContact(TessellateCylinderPeg(Cylinder(kPegRadius, kPegLength), kSegments),
                       TessellateRoundHoleBlock(RoundHole(kHoleRadius, kHoleDepth), kSegments));
  }
  static void TearDownTestSuite() {
    delete round_;
    round_ = nullptr;
  }
  static const FclContact& Round() { return *round_; }
  static Tolerances RoundTolerances() {
    return {TessellationTolerance(kPegRadius, kSegments),
            TessellationTolerance(kHoleRadius, kSegments)};
  }

 private:
  static const FclContact* round_;
};

const FclContact* FclContactTest::round_ = nullptr;

const ContactPoint* FindFeatures(const std::vector<ContactPoint>& contacts, const std::string& peg,
                                 const std::string& hole) {
  for (const ContactPoint& c : contacts) {
    if (c.peg_feature == peg && c.hole_feature == hole) return &c;
  }
  return nullptr;
}

double Azimuth(const Vector3d& p) { return std::atan2(p.y(), p.x()); }
double AngleBetween(double a, double b) { return std::abs(std::remainder(a - b, 2 * kPi)); }

// Every contact is well formed: unit finite normal, finite gap below the margin, point on
// the hole part's true surface (a round hole here) and witness on the true peg, each within
// its tessellation tolerance. Points lie on a facet's plane, which near the facet's edge
// departs from the mesh by |gap| times the fold angle 2 pi / n; the reported normal is the
// mean of the facets' around the point, which moves the witness by as much.
void ExpectWellFormed(const std::vector<ContactPoint>& contacts, const Isometry3d& X_HP,
                      double margin, const Tolerances& tol, double R = kHoleRadius,
                      double depth = kHoleDepth, double r = kPegRadius, double L = kPegLength,
                      int segments = kSegments) {
  for (const ContactPoint& c : contacts) {
    SCOPED_TRACE(c.peg_feature + " / " + c.hole_feature);
    // Room for rounding in the membership tests below, and for the fold angles.
    const double kSlack = 1e-12 + std::abs(c.gap) * 2 * kPi / segments;
    ASSERT_TRUE(c.p_HC.allFinite());
    ASSERT_TRUE(c.nhat_H.allFinite());
    ASSERT_TRUE(std::isfinite(c.gap));
    EXPECT_NEAR(c.nhat_H.norm(), 1, 1e-12);
    EXPECT_LT(c.gap, margin);
    const Vector3d& p = c.p_HC;
    const double rho = Rho(p);
    const bool on_top = std::abs(p.z()) < kSlack && rho >= R - tol.hole - kSlack;
    const bool on_wall = rho <= R + kSlack && rho >= R - tol.hole - kSlack && p.z() <= kSlack &&
                         p.z() >= -depth - kSlack;
    const bool on_bottom = std::abs(p.z() + depth) < kSlack && rho <= R + kSlack;
    EXPECT_TRUE(on_top || on_wall || on_bottom) << p.transpose();
    const Vector3d w = X_HP.inverse() * (p + c.gap * c.nhat_H);
    const double rho_w = Rho(w);
    const bool on_side = rho_w <= r + kSlack && rho_w >= r - tol.peg - kSlack && w.z() >= -kSlack &&
                         w.z() <= L + kSlack;
    const bool on_end =
        (std::abs(w.z()) < kSlack || std::abs(w.z() - L) < kSlack) && rho_w <= r + kSlack;
    EXPECT_TRUE(on_side || on_end) << w.transpose();
  }
}

// The true gap between the wall of radius R and an upright peg's rim (centre c_xy, radius
// r), measured along the ray from the hole axis at azimuth phi.
double UprightWallGap(double R, double r, const Eigen::Vector2d& c, double phi) {
  const Eigen::Vector2d e(std::cos(phi), std::sin(phi));
  const double along = c.dot(e);
  const double across = c.x() * e.y() - c.y() * e.x();
  return R - (along + std::sqrt(r * r - across * across));
}

class FclUprightTest : public FclContactTest, public ::testing::WithParamInterface<double> {};

// An upright peg offset by dx toward azimuth a touches the wall along a line: at its rim
// (rim against wall) and at the mouth (mouth edge against side), with gap R - r - dx.
TEST_P(FclUprightTest, OffsetPegHasTheWallGapAtRimAndMouth) {
  const double a = GetParam();
  const double dx = 15e-6;
  const double g = kHoleRadius - kPegRadius - dx;  // 5 um
  const double margin = 10e-6;
  const double z = -10e-3;
  const Tolerances tol = RoundTolerances();
  const Isometry3d X_HP = Pose(dx * std::cos(a), dx * std::sin(a), z);
  const std::vector<ContactPoint> contacts = Round().FindContacts(X_HP, margin);
  ASSERT_EQ(contacts.size(), 2u);
  ExpectWellFormed(contacts, X_HP, margin, tol);
  const ContactPoint* rim = FindFeatures(contacts, "peg.rim.bottom", "hole.wall");
  const ContactPoint* mouth = FindFeatures(contacts, "peg.side", "hole.edge.mouth");
  ASSERT_NE(rim, nullptr);
  ASSERT_NE(mouth, nullptr);
  // The tessellation makes the argmin of a nearly conforming contact uncertain along the
  // wall: gap(phi) ~ g + dx (1 - cos phi) stays within the tolerance of g for
  // |phi| <= acos(1 - tol / dx), about 0.45 rad here.
  const double phi_tol = std::acos(1 - tol.Sum() / dx);
  for (const ContactPoint* c : {rim, mouth}) {
    EXPECT_GE(c->gap, g - tol.hole - kExact);
    EXPECT_LE(c->gap, g + tol.peg + kExact);
    EXPECT_LE(AngleBetween(Azimuth(c->p_HC), a), phi_tol);
    // Wherever the tessellation put it, the point is a deepest point of the true contact.
    EXPECT_LE(
        UprightWallGap(kHoleRadius, kPegRadius, X_HP.translation().head<2>(), Azimuth(c->p_HC)),
        g + tol.Sum());
    EXPECT_NEAR(c->nhat_H.z(), 0, kExact);
    EXPECT_LE(AngleBetween(Azimuth(-c->nhat_H), a), phi_tol);
  }
  EXPECT_NEAR(rim->p_HC.z(), z, kExact);
  EXPECT_NEAR(mouth->p_HC.z(), 0, kExact);
  EXPECT_FALSE(rim->normal_on_peg);
  EXPECT_TRUE(mouth->normal_on_peg);
  // Each cluster's spread says how far from its point the true contact may lie: the true
  // ones (at azimuth a, on the wall at the rim's height and on the mouth) are within it.
  const double facet = 2 * kPi * kHoleRadius / kSegments;
  for (const MeshContactCluster& cluster : Round().FindContactClusters(X_HP, margin)) {
    const Vector3d truth(kHoleRadius * std::cos(a), kHoleRadius * std::sin(a),
                         cluster.points.front().hole_feature == "hole.wall" ? z : 0.0);
    EXPECT_LE((cluster.points.front().p_HC - truth).norm(), cluster.spread + 2 * facet);
    EXPECT_GT(cluster.spread, facet);  // a nearly conforming contact: not a point
  }
  // FCL's own distance between the meshes is the smallest gap.
  const std::optional<double> distance = Round().MeshDistance(X_HP);
  ASSERT_TRUE(distance.has_value());
  EXPECT_NEAR(std::min(rim->gap, mouth->gap), *distance, kExact);
}

// Azimuths: along a vertex of both polygons, across the middle of a facet, and two generic.
INSTANTIATE_TEST_SUITE_P(FclAzimuths, FclUprightTest,
                         ::testing::Values(0.0, kPi / kSegments, 0.3, 2.0));

TEST_F(FclContactTest, PegPushedIntoTheWallReportsThePenetrationNotTheFarSide) {
  const double depth_in = 3e-6;
  const double dx = kHoleRadius - kPegRadius + depth_in;
  const Tolerances tol = RoundTolerances();
  const Isometry3d X_HP = Pose(dx * std::cos(0.7), dx * std::sin(0.7), -10e-3);
  const std::vector<ContactPoint> contacts = Round().FindContacts(X_HP);
  ASSERT_EQ(contacts.size(), 2u);
  ExpectWellFormed(contacts, X_HP, kDefaultMargin, tol);
  for (const ContactPoint& c : contacts) {
    EXPECT_GE(c.gap, -depth_in - tol.hole - kExact);
    EXPECT_LE(c.gap, -depth_in + tol.peg + kExact);
    EXPECT_NEAR(c.nhat_H.z(), 0, kExact);  // out through the wall, not up through the top
  }
  EXPECT_NE(FindFeatures(contacts, "peg.rim.bottom", "hole.wall"), nullptr);
  EXPECT_NE(FindFeatures(contacts, "peg.side", "hole.edge.mouth"), nullptr);
  EXPECT_TRUE(Round().MeshesIntersect(X_HP));
  EXPECT_FALSE(Round().MeshDistance(X_HP).has_value());
}

TEST_F(FclContactTest, PegOnTheBottomIsOneFaceContactOfSeveralPoints) {
  const double h = 2e-6;
  const Isometry3d X_HP = Pose(0, 0, -kHoleDepth + h);
  const std::vector<MeshContactCluster> clusters = Round().FindContactClusters(X_HP, 5e-6);
  ASSERT_EQ(clusters.size(), 1u);  // the wall is 20 um away, beyond the margin
  const MeshContactCluster& face = clusters.front();
  EXPECT_GE(face.num_feature_pairs, 3);
  ASSERT_GE(face.points.size(), 3u);
  Eigen::Vector2d centroid = Eigen::Vector2d::Zero();
  for (const ContactPoint& c : face.points) {
    EXPECT_EQ(c.hole_feature, "hole.bottom");
    EXPECT_NEAR(c.gap, h, kExact);
    EXPECT_NEAR(c.nhat_H.z(), 1, kExact);
    EXPECT_NEAR(c.p_HC.z(), -kHoleDepth, kExact);
    centroid += c.p_HC.head<2>() / static_cast<double>(face.points.size());
  }
  // The points span the face: its centre lies inside their polygon, far from its edges.
  const double spread = (face.points[0].p_HC - face.points[1].p_HC).norm();
  EXPECT_GT(spread, kPegRadius);
  EXPECT_LT(centroid.norm(), 0.25 * kPegRadius);
  EXPECT_EQ(Round().FindContacts(X_HP, 5e-6).size(), face.points.size());

  // Tilted by 1e-4 rad about x: a single point, the rim's lowest, h - r sin(theta) above
  // the bottom (the rim vertex at -y lies on the true rim).
  const double tilt = 1e-4;
  const Isometry3d X_tilted = Pose(0, 0, -kHoleDepth + h, tilt);
  const std::vector<ContactPoint> one = Round().FindContacts(X_tilted, 5e-6);
  ASSERT_EQ(one.size(), 1u);
  EXPECT_NEAR(one[0].gap, h - kPegRadius * std::sin(tilt), kExact);
  EXPECT_NEAR(one[0].p_HC.y(), -kPegRadius * std::cos(tilt), 1e-9);
  EXPECT_EQ(one[0].peg_feature, "peg.rim.bottom");
}

// Centred and upright, 20 um from the wall all round: rings of contact, on the wall at the
// rim and on the mouth edge, each reported as three points spread round it, all with the
// clearance (less the polygons' difference) as gap.
TEST_F(FclContactTest, CentredPegTouchesTheWallAllRound) {
  const Isometry3d X_HP = Pose(0, 0, -10e-3);
  const std::vector<MeshContactCluster> clusters = Round().FindContactClusters(X_HP, 25e-6);
  ASSERT_EQ(clusters.size(), 2u);
  const double gap = (kHoleRadius - kPegRadius) * std::cos(kPi / kSegments);
  for (const MeshContactCluster& ring : clusters) {
    ASSERT_EQ(ring.points.size(), 3u);
    Eigen::Vector2d mean = Eigen::Vector2d::Zero();
    for (const ContactPoint& c : ring.points) {
      EXPECT_NEAR(c.gap, gap, kExact);
      mean += c.p_HC.head<2>() / 3;
    }
    // Spread round the ring, not bunched on one side.
    EXPECT_LT(mean.norm(), 0.5 * kHoleRadius);
  }
}

TEST_F(FclContactTest, FarAwayHasNoContacts) {
  EXPECT_TRUE(Round().FindContacts(Pose(1, 0, 0), 1e-3).empty());
  EXPECT_TRUE(Round().FindContacts(Pose(0, 0, 1e-3), 0.5e-3).empty());
  const std::optional<double> distance = Round().MeshDistance(Pose(0, 0, 1e-3));
  ASSERT_TRUE(distance.has_value());
  // The bottom rim over the mouth: the nearest hole points are the mouth edge's, the
  // polygons' parallel edges (R - r) cos(pi / n) apart across.
  EXPECT_NEAR(*distance, std::hypot(1e-3, (kHoleRadius - kPegRadius) * std::cos(kPi / kSegments)),
              kExact);
  EXPECT_FALSE(Round().MeshesIntersect(Pose(0, 0, 1e-3)));
  // Within a margin that reaches it, the mouth edge shows up.
  const std::vector<ContactPoint> near = Round().FindContacts(Pose(0, 0, 1e-3), 1.1e-3);
  ASSERT_FALSE(near.empty());
  for (const ContactPoint& c : near) EXPECT_NEAR(c.gap, *distance, 1e-5);
}

class FclTwoPointTest : public FclContactTest, public ::testing::WithParamInterface<double> {};

// The classic two-point state, built in closed form (docs/contact.md): tilted by theta, the
// peg's low rim point touches one wall and its side the opposite mouth edge when
// 2 R' = l tan(theta) + r (cos(theta) + sec(theta)), l the depth of the bottom centre.
// Built for R' = R - g, so that the gaps are g (rim) and g cos(theta) (mouth), then turned
// about the hole axis by the test's azimuth.
TEST_P(FclTwoPointTest, TiltedPegTouchesWallAndOppositeMouth) {
  const double psi = GetParam();
  const double R = 10.5e-3, r = kPegRadius, theta = 5 * kDeg, g = 2e-6;
  const FclContact model(TessellateCylinderPeg(Cylinder(r, kPegLength), kSegments),
                         TessellateRoundHoleBlock(RoundHole(R, kHoleDepth), kSegments));
  const Tolerances tol{TessellationTolerance(r, kSegments), TessellationTolerance(R, kSegments)};
  const double Rg = R - g;
  const double l = (2 * Rg - r * (std::cos(theta) + 1 / std::cos(theta))) / std::tan(theta);
  const double cx = r * std::cos(theta) - Rg;
  const Isometry3d X_HP = Pose(cx * std::cos(psi), cx * std::sin(psi), -l, 0, theta, psi);
  const Eigen::AngleAxisd turn(psi, Vector3d::UnitZ());

  const std::vector<ContactPoint> contacts = model.FindContacts(X_HP, 5e-6);
  ASSERT_EQ(contacts.size(), 2u);
  ExpectWellFormed(contacts, X_HP, 5e-6, tol, R);
  const ContactPoint* rim = FindFeatures(contacts, "peg.rim.bottom", "hole.wall");
  const ContactPoint* mouth = FindFeatures(contacts, "peg.side", "hole.edge.mouth");
  ASSERT_NE(rim, nullptr);
  ASSERT_NE(mouth, nullptr);
  EXPECT_GE(rim->gap, g - tol.hole - kExact);
  EXPECT_LE(rim->gap, g + tol.peg + kExact);
  EXPECT_GE(mouth->gap, g * std::cos(theta) - tol.hole - kExact);
  EXPECT_LE(mouth->gap, g * std::cos(theta) + tol.peg + kExact);
  // Positions along the wall are known to sqrt(2 tol / dkappa), dkappa the difference of
  // the curvatures that meet there: rim (an ellipse, cos(theta) / r) against the wall
  // (1 / R), and the side's section (1 / (r cos(theta))) against the mouth circle (1 / R):
  // 0.84 mm and 0.77 mm here; plus one polygon edge.
  const double edge = 2 * kPi * R / kSegments;
  const double rim_tol = std::sqrt(2 * tol.Sum() / (std::cos(theta) / r - 1 / R)) + edge;
  const double mouth_tol = std::sqrt(2 * tol.Sum() / (1 / (r * std::cos(theta)) - 1 / R)) + edge;
  const Vector3d rim_point = turn * Vector3d(-R, 0, -l + r * std::sin(theta));
  const Vector3d mouth_point = turn * Vector3d(R, 0, 0);
  EXPECT_LT((rim->p_HC - rim_point).norm(), rim_tol);
  // The contact is the rim's highest point; the rim point at angle beta from it lies
  // r sin(theta) (1 - cos(beta)) lower.
  EXPECT_LE(rim->p_HC.z(), rim_point.z() + kExact);
  EXPECT_GE(rim->p_HC.z(),
            rim_point.z() - r * std::sin(theta) * (1 - std::cos(rim_tol / r)) - kExact);
  EXPECT_LT((mouth->p_HC - mouth_point).norm(), mouth_tol);
  EXPECT_NEAR(mouth->p_HC.z(), 0, kExact);
  // Normals: out of the wall, and the peg side's inward normal at the mouth.
  const double normal_tol = rim_tol / R;  // the angle the position tolerance spans
  EXPECT_GT(rim->nhat_H.dot(turn * Vector3d(1, 0, 0)), std::cos(normal_tol));
  EXPECT_GT(mouth->nhat_H.dot(turn * Vector3d(-std::cos(theta), 0, std::sin(theta))),
            std::cos(normal_tol));
  EXPECT_FALSE(rim->normal_on_peg);
  EXPECT_TRUE(mouth->normal_on_peg);
}

INSTANTIATE_TEST_SUITE_P(FclAzimuths, FclTwoPointTest, ::testing::Values(0.0, 0.3, 1.234));

// Against FCL's own queries on random poses around the mouth and inside the hole: separated
// poses have the smallest gap equal to fcl::distance, intersecting ones (fcl::collide)
// a negative one; all contacts are well formed.
TEST_F(FclContactTest, AgreesWithFclDistanceAndCollide) {
  std::mt19937 rng(20240611);
  std::uniform_real_distribution<double> unit(0, 1);
  const double margin = 12e-6;
  const Tolerances tol = RoundTolerances();
  int separated_in_margin = 0, intersecting = 0, beyond = 0;
  constexpr int kPoses = test_support::Samples(60);
  for (int k = 0; k < kPoses; ++k) {
    SCOPED_TRACE("pose " + std::to_string(k));
    const double tilt = 2e-3 * unit(rng);
    const double tilt_dir = 2 * kPi * unit(rng);
    const double offset = (kHoleRadius - kPegRadius) * (0.2 + 1.1 * unit(rng));
    const double dir = 2 * kPi * unit(rng);
    const double z = -kHoleDepth * unit(rng);
    const Isometry3d X_HP = Pose(offset * std::cos(dir), offset * std::sin(dir), z,
                                 tilt * std::cos(tilt_dir), tilt * std::sin(tilt_dir), 0);
    const std::vector<ContactPoint> contacts = Round().FindContacts(X_HP, margin);
    std::ostringstream found;
    for (const ContactPoint& c : contacts) {
      found << c.hole_feature << " / " << c.peg_feature << " gap " << c.gap << " at "
            << c.p_HC.transpose() << "\n";
    }
    SCOPED_TRACE(found.str());
    ExpectWellFormed(contacts, X_HP, margin, tol);
    double min_gap = std::numeric_limits<double>::infinity();
    for (const ContactPoint& c : contacts) min_gap = std::min(min_gap, c.gap);
    if (Round().MeshesIntersect(X_HP)) {
      ++intersecting;
      EXPECT_LT(min_gap, 0);
      continue;
    }
    const std::optional<double> distance = Round().MeshDistance(X_HP);
    ASSERT_TRUE(distance.has_value());
    if (*distance < margin) {
      ++separated_in_margin;
      EXPECT_NEAR(min_gap, *distance, kExact);
    } else {
      ++beyond;
      EXPECT_TRUE(contacts.empty());
    }
  }
  // The sample exercises each case (else the checks above test nothing).
  EXPECT_GE(separated_in_margin, kPoses / 5);
  EXPECT_GE(intersecting, kPoses / 10);
  EXPECT_GE(beyond, 1);
}

// The same cross-check against FCL on meshes with other features: a chamfered round hole
// (cone facets, two edge circles) and a box in a square hole (flat faces, sharp edges and
// corners everywhere), the peg lowered onto the mouth from random poses.
TEST(FclCrossCheckTest, ChamferAndBoxAgreeWithFclDistance) {
  struct Model {
    std::string name;
    FclContact contact;
    double R;
  };
  std::vector<Model> models;
  models.push_back(
      {"chamfer",
       FclContact(TessellateCylinderPeg(Cylinder(), 64),
                  TessellateRoundHoleBlock(RoundHole(10.05e-3, 20e-3, 1e-3, 40 * kDeg), 64)),
       10.05e-3});
  models.push_back(
      {"box",
       FclContact(TessellateBoxPeg(Box()), TessellateSquareHoleBlock(SquareHole(10.05e-3, 20e-3))),
       10.05e-3});
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> unit(0, 1);
  const double margin = 20e-6;
  int checked = 0;
  std::map<std::string, int> seen;  // contacts per model and hole feature
  for (const Model& model : models) {
    for (int k = 0; k < 15; ++k) {
      SCOPED_TRACE(model.name + " pose " + std::to_string(k));
      const double tilt = 0.05 * unit(rng);
      const double dir = 2 * kPi * unit(rng);
      const double rho = 1.5e-3 * unit(rng);
      const double yaw = 2 * kPi * unit(rng);
      // Lowered from above the block in 0.1 mm steps, then by bisection, until FCL sees the
      // meshes within the margin: a near-contact pose on the chamfer, the mouth edge or the
      // top surface.
      const auto pose_at = [&](double z) {
        return Pose(rho * std::cos(dir), rho * std::sin(dir), z, tilt * std::cos(yaw),
                    tilt * std::sin(yaw), yaw);
      };
      const auto within = [&](const std::optional<double>& d) { return d && *d < margin; };
      double z = 3e-3;  // clear of the block
      double clear = z;
      std::optional<double> distance = model.contact.MeshDistance(pose_at(z));
      while (distance && !within(distance) && z > -20e-3) {
        clear = z;
        z -= 0.1e-3;
        distance = model.contact.MeshDistance(pose_at(z));
      }
      // Now z is within the margin or too low (intersecting), `clear` above the margin.
      for (int it = 0; it < 40 && !within(distance); ++it) {
        const double mid = 0.5 * (z + clear);
        const std::optional<double> d = model.contact.MeshDistance(pose_at(mid));
        if (d && !within(d)) {
          clear = mid;
        } else {
          z = mid;
          distance = d;
        }
      }
      const Isometry3d X_HP = pose_at(z);
      const std::vector<ContactPoint> contacts = model.contact.FindContacts(X_HP, margin);
      double min_gap = std::numeric_limits<double>::infinity();
      for (const ContactPoint& c : contacts) {
        ++seen[model.name + ": " + c.hole_feature];
        ASSERT_TRUE(c.p_HC.allFinite() && c.nhat_H.allFinite() && std::isfinite(c.gap));
        EXPECT_NEAR(c.nhat_H.norm(), 1, 1e-12);
        min_gap = std::min(min_gap, c.gap);
      }
      if (!distance) {
        EXPECT_LT(min_gap, 0);  // the step went into the block: a penetration is reported
      } else {
        EXPECT_NEAR(min_gap, *distance, kExact);
        ++checked;
      }
    }
  }
  EXPECT_GE(checked, 27);  // nearly all descents end within the margin
  // The poses reach the features these meshes add (else the check above tests little).
  EXPECT_GE(seen["chamfer: hole.chamfer"], 5);
  EXPECT_GE(seen["chamfer: hole.edge.chamfer"], 2);
  EXPECT_GE(seen["box: hole.edge.mouth"] + seen["box: hole.corner.mouth"], 3);
}

TEST_F(FclContactTest, ResultsAreSortedAndRepeatable) {
  const Isometry3d X_HP = Pose(12e-6, -7e-6, -5e-3, 3e-4, -2e-4, 0.1);
  const std::vector<ContactPoint> first = Round().FindContacts(X_HP, 10e-6);
  ASSERT_FALSE(first.empty());
  std::vector<ContactPoint> sorted = first;
  SortContacts(sorted);
  const std::vector<ContactPoint> again = Round().FindContacts(X_HP, 10e-6);
  ASSERT_EQ(again.size(), first.size());
  for (std::size_t i = 0; i < first.size(); ++i) {
    EXPECT_EQ(first[i].p_HC, sorted[i].p_HC);
    EXPECT_EQ(first[i].p_HC, again[i].p_HC);
    EXPECT_EQ(first[i].nhat_H, again[i].nhat_H);
    EXPECT_EQ(first[i].gap, again[i].gap);
  }
}

TEST(FclBoxTest, BoxInSquareHoleIsExact) {
  const double r = 10e-3, R = 10.05e-3, depth = 30e-3;
  const FclContact model(TessellateBoxPeg(Box(r, kPegLength)),
                         TessellateSquareHoleBlock(SquareHole(R, depth)));
  EXPECT_EQ(model.tessellation_tolerance(), 0);  // flat parts: nothing to estimate
  // On the bottom: one face, its four corners.
  const double h = 1e-6;
  const std::vector<ContactPoint> face = model.FindContacts(Pose(0, 0, -depth + h), 2e-6);
  ASSERT_EQ(face.size(), 4u);
  std::set<std::pair<int, int>> corners;
  for (const ContactPoint& c : face) {
    EXPECT_EQ(c.hole_feature, "hole.bottom");
    EXPECT_NEAR(c.gap, h, kExact);
    EXPECT_NEAR(c.nhat_H.z(), 1, kExact);
    EXPECT_NEAR(std::abs(c.p_HC.x()), r, kExact);
    EXPECT_NEAR(std::abs(c.p_HC.y()), r, kExact);
    corners.insert({c.p_HC.x() > 0, c.p_HC.y() > 0});
  }
  EXPECT_EQ(corners.size(), 4u);
  // Against the +x wall, 1 um away: a face contact (the side flush with the wall) from the
  // bottom edge to the mouth: two bottom corners on the wall, two points on the mouth edge.
  const double g = 1e-6;
  const std::vector<ContactPoint> side = model.FindContacts(Pose(R - r - g, 0, -10e-3), 2e-6);
  ASSERT_EQ(side.size(), 4u);
  int on_wall = 0, on_mouth = 0;
  for (const ContactPoint& c : side) {
    EXPECT_NEAR(c.gap, g, kExact);
    EXPECT_NEAR(c.nhat_H.x(), -1, kExact);
    EXPECT_NEAR(c.p_HC.x(), R, kExact);
    EXPECT_NEAR(std::abs(c.p_HC.y()), r, kExact);
    if (c.hole_feature == "hole.wall") {
      ++on_wall;
      EXPECT_EQ(c.peg_feature, "peg.corner.bottom");
      EXPECT_NEAR(c.p_HC.z(), -10e-3, kExact);
    } else {
      ++on_mouth;
      EXPECT_EQ(c.hole_feature, "hole.edge.mouth");
      EXPECT_NEAR(c.p_HC.z(), 0, kExact);
    }
  }
  EXPECT_EQ(on_wall, 2);
  EXPECT_EQ(on_mouth, 2);
  // A box corner pressed 2 um into the bottom, tilted about a horizontal diagonal: one point,
  // the corner, penetrating.
  const double tilt = 1e-3;
  const Isometry3d X_corner =
      Isometry3d(Eigen::Translation3d(0, 0, -depth + r * std::sqrt(2.0) * std::sin(tilt) - 2e-6)) *
      Eigen::AngleAxisd(tilt, Vector3d(1, -1, 0).normalized());
  const std::vector<ContactPoint> corner = model.FindContacts(X_corner, 1e-9);
  ASSERT_EQ(corner.size(), 1u);
  EXPECT_NEAR(corner[0].gap, -2e-6, 1e-11);
  EXPECT_EQ(corner[0].peg_feature, "peg.corner.bottom");
}

TEST(FclFactoryTest, BuildsFromTaskFiles) {
  const fs::path tasks = fs::path(FINEMOTION_SOURCE_DIR) / "data/tasks";
  const io::Task cylinder = io::LoadTask(tasks / "cylinder_peg_in_hole.yaml");
  const FclContact model = MakeFclContact(cylinder, 64);
  EXPECT_NEAR(model.tessellation_tolerance(),
              TessellationTolerance(cylinder.peg.radius, 64) +
                  TessellationTolerance(cylinder.hole->radius, 64),
              kRoundoff);
  // Centred, 1 um above the bottom: the bottom face.
  const std::vector<ContactPoint> contacts =
      model.FindContacts(Pose(0, 0, -cylinder.hole->depth + 1e-6), 2e-6);
  ASSERT_FALSE(contacts.empty());
  for (const ContactPoint& c : contacts) EXPECT_NEAR(c.gap, 1e-6, kExact);
  const io::Task chamfered = io::LoadTask(tasks / "chamfered_peg_in_hole.yaml");
  EXPECT_NO_THROW(MakeFclContact(chamfered, 64));
  const io::Task box = io::LoadTask(tasks / "box_peg_in_hole.yaml");
  EXPECT_EQ(MakeFclContact(box).tessellation_tolerance(), 0);
  EXPECT_THROW(MakeFclContact(io::LoadTask(tasks / "planar_peg_in_hole.yaml")),
               std::invalid_argument);
  EXPECT_THROW(MakeFclContact(io::LoadTask(tasks / "stacking.yaml")), std::invalid_argument);
}

TEST(FclFactoryTest, RejectsBadMeshesAndOptions) {
  const TriangleMesh peg = TessellateBoxPeg(Box());
  const TriangleMesh hole = TessellateSquareHoleBlock(SquareHole());
  TriangleMesh open = peg;
  open.triangles.pop_back();
  open.triangle_features.pop_back();
  try {
    FclContact(open, hole);
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("peg mesh"));
  }
  EXPECT_THROW(FclContact(peg, open), std::invalid_argument);
  FclContactOptions options;
  options.cluster_normal_angle = 0;
  EXPECT_THROW(FclContact(peg, hole, options), std::invalid_argument);
  options = {};
  options.tessellation_tolerance = -1;
  EXPECT_THROW(FclContact(peg, hole, options), std::invalid_argument);
  EXPECT_EQ(FclContactOptions{}.Validate(), "");
}

// Meshes from STL carry no feature names; the contacts are the same, named "*.mesh", and
// the tessellation tolerance is estimated from the fold angles.
TEST(FclFactoryTest, MeshesFromStlGiveTheSameContacts) {
  const TriangleMesh peg = TessellateCylinderPeg(Cylinder(), 64);
  const TriangleMesh hole = TessellateRoundHoleBlock(RoundHole(), 64);
  const FclContact named(peg, hole);
  const FclContact anonymous(ParseStl(ToBinaryStl(peg, 1e-3), "peg.stl", 1e-3),
                             ParseStl(ToBinaryStl(hole, 1e-3), "hole.stl", 1e-3));
  // The estimate from fold angles matches the sagitta to leading order (and float rounding).
  const double expected =
      TessellationTolerance(kPegRadius, 64) + TessellationTolerance(kHoleRadius, 64);
  EXPECT_NEAR(named.tessellation_tolerance(), expected, 0.01 * expected);
  EXPECT_NEAR(anonymous.tessellation_tolerance(), expected, 0.01 * expected);
  const Isometry3d X_HP = Pose(15e-6, 3e-6, -8e-3, 1e-4, 0, 0);
  const std::vector<ContactPoint> a = named.FindContacts(X_HP, 8e-6);
  const std::vector<ContactPoint> b = anonymous.FindContacts(X_HP, 8e-6);
  ASSERT_EQ(a.size(), b.size());
  ASSERT_FALSE(a.empty());
  double min_a = 1, min_b = 1;
  for (const ContactPoint& c : a) min_a = std::min(min_a, c.gap);
  for (const ContactPoint& c : b) {
    min_b = std::min(min_b, c.gap);
    EXPECT_EQ(c.peg_feature, "peg.mesh");
    EXPECT_EQ(c.hole_feature, "hole.mesh");
  }
  EXPECT_NEAR(min_a, min_b, 1e-8);  // float coordinates in the STL: ~1e-9 m per vertex
}

// ---------------------------------------------------------------------------------------
// Differential test: FclContact on 256-gons against AnalyticContact's exact cylinder model.

// A pose: the peg's bottom centre c (in H), tilted by `tilt` toward -x... about y, then the
// whole turned about the hole axis by `yaw` and the peg spun about its own axis by `spin`.
Isometry3d TiltedPose(const Vector3d& c, double tilt, double yaw, double spin) {
  const Eigen::AngleAxisd turn(yaw, Vector3d::UnitZ());
  Isometry3d X = Isometry3d::Identity();
  X.linear() = (turn * Eigen::AngleAxisd(tilt, Vector3d::UnitY()) *
                Eigen::AngleAxisd(spin, Vector3d::UnitZ()))
                   .toRotationMatrix();
  X.translation() = turn * c;
  return X;
}

class FclDifferentialTest : public FclContactTest {
 protected:
  static double SmallestAnalyticGap(const Isometry3d& X_HP) {
    // A margin far beyond the parts: every local minimum of every feature pair.
    double g = 1.0;
    for (const ContactPoint& c : FindRoundHoleContacts(
             Cylinder(kPegRadius, kPegLength), RoundHole(kHoleRadius, kHoleDepth), X_HP, 1.0)) {
      g = std::min(g, c.gap);
    }
    return g;
  }
  // Moves the pose along `step(t)` from t = 0 (clear of contact) in steps of `stride` until
  // the smallest analytic gap falls below `target`, then bisects to the first such t.
  template <typename PoseAt>
  static std::optional<Isometry3d> FirstReach(const PoseAt& pose_at, double target, double stride,
                                              double t_max) {
    if (SmallestAnalyticGap(pose_at(0.0)) < target) return std::nullopt;
    double lo = 0, hi = 0;
    while (true) {
      lo = hi;
      hi += stride;
      if (hi > t_max) return std::nullopt;
      if (SmallestAnalyticGap(pose_at(hi)) < target) break;
    }
    for (int it = 0; it < 60 && hi - lo > 1e-15; ++it) {
      const double mid = 0.5 * (lo + hi);
      (SmallestAnalyticGap(pose_at(mid)) < target ? hi : lo) = mid;
    }
    return pose_at(hi);
  }
};

// On 520 random near-contact poses (fixed seed) in four families — (0) inside the hole, a
// small tilt, pushed sideways until the smallest gap reaches a target; (1) two-point states
// built in closed form (PHYSICS.md §8) and perturbed; (2) near the bottom, slightly tilted,
// lowered; (3) over the mouth, tilted up to 0.1 rad, lowered onto the top surface, the mouth
// edge or into the bore — the two models agree on the contacts: every contact one reports
// with a gap below the margin the other has too, on the same hole feature (and peg
// feature), with the gap within the tessellation tolerance of peg and bore together, at a
// position within the FCL cluster's spread (where the mesh gap is within that tolerance of
// its minimum, so where the true minimum can be) plus two facets. Each model is asked with
// the margin plus that tolerance, so that a contact just inside the margin in one model and
// just outside in the other is not a disagreement.
TEST_F(FclDifferentialTest, AgreesWithTheAnalyticCylinderModel) {
  const geometry::Peg peg = Cylinder(kPegRadius, kPegLength);
  const geometry::Hole hole = RoundHole(kHoleRadius, kHoleDepth);
  const Tolerances tol = RoundTolerances();
  const double clearance = kHoleRadius - kPegRadius;
  constexpr double kMargin = 2e-6;
  // Gaps: a mesh gap lies in [true - tol_hole, true + tol_peg] (tessellation.h).
  const double gap_tol = tol.Sum() + kExact;
  // Positions: the cluster's spread, plus two facets for where its members sit.
  const double facet = 2 * kPi * kHoleRadius / kSegments;
  const double query_margin = kMargin + gap_tol;
  constexpr int kPoses = test_support::Samples(520);

  std::mt19937 rng(20240612);
  std::uniform_real_distribution<double> unit(0, 1);
  int compared = 0, contacts_compared = 0, peg_feature_mismatches = 0, merged = 0;
  std::array<int, 4> skipped{};
  std::map<std::string, int> by_kind;
  for (int i = 0; i < kPoses; ++i) {
    // Three tenths inside, two two-point, one at the bottom (face-to-face queries cost the
    // most), four over the mouth.
    constexpr std::array<int, 10> kFamilyOf = {0, 0, 0, 1, 1, 2, 3, 3, 3, 3};
    const int family = kFamilyOf[i % 10];
    const double target = (unit(rng) - 0.2) * kMargin;  // -1 um .. 4 um
    const double yaw = 2 * kPi * unit(rng), spin = 2 * kPi * unit(rng);
    std::optional<Isometry3d> X;
    switch (family) {
      case 0: {  // inside, pushed sideways
        // Tilted by up to clearance / l, the centred peg still clears the wall by half the
        // clearance at the mouth: the push starts free.
        const double l = 0.5e-3 + 24e-3 * unit(rng);
        const double tilt = clearance / l * unit(rng);
        const double dir = 2 * kPi * unit(rng);
        X = FirstReach(
            [&](double t) {
              return TiltedPose(Vector3d(t * std::cos(dir), t * std::sin(dir), -l), tilt, yaw,
                                spin);
            },
            target, 1e-6, 2 * clearance);
        break;
      }
      case 1: {  // two-point, perturbed
        const double l_target = 0.5e-3 + 9.5e-3 * unit(rng);
        const double theta =
            std::min(2 * clearance / l_target, 0.9 * std::sqrt(2 * clearance / kPegRadius));
        const double l = (2 * kHoleRadius - kPegRadius * (std::cos(theta) + 1 / std::cos(theta))) /
                         std::tan(theta);
        const Vector3d perturb((unit(rng) - 0.3) * kMargin, (unit(rng) - 0.5) * kMargin,
                               (unit(rng) - 0.3) * kMargin);
        // Rim on the -x wall, side on the +x mouth edge (tilted about +y).
        X = TiltedPose(Vector3d(kPegRadius * std::cos(theta) - kHoleRadius, 0, -l) + perturb, theta,
                       yaw, spin);
        break;
      }
      case 2: {  // near the bottom, lowered
        // Clear of the wall all the way up to the mouth, depth above the bottom.
        const double offset = 0.5 * clearance * unit(rng);
        const double tilt = 0.8 * (clearance - offset) / kHoleDepth * unit(rng);
        const double dir = 2 * kPi * unit(rng);
        const double top = -kHoleDepth + 0.2e-3;
        X = FirstReach(
            [&](double t) {
              return TiltedPose(Vector3d(offset * std::cos(dir), offset * std::sin(dir), top - t),
                                tilt, yaw, spin);
            },
            target, 2e-6, 1e-3);
        break;
      }
      case 3: {  // over the mouth, lowered
        const double tilt = 0.1 * unit(rng);
        const double rho = (kHoleRadius + 2e-3) * std::sqrt(unit(rng));
        const double dir = 2 * kPi * unit(rng);
        const double start = kPegRadius * std::sin(tilt) + 1e-3;
        X = FirstReach(
            [&](double t) {
              return TiltedPose(Vector3d(rho * std::cos(dir), rho * std::sin(dir), start - t), tilt,
                                yaw, spin);
            },
            target, 0.2e-3, 40e-3);
        break;
      }
    }
    if (!X) {  // wedged at the start or went through: no pose from this draw
      ++skipped[family];
      continue;
    }
    const std::vector<ContactPoint> analytic = FindRoundHoleContacts(peg, hole, *X, query_margin);
    const std::vector<MeshContactCluster> clusters = Round().FindContactClusters(*X, query_margin);
    std::vector<ContactPoint> mesh;
    std::vector<double> spread;
    for (const MeshContactCluster& cluster : clusters) {
      for (const ContactPoint& c : cluster.points) {
        mesh.push_back(c);
        spread.push_back(cluster.spread);
      }
    }
    std::ostringstream context;
    context.precision(10);
    context << "pose " << i << " (family " << family << ")\n" << X->matrix() << "\nanalytic:\n";
    for (const ContactPoint& c : analytic) {
      context << "  " << c.hole_feature << " / " << c.peg_feature << " gap " << c.gap << " at "
              << c.p_HC.transpose() << "\n";
    }
    context << "fcl:\n";
    for (std::size_t k = 0; k < mesh.size(); ++k) {
      context << "  " << mesh[k].hole_feature << " / " << mesh[k].peg_feature << " gap "
              << mesh[k].gap << " at " << mesh[k].p_HC.transpose() << " spread " << spread[k]
              << "\n";
    }
    SCOPED_TRACE(context.str());
    const auto matches = [&](const ContactPoint& a, std::size_t k) {
      return a.hole_feature == mesh[k].hole_feature && std::abs(a.gap - mesh[k].gap) <= gap_tol &&
             (a.p_HC - mesh[k].p_HC).norm() <= spread[k] + 2 * facet;
    };
    std::vector<int> analytic_per_mesh(mesh.size(), 0);
    for (const ContactPoint& a : analytic) {
      std::optional<std::size_t> hit;
      for (std::size_t k = 0; k < mesh.size(); ++k) {
        if (matches(a, k) &&
            (!hit || (a.p_HC - mesh[k].p_HC).norm() < (a.p_HC - mesh[*hit].p_HC).norm())) {
          hit = k;
        }
      }
      if (a.gap < kMargin) {
        EXPECT_TRUE(hit.has_value()) << "analytic contact missing from FCL: " << a.hole_feature
                                     << " / " << a.peg_feature << " gap " << a.gap;
      }
      if (!hit) continue;
      ++contacts_compared;
      ++by_kind[a.hole_feature + " / " + a.peg_feature];
      if (a.peg_feature != mesh[*hit].peg_feature) ++peg_feature_mismatches;
      ++analytic_per_mesh[*hit];
    }
    for (std::size_t k = 0; k < mesh.size(); ++k) {
      if (!(mesh[k].gap < kMargin)) continue;
      bool hit = false;
      for (const ContactPoint& a : analytic) hit = hit || matches(a, k);
      EXPECT_TRUE(hit) << "FCL contact not in the analytic model: " << mesh[k].hole_feature << " / "
                       << mesh[k].peg_feature << " gap " << mesh[k].gap;
      if (analytic_per_mesh[k] > 1) ++merged;
    }
    ++compared;
    if (HasFailure()) return;
  }
  // Most draws give a pose, and the poses exercise the contact kinds of both models.
  EXPECT_GE(compared, test_support::Samples(500));
  EXPECT_GE(by_kind["hole.wall / peg.rim.bottom"], test_support::Samples(100));
  EXPECT_GE(by_kind["hole.edge.mouth / peg.side"], test_support::Samples(50));
  EXPECT_GE(by_kind["hole.bottom / peg.rim.bottom"], test_support::Samples(40));
  EXPECT_GE(by_kind["hole.top / peg.rim.bottom"], test_support::Samples(20));
  // The peg features agree too, but for contacts at the junction of two of them.
  EXPECT_LE(peg_feature_mismatches, contacts_compared / 50);
  std::ostringstream summary;
  for (const auto& [kind, count] : by_kind) summary << "  " << kind << ": " << count << "\n";
  std::printf(
      "[ compared ] %d poses, %d contacts, %d peg feature mismatches, %d merged, "
      "skipped %d %d %d %d\n%s",
      compared, contacts_compared, peg_feature_mismatches, merged, skipped[0], skipped[1],
      skipped[2], skipped[3], summary.str().c_str());
}

}  // namespace
}  // namespace finemotion::contact
