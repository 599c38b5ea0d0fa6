// The ROS 2 interface package io/dds/msg/ declares the same types as io/dds/idl/, field by field.
//
// There is no ROS 2 on Debian 12 to run rosidl, so this test parses both sides and applies the ROS 2
// mapping itself. Sources: ROS 2 design, "Interface definition using .msg / .srv / .action files"
// (design.ros2.org/articles/legacy_interface_definition.html: the .msg → IDL type table, field and type
// naming rules) and "IDL - Interface Definition and Language Mapping" (articles/idl_interface_definition.html:
// IDL 4.2 int16/int32/int64… are the same types as short/long/long long…).
//
//   .msg            IDL                    .msg            IDL
//   bool            boolean                int32           long            (= int32)
//   byte            octet                  uint32          unsigned long   (= uint32)
//   char            uint8                  int64           long long       (= int64)
//   float32         float                  uint64          unsigned long long
//   float64         double                 string          string
//   int8 / uint8    int8 / uint8           string<=N       string<N>
//   int16 / uint16  short / unsigned short wstring(<=N)    wstring(<N>)
//   T[N]            T name[N]              T[] / T[<=N]    sequence<T> / sequence<T, N>
//   pkg/Type        pkg::msg::Type (e.g. builtin_interfaces/Time = struct { int32 sec; uint32 nanosec; })
//
// Also checked: one .idl per .msg and back, module auvgrav_msgs::msg (= package.xml <name>), struct name =
// file name, @final, the ROS 2 naming rules, and that CMakeLists.ros2.txt lists every .msg.
#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace fs = std::filesystem;

namespace {

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read " + p.string());
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r\n");
  if (b == std::string::npos) return "";
  const auto e = s.find_last_not_of(" \t\r\n");
  return s.substr(b, e - b + 1);
}

/// Collapses runs of blanks to one space and removes blanks next to < > , [ ].
std::string squeeze(const std::string& s) {
  std::string out;
  bool blank = false;
  for (char c : s) {
    if (std::isspace(static_cast<unsigned char>(c))) {
      blank = true;
      continue;
    }
    const bool tight = c == '<' || c == '>' || c == ',' || c == '[' || c == ']';
    const bool prev_tight = !out.empty() && (out.back() == '<' || out.back() == ',' || out.back() == '[');
    if (blank && !out.empty() && !tight && !prev_tight) out += ' ';
    out += c;
    blank = false;
  }
  return out;
}

struct Field {
  std::string type;  ///< IDL spelling, canonical (see idl_type_of_msg / canonical_idl)
  std::string name;
  int line = 0;      ///< where it was declared
};

// ---- .msg → IDL --------------------------------------------------------------------------------------

/// The IDL type of a .msg base type (no array suffix). pkg: the package of the .msg (for bare names).
/// std::nullopt for something that is not a .msg type.
std::optional<std::string> idl_base_of_msg(const std::string& t, const std::string& pkg) {
  static const std::map<std::string, std::string> primitive = {
      {"bool", "boolean"},       {"byte", "octet"},       {"char", "uint8"},     {"float32", "float"},
      {"float64", "double"},     {"int8", "int8"},        {"uint8", "uint8"},    {"int16", "short"},
      {"uint16", "unsigned short"}, {"int32", "long"},   {"uint32", "unsigned long"},
      {"int64", "long long"},    {"uint64", "unsigned long long"}, {"string", "string"}, {"wstring", "wstring"}};
  if (const auto it = primitive.find(t); it != primitive.end()) return it->second;
  std::smatch m;
  static const std::regex bounded(R"(^(w?string)<=([1-9][0-9]*)$)");
  if (std::regex_match(t, m, bounded)) return m[1].str() + "<" + m[2].str() + ">";
  static const std::regex nested(R"(^(?:([a-z][a-z0-9_]*)/)?([A-Z][A-Za-z0-9]*)$)");
  if (std::regex_match(t, m, nested)) return (m[1].matched ? m[1].str() : pkg) + "::msg::" + m[2].str();
  return std::nullopt;
}

