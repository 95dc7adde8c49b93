// `finemotion contact` end to end: the two-point configuration a new user would try, with
// points checked against an independent construction and zone vertices against every cone
// half-plane; degenerate and bad poses.

#include <gtest/gtest.h>
#include <tinyxml2.h>

#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <numbers>
#include <string>

#include "tests/cli/cli_fixture.h"
#include "tests/support/xml.h"

namespace {

using finemotion::test_support::CliResult;
using finemotion::test_support::ReadFile;

constexpr double kPointTol = 1e-9;  // the acceptance bar for contact points

class ContactCli : public finemotion::test_support::CliTest {};

std::string Full(double v) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.17g", v);
  return buffer;
}

TEST_F(ContactCli, TiltedPlanarPegInTwoPointContact) {
  // The shipped planar task: r = 10 mm, R = 10.02 mm. Tilted counter-clockwise by 0.1 deg,
  // the peg is in two-point contact with its bottom centre at depth l where
  // l tan(theta) = 2R - r (cos(theta) + sec(theta)); its bottom-right corner is on the right
  // wall at depth l - r sin(theta), its left side on the left mouth edge (-R, 0).
  const double r = 10e-3, R = 10.02e-3, theta = 0.1 * std::numbers::pi / 180;
  const double l = (2 * R - r * (std::cos(theta) + 1 / std::cos(theta))) / std::tan(theta);
  const std::string pose = Full(R - r * std::cos(theta)) + " " + Full(-l) + " " + Full(theta);
  const CliResult res =
      Run("contact data/tasks/planar_peg_in_hole.yaml --json --pose '" + pose + "'");
  ASSERT_EQ(res.exit_code, 0) << res.err;
  const nlohmann::json j = nlohmann::json::parse(res.out);
  EXPECT_EQ(j.at("state"), "two_point");
  ASSERT_EQ(j.at("contacts").size(), 2u);
  bool wall = false, edge = false;
  for (const auto& c : j.at("contacts")) {
    const double x = c.at("point_m")[0], y = c.at("point_m")[1];
    if (c.at("features")[0] == "peg.corner.bottom_right") {
      EXPECT_EQ(c.at("features")[1], "hole.wall.right");
      EXPECT_NEAR(x, R, kPointTol);
      EXPECT_NEAR(y, -(l - r * std::sin(theta)), kPointTol);
      wall = true;
    } else {
      EXPECT_EQ(c.at("features")[0], "peg.side.left");
      EXPECT_EQ(c.at("features")[1], "hole.edge.mouth.left");
      EXPECT_NEAR(x, -R, kPointTol);
      EXPECT_NEAR(y, 0, kPointTol);
      edge = true;
    }
    EXPECT_NEAR(c.at("gap_m").get<double>(), 0, kPointTol);
  }
  EXPECT_TRUE(wall && edge);

  // Every zone vertex satisfies every cone half-plane (closed: vertices lie on boundaries).
  const auto& zones = j.at("zones");
  ASSERT_EQ(zones.at("box_m").size(), 4u);
  int vertices_checked = 0;
  for (const char* sense : {"ccw", "cw"}) {
    const double sign = std::string(sense) == "ccw" ? 1 : -1;
    for (const auto& v : zones.at(sense).at("vertices_m")) {
      for (const auto& c : j.at("contacts")) {
        const double px = c.at("point_m")[0], py = c.at("point_m")[1];
        const double nx = c.at("normal")[0], ny = c.at("normal")[1];
        const double a = c.at("cone_half_angle_rad");
        for (double turn : {a, -a}) {
          const double ex = nx * std::cos(turn) - ny * std::sin(turn);
          const double ey = nx * std::sin(turn) + ny * std::cos(turn);
          const double m = (px - v[0].get<double>()) * ey - (py - v[1].get<double>()) * ex;
          EXPECT_GE(sign * m, -1e-12) << sense;
        }
      }
      ++vertices_checked;
    }
  }
  EXPECT_GT(vertices_checked, 2);
  // Tilted counter-clockwise, it can only be turned back (clockwise).
  EXPECT_TRUE(zones.at("ccw").at("empty").get<bool>());
  EXPECT_FALSE(zones.at("cw").at("empty").get<bool>());

  // Pushed down with 10 N, force balance makes the clockwise zone larger, never smaller.
  const CliResult pushed = Run("contact data/tasks/planar_peg_in_hole.yaml --json --pose '" + pose +
                               "' --applied-force '0 -10 N'");
  ASSERT_EQ(pushed.exit_code, 0) << pushed.err;
  const nlohmann::json b = nlohmann::json::parse(pushed.out).at("zones_force_balance");
  EXPECT_EQ(b.at("status"), "balanced");
  EXPECT_GE(b.at("cw").at("area_m2").get<double>(), zones.at("cw").at("area_m2").get<double>());
}

