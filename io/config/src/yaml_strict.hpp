#pragma once
// Private to auvgrav::io: the strict YAML reading machinery shared by the file formats that are read from
// YAML (scenario files, processing configurations). Not installed, not part of the public API.
//
// Reading is schema-driven and strict: every map is read through a MapView that knows its keys, refuses
// unknown and duplicate keys before anything else is read (so a misspelt key is reported as such, not as a
// missing one), and every error is a ScenarioError carrying the file, the YAML line and the full key path.
// Overrides (`--set key=value`) are applied to the parsed document before any of that (apply_override), so
// they go through exactly the same checks; an error in a value that came from an override names the
// override instead of a line (Ctx::fail).
//
// Scalars are read without YAML 1.1 leniency: "yes" is not a boolean, "1.5 m/s" and "\"1.5\"" are not
// numbers, .inf / .nan are refused.

#include "auvgrav/io/config/scenario_file.hpp"  // ScenarioError

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cassert>
#include <cstddef>
#include <cstdint>
#include <map>
#include <ostream>
#include <string>
#include <utility>
#include <vector>

namespace auvgrav::io::yaml_strict {

// ---------------------------------------------------------------------------------------------------------
// Text helpers

/// Shortest decimal text that reads back (std::from_chars) to exactly the same double.
std::string number_text(double v);

template <typename Int>
std::string int_text(Int v) {
  return std::to_string(v);
}

/// YAML double-quoted scalar.
std::string quoted(const std::string& s);

/// "a.b" + "c" → "a.b.c"; "" + "c" → "c".
std::string child_path(const std::string& parent, const std::string& key);
/// "a.b" + 2 → "a.b[2]".
std::string index_path(const std::string& parent, std::size_t i);
/// True when `inner` is `outer` or lies below it (component-wise prefix).
bool path_within(const std::string& inner, const std::string& outer);

/// "nothing", "a map", "a list of 3" or the quoted scalar: for messages.
std::string describe(const YAML::Node& n);

/// " (did you mean X? ...)" for an unknown key (or value), or the list of the known ones when nothing is
/// close. A key with the same quantity in another unit ("speed_kn" for "speed_mps") is preferred over a
/// spelling match: units are part of the key names.
std::string suggestion(const std::string& unknown, const std::vector<std::string>& known,
                       const std::string& what = "keys");

// ---------------------------------------------------------------------------------------------------------
// Error context

struct Override {
  std::string path;  ///< normalised key path, e.g. "plan[2].cruise.speed_mps"
  std::string text;  ///< as given, "key=value"
};

class Ctx {
 public:
  Ctx(std::string file, std::vector<Override> overrides) : file_(std::move(file)), overrides_(std::move(overrides)) {}

  const std::string& file() const { return file_; }

  /// True when an override set `path` or a map above it.
  bool overridden(const std::string& path) const {
    return std::any_of(overrides_.begin(), overrides_.end(),
                       [&](const Override& o) { return path_within(path, o.path); });
  }

  /// Throws a ScenarioError at `path`. The value's origin is the last override that set it (or created the
  /// map it is in), else the YAML mark.
  [[noreturn]] void fail(const std::string& path, const YAML::Mark& mark, const std::string& message) const {
    for (auto it = overrides_.rbegin(); it != overrides_.rend(); ++it) {
      if (path_within(path, it->path) || (mark.is_null() && path_within(it->path, path))) {
        throw ScenarioError(file_, 0, path, it->text, message);
      }
    }
    throw ScenarioError(file_, mark.is_null() ? 0 : mark.line + 1, path, "", message);
  }

