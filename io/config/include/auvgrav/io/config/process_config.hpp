#pragma once
/// @file process_config.hpp
/// How a mission is processed: the engine configuration plus the calibration plan. Read from a YAML
/// file (`auvgrav process --config F`, `auvgrav fit --config F`) or from the `process:` section of a
/// scenario file — the same keys in both places (documented in the README, "Processing configuration").
///
///   mode: sisg | risg
///   mount_pitch_deg, mount_roll_deg, mount_yaw_deg, mount_sigma_deg, lever_arm_m: [x, y, z]   (sensor → body, seed appendix)
///   iir_corner_hz, full_scale_g
///   nav_time_offset_s, estimate_time_offset, max_time_offset_s, max_nav_gap_s, max_triax_gap_s
///   water_density_kgm3, geoid_height_m, tide
///   filter: {kind: blackman | boxcar, length_s, mode: zero_phase | causal, output_interval_s, emit_edges}
///   noise: {sensor_white_mps2_per_rthz, velocity_noise_mps, depth_noise_m, attitude_bias_deg, horizontal_bias_mps2,
///          tilt_leak_flag_mps2, calibration_flag_mps2}
///   calibration: {fit: none | ties | static | ties+static, prior_file, prior_scenario, drift_rate, thermal,
///                 thermal_rate, settling, average_s, tie_margin_s,
///                 static: {detect, block_s, min_duration_s, max_speed_mps, max_depth_range_m,
///                          max_heading_range_deg, max_gravity_std_mgal, max_position_drift_m, site_radius_m,
///                          site_depth_tolerance_m, margin_s, offsets: site | period, windows, windows_file}}
///   where windows is a list of [start, end] pairs (ISO 8601 UTC text or Unix seconds) and windows_file a text
///   file with one "start,end" pair per line (# comments, blank lines ignored; same time forms).
/// Every key is optional (defaults: engine/config.hpp and CalibrationPlan below); unknown keys (with the
/// closest key suggested), wrong types, numbers with units, quoted numbers, non-finite numbers, booleans
/// other than true/false and impossible values are refused with file, line and key path (ScenarioError, the
/// scenario loader's strict reader); the engine's rules are EngineConfig::validate()'s, reported at the key.
/// Every key is declared once, with its type, unit, physical range, default and doc, in the schema table of
/// process_config.cpp (config_schema.hpp: schema::process_keys()); the reader, the writer and the README's
/// key reference (`auvgrav config keys --markdown`) all come from it, and a value outside its range is
/// refused at its key. Besides the ranges: min_duration_s >= block_s, not both prior_file and prior_scenario,
/// and EngineConfig::validate() as a backstop.
///
/// Paths (prior_file, prior_scenario): a relative path is taken from the folder of the file that contains it
/// (the configuration file, or the scenario file for a `process:` section), or from the current directory
/// when it came from a `--set` override; it is stored resolved (absolute, normalised), and it must name an
/// existing file. An empty text, or nothing (`prior_file:`), means none.

#include "auvgrav/engine/config.hpp"
#include "auvgrav/engine/static_detector.hpp"

#include <cstdint>
#include <utility>

#include <iosfwd>
#include <string>
#include <vector>

namespace YAML {
class Node;
}

namespace auvgrav::io {

struct CalibrationPlan {
  enum class Fit {
    kNone,  ///< apply the prior calibration (if any) as it is
    kTies,  ///< fit the sensor-error model to the tie windows (ties.csv), with the prior's thermal terms
    kStatic,      ///< fit it to static periods (detected and/or declared): b0 is not observable from them
    kTiesStatic,  ///< both: the ties fix the level b0, the static periods add to b1, c, d, a, τ
  };
  Fit fit = Fit::kTies;
  std::string prior_file;      ///< calibration JSON from `auvgrav fit` (e.g. a bench fit); relative to the config file
  std::string prior_scenario;  ///< `auvgrav scenario run` only: a scenario whose own fit is the prior
  bool drift_rate = true;      ///< estimate b1
  bool thermal = true;         ///< estimate c (constrained by the prior when there is one)
  bool thermal_rate = false;   ///< estimate d
  bool settling = false;       ///< estimate a, τ
  /// Estimate the horizontal-axis biases b_x, b_y from the mission's attitude changes (descents, ascents,
  /// trim changes) with the tumble's prior or the default 20 mGal (drift/horizontal_bias.hpp), and remove
  /// their tilt leak b·(ū − u_ref) from the track (`process`, `scenario run`).
  bool horizontal_bias = true;
  double average_s = 60.0;     ///< observations = averages over this long within each tie window
  double tie_margin_s = 60.0;  ///< skip this much at both ends of a tie window (settling, filter edges)

