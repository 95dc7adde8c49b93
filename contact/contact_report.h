#pragma once
// The outputs of `finemotion contact`: one JSON object (finemotion.contact/1) and a text
// summary. Key names are a public contract (docs/contact.md). The SVG figure is in
// contact/contact_figure.h.

#include <Eigen/Geometry>
#include <optional>
#include <string>
#include <vector>

#include "contact/contact_point.h"
#include "contact/contact_state.h"
#include "contact/partitioning.h"
#include "contact/rotation_zone.h"
#include "io/task.h"

namespace finemotion::contact {

inline constexpr const char* kContactFormat = "finemotion.contact/1";

// Everything one contact query found, ready to be written.
struct ContactReport {
  std::string source;  // task file
  int dimension = 2;
  Eigen::Isometry3d X_HP = Eigen::Isometry3d::Identity();
  std::vector<double> pose;  // as given: x y theta, or x y z roll pitch yaw (SI)
  double margin = 0;         // m
  double mu = 0;             // friction used for the cones (the task's highest: the
                             // widest cones give the conservative zones)
  double theta_u = 0;        // rad, widening of peg-normal cones
  std::vector<ContactPoint> contacts;
  ContactStateInfo state;
  std::optional<PlanarRotationZones> zones;           // planar, with at least one contact
  std::optional<SpatialRotationZones> spatial_zones;  // 3D, with at least one contact
  std::optional<ForceBalanceZones> balance;           // the same under force balance, when an
                                                      // applied force was given
  std::optional<PartitionResult> partition;           // one contact: its normal force as f_R, O at
                                                      // the peg frame's origin, about z (planar)
                                                      // or the zones' moment axis (3D)
};

// Runs the query and fills the report. Throws std::invalid_argument when the pose puts the
// peg deeper than `max_penetration` (m) into the hole part: not a physical pose.
// `applied_force` (N, planar) adds the force-balance zones. `axis` (3D) is the moment axis of
// the zones; by default the horizontal axis about which the peg's tilt would be undone
// (z x peg axis), or x for an upright peg.
ContactReport MakeContactReport(const io::Task& task, const std::vector<double>& pose,
                                double margin,
                                const std::optional<Eigen::Vector2d>& applied_force = std::nullopt,
                                const std::optional<Eigen::Vector3d>& axis = std::nullopt,
                                double max_penetration = 1e-6);

std::string ContactReportJson(const ContactReport& report);
std::string ContactReportText(const ContactReport& report);

// The box the zones are clipped to (and the figure shows): centred on the mouth, a square of
// half-width max(2 (R + chamfer), peg length), m. Planar zones use it as is; 3D zones use
// x, y in [min.x, max.x] and z in [min.y, max.y].
geometry::Box2 ContactZoneBox(const io::Task& task);

// The default moment axis of the 3D zones at peg pose X_HP: the horizontal axis about which
// the peg's tilt would be undone, z x peg axis normalised, or x for a peg within 1e-12 rad
// of upright (unit, in H).
Eigen::Vector3d DefaultMomentAxis(const Eigen::Isometry3d& X_HP);

}  // namespace finemotion::contact
