// The strict YAML machinery shared by the scenario loader and the processing configuration (yaml_strict.hpp).
// Moved here unchanged from scenario_file.cpp's anonymous namespace.
#include "yaml_strict.hpp"

#include <array>
#include <cctype>
#include <charconv>
#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>
#include <system_error>

namespace auvgrav::io::yaml_strict {

namespace {

std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> prev(b.size() + 1), cur(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) prev[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    cur[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t subst = prev[j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1);
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, subst});
    }
    std::swap(prev, cur);
  }
  return prev[b.size()];
}

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

/// The part of a key before its unit: tokens (split at '_') up to the first one that is a unit.
/// "speed_mps" → "speed", "speed_kn" → "speed", "drift_mgal_per_day" → "drift", "line_id" → "line_id".
std::string key_stem(const std::string& key) {
  static const std::vector<std::string> kUnits = {
      "m",   "s",    "mps",  "mps2", "deg",  "hz",  "mgal",  "ugal", "gal", "ppm", "ppb", "urad", "mrad",
      "rad", "degc", "degf", "kgm3", "g",    "day", "days",  "km",   "kg",  "kn",  "kt",  "kts",  "knots",
      "ft",  "cm",   "mm",   "min",  "h",    "hr",  "hours", "ms",   "us",  "ns",  "sec", "secs", "mph",
      "kmh", "kph",  "nm",   "nmi",  "khz",  "mhz", "percent", "pct"};
  std::string stem;
  std::size_t start = 0;
  while (start <= key.size()) {
    const std::size_t end = std::min(key.find('_', start), key.size());
    const std::string token = key.substr(start, end - start);
    if (std::find(kUnits.begin(), kUnits.end(), lower(token)) != kUnits.end()) return stem;
    stem += (stem.empty() ? "" : "_") + token;
    start = end + 1;
  }
  return stem;
}


/// "plan.2.cruise.speed_mps" or "plan[2].cruise.speed_mps" → components (text, is_index).
struct PathPart {
  std::string key;
  bool is_index = false;
  std::size_t index = 0;
};

std::vector<PathPart> split_override_key(const std::string& key, const std::string& file, const std::string& text) {
  const auto bad = [&](const std::string& why) { throw ScenarioError(file, 0, key, text, why); };
  std::vector<PathPart> parts;
  std::size_t i = 0;
  const auto parse_index = [&](const std::string& digits) {
    if (digits.empty() || digits.size() > 9 || !std::all_of(digits.begin(), digits.end(), [](char c) { return c >= '0' && c <= '9'; })) {
      bad("\"" + digits + "\" is not a list index");
    }
    PathPart p;
    p.is_index = true;
    p.index = std::stoul(digits);
    p.key = digits;
    parts.push_back(p);
  };
  while (i <= key.size()) {
    std::size_t end = key.find('.', i);
    if (end == std::string::npos) end = key.size();
    std::string piece = key.substr(i, end - i);
    if (piece.empty()) bad("empty component in the key");
    const std::size_t bracket = piece.find('[');
    const std::string name = piece.substr(0, bracket);
    if (!name.empty()) {
      if (std::all_of(name.begin(), name.end(), [](char c) { return c >= '0' && c <= '9'; })) {
        parse_index(name);
      } else {
        PathPart p;
        p.key = name;
        parts.push_back(p);
      }
    }
    std::size_t b = bracket;
    while (b != std::string::npos) {
      const std::size_t close = piece.find(']', b);
      if (close == std::string::npos) bad("missing ']'");
      parse_index(piece.substr(b + 1, close - b - 1));
      b = close + 1 == piece.size() ? std::string::npos : close + 1;
      if (b != std::string::npos && piece[b] != '[') bad("unexpected text after ']'");
    }
    i = end + 1;
  }
  if (parts.empty() || parts.front().is_index) bad("the key must start with a section or key name");
  return parts;
}

std::string parts_path(const std::vector<PathPart>& parts, std::size_t n) {
  std::string path;
  for (std::size_t i = 0; i < n; ++i) path = parts[i].is_index ? index_path(path, parts[i].index) : child_path(path, parts[i].key);
  return path;
}


bool is_plain(const YAML::Node& n) { return n.Tag() == "?"; }

}  // namespace

// ---------------------------------------------------------------------------------------------------------
// Text helpers

std::string number_text(double v) {
  std::array<char, 64> buf{};
  const auto r = std::to_chars(buf.data(), buf.data() + buf.size(), v);
  return std::string(buf.data(), r.ptr);
}

