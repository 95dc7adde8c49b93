// Part descriptions: names round-trip, shapes pair with their holes and dimensions, and
// FM_DEMAND reports a broken invariant as an internal error naming where it broke.

#include "geometry/parts.h"

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

#include "geometry/demand.h"

namespace finemotion::geometry {
namespace {

TEST(Parts, NamesRoundTrip) {
  for (PegShape s : {PegShape::kRectangle, PegShape::kCylinder, PegShape::kBox}) {
    EXPECT_EQ(ParsePegShape(ToString(s)), s);
  }
  for (HoleShape s : {HoleShape::kSlot, HoleShape::kRound, HoleShape::kSquare}) {
    EXPECT_EQ(ParseHoleShape(ToString(s)), s);
  }
  EXPECT_FALSE(ParsePegShape("Rectangle").has_value());  // names are case-sensitive
  EXPECT_FALSE(ParseHoleShape("").has_value());
  EXPECT_FALSE(ParsePegShape("slot").has_value());  // a hole shape is no peg shape
}

TEST(Parts, EachPegGoesIntoAHoleOfItsOwnDimension) {
  EXPECT_EQ(MatchingHole(PegShape::kRectangle), HoleShape::kSlot);
  EXPECT_EQ(MatchingHole(PegShape::kCylinder), HoleShape::kRound);
  EXPECT_EQ(MatchingHole(PegShape::kBox), HoleShape::kSquare);
  for (PegShape s : {PegShape::kRectangle, PegShape::kCylinder, PegShape::kBox}) {
    EXPECT_EQ(DimensionOf(s), DimensionOf(MatchingHole(s)));
  }
  EXPECT_EQ(DimensionOf(PegShape::kRectangle), 2);
  EXPECT_EQ(DimensionOf(HoleShape::kRound), 3);
}

TEST(Demand, ThrowsALogicErrorNamingTheCheckAndItsPlace) {
  try {
    FM_DEMAND(1 + 1 == 3, "arithmetic is broken");
    FAIL() << "FM_DEMAND did not throw";
  } catch (const std::invalid_argument&) {
    FAIL() << "an invariant is not bad input: it must not look like one";
  } catch (const std::logic_error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("1 + 1 == 3"), std::string::npos) << what;
    EXPECT_NE(what.find("arithmetic is broken"), std::string::npos) << what;
    EXPECT_NE(what.find("parts_test.cc"), std::string::npos) << what;
  }
  EXPECT_NO_THROW(FM_DEMAND(true, "never"));
}

}  // namespace
}  // namespace finemotion::geometry
