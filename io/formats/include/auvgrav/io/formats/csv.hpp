#pragma once
/// @file csv.hpp
/// The CSV formats auvgrav reads and writes — documented here once (README "File formats" repeats it).
///
/// Common rules: UTF-8, comma-separated, one header row naming the columns (order free on input, fixed on
/// output), '.' decimal point, no quoting. Time column `time`: ISO 8601 UTC with up to 9 fractional digits
/// ("2026-01-01T00:00:00.000000000Z"); readers also accept Unix seconds (a plain number). Units are in the
/// column names (SI; gravity values that are customarily quoted in mGal carry _mgal).
///
/// triax.csv   time, ax_mps2, ay_mps2, az_mps2, v_mps2, temp_degC, seq, status
///             aligned specific force on sensor X (east), Y (north), Z (up) as the electronics output it
///             (IIR-filtered, decimated); v = total vector; status bit 0 = clipped.
/// nav.csv     time, lat_deg, lon_deg, depth_m, v_east_mps, v_north_mps, v_up_mps, heading_deg, pitch_deg,
///             roll_deg   (depth down positive; heading clockwise from north; pitch nose-up; roll
///             starboard-down), stamped with the navigation clock.
/// ties.csv    t_start, t_end, lat_deg, lon_deg, depth_m, g_mgal, sigma_mgal
///             known absolute gravity at the sensor during [t_start, t_end] (tide-free station value).
/// truth.csv   time, lat_deg, lon_deg, depth_m, g_true_mgal, gamma_depth_mgal, anomaly_mgal, tide_mgal,
///             f_true_mps2, bias_mgal, scale_mgal, misalignment_mgal, drift_mgal, thermal_mgal, noise_mgal,
///             temp_degC, v_east_mps, v_north_mps, v_up_mps, heading_deg, pitch_deg, roll_deg, line_id,
///             clipped    (simulator only: the truth at every triax epoch; error terms are their effect on v)
/// anomaly.csv time, lat_deg, lon_deg, depth_m, line_id, heading_deg, speed_mps, g_obs_mgal, kinematic_mgal,
///             eotvos_mgal, gamma_surface_mgal, free_water_mgal, tide_mgal, drift_mgal, thermal_mgal, anomaly_mgal,
///             sigma_mgal, half_wavelength_m, flags
///             the processed track (engine::TrackPoint), one row per output epoch, every term its own column,
///             each correction as the amount added: anomaly = g_obs + eotvos + free_water − gamma_surface + tide
///             − drift − thermal (g_obs already has kinematic removed; kinematic reports it). sigma = 1σ of the
///             anomaly; half_wavelength_m = resolution; line_id −1 = none; flags = engine::TrackFlag bits
///             (1 nav gap, 2 clipped, 4 filter edge, 8 turn, 16 static, 32 rejected input, 64 no calibration,
///             128 tilt leak: the horizontal-bias σ at this tilt exceeds noise.tilt_leak_flag_mps2,
///             256 calibration provisional: live/replay --ties, an epoch corrected before the first tie, io/live_tie.hpp,
///             512 calibration uncertain: the calibration's 1σ exceeds noise.calibration_flag_mps2).
///             Written by io/track_writers.hpp (kAnomalyHeader), with anomaly.geojson and anomaly.m77t.

#include "auvgrav/models/samples.hpp"

#include <cstdint>
#include <cstdio>
#include <initializer_list>
#include <string>
#include <string_view>

namespace auvgrav::io {

inline constexpr std::string_view kTriaxHeader = "time,ax_mps2,ay_mps2,az_mps2,v_mps2,temp_degC,seq,status";
inline constexpr std::string_view kNavHeader =
    "time,lat_deg,lon_deg,depth_m,v_east_mps,v_north_mps,v_up_mps,heading_deg,pitch_deg,roll_deg";
inline constexpr std::string_view kTiesHeader = "t_start,t_end,lat_deg,lon_deg,depth_m,g_mgal,sigma_mgal";
inline constexpr std::string_view kTruthHeader =
    "time,lat_deg,lon_deg,depth_m,g_true_mgal,gamma_depth_mgal,anomaly_mgal,tide_mgal,f_true_mps2,bias_mgal,"
    "scale_mgal,misalignment_mgal,drift_mgal,thermal_mgal,noise_mgal,temp_degC,v_east_mps,v_north_mps,v_up_mps,"
    "heading_deg,pitch_deg,roll_deg,line_id,clipped";

/// Shortest round-trip text of v, byte for byte what std::to_chars(first, last, v) writes (fixed or
/// scientific, whichever is shorter, fixed on a tie), with the digits from Dragonbox (fmt's
/// fmt::detail::dragonbox::to_decimal, about 3× fewer instructions than libstdc++'s to_chars). Checked
/// against std::to_chars on millions of random doubles (io_shortest_double_test). Needs 32 chars at
/// `out`; returns the end.
char* format_shortest(double v, char* out);

/// Fixed-point text of a finite v with `decimals` digits after the point, byte for byte what
/// std::to_chars(first, last, v, std::chars_format::fixed, decimals) writes (the correctly rounded
/// decimal of v's exact binary value, "-" for a negative v even when the digits are all 0). For 0–9
/// decimals and |v|·10^decimals < 2⁵², the digits come from v·10^decimals rounded to the nearest integer
/// (provably the correct rounding unless the rounded product is a half); a half, and every other case, is
/// left to std::to_chars (about 10× the instructions). Checked against std::to_chars on millions of values
/// (io_shortest_double_test). Needs 311 + decimals chars at `out` (DBL_MAX has 309 digits); returns the end.
char* format_fixed(double v, int decimals, char* out);

/// Buffered line writer with allocation-free number and time formatting (std::to_chars, shortest
/// round-trip doubles; times as ISO 8601 with 9 fractional digits, the date part cached per day).
class CsvWriter {
 public:
  /// @throws std::runtime_error naming the path if it cannot be opened.
  CsvWriter(const std::string& path, std::string_view header);
  ~CsvWriter();
  CsvWriter(const CsvWriter&) = delete;
  CsvWriter& operator=(const CsvWriter&) = delete;

  CsvWriter& time(std::int64_t t_ns);
  CsvWriter& num(double v);
  /// The values in order, as num() each (one buffer check for them all).
  CsvWriter& nums(std::initializer_list<double> v);
  CsvWriter& integer(std::int64_t v);
  void end_row();
  /// Flushes and closes; @throws std::runtime_error on a write error (disk full…).
  void close();
  const std::string& path() const { return path_; }

 private:
  void sep();
  void reserve(std::size_t n);
  std::string path_;
  std::FILE* file_ = nullptr;
  char* buf_ = nullptr;
  std::size_t len_ = 0;
  bool first_ = true;
  std::int64_t cached_day_ = INT64_MIN;
  char date_[11] = {};
};

/// Fast ISO 8601 formatting into out (at least 30 bytes); returns the length written.
std::size_t format_time(std::int64_t t_ns, char* out, std::int64_t& cached_day, char* cached_date);

}  // namespace auvgrav::io