std::string quoted(const std::string& s) {
  std::string out = "\"";
  for (const char c : s) {
    const auto u = static_cast<unsigned char>(c);
    switch (c) {
      case '"': out += "\\\""; break;
      case '\\': out += "\\\\"; break;
      case '\n': out += "\\n"; break;
      case '\t': out += "\\t"; break;
      case '\r': out += "\\r"; break;
      default:
        if (u < 0x20 || u == 0x7f) {
          static const char* kHex = "0123456789abcdef";
          out += "\\x";
          out += kHex[u >> 4];
          out += kHex[u & 0xf];
        } else {
          out += c;
        }
    }
  }
  return out + "\"";
}

std::string child_path(const std::string& parent, const std::string& key) {
  return parent.empty() ? key : parent + "." + key;
}
std::string index_path(const std::string& parent, std::size_t i) { return parent + "[" + std::to_string(i) + "]"; }

/// True when `inner` is `outer` or lies below it (component-wise prefix).
bool path_within(const std::string& inner, const std::string& outer) {
  if (inner.size() < outer.size() || inner.compare(0, outer.size(), outer) != 0) return false;
  return inner.size() == outer.size() || inner[outer.size()] == '.' || inner[outer.size()] == '[';
}

std::string describe(const YAML::Node& n) {
  if (!n.IsDefined() || n.IsNull()) return "nothing";
  if (n.IsMap()) return "a map";
  if (n.IsSequence()) return "a list of " + std::to_string(n.size());
  return "\"" + n.Scalar() + "\"";
}

std::string suggestion(const std::string& unknown, const std::vector<std::string>& known,
                       const std::string& what) {
  // 1. Same quantity, other unit: units are part of the key names.
  const std::string stem = key_stem(unknown);
  std::string best;
  std::size_t best_d = std::numeric_limits<std::size_t>::max();
  if (!stem.empty()) {
    for (const std::string& k : known) {
      const std::string ks = key_stem(k);
      if (ks == k || ks != stem) continue;  // k carries no unit, or is another quantity
      const std::size_t d = edit_distance(unknown, k);
      if (d < best_d) best = k, best_d = d;
    }
    if (!best.empty()) return " (did you mean " + best + "? units are part of the key name)";
  }
  // 2. A spelling mistake.
  for (const std::string& k : known) {
    const std::size_t d = edit_distance(unknown, k);
    if (d < best_d) best = k, best_d = d;
  }
  const std::size_t limit = std::max<std::size_t>(2, std::min(unknown.size(), best.size()) / 3);
  if (!best.empty() && best_d <= limit) return " (did you mean " + best + "?)";
  std::string list;
  for (const std::string& k : known) list += (list.empty() ? "" : ", ") + k;
  return " (known " + what + ": " + list + ")";
}

// ---------------------------------------------------------------------------------------------------------
// Documents and overrides

YAML::Node load_document(const std::string& yaml_text, const std::string& name) {
  try {
    return YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {
    throw ScenarioError(name, e.mark.is_null() ? 0 : e.mark.line + 1, "", "", "YAML syntax error: " + e.msg);
  }
}

std::string read_file_text(const std::string& path, const std::string& what) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ScenarioError(path, 0, "", "", "cannot open the " + what);
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw ScenarioError(path, 0, "", "", "cannot read the " + what);
  return text.str();
}

Override apply_override(YAML::Node& root, const std::string& text, const std::string& file) {
  const std::size_t eq = text.find('=');
  if (eq == std::string::npos || eq == 0) {
    throw ScenarioError(file, 0, "", text, "an override is key=value, e.g. sensor.noise_enabled=false");
  }
  const std::string key = text.substr(0, eq);
  const std::vector<PathPart> parts = split_override_key(key, file, text);
  const std::string path = parts_path(parts, parts.size());
  YAML::Node value;
  try {
    value = YAML::Load(text.substr(eq + 1));
  } catch (const YAML::Exception& e) {
    throw ScenarioError(file, 0, path, text, "the value is not valid YAML: " + e.msg);
  }
  YAML::Node cur(root);
  for (std::size_t i = 0; i < parts.size(); ++i) {
    const PathPart& part = parts[i];
    const bool last = i + 1 == parts.size();
    const std::string here = parts_path(parts, i);
    if (part.is_index) {
      if (!cur.IsSequence()) {
        throw ScenarioError(file, 0, here, text, "is " + describe(cur) + ", not a list: cannot index it");
      }
      if (part.index >= cur.size()) {
        throw ScenarioError(file, 0, parts_path(parts, i + 1), text,
                            "no such item: " + here + " has " + std::to_string(cur.size()) + " items");
      }
      if (last) {
        cur[part.index] = value;
      } else {
        YAML::Node next = cur[part.index];
        cur.reset(next);
      }
    } else {
      if (cur.IsDefined() && !cur.IsNull() && !cur.IsMap()) {
        throw ScenarioError(file, 0, here.empty() ? part.key : here, text,
                            "is " + describe(cur) + ", not a section: cannot set a key in it");
      }
      if (last) {
        cur[part.key] = value;
      } else {
        const YAML::Node& const_cur = cur;
        const YAML::Node existing = const_cur[part.key];
        if (!existing.IsDefined() || existing.IsNull()) cur[part.key] = YAML::Node(YAML::NodeType::Map);
        YAML::Node next = cur[part.key];
        cur.reset(next);
      }
    }
  }
  return {path, text};
}