 private:
  std::string file_;
  std::vector<Override> overrides_;
};

// ---------------------------------------------------------------------------------------------------------
// Documents and overrides

/// Parses YAML text; a syntax error becomes a ScenarioError at its line. `name` names the file in messages.
YAML::Node load_document(const std::string& yaml_text, const std::string& name);

/// Reads a whole file into a string. @throws ScenarioError "cannot open the <what>" / "cannot read the <what>".
std::string read_file_text(const std::string& path, const std::string& what);

/// Applies `key=value` to the document (see load_scenario for the syntax); returns the override's
/// normalised path. Missing intermediate maps are created; list items must exist.
Override apply_override(YAML::Node& root, const std::string& text, const std::string& file);

// ---------------------------------------------------------------------------------------------------------
// Scalar readers: strict, no YAML-1.1 leniency ("yes", "1.5 m/s", quoted numbers, .inf).

double read_double(const Ctx& ctx, const YAML::Node& n, const std::string& path);
long long read_integer(const Ctx& ctx, const YAML::Node& n, const std::string& path);
std::uint64_t read_unsigned(const Ctx& ctx, const YAML::Node& n, const std::string& path);
bool read_bool(const Ctx& ctx, const YAML::Node& n, const std::string& path);
std::string read_text(const Ctx& ctx, const YAML::Node& n, const std::string& path);

// ---------------------------------------------------------------------------------------------------------
// MapView: one YAML map with a known set of keys.

class MapView {
 public:
  /// @param hints messages for keys that are refused with a specific reason (e.g. `tie` on a cruise leg).
  MapView(const Ctx& ctx, const YAML::Node& node, std::string path, std::vector<std::string> known,
          const std::map<std::string, std::string>& hints = {});

  const Ctx& ctx() const { return ctx_; }
  const std::string& path() const { return path_; }
  std::string path(const std::string& key) const { return child_path(path_, key); }
  const YAML::Mark& mark() const { return mark_; }
  std::size_t size() const { return entries_.size(); }
  const std::string& first_key() const { return entries_.front().key; }

  bool has(const std::string& key) const { return find(key) != nullptr; }
  YAML::Node node(const std::string& key) const {
    const Entry* e = find(key);
    return e ? e->value : YAML::Node();
  }
  /// The value's mark when present, else the map's.
  YAML::Mark mark(const std::string& key) const {
    const Entry* e = find(key);
    return e ? e->value.Mark() : mark_;
  }

  [[noreturn]] void fail(const std::string& key, const std::string& message) const {
    ctx_.fail(path(key), mark(key), message);
  }
  void check(const std::string& key, bool ok, const std::string& message) const {
    if (!ok) fail(key, message);
  }
  /// For a check between two keys: fails at the one an override set, else at `preferred` when it is given
  /// in the file, else at the other one (when neither is given, at `preferred`, pointing at the map).
  void check_pair(const std::string& preferred, const std::string& other, bool ok, const std::string& message) const {
    if (ok) return;
    if (ctx_.overridden(path(preferred))) fail(preferred, message);
    if (ctx_.overridden(path(other))) fail(other, message);
    fail(has(preferred) || !has(other) ? preferred : other, message);
  }
  void require(const std::string& key) const {
    // A missing top-level key has no line to point at (the document's first line would mislead).
    if (!has(key)) ctx_.fail(path(key), path_.empty() ? YAML::Mark::null_mark() : mark_, "missing required key");
  }

  bool read(const std::string& key, double& out) const;
  bool read(const std::string& key, bool& out) const;
  bool read(const std::string& key, std::string& out) const;
  /// Exactly 3 numbers [X, Y, Z].
  bool read(const std::string& key, double (&out)[3]) const;
  /// An integer in [lo, hi].
  bool read(const std::string& key, int& out, int lo, int hi) const;

 private:
  struct Entry {
    std::string key;
    YAML::Node key_node;
    YAML::Node value;
  };
  const Entry* find(const std::string& key) const {
    assert(std::find(known_.begin(), known_.end(), key) != known_.end() && "key not in this map's schema");
    for (const Entry& e : entries_) {
      if (e.key == key) return &e;
    }
    return nullptr;
  }

  const Ctx& ctx_;
  std::string path_;
  std::vector<std::string> known_;
  YAML::Mark mark_;
  std::vector<Entry> entries_;
};

/// The items of a list (nothing = empty list).
std::vector<YAML::Node> list_items(const Ctx& ctx, const YAML::Node& n, const std::string& path);

// Value checks, each failing at the key with the offending value in the message.
void positive(const MapView& m, const std::string& key, double v);
void non_negative(const MapView& m, const std::string& key, double v);
void in_range(const MapView& m, const std::string& key, double v, double lo, double hi, const std::string& unit);

// ---------------------------------------------------------------------------------------------------------
// Writer helpers: "<indent>key: value\n", numbers as number_text (exact round trip).

void write_vec3(std::ostream& out, const std::string& indent, const char* key, const double (&v)[3]);
void write_num(std::ostream& out, const std::string& indent, const char* key, double v);
void write_bool(std::ostream& out, const std::string& indent, const char* key, bool v);
void write_text(std::ostream& out, const std::string& indent, const char* key, const std::string& v);

}  // namespace auvgrav::io::yaml_strict
