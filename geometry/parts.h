#pragma once
// Parametric parts of a fine-motion task, in SI units (m, kg, rad).
//
// Frames (docs/notation.md): the hole frame H has its origin at the centre of the mouth,
// its axis (y in 2D, z in 3D) pointing out of the hole; the peg frame P has its origin at
// the centre of the peg's bottom face, its axis along the peg away from the tip.

#include <optional>
#include <string_view>

namespace finemotion::geometry {

// The part the robot holds. Planar tasks use kRectangle; spatial ones kCylinder or kBox.
enum class PegShape { kRectangle, kCylinder, kBox };
// The part with the hole. kSlot (2D) takes kRectangle, kRound kCylinder, kSquare kBox.
enum class HoleShape { kSlot, kRound, kSquare };

struct Peg {
  PegShape shape = PegShape::kRectangle;
  double radius = 0;  // m; half-width for kRectangle and kBox
  double length = 0;  // m, along the peg axis
  double mass = 0;    // kg
};

struct Hole {
  HoleShape shape = HoleShape::kSlot;
  double radius = 0;         // m; half-width for kSlot and kSquare (the bore, below the chamfer)
  double depth = 0;          // m, from the mouth to the bottom
  double chamfer = 0;        // m, horizontal width of the chamfer at the mouth; 0 = sharp edge
  double chamfer_angle = 0;  // rad, chamfer face measured from the top surface, in (0, pi/2)
};

// The part a stacking task puts the peg's bottom face onto: a slab whose top face is a
// segment of half-width `radius` (2D) or a disc of radius `radius` (3D).
struct Plate {
  double radius = 0;  // m
  double depth = 0;   // m, thickness
};

// 2 for the planar shapes, 3 for the spatial ones.
int DimensionOf(PegShape shape);
int DimensionOf(HoleShape shape);
// The hole shape a peg shape goes into (rectangle -> slot, cylinder -> round, box -> square).
HoleShape MatchingHole(PegShape shape);

// Names as written in task files ("rectangle", "slot", ...).
std::string_view ToString(PegShape shape);
std::string_view ToString(HoleShape shape);
std::optional<PegShape> ParsePegShape(std::string_view name);
std::optional<HoleShape> ParseHoleShape(std::string_view name);

}  // namespace finemotion::geometry
