#include "cli/campaign_options.h"

#include <stdexcept>

#include "cli/option_field.h"
#include "io/input_error.h"
#include "io/units.h"

namespace finemotion::cli {
namespace {

// Far beyond any machine's cores: a typo rather than a plan.
constexpr int kMaxThreads = 1024;

}  // namespace

void CheckThreadsOption(int threads) {
  if (threads < 0 || threads > kMaxThreads) {
    throw io::InputError(OptionField("--threads"), std::to_string(threads) +
                                                       " must be between 0 (every core) and " +
                                                       std::to_string(kMaxThreads));
  }
}

verify::ModelError ParseModelErrorOptions(double mass_error, const std::string& com_error) {
  verify::ModelError model_error;
  model_error.mass = mass_error;
  try {
    model_error.com = io::ParseQuantity(com_error, io::Quantity::kLength);
  } catch (const std::invalid_argument& e) {
    throw io::InputError(OptionField("--com-error"), "'" + com_error + "': " + e.what());
  }
  std::string why;
  if (!model_error.IsValid(&why)) {
    throw io::InputError(OptionField("--mass-error, --com-error"), why);
  }
  return model_error;
}

}  // namespace finemotion::cli
