#pragma once
// The command-line options a verify campaign and a measured zone map (verify --zone-map)
// share, checked alike: the thread count and the controller's model error.

#include <string>

#include "verify/world_sampler.h"

namespace finemotion::cli {

// Throws io::InputError naming --threads unless 0 (every core) <= threads <= 1024.
void CheckThreadsOption(int threads);

// --mass-error (a fraction) and --com-error (a length with its unit). Throws io::InputError
// naming the option for a bad unit, or both for an invalid model error.
verify::ModelError ParseModelErrorOptions(double mass_error, const std::string& com_error);

}  // namespace finemotion::cli
