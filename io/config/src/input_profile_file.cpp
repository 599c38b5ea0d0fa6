// Input profile files (input_profile_file.hpp), read with the strict YAML machinery (yaml_strict.hpp).

#include "auvgrav/io/config/input_profile_file.hpp"

#include "yaml_strict.hpp"

#include <algorithm>
#include <stdexcept>

namespace auvgrav::io {

using namespace yaml_strict;

namespace {

const std::vector<std::string> kTopKeys = {"stream",  "description",    "delimiter",    "names",  "skip_lines",
                                           "comment", "sentence",       "checksum",     "time",   "velocity_frame",
                                           "sensor_frame", "angles",    "columns"};

std::string one_of(const MapView& m, const std::string& key, const std::vector<std::string>& allowed,
                   const std::string& fallback) {
  std::string v = fallback;
  if (!m.read(key, v)) return v;
  if (std::find(allowed.begin(), allowed.end(), v) == allowed.end()) {
    std::string list;
    for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
    m.fail(key, "'" + v + "' is not one of " + list);
  }
  return v;
}

InputProfile read_profile(const Ctx& ctx, const YAML::Node& root) {
  if (!root.IsMap()) ctx.fail("", root.Mark(), "an input profile is a YAML map");
  const MapView m(ctx, root, "", kTopKeys);
  InputProfile p;
  p.name = ctx.file();
  m.require("stream");
  p.stream = one_of(m, "stream", {"triax", "nav"}, "");
  std::string description;
  m.read("description", description);
  std::string delim;
  if (m.read("delimiter", delim)) {
    if (delim == "whitespace") {
      p.whitespace = true;
    } else {
      m.check("delimiter", !delim.empty(), "empty (give the separator characters, or whitespace)");
      p.delimiters = delim;
    }
  }
  if (m.has("names")) {
    for (const auto& n : list_items(ctx, m.node("names"), m.path("names"))) p.names.push_back(read_text(ctx, n, m.path("names")));
    m.check("names", !p.names.empty(), "an empty list (leave names out when the file has a header)");
  }
  int skip = 0;
  if (m.read("skip_lines", skip, 0, 1000000)) p.skip_lines = static_cast<std::uint32_t>(skip);
  m.read("comment", p.comment);
  m.read("sentence", p.sentence);
  const std::string ck = one_of(m, "checksum", {"none", "nmea", "novatel_crc32", "strip"}, "none");
  p.checksum = ck == "nmea"            ? InputProfile::Checksum::kNmea
               : ck == "novatel_crc32" ? InputProfile::Checksum::kNovatelCrc32
               : ck == "strip"         ? InputProfile::Checksum::kStrip
                                       : InputProfile::Checksum::kNone;
  if (m.has("time")) {
    const MapView t(ctx, m.node("time"), m.path("time"), {"format", "column", "pattern", "week_column", "leap_seconds"});
    const std::string f = one_of(t, "format", {"auto", "iso", "unix", "gps_week_seconds", "strftime"}, "auto");
    p.time_format = f == "iso"                ? TimeFormat::kIso
                    : f == "unix"             ? TimeFormat::kUnix
                    : f == "gps_week_seconds" ? TimeFormat::kGpsWeekSeconds
                    : f == "strftime"         ? TimeFormat::kStrftime
                                              : TimeFormat::kAuto;
    t.read("column", p.time_column);
    t.read("pattern", p.time_pattern);
    t.read("week_column", p.gps_week_column);
    int leap = 0;
    if (t.read("leap_seconds", leap, 0, 100)) p.leap_seconds = leap;
  }
  p.nav_ned = one_of(m, "velocity_frame", {"enu", "ned"}, "enu") == "ned";
  p.sensor_frd = one_of(m, "sensor_frame", {"rfu", "frd"}, "rfu") == "frd";
  p.radians = one_of(m, "angles", {"deg", "rad"}, "deg") == "rad";
  if (m.has("columns")) {
    const auto& keys = profile_columns(p.stream);
    std::vector<std::string> known;
    for (const auto& k : keys)
      if (k != "time") known.push_back(k);
    const MapView c(ctx, m.node("columns"), m.path("columns"), known,
                    {{"time", "the time column is set under time: (column, format)"}});
    for (const auto& k : known) {
      if (!c.has(k)) continue;
      const YAML::Node n = c.node(k);
      try {
        if (n.IsScalar()) {
          p.columns[k] = parse_column_expression(k, read_text(ctx, n, c.path(k)));
        } else {
          const MapView s(ctx, n, c.path(k), {"column", "scale", "offset", "unit"});
          s.require("column");
          ColumnSource src;
          s.read("column", src.column);
          if (s.read("unit", src.unit)) {
            s.check_pair("unit", "scale", !s.has("scale") && !s.has("offset"), "give a unit or scale/offset, not both");
            unit_scale(k, src.unit, src.scale, src.offset);
          }
          s.read("scale", src.scale);
          s.check("scale", src.scale != 0, "a zero scale");
          s.read("offset", src.offset);
          p.columns[k] = src;
        }
      } catch (const std::invalid_argument& e) {
        c.fail(k, e.what());
      }
    }
  }
  try {
    p.validate();
  } catch (const std::invalid_argument& e) {
    ctx.fail("", YAML::Mark::null_mark(), e.what());
  }
  return p;
}

}  // namespace

InputProfile parse_input_profile(const std::string& yaml_text, const std::string& name) {
  const Ctx ctx(name, {});
  return read_profile(ctx, load_document(yaml_text, name));
}

InputProfile load_input_profile(const std::string& path) {
  return parse_input_profile(read_file_text(path, "input profile"), path);
}

void apply_column_option(const std::string& option, InputProfile& triax, InputProfile& nav) {
  const auto fail = [&](const std::string& why) {
    throw std::invalid_argument("--column '" + option + "': " + why +
                                " (expected [triax:|nav:]OURS=EXPR, e.g. ax_mps2=ACCX*1e-5, nav:depth_m=Z[ft])");
  };
  const auto eq = option.find('=');
  if (eq == std::string::npos || eq == 0 || eq + 1 == option.size()) fail("no OURS=EXPR");
  std::string ours = option.substr(0, eq);
  InputProfile* target = nullptr;
  const auto colon = ours.find(':');
  if (colon != std::string::npos) {
    const std::string stream = ours.substr(0, colon);
    ours = ours.substr(colon + 1);
    if (stream == "triax") target = &triax;
    else if (stream == "nav") target = &nav;
    else fail("unknown stream '" + stream + "'");
  }
  if (ours == "time") fail("the time column and format are set in an input profile (time: column, format)");
  const auto in = [&](const std::string& s) {
    const auto& k = profile_columns(s);
    return std::find(k.begin(), k.end(), ours) != k.end();
  };
  if (!target) {
    if (in("triax") && in("nav")) fail("'" + ours + "' is in both streams: prefix it with triax: or nav:");
    if (in("triax")) target = &triax;
    else if (in("nav")) target = &nav;
    else fail("unknown column '" + ours + "'");
  }
  try {
    target->columns[ours] = parse_column_expression(ours, option.substr(eq + 1));
  } catch (const std::invalid_argument& e) {
    fail(e.what());
  }
}

}  // namespace auvgrav::io
