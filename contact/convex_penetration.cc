#include "contact/convex_penetration.h"

#include <ccd/ccd.h>
#include <ccd/vec3.h>

#include <algorithm>
#include <cmath>

#include "contact/analytic_contact.h"
#include "geometry/demand.h"

namespace finemotion::contact {
namespace {

// EPA stops when a new support point improves the polytope by less than this (m): far below
// the 1 um that separates a pass-through pose from a shallow one.
constexpr double kEpaTolerance = 1e-4;  // um: 1e-10 m
// libccd works in micrometres here: its GJK takes a simplex whose squared distance to the
// origin is below DBL_EPSILON as touching, which in metres would make parts 10 nm apart
// intersect (and in practice, with curved supports, 1 um apart); in micrometres that is 1e-14 m.
constexpr double kScale = 1e6;
// GJK's test for touching simplices, in micrometres (1e-12 m).
constexpr double kDistanceTolerance = 1e-6;
// GJK and EPA on a cylinder (a curved support) converge only asymptotically: a cap on the
// iterations keeps a query bounded; the depth stays a lower bound whenever it stops.
constexpr unsigned long kMaxIterations = 500;
// um: an EPA depth below this is libccd's touching answer (1e-12 m).
constexpr double kTouchDepth = 1e-6;
// A pass-through is reported when the pair's depth exceeds the deepest feature contact's by
// this much (m) and by this factor: EPA's lower bound never exceeds the true depth, so a
// shallow contact reported right (depth within rounding of the pair's) never triggers it.
constexpr double kPassThroughSlack = 1e-6;
constexpr double kPassThroughRatio = 1.5;

Eigen::Vector3d ToEigen(const ccd_vec3_t* v) { return Eigen::Vector3d(v->v[0], v->v[1], v->v[2]); }

void Support(const void* object, const ccd_vec3_t* dir, ccd_vec3_t* out) {
  const auto& solid = *static_cast<const ConvexSolid*>(object);
  const Eigen::Vector3d d_S = solid.X_HS.linear().transpose() * ToEigen(dir);
  Eigen::Vector3d p_S(0, 0, d_S.z() > 0 ? solid.length : 0.0);
  if (solid.shape == ConvexSolid::Shape::kBox) {
    p_S.x() = d_S.x() >= 0 ? solid.radius : -solid.radius;
    p_S.y() = d_S.y() >= 0 ? solid.radius : -solid.radius;
  } else {
    const double rho = std::hypot(d_S.x(), d_S.y());
    if (rho > 0) p_S.head<2>() = solid.radius / rho * d_S.head<2>();
  }
  const Eigen::Vector3d p = kScale * (solid.X_HS * p_S);
  ccdVec3Set(out, p.x(), p.y(), p.z());
}

void Centre(const void* object, ccd_vec3_t* out) {
  const auto& solid = *static_cast<const ConvexSolid*>(object);
  const Eigen::Vector3d c = kScale * (solid.X_HS * Eigen::Vector3d(0, 0, solid.length / 2));
  ccdVec3Set(out, c.x(), c.y(), c.z());
}

void CheckSolid(const ConvexSolid& s) {
  FM_DEMAND(std::isfinite(s.radius) && s.radius > 0 && std::isfinite(s.length) && s.length > 0,
            "convex solid sizes must be positive and finite");
  FM_DEMAND(s.X_HS.matrix().allFinite(), "non-finite convex solid pose");
}

}  // namespace

std::optional<ConvexPenetration> CalcConvexPenetration(const ConvexSolid& fixed,
                                                       const ConvexSolid& moving) {
  CheckSolid(fixed);
  CheckSolid(moving);
  ccd_t ccd;
  CCD_INIT(&ccd);
  ccd.support1 = Support;
  ccd.support2 = Support;
  ccd.center1 = Centre;
  ccd.center2 = Centre;
  ccd.max_iterations = kMaxIterations;
  ccd.epa_tolerance = kEpaTolerance;
  // libccd's default (1e-6) would call parts 0.2 um apart intersecting: it is in metres here.
  ccd.dist_tolerance = kDistanceTolerance;
  ccd.mpr_tolerance = kDistanceTolerance;
  ccd_real_t depth = 0;
  ccd_vec3_t dir, pos;
  if (ccdGJKPenetration(&fixed, &moving, &ccd, &depth, &dir, &pos) != 0) return std::nullopt;
  if (depth < kTouchDepth) {
    // GJK ended on a simplex with the origin on its boundary (faces exactly coplanar, as a peg
    // standing on the plate's bottom plane while passing through it), where libccd's EPA
    // reports a touch. MPR's depth along its portal direction is the second opinion; it may
    // exceed the least depth, which for this backstop only errs toward calling a pose deep.
    ccd_real_t mpr_depth = 0;
    ccd_vec3_t mpr_dir, mpr_pos;
    if (ccdMPRPenetration(&fixed, &moving, &ccd, &mpr_depth, &mpr_dir, &mpr_pos) == 0 &&
        mpr_depth > depth) {
      depth = mpr_depth;
      dir = mpr_dir;
      pos = mpr_pos;
    }
  }
  ConvexPenetration result;
  result.depth = depth / kScale;
  result.p_H = ToEigen(&pos) / kScale;
  const Eigen::Vector3d n = ToEigen(&dir);
  const double norm = n.norm();
  if (!(depth > 0) || !std::isfinite(depth) || !(norm > 0) || !result.p_H.allFinite()) {
    return std::nullopt;  // touching (or libccd's degenerate answer): nothing to add
  }
  result.nhat_H = n / norm;
  return result;
}

void AddPassThroughContact(const ConvexSolid& peg, double plate_radius, double plate_depth,
                           std::vector<ContactPoint>& contacts) {
  // Cheap rejection first: the peg's bounding sphere against the plate's bounding box.
  const Eigen::Vector3d centre = peg.X_HS * Eigen::Vector3d(0, 0, peg.length / 2);
  const double half_diagonal = std::hypot(
      peg.length / 2, peg.radius * (peg.shape == ConvexSolid::Shape::kBox ? std::sqrt(2.0) : 1.0));
  if (centre.z() - half_diagonal >= 0 || centre.z() + half_diagonal <= -plate_depth ||
      centre.head<2>().norm() - half_diagonal >= plate_radius) {
    return;
  }
  ConvexSolid plate;
  plate.shape = ConvexSolid::Shape::kCylinder;
  plate.radius = plate_radius;
  plate.length = plate_depth;
  plate.X_HS = Eigen::Translation3d(0, 0, -plate_depth) * Eigen::Isometry3d::Identity();
  const std::optional<ConvexPenetration> pen = CalcConvexPenetration(plate, peg);
  if (!pen) return;
  double deepest = 0;
  for (const ContactPoint& c : contacts) deepest = std::max(deepest, -c.gap);
  if (pen->depth <= std::max(deepest + kPassThroughSlack, kPassThroughRatio * deepest)) return;
  ContactPoint body;
  body.p_HC = pen->p_H;
  body.nhat_H = pen->nhat_H;
  body.gap = -pen->depth;
  body.peg_feature = "peg.body";
  body.hole_feature = "base.body";
  contacts.push_back(body);
  SortContacts(contacts);
}

}  // namespace finemotion::contact
