#include "io/csv_writer.h"

#include <cmath>

#include "geometry/demand.h"
#include "io/format.h"

namespace finemotion::io {
namespace {

std::string FormatCell(const CsvCell& cell) {
  if (const auto* text = std::get_if<std::string>(&cell)) return CsvEscape(*text);
  if (const auto* integer = std::get_if<long long>(&cell)) return std::to_string(*integer);
  const double number = std::get<double>(cell);
  FM_DEMAND(std::isfinite(number), "non-finite number in a CSV row");
  return FormatNumber(number);
}

void AppendRow(const std::vector<std::string>& fields, std::string& text) {
  // A one-column row holding an empty field would be a blank line, which many readers skip;
  // "" keeps the row.
  if (fields.size() == 1 && fields.front().empty()) {
    text += "\"\"\n";
    return;
  }
  for (std::size_t i = 0; i < fields.size(); ++i) {
    if (i > 0) text += ',';
    text += fields[i];
  }
  text += '\n';
}

}  // namespace

CsvWriter::CsvWriter(std::vector<std::string> header) : columns_(header.size()) {
  FM_DEMAND(columns_ > 0, "a CSV file needs at least one column");
  for (std::string& name : header) name = CsvEscape(name);
  AppendRow(header, text_);
}

void CsvWriter::AddRow(const std::vector<CsvCell>& cells) {
  FM_DEMAND(cells.size() == columns_, "CSV row has a different number of cells than the header");
  std::vector<std::string> fields;
  fields.reserve(cells.size());
  for (const CsvCell& cell : cells) fields.push_back(FormatCell(cell));
  AppendRow(fields, text_);
}

std::string CsvEscape(std::string_view field) {
  // RFC 4180 section 2: fields with a comma, quote or line break are quoted, and a quote
  // inside is doubled. \r counts as a line break: readers split on CRLF too.
  if (field.find_first_of(",\"\n\r") == std::string_view::npos) return std::string(field);
  std::string quoted = "\"";
  for (const char c : field) {
    if (c == '"') quoted += '"';
    quoted += c;
  }
  quoted += '"';
  return quoted;
}

}  // namespace finemotion::io
