// The zone map: every cell against a second, cell-by-cell evaluation; the curves against
// the thresholds; the paper's statement that the one-point zone shrinks as theta_u grows.

#include "planner/zone_map.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace finemotion::planner {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

ZoneMapSpec Spec(geometry::HoleShape shape = geometry::HoleShape::kSlot) {
  ZoneMapSpec spec;
  spec.hole_shape = shape;
  spec.peg_radius = 10e-3;
  spec.mu = 0.3;
  spec.theta_unc = {0.0, 0.5 * kDeg, 1 * kDeg, 2 * kDeg};
  spec.clearance_max = 60e-6;
  spec.delta_max = 0.4e-3;
  spec.clearance_cells = 73;  // not square, to catch a swapped index
  spec.delta_cells = 41;
  return spec;
}

TEST(ZoneMap, EveryCellMatchesAPerCellClassification) {
  for (auto shape : {geometry::HoleShape::kSlot, geometry::HoleShape::kSquare}) {
    const ZoneMap map = CalcZoneMap(Spec(shape));
    const ZoneMapSpec& s = map.spec;
    ASSERT_EQ(map.cells.size(), s.theta_unc.size() * s.delta_cells * s.clearance_cells);
    for (int t = 0; t < static_cast<int>(s.theta_unc.size()); ++t) {
      for (int j = 0; j < s.delta_cells; ++j) {
        for (int i = 0; i < s.clearance_cells; ++i) {
          const double c = (i + 0.5) * s.clearance_max / s.clearance_cells;
          const double delta = (j + 0.5) * s.delta_max / s.delta_cells;
          const EntryThresholds th =
              CalcEntryThresholds(shape, s.peg_radius, s.peg_radius + c, s.mu, s.theta_unc[t]);
          ASSERT_EQ(map.At(t, j, i), Classify(delta, th)) << t << " " << j << " " << i;
        }
      }
    }
  }
}

TEST(ZoneMap, OnePointZoneShrinksAsOrientationUncertaintyGrows) {
  const ZoneMap map = CalcZoneMap(Spec());
  std::int64_t previous_enter = -1;
  for (int t = static_cast<int>(map.spec.theta_unc.size()) - 1; t >= 0; --t) {
    const std::vector<std::int64_t> n = map.CountClasses(t);
    const std::int64_t enter =
        n[static_cast<int>(EntryClass::kDirect)] + n[static_cast<int>(EntryClass::kOnePoint)];
    EXPECT_GE(enter, previous_enter) << "theta_u index " << t;
    previous_enter = enter;
  }
  // And it does shrink strictly between the ends of the list.
  EXPECT_GT(map.CountClasses(0)[1], map.CountClasses(3)[1]);
}

TEST(ZoneMap, CurvesAreTheThresholdsAndIncludeTheKink) {
  const ZoneMapSpec spec = Spec();
  const ZoneMap map = CalcZoneMap(spec);
  ASSERT_EQ(map.curves.size(), spec.theta_unc.size());
  for (const ZoneCurves& c : map.curves) {
    ASSERT_GE(c.clearance.size(), static_cast<std::size_t>(spec.curve_samples));
    for (std::size_t k = 0; k < c.clearance.size(); ++k) {
      if (k > 0) {
        ASSERT_LT(c.clearance[k - 1], c.clearance[k]);
      }
      const EntryThresholds th = CalcEntryThresholds(
          spec.hole_shape, spec.peg_radius, spec.peg_radius + c.clearance[k], spec.mu, c.theta_unc);
      EXPECT_EQ(c.direct[k], th.direct);
      EXPECT_EQ(c.one_point[k], th.one_point);
      EXPECT_EQ(c.two_point[k], th.two_point);
    }
    // The window tilt meets the entry angle at c = r (1/cos(tilt) - 1): a sample there.
    const double tilt = std::atan(spec.mu) - 2 * c.theta_unc;
    const double kink = spec.peg_radius * (1 / std::cos(tilt) - 1);
    if (kink < spec.clearance_max) {
      bool found = false;
      for (double x : c.clearance) found = found || x == kink;
      EXPECT_TRUE(found) << "kink at " << kink;
    }
  }
}

TEST(ZoneMap, RejectsBadSpecs) {
  ZoneMapSpec s = Spec();
  s.theta_unc.clear();
  EXPECT_THROW(CalcZoneMap(s), std::invalid_argument);
  s = Spec();
  s.theta_unc = {std::numbers::pi / 2};
  EXPECT_THROW(CalcZoneMap(s), std::invalid_argument);
  s = Spec();
  s.clearance_max = 0;
  EXPECT_THROW(CalcZoneMap(s), std::invalid_argument);
  s = Spec();
  s.delta_cells = 1;
  EXPECT_THROW(CalcZoneMap(s), std::invalid_argument);
  s = Spec();
  s.clearance_cells = 5000;
  EXPECT_THROW(CalcZoneMap(s), std::invalid_argument);
}

TEST(MakeZoneMapSpec, DefaultsAroundTheTask) {
  EntryAnalysis a;
  a.hole_shape = geometry::HoleShape::kRound;
  a.peg_radius = 10e-3;
  a.hole_radius = 10.02e-3;
  a.radial_clearance = 20e-6;
  a.mu_low = 0.3;
  a.position_uncertainty = 0.1e-3;
  a.orientation_uncertainty = 0.5 * kDeg;  // already in the default list: no repeat
  const ZoneMapSpec s = MakeZoneMapSpec(a, 50, {});
  EXPECT_EQ(s.theta_unc, (std::vector<double>{0.0, 0.5 * kDeg, 1 * kDeg, 2 * kDeg}));
  EXPECT_DOUBLE_EQ(s.clearance_max, 60e-6);
  EXPECT_GT(s.delta_max, a.position_uncertainty);
  EXPECT_EQ(s.clearance_cells, 50);
  const ZoneMapSpec given =
      MakeZoneMapSpec(a, 50, {1 * kDeg, 0.0, 1 * kDeg}, {.clearance_max = 1e-4, .delta_max = 1e-3});
  EXPECT_EQ(given.theta_unc, (std::vector<double>{0.0, 1 * kDeg}));
  EXPECT_EQ(given.clearance_max, 1e-4);
  EXPECT_EQ(given.delta_max, 1e-3);
}

}  // namespace
}  // namespace finemotion::planner
