#pragma once
/// @file input_profile.hpp
/// Input profiles: how to read a real logger's triax or navigation file (README "Real loggers' files"). A profile
/// says how lines split (delimiters, whitespace, names for a file without a header, comment lines,
/// NMEA-style sentence and checksum), how time is written (ISO 8601, Unix seconds, GPS week + seconds
/// of week, a strptime pattern), where each of our columns comes from with its unit or scale, and the
/// frame and angle switches (NED velocities, FRD sensor axes, radians). Profiles are strict YAML
/// (io/config/input_profile_file.hpp); `--column OURS=EXPR` builds or amends one on the command line.
///
/// Order of a value's conversions: file number × scale + offset (a unit is a scale, and an offset for
/// kelvin / °F), then the switches: radians → degrees (lat, lon, heading, pitch, roll), NED → ENU
/// (v_up = −v_down), FRD → our sensor axes (models/frames.hpp: x = file y, y = file x, z = −file z;
/// conventions.hpp: sensor X starboard/east, Y forward/north, Z up).
///
/// Time. GPS time = 1980-01-06T00:00:00Z + week × 604 800 s + seconds of week, without leap seconds;
/// UTC = GPS time − (GPS − UTC). GPS − UTC comes from the leap-second table below (18 s since
/// 2017-01-01; the table holds every step since 1980) unless the profile fixes it (`leap_seconds: N`).
/// The week is the full week count (no 1024-week rollover is undone). Seconds of week are read to the
/// ns like Unix seconds. A strptime pattern is read as UTC; fractional seconds may follow the seconds
/// field (".123456789", up to 9 digits), then an optional 'Z'.
///
/// Bad lines are skipped and counted like the native readers' (csv_reader.hpp), "file:line: reason in
/// column 'THEIRS' (ours)"; a bad NMEA checksum is a bad line (BadLine::kNotANumber reason text
/// "checksum"). Lines of other sentences, comment lines and the skip_lines are not data: not counted.

#include "auvgrav/io/formats/csv_reader.hpp"

#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace auvgrav::io {

/// Where one of our columns comes from: ours = file value × scale + offset.
struct ColumnSource {
  std::string column;  ///< the file's column name (header, or InputProfile::names)
  double scale = 1.0;
  double offset = 0.0;
  std::string unit;  ///< the unit the scale came from ("" = scale given as a number), for messages
};

enum class TimeFormat { kAuto, kIso, kUnix, kGpsWeekSeconds, kStrftime };

struct InputProfile {
  enum class Checksum { kNone, kNmea, kNovatelCrc32, kStrip };
  std::string name;            ///< the profile file (or "--column"), for messages
  std::string stream;          ///< "triax" or "nav"
  std::string delimiters = ",";  ///< every character separates fields (e.g. ",;" for NovAtel ASCII)
  bool whitespace = false;     ///< fields separated by runs of spaces/tabs (delimiters ignored)
  std::vector<std::string> names;  ///< the file has no header line: its fields, in order
  std::uint32_t skip_lines = 0;    ///< lines before the header (or the data) passed over
  std::string comment;             ///< a line starting with this is ignored (e.g. "#", ";")
  std::string sentence;            ///< only lines whose first field equals this are read (e.g. "$VNINS")
  Checksum checksum = Checksum::kNone;  ///< nmea: "*hh" XOR of the bytes between '$' and '*' verified
                                        ///< and removed; novatel_crc32: "#...*xxxxxxxx" CRC-32 verified and
                                        ///< removed; strip: text from the last '*' removed unverified
  TimeFormat time_format = TimeFormat::kAuto;  ///< auto = as the native readers (ISO or Unix seconds)
  std::string time_column = "time";
  std::string time_pattern;      ///< kStrftime: a strptime(3) pattern, e.g. "%Y/%m/%d %H:%M:%S"
  std::string gps_week_column;   ///< kGpsWeekSeconds: the week column (time_column = seconds of week)
  std::optional<int> leap_seconds;  ///< GPS − UTC fixed by the profile; absent = gps_minus_utc_s()
  bool nav_ned = false;     ///< nav: velocities north, east, down (key v_down_mps instead of v_up_mps)
  bool sensor_frd = false;  ///< triax: axes forward, right, down
  bool radians = false;     ///< nav: lat, lon, heading, pitch, roll in radians
  std::map<std::string, ColumnSource> columns;  ///< our column (csv.hpp names, v_down_mps) → source

  /// Checks the profile against the stream's columns (unknown keys, required columns, NED/FRD keys,
  /// time settings). @throws std::invalid_argument naming the profile and the key.
  void validate() const;
  /// The source of our column `ours`: the mapped one, else the file column of that name.
  ColumnSource source(const std::string& ours) const;
};

/// Our column keys a profile of this stream may map ("triax": csv.hpp's triax columns; "nav": nav's
/// plus v_down_mps).
const std::vector<std::string>& profile_columns(const std::string& stream);

/// "ACCX", "ACCX*1e-5", "ACCX*1e-5+0.2", "ACCX/100", "TEMP[K]", "ACCX[ug]" → ColumnSource for our
/// column `ours` (the unit must fit its quantity: _mps2 acceleration, _mps speed, _m length, _deg angle,
/// _degC temperature). @throws std::invalid_argument naming the text.
ColumnSource parse_column_expression(const std::string& ours, const std::string& text);
/// A unit name for our column `ours` → scale and offset (SI; see parse_column_expression).
/// @throws std::invalid_argument listing the units known for that quantity.
void unit_scale(const std::string& ours, const std::string& unit, double& scale, double& offset);

/// GPS − UTC in whole seconds at the GPS time t_gps_s (seconds since 1980-01-06T00:00:00 GPS): the IERS
/// leap seconds since 1980 (0 before 1981-07-01, 18 from 2017-01-01; none announced since, up to the
/// IERS Bulletin C of this writing: a later one needs `leap_seconds:` in the profile until added here).
int gps_minus_utc_s(std::int64_t t_gps_s);
/// UTC ns from GPS week and seconds of week in ns (leap_seconds = GPS − UTC, or the table when absent).
std::int64_t utc_ns_from_gps(std::int64_t week, std::int64_t seconds_of_week_ns, std::optional<int> leap_seconds);
/// Parses `text` with a strptime pattern as UTC, fractional seconds after the pattern allowed (see the
/// file comment). Returns false (and why) when it does not match.
bool parse_strftime_utc_ns(std::string_view text, const std::string& pattern, std::int64_t& t_ns, std::string* why);

/// Readers over a profile (implemented with the native readers' stream in csv_reader.cpp: the same
/// line buffer, number parsing, bad-line accounting and file-order checks).
std::unique_ptr<TriaxSource> open_profiled_triax(const std::vector<std::string>& paths, const InputProfile& profile);
std::unique_ptr<NavSource> open_profiled_nav(const std::vector<std::string>& paths, const InputProfile& profile);

}  // namespace auvgrav::io
