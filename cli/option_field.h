#pragma once
// Where a command-line value came from, for io::InputError: an option (or a name such as
// "task"), with no file and no line. Shared by the commands so that their messages read alike.

#include <string_view>

#include "io/input_error.h"

namespace finemotion::cli {

inline io::InputLocation OptionField(std::string_view option) {
  io::InputLocation where;
  where.field = option;
  return where;
}

}  // namespace finemotion::cli
