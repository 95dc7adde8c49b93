#include "io/format.h"

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <limits>
#include <numbers>
#include <random>
#include <stdexcept>
#include <string>

namespace finemotion::io {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

double ReadBack(const std::string& text) { return std::strtod(text.c_str(), nullptr); }

TEST(FormatNumberTest, ShortestTexts) {
  EXPECT_EQ(FormatNumber(0.1), "0.1");
  EXPECT_EQ(FormatNumber(1e-5), "1e-05");
  EXPECT_EQ(FormatNumber(12.5), "12.5");
  EXPECT_EQ(FormatNumber(3.0), "3");
  EXPECT_EQ(FormatNumber(-2.25), "-2.25");
  EXPECT_EQ(FormatNumber(1e21), "1e+21");
  EXPECT_EQ(FormatNumber(0.1 + 0.2), "0.30000000000000004");
}

TEST(FormatNumberTest, ZeroHasNoSign) {
  EXPECT_EQ(FormatNumber(0.0), "0");
  EXPECT_EQ(FormatNumber(-0.0), "0");
}

TEST(FormatNumberTest, ExtremesRoundTrip) {
  for (const double value :
       {std::numeric_limits<double>::max(), std::numeric_limits<double>::lowest(),
        std::numeric_limits<double>::min(), std::numeric_limits<double>::denorm_min(), 1.0 / 3.0,
        std::numbers::pi, -6.02214076e23}) {
    EXPECT_EQ(ReadBack(FormatNumber(value)), value) << FormatNumber(value);
  }
}

// Property: any finite double reads back bit for bit. Random bit patterns cover every
// exponent, sub-normals and both signs; the seed is fixed so a failure reproduces.
TEST(FormatNumberTest, RandomBitPatternsRoundTrip) {
  std::mt19937_64 random(20240601);
  int checked = 0;
  while (checked < 20000) {
    const double value = std::bit_cast<double>(random());
    if (!std::isfinite(value)) continue;
    const std::string text = FormatNumber(value);
    const double back = ReadBack(text);
    // -0 is printed as "0" by design, so compare values, not bits, for zero.
    if (value == 0.0) {
      EXPECT_EQ(back, 0.0);
    } else {
      ASSERT_EQ(std::bit_cast<std::uint64_t>(back), std::bit_cast<std::uint64_t>(value)) << text;
    }
    ++checked;
  }
}

TEST(FormatNumberTest, NonFiniteIsAnInternalError) {
  EXPECT_THROW(FormatNumber(kNaN), std::logic_error);
  EXPECT_THROW(FormatNumber(kInf), std::logic_error);
  EXPECT_THROW(FormatNumber(-kInf), std::logic_error);
}

TEST(FormatSignificantTest, HeaderExamples) {
  EXPECT_EQ(FormatSignificant(0.000123), "0.000123");
  EXPECT_EQ(FormatSignificant(16.7018), "16.7");
  EXPECT_EQ(FormatSignificant(2.5e-7), "2.5e-07");
}

TEST(FormatSignificantTest, RoundsToTheGivenDigits) {
  EXPECT_EQ(FormatSignificant(-1.23456), "-1.235");
  EXPECT_EQ(FormatSignificant(1.23456, 2), "1.2");
  EXPECT_EQ(FormatSignificant(1.23456, 1), "1");
  EXPECT_EQ(FormatSignificant(123456, 6), "123456");
  EXPECT_EQ(FormatSignificant(123456, 3), "123000");
  EXPECT_EQ(FormatSignificant(0.1 + 0.2), "0.3");
  EXPECT_EQ(FormatSignificant(1.0 / 3.0, 17), "0.33333333333333331");
}

// The carry of rounding decides the notation: 9.9996 shows as "10", not "10.00" or "9.9996".
TEST(FormatSignificantTest, CarryIsSeenBeforeChoosingTheLayout) {
  EXPECT_EQ(FormatSignificant(9.9996), "10");
  EXPECT_EQ(FormatSignificant(9.99996e-5), "0.0001");  // enters the fixed range
  EXPECT_EQ(FormatSignificant(999999.6), "1e+06");     // leaves it
}

TEST(FormatSignificantTest, ExponentOutsideOneTenThousandthToAMillion) {
  EXPECT_EQ(FormatSignificant(1e-4), "0.0001");
  EXPECT_EQ(FormatSignificant(9.999e-5), "9.999e-05");
  EXPECT_EQ(FormatSignificant(999900), "999900");
  EXPECT_EQ(FormatSignificant(1234567), "1.235e+06");
  EXPECT_EQ(FormatSignificant(-3e-9), "-3e-09");
  EXPECT_EQ(FormatSignificant(1e300), "1e+300");
}

TEST(FormatSignificantTest, ZeroHasNoSign) {
  EXPECT_EQ(FormatSignificant(0.0), "0");
  EXPECT_EQ(FormatSignificant(-0.0), "0");
}

TEST(FormatSignificantTest, BadInputIsAnInternalError) {
  EXPECT_THROW(FormatSignificant(kNaN), std::logic_error);
  EXPECT_THROW(FormatSignificant(kInf), std::logic_error);
  EXPECT_THROW(FormatSignificant(1.0, 0), std::logic_error);
  EXPECT_THROW(FormatSignificant(1.0, 18), std::logic_error);
}

TEST(FormatLengthTest, HeaderExamples) {
  EXPECT_EQ(FormatLength(20e-6), "20 \u00b5m");
  EXPECT_EQ(FormatLength(0.01002), "10.02 mm");
  EXPECT_EQ(FormatLength(1.5), "1.5 m");
  EXPECT_EQ(FormatLength(0.0), "0 m");
  EXPECT_EQ(FormatLength(-0.0), "0 m");
}

// The number shown lies in [1, 1000) wherever a unit allows it.
TEST(FormatLengthTest, UnitFollowsMagnitude) {
  EXPECT_EQ(FormatLength(1.0), "1 m");
  EXPECT_EQ(FormatLength(0.999), "999 mm");
  EXPECT_EQ(FormatLength(1e-3), "1 mm");
  EXPECT_EQ(FormatLength(999e-6), "999 \u00b5m");
  EXPECT_EQ(FormatLength(1e-6), "1 \u00b5m");
  EXPECT_EQ(FormatLength(3e-9), "3 nm");
  EXPECT_EQ(FormatLength(-0.002), "-2 mm");
  // Outside the units' reach the number leaves [1, 1000) rather than inventing units.
  EXPECT_EQ(FormatLength(1500), "1500 m");
  EXPECT_EQ(FormatLength(5e-12), "0.005 nm");
}

TEST(FormatLengthTest, UnitChosenAfterRounding) {
  EXPECT_EQ(FormatLength(0.99996), "1 m");     // not "1000 mm"
  EXPECT_EQ(FormatLength(999.96e-6), "1 mm");  // not "1000 µm"
  EXPECT_EQ(FormatLength(0.0123456, 2), "12 mm");
}

TEST(FormatLengthTest, NonFiniteIsAnInternalError) {
  EXPECT_THROW(FormatLength(kNaN), std::logic_error);
  EXPECT_THROW(FormatLength(-kInf), std::logic_error);
}

TEST(FormatAngleTest, DegreesThenRadians) {
  EXPECT_EQ(FormatAngle(0.2915), "16.7\u00b0 (0.2915 rad)");
  EXPECT_EQ(FormatAngle(std::numbers::pi / 2), "90\u00b0 (1.571 rad)");
  EXPECT_EQ(FormatAngle(-std::numbers::pi / 180), "-1\u00b0 (-0.01745 rad)");
  EXPECT_EQ(FormatAngle(0.0), "0\u00b0 (0 rad)");
  EXPECT_EQ(FormatAngle(1e-3, 2), "0.057\u00b0 (0.001 rad)");
}

TEST(FormatAngleTest, NonFiniteIsAnInternalError) {
  EXPECT_THROW(FormatAngle(kNaN), std::logic_error);
}

}  // namespace
}  // namespace finemotion::io
