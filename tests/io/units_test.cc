#include "io/units.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace finemotion::io {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;

// A conversion is one product value * factor: the factor is rounded once, the product once,
// so the result is within 2 ulp (relative 2 * 2^-52 ~ 4.4e-16) of the exact SI value; 1e-15
// leaves room for the rounding of the expected literals below.
constexpr double kConversionRelTol = 1e-15;

struct Conversion {
  std::string_view text;
  Quantity quantity;
  double si;  // written out from the unit's definition, not computed the way units.cc does
};

// 1 deg = pi/180 rad = 0.017453292519943295...; 1 um = 1e-6 m; 1 g = 1e-3 kg.
// One entry a line, read as a table.
// clang-format off
constexpr Conversion kConversions[] = {
    {"2 m", Quantity::kLength, 2.0},
    {"3 cm", Quantity::kLength, 0.03},
    {"5 mm", Quantity::kLength, 0.005},
    {"7 um", Quantity::kLength, 7e-6},
    {"7 \u00B5m", Quantity::kLength, 7e-6},  // MICRO SIGN
    {"7 \u03BCm", Quantity::kLength, 7e-6},  // GREEK SMALL LETTER MU
    {"1.5 rad", Quantity::kAngle, 1.5},
    {"250 mrad", Quantity::kAngle, 0.25},
    {"1 deg", Quantity::kAngle, 0.017453292519943295},
    {"90 deg", Quantity::kAngle, 1.5707963267948966},
    {"180 \u00B0", Quantity::kAngle, 3.141592653589793},
    {"1.5\u00B0", Quantity::kAngle, 0.026179938779914945},  // no space before the sign
    {"2 kg", Quantity::kMass, 2.0},
    {"250 g", Quantity::kMass, 0.25},
    {"20 N", Quantity::kForce, 20.0},
    {"0.5 N m", Quantity::kMoment, 0.5},
    {"0.5 N\u00B7m", Quantity::kMoment, 0.5},  // MIDDLE DOT
    {"0.5 Nm", Quantity::kMoment, 0.5},
    {"0.5 N*m", Quantity::kMoment, 0.5},
    {"2 s", Quantity::kTime, 2.0},
    {"5 ms", Quantity::kTime, 0.005},
    {"500 Hz", Quantity::kFrequency, 500.0},
    {"2 kHz", Quantity::kFrequency, 2000.0},
    {"40 1/s", Quantity::kFrequency, 40.0},
    {"40 1/s^2", Quantity::kFrequencySquared, 40.0},
    {"40 1/s\u00B2", Quantity::kFrequencySquared, 40.0},  // SUPERSCRIPT TWO
    {"1e3kHz", Quantity::kFrequency, 1e6},
    {"0.3", Quantity::kDimensionless, 0.3},
};
// clang-format on

TEST(ParseQuantityTest, EveryUnitConvertsToSi) {
  for (const Conversion& c : kConversions) {
    SCOPED_TRACE(std::string(c.text));
    EXPECT_NEAR(ParseQuantity(c.text, c.quantity), c.si, kConversionRelTol * std::abs(c.si));
  }
}

TEST(ParseQuantityTest, PlainNumbersAreSi) {
  EXPECT_EQ(ParseQuantity("0.01", Quantity::kLength), 0.01);
  EXPECT_EQ(ParseQuantity("0.5", Quantity::kAngle), 0.5);
  EXPECT_EQ(ParseQuantity("1e-3", Quantity::kMass), 1e-3);
  EXPECT_EQ(ParseQuantity("12", Quantity::kForce), 12.0);
  EXPECT_EQ(ParseQuantity(".5", Quantity::kTime), 0.5);
}

