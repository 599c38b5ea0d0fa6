// Track readers for crossover analysis (track_readers.hpp): anomaly.csv, MGD77T, delimited text.

#include "auvgrav/io/formats/track_readers.hpp"

#include "auvgrav/io/formats/csv_reader.hpp"
#include "auvgrav/io/formats/track_writers.hpp"
#include "auvgrav/models/time.hpp"

#include <netcdf.h>

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <stdexcept>
#include <string_view>

namespace auvgrav::io {
namespace {

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t' || s.front() == '\r')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) s.remove_suffix(1);
  return s;
}

void split(std::string_view line, char sep, std::vector<std::string_view>& out) {
  out.clear();
  std::size_t start = 0;
  for (;;) {
    const std::size_t p = line.find(sep, start);
    if (p == std::string_view::npos) {
      out.push_back(line.substr(start));
      return;
    }
    out.push_back(line.substr(start, p - start));
    start = p + 1;
  }
}

void split_any(std::string_view line, std::vector<std::string_view>& out) {  // blanks, TABs and commas
  out.clear();
  std::size_t i = 0;
  const bool commas = line.find(',') != std::string_view::npos;
  while (i < line.size()) {
    if (commas) {
      const std::size_t p = line.find(',', i);
      out.push_back(trim(line.substr(i, p == std::string_view::npos ? std::string_view::npos : p - i)));
      if (p == std::string_view::npos) return;
      i = p + 1;
      if (i == line.size()) out.push_back({});
      continue;
    }
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t' || line[i] == '\r')) ++i;
    if (i >= line.size()) break;
    std::size_t j = i;
    while (j < line.size() && line[j] != ' ' && line[j] != '\t' && line[j] != '\r') ++j;
    out.push_back(line.substr(i, j - i));
    i = j;
  }
}

bool is_nil(std::string_view s) {
  return s.empty() || s == "nan" || s == "NaN" || s == "NAN" || s == "-nan" || s == "null" || s == "NA";
}

bool parse_double(std::string_view s, double& v) {
  s = trim(s);
  if (!s.empty() && s.front() == '+') s.remove_prefix(1);
  if (s.empty()) return false;
  const auto r = std::from_chars(s.data(), s.data() + s.size(), v);
  return r.ec == std::errc() && r.ptr == s.data() + s.size();
}

struct Where {
  const std::string& path;
  std::uint64_t line;
  [[noreturn]] void fail(std::string_view field, const std::string& why) const {
    throw std::runtime_error(path + ":" + std::to_string(line) + ": " + std::string(field) + ": " + why);
  }
};

double number(std::string_view s, const Where& w, std::string_view field) {
  double v = 0;
  if (!parse_double(s, v)) w.fail(field, "not a number: '" + std::string(trim(s)) + "'");
  return v;
}

double value_or_nan(std::string_view s, const Where& w, std::string_view field) {
  s = trim(s);
  if (is_nil(s)) return std::nan("");
  return number(s, w, field);
}

void check_lat(double lat, const Where& w, std::string_view field) {
  if (!std::isfinite(lat) || std::fabs(lat) > 90.0) w.fail(field, "latitude outside [-90, 90]");
}
void check_lon(double lon, const Where& w, std::string_view field) {
  if (!std::isfinite(lon) || std::fabs(lon) > 360.0) w.fail(field, "longitude outside [-360, 360]");
}

std::string base_name(const std::string& path) { return std::filesystem::path(path).filename().string(); }

// Line ids that are text: numbered in order of appearance.
struct LineIds {
  std::map<std::string, std::int64_t, std::less<>> names;
  std::int64_t get(std::string_view s) {
    s = trim(s);
    if (s.empty()) return crossovers::kNoLine;
    std::int64_t v = 0;
    const auto r = std::from_chars(s.data(), s.data() + s.size(), v);
    if (r.ec == std::errc() && r.ptr == s.data() + s.size() && v >= 0) return v;
    auto it = names.find(s);
    if (it != names.end()) return it->second;
    const std::int64_t id = 1000000000 + static_cast<std::int64_t>(names.size());
    names.emplace(std::string(s), id);
    return id;
  }
};

// ---------------------------------------------------------------------------------------------------
// anomaly.csv

crossovers::Track read_anomaly(const std::string& path, std::ifstream& in, const TrackReadOptions& opt, TrackReadInfo& info) {
  std::string line;
  std::getline(in, line);
  std::vector<std::string_view> f;
  split(trim(line), ',', f);
  const std::string field = opt.field.empty() ? "anomaly_mgal" : opt.field;
  int ci_time = -1, ci_lat = -1, ci_lon = -1, ci_line = -1, ci_val = -1, ci_flags = -1;
  for (int i = 0; i < static_cast<int>(f.size()); ++i) {
    const auto n = f[static_cast<std::size_t>(i)];
    if (n == "time") ci_time = i;
    if (n == "lat_deg") ci_lat = i;
    if (n == "lon_deg") ci_lon = i;
    if (n == "line_id") ci_line = i;
    if (n == "flags") ci_flags = i;
    if (n == field) ci_val = i;
  }
  if (ci_val < 0 || field == "time" || field == "flags") {
    throw std::invalid_argument(path + ":1: field '" + field + "' is not a value column of this anomaly.csv");
  }
  if (ci_time < 0 || ci_lat < 0 || ci_lon < 0) throw std::runtime_error(path + ":1: not an anomaly.csv header");
  if (opt.exclude_flags != 0 && ci_flags < 0) throw std::runtime_error(path + ":1: no flags column to exclude flagged values by");
  info.header_lines = 1;
  info.field = field;
  crossovers::Track t;
  const std::size_t ncol = f.size();
  std::uint64_t ln = 1;
  while (std::getline(in, line)) {
    ++ln;
    const std::string_view sv = trim(line);
    if (sv.empty()) continue;
    split(sv, ',', f);
    const Where w{path, ln};
    if (f.size() != ncol) w.fail("line", std::to_string(f.size()) + " fields, the header has " + std::to_string(ncol));
    std::int64_t tns = 0;
    try {
      tns = parse_time_field(f[static_cast<std::size_t>(ci_time)]);
    } catch (const std::exception& e) {
      w.fail("time", e.what());
    }
    const double lat = number(f[static_cast<std::size_t>(ci_lat)], w, "lat_deg");
    const double lon = number(f[static_cast<std::size_t>(ci_lon)], w, "lon_deg");
    check_lat(lat, w, "lat_deg");
    check_lon(lon, w, "lon_deg");
    if (!t.t_ns.empty() && tns < t.t_ns.back()) w.fail("time", "time runs backwards");
    t.t_ns.push_back(tns);
    t.lat_deg.push_back(lat);
    t.lon_deg.push_back(lon);
    double v = value_or_nan(f[static_cast<std::size_t>(ci_val)], w, field);
    if (opt.exclude_flags != 0 && ci_flags >= 0 && std::isfinite(v)) {
      const double fl = number(f[static_cast<std::size_t>(ci_flags)], w, "flags");
      if (fl < 0 || fl != std::floor(fl)) w.fail("flags", "not a flag bit set");
      if ((static_cast<std::uint64_t>(fl) & opt.exclude_flags) != 0) {
        v = std::nan("");
        ++info.excluded;
      }
    }
    t.value.push_back(v);
    if (ci_line >= 0) {
      const double l = value_or_nan(f[static_cast<std::size_t>(ci_line)], w, "line_id");
      t.line_id.push_back(std::isfinite(l) && l >= 0 ? static_cast<std::int64_t>(l) : crossovers::kNoLine);
    }
  }
  if (std::all_of(t.line_id.begin(), t.line_id.end(), [](std::int64_t l) { return l == crossovers::kNoLine; })) t.line_id.clear();
  return t;
}

// ---------------------------------------------------------------------------------------------------
// anomaly.nc (netcdf_track.hpp): the same track as anomaly.csv, read by variable name. Records are the
// obs index; an error names the file, "obs N" and the variable.

class NcFile {
 public:
  explicit NcFile(const std::string& path) : path_(path) {
    check(nc_open(path.c_str(), NC_NOWRITE, &id_), "", "cannot open as NetCDF");
  }
  ~NcFile() { nc_close(id_); }
  NcFile(const NcFile&) = delete;
  NcFile& operator=(const NcFile&) = delete;
  void check(int status, const std::string& var, const std::string& what) const {
    if (status != NC_NOERR)
      throw std::runtime_error(path_ + ": " + (var.empty() ? "" : var + ": ") + what + ": " + nc_strerror(status));
  }
  int var(const std::string& name, bool required = true) const {
    int v = -1;
    const int s = nc_inq_varid(id_, name.c_str(), &v);
    if (s == NC_ENOTVAR && !required) return -1;
    if (s == NC_ENOTVAR) throw std::runtime_error(path_ + ": " + name + ": no such variable (not an auvgrav anomaly.nc?)");
    check(s, name, "variable");
    return v;
  }
  std::size_t obs() const {
    int dim = -1;
    check(nc_inq_dimid(id_, "obs", &dim), "", "no obs dimension (not an auvgrav anomaly.nc?)");
    std::size_t n = 0;
    check(nc_inq_dimlen(id_, dim, &n), "obs", "length");
    return n;
  }
  // A 1-D variable along obs, as doubles (or ints).
  void check_along_obs(int v, const std::string& name) const {
    int nd = 0, dim = -1, obs_dim = -1;
    check(nc_inq_varndims(id_, v, &nd), name, "dimensions");
    check(nc_inq_dimid(id_, "obs", &obs_dim), "", "obs");
    if (nd == 1) check(nc_inq_vardimid(id_, v, &dim), name, "dimensions");
    if (nd != 1 || dim != obs_dim) throw std::runtime_error(path_ + ": " + name + ": not a variable along obs");
  }
  std::vector<double> doubles(const std::string& name, std::size_t n) const {
    const int v = var(name);
    check_along_obs(v, name);
    nc_type type = NC_NAT;
    check(nc_inq_vartype(id_, v, &type), name, "type");
    if (type != NC_DOUBLE && type != NC_FLOAT)
      throw std::invalid_argument(path_ + ": " + name + ": not a numeric value variable");
    std::vector<double> out(n);
    if (n) check(nc_get_var_double(id_, v, out.data()), name, "read");
    return out;
  }
  bool is_int(const std::string& name) const {
    nc_type type = NC_NAT;
    check(nc_inq_vartype(id_, var(name), &type), name, "type");
    return type == NC_INT || type == NC_SHORT || type == NC_BYTE || type == NC_INT64 || type == NC_UINT;
  }
  std::vector<int> ints(const std::string& name, std::size_t n) const {
    const int v = var(name, false);
    if (v < 0) return {};
    check_along_obs(v, name);
    std::vector<int> out(n);
    if (n) check(nc_get_var_int(id_, v, out.data()), name, "read");
    return out;
  }
  std::string text_att(const std::string& var_name, const char* att) const {
    const int v = var(var_name);
    std::size_t len = 0;
    if (nc_inq_attlen(id_, v, att, &len) != NC_NOERR) return {};
    std::string s(len, '\0');
    check(nc_get_att_text(id_, v, att, s.data()), var_name, att);
    return s;
  }

