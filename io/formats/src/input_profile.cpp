// Input profiles (input_profile.hpp): column expressions, units, GPS time, strptime times, checks.
// The readers over a profile are in csv_reader.cpp (they share its stream).

#include "auvgrav/io/formats/input_profile.hpp"

#include "auvgrav/models/conventions.hpp"
#include "auvgrav/models/time.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstring>
#include <ctime>
#include <stdexcept>
#include <utility>

namespace auvgrav::io {

namespace {

std::string join(const std::vector<std::string>& v) {
  std::string s;
  for (std::size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + v[i];
  return s;
}

bool ends_with(const std::string& s, const char* suffix) {
  const std::size_t n = std::strlen(suffix);
  return s.size() >= n && s.compare(s.size() - n, n, suffix) == 0;
}

struct Unit {
  const char* name;
  double scale;
  double offset;
};

// Units by quantity, to SI (and our degrees / °C). g is standard gravity (conventions.hpp), used only
// to convert a sensor's "g" output, never as local gravity.
const std::vector<Unit>& units_for(const std::string& ours, const char*& quantity) {
  static const std::vector<Unit> accel = {{"mps2", 1.0, 0},
                                          {"g", kStandardGravity_mps2, 0},
                                          {"mg", kStandardGravity_mps2 * 1e-3, 0},
                                          {"ug", kStandardGravity_mps2 * 1e-6, 0},
                                          {"gal", 1e-2, 0},
                                          {"mgal", 1e-5, 0},
                                          {"ugal", 1e-8, 0}};
  static const std::vector<Unit> speed = {
      {"mps", 1.0, 0}, {"cmps", 1e-2, 0}, {"mmps", 1e-3, 0}, {"kmph", 1.0 / 3.6, 0}, {"knot", 1852.0 / 3600.0, 0}};
  static const std::vector<Unit> length = {{"m", 1.0, 0}, {"cm", 1e-2, 0}, {"mm", 1e-3, 0}, {"km", 1e3, 0}, {"ft", 0.3048, 0}};
  static const std::vector<Unit> angle = {{"deg", 1.0, 0}, {"rad", 180.0 / M_PI, 0}, {"mrad", 0.18 / M_PI, 0}};
  static const std::vector<Unit> temp = {{"degC", 1.0, 0}, {"K", 1.0, -273.15}, {"degF", 5.0 / 9.0, -32.0 * 5.0 / 9.0}};
  static const std::vector<Unit> none = {};
  if (ends_with(ours, "_mps2")) return quantity = "acceleration", accel;
  if (ends_with(ours, "_mps")) return quantity = "speed", speed;
  if (ends_with(ours, "_degC")) return quantity = "temperature", temp;
  if (ends_with(ours, "_deg")) return quantity = "angle", angle;
  if (ends_with(ours, "_m")) return quantity = "length", length;
  return quantity = "a count or time (no unit)", none;
}

bool parse_number(std::string_view s, double& v) {
  if (!s.empty() && s[0] == '+') s.remove_prefix(1);
  const auto r = std::from_chars(s.data(), s.data() + s.size(), v);
  return r.ec == std::errc() && r.ptr == s.data() + s.size() && std::isfinite(v);
}

std::string trimmed(std::string s) {
  const auto b = s.find_first_not_of(" \t");
  if (b == std::string::npos) return {};
  const auto e = s.find_last_not_of(" \t");
  return s.substr(b, e - b + 1);
}

}  // namespace

const std::vector<std::string>& profile_columns(const std::string& stream) {
  static const std::vector<std::string> triax = TriaxReader::columns();
  static const std::vector<std::string> nav = [] {
    auto v = NavReader::columns();
    v.insert(v.begin() + 7, "v_down_mps");
    return v;
  }();
  static const std::vector<std::string> none;
  if (stream == "triax") return triax;
  if (stream == "nav") return nav;
  return none;
}

void unit_scale(const std::string& ours, const std::string& unit, double& scale, double& offset) {
  const char* quantity = "";
  const auto& table = units_for(ours, quantity);
  for (const auto& u : table) {
    if (unit == u.name) {
      scale = u.scale;
      offset = u.offset;
      return;
    }
  }
  std::vector<std::string> known;
  for (const auto& u : table) known.emplace_back(u.name);
  throw std::invalid_argument("unknown unit '" + unit + "' for " + ours + " (" + quantity + (known.empty() ? "" : ": ") +
                              join(known) + ")");
}

ColumnSource parse_column_expression(const std::string& ours, const std::string& text) {
  const auto fail = [&](const std::string& why) -> ColumnSource {
    throw std::invalid_argument("column expression '" + text + "' for " + ours + ": " + why +
                                " (forms: NAME, NAME*k, NAME/k, NAME*k+c, NAME[unit])");
  };
  ColumnSource src;
  std::string t = trimmed(text);
  if (t.empty()) return fail("empty");
  if (t.back() == ']') {
    const auto lb = t.rfind('[');
    if (lb == std::string::npos || lb == 0) return fail("'[unit]' without a column name");
    src.unit = trimmed(t.substr(lb + 1, t.size() - lb - 2));
    src.column = trimmed(t.substr(0, lb));
    unit_scale(ours, src.unit, src.scale, src.offset);
    if (src.column.find_first_of("*/") != std::string::npos) return fail("a unit and a scale together");
    return src;
  }
  const auto op = t.find_first_of("*/");
  if (op == std::string::npos) {
    src.column = t;
    return src;
  }
  src.column = trimmed(t.substr(0, op));
  if (src.column.empty()) return fail("no column name");
  std::string rest = t.substr(op + 1);
  // The offset: the last '+' or '-' that is not an exponent's sign and not the number's own sign.
  std::size_t off = std::string::npos;
  for (std::size_t i = 1; i < rest.size(); ++i) {
    if ((rest[i] == '+' || rest[i] == '-') && rest[i - 1] != 'e' && rest[i - 1] != 'E') off = i;
  }
  double k = 0, c = 0;
  if (!parse_number(trimmed(rest.substr(0, off)), k)) return fail("not a number after '" + std::string(1, t[op]) + "'");
  if (off != std::string::npos) {
    const bool minus = rest[off] == '-';
    if (!parse_number(trimmed(rest.substr(off + 1)), c)) return fail("not a number as the offset");
    if (minus) c = -c;
  }
  if (t[op] == '/') {
    if (k == 0) return fail("division by zero");
    k = 1.0 / k;
  }
  if (k == 0) return fail("a zero scale");
  src.scale = k;
  src.offset = c;
  return src;
}

ColumnSource InputProfile::source(const std::string& ours) const {
  const auto it = columns.find(ours);
  if (it != columns.end()) return it->second;
  ColumnSource s;
  s.column = ours;
  return s;
}

void InputProfile::validate() const {
  const std::string where = "input profile '" + name + "'";
  const auto& keys = profile_columns(stream);
  if (keys.empty()) throw std::invalid_argument(where + ": stream must be triax or nav, got '" + stream + "'");
  for (const auto& c : columns) {
    if (std::find(keys.begin(), keys.end(), c.first) == keys.end() || c.first == "time")
      throw std::invalid_argument(where + ": unknown " + stream + " column '" + c.first + "'" +
                                  (c.first == "time" ? " (the time column is set under time:)" : "") +
                                  " (known: " + join(keys) + ")");
    if (c.second.column.empty()) throw std::invalid_argument(where + ": empty file column for '" + c.first + "'");
    if ((c.first == "seq" || c.first == "status" || c.first == "quality") &&
        (c.second.scale != 1.0 || c.second.offset != 0.0))
      throw std::invalid_argument(where + ": '" + c.first + "' is an integer column: no scale, offset or unit");
    if (!std::isfinite(c.second.scale) || c.second.scale == 0 || !std::isfinite(c.second.offset))
      throw std::invalid_argument(where + ": scale of '" + c.first + "' must be finite and non-zero");
  }
  if (stream == "nav") {
    const bool down = columns.count("v_down_mps") > 0, up = columns.count("v_up_mps") > 0;
    if (nav_ned && up)
      throw std::invalid_argument(where + ": velocity_frame ned takes v_down_mps (north, east, down), not v_up_mps");
    if (!nav_ned && down)
      throw std::invalid_argument(where + ": v_down_mps needs velocity_frame: ned (or map v_up_mps with scale -1)");
  }
  if (stream == "triax" && radians) throw std::invalid_argument(where + ": angles apply to nav profiles only");
  if (stream == "nav" && sensor_frd) throw std::invalid_argument(where + ": sensor_frame applies to triax profiles only");
  if (time_column.empty()) throw std::invalid_argument(where + ": empty time column");
  if (time_format == TimeFormat::kGpsWeekSeconds && gps_week_column.empty())
    throw std::invalid_argument(where + ": time format gps_week_seconds needs time.week_column");
  if (time_format != TimeFormat::kGpsWeekSeconds && (!gps_week_column.empty() || leap_seconds))
    throw std::invalid_argument(where + ": time.week_column / leap_seconds belong to format gps_week_seconds");
  if (time_format == TimeFormat::kStrftime && time_pattern.empty())
    throw std::invalid_argument(where + ": time format strftime needs time.pattern");
  if (time_format != TimeFormat::kStrftime && !time_pattern.empty())
    throw std::invalid_argument(where + ": time.pattern belongs to format strftime");
  if (leap_seconds && (*leap_seconds < 0 || *leap_seconds > 100))
    throw std::invalid_argument(where + ": leap_seconds (GPS - UTC) must be in [0, 100] s");
  if (!whitespace && delimiters.empty()) throw std::invalid_argument(where + ": empty delimiter");
  if (checksum == Checksum::kNmea && sentence.empty())
    throw std::invalid_argument(where + ": checksum nmea needs the sentence (e.g. $VNINS)");
  std::vector<std::string> used;
  for (const auto& k : keys) {
    if (k == "time") continue;
    if (columns.count(k)) used.push_back(columns.at(k).column);
  }
  if (!names.empty()) {
    std::vector<std::string> want = used;
    want.push_back(time_column);
    if (!gps_week_column.empty()) want.push_back(gps_week_column);
    for (const auto& w : want)
      if (std::find(names.begin(), names.end(), w) == names.end())
        throw std::invalid_argument(where + ": column '" + w + "' is not among names (" + join(names) + ")");
  }
}

// ---------------------------------------------------------------------------------------------------------
// GPS time

namespace {
constexpr std::int64_t kGpsEpochUnixS = 315964800;  // 1980-01-06T00:00:00Z
constexpr std::int64_t kWeekS = 604800;
// UTC dates from which GPS − UTC is 1, 2, … 18 s (IERS Bulletin C; leap second inserted at the end of
// the day before).
struct LeapDate {
  int y;
  unsigned m;
};
constexpr LeapDate kLeapDates[] = {{1981, 7}, {1982, 7}, {1983, 7}, {1985, 7}, {1988, 1}, {1990, 1},
                                   {1991, 1}, {1992, 7}, {1993, 7}, {1994, 7}, {1996, 1}, {1997, 7},
                                   {1999, 1}, {2006, 1}, {2009, 1}, {2012, 7}, {2015, 7}, {2017, 1}};
}  // namespace

int gps_minus_utc_s(std::int64_t t_gps_s) {
  int n = 0;
  for (std::size_t i = 0; i < sizeof kLeapDates / sizeof kLeapDates[0]; ++i) {
    const std::int64_t utc_unix = models::days_from_civil(kLeapDates[i].y, kLeapDates[i].m, 1) * 86400;
    // That UTC instant in GPS seconds: the offset already in force then is i + 1.
    const std::int64_t gps = utc_unix - kGpsEpochUnixS + static_cast<std::int64_t>(i + 1);
    if (t_gps_s >= gps) n = static_cast<int>(i + 1);
  }
  return n;
}

std::int64_t utc_ns_from_gps(std::int64_t week, std::int64_t seconds_of_week_ns, std::optional<int> leap_seconds) {
  const std::int64_t gps_ns = week * kWeekS * kNsPerSecond + seconds_of_week_ns;
  const int leap = leap_seconds ? *leap_seconds : gps_minus_utc_s(gps_ns / kNsPerSecond);
  return gps_ns + (kGpsEpochUnixS - leap) * kNsPerSecond;
}

// ---------------------------------------------------------------------------------------------------------
// strptime times

bool parse_strftime_utc_ns(std::string_view text, const std::string& pattern, std::int64_t& t_ns, std::string* why) {
  char buf[128];
  if (text.size() >= sizeof buf) {
    if (why) *why = "time text longer than 127 characters";
    return false;
  }
  std::memcpy(buf, text.data(), text.size());
  buf[text.size()] = '\0';
  std::tm tm{};
  const char* p = ::strptime(buf, pattern.c_str(), &tm);
  if (!p) {
    if (why) *why = "'" + std::string(text) + "' does not match the pattern '" + pattern + "'";
    return false;
  }
  std::int64_t frac = 0;
  if (*p == '.') {
    ++p;
    int n = 0;
    std::int64_t scale = 100'000'000;
    while (*p >= '0' && *p <= '9') {
      if (++n > 9) {
        if (why) *why = "more than 9 fractional digits in '" + std::string(text) + "'";
        return false;
      }
      frac += (*p - '0') * scale;
      scale /= 10;
      ++p;
    }
    if (n == 0) {
      if (why) *why = "no digit after the '.' in '" + std::string(text) + "'";
      return false;
    }
  }
  if (*p == 'Z') ++p;
  if (*p != '\0') {
    if (why) *why = "text after the time in '" + std::string(text) + "' (pattern '" + pattern + "')";
    return false;
  }
  const std::int64_t days = models::days_from_civil(tm.tm_year + 1900, static_cast<unsigned>(tm.tm_mon + 1),
                                                    static_cast<unsigned>(tm.tm_mday));
  t_ns = ((days * 86400 + tm.tm_hour * 3600 + tm.tm_min * 60 + tm.tm_sec) * kNsPerSecond) + frac;
  return true;
}

}  // namespace auvgrav::io
