// RIHS01 type hashes of ROS 2 type descriptions (ros2_type_hash.hpp). SHA-256 from OpenSSL's libcrypto.

#include "auvgrav/io/recording/ros2_type_hash.hpp"

#include <openssl/evp.h>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <map>
#include <set>
#include <stdexcept>

namespace auvgrav::io {
namespace {

// type_description_interfaces/msg/FieldType: the scalar ids; an array adds 48, a bounded sequence 96,
// an unbounded sequence 144.
constexpr int kNested = 1, kString = 17, kWString = 18, kBoundedString = 21, kBoundedWString = 22;
constexpr int kArray = 48, kBoundedSequence = 96, kUnboundedSequence = 144;

int primitive_id(std::string_view t) {
  // .msg names (the ROS 2 interface definition's mapping to IDL: byte = octet, char = uint8).
  static const std::map<std::string_view, int> ids = {
      {"int8", 2},     {"uint8", 3},   {"char", 3},     {"int16", 4},    {"uint16", 5},   {"int32", 6},
      {"uint32", 7},   {"int64", 8},   {"uint64", 9},   {"float32", 10}, {"float64", 11}, {"bool", 15},
      {"byte", 16},    {"string", kString}, {"wstring", kWString}};
  const auto it = ids.find(t);
  return it == ids.end() ? -1 : it->second;
}

bool is_identifier(std::string_view s, bool allow_slash) {
  if (s.empty()) return false;
  for (const char c : s)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || (allow_slash && c == '/'))) return false;
  return true;
}

std::uint64_t parse_count(std::string_view s, const std::string& where) {
  std::uint64_t v = 0;
  const auto r = std::from_chars(s.data(), s.data() + s.size(), v);
  if (r.ec != std::errc{} || r.ptr != s.data() + s.size() || v == 0)
    throw std::invalid_argument(where + ": bad size '" + std::string(s) + "'");
  return v;
}

std::string trim(std::string_view s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string_view::npos) return {};
  const auto e = s.find_last_not_of(" \t\r");
  return std::string(s.substr(b, e - b + 1));
}

void append_json_string(std::string& out, const std::string& s) {
  // Names are identifiers (checked at parse time), so no character needs escaping.
  out += '"';
  out += s;
  out += '"';
}

void append_description(std::string& out, const Ros2TypeDescription& d) {
  out += "{\"type_name\": ";
  append_json_string(out, d.type_name);
  out += ", \"fields\": [";
  for (std::size_t i = 0; i < d.fields.size(); ++i) {
    const auto& f = d.fields[i];
    if (i) out += ", ";
    out += "{\"name\": ";
    append_json_string(out, f.name);
    out += ", \"type\": {\"type_id\": " + std::to_string(f.type.type_id) +
           ", \"capacity\": " + std::to_string(f.type.capacity) +
           ", \"string_capacity\": " + std::to_string(f.type.string_capacity) + ", \"nested_type_name\": ";
    append_json_string(out, f.type.nested_type_name);
    out += "}}";
  }
  out += "]}";
}

}  // namespace