 private:
  std::string path_;
  int id_ = -1;
};

std::vector<std::int64_t> netcdf_times(const NcFile& nc, const std::string& path, std::size_t n) {
  const std::string units = nc.text_att("time", "units");
  if (units != "seconds since 1970-01-01T00:00:00Z")
    throw std::runtime_error(path + ": time: units '" + units + "', expected 'seconds since 1970-01-01T00:00:00Z'");
  const auto time = nc.doubles("time", n);
  std::vector<std::int64_t> t(n);
  for (std::size_t i = 0; i < n; ++i) {
    if (!std::isfinite(time[i]) || std::fabs(time[i]) > 9.2e9)
      throw std::runtime_error(path + ": obs " + std::to_string(i) + ": time: not a finite time");
    t[i] = std::llround(time[i] * 1e6) * 1000;  // exact to 1 µs (netcdf_track.hpp): back to ns on the µs
  }
  return t;
}

crossovers::Track read_netcdf(const std::string& path, const TrackReadOptions& opt, TrackReadInfo& info) {
  const NcFile nc(path);
  const std::string field = opt.field.empty() ? "anomaly_mgal" : opt.field;
  if (field == "time" || field == "flags" || field == "line_id" || field == "trajectory")
    throw std::invalid_argument(path + ": field '" + field + "' is not a value variable of this anomaly.nc");
  const std::size_t n = nc.obs();
  const auto times = netcdf_times(nc, path, n);
  const auto lat = nc.doubles("lat", n), lon = nc.doubles("lon", n);
  const auto value = nc.doubles(field, n);
  const auto line = nc.ints("line_id", n), flags = nc.ints("flags", n);
  if (opt.exclude_flags != 0 && flags.empty()) throw std::runtime_error(path + ": no flags variable to exclude flagged values by");
  info.field = field;
  crossovers::Track t;
  for (std::size_t i = 0; i < n; ++i) {
    const std::string rec = "obs " + std::to_string(i) + ": ";
    const std::int64_t tns = times[i];
    if (!t.t_ns.empty() && tns < t.t_ns.back()) throw std::runtime_error(path + ": " + rec + "time: time runs backwards");
    if (!(lat[i] >= -90 && lat[i] <= 90)) throw std::runtime_error(path + ": " + rec + "lat: outside [-90, 90]");
    if (!std::isfinite(lon[i])) throw std::runtime_error(path + ": " + rec + "lon: not finite");
    t.t_ns.push_back(tns);
    t.lat_deg.push_back(lat[i]);
    t.lon_deg.push_back(lon[i]);
    double v = std::isfinite(value[i]) ? value[i] : std::nan("");
    if (opt.exclude_flags != 0 && std::isfinite(v)) {
      if (flags[i] < 0) throw std::runtime_error(path + ": " + rec + "flags: negative");
      if ((static_cast<std::uint32_t>(flags[i]) & opt.exclude_flags) != 0) {
        v = std::nan("");
        ++info.excluded;
      }
    }
    t.value.push_back(v);
    if (!line.empty()) t.line_id.push_back(line[i] >= 0 ? line[i] : crossovers::kNoLine);
  }
  if (std::all_of(t.line_id.begin(), t.line_id.end(), [](std::int64_t l) { return l == crossovers::kNoLine; })) t.line_id.clear();
  return t;
}

// ---------------------------------------------------------------------------------------------------
// MGD77T

constexpr std::array<std::pair<const char*, int>, 20> kMgd77tFields{{
    {"twt", 8}, {"BAT_TTIME", 8}, {"depth", 9}, {"CORR_DEPTH", 9}, {"mtf1", 13}, {"MAG_TOT", 13},
    {"mtf2", 14}, {"MAG_TOT2", 14}, {"mag", 15}, {"MAG_RES", 15}, {"diur", 17}, {"MAG_DICORR", 17},
    {"msd", 18}, {"MAG_SDEPTH", 18}, {"gobs", 20}, {"GRA_OBS", 20}, {"eot", 21}, {"EOTVOS", 21},
    {"faa", 22}, {"FREEAIR", 22}}};

bool digits(std::string_view s, std::size_t n) {
  return s.size() == n && std::all_of(s.begin(), s.end(), [](char c) { return c >= '0' && c <= '9'; });
}

bool is_data_record(const std::vector<std::string_view>& f) {
  if (f.size() < 6 || f.size() > 27) return false;  // 26 fields (+ an empty one after a trailing TAB)
  if (f.size() == 27 && !trim(f[26]).empty()) return false;
  const auto date = trim(f[2]);
  if (!(date.empty() || digits(date, 8))) return false;
  double v = 0;
  return parse_double(f[4], v) && parse_double(f[5], v);
}

crossovers::Track read_mgd77t(const std::string& path, std::ifstream& in, const TrackReadOptions& opt, TrackReadInfo& info) {
  const std::string field = opt.field.empty() ? "faa" : opt.field;
  int col = -1;
  for (const auto& [name, idx] : kMgd77tFields) {
    if (field == name) col = idx;
  }
  if (col < 0) {
    throw std::invalid_argument("MGD77T field '" + field +
                                "' unknown: use faa, gobs, eot, depth, twt, mtf1, mtf2, mag, diur, msd (or the MGD77T ids "
                                "FREEAIR, GRA_OBS, ...)");
  }
  info.field = field;
  crossovers::Track t;
  LineIds ids;
  std::string line;
  std::vector<std::string_view> f;
  std::uint64_t ln = 0;
  int timed = -1;  // unknown / 0 no / 1 yes
  while (std::getline(in, line)) {
    ++ln;
    std::string_view sv = line;
    if (!sv.empty() && sv.back() == '\r') sv.remove_suffix(1);
    if (trim(sv).empty()) continue;
    split(sv, '\t', f);
    const Where w{path, ln};
    if (!is_data_record(f)) {
      if (t.size() == 0 && ln <= 2) {  // the header field names / the header record / the data field ids
        ++info.header_lines;
        continue;
      }
      w.fail("record", "not an MGD77T data record (" + std::to_string(f.size()) + " fields)");
    }
    f.resize(26);
    const double lat = number(f[4], w, "LAT"), lon = number(f[5], w, "LON");
    check_lat(lat, w, "LAT");
    check_lon(lon, w, "LON");
    const auto date = trim(f[2]), time = trim(f[3]);
    const bool has_time = !date.empty() && !time.empty();
    if (timed < 0) timed = has_time ? 1 : 0;
    if ((timed == 1) != has_time) w.fail("DATE/TIME", "a record without time in a track with times (or the reverse)");
    if (has_time) {
      const int year = std::stoi(std::string(date.substr(0, 4)));
      const unsigned month = static_cast<unsigned>(std::stoi(std::string(date.substr(4, 2))));
      const unsigned day = static_cast<unsigned>(std::stoi(std::string(date.substr(6, 2))));
      if (month < 1 || month > 12 || day < 1 || day > 31) w.fail("DATE", "not a date: '" + std::string(date) + "'");
      const double hhmm = number(time, w, "TIME");
      const double hours = std::floor(hhmm / 100.0);
      const double minutes = hhmm - 100.0 * hours;
      if (hhmm < 0 || hours > 24 || minutes >= 60.0 + 1e-9) w.fail("TIME", "not hhmm.mmmm: '" + std::string(time) + "'");
      const double tz = is_nil(trim(f[1])) ? 0.0 : number(f[1], w, "TIMEZONE");
      if (std::fabs(tz) > 13) w.fail("TIMEZONE", "outside [-13, 13] hours");
      const double sec = (hours + tz) * 3600.0 + minutes * 60.0;
      const std::int64_t tns = models::days_from_civil(year, month, day) * 86400000000000LL +
                               static_cast<std::int64_t>(std::llround(sec * 1e9));
      if (!t.t_ns.empty() && tns < t.t_ns.back()) w.fail("TIME", "time runs backwards");
      t.t_ns.push_back(tns);
    }
    t.lat_deg.push_back(lat);
    t.lon_deg.push_back(lon);
    t.value.push_back(value_or_nan(f[static_cast<std::size_t>(col)], w, field));
    t.line_id.push_back(ids.get(f[24]));
  }
  if (std::all_of(t.line_id.begin(), t.line_id.end(), [](std::int64_t l) { return l == crossovers::kNoLine; })) t.line_id.clear();
  return t;
}

// ---------------------------------------------------------------------------------------------------
// Delimited

crossovers::Track read_delimited(const std::string& path, std::ifstream& in, const TrackReadOptions& opt, TrackReadInfo& info) {
  std::vector<std::string> cols = opt.columns;
  if (cols.empty()) cols = {"lon", "lat", "value"};
  int ci_lon = -1, ci_lat = -1, ci_time = -1, ci_val = -1, ci_line = -1;
  for (int i = 0; i < static_cast<int>(cols.size()); ++i) {
    const std::string& c = cols[static_cast<std::size_t>(i)];
    int* slot = c == "lon" ? &ci_lon : c == "lat" ? &ci_lat : c == "time" ? &ci_time : c == "value" ? &ci_val
              : c == "line" ? &ci_line : nullptr;
    if (c == "-") continue;
    if (slot == nullptr) throw std::invalid_argument("--columns: unknown column '" + c + "' (lon, lat, time, value, line, -)");
    if (*slot >= 0) throw std::invalid_argument("--columns: '" + c + "' given twice");
    *slot = i;
  }
  if (ci_lon < 0 || ci_lat < 0 || ci_val < 0) throw std::invalid_argument("--columns: needs at least lon, lat and value");
  info.field = opt.field.empty() ? "value" : opt.field;
  crossovers::Track t;
  std::string line;
  std::vector<std::string_view> f;
  std::uint64_t ln = 0;
  while (std::getline(in, line)) {
    ++ln;
    const std::string_view sv = trim(line);
    if (sv.empty() || sv.front() == '#' || sv.front() == '>') continue;
    split_any(sv, f);
    const Where w{path, ln};
    if (f.size() < cols.size()) {
      w.fail("line", std::to_string(f.size()) + " fields, --columns names " + std::to_string(cols.size()));
    }
    double probe = 0;
    if (t.size() == 0 && info.header_lines == 0 && !parse_double(f[static_cast<std::size_t>(ci_lat)], probe)) {
      ++info.header_lines;  // a header line
      continue;
    }
    const double lon = number(f[static_cast<std::size_t>(ci_lon)], w, "lon");
    const double lat = number(f[static_cast<std::size_t>(ci_lat)], w, "lat");
    check_lat(lat, w, "lat");
    check_lon(lon, w, "lon");
    if (ci_time >= 0) {
      std::int64_t tns = 0;
      try {
        tns = parse_time_field(f[static_cast<std::size_t>(ci_time)]);
      } catch (const std::exception& e) {
        w.fail("time", e.what());
      }
      if (!t.t_ns.empty() && tns < t.t_ns.back()) w.fail("time", "time runs backwards");
      t.t_ns.push_back(tns);
    }
    t.lat_deg.push_back(lat);
    t.lon_deg.push_back(lon);
    t.value.push_back(value_or_nan(f[static_cast<std::size_t>(ci_val)], w, "value"));
    if (ci_line >= 0) {
      const double l = value_or_nan(f[static_cast<std::size_t>(ci_line)], w, "line");
      t.line_id.push_back(std::isfinite(l) && l >= 0 ? static_cast<std::int64_t>(l) : crossovers::kNoLine);
    }
  }
  return t;
}

}  // namespace