TEST(ParseQuantityTest, BlanksAreOptionalAndFree) {
  const double expected = ParseQuantity("10 mm", Quantity::kLength);
  EXPECT_EQ(ParseQuantity("10mm", Quantity::kLength), expected);
  EXPECT_EQ(ParseQuantity("10   mm", Quantity::kLength), expected);
  EXPECT_EQ(ParseQuantity("10\tmm", Quantity::kLength), expected);
  EXPECT_EQ(ParseQuantity("  10 mm  ", Quantity::kLength), expected);
  EXPECT_EQ(ParseQuantity("1.5 N  m", Quantity::kMoment), 1.5);
  EXPECT_EQ(ParseQuantity("1.5deg", Quantity::kAngle), ParseQuantity("1.5 deg", Quantity::kAngle));
}

TEST(ParseQuantityTest, SignsAndExponents) {
  EXPECT_EQ(ParseQuantity("+5 mm", Quantity::kLength), ParseQuantity("5 mm", Quantity::kLength));
  EXPECT_EQ(ParseQuantity("+.5", Quantity::kLength), 0.5);
  // Negative values are numbers; which fields allow them is the loader's business.
  EXPECT_EQ(ParseQuantity("-2 m", Quantity::kLength), -2.0);
  EXPECT_EQ(ParseQuantity("1e3 mm", Quantity::kLength), 1.0);
  EXPECT_EQ(ParseQuantity("2.5E-3m", Quantity::kLength), 2.5e-3);
}

TEST(ParseQuantityTest, NegativeZeroBecomesZero) {
  EXPECT_FALSE(std::signbit(ParseQuantity("-0", Quantity::kLength)));
  EXPECT_FALSE(std::signbit(ParseQuantity("-0 mm", Quantity::kLength)));
}

// The message ParseQuantity throws for `text`, or "" (and a test failure) if it accepts it.
std::string RejectionOf(std::string_view text, Quantity quantity) {
  try {
    const double value = ParseQuantity(text, quantity);
    ADD_FAILURE() << "accepted '" << text << "' as " << value;
  } catch (const std::invalid_argument& error) {
    return error.what();
  }
  return "";
}

TEST(ParseQuantityTest, RejectsMalformedNumbers) {
  for (std::string_view text : {"abc", "mm", "ten mm", "--1", "+-1", "- 1", "+", ". mm", "x10"}) {
    SCOPED_TRACE(std::string(text));
    EXPECT_THAT(RejectionOf(text, Quantity::kLength), HasSubstr("not a number; expects a length"));
  }
}

TEST(ParseQuantityTest, RejectsEmptyText) {
  EXPECT_THAT(RejectionOf("", Quantity::kLength), HasSubstr("empty value"));
  EXPECT_THAT(RejectionOf("   ", Quantity::kAngle), HasSubstr("empty value; expects an"));
}

TEST(ParseQuantityTest, RejectsUnknownUnits) {
  EXPECT_EQ(RejectionOf("10 furlong", Quantity::kLength),
            "unknown unit 'furlong'; expects a length (m, cm, mm, um, \u00B5m, \u03BCm)");
  // Units are case-sensitive: "MM" would be megametres in SI spelling, not millimetres.
  EXPECT_THAT(RejectionOf("10 MM", Quantity::kLength), HasSubstr("unknown unit 'MM'"));
  EXPECT_THAT(RejectionOf("1.2.3 mm", Quantity::kLength), HasSubstr("unknown unit '.3 mm'"));
  EXPECT_THAT(RejectionOf("1e mm", Quantity::kLength), HasSubstr("unknown unit 'e mm'"));
  EXPECT_THAT(RejectionOf("5 degrees", Quantity::kAngle),
              HasSubstr("expects an angle (rad, mrad, deg, \u00B0)"));
  EXPECT_THAT(RejectionOf("0.5 N m m", Quantity::kMoment), HasSubstr("unknown unit 'N m m'"));
}

