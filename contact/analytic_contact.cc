#include "contact/analytic_contact.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <tuple>

#include "geometry/demand.h"

namespace finemotion::contact {

AnalyticContact::AnalyticContact(const io::Task& task) : task_(task) {
  const geometry::PegShape shape = task.peg.shape;
  const bool supported =
      shape == geometry::PegShape::kRectangle ||
      (shape == geometry::PegShape::kCylinder && task.kind == io::TaskKind::kPegInHole);
  if (!supported) {
    throw std::invalid_argument("contact: no exact model yet for a " +
                                std::string(geometry::ToString(shape)) + " peg in a " +
                                std::string(io::ToString(task.kind)) + " task");
  }
}

std::vector<ContactPoint> AnalyticContact::FindContacts(const Eigen::Isometry3d& X_HP,
                                                        double margin) const {
  FM_DEMAND(X_HP.matrix().allFinite(), "non-finite peg pose");
  FM_DEMAND(std::isfinite(margin) && margin >= 0, "margin must be >= 0 and finite");
  if (task_.peg.shape == geometry::PegShape::kRectangle) {
    return task_.hole ? FindSlotContacts(task_.peg, *task_.hole, X_HP, margin)
                      : FindPlanarPlateContacts(task_.peg, *task_.base, X_HP, margin);
  }
  return FindRoundHoleContacts(task_.peg, *task_.hole, X_HP, margin);
}

void SortContacts(std::vector<ContactPoint>& contacts) {
  std::sort(contacts.begin(), contacts.end(), [](const ContactPoint& a, const ContactPoint& b) {
    return std::tie(a.hole_feature, a.peg_feature, a.p_HC.x(), a.p_HC.y(), a.p_HC.z()) <
           std::tie(b.hole_feature, b.peg_feature, b.p_HC.x(), b.p_HC.y(), b.p_HC.z());
  });
}

}  // namespace finemotion::contact