TEST_F(ContactCli, FarAwayIsNoneAndDeepInsideIsRefused) {
  const CliResult far = Run("contact data/tasks/planar_peg_in_hole.yaml --json --pose '0 50mm 0'");
  ASSERT_EQ(far.exit_code, 0) << far.err;
  const nlohmann::json j = nlohmann::json::parse(far.out);
  EXPECT_EQ(j.at("state"), "none");
  EXPECT_TRUE(j.at("zones").is_null());

  const CliResult deep = Run("contact data/tasks/planar_peg_in_hole.yaml --pose '15mm -10mm 0'");
  EXPECT_EQ(deep.exit_code, 2);
  EXPECT_NE(deep.err.find("deep inside"), std::string::npos) << deep.err;
  EXPECT_EQ(std::count(deep.err.begin(), deep.err.end(), '\n'), 1);
}

TEST_F(ContactCli, NonFiniteAndMalformedPosesExitTwo) {
  for (const char* pose : {"nan 0 0", "0 inf 0", "0 0", "0 0 0 0", "1 mm 2 N 0", "x y z"}) {
    const CliResult r =
        Run(std::string("contact data/tasks/planar_peg_in_hole.yaml --pose '") + pose + "'");
    EXPECT_EQ(r.exit_code, 2) << pose << ": " << r.err;
    EXPECT_NE(r.err.find("--pose"), std::string::npos) << r.err;
    EXPECT_EQ(r.out.find("nan"), std::string::npos);
  }
}

TEST_F(ContactCli, SvgIsWellFormed) {
  const auto svg = dir_ / "contact.svg";
  const CliResult r = Run("contact data/tasks/planar_peg_in_hole.yaml --pose '0 -30mm 0' --svg '" +
                          svg.string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string text = ReadFile(svg);
  tinyxml2::XMLDocument doc;
  EXPECT_EQ(doc.Parse(text.c_str(), text.size()), tinyxml2::XML_SUCCESS) << doc.ErrorStr();
  EXPECT_NE(text.find("Contact state: line"), std::string::npos);
}

TEST_F(ContactCli, SpatialSvgIsASection) {
  // The shipped cylinder tilted by 0.2 deg about y in Whitney's two-point contact (as in the
  // planar case above): the figure is the section through the hole axis in the plane of tilt.
  const double r = 10e-3, R = 10.02e-3, theta = 0.2 * std::numbers::pi / 180;
  const double l = (2 * R - r * (std::cos(theta) + 1 / std::cos(theta))) / std::tan(theta);
  const std::string pose =
      Full(R - r * std::cos(theta)) + " 0 " + Full(-l) + " 0 " + Full(-theta) + " 0";
  const auto svg = dir_ / "contact_3d.svg";
  const CliResult res = Run("contact data/tasks/cylinder_peg_in_hole.yaml --json --pose '" + pose +
                            "' --svg '" + svg.string() + "'");
  ASSERT_EQ(res.exit_code, 0) << res.err;
  EXPECT_EQ(nlohmann::json::parse(res.out).at("state"), "two_point");
  ASSERT_TRUE(std::filesystem::exists(svg));
  const std::string text = ReadFile(svg);
  const auto doc = finemotion::test_support::ParseXml(text);
  EXPECT_NE(text.find("section through the hole axis"), std::string::npos);
  EXPECT_EQ(finemotion::test_support::Elements(*doc, "circle").size(), 2u);  // the contacts
  EXPECT_EQ(text.find("nan"), std::string::npos);
  EXPECT_EQ(text.find("inf"), std::string::npos);
}

}  // namespace
