#pragma once
// Internal header, for .cc files only: it brings nlohmann-json, which must stay out of
// public headers. Modules serialise their own result types with these helpers.

#include <nlohmann/json.hpp>
#include <string>

namespace finemotion::io::detail {

// Keys keep insertion order, so documents read in the order they were built.
using Json = nlohmann::ordered_json;

// A JSON number; demands a finite value (no NaN ever reaches an output); −0 is written 0.
Json JsonNumber(double value);

// Pretty-printed with two-space indentation and a final newline; demands that no number in
// the document is non-finite.
std::string DumpJson(const Json& document);

}  // namespace finemotion::io::detail
