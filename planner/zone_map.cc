#include "planner/zone_map.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

#include "geometry/demand.h"
#include "io/format.h"

namespace finemotion::planner {
namespace {

constexpr int kMaxCellsPerAxis = 4096;  // 4096^2 labels per layer is 16 MiB: plenty
constexpr double kDeg = std::numbers::pi / 180.0;

void Require(bool ok, const std::string& field, const std::string& rule) {
  if (!ok) throw std::invalid_argument(field + ": " + rule);
}

}  // namespace

void ValidateZoneMapSpec(const ZoneMapSpec& s) {
  Require(std::isfinite(s.peg_radius) && s.peg_radius > 0, "zone map peg radius",
          "must be positive and finite");
  Require(std::isfinite(s.mu) && s.mu >= 0, "zone map friction", "must be >= 0 and finite");
  Require(!s.theta_unc.empty(), "theta-unc", "needs at least one orientation uncertainty");
  for (double t : s.theta_unc) {
    Require(std::isfinite(t) && t >= 0 && t < std::numbers::pi / 2, "theta-unc",
            io::FormatSignificant(t) + " rad must be in [0, 90 deg)");
  }
  Require(std::isfinite(s.clearance_min) && s.clearance_min >= 0, "clearance range",
          "minimum must be >= 0");
  Require(std::isfinite(s.clearance_max) && s.clearance_max > s.clearance_min, "clearance range",
          "maximum must exceed the minimum");
  Require(std::isfinite(s.delta_min) && s.delta_min >= 0, "uncertainty range",
          "minimum must be >= 0");
  Require(std::isfinite(s.delta_max) && s.delta_max > s.delta_min, "uncertainty range",
          "maximum must exceed the minimum");
  const std::string cells_rule =
      "cells per axis must be in [2, " + std::to_string(kMaxCellsPerAxis) + "]";
  Require(s.clearance_cells >= 2 && s.clearance_cells <= kMaxCellsPerAxis, "grid", cells_rule);
  Require(s.delta_cells >= 2 && s.delta_cells <= kMaxCellsPerAxis, "grid", cells_rule);
  Require(s.curve_samples >= 2 && s.curve_samples <= 100000, "curve samples",
          "must be in [2, 100000]");
}

double ZoneMap::ClearanceAt(int i) const {
  const double step = (spec.clearance_max - spec.clearance_min) / spec.clearance_cells;
  return spec.clearance_min + (i + 0.5) * step;
}

double ZoneMap::DeltaAt(int j) const {
  const double step = (spec.delta_max - spec.delta_min) / spec.delta_cells;
  return spec.delta_min + (j + 0.5) * step;
}

EntryClass ZoneMap::At(int t, int j, int i) const {
  FM_DEMAND(t >= 0 && t < static_cast<int>(spec.theta_unc.size()) && j >= 0 &&
                j < spec.delta_cells && i >= 0 && i < spec.clearance_cells,
            "zone map index out of range");
  return cells[(static_cast<std::size_t>(t) * spec.delta_cells + j) * spec.clearance_cells + i];
}

std::vector<std::int64_t> ZoneMap::CountClasses(int t) const {
  std::vector<std::int64_t> counts(4, 0);
  for (int j = 0; j < spec.delta_cells; ++j) {
    for (int i = 0; i < spec.clearance_cells; ++i) ++counts[static_cast<int>(At(t, j, i))];
  }
  return counts;
}

void LabelZoneCells(const ZoneMapSpec& spec, std::vector<EntryClass>& cells) {
  const int nc = spec.clearance_cells;
  const int nd = spec.delta_cells;
  cells.resize(spec.theta_unc.size() * static_cast<std::size_t>(nc) * nd);
  const double clearance_step = (spec.clearance_max - spec.clearance_min) / nc;
  const double delta_step = (spec.delta_max - spec.delta_min) / nd;
  // The thresholds depend on the column only: compute them once per column, then each cell
  // is three comparisons.
  std::vector<EntryThresholds> column(nc);
  std::size_t k = 0;
  for (double theta_u : spec.theta_unc) {
    for (int i = 0; i < nc; ++i) {
      const double R = spec.peg_radius + spec.clearance_min + (i + 0.5) * clearance_step;
      column[i] = CalcEntryThresholds(spec.hole_shape, spec.peg_radius, R, spec.mu, theta_u);
    }
    for (int j = 0; j < nd; ++j) {
      const double delta = spec.delta_min + (j + 0.5) * delta_step;
      for (int i = 0; i < nc; ++i) cells[k++] = Classify(delta, column[i]);
    }
  }
}

namespace {

ZoneCurves TraceCurves(const ZoneMapSpec& spec, double theta_u) {
  const double r = spec.peg_radius;
  std::vector<double> samples;
  samples.reserve(spec.curve_samples + 2);
  for (int k = 0; k < spec.curve_samples; ++k) {
    samples.push_back(spec.clearance_min +
                      (spec.clearance_max - spec.clearance_min) * k / (spec.curve_samples - 1));
  }
  // Kinks, so that the polylines are exact there: the one-point window switches branch where
  // theta_e(c_r) equals the window tilt (R = r / cos(tilt)); the direct window leaves zero
  // where R = r x (its widening factor).
  const double window_tilt = std::max(0.0, std::atan(spec.mu) - 2.0 * theta_u);
  const double widening =
      spec.hole_shape == geometry::HoleShape::kSquare
          ? std::max(1.0 / std::cos(theta_u), std::cos(theta_u) + std::sin(theta_u))
          : 1.0 / std::cos(theta_u);
  for (double kink : {r * (1.0 / std::cos(window_tilt) - 1.0), r * (widening - 1.0)}) {
    if (kink > spec.clearance_min && kink < spec.clearance_max) samples.push_back(kink);
  }
  std::sort(samples.begin(), samples.end());
  samples.erase(std::unique(samples.begin(), samples.end()), samples.end());

  ZoneCurves curves;
  curves.theta_unc = theta_u;
  for (double c : samples) {
    const EntryThresholds t = CalcEntryThresholds(spec.hole_shape, r, r + c, spec.mu, theta_u);
    curves.clearance.push_back(c);
    curves.direct.push_back(t.direct);
    curves.one_point.push_back(t.one_point);
    curves.two_point.push_back(t.two_point);
  }
  return curves;
}

}  // namespace

ZoneMap CalcZoneMap(const ZoneMapSpec& spec) {
  ValidateZoneMapSpec(spec);
  ZoneMap map;
  map.spec = spec;
  LabelZoneCells(spec, map.cells);
  for (double theta_u : spec.theta_unc) map.curves.push_back(TraceCurves(spec, theta_u));
  return map;
}

ZoneMapSpec MakeZoneMapSpec(const EntryAnalysis& analysis, int grid, std::vector<double> theta_unc,
                            const ZoneMapRange& range) {
  ZoneMapSpec spec;
  spec.hole_shape = analysis.hole_shape;
  spec.peg_radius = analysis.peg_radius;
  spec.mu = analysis.mu_low;
  if (theta_unc.empty()) {
    theta_unc = {0.0, 0.5 * kDeg, 1.0 * kDeg, 2.0 * kDeg, analysis.orientation_uncertainty};
  }
  std::sort(theta_unc.begin(), theta_unc.end());
  theta_unc.erase(std::unique(theta_unc.begin(), theta_unc.end()), theta_unc.end());
  spec.theta_unc = std::move(theta_unc);
  spec.clearance_cells = grid;
  spec.delta_cells = grid;
  spec.clearance_max =
      range.clearance_max > 0 ? range.clearance_max : 3.0 * analysis.radial_clearance;

  if (range.delta_max > 0) {
    spec.delta_max = range.delta_max;
  } else {
    double top = analysis.position_uncertainty;
    for (double theta_u : spec.theta_unc) {
      if (!(std::isfinite(theta_u) && theta_u >= 0 && theta_u < std::numbers::pi / 2)) {
        continue;  // ValidateZoneMapSpec reports it
      }
      const double R = spec.peg_radius + spec.clearance_max;
      top = std::max(
          top,
          CalcEntryThresholds(spec.hole_shape, spec.peg_radius, R, spec.mu, theta_u).one_point);
    }
    spec.delta_max = 1.25 * top;
  }
  return spec;
}

}  // namespace finemotion::planner