/// The IDL member (type + name suffix) of a .msg field type. Returns {type, array_suffix}.
std::optional<std::pair<std::string, std::string>> idl_type_of_msg(const std::string& t, const std::string& pkg) {
  std::smatch m;
  static const std::regex array(R"(^(.+)\[(<=)?([0-9]*)\]$)");
  if (std::regex_match(t, m, array)) {
    const auto base = idl_base_of_msg(m[1].str(), pkg);
    if (!base) return std::nullopt;
    const bool bounded = m[2].matched;
    const std::string n = m[3].str();
    if (n.empty() && !bounded) return std::make_pair("sequence<" + *base + ">", std::string());  // T[]
    if (n.empty()) return std::nullopt;                                                            // T[<=]
    if (bounded) return std::make_pair("sequence<" + *base + "," + n + ">", std::string());      // T[<=N]
    return std::make_pair(*base, "[" + n + "]");                                                   // T[N]
  }
  const auto base = idl_base_of_msg(t, pkg);
  if (!base) return std::nullopt;
  return std::make_pair(*base, std::string());
}

/// Parses a .msg file into fields with IDL types; errors (file:line) go to `errors`.
std::vector<Field> parse_msg(const std::string& text, const std::string& file, const std::string& pkg,
                             std::vector<std::string>& errors) {
  std::vector<Field> out;
  std::istringstream in(text);
  std::string line;
  int n = 0;
  static const std::regex field_name(R"(^(?!.*__)(?!.*_$)[a-z][a-z0-9_]*$)");  // ROS 2 field-name rule
  while (std::getline(in, line)) {
    ++n;
    const auto hash = line.find('#');
    const std::string body = trim(hash == std::string::npos ? line : line.substr(0, hash));
    if (body.empty()) continue;
    std::istringstream ts(body);
    std::string type, name, extra;
    ts >> type >> name;
    if (name.empty()) {
      errors.push_back(file + ":" + std::to_string(n) + ": a field needs a type and a name: '" + body + "'");
      continue;
    }
    if (ts >> extra) {  // a default value or a constant (NAME=VALUE): neither is a struct member layout
      errors.push_back(file + ":" + std::to_string(n) + ": defaults/constants are not handled by this check: '" +
                       body + "'");
      continue;
    }
    if (!std::regex_match(name, field_name)) {
      errors.push_back(file + ":" + std::to_string(n) + ": '" + name + "' breaks the ROS 2 field-name rule " +
                       "(lower case, digits, single underscores)");
    }
    const auto idl = idl_type_of_msg(type, pkg);
    if (!idl) {
      errors.push_back(file + ":" + std::to_string(n) + ": unknown .msg type '" + type + "'");
      continue;
    }
    out.push_back({squeeze(idl->first), name + idl->second, n});
  }
  return out;
}

// ---- IDL ---------------------------------------------------------------------------------------------

/// IDL 4.2 integer aliases → the classic spellings (the same types).
std::string canonical_idl(std::string t) {
  static const std::vector<std::pair<std::regex, std::string>> alias = {
      {std::regex(R"(\bint16\b)"), "short"},          {std::regex(R"(\buint16\b)"), "unsigned short"},
      {std::regex(R"(\bint32\b)"), "long"},           {std::regex(R"(\buint32\b)"), "unsigned long"},
      {std::regex(R"(\bint64\b)"), "long long"},      {std::regex(R"(\buint64\b)"), "unsigned long long"}};
  t = squeeze(t);
  for (const auto& [re, to] : alias) t = std::regex_replace(t, re, to);
  return squeeze(t);
}

