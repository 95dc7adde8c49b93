#pragma once
// CSV output (RFC 4180): a header row, then data rows; text cells are quoted when they hold
// a comma, quote or newline; numbers use FormatNumber (shortest round trip, finite only).

#include <string>
#include <string_view>
#include <variant>
#include <vector>

namespace finemotion::io {

using CsvCell = std::variant<std::string, double, long long>;

class CsvWriter {
 public:
  explicit CsvWriter(std::vector<std::string> header);

  // Demands as many cells as header columns and finite numbers.
  void AddRow(const std::vector<CsvCell>& cells);

  // The whole file, lines ending in "\n".
  const std::string& str() const { return text_; }
  std::size_t columns() const { return columns_; }

 private:
  std::size_t columns_;
  std::string text_;
};

// Quotes one CSV field if it needs it.
std::string CsvEscape(std::string_view field);

}  // namespace finemotion::io
