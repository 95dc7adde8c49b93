#include "io/detail/json.h"

#include <cmath>

#include "geometry/demand.h"

namespace finemotion::io::detail {
namespace {

void DemandFinite(const Json& node) {
  if (node.is_number_float()) {
    FM_DEMAND(std::isfinite(node.get<double>()), "non-finite number in a JSON document");
  } else if (node.is_structured()) {
    for (const auto& child : node) DemandFinite(child);
  }
}

}  // namespace

Json JsonNumber(double value) {
  FM_DEMAND(std::isfinite(value), "non-finite number in a JSON document");
  // −0 (e.g. the x of −ŷ) prints as "-0.0"; the same number, written as people expect it.
  return Json(value == 0 ? 0.0 : value);
}

std::string DumpJson(const Json& document) {
  DemandFinite(document);
  return document.dump(2) + "\n";
}

}  // namespace finemotion::io::detail