std::string strip_idl_comments(const std::string& s) {
  std::string out;
  for (std::size_t i = 0; i < s.size();) {
    if (s.compare(i, 2, "//") == 0) {
      i = s.find('\n', i);
      if (i == std::string::npos) break;
    } else if (s.compare(i, 2, "/*") == 0) {
      const auto e = s.find("*/", i + 2);
      i = e == std::string::npos ? s.size() : e + 2;
    } else {
      out += s[i++];
    }
  }
  return out;
}

struct IdlStruct {
  std::vector<std::string> modules;  ///< enclosing modules, outermost first
  std::string name;
  std::set<std::string> annotations;
  std::vector<Field> fields;
};

/// Parses an IDL file with one struct in nested modules (what io/dds/idl/ holds).
IdlStruct parse_idl(const std::string& text, const std::string& file, std::vector<std::string>& errors) {
  IdlStruct s;
  const std::string src = strip_idl_comments(text);
  std::smatch m;
  std::string rest = src;
  static const std::regex module_re(R"(^\s*module\s+([A-Za-z_][A-Za-z0-9_]*)\s*\{)");
  while (std::regex_search(rest, m, module_re)) {
    s.modules.push_back(m[1].str());
    rest = m.suffix().str();
  }
  static const std::regex struct_re(R"(^((?:\s*@[A-Za-z_]+(?:\([^)]*\))?)*)\s*struct\s+([A-Za-z_][A-Za-z0-9_]*)\s*\{([^}]*)\})");
  if (!std::regex_search(rest, m, struct_re)) {
    errors.push_back(file + ": no struct found inside the modules");
    return s;
  }
  std::istringstream ann(m[1].str());
  for (std::string a; ann >> a;) s.annotations.insert(a);
  s.name = m[2].str();
  // Members: "type name;" or "type name[N];" — the name is the last identifier (with its array suffix).
  std::istringstream body(m[3].str());
  static const std::regex member_re(R"(^(.*[^\s])\s+([A-Za-z_][A-Za-z0-9_]*(?:\s*\[\s*[0-9]+\s*\])*)$)");
  for (std::string decl; std::getline(body, decl, ';');) {
    decl = trim(decl);
    if (decl.empty()) continue;
    std::smatch mm;
    if (!std::regex_match(decl, mm, member_re)) {
      errors.push_back(file + ": cannot read member '" + decl + "'");
      continue;
    }
    s.fields.push_back({canonical_idl(mm[1].str()), squeeze(mm[2].str()), 0});
  }
  return s;
}

// ---- comparison --------------------------------------------------------------------------------------

/// Differences between a .msg's fields and an IDL struct's members, one line each (empty = same).
std::vector<std::string> compare(const std::vector<Field>& msg, const std::vector<Field>& idl,
                                 const std::string& msg_file) {
  std::vector<std::string> d;
  const std::size_t n = std::max(msg.size(), idl.size());
  for (std::size_t i = 0; i < n; ++i) {
    if (i >= msg.size()) {
      d.push_back(msg_file + ": field " + std::to_string(i + 1) + " missing (IDL has '" + idl[i].type + " " +
                  idl[i].name + "')");
    } else if (i >= idl.size()) {
      d.push_back(msg_file + ":" + std::to_string(msg[i].line) + ": '" + msg[i].name + "' is not in the IDL");
    } else if (msg[i].name != idl[i].name || msg[i].type != idl[i].type) {
      d.push_back(msg_file + ":" + std::to_string(msg[i].line) + ": field " + std::to_string(i + 1) + " is '" +
                  msg[i].type + " " + msg[i].name + "' in IDL terms, the IDL has '" + idl[i].type + " " +
                  idl[i].name + "'");
    }
  }
  return d;
}

std::string join(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) s += "  " + x + "\n";
  return s;
}

std::set<std::string> stems(const fs::path& dir, const std::string& ext) {
  std::set<std::string> out;
  for (const auto& e : fs::directory_iterator(dir)) {
    if (e.path().extension() == ext) out.insert(e.path().stem().string());
  }
  return out;
}