// ---------------------------------------------------------------------------------------------------------
// Scalar readers

double read_double(const Ctx& ctx, const YAML::Node& n, const std::string& path) {
  if (!n.IsScalar()) ctx.fail(path, n.Mark(), "expected a number, got " + describe(n));
  const std::string& s = n.Scalar();
  if (!is_plain(n)) ctx.fail(path, n.Mark(), "expected a number, got the quoted text \"" + s + "\"");
  const char* b = s.data();
  const char* e = b + s.size();
  if (b != e && *b == '+') ++b;
  double v = 0.0;
  const auto r = std::from_chars(b, e, v);
  if (r.ec == std::errc() && r.ptr == e) {
    if (!std::isfinite(v)) ctx.fail(path, n.Mark(), "expected a finite number, got \"" + s + "\"");
    return v;
  }
  if (r.ec == std::errc::result_out_of_range) ctx.fail(path, n.Mark(), "number out of range: \"" + s + "\"");
  if (r.ec == std::errc()) {
    // A number followed by more text, e.g. "1.5 m/s" or "200m".
    ctx.fail(path, n.Mark(),
             "expected a plain number, got \"" + s + "\" (units are part of the key name: write " +
                 std::string(b, r.ptr) + ")");
  }
  ctx.fail(path, n.Mark(), "expected a number, got \"" + s + "\"");
}

long long read_integer(const Ctx& ctx, const YAML::Node& n, const std::string& path) {
  if (!n.IsScalar()) ctx.fail(path, n.Mark(), "expected an integer, got " + describe(n));
  const std::string& s = n.Scalar();
  if (!is_plain(n)) ctx.fail(path, n.Mark(), "expected an integer, got the quoted text \"" + s + "\"");
  const char* b = s.data();
  const char* e = b + s.size();
  if (b != e && *b == '+') ++b;
  long long v = 0;
  const auto r = std::from_chars(b, e, v);
  if (r.ec == std::errc() && r.ptr == e) return v;
  if (r.ec == std::errc::result_out_of_range) ctx.fail(path, n.Mark(), "integer out of range: \"" + s + "\"");
  ctx.fail(path, n.Mark(), "expected an integer, got \"" + s + "\"");
}

std::uint64_t read_unsigned(const Ctx& ctx, const YAML::Node& n, const std::string& path) {
  if (!n.IsScalar()) ctx.fail(path, n.Mark(), "expected an integer >= 0, got " + describe(n));
  const std::string& s = n.Scalar();
  if (!is_plain(n)) ctx.fail(path, n.Mark(), "expected an integer >= 0, got the quoted text \"" + s + "\"");
  if (!s.empty() && s[0] == '-') ctx.fail(path, n.Mark(), "must be >= 0, got " + s);
  const char* b = s.data();
  const char* e = b + s.size();
  if (b != e && *b == '+') ++b;
  std::uint64_t v = 0;
  const auto r = std::from_chars(b, e, v);
  if (r.ec == std::errc() && r.ptr == e) return v;
  if (r.ec == std::errc::result_out_of_range) ctx.fail(path, n.Mark(), "integer out of range: \"" + s + "\"");
  ctx.fail(path, n.Mark(), "expected an integer >= 0, got \"" + s + "\"");
}

bool read_bool(const Ctx& ctx, const YAML::Node& n, const std::string& path) {
  if (n.IsScalar() && is_plain(n)) {
    if (n.Scalar() == "true") return true;
    if (n.Scalar() == "false") return false;
  }
  ctx.fail(path, n.Mark(), "expected true or false, got " + describe(n));
}

std::string read_text(const Ctx& ctx, const YAML::Node& n, const std::string& path) {
  if (!n.IsScalar()) ctx.fail(path, n.Mark(), "expected a text, got " + describe(n));
  return n.Scalar();
}
// ---------------------------------------------------------------------------------------------------------
// MapView