TEST(ParseQuantityTest, RejectsUnitsOfAnotherQuantity) {
  EXPECT_EQ(RejectionOf("20 N", Quantity::kLength),
            "expects a length (m, cm, mm, um, \u00B5m, \u03BCm), got unit 'N' (a force)");
  EXPECT_EQ(RejectionOf("5 mm", Quantity::kAngle),
            "expects an angle (rad, mrad, deg, \u00B0), got unit 'mm' (a length)");
  EXPECT_THAT(RejectionOf("1 s", Quantity::kMass), HasSubstr("got unit 's' (a time)"));
  EXPECT_THAT(RejectionOf("1 kg", Quantity::kForce), HasSubstr("got unit 'kg' (a mass)"));
  EXPECT_THAT(RejectionOf("1 N", Quantity::kMoment), HasSubstr("got unit 'N' (a force)"));
  EXPECT_THAT(RejectionOf("1 m", Quantity::kTime), HasSubstr("got unit 'm' (a length)"));
  EXPECT_EQ(RejectionOf("1 s", Quantity::kFrequency),
            "expects a frequency (Hz, kHz, 1/s), got unit 's' (a time)");
  EXPECT_EQ(RejectionOf("400 1/s", Quantity::kFrequencySquared),
            "expects a squared frequency (1/s^2, 1/s\u00B2), got unit '1/s' (a frequency)");
  EXPECT_THAT(RejectionOf("40 1/s^2", Quantity::kFrequency),
              HasSubstr("got unit '1/s^2' (a squared frequency)"));
  // Units are case-sensitive: "khz" and "HZ" are no frequencies.
  EXPECT_THAT(RejectionOf("1 khz", Quantity::kFrequency), HasSubstr("unknown unit 'khz'"));
  EXPECT_THAT(RejectionOf("1 HZ", Quantity::kFrequency), HasSubstr("unknown unit 'HZ'"));
  EXPECT_EQ(RejectionOf("0.3 mm", Quantity::kDimensionless),
            "expects a plain number (no unit), got unit 'mm' (a length)");
}

TEST(ParseQuantityTest, RejectsNonFiniteValues) {
  for (std::string_view text : {"inf", "-inf", "infinity", "nan", "inf mm", ".inf", "-.inf", ".Inf",
                                ".INF", "+.inf", ".nan", ".NaN", ".NAN", ".inf mm"}) {
    SCOPED_TRACE(std::string(text));
    EXPECT_THAT(RejectionOf(text, Quantity::kLength), HasSubstr("not a finite number"));
  }
  for (std::string_view text : {"1e400", "1e400 mm", "-1e400", "1e-400"}) {
    SCOPED_TRACE(std::string(text));
    EXPECT_THAT(RejectionOf(text, Quantity::kLength), HasSubstr("out of the range of a double"));
  }
}

TEST(ParseQuantityTest, MessagesLeaveTheValueToTheCaller) {
  // Callers print "'TEXT': MESSAGE"; a message repeating the text would print it twice.
  EXPECT_THAT(RejectionOf("17 N", Quantity::kLength), Not(HasSubstr("17")));
  EXPECT_THAT(RejectionOf("17 furlong", Quantity::kLength), Not(HasSubstr("17")));
}

TEST(QuantityTest, NamesAndSiUnits) {
  EXPECT_EQ(ToString(Quantity::kLength), "length");
  EXPECT_EQ(ToString(Quantity::kAngle), "angle");
  EXPECT_EQ(ToString(Quantity::kMass), "mass");
  EXPECT_EQ(ToString(Quantity::kForce), "force");
  EXPECT_EQ(ToString(Quantity::kMoment), "moment");
  EXPECT_EQ(ToString(Quantity::kTime), "time");
  EXPECT_EQ(ToString(Quantity::kFrequency), "frequency");
  EXPECT_EQ(ToString(Quantity::kFrequencySquared), "squared frequency");
  EXPECT_EQ(ToString(Quantity::kDimensionless), "dimensionless number");
  EXPECT_EQ(SiUnit(Quantity::kLength), "m");
  EXPECT_EQ(SiUnit(Quantity::kAngle), "rad");
  EXPECT_EQ(SiUnit(Quantity::kMass), "kg");
  EXPECT_EQ(SiUnit(Quantity::kForce), "N");
  EXPECT_EQ(SiUnit(Quantity::kMoment), "N m");
  EXPECT_EQ(SiUnit(Quantity::kTime), "s");
  EXPECT_EQ(SiUnit(Quantity::kFrequency), "1/s");
  EXPECT_EQ(SiUnit(Quantity::kFrequencySquared), "1/s^2");
  EXPECT_EQ(SiUnit(Quantity::kDimensionless), "");
}