  /// What is known of the sensor error before this mission's data (calibration.prior): the fit is a MAP
  /// estimate with these Gaussian priors, so that a parameter the data cannot constrain stays near its
  /// prior and its σ carries the prior's (drift/calibration.hpp, FitOptions::priors). With a bench
  /// calibration (prior_file / prior_scenario): b1 = the bench's, σ² = σ_bench² + b1_change_sigma²;
  /// c, d = the bench's with their covariance. Without one, the defaults below for the sensor class.
  /// b0 has no prior: it moves between calibrations (transport, power cycles) and comes from the ties.
  struct Prior {
    double b1_sigma_mgal_per_day = 1.0;         ///< no bench: b1 = 0 ± this (the seed's 1 mGal/day class)
    double b1_change_sigma_mgal_per_day = 0.3;  ///< with a bench: change of b1 between bench and mission
    double thermal_sigma_mgal_per_K = 2.0;      ///< no bench (or bench without c): c = 0 ± this
    double thermal_rate_sigma_mgal_per_K_per_h = 10.0;  ///< no bench d: d = 0 ± this, mGal/(K/h)
    /// The settling amplitude a = 0 ± this (0: no settling term) at τ = settling_tau_day, estimated as far
    /// as the data show it even with settling false; a freshly powered quartz triax settles by a few mGal
    /// over about half a day (physics.md: linear + exponential drift).
    double settling_sigma_mgal = 2.0;
    double settling_tau_day = 0.5;
    /// Plausibility: estimates beyond these are not believed (held at the prior, with a warning).
    double max_abs_b1_mgal_per_day = 10.0;
    double max_abs_thermal_mgal_per_K = 20.0;
    double max_abs_settling_mgal = 20.0;
  } prior;

  /// Static periods as calibration data (engine/static_detector.hpp): the vehicle at rest at a site of
  /// unknown gravity; one free offset per site (periods within site_radius_m / site_depth_tolerance_m) or
  /// per period.
  struct Static {
    bool detect = true;  ///< detect periods in the data (thresholds below); declared windows are used as well
    engine::StaticDetectorConfig detector;
    double margin_s = 300.0;  ///< skip this much at both ends of a period (the vehicle settling, filter edges)
    bool per_site = true;     ///< one offset per site (revisits constrain the drift); false: per period
    /// Declared windows [start, end], ns UTC; used as given, checked against the data.
    std::vector<std::pair<std::int64_t, std::int64_t>> windows;
    std::string windows_file;  ///< more declared windows, one "start,end" a line; resolved like prior_file
  } static_periods;
};

/// "none", "ties", "static", "ties+static".
std::string to_string(CalibrationPlan::Fit fit);

struct ProcessConfig {
  engine::EngineConfig engine;
  CalibrationPlan calibration;
  /// Which keys the file set explicitly (dotted, e.g. "mount_pitch_deg", "filter.length_s"; leaves only,
  /// in the order of process_config_keys()), so a caller can fill the rest from elsewhere (scenario run
  /// takes the installation from the scenario).
  std::vector<std::string> keys_set;
  bool was_set(const std::string& key) const;
};

/// Every key, dotted, in the order write_process_config writes them.
const std::vector<std::string>& process_config_keys();
/// The installation keys: mount_pitch_deg, mount_roll_deg, mount_yaw_deg, lever_arm_m, iir_corner_hz,
/// full_scale_g — how the sensor sits in the vehicle and what it is. `auvgrav scenario run` takes them from
/// the scenario's sensor unless the `process:` section sets them, so the scenario files do not write them
/// there (and the resolved scenario leaves them unset).
const std::vector<std::string>& installation_keys();

/// Reads a processing configuration file (an empty file gives every default).
/// @throws ScenarioError (scenario_file.hpp) with file, line, key.
ProcessConfig load_process_config(const std::string& path);
/// From a YAML map node (or a null node: every default); `file` names the source in messages, and its
/// folder is where relative paths are taken from.
ProcessConfig parse_process_config(const YAML::Node& node, const std::string& file);
/// Writes every key (defaults filled in), as a YAML map at the given indent (spaces, >= 0), so that
/// parse_process_config of the text gives the same configuration (numbers are written exactly; paths as
/// stored, i.e. resolved). keys_set is not written: read back, every key counts as set.
void write_process_config(const ProcessConfig& config, std::ostream& out, int indent = 0);

}  // namespace auvgrav::io