Ros2TypeDescription parse_ros2_msg(std::string_view text, const std::string& type_name) {
  const auto slash = type_name.find('/');
  if (slash == std::string::npos || !is_identifier(type_name, true))
    throw std::invalid_argument("'" + type_name + "': a type name is pkg/msg/Name");
  const std::string package = type_name.substr(0, slash);
  Ros2TypeDescription d;
  d.type_name = type_name;
  std::size_t pos = 0;
  int line_no = 0;
  while (pos <= text.size()) {
    const auto nl = text.find('\n', pos);
    std::string_view raw = text.substr(pos, nl == std::string_view::npos ? std::string_view::npos : nl - pos);
    pos = nl == std::string_view::npos ? text.size() + 1 : nl + 1;
    ++line_no;
    const std::string where = type_name + ":" + std::to_string(line_no);
    // A '#' starts a comment (so a string default value may not hold one; defaults are not hashed).
    const auto hash = raw.find('#');
    const std::string line = trim(hash == std::string_view::npos ? raw : raw.substr(0, hash));
    if (line.empty()) continue;
    const auto sp = line.find_first_of(" \t");
    if (sp == std::string::npos) throw std::invalid_argument(where + ": expected 'TYPE NAME'");
    std::string type = line.substr(0, sp);
    std::string rest = trim(std::string_view(line).substr(sp));
    const auto name_end = rest.find_first_of(" \t=");
    const std::string name = rest.substr(0, name_end);
    if (name_end != std::string::npos) {
      const auto after = rest.find_first_not_of(" \t", name_end);
      if (after != std::string::npos && rest[after] == '=') continue;  // a constant: not in the description
    }
    if (!is_identifier(name, false)) throw std::invalid_argument(where + ": bad field name '" + name + "'");

    Ros2FieldType ft;
    int suffix = 0;
    if (const auto br = type.find('['); br != std::string::npos) {
      if (type.back() != ']') throw std::invalid_argument(where + ": bad array type '" + type + "'");
      const std::string inner = type.substr(br + 1, type.size() - br - 2);
      type.resize(br);
      if (inner.empty()) {
        suffix = kUnboundedSequence;
      } else if (inner.rfind("<=", 0) == 0) {
        suffix = kBoundedSequence;
        ft.capacity = parse_count(std::string_view(inner).substr(2), where);
      } else {
        suffix = kArray;
        ft.capacity = parse_count(inner, where);
      }
    }
    int base = -1;
    if (const auto le = type.find("<="); le != std::string::npos) {
      const std::string s = type.substr(0, le);
      if (s != "string" && s != "wstring") throw std::invalid_argument(where + ": only strings take <=N: '" + type + "'");
      ft.string_capacity = parse_count(std::string_view(type).substr(le + 2), where);
      base = s == "string" ? kBoundedString : kBoundedWString;
    } else {
      base = primitive_id(type);
    }
    if (base < 0) {  // a nested type: pkg/Name, pkg/msg/Name or Name (this package)
      std::string nested = type;
      const auto n_slash = std::count(nested.begin(), nested.end(), '/');
      if (n_slash == 0) nested = package + "/msg/" + nested;
      else if (n_slash == 1) nested.insert(nested.find('/'), "/msg");
      if (!is_identifier(nested, true) || std::count(nested.begin(), nested.end(), '/') != 2)
        throw std::invalid_argument(where + ": unknown type '" + type + "'");
      base = kNested;
      ft.nested_type_name = nested;
    }
    ft.type_id = base + suffix;
    d.fields.push_back({name, ft});
  }
  if (d.fields.empty()) throw std::invalid_argument(type_name + ": no fields");
  return d;
}

std::string rihs01_hashable_json(const Ros2TypeDescription& top, const std::vector<Ros2TypeDescription>& known) {
  std::map<std::string, const Ros2TypeDescription*> by_name;
  for (const auto& k : known) by_name[k.type_name] = &k;
  std::set<std::string> refs;  // sorted by name, as the reference implementation sorts them
  std::vector<const Ros2TypeDescription*> queue{&top};
  while (!queue.empty()) {
    const auto* t = queue.back();
    queue.pop_back();
    for (const auto& f : t->fields) {
      const auto& n = f.type.nested_type_name;
      if (n.empty() || refs.count(n)) continue;
      const auto it = by_name.find(n);
      if (it == by_name.end())
        throw std::invalid_argument(top.type_name + ": nested type '" + n + "' has no description");
      refs.insert(n);
      queue.push_back(it->second);
    }
  }
  std::string out = "{\"type_description\": ";
  append_description(out, top);
  out += ", \"referenced_type_descriptions\": [";
  bool first = true;
  for (const auto& n : refs) {
    if (!first) out += ", ";
    first = false;
    append_description(out, *by_name.at(n));
  }
  out += "]}";
  return out;
}

std::string rihs01_type_hash(const Ros2TypeDescription& top, const std::vector<Ros2TypeDescription>& known) {
  const std::string json = rihs01_hashable_json(top, known);
  unsigned char md[EVP_MAX_MD_SIZE];
  unsigned int len = 0;
  if (EVP_Digest(json.data(), json.size(), md, &len, EVP_sha256(), nullptr) != 1 || len != 32)
    throw std::runtime_error("SHA-256 failed (OpenSSL EVP_Digest)");
  static const char* hex = "0123456789abcdef";
  std::string out = "RIHS01_";
  for (unsigned int i = 0; i < len; ++i) {
    out += hex[md[i] >> 4];
    out += hex[md[i] & 15];
  }
  return out;
}

}  // namespace auvgrav::io