TEST(QuantityTest, SiUnitParsesAsOne) {
  for (Quantity q :
       {Quantity::kLength, Quantity::kAngle, Quantity::kMass, Quantity::kForce, Quantity::kMoment,
        Quantity::kTime, Quantity::kFrequency, Quantity::kFrequencySquared}) {
    SCOPED_TRACE(std::string(ToString(q)));
    EXPECT_EQ(ParseQuantity("1 " + std::string(SiUnit(q)), q), 1.0);
  }
}

TEST(QuantityTest, UnitSymbolsAreTheUnitsParseQuantityTakes) {
  using V = std::vector<std::string_view>;
  EXPECT_EQ(UnitSymbols(Quantity::kFrequency), (V{"Hz", "kHz", "1/s"}));
  EXPECT_EQ(UnitSymbols(Quantity::kFrequencySquared), (V{"1/s^2", "1/s\u00B2"}));
  EXPECT_TRUE(UnitSymbols(Quantity::kDimensionless).empty());
  for (Quantity q :
       {Quantity::kLength, Quantity::kAngle, Quantity::kMass, Quantity::kForce, Quantity::kMoment,
        Quantity::kTime, Quantity::kFrequency, Quantity::kFrequencySquared}) {
    SCOPED_TRACE(std::string(ToString(q)));
    ASSERT_FALSE(UnitSymbols(q).empty());
    for (std::string_view symbol : UnitSymbols(q)) {
      SCOPED_TRACE(std::string(symbol));
      EXPECT_GT(ParseQuantity("1 " + std::string(symbol), q), 0.0);
    }
  }
}

TEST(SplitQuantityListTest, UnitsAttachToTheirNumbers) {
  using V = std::vector<std::string>;
  EXPECT_EQ(SplitQuantityList("0.1 mm -5 mm 1 deg"), (V{"0.1 mm", "-5 mm", "1 deg"}));
  EXPECT_EQ(SplitQuantityList("1e-4, -5e-3,0.017"), (V{"1e-4", "-5e-3", "0.017"}));
  EXPECT_EQ(SplitQuantityList("0.1mm,-5mm,1deg"), (V{"0.1mm", "-5mm", "1deg"}));
  EXPECT_EQ(SplitQuantityList("  .5 N m "), (V{".5 N m"}));
  EXPECT_TRUE(SplitQuantityList("").empty());
  EXPECT_THROW(SplitQuantityList("mm 5"), std::invalid_argument);
  // Non-finite values are numbers here, for ParseQuantity to reject as such.
  EXPECT_EQ(SplitQuantityList("nan 0 Inf"), (V{"nan", "0", "Inf"}));
  // 1/s starts with a digit but is a unit.
  EXPECT_EQ(SplitQuantityList("40 1/s, 400 1/s^2 1"), (V{"40 1/s", "400 1/s^2", "1"}));
  // The items parse as the quantities they are.
  const V items = SplitQuantityList("20 um, 0.5 deg");
  EXPECT_DOUBLE_EQ(ParseQuantity(items[0], Quantity::kLength), 20e-6);
  EXPECT_DOUBLE_EQ(ParseQuantity(items[1], Quantity::kAngle), 0.5 * std::numbers::pi / 180);
}

}  // namespace
}  // namespace finemotion::io
