#include "contact/analytic_contact.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <tuple>

#include "geometry/demand.h"

namespace finemotion::contact {

AnalyticContact::AnalyticContact(const io::Task& task) : task_(task) {
  // Every peg shape has an exact model against its matching hole and against a plate; the
  // task loader guarantees the pairing, a Task built in code may not.
  if (task.hole.has_value() == task.base.has_value()) {
    throw std::invalid_argument("contact: a task needs exactly one of a hole and a base plate");
  }
  if (task.hole && task.hole->shape != geometry::MatchingHole(task.peg.shape)) {
    throw std::invalid_argument(
        "contact: a " + std::string(geometry::ToString(task.peg.shape)) + " peg needs a " +
        std::string(geometry::ToString(geometry::MatchingHole(task.peg.shape))) + " hole, not a " +
        std::string(geometry::ToString(task.hole->shape)) + " one");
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
  if (task_.peg.shape == geometry::PegShape::kBox) {
    return task_.hole ? FindSquareHoleContacts(task_.peg, *task_.hole, X_HP, margin)
                      : FindBoxPlateContacts(task_.peg, *task_.base, X_HP, margin);
  }
  return task_.hole ? FindRoundHoleContacts(task_.peg, *task_.hole, X_HP, margin)
                    : FindDiscPlateContacts(task_.peg, *task_.base, X_HP, margin);
}

void SortContacts(std::vector<ContactPoint>& contacts) {
  std::sort(contacts.begin(), contacts.end(), [](const ContactPoint& a, const ContactPoint& b) {
    return std::tie(a.hole_feature, a.peg_feature, a.p_HC.x(), a.p_HC.y(), a.p_HC.z()) <
           std::tie(b.hole_feature, b.peg_feature, b.p_HC.x(), b.p_HC.y(), b.p_HC.z());
  });
}

}  // namespace finemotion::contact