NetcdfTrackColumns read_netcdf_track_columns(const std::string& path, const std::vector<std::string>& names) {
  const NcFile nc(path);
  const std::size_t n = nc.obs();
  NetcdfTrackColumns c;
  c.t_ns = netcdf_times(nc, path, n);
  for (const auto& name : names) {
    if (nc.is_int(name)) {
      const auto v = nc.ints(name, n);
      c.values.emplace_back(v.begin(), v.end());
    } else {
      c.values.push_back(nc.doubles(name, n));
    }
  }
  return c;
}

const char* to_string(TrackFormat f) {
  switch (f) {
    case TrackFormat::kAnomalyCsv: return "anomaly.csv";
    case TrackFormat::kMgd77t: return "mgd77t";
    case TrackFormat::kDelimited: return "delimited";
    case TrackFormat::kNetcdf: return "netcdf";
    case TrackFormat::kAuto: break;
  }
  return "auto";
}

crossovers::Track read_track(const std::string& path, const TrackReadOptions& opt, TrackReadInfo* info_out) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path + ": cannot open");
  TrackReadInfo info;
  TrackFormat fmt = opt.format;
  if (fmt == TrackFormat::kAuto) {
    std::string first;
    std::getline(in, first);
    in.clear();
    in.seekg(0);
    const std::string_view f = trim(first);
    // NetCDF: classic "CDF\1|2|5" or NetCDF-4 (HDF5's signature "\x89HDF\r\n\x1a\n").
    if (first.rfind("CDF", 0) == 0 || first.rfind("\x89HDF", 0) == 0) {
      fmt = TrackFormat::kNetcdf;
    } else if (f.rfind("time,lat_deg,lon_deg", 0) == 0) {
      fmt = TrackFormat::kAnomalyCsv;
    } else if (std::filesystem::path(path).extension() == ".m77t" || f.rfind("SURVEY_ID\t", 0) == 0 ||
               std::count(first.begin(), first.end(), '\t') >= 5) {
      fmt = TrackFormat::kMgd77t;
    } else {
      fmt = TrackFormat::kDelimited;
    }
  }
  if (!opt.columns.empty() && fmt != TrackFormat::kDelimited) {
    throw std::invalid_argument(path + ": --columns is for delimited tracks; this file is " + to_string(fmt));
  }
  info.format = fmt;
  crossovers::Track t = fmt == TrackFormat::kNetcdf       ? read_netcdf(path, opt, info)
                        : fmt == TrackFormat::kAnomalyCsv ? read_anomaly(path, in, opt, info)
                        : fmt == TrackFormat::kMgd77t  ? read_mgd77t(path, in, opt, info)
                                                       : read_delimited(path, in, opt, info);
  t.name = base_name(path);
  info.records = t.size();
  info.values = static_cast<std::uint64_t>(std::count_if(t.value.begin(), t.value.end(), [](double v) { return std::isfinite(v); }));
  if (info_out) *info_out = info;
  return t;
}

}  // namespace auvgrav::io
