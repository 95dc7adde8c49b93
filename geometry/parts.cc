#include "geometry/parts.h"

#include "geometry/demand.h"

namespace finemotion::geometry {

int DimensionOf(PegShape shape) { return shape == PegShape::kRectangle ? 2 : 3; }
int DimensionOf(HoleShape shape) { return shape == HoleShape::kSlot ? 2 : 3; }

HoleShape MatchingHole(PegShape shape) {
  switch (shape) {
    case PegShape::kRectangle: return HoleShape::kSlot;
    case PegShape::kCylinder: return HoleShape::kRound;
    case PegShape::kBox: return HoleShape::kSquare;
  }
  FM_DEMAND(false, "unknown PegShape");
}

std::string_view ToString(PegShape shape) {
  switch (shape) {
    case PegShape::kRectangle: return "rectangle";
    case PegShape::kCylinder: return "cylinder";
    case PegShape::kBox: return "box";
  }
  FM_DEMAND(false, "unknown PegShape");
}

std::string_view ToString(HoleShape shape) {
  switch (shape) {
    case HoleShape::kSlot: return "slot";
    case HoleShape::kRound: return "round";
    case HoleShape::kSquare: return "square";
  }
  FM_DEMAND(false, "unknown HoleShape");
}

std::optional<PegShape> ParsePegShape(std::string_view name) {
  for (PegShape s : {PegShape::kRectangle, PegShape::kCylinder, PegShape::kBox}) {
    if (name == ToString(s)) return s;
  }
  return std::nullopt;
}

std::optional<HoleShape> ParseHoleShape(std::string_view name) {
  for (HoleShape s : {HoleShape::kSlot, HoleShape::kRound, HoleShape::kSquare}) {
    if (name == ToString(s)) return s;
  }
  return std::nullopt;
}

}  // namespace finemotion::geometry
