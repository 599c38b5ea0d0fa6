#include "auvgrav/io/formats/netcdf_track.hpp"

#include "auvgrav/models/conventions.hpp"
#include "auvgrav/models/time.hpp"

#include <netcdf.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>

namespace auvgrav::io {

namespace {

struct DoubleVar {
  const char* name;
  const char* units;
  const char* standard_name;  // "" = none
  const char* long_name;
  const char* axis;           // "" = none
};

// The buffered double variables, in column order.
constexpr std::array<DoubleVar, 17> kDoubles = {{
    {"time", "seconds since 1970-01-01T00:00:00Z", "time", "time of the output (UTC)", "T"},
    {"lat", "degrees_north", "latitude", "latitude (WGS84)", "Y"},
    {"lon", "degrees_east", "longitude", "longitude (WGS84)", "X"},
    {"depth", "m", "depth", "vehicle (sensor) depth below the sea surface", "Z"},
    {"heading_deg", "degree", "platform_orientation", "vehicle heading, clockwise from true north", ""},
    {"speed_mps", "m s-1", "", "vehicle horizontal speed", ""},
    {"g_obs_mgal", "mGal", "", "observed gravity after the removal of the vehicle motion", ""},
    {"kinematic_mgal", "mGal", "", "kinematic acceleration removed (vertical and horizontal terms)", ""},
    {"eotvos_mgal", "mGal", "", "Eotvos correction (added)", ""},
    {"gamma_surface_mgal", "mGal", "", "normal gravity at the sea surface, WGS84 Somigliana (subtracted)", ""},
    {"free_water_mgal", "mGal", "", "free-water correction (added; negative below the sea surface)", ""},
    {"tide_mgal", "mGal", "", "solid-earth tide correction, Longman 1959 (added; minus the tide effect)", ""},
    {"drift_mgal", "mGal", "", "sensor drift model value (subtracted)", ""},
    {"thermal_mgal", "mGal", "", "sensor thermal model value (subtracted)", ""},
    {"anomaly_mgal", "mGal", "", "free-water gravity anomaly at the sensor depth", ""},
    {"sigma_mgal", "mGal", "", "1-sigma uncertainty of anomaly_mgal", ""},
    {"half_wavelength_m", "m", "", "resolution: half wavelength of the output low-pass (speed x filter length / 2)", ""},
}};

constexpr const char* kFlagMeanings =
    "nav_gap clipped filter_edge turn static rejected_input no_calibration tilt_leak calibration_provisional calibration_uncertain";

void check(int status, const std::string& path, const char* what) {
  if (status != NC_NOERR) {
    throw std::runtime_error("NetCDF '" + path + "': " + what + ": " + nc_strerror(status));
  }
}

void text_att(int ncid, int var, const char* name, const std::string& value, const std::string& path) {
  check(nc_put_att_text(ncid, var, name, value.size(), value.c_str()), path, name);
}

void double_att(int ncid, int var, const char* name, double value, const std::string& path) {
  check(nc_put_att_double(ncid, var, name, NC_DOUBLE, 1, &value), path, name);
}

double seconds_from_epoch(std::int64_t t_ns) {
  const std::int64_t s = t_ns / 1'000'000'000;
  const std::int64_t r = t_ns % 1'000'000'000;
  return static_cast<double>(s) + static_cast<double>(r) * 1e-9;
}

std::string iso_seconds(std::int64_t t_ns) { return models::format_iso8601_utc_ns(t_ns); }

}  // namespace

NetcdfTrackWriter::NetcdfTrackWriter(const std::string& path, const NetcdfTrackOptions& options)
    : path_(path), columns_(kDoubles.size()) {
  check(nc_create(path.c_str(), NC_CLOBBER | NC_NETCDF4, &ncid_), path, "cannot create");
  try {
    int obs = -1;
    check(nc_def_dim(ncid_, "obs", NC_UNLIMITED, &obs), path, "obs");
    int traj = -1;
    check(nc_def_var(ncid_, "trajectory", NC_STRING, 0, nullptr, &traj), path, "trajectory");
    text_att(ncid_, traj, "cf_role", "trajectory_id", path);
    text_att(ncid_, traj, "long_name", "trajectory (survey) identifier", path);
    const double nan = std::numeric_limits<double>::quiet_NaN();
    const std::size_t chunk = kBlock;
    for (const DoubleVar& d : kDoubles) {
      int v = -1;
      check(nc_def_var(ncid_, d.name, NC_DOUBLE, 1, &obs, &v), path, d.name);
      check(nc_def_var_chunking(ncid_, v, NC_CHUNKED, &chunk), path, d.name);
      check(nc_def_var_deflate(ncid_, v, 1, 1, 1), path, d.name);
      const std::string name(d.name);
      if (name != "time") double_att(ncid_, v, "_FillValue", nan, path);  // CF: no missing times
      text_att(ncid_, v, "units", d.units, path);
      if (*d.standard_name) text_att(ncid_, v, "standard_name", d.standard_name, path);
      text_att(ncid_, v, "long_name", d.long_name, path);
      if (*d.axis) text_att(ncid_, v, "axis", d.axis, path);
      if (name == "time") text_att(ncid_, v, "calendar", "standard", path);
      if (name == "depth") text_att(ncid_, v, "positive", "down", path);
      if (name != "time" && name != "lat" && name != "lon" && name != "depth")
        text_att(ncid_, v, "coordinates", "time lat lon depth", path);
      if (name == "anomaly_mgal") text_att(ncid_, v, "ancillary_variables", "sigma_mgal flags", path);
      varids_.push_back(v);
    }
    const int no_line = -1;
    check(nc_def_var(ncid_, "line_id", NC_INT, 1, &obs, &line_var_), path, "line_id");
    check(nc_def_var_chunking(ncid_, line_var_, NC_CHUNKED, &chunk), path, "line_id");
    check(nc_put_att_int(ncid_, line_var_, "_FillValue", NC_INT, 1, &no_line), path, "line_id _FillValue");
    text_att(ncid_, line_var_, "long_name", "survey line number (fill: no line)", path);
    text_att(ncid_, line_var_, "coordinates", "time lat lon depth", path);
    check(nc_def_var(ncid_, "flags", NC_INT, 1, &obs, &flags_var_), path, "flags");
    check(nc_def_var_chunking(ncid_, flags_var_, NC_CHUNKED, &chunk), path, "flags");
    std::array<int, 10> masks{};
    for (std::size_t i = 0; i < masks.size(); ++i) masks[i] = 1 << i;
    check(nc_put_att_int(ncid_, flags_var_, "flag_masks", NC_INT, masks.size(), masks.data()), path, "flag_masks");
    text_att(ncid_, flags_var_, "flag_meanings", kFlagMeanings, path);
    const std::array<int, 2> range{0, (1 << 10) - 1};
    check(nc_put_att_int(ncid_, flags_var_, "valid_range", NC_INT, 2, range.data()), path, "valid_range");
    text_att(ncid_, flags_var_, "long_name", "quality flags of the output (bits; 0 = none; static alone is not a fault)", path);
    text_att(ncid_, flags_var_, "coordinates", "time lat lon depth", path);

    // Global attributes known now; the coverage ones are added by close().
    text_att(ncid_, NC_GLOBAL, "Conventions", "CF-1.8, ACDD-1.3", path);
    text_att(ncid_, NC_GLOBAL, "featureType", "trajectory", path);
    text_att(ncid_, NC_GLOBAL, "cdm_data_type", "Trajectory", path);
    text_att(ncid_, NC_GLOBAL, "title", options.title, path);
    text_att(ncid_, NC_GLOBAL, "summary", options.summary, path);
    if (!options.institution.empty()) text_att(ncid_, NC_GLOBAL, "institution", options.institution, path);
    text_att(ncid_, NC_GLOBAL, "source", options.source, path);
    if (!options.history.empty()) text_att(ncid_, NC_GLOBAL, "history", options.history, path);
    text_att(ncid_, NC_GLOBAL, "keywords", "gravity anomaly, strap-down gravimetry, AUV, marine gravity", path);
    text_att(ncid_, NC_GLOBAL, "standard_name_vocabulary", "CF Standard Name Table v79", path);
    const auto now_ns = std::chrono::duration_cast<std::chrono::nanoseconds>(
                            std::chrono::system_clock::now().time_since_epoch()).count();
    text_att(ncid_, NC_GLOBAL, "date_created", iso_seconds(now_ns / 1'000'000'000 * 1'000'000'000), path);
    for (const auto& [name, value] : options.attributes) {
      if (const auto* d = std::get_if<double>(&value)) {
        double_att(ncid_, NC_GLOBAL, name.c_str(), *d, path);
      } else {
        text_att(ncid_, NC_GLOBAL, name.c_str(), std::get<std::string>(value), path);
      }
    }
    check(nc_enddef(ncid_), path, "enddef");
    const char* id = options.trajectory_id.c_str();
    check(nc_put_var_string(ncid_, traj, &id), path, "trajectory");
  } catch (...) {
    nc_close(ncid_);
    ncid_ = -1;
    throw;
  }
  for (auto& c : columns_) c.reserve(kBlock);
  line_ids_.reserve(kBlock);
  flags_.reserve(kBlock);
}

NetcdfTrackWriter::~NetcdfTrackWriter() {
  try {
    close();
  } catch (...) {
  }
}

void NetcdfTrackWriter::write(const engine::TrackPoint& p) {
  if (ncid_ < 0) throw std::logic_error("NetcdfTrackWriter '" + path_ + "': write after close");
  const std::array<double, kDoubles.size()> row = {
      seconds_from_epoch(p.t_ns), p.lat_deg, p.lon_deg, p.depth_m, p.heading_deg,
      p.speed_mps, mgal_from_mps2(p.g_obs_mps2), mgal_from_mps2(p.kinematic_mps2),
      mgal_from_mps2(p.eotvos_mps2), mgal_from_mps2(p.gamma_surface_mps2),
      mgal_from_mps2(p.free_water_mps2), mgal_from_mps2(p.tide_mps2), mgal_from_mps2(p.drift_mps2),
      mgal_from_mps2(p.thermal_mps2), mgal_from_mps2(p.anomaly_mps2), mgal_from_mps2(p.sigma_mps2),
      p.half_wavelength_m};
  append(p.t_ns, row.data(), p.line_id, p.flags);
}

void NetcdfTrackWriter::write_row(std::int64_t t_ns, const double* values, int line_id, std::uint32_t flags) {
  if (ncid_ < 0) throw std::logic_error("NetcdfTrackWriter '" + path_ + "': write after close");
  static_assert(kRowValues + 1 == kDoubles.size());
  std::array<double, kDoubles.size()> row{};
  row[0] = seconds_from_epoch(t_ns);
  std::copy(values, values + kRowValues, row.begin() + 1);
  append(t_ns, row.data(), line_id, flags);
}

void NetcdfTrackWriter::append(std::int64_t t_ns, const double* row, int line_id, std::uint32_t flags) {
  for (std::size_t i = 0; i < kDoubles.size(); ++i)
    columns_[i].push_back(std::isfinite(row[i]) ? row[i] : std::numeric_limits<double>::quiet_NaN());
  line_ids_.push_back(line_id >= 0 ? line_id : -1);
  flags_.push_back(static_cast<int>(flags));
  if (points_ == 0) t_first_ = t_ns;
  t_last_ = t_ns;
  const double lat = row[1], lon = row[2], depth = row[3];
  if (std::isfinite(lat) && std::isfinite(lon)) {
    if (!any_position_) {
      lat_min_ = lat_max_ = lat;
      lon_min_ = lon_max_ = lon;
      any_position_ = true;
    }
    lat_min_ = std::min(lat_min_, lat);
    lat_max_ = std::max(lat_max_, lat);
    lon_min_ = std::min(lon_min_, lon);
    lon_max_ = std::max(lon_max_, lon);
  }
  if (std::isfinite(depth)) {
    if (!any_depth_) {
      depth_min_ = depth_max_ = depth;
      any_depth_ = true;
    }
    depth_min_ = std::min(depth_min_, depth);
    depth_max_ = std::max(depth_max_, depth);
  }
  ++points_;
  if (line_ids_.size() >= kBlock) write_block();
}

void NetcdfTrackWriter::write_block() {
  const std::size_t n = line_ids_.size();
  if (n == 0) return;
  const std::size_t start = written_, count = n;
  for (std::size_t i = 0; i < columns_.size(); ++i) {
    check(nc_put_vara_double(ncid_, varids_[i], &start, &count, columns_[i].data()), path_, kDoubles[i].name);
    columns_[i].clear();
  }
  check(nc_put_vara_int(ncid_, line_var_, &start, &count, line_ids_.data()), path_, "line_id");
  check(nc_put_vara_int(ncid_, flags_var_, &start, &count, flags_.data()), path_, "flags");
  line_ids_.clear();
  flags_.clear();
  written_ += n;
}

void NetcdfTrackWriter::set_attributes_at_close(
    std::vector<std::pair<std::string, std::variant<double, std::string>>> attributes) {
  close_attributes_ = std::move(attributes);
}

void NetcdfTrackWriter::close() {
  if (ncid_ < 0) return;
  const int id = ncid_;
  try {
    write_block();
    check(nc_redef(id), path_, "redef");
    if (points_ > 0) {
      text_att(id, NC_GLOBAL, "time_coverage_start", iso_seconds(t_first_), path_);
      text_att(id, NC_GLOBAL, "time_coverage_end", iso_seconds(t_last_), path_);
      char dur[64];
      std::snprintf(dur, sizeof dur, "PT%.3fS", static_cast<double>(t_last_ - t_first_) * 1e-9);
      text_att(id, NC_GLOBAL, "time_coverage_duration", dur, path_);
    }
    if (any_position_) {
      double_att(id, NC_GLOBAL, "geospatial_lat_min", lat_min_, path_);
      double_att(id, NC_GLOBAL, "geospatial_lat_max", lat_max_, path_);
      double_att(id, NC_GLOBAL, "geospatial_lon_min", lon_min_, path_);
      double_att(id, NC_GLOBAL, "geospatial_lon_max", lon_max_, path_);
      text_att(id, NC_GLOBAL, "geospatial_lat_units", "degrees_north", path_);
      text_att(id, NC_GLOBAL, "geospatial_lon_units", "degrees_east", path_);
    }
    if (any_depth_) {
      double_att(id, NC_GLOBAL, "geospatial_vertical_min", depth_min_, path_);
      double_att(id, NC_GLOBAL, "geospatial_vertical_max", depth_max_, path_);
      text_att(id, NC_GLOBAL, "geospatial_vertical_units", "m", path_);
      text_att(id, NC_GLOBAL, "geospatial_vertical_positive", "down", path_);
    }
    for (const auto& [name, value] : close_attributes_) {
      // An attribute of another type under the same name is deleted first (netcdf-c keeps the type).
      nc_type type = NC_NAT;
      if (nc_inq_atttype(id, NC_GLOBAL, name.c_str(), &type) == NC_NOERR &&
          type != (std::holds_alternative<double>(value) ? NC_DOUBLE : NC_CHAR))
        check(nc_del_att(id, NC_GLOBAL, name.c_str()), path_, name.c_str());
      if (const auto* d = std::get_if<double>(&value)) {
        double_att(id, NC_GLOBAL, name.c_str(), *d, path_);
      } else {
        text_att(id, NC_GLOBAL, name.c_str(), std::get<std::string>(value), path_);
      }
    }
    check(nc_enddef(id), path_, "enddef");
  } catch (...) {
    nc_close(id);
    ncid_ = -1;
    throw;
  }
  ncid_ = -1;
  check(nc_close(id), path_, "close");
}

}  // namespace auvgrav::io
