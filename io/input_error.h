#pragma once
// The one exception type for bad user input (task files, plan files, command-line values).
// Its what() is the single line the CLI prints: "FILE:LINE: FIELD: VALUE: RULE" with the
// parts that are known (a command-line value has no file or line).

#include <stdexcept>
#include <string>

namespace finemotion::io {

struct InputLocation {
  std::string file;   // path as given by the user; empty when not from a file
  int line = 0;       // 1-based; 0 when unknown
  std::string field;  // dotted path, e.g. "hole.radius"; empty when not a field
};

class InputError : public std::invalid_argument {
 public:
  // `message` states the value and the rule it breaks, e.g.
  // "9.9 mm must exceed peg.radius (10 mm)".
  InputError(InputLocation where, const std::string& message);

  const InputLocation& where() const { return where_; }
  const std::string& message() const { return message_; }

 private:
  InputLocation where_;
  std::string message_;
};

}  // namespace finemotion::io
