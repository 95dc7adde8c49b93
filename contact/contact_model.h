#pragma once
// The contact query every consumer (zones, planner, simulator) uses: given the pose of the
// peg in the hole frame, every contact within a margin. Implementations: AnalyticContact
// (exact, parametric parts); FclContact (tessellated parts and meshes, through FCL) is next.

#include <Eigen/Geometry>
#include <vector>

#include "contact/contact_point.h"

namespace finemotion::contact {

// Default margin: contacts with a gap below 1 nm are reported.
inline constexpr double kDefaultMargin = 1e-9;

class ContactModel {
 public:
  virtual ~ContactModel() = default;

  // Every contact with gap < margin for the peg at X_HP (planar tasks: a rotation about z and
  // a translation in x-y). Sorted deterministically (by hole feature, then peg feature, then
  // position). Demands a finite pose and margin >= 0.
  virtual std::vector<ContactPoint> FindContacts(const Eigen::Isometry3d& X_HP,
                                                 double margin = kDefaultMargin) const = 0;
};

}  // namespace finemotion::contact
