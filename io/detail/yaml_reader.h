#pragma once
// Internal header, for .cc files only: it brings yaml-cpp, which must stay out of public
// headers. A small reader for validated YAML input (task files today; any later YAML input
// the same way): every value knows the file, line and dotted field it came from, so each
// rule a parse function checks turns into an InputError "FILE:LINE: FIELD: MESSAGE" with
// one call.
//
// A parse function for a section reads like its documentation:
//
//   constexpr std::array<std::string_view, 3> kHoleKeys = {"shape", "radius", "depth"};
//   MapReader map = root.RequiredMap("hole", kHoleKeys);  // rejects unknown keys first
//
//   Hole ParseHole(MapReader& map) {
//     Hole hole;
//     hole.radius = map.RequiredQuantity("radius", Quantity::kLength);
//     if (hole.radius <= 0) map.Fail("radius", map.Text("radius") + " must be positive");
//     ...
//     map.Finish();  // anything present but not read is rejected
//     return hole;
//   }

#include <yaml-cpp/yaml.h>

#include <cstddef>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "io/input_error.h"
#include "io/units.h"

namespace finemotion::io::detail {

// Parses `text` as exactly one YAML document. Throws InputError (file `file`, no field) for a
// syntax error (with the line yaml-cpp reports), for an empty document (nothing but
// comments) and for more than one document.
YAML::Node LoadYamlDocument(std::string_view text, const std::string& file);

// Edit distance between two names: insertions, deletions, substitutions and swaps of two
// adjacent characters each cost 1 (optimal string alignment), so "raduis" is 1 from
// "radius". Bytes are compared; that suffices for the ASCII names of keys and options.
std::size_t EditDistance(std::string_view a, std::string_view b);

// The candidate nearest to `name` if it is close enough to be a plausible misspelling
// (distance at most a third of the candidate's length, and at least 1 allowed); nullopt
// otherwise, and also on a tie between two candidates, where a guess would mislead.
std::optional<std::string_view> SuggestNearest(std::string_view name,
                                               std::span<const std::string> candidates);

class MapReader;

// One value of the input and where it came from. A map field's location is the line of its
// key (a block value may start on a later line, a missing value has no line of its own); a
// sequence element's is its own line.
class ValueReader {
 public:
  ValueReader(YAML::Node node, InputLocation where);

  const InputLocation& where() const { return where_; }
  const YAML::Node& node() const { return node_; }
  bool IsSequence() const { return node_.IsSequence(); }

  // The value as the user wrote it, for messages: the scalar text (cut after 60 bytes), or
  // "a map", "a sequence", "no value".
  std::string Text() const;

  // A number with an optional unit of `quantity`, in SI; see ParseQuantity.
  double AsQuantity(Quantity quantity) const;
  // A whole number written as such ("2", not "2.0").
  int AsInt() const;
  // One of `options` exactly; returns the matching element of `options`. A near miss gets a
  // "did you mean".
  std::string_view AsChoice(std::span<const std::string_view> options) const;
  // The elements of a sequence, with fields "path[0]", "path[1]", ...
  std::vector<ValueReader> AsSequence() const;
  // A map whose keys are all in `keys` (see MapReader::ExpectKeys). Key lists are spans so
  // that each section names its keys once, in a constant at the top of its parser.
  MapReader AsMap(std::span<const std::string_view> keys) const;

  // What the value is, for "expects X, got Y": "a map", "a sequence", "no value", or the
  // scalar in quotes ("'20 N'").
  std::string Describe() const;

  // Throws InputError at this value's location.
  [[noreturn]] void Fail(const std::string& message) const;

 private:
  YAML::Node node_;
  InputLocation where_;
};

// The keys of one YAML map, each to be read exactly once. Reading marks a key used;
// Finish() rejects the rest, so nothing the user wrote is silently ignored.
class MapReader {
 public:
  // The top level of a document: field paths start empty, the location is the document's
  // first line. Throws InputError if `document` is not a map.
  static MapReader Document(const YAML::Node& document, const std::string& file);

  // `node` must be a map (demanded; callers check the type and report it). `where` is the
  // map's own location: its dotted path, and the line of its key in the parent, which is
  // also where a missing field is reported. Throws InputError for a key that is not a plain
  // name and for a key given twice (yaml-cpp keeps both; a reader would see only one).
  MapReader(const YAML::Node& node, InputLocation where);

  // Declares every key this map may hold and rejects the first other one, with the nearest
  // declared key as suggestion or else the list. Call it before reading, so that a misspelt
  // required key is reported as "unknown key; did you mean ..." rather than as missing.
  void ExpectKeys(std::span<const std::string_view> keys);

  bool Has(std::string_view key) const;
  // "hole.radius" (or "radius" at the top level).
  std::string FieldName(std::string_view key) const;
  // The key's line if present, else the map's.
  InputLocation Where(std::string_view key) const;
  // The value of a present key as written, for messages (see ValueReader::Text).
  std::string Text(std::string_view key) const;
  // Throws InputError for `key` at Where(key).
  [[noreturn]] void Fail(std::string_view key, const std::string& message) const;

  // The value of `key`, which is marked used. A missing key throws InputError "missing
  // required key; expects EXPECTS". A key given with no value (`radius:`) is no different
  // from a wrong value: the As... call rejects it.
  ValueReader Required(std::string_view key, std::string_view expects);
  std::optional<ValueReader> Optional(std::string_view key);

  // Shorthands for the common field kinds.
  double RequiredQuantity(std::string_view key, Quantity quantity);
  double OptionalQuantity(std::string_view key, Quantity quantity, double default_si);
  int RequiredInt(std::string_view key);
  std::string_view RequiredChoice(std::string_view key, std::span<const std::string_view> options);
  MapReader RequiredMap(std::string_view key, std::span<const std::string_view> keys);
  std::optional<MapReader> OptionalMap(std::string_view key,
                                       std::span<const std::string_view> keys);

  // Rejects the first key that was not read: an unknown one as "unknown key" with the
  // nearest known key (declared, or else asked for) suggested; a known one as "not used
  // here" (a parse function that skips a key on purpose must reject it with a better
  // message first).
  void Finish() const;

  const InputLocation& where() const { return where_; }

 private:
  struct Entry {
    std::string key;
    YAML::Node value;
    int line = 0;  // 1-based line of the key
    bool used = false;
  };

  const Entry* Find(std::string_view key) const;
  Entry* Find(std::string_view key);
  // Declared keys, or (if none were declared) every key asked for so far.
  std::vector<std::string> KnownKeys() const;
  [[noreturn]] void RejectUnknown(const Entry& entry) const;

  InputLocation where_;
  std::vector<Entry> entries_;         // in document order
  std::vector<std::string> expected_;  // from ExpectKeys
  std::vector<std::string> asked_;     // every key passed to Required / Optional
};

}  // namespace finemotion::io::detail
