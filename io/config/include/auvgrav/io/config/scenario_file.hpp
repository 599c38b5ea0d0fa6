#pragma once
/// @file scenario_file.hpp
/// Scenario files: YAML (yaml-cpp 0.7) → auvgrav::scenarios::Scenario, strictly validated, and back.
///
/// The file's sections map 1:1 onto the structs of scenarios/scenario.hpp, and key names are the struct
/// field names; every key is optional unless marked (required), and a missing key takes the default in
/// scenario.hpp. Units are part of the key names (`speed_mps`, `depth_m`); a value is a plain number,
/// never a number with a unit string.
///
///   name (required), description, seed                       Scenario
///   trajectory: {origin_lat_deg, origin_lon_deg, start_time_utc, turn_radius_m, max_accel_mps2,
///                max_vertical_speed_mps}                      Trajectory (legs come from `plan`)
///   motion: {heave: OSC_m, pitch: OSC_deg, roll: OSC_deg, heading_wander: OSC_deg,
///            tilt_pitch_deg_per_day, tilt_roll_deg_per_day}   Motion
///       OSC_m = {enabled, amplitude_m, f_min_hz, f_max_hz}, OSC_deg = {enabled, amplitude_deg, f_min_hz,
///       f_max_hz}; amplitude_m / amplitude_deg fill Oscillation::amplitude.
///   shaking: {enabled, start_s, duration_s, peak_accel_mps2, vertical_ratio, f_min_hz, f_max_hz}
///   anomaly: {seafloor_depth_m, gradient_east_mgal_per_km, gradient_north_mgal_per_km,
///             prisms: [{west_m, east_m, south_m, north_m, top_below_seafloor_m, thickness_m,
///                       density_contrast_kgm3}],            (all prism keys required)
///             point_masses: [{east_m, north_m, depth_below_seafloor_m, mass_kg}]}  (all required)
///   environment, sensor, navigation, ties: every field of the struct of that name; per-axis values
///             (bias_mgal, scale_ppm, misalignment_urad, lever_arm_m, drift_mgal_per_day, settling_mgal,
///             thermal_mgal_per_degC) are lists of 3 numbers [X, Y, Z].
///   plan (required, non-empty): a list of one-key maps, expanded in order into Trajectory::legs:
///     - static:    {label, duration_s (required), depth_m, tie}  (no heading: the vehicle keeps its
///                   heading; a static first leg faces north, Leg::heading_deg = 0)
///     - cruise:    {label, heading_deg (required), speed_mps (required), depth_m, line_id,
///                   length_m | duration_s (exactly one)}
///     - lawnmower: {lines, line_length_m, line_spacing_m, first_heading_deg, speed_mps, depth_m,
///                   turn: left|right (all required), first_line_id (default 0)}  → scenarios/plan.hpp
///     - return:    {speed_mps, depth_m (both required)}: straight leg from the dead-reckoned end of
///                   the legs before it back to the origin  → scenarios/plan.hpp
///   expect: [{metric, min, max}] (metric required, and max, min or both; max > 0, min > 0, min < max; a
///           metric at most once; it passes when min ≤ value ≤ max). Metrics (all ≥ 0, evaluated by
///           `auvgrav scenario run` against the truth; drift and coverage over the unflagged outputs):
///       rms_error_mgal              RMS of (estimated − true) anomaly over the mission
///       max_abs_error_mgal          largest |estimated − true| anomaly
///       mean_error_mgal             |mean of (estimated − true)|
///       drift_mgal_per_day          |residual linear drift rate| of the corrected gravity
///       rms_60s_error_mgal          scatter (std about the mean) of the 60 s averages' error (the seed's
///                                   1-minute analysis; the mean is the tie reference's own error)
///       noise_floor_ratio           that scatter ÷ the same with only sensor noise on (a second run)
///       heading_correlated_mgal     error component correlated with heading (Eötvös / attitude)
///       speed_correlated_mgal       error component correlated with speed
///       tilt_error_rad              |estimated − true| tilt (seafloor sensors)
///       gravity_vector_change_mgal  |ΔV| of the aligned gravity vector, before vs after shaking
///       drift_sigma_mgal_per_day    σ of that drift rate, allowing for correlated residuals (AR(1))
///       within_1sigma_fraction      fraction of outputs with |error| ≤ the track's sigma_mgal (0.683 if
///                                   Gaussian and sigma right), within_2sigma_fraction the same for 2σ (0.954)
///       sigma_ratio_rms             RMS(error / sigma_mgal): 1 when sigma_mgal is right
///   process: how `auvgrav scenario run` processes the simulated mission: the keys of a processing
///           configuration (process_config.hpp), all optional. Read by load_scenario_file (ScenarioFile::
///           process); load_scenario accepts the section and ignores it. Relative paths in it
///           (calibration.prior_file, calibration.prior_scenario) are taken from the scenario file's folder
///           and must exist; a scenario cannot be its own prior_scenario; `calibration.fit: ties` given
///           explicitly needs a tie leg in the plan. Installation keys not set here (installation_keys())
///           come from `sensor:` at run time.
///
/// Every key, with its type, unit, physical range, default and doc, is declared once in the schema table of
/// scenario_file.cpp (config_schema.hpp: schema::scenario_keys(); the README's key reference is generated
/// from it); the readers take the keys of each map and each number's range from it, so a value outside its
/// range (a 1e15 s leg, a 1e9 m/s cruise, a latitude of 90) is refused at load time, at its key.
///
/// Refused, with a ScenarioError naming file, line and full key path: YAML syntax errors; unknown or
/// duplicate keys (with the closest known key suggested); non-numeric values, numbers carrying a unit
/// ("1.5 m/s"), quoted numbers, non-finite numbers, wrong types (map/list/scalar), booleans other than
/// true/false, non-integers where an integer is needed; impossible values: negative or zero speed on a
/// cruise leg, depth_m < 0 (above the surface) or below anomaly.seafloor_depth_m, rates ≤ 0,
/// internal_rate_hz not an integer multiple of log_rate_hz or of navigation.rate_hz (the simulator samples
/// both on the internal time grid) or not a whole number of nanoseconds per step,
/// iir_corner_hz ≥ internal_rate_hz / 2,
/// |lat| > 90, |lon| > 180, headings outside [0, 360), prism west ≥ east / south ≥ north / thickness ≤ 0,
/// f_min_hz > f_max_hz, water density outside [900, 1100] kg/m³ or |geoid height| > 200 m (the ranges of
/// models::WaterColumn), temperatures outside [−5, 50] °C (a kelvin or Fahrenheit slip), a bad ISO 8601 start time, an empty plan, a tie on a cruise leg, a cruise leg
/// with both or neither of length_m / duration_s, a survey line id used twice, a tie leg whose transitions
/// (turn, stop, ascent to the dock: the simulator's timeline) leave less than kMinTieSettledS = 60 s settled
/// at the station (scenarios/plan.hpp; named at its duration_s, with the transition time and the least
/// duration), an unknown expectation metric, and an override key that does not exist.

