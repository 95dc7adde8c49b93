#pragma once
// Exact contact queries for the parametric parts of the task format (docs/contact.md):
// planar rectangle / slot (with chamfer) and plate; cylinder / round hole (with chamfer) and
// plate; box / square hole. Gaps are computed in closed form or by one-parameter searches
// to 1e-9 m or better, never by subtracting large world coordinates.

#include <Eigen/Geometry>
#include <optional>
#include <vector>

#include "contact/contact_model.h"
#include "contact/contact_point.h"
#include "geometry/parts.h"
#include "io/task.h"

namespace finemotion::contact {

class AnalyticContact final : public ContactModel {
 public:
  // The peg against the task's hole part (peg_in_hole) or base plate (stacking). Throws
  // std::invalid_argument for a pairing it has no exact model of.
  explicit AnalyticContact(const io::Task& task);

  std::vector<ContactPoint> FindContacts(const Eigen::Isometry3d& X_HP,
                                         double margin = kDefaultMargin) const override;

 private:
  io::Task task_;
};

// The per-shape queries behind AnalyticContact, one file each. All take X_HP (peg frame in
// the hole frame) and return contacts with gap < margin, sorted as ContactModel says.

// Planar rectangle peg against a slot (its walls, bottom, top surfaces, mouth edges and
// chamfers): planar_contact.cc.
std::vector<ContactPoint> FindSlotContacts(const geometry::Peg& peg, const geometry::Hole& hole,
                                           const Eigen::Isometry3d& X_HP, double margin);
// Planar rectangle peg against a plate whose top face is y = 0, |x| <= radius.
std::vector<ContactPoint> FindPlanarPlateContacts(const geometry::Peg& peg,
                                                  const geometry::Plate& plate,
                                                  const Eigen::Isometry3d& X_HP, double margin);

// Cylinder peg against a round hole (PHYSICS.md §10: rim against wall, mouth edge against
// side, bottom disc against the hole bottom or the top surface, rim against the chamfer
// cone): cylinder_contact.cc.
std::vector<ContactPoint> FindRoundHoleContacts(const geometry::Peg& peg,
                                                const geometry::Hole& hole,
                                                const Eigen::Isometry3d& X_HP, double margin);
// Cylinder peg against a disc plate (stacking): a solid cylinder of radius plate.radius about
// H's z axis, top face z = 0, bottom z = -plate.depth. Rims against its faces, its edge circles
// against the peg (normal_on_peg), side against side; a peg flush on the top is a face of three
// points, one lying on it a line of two: disc_plate_contact.cc. Throws std::invalid_argument
// for a peg that is not a cylinder or non-positive or non-finite dimensions.
std::vector<ContactPoint> FindDiscPlateContacts(const geometry::Peg& peg,
                                                const geometry::Plate& plate,
                                                const Eigen::Isometry3d& X_HP, double margin);

// Box peg (square section, half-width peg.radius) against a square hole (walls, bottom, top
// surface, mouth edges, chamfer faces and edges): peg vertices against hole faces and convex
// hole edges, peg edges against convex hole edges; flat contacts as their spanning points:
// box_contact.cc. Throws std::invalid_argument unless a box peg and a square hole of positive
// finite sizes (chamfer angle in (0, pi/2), chamfer ending above the bottom).
std::vector<ContactPoint> FindSquareHoleContacts(const geometry::Peg& peg,
                                                 const geometry::Hole& hole,
                                                 const Eigen::Isometry3d& X_HP, double margin);
// Box peg against a disc plate (stacking; top face z = 0, radius plate.radius, thickness
// plate.depth): vertices against the top, side and bottom and the top rim, edges against the
// rim and the side, the rim against the faces (a level face: arcs): box_contact.cc. Throws
// std::invalid_argument unless a box peg and positive finite sizes.
std::vector<ContactPoint> FindBoxPlateContacts(const geometry::Peg& peg,
                                               const geometry::Plate& plate,
                                               const Eigen::Isometry3d& X_HP, double margin);

// Sorts contacts as ContactModel::FindContacts promises: by hole feature, peg feature, then
// the point's coordinates.
void SortContacts(std::vector<ContactPoint>& contacts);

}  // namespace finemotion::contact
