#include "contact/contact_state.h"

#include <Eigen/Geometry>
#include <cmath>
#include <string>

#include "geometry/demand.h"

namespace finemotion::contact {
namespace {

// Normals within about 1.4e-6 rad count as parallel: unit normals computed from the same
// surface agree to rounding, from different surfaces they differ by whole angles.
constexpr double kParallelTolerance = 1e-12;

}  // namespace

std::string_view ToString(ContactState state) {
  switch (state) {
    case ContactState::kNone: return "none";
    case ContactState::kOnePoint: return "one_point";
    case ContactState::kTwoPoint: return "two_point";
    case ContactState::kThreePoint: return "three_point";
    case ContactState::kLine: return "line";
    case ContactState::kFace: return "face";
  }
  FM_DEMAND(false, "unknown ContactState");
}

ContactStateInfo ClassifyContacts(const std::vector<ContactPoint>& contacts, int dimension,
                                  double merge_distance) {
  // Distinct points (peg witness points), merging coincident contacts, e.g. a corner in a
  // corner reported against both surfaces.
  std::vector<const ContactPoint*> distinct;
  for (const ContactPoint& c : contacts) {
    bool merged = false;
    for (const ContactPoint* d : distinct) {
      if ((c.p_HC - d->p_HC).norm() <= merge_distance) merged = true;
    }
    if (!merged) distinct.push_back(&c);
  }
  ContactStateInfo info;
  info.points = static_cast<int>(distinct.size());
  if (distinct.empty()) return info;

  // A line or face: every contact pushes the same way (parallel normals) and the points lie
  // in one plane across that normal — a peg side flush against a wall, a bottom flat on the
  // bottom. In 3D the points then span a line or a face.
  if (distinct.size() >= 2) {
    const Eigen::Vector3d& n0 = distinct.front()->nhat_H;
    const Eigen::Vector3d& p0 = distinct.front()->p_HC;
    bool flush = true;
    for (const ContactPoint* d : distinct) {
      flush = flush && d->nhat_H.dot(n0) > 1.0 - kParallelTolerance &&
              std::abs(n0.dot(d->p_HC - p0)) <= merge_distance;
    }
    if (flush) {
      bool spans_face = false;
      if (dimension == 3) {
        const Eigen::Vector3d along = distinct[1]->p_HC - p0;
        for (const ContactPoint* d : distinct) {
          spans_face =
              spans_face || along.cross(d->p_HC - p0).norm() > merge_distance * along.norm();
        }
      }
      info.state = spans_face ? ContactState::kFace : ContactState::kLine;
      return info;
    }
  }
  info.state = distinct.size() == 1   ? ContactState::kOnePoint
               : distinct.size() == 2 ? ContactState::kTwoPoint
                                      : ContactState::kThreePoint;
  return info;
}

}  // namespace finemotion::contact