#include "auvgrav/io/config/process_config.hpp"
#include "auvgrav/scenarios/scenario.hpp"

#include <ostream>
#include <stdexcept>
#include <string>
#include <vector>

namespace auvgrav::io {

/// A scenario file that cannot be accepted. what() is "FILE:LINE: KEY.PATH: message" (LINE 1-based),
/// "FILE: --set KEY=VALUE: KEY.PATH: message" when the offending value came from an override, or
/// "FILE: KEY.PATH: message" when no line is known (e.g. a missing required key of the top level).
class ScenarioError : public std::runtime_error {
 public:
  ScenarioError(std::string file, int line, std::string key_path, std::string override_text, std::string message);

  const std::string& file() const { return file_; }
  /// 1-based line, 0 when unknown or when the value came from an override.
  int line() const { return line_; }
  /// Full key path, e.g. "sensor.bias_mgal", "plan[2].cruise.speed_mps"; empty for file-level errors.
  const std::string& key_path() const { return key_path_; }
  /// The `key=value` override the value came from, or empty.
  const std::string& override_text() const { return override_text_; }
  /// The message without the location prefix.
  const std::string& message() const { return message_; }

 private:
  std::string file_;
  int line_;
  std::string key_path_;
  std::string override_text_;
  std::string message_;
};

/// Reads, overrides, validates and expands a scenario file.
/// @param path the YAML file.
/// @param overrides `key=value` strings (the CLI's `--set`), applied in order to the parsed document
///        BEFORE validation. The key is a dotted path (`sensor.noise_enabled`, `motion.heave.enabled`,
///        list items by index: `plan.2.cruise.speed_mps` or `plan[2].cruise.speed_mps`); the value is
///        parsed as YAML (`sensor.bias_mgal=[0,0,0]`, `seed=7`). Missing intermediate sections are
///        created; a key that does not exist in the schema is refused like an unknown key in the file.
/// @throws ScenarioError for anything the file or an override gets wrong (see the file comment).
scenarios::Scenario load_scenario(const std::string& path, const std::vector<std::string>& overrides = {});

/// Same as load_scenario, from YAML text; `name` stands for the file name in error messages.
scenarios::Scenario parse_scenario(const std::string& yaml_text, const std::string& name,
                                   const std::vector<std::string>& overrides = {});

/// A scenario file with its processing section.
struct ScenarioFile {
  scenarios::Scenario scenario;
  ProcessConfig process;  ///< the `process:` section (every default when there is none); keys_set relative to it
  std::string path;       ///< the file as given to load_scenario_file (the name given to parse_scenario_file)
};

/// load_scenario plus the `process:` section (see the file comment). Overrides reach it too:
/// `process.mode=risg`, `process.filter.length_s=120`.
/// @throws ScenarioError for anything the file, its process section or an override gets wrong.
ScenarioFile load_scenario_file(const std::string& path, const std::vector<std::string>& overrides = {});

/// Same as load_scenario_file, from YAML text; `name` stands for the file in messages, and its folder is where
/// relative paths in `process:` are taken from.
ScenarioFile parse_scenario_file(const std::string& yaml_text, const std::string& name,
                                 const std::vector<std::string>& overrides = {});

/// Writes the scenario as YAML with every value filled in and the plan expanded into static/cruise
/// legs (scenario.resolved.yaml). Numbers are written with the shortest text that reads back to the
/// same double, so load_scenario(written file) gives an identical Scenario.
void write_resolved_scenario(const scenarios::Scenario& scenario, std::ostream& out);
/// The same, followed by the resolved `process:` section: every key with its value, paths resolved, except the
/// installation keys the section did not set, which stay unset (a comment names them), so that
/// load_scenario_file(written file) gives the same scenario and the same processing (including was_set of
/// the installation keys).
void write_resolved_scenario(const ScenarioFile& file, std::ostream& out);

/// The metrics an `expect:` entry may name (see the file comment).
const std::vector<std::string>& expectation_metrics();

}  // namespace auvgrav::io
