#pragma once
/// @file config_schema.hpp
/// The declarative schema of the YAML inputs: every key of a processing configuration (process_config.hpp)
/// and of a scenario file (scenario_file.hpp), declared once with its dotted path, type, unit, physical
/// range, default and a one-line description. The readers take the keys' names, types and ranges from these
/// tables (a value outside the range is refused at load time with file, line and key), `--set` overrides go
/// through the same readers, and the README's key reference is generated from them
/// (`auvgrav config keys --markdown`; a test fails when the README differs).
///
/// Paths: sections are dotted (`filter.length_s`); the fields of list items carry `[]`
/// (`plan[].cruise.speed_mps`, `anomaly.prisms[].west_m`, `expect[].max`). The structure of lists (a plan
/// item is a one-key map, a cruise leg needs length_m or duration_s, ...) and the checks between keys stay
/// with the readers; the schema gives each field's own rules.

#include <iosfwd>
#include <limits>
#include <string>
#include <vector>

namespace auvgrav::io::schema {

enum class Type {
  kNumber,    ///< a plain finite number
  kInteger,   ///< an integer (the range applies)
  kUnsigned,  ///< an integer >= 0 (64 bits)
  kBool,      ///< true | false
  kText,      ///< any text
  kChoice,    ///< one of `choices`
  kVec3,      ///< [X, Y, Z], each in the range
  kPath,      ///< a file path (relative to the file's folder), or nothing for none
  kTime,      ///< ISO 8601 UTC text
  kWindows,   ///< a list of [start, end] (ISO 8601 UTC text or Unix seconds)
};

/// "number", "integer", "bool", "text", "choice", "[x, y, z]", "path", "time", "windows".
std::string to_string(Type type);

/// An interval; infinite ends mean unbounded (only for types without a range).
struct Range {
  double min = -std::numeric_limits<double>::infinity();
  double max = std::numeric_limits<double>::infinity();
  bool min_open = false;  ///< true: min itself is refused
  bool max_open = false;  ///< true: max itself is refused

  bool bounded() const;
  bool contains(double v) const;
  /// "[0, 1e8]", "(0, 86400]", "[0, 360)"; "" when unbounded.
  std::string text() const;
};
/// [lo, hi]
inline Range closed(double lo, double hi) { return {lo, hi, false, false}; }
/// (lo, hi]
inline Range above(double lo, double hi) { return {lo, hi, true, false}; }
/// [lo, hi)
inline Range below(double lo, double hi) { return {lo, hi, false, true}; }
/// (lo, hi)
inline Range open(double lo, double hi) { return {lo, hi, true, true}; }

struct Key {
  std::string path;  ///< dotted, `[]` for list items
  Type type = Type::kNumber;
  std::string unit;                  ///< as in the key name ("s", "mGal/day", "kg/m3"); "" for none
  Range range;                       ///< numbers, integers, each component of a vec3
  std::vector<std::string> choices;  ///< kChoice: the accepted texts
  std::string default_text;          ///< as written in YAML; "(required)" when the key must be given
  std::string doc;                   ///< one line

  /// The range in a message: "must be in (0, 1e8] s, got 2e8"; for a lower bound of 0 the sign rule
  /// ("must be > 0, got -1", "must be >= 0, got -1"), as every reader said before the ranges.
  std::string refusal(double v) const;
};

/// The processing configuration's keys (process_config.hpp), in the order they are read and written.
const std::vector<Key>& process_keys();
/// The scenario file's keys (scenario_file.hpp), `process.*` excluded (they are process_keys()).
const std::vector<Key>& scenario_keys();
/// One of scenario_keys() by path. @throws std::out_of_range for a path that is not declared.
const Key& scenario_key(const std::string& path);

/// The key reference: a Markdown section per table (as in the README between its
/// `<!-- key reference -->` markers), or aligned text for people.
void write_key_reference(std::ostream& out, bool markdown);

}  // namespace auvgrav::io::schema
