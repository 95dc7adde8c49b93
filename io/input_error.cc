#include "io/input_error.h"

#include <cstdio>
#include <string_view>
#include <utility>

namespace finemotion::io {
namespace {

// The CLI prints what() as one line, and scripts read it line by line, so control
// characters from echoed user text (a YAML block scalar, a quoted "\n") are escaped.
std::string OneLine(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (char c : text) {
    const auto byte = static_cast<unsigned char>(c);
    if (c == '\n') {
      out += "\\n";
    } else if (c == '\r') {
      out += "\\r";
    } else if (c == '\t') {
      out += "\\t";
    } else if (byte < 0x20 || byte == 0x7f) {
      char escaped[8];
      std::snprintf(escaped, sizeof escaped, "\\x%02x", byte);
      out += escaped;
    } else {
      out += c;  // UTF-8 bytes >= 0x80 pass through: "µm" stays readable
    }
  }
  return out;
}

// "FILE:LINE: FIELD: MESSAGE", leaving out the parts that are not known.
std::string Format(const InputLocation& where, const std::string& message) {
  std::string line;
  if (!where.file.empty()) {
    line += where.file;
    // Appended piecewise: g++ 12 gives a false -Wrestrict on `":" + std::to_string(...)`.
    if (where.line > 0) line.append(":").append(std::to_string(where.line));
  } else if (where.line > 0) {
    line.append("line ").append(std::to_string(where.line));
  }
  if (!where.field.empty()) {
    if (!line.empty()) line += ": ";
    line += where.field;
  }
  if (!message.empty()) {
    if (!line.empty()) line += ": ";
    line += message;
  }
  return OneLine(line);
}

}  // namespace

InputError::InputError(InputLocation where, const std::string& message)
    : std::invalid_argument(Format(where, message)), where_(std::move(where)), message_(message) {}

}  // namespace finemotion::io
