#pragma once
// Number formatting shared by every output (JSON, CSV, SVG, text). No output ever shows NaN
// or infinity: each formatter demands a finite value (FM_DEMAND), so a non-finite number is
// caught as an internal error before it is written.

#include <string>

namespace finemotion::io {

// Shortest text that reads back to the same double ("0.1", "1e-05", "12.5"); for CSV and
// machine-readable files. Demands a finite value.
std::string FormatNumber(double value);

// `value` rounded to `significant` significant digits, without exponent for magnitudes in
// [1e-4, 1e6) and trailing zeros dropped ("0.000123", "16.7", "2.5e-07"); for people.
std::string FormatSignificant(double value, int significant = 4);

// A length for people in the unit that suits its size: "20 µm", "10.02 mm", "1.5 m", "0 m".
std::string FormatLength(double meters, int significant = 4);

// An angle for people: "16.7° (0.2915 rad)".
std::string FormatAngle(double radians, int significant = 4);

}  // namespace finemotion::io
