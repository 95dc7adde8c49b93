#pragma once
// Quantities with units, as users write them: plain numbers are SI, strings carry a unit
// ("9.98 mm", "1.5 deg", "20 N", "0.5 N m"). Only the I/O layer knows non-SI units.

#include <string>
#include <string_view>

namespace finemotion::io {

enum class Quantity { kLength, kAngle, kMass, kForce, kMoment, kTime, kDimensionless };

// "length", "angle", ... for messages.
std::string_view ToString(Quantity quantity);
// The SI unit symbol: "m", "rad", "kg", "N", "N m", "s", "" (dimensionless).
std::string_view SiUnit(Quantity quantity);

// Parses `text` as a number with an optional unit of the given quantity and returns it in SI.
// Accepted units: length m, cm, mm, um, µm; angle rad, mrad, deg, °; mass kg, g; force N;
// moment "N m", N·m, N*m, Nm; time s, ms. A number with no unit is SI.
// Throws std::invalid_argument with a message naming the problem (malformed number, unknown
// unit, unit of the wrong quantity, non-finite value), without file context: the caller adds
// that.
double ParseQuantity(std::string_view text, Quantity quantity);

}  // namespace finemotion::io
