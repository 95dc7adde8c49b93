#pragma once
// Entry-zone map in the spirit of the paper's Figure 3: over a grid of (radial clearance c_r,
// position uncertainty delta) and a list of orientation uncertainties theta_u, the entry
// class of every cell, and the boundary curves between the classes.

#include <cstdint>
#include <vector>

#include "geometry/parts.h"
#include "planner/entry_analysis.h"

namespace finemotion::planner {

struct ZoneMapSpec {
  geometry::HoleShape hole_shape = geometry::HoleShape::kSlot;
  double peg_radius = 0;          // m, r (fixed); each column has R = r + c_r
  double mu = 0;                  // friction used for the guarantee (mu_low)
  std::vector<double> theta_unc;  // rad, one layer of cells and one set of curves each
  double clearance_min = 0;       // m, >= 0
  double clearance_max = 0;       // m, > clearance_min
  int clearance_cells = 100;      // columns
  double delta_min = 0;           // m, >= 0
  double delta_max = 0;           // m, > delta_min
  int delta_cells = 100;          // rows
  int curve_samples = 400;        // points per boundary curve (plus its kinks)
};

// Throws std::invalid_argument naming the field for an invalid spec (empty theta list,
// theta outside [0, 90 deg), bad ranges, fewer than 2 or more than 4096 cells per axis).
void ValidateZoneMapSpec(const ZoneMapSpec& spec);

// One boundary curve set for one theta_u: for each clearance sample, the delta at which the
// class changes (the thresholds of CalcEntryThresholds). Samples include the kinks (where
// the window tilt equals the entry angle; where the direct window reaches zero).
struct ZoneCurves {
  double theta_unc = 0;
  std::vector<double> clearance;  // m, increasing
  std::vector<double> direct;     // m
  std::vector<double> one_point;  // m
  std::vector<double> two_point;  // m
};

struct ZoneMap {
  ZoneMapSpec spec;
  // cells[(t * delta_cells + j) * clearance_cells + i]: layer t (theta_unc[t]), row j (delta
  // at the centre of row j), column i (clearance at the centre of column i).
  std::vector<EntryClass> cells;
  std::vector<ZoneCurves> curves;  // one per theta_unc

  double ClearanceAt(int i) const;  // m, centre of column i
  double DeltaAt(int j) const;      // m, centre of row j
  EntryClass At(int t, int j, int i) const;
  // Cells of each class in layer t, indexed by EntryClass.
  std::vector<std::int64_t> CountClasses(int t) const;
};

// Validates the spec (as ValidateZoneMapSpec), labels every cell with
// Classify(delta, CalcEntryThresholds(...)) and traces the curves.
ZoneMap CalcZoneMap(const ZoneMapSpec& spec);

// Labels the cells only, into `cells` (resized): the hot path, benchmarked in bench/.
void LabelZoneCells(const ZoneMapSpec& spec, std::vector<EntryClass>& cells);

struct ZoneMapRange {
  double clearance_max = 0;  // m; 0 = automatic
  double delta_max = 0;      // m; 0 = automatic
};

// A spec around the analysed task: clearance over [0, 3 c_r], delta over [0, 1.25 x the
// largest of the task's delta and the one-point thresholds at the widest clearance], grid
// cells per axis, and theta_u = the given list (or, when empty, 0, 0.5, 1, 2 deg and the
// task's own, sorted, without repeats).
ZoneMapSpec MakeZoneMapSpec(const EntryAnalysis& analysis, int grid, std::vector<double> theta_unc,
                            const ZoneMapRange& range = {});

}  // namespace finemotion::planner
