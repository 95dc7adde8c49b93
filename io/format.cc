#include "io/format.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <numbers>
#include <string_view>
#include <system_error>

#include "geometry/demand.h"

namespace finemotion::io {
namespace {

// Enough for any double in scientific notation with up to 17 significant digits, and for
// fixed notation of the magnitudes FormatSignificant writes without exponent (< 1e6).
constexpr int kBufferSize = 64;

// More digits than a double holds only print binary noise.
constexpr int kMaxSignificant = 17;

// Strips trailing zeros of the fraction and a then-bare decimal point: "16.700" -> "16.7",
// "10.00" -> "10". Leaves text without a point (or an exponent part) alone.
std::string StripFractionZeros(std::string_view digits) {
  std::string text(digits);
  if (text.find('.') == std::string::npos) return text;
  const std::size_t last = text.find_last_not_of('0');
  text.erase(last + 1);
  if (text.back() == '.') text.pop_back();
  return text;
}

// `value` in scientific notation with `significant` digits, e.g. "1.670e+01". This is the
// one rounding step; its exponent decides the layout, so a carry (9.9996 -> 1.000e+01) is
// seen before choosing between fixed and exponent notation.
std::string Scientific(double value, int significant) {
  char buffer[kBufferSize];
  const auto result = std::to_chars(buffer, buffer + kBufferSize, value,
                                    std::chars_format::scientific, significant - 1);
  FM_DEMAND(result.ec == std::errc(), "to_chars buffer too small");
  return std::string(buffer, result.ptr);
}

// Reads back text from Scientific. from_chars, not strtod: strtod follows the C locale, and a
// program that sets a comma decimal point would misread "1.5e-03".
double ParseScientific(const std::string& scientific) {
  double value = 0;
  const auto result =
      std::from_chars(scientific.data(), scientific.data() + scientific.size(), value);
  FM_DEMAND(result.ec == std::errc(), "cannot read back a formatted number");
  return value;
}

int ExponentOf(const std::string& scientific) {
  const std::size_t e = scientific.find('e');
  FM_DEMAND(e != std::string::npos, "scientific text without exponent");
  int exponent = 0;
  // from_chars does not accept the '+' that to_chars writes.
  const char* first = scientific.data() + e + 1;
  if (*first == '+') ++first;
  const auto result = std::from_chars(first, scientific.data() + scientific.size(), exponent);
  FM_DEMAND(result.ec == std::errc(), "cannot read the exponent of a formatted number");
  return exponent;
}

void DemandSignificant(int significant) {
  FM_DEMAND(significant >= 1 && significant <= kMaxSignificant,
            "significant digits must be in [1, 17]");
}

}  // namespace

std::string FormatNumber(double value) {
  FM_DEMAND(std::isfinite(value), "cannot format a non-finite number");
  // -0 reads back as 0 everywhere that matters and looks like a bug in a table.
  if (value == 0.0) return "0";
  char buffer[kBufferSize];
  const auto result = std::to_chars(buffer, buffer + kBufferSize, value);
  FM_DEMAND(result.ec == std::errc(), "to_chars buffer too small");
  return std::string(buffer, result.ptr);
}

std::string FormatSignificant(double value, int significant) {
  FM_DEMAND(std::isfinite(value), "cannot format a non-finite number");
  DemandSignificant(significant);
  if (value == 0.0) return "0";  // also -0

  const std::string scientific = Scientific(value, significant);
  const int exponent = ExponentOf(scientific);
  // Fixed notation for [1e-4, 1e6): people read 0.000123 and 123456 more easily than
  // exponents, and within that range the text stays short.
  if (exponent >= -4 && exponent < 6) {
    // Print the rounded value, not `value`: fixed notation cannot round left of the point
    // (123456 to 3 digits must read 123000). Printing the double nearest the rounded decimal
    // at that decimal's precision gives back exactly its digits.
    const double rounded = ParseScientific(scientific);
    const int decimals = std::max(0, significant - 1 - exponent);
    char buffer[kBufferSize];
    const auto result =
        std::to_chars(buffer, buffer + kBufferSize, rounded, std::chars_format::fixed, decimals);
    FM_DEMAND(result.ec == std::errc(), "to_chars buffer too small");
    return StripFractionZeros(std::string_view(buffer, result.ptr - buffer));
  }
  const std::size_t e = scientific.find('e');
  return StripFractionZeros(std::string_view(scientific).substr(0, e)) + scientific.substr(e);
}

std::string FormatLength(double meters, int significant) {
  FM_DEMAND(std::isfinite(meters), "cannot format a non-finite length");
  DemandSignificant(significant);
  if (meters == 0.0) return "0 m";

  // Choose the unit from the value as it will be shown, so 0.99996 m with 4 digits reads
  // "1 m" rather than "1000 mm".
  const double shown = ParseScientific(Scientific(meters, significant));
  const double magnitude = std::abs(shown);
  struct Unit {
    double per_meter;
    const char* symbol;
  };
  // Anything smaller than 1 nm is still shown in nm ("0.005 nm"): below that the number is
  // numerical noise in this domain, and a fifth unit would not help anyone read it.
  const Unit unit = magnitude >= 1.0    ? Unit{1.0, " m"}
                    : magnitude >= 1e-3 ? Unit{1e3, " mm"}
                    : magnitude >= 1e-6 ? Unit{1e6, " \u00b5m"}
                                        : Unit{1e9, " nm"};
  // Round the scaled original rather than `shown` so the value is rounded once; the
  // product differs from the exact scaled value by an ulp, which changes no shown digit
  // except at an exact tie.
  return FormatSignificant(meters * unit.per_meter, significant) + unit.symbol;
}

std::string FormatAngle(double radians, int significant) {
  FM_DEMAND(std::isfinite(radians), "cannot format a non-finite angle");
  const double degrees = radians * (180.0 / std::numbers::pi);
  return FormatSignificant(degrees, significant) + "\u00b0 (" +
         FormatSignificant(radians, significant) + " rad)";
}

}  // namespace finemotion::io
