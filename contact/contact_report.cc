#include "contact/contact_report.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "contact/analytic_contact.h"
#include "geometry/demand.h"
#include "geometry/pose.h"
#include "io/detail/json.h"
#include "io/format.h"

namespace finemotion::contact {
namespace {

using io::detail::Json;
using io::detail::JsonNumber;

Eigen::Isometry3d PoseToIsometry(int dimension, const std::vector<double>& pose) {
  if (dimension == 2) {
    FM_DEMAND(pose.size() == 3, "a planar pose is x y theta");
    return geometry::ToIsometry(geometry::Pose2{pose[0], pose[1], pose[2]});
  }
  FM_DEMAND(pose.size() == 6, "a spatial pose is x y z roll pitch yaw");
  return geometry::ToIsometry(
      geometry::PoseRpy{pose[0], pose[1], pose[2], pose[3], pose[4], pose[5]});
}

Json Vector(const Eigen::Vector3d& v, int dimension) {
  Json j = Json::array();
  for (int i = 0; i < dimension; ++i) j.push_back(JsonNumber(v[i]));
  return j;
}

Json ZoneJson(const RotationZone& zone) {
  Json vertices = Json::array();
  for (const Eigen::Vector2d& v : zone.polygon.vertices) {
    vertices.push_back({JsonNumber(v.x()), JsonNumber(v.y())});
  }
  return {{"empty", zone.polygon.empty},
          {"bounded", zone.polygon.bounded},
          {"vertices_m", vertices},
          {"area_m2", JsonNumber(zone.polygon.area)}};
}

}  // namespace

// Large enough to hold the peg near the mouth and every reference point a strategy would use.
geometry::Box2 ContactZoneBox(const io::Task& task) {
  const double R = task.hole ? task.hole->radius + task.hole->chamfer : task.base->radius;
  const double half = std::max(2.0 * R, task.peg.length);
  return {Eigen::Vector2d(-half, -half), Eigen::Vector2d(half, half)};
}

Eigen::Vector3d DefaultMomentAxis(const Eigen::Isometry3d& X_HP) {
  const Eigen::Vector3d tilt = Eigen::Vector3d::UnitZ().cross(X_HP.linear().col(2));
  return tilt.norm() > 1e-12 ? Eigen::Vector3d(tilt.normalized()) : Eigen::Vector3d::UnitX();
}

ContactReport MakeContactReport(const io::Task& task, const std::vector<double>& pose,
                                double margin, const std::optional<Eigen::Vector2d>& applied_force,
                                const std::optional<Eigen::Vector3d>& axis,
                                double max_penetration) {
  ContactReport report;
  report.source = task.source;
  report.dimension = task.dimension;
  report.pose = pose;
  report.X_HP = PoseToIsometry(task.dimension, pose);
  report.margin = margin;
  report.mu = task.friction.high;
  report.theta_u = task.uncertainty.orientation;

  const AnalyticContact model(task);
  report.contacts = model.FindContacts(report.X_HP, margin);
  for (const ContactPoint& c : report.contacts) {
    if (c.gap < -max_penetration) {
      throw std::invalid_argument("the peg is " + io::FormatLength(-c.gap) + " deep inside the " +
                                  (task.hole ? "hole part" : "base") + " (" + c.peg_feature +
                                  " in " + c.hole_feature + "): not a physical pose (at most " +
                                  io::FormatLength(max_penetration) + ")");
    }
  }
  report.state = ClassifyContacts(report.contacts, task.dimension);
  if (task.dimension == 2 && !report.contacts.empty()) {
    report.zones =
        CalcPlanarRotationZones(report.contacts, report.mu, report.theta_u, ContactZoneBox(task));
    if (applied_force) {
      report.balance =
          CalcForceBalanceZones(report.zones->cones, *applied_force, report.zones->box);
    }
  }
  // The moment axis: z for planar tasks; in 3D the given one or the one that undoes the tilt.
  const Eigen::Vector3d a = task.dimension == 2 ? Eigen::Vector3d::UnitZ()
                            : axis              ? *axis
                                                : DefaultMomentAxis(report.X_HP);
  if (task.dimension == 3 && !report.contacts.empty()) {
    const geometry::Box2 b2 = ContactZoneBox(task);
    const geometry::Box3 box{Eigen::Vector3d(b2.min.x(), b2.min.x(), b2.min.y()),
                             Eigen::Vector3d(b2.max.x(), b2.max.x(), b2.max.y())};
    report.spatial_zones =
        CalcSpatialRotationZones(report.contacts, report.mu, report.theta_u, a, box);
  }
  if (report.contacts.size() == 1) {
    const ContactPoint& c = report.contacts.front();
    report.partition = CalcPartition(c.nhat_H, c.p_HC, Eigen::Vector3d::Zero(), a,
                                     report.X_HP.translation(), Eigen::Vector3d::Zero());
  }
  return report;
}

std::string ContactReportJson(const ContactReport& r) {
  Json doc;
  doc["format"] = kContactFormat;
  doc["task"] = {{"source", r.source}, {"dimension", r.dimension}};
  Json pose = Json::array();
  for (double v : r.pose) pose.push_back(JsonNumber(v));
  doc["pose"] = pose;
  doc["margin_m"] = JsonNumber(r.margin);
  doc["state"] = std::string(ToString(r.state.state));
  doc["points"] = r.state.points;
  Json contacts = Json::array();
  for (const ContactPoint& c : r.contacts) {
    const double half_angle = std::atan(r.mu) + (c.normal_on_peg ? r.theta_u : 0.0);
    contacts.push_back({{"point_m", Vector(c.p_HC, r.dimension)},
                        {"normal", Vector(c.nhat_H, r.dimension)},
                        {"gap_m", JsonNumber(c.gap)},
                        {"features", {c.peg_feature, c.hole_feature}},
                        {"normal_on_peg", c.normal_on_peg},
                        {"cone_half_angle_rad", JsonNumber(half_angle)}});
  }
  doc["contacts"] = contacts;
  doc["friction"] = {{"mu", JsonNumber(r.mu)}, {"theta_unc_rad", JsonNumber(r.theta_u)}};
  if (r.zones) {
    const geometry::Box2& b = r.zones->box;
    doc["zones"] = {{"box_m",
                     {JsonNumber(b.min.x()), JsonNumber(b.min.y()), JsonNumber(b.max.x()),
                      JsonNumber(b.max.y())}},
                    {"ccw", ZoneJson(r.zones->ccw)},
                    {"cw", ZoneJson(r.zones->cw)}};
  } else {
    doc["zones"] = nullptr;
  }
  if (r.spatial_zones) {
    const SpatialRotationZones& z = *r.spatial_zones;
    const auto zone_json = [](const SpatialRotationZone& zone) {
      Json vertices = Json::array();
      for (const Eigen::Vector3d& v : zone.polyhedron.vertices) {
        vertices.push_back({JsonNumber(v.x()), JsonNumber(v.y()), JsonNumber(v.z())});
      }
      return Json{{"empty", zone.polyhedron.empty},
                  {"bounded", zone.polyhedron.bounded},
                  {"vertices_m", vertices},
                  {"faces", zone.polyhedron.faces},
                  {"volume_m3", JsonNumber(zone.polyhedron.volume)}};
    };
    doc["zones"] = {
        {"box_m",
         {JsonNumber(z.box.min.x()), JsonNumber(z.box.min.y()), JsonNumber(z.box.min.z()),
          JsonNumber(z.box.max.x()), JsonNumber(z.box.max.y()), JsonNumber(z.box.max.z())}},
        {"axis", Vector(z.axis, 3)},
        {"cone_edges", z.cone_edges},
        {"ccw", zone_json(z.positive)},
        {"cw", zone_json(z.negative)}};
  }
  if (r.balance) {
    doc["zones_force_balance"] = {
        {"status", r.balance->status == BalanceStatus::kBalanced ? "balanced" : "unbalanced"},
        {"applied_force_n",
         {JsonNumber(r.balance->applied_force.x()), JsonNumber(r.balance->applied_force.y())}},
        {"ccw", ZoneJson(r.balance->ccw)},
        {"cw", ZoneJson(r.balance->cw)}};
  }
  if (r.partition) {
    const PartitionResult& p = *r.partition;
    Json partition = {{"status", std::string(ToString(p.status))},
                      {"point_m", Vector(p.point, r.dimension)},
                      {"normal", Vector(p.normal, r.dimension)},
                      {"moment_about_peg_origin_n_m_per_n", JsonNumber(p.reaction_moment)},
                      {"side", p.side}};
    doc["partition"] = partition;
  } else {
    doc["partition"] = nullptr;
  }
  return io::detail::DumpJson(doc);
}

std::string ContactReportText(const ContactReport& r) {
  std::ostringstream out;
  out << "finemotion contact: " << r.source << "\n";
  out << "  state " << ToString(r.state.state) << " (" << r.state.points << " point"
      << (r.state.points == 1 ? "" : "s") << ", margin " << io::FormatLength(r.margin) << ")\n";
  for (const ContactPoint& c : r.contacts) {
    out << "  " << c.peg_feature << " on " << c.hole_feature << ": point (";
    for (int i = 0; i < r.dimension; ++i) {
      out << (i ? ", " : "") << io::FormatSignificant(c.p_HC[i] * 1e3, 6);
    }
    out << ") mm, normal (";
    for (int i = 0; i < r.dimension; ++i)
      out << (i ? ", " : "") << io::FormatSignificant(c.nhat_H[i], 6);
    out << "), gap " << io::FormatLength(c.gap) << (c.normal_on_peg ? ", peg normal" : "") << "\n";
  }
  if (r.zones) {
    for (const RotationZone* z : {&r.zones->ccw, &r.zones->cw}) {
      out << "  " << (z->sense == RotationSense::kCcw ? "ccw" : "cw") << " zone: ";
      if (z->polygon.empty) {
        out << "empty\n";
      } else {
        out << z->polygon.vertices.size() << " vertices, area "
            << io::FormatSignificant(z->polygon.area * 1e6) << " mm^2"
            << (z->polygon.bounded ? "" : " (unbounded, clipped to the box)") << "\n";
      }
    }
  }
  if (r.spatial_zones) {
    for (const SpatialRotationZone* z : {&r.spatial_zones->positive, &r.spatial_zones->negative}) {
      out << "  " << (z->sign > 0 ? "ccw" : "cw") << " zone about the axis: ";
      if (z->polyhedron.empty) {
        out << "empty\n";
      } else {
        out << z->polyhedron.vertices.size() << " vertices, volume "
            << io::FormatSignificant(z->polyhedron.volume * 1e9) << " mm^3"
            << (z->polyhedron.bounded ? "" : " (unbounded, clipped to the box)") << "\n";
      }
    }
  }
  if (r.partition) {
    out << "  partitioning line: " << ToString(r.partition->status) << "\n";
  }
  return out.str();
}

}  // namespace finemotion::contact