MapView::MapView(const Ctx& ctx, const YAML::Node& node, std::string path, std::vector<std::string> known,
                 const std::map<std::string, std::string>& hints)
    : ctx_(ctx), path_(std::move(path)), known_(std::move(known)), mark_(node.Mark()) {
  if (!node.IsDefined() || node.IsNull()) return;  // an empty section: all defaults
  if (!node.IsMap()) ctx_.fail(path_, mark_, "expected a map of keys, got " + describe(node));
  for (auto it = node.begin(); it != node.end(); ++it) {
    const YAML::Node key_node = it->first;
    if (!key_node.IsScalar()) ctx_.fail(path_, key_node.Mark(), "keys must be plain names, got " + describe(key_node));
    const std::string key = key_node.Scalar();
    const std::string key_path = child_path(path_, key);
    for (const Entry& e : entries_) {
      if (e.key == key) {
        const YAML::Mark first = e.key_node.Mark();
        ctx_.fail(key_path, key_node.Mark(),
                  "duplicate key" + (first.is_null() ? std::string() : " (first given on line " +
                                                                          std::to_string(first.line + 1) + ")"));
      }
    }
    const auto hint = hints.find(key);
    if (hint != hints.end()) ctx_.fail(key_path, key_node.Mark(), hint->second);
    if (std::find(known_.begin(), known_.end(), key) == known_.end()) {
      ctx_.fail(key_path, key_node.Mark(), "unknown key" + suggestion(key, known_));
    }
    entries_.push_back({key, key_node, it->second});
  }
}

bool MapView::read(const std::string& key, double& out) const {
  const Entry* e = find(key);
  if (e) out = read_double(ctx_, e->value, path(key));
  return e != nullptr;
}
bool MapView::read(const std::string& key, bool& out) const {
  const Entry* e = find(key);
  if (e) out = read_bool(ctx_, e->value, path(key));
  return e != nullptr;
}
bool MapView::read(const std::string& key, std::string& out) const {
  const Entry* e = find(key);
  if (e) out = read_text(ctx_, e->value, path(key));
  return e != nullptr;
}
bool MapView::read(const std::string& key, double (&out)[3]) const {
  const Entry* e = find(key);
  if (!e) return false;
  if (!e->value.IsSequence() || e->value.size() != 3) {
    fail(key, "expected 3 numbers [X, Y, Z], got " + describe(e->value));
  }
  for (std::size_t i = 0; i < 3; ++i) out[i] = read_double(ctx_, e->value[i], index_path(path(key), i));
  return true;
}
bool MapView::read(const std::string& key, int& out, int lo, int hi) const {
  const Entry* e = find(key);
  if (!e) return false;
  const long long v = read_integer(ctx_, e->value, path(key));
  check(key, v >= lo && v <= hi,
        "must be an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "], got " + std::to_string(v));
  out = static_cast<int>(v);
  return true;
}

std::vector<YAML::Node> list_items(const Ctx& ctx, const YAML::Node& n, const std::string& path) {
  std::vector<YAML::Node> items;
  if (!n.IsDefined() || n.IsNull()) return items;
  if (!n.IsSequence()) ctx.fail(path, n.Mark(), "expected a list, got " + describe(n));
  for (auto it = n.begin(); it != n.end(); ++it) items.push_back(*it);
  return items;
}

void positive(const MapView& m, const std::string& key, double v) {
  m.check(key, v > 0.0, "must be > 0, got " + number_text(v));
}
void non_negative(const MapView& m, const std::string& key, double v) {
  m.check(key, v >= 0.0, "must be >= 0, got " + number_text(v));
}
void in_range(const MapView& m, const std::string& key, double v, double lo, double hi, const std::string& unit) {
  m.check(key, v >= lo && v <= hi,
          "must be in [" + number_text(lo) + ", " + number_text(hi) + "] " + unit + ", got " + number_text(v));
}

// ---------------------------------------------------------------------------------------------------------
// Writer helpers

void write_vec3(std::ostream& out, const std::string& indent, const char* key, const double (&v)[3]) {
  out << indent << key << ": [" << number_text(v[0]) << ", " << number_text(v[1]) << ", " << number_text(v[2])
      << "]\n";
}
void write_num(std::ostream& out, const std::string& indent, const char* key, double v) {
  out << indent << key << ": " << number_text(v) << "\n";
}
void write_bool(std::ostream& out, const std::string& indent, const char* key, bool v) {
  out << indent << key << ": " << (v ? "true" : "false") << "\n";
}
void write_text(std::ostream& out, const std::string& indent, const char* key, const std::string& v) {
  out << indent << key << ": " << quoted(v) << "\n";
}

}  // namespace auvgrav::io::yaml_strict