std::string package_name() {
  const std::string xml = slurp(fs::path(AUVGRAV_MSG_DIR) / "package.xml");
  std::smatch m;
  static const std::regex name_re(R"(<name>\s*([^<\s]+)\s*</name>)");
  return std::regex_search(xml, m, name_re) ? m[1].str() : "";
}

// ---- the mapping itself -------------------------------------------------------------------------------

TEST(Ros2MsgMapping, FollowsTheRos2DesignTable) {
  struct Case {
    const char* msg;
    const char* idl_type;
    const char* suffix;
  };
  const Case cases[] = {
      {"bool", "boolean", ""},
      {"byte", "octet", ""},
      {"char", "uint8", ""},
      {"float32", "float", ""},
      {"float64", "double", ""},
      {"int8", "int8", ""},
      {"uint8", "uint8", ""},
      {"int16", "short", ""},
      {"uint16", "unsigned short", ""},
      {"int32", "long", ""},
      {"uint32", "unsigned long", ""},
      {"int64", "long long", ""},
      {"uint64", "unsigned long long", ""},
      {"string", "string", ""},
      {"wstring", "wstring", ""},
      {"string<=128", "string<128>", ""},
      {"int64[10]", "long long", "[10]"},
      {"float64[]", "sequence<double>", ""},
      {"float64[<=5]", "sequence<double,5>", ""},
      {"string<=8[3]", "string<8>", "[3]"},
      {"builtin_interfaces/Time", "builtin_interfaces::msg::Time", ""},
      {"Header", "auvgrav_msgs::msg::Header", ""},  // same package
  };
  for (const auto& c : cases) {
    const auto r = idl_type_of_msg(c.msg, "auvgrav_msgs");
    ASSERT_TRUE(r.has_value()) << c.msg;
    EXPECT_EQ(squeeze(r->first), c.idl_type) << c.msg;
    EXPECT_EQ(r->second, c.suffix) << c.msg;
  }
  for (const char* bad : {"float", "double", "int", "string<128", "float64[<=]", "Foo/bar", "uint128"}) {
    EXPECT_FALSE(idl_type_of_msg(bad, "auvgrav_msgs").has_value()) << bad;
  }
  // IDL 4.2 spellings are the same types as the classic ones.
  EXPECT_EQ(canonical_idl("int64"), "long long");
  EXPECT_EQ(canonical_idl("uint32"), "unsigned long");
  EXPECT_EQ(canonical_idl("sequence< int32 , 4 >"), "sequence<long,4>");
  EXPECT_EQ(canonical_idl("unsigned   long"), "unsigned long");
}

TEST(Ros2MsgMapping, BuiltinTimeIsTheRos2Struct) {
  // builtin_interfaces/msg/Time.msg (ROS 2): int32 sec, uint32 nanosec → struct { long sec; unsigned long nanosec; }.
  std::vector<std::string> errors;
  const auto msg = parse_msg("int32 sec\nuint32 nanosec\n", "Time.msg", "builtin_interfaces", errors);
  const auto idl = parse_idl(
      "module builtin_interfaces { module msg { struct Time { int32 sec; uint32 nanosec; }; }; };", "Time.idl", errors);
  EXPECT_TRUE(errors.empty()) << join(errors);
  EXPECT_TRUE(compare(msg, idl.fields, "Time.msg").empty()) << join(compare(msg, idl.fields, "Time.msg"));
}

