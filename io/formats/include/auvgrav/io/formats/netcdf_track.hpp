#pragma once
/// @file netcdf_track.hpp
/// anomaly.nc: the output track as a NetCDF-4 file that follows CF-1.8 (chapter 9, discrete sampling
/// geometries: one trajectory) and ACDD-1.3, as the IOOS glider DAC's files do. Written with netcdf-c.
///
/// Layout (`ncdump -h anomaly.nc` shows it all):
///   dimension  obs (unlimited): one index per track point
///   trajectory string, cf_role = "trajectory_id" (NetcdfTrackOptions::trajectory_id)
///   time       double seconds since 1970-01-01T00:00:00Z (standard_name time, axis T, calendar standard);
///              exact to 1 µs for any date this century (the ns of anomaly.csv are rounded, 0.24 µs in 2026)
///   lat, lon   double degrees_north / degrees_east (standard names latitude / longitude, axes Y / X)
///   depth      double m, positive = "down", below the sea surface (standard_name depth, axis Z)
///   line_id    int, _FillValue −1 (no line)
///   heading_deg, speed_mps, every term in mGal with the names and values of anomaly.csv (g_obs_mgal …
///   anomaly_mgal, sigma_mgal), half_wavelength_m: double, units, long_name, coordinates =
///   "time lat lon depth", _FillValue NaN (a non-finite value); anomaly_mgal has ancillary_variables =
///   "sigma_mgal flags"
///   flags      int, flag_masks (1, 2, 4, …, 256) and flag_meanings (engine/track.hpp's bits, in order)
/// Global attributes: Conventions "CF-1.8, ACDD-1.3", featureType "trajectory", cdm_data_type
/// "Trajectory", title, summary, institution, source, history, date_created, time_coverage_start/end,
/// time_coverage_duration, geospatial_lat/lon_min/max (+ units), geospatial_vertical_min/max/positive/units,
/// then every NetcdfTrackOptions::attributes entry (the calibration and the processing settings, under
/// names such as "calibration_b0_mgal", "processing_filter_length_s").
///
/// Memory is bounded (a block of kBlock points is buffered, then appended). The file is complete only after
/// close(); TrackWriterSet writes it as "anomaly.nc.partial" and renames it at commit() (staged_file.hpp),
/// so no torn file ever has the final name. There is no append/resume: `replay` writes it (one pass),
/// `live` does not (its files are continued across restarts; README "Known limitations").

#include "auvgrav/engine/track.hpp"

#include <cstdint>
#include <string>
#include <utility>
#include <variant>
#include <vector>

namespace auvgrav::io {

struct NetcdfTrackOptions {
  std::string trajectory_id = "AUVGRAV";
  std::string title = "AUV strap-down gravity anomaly track";
  std::string summary =
      "Free-water gravity anomaly along an AUV track from a strap-down triaxial quartz accelerometer and the "
      "vehicle's navigation, processed by auvgrav; every correction term is given separately, in mGal.";
  std::string institution;
  std::string source = "auvgrav";
  std::string history;
  /// Extra global attributes, written as given (numbers as doubles, text as text); names must be valid
  /// NetCDF names (letters, digits, '_').
  std::vector<std::pair<std::string, std::variant<double, std::string>>> attributes;
};

class NetcdfTrackWriter {
 public:
  /// Creates (replaces) path. @throws std::runtime_error naming the path and netcdf-c's message.
  NetcdfTrackWriter(const std::string& path, const NetcdfTrackOptions& options);
  ~NetcdfTrackWriter();
  NetcdfTrackWriter(const NetcdfTrackWriter&) = delete;
  NetcdfTrackWriter& operator=(const NetcdfTrackWriter&) = delete;

  void write(const engine::TrackPoint& p);
  /// One point in the file's own units, as anomaly.csv holds it (for a track rebuilt from that file):
  /// values = lat, lon, depth, heading_deg, speed_mps, the ten mGal terms g_obs … sigma, half_wavelength_m
  /// (the order of the columns after time; non-finite = fill); line_id < 0 = none.
  static constexpr std::size_t kRowValues = 16;
  void write_row(std::int64_t t_ns, const double* values, int line_id, std::uint32_t flags);
  /// Global attributes (as NetcdfTrackOptions::attributes) to write at close(), over those of the same name
  /// written at creation: for values known only at the end (replay's calibration after the live ties).
  void set_attributes_at_close(std::vector<std::pair<std::string, std::variant<double, std::string>>> attributes);
  /// Writes the buffered points and the coverage attributes, closes. @throws std::runtime_error. Idempotent.
  void close();
  const std::string& path() const { return path_; }
  std::uint64_t points() const { return points_; }

  static constexpr std::size_t kBlock = 4096;

 private:
  void write_block();
  void append(std::int64_t t_ns, const double* row, int line_id, std::uint32_t flags);  // row: kDoubles.size()
  std::string path_;
  int ncid_ = -1;
  std::vector<int> varids_;       // in the order of the buffered columns
  int line_var_ = -1, flags_var_ = -1;
  std::vector<std::vector<double>> columns_;  // buffered doubles, one vector per double variable
  std::vector<int> line_ids_, flags_;
  std::uint64_t points_ = 0, written_ = 0;
  double lat_min_ = 0, lat_max_ = 0, lon_min_ = 0, lon_max_ = 0, depth_min_ = 0, depth_max_ = 0;
  bool any_position_ = false, any_depth_ = false;
  std::int64_t t_first_ = 0, t_last_ = 0;
  std::vector<std::pair<std::string, std::variant<double, std::string>>> close_attributes_;
};

}  // namespace auvgrav::io
