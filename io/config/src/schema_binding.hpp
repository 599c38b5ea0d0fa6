#pragma once
// Private to auvgrav::io: a schema key (config_schema.hpp) bound to the struct field it fills, so that one
// table entry declares a key's name, type, unit, range, doc, where it goes — and hence its default (the
// struct's initialiser, read through the binding). Read and written generically (read_field, write_field);
// lists and checks between keys stay with the format's reader.

#include "auvgrav/io/config/config_schema.hpp"

#include "yaml_strict.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstdint>
#include <ostream>
#include <string>
#include <utility>
#include <vector>

namespace auvgrav::io::schema {

using Vec3 = double[3];

template <typename T>
struct Binding {
  double& (*num)(T&) = nullptr;
  bool& (*flag)(T&) = nullptr;
  std::string& (*text)(T&) = nullptr;  ///< kText, kPath, kTime
  Vec3& (*vec3)(T&) = nullptr;
  std::uint64_t& (*unsigned_int)(T&) = nullptr;
  int (*get_choice)(const T&) = nullptr;  ///< kChoice: the value of choice_values
  void (*set_choice)(T&, int) = nullptr;
  std::vector<int> choice_values;  ///< kChoice: per Key::choices
  /// Anything else (kWindows): the whole read and the value's YAML text.
  void (*read_custom)(const yaml_strict::MapView&, const std::string& key, T&) = nullptr;
  std::string (*write_custom)(const T&) = nullptr;
};

template <typename T>
struct Field {
  Key key;
  Binding<T> bind;
};

/// Section of a dotted path ("a.b.c" → "a.b", "c" → "") and its last component.
inline std::string section_of(const std::string& path) {
  const std::size_t dot = path.rfind('.');
  return dot == std::string::npos ? std::string() : path.substr(0, dot);
}
inline std::string leaf_of(const std::string& path) {
  const std::size_t dot = path.rfind('.');
  return dot == std::string::npos ? path : path.substr(dot + 1);
}

/// Fails at `key` of `m` unless v is in the key's range.
inline void check_range(const yaml_strict::MapView& m, const std::string& key, const Key& spec, double v) {
  if (!spec.range.contains(v)) m.fail(key, spec.refusal(v));
}

/// Reads the field `leaf` of `m` (when present) per its key's type and range into `out`; returns whether it
/// was given. A kPath given as nothing (`prior_file:`) reads as "" (none).
template <typename T>
bool read_field(const yaml_strict::MapView& m, const std::string& leaf, const Field<T>& f, T& out) {
  using namespace yaml_strict;
  if (!m.has(leaf)) return false;
  const Key& k = f.key;
  const Binding<T>& b = f.bind;
  switch (k.type) {
    case Type::kNumber: {
      double& v = b.num(out);
      m.read(leaf, v);
      check_range(m, leaf, k, v);
      break;
    }
    case Type::kVec3: {
      Vec3& v = b.vec3(out);
      m.read(leaf, v);
      for (std::size_t i = 0; i < 3; ++i) {
        if (!k.range.contains(v[i])) {
          m.ctx().fail(index_path(m.path(leaf), i), m.node(leaf)[i].Mark(), k.refusal(v[i]));
        }
      }
      break;
    }
    case Type::kBool: m.read(leaf, b.flag(out)); break;
    case Type::kUnsigned: {
      const std::uint64_t v = read_unsigned(m.ctx(), m.node(leaf), m.path(leaf));
      check_range(m, leaf, k, static_cast<double>(v));
      b.unsigned_int(out) = v;
      break;
    }
    case Type::kPath:
      if (m.node(leaf).IsNull()) {
        b.text(out).clear();
        break;
      }
      m.read(leaf, b.text(out));
      break;
    case Type::kText:
    case Type::kTime: m.read(leaf, b.text(out)); break;
    case Type::kChoice: {
      std::string text;
      m.read(leaf, text);
      for (std::size_t i = 0; i < k.choices.size(); ++i) {
        if (text == k.choices[i]) {
          b.set_choice(out, b.choice_values[i]);
          return true;
        }
      }
      m.fail(leaf, "unknown value \"" + text + "\"" + suggestion(text, k.choices, "values"));
    }
    case Type::kInteger:  // no bound integer field yet: lists read theirs in code
    case Type::kWindows: b.read_custom(m, leaf, out); break;
  }
  return true;
}

/// The field's value as YAML text (numbers exact, texts quoted).
template <typename T>
std::string value_text(const Field<T>& f, const T& in) {
  using namespace yaml_strict;
  T& c = const_cast<T&>(in);  // the accessors return references; nothing is modified
  const Binding<T>& b = f.bind;
  switch (f.key.type) {
    case Type::kNumber: return number_text(b.num(c));
    case Type::kVec3: {
      const Vec3& v = b.vec3(c);
      return "[" + number_text(v[0]) + ", " + number_text(v[1]) + ", " + number_text(v[2]) + "]";
    }
    case Type::kBool: return b.flag(c) ? "true" : "false";
    case Type::kUnsigned: return int_text(b.unsigned_int(c));
    case Type::kPath:
    case Type::kText:
    case Type::kTime: return yaml_strict::quoted(b.text(c));
    case Type::kChoice: {
      const int v = b.get_choice(c);
      for (std::size_t i = 0; i < f.key.choices.size(); ++i) {
        if (b.choice_values[i] == v) return f.key.choices[i];
      }
      return "";
    }
    case Type::kInteger:
    case Type::kWindows: return b.write_custom(c);
  }
  return "";
}

/// The keys of a table with their defaults filled in from a default-constructed T.
template <typename T>
std::vector<Key> keys_with_defaults(const std::vector<Field<T>>& fields, const std::string& prefix = "") {
  const T defaults{};
  std::vector<Key> keys;
  for (const Field<T>& f : fields) {
    Key k = f.key;
    k.path = prefix + k.path;
    if (k.default_text.empty()) k.default_text = value_text(f, defaults);
    keys.push_back(std::move(k));
  }
  return keys;
}

}  // namespace auvgrav::io::schema