TEST(Ros2MsgMapping, MismatchesAreFound) {
  std::vector<std::string> errors;
  const auto idl = parse_idl(
      "module p { module msg { @final struct S { long long t_ns; double x; unsigned long flags; }; }; };", "S.idl",
      errors);
  ASSERT_TRUE(errors.empty()) << join(errors);
  ASSERT_EQ(idl.fields.size(), 3u);
  const auto same = parse_msg("int64 t_ns\nfloat64 x  # comment\nuint32 flags\n", "S.msg", "p", errors);
  EXPECT_TRUE(compare(same, idl.fields, "S.msg").empty());
  const char* wrong[] = {
      "int32 t_ns\nfloat64 x\nuint32 flags\n",    // type
      "int64 t_ns\nuint32 flags\nfloat64 x\n",    // order
      "int64 t_ns\nfloat64 y\nuint32 flags\n",    // name
      "int64 t_ns\nfloat64 x\n",                  // missing
      "int64 t_ns\nfloat64 x\nuint32 flags\nbool extra\n",  // extra
      "int64 t_ns\nfloat32 x\nuint32 flags\n",    // float32 ≠ double
      "int64 t_ns\nfloat64[2] x\nuint32 flags\n", // array
  };
  for (const char* w : wrong) {
    std::vector<std::string> e;
    const auto msg = parse_msg(w, "S.msg", "p", e);
    EXPECT_FALSE(compare(msg, idl.fields, "S.msg").empty()) << w;
  }
  std::vector<std::string> e;
  parse_msg("int64 T_ns\nfloat64 x_\n", "S.msg", "p", e);
  EXPECT_EQ(e.size(), 2u) << join(e);  // both names break the ROS 2 rule
}

// ---- the shipped files ---------------------------------------------------------------------------------

TEST(Ros2MsgFiles, EveryMsgHasItsIdlAndBack) {
  const auto msgs = stems(AUVGRAV_MSG_DIR, ".msg");
  const auto idls = stems(AUVGRAV_IDL_DIR, ".idl");
  EXPECT_EQ(msgs, idls);
  EXPECT_EQ(msgs, (std::set<std::string>{"EngineStatus", "GravityOutput", "NavSolution", "SourceStatus", "TriaxSample"}));
  const std::string cmake = slurp(fs::path(AUVGRAV_MSG_DIR) / "CMakeLists.ros2.txt");
  for (const auto& m : msgs) {
    EXPECT_NE(cmake.find("\"msg/" + m + ".msg\""), std::string::npos) << "CMakeLists.ros2.txt does not list " << m;
  }
  EXPECT_EQ(package_name(), "auvgrav_msgs");
}

TEST(Ros2MsgFiles, FieldByFieldTheSameAsTheIdl) {
  const std::string pkg = package_name();
  ASSERT_FALSE(pkg.empty());
  static const std::regex type_name(R"(^[A-Z][A-Za-z0-9]*$)");  // ROS 2 message-name rule
  for (const auto& stem : stems(AUVGRAV_MSG_DIR, ".msg")) {
    SCOPED_TRACE(stem);
    std::vector<std::string> errors;
    const fs::path msg_path = fs::path(AUVGRAV_MSG_DIR) / (stem + ".msg");
    const fs::path idl_path = fs::path(AUVGRAV_IDL_DIR) / (stem + ".idl");
    const auto msg = parse_msg(slurp(msg_path), msg_path.string(), pkg, errors);
    const auto idl = parse_idl(slurp(idl_path), idl_path.string(), errors);
    EXPECT_TRUE(errors.empty()) << join(errors);
    EXPECT_TRUE(std::regex_match(stem, type_name)) << stem;
    EXPECT_EQ(idl.modules, (std::vector<std::string>{pkg, "msg"})) << idl_path;
    EXPECT_EQ(idl.name, stem) << idl_path;
    EXPECT_EQ(idl.annotations.count("@final"), 1u) << idl_path << ": the wire layout relies on @final";
    EXPECT_FALSE(msg.empty());
    const auto diff = compare(msg, idl.fields, msg_path.string());
    EXPECT_TRUE(diff.empty()) << join(diff);
    std::printf("%s: %zu fields, same names, order and types in %s and %s\n", stem.c_str(), msg.size(),
                msg_path.filename().c_str(), idl_path.filename().c_str());
  }
}

}  // namespace
