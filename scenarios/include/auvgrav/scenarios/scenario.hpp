#pragma once
/// @file scenario.hpp
/// A synthetic mission, fully resolved: every parameter with its unit, every default filled in.
/// io/scenario_file.hpp reads it from YAML (unknown keys, wrong units and impossible values refused with
/// the key and line) and writes it back as scenario.resolved.yaml. Defaults and where they come from are
/// documented in scenarios/*.yaml and in the comments here.
///
/// Every error source has an `enabled` switch so an error budget can be measured one source at a time.

#include <cstdint>
#include <limits>
#include <string>
#include <vector>

namespace auvgrav::scenarios {

/// One leg of the mission plan. The vehicle first turns onto heading_deg (smooth heading profile at the
/// turn radius), changes speed and depth smoothly at the start of the leg, then holds them.
/// A leg lasts `duration_s`, or until `length_m` of horizontal track has been covered.
struct Leg {
  enum class Kind { kStatic, kCruise };
  Kind kind = Kind::kCruise;
  std::string label;          ///< e.g. "dock", "line 3"
  int line_id = -1;           ///< survey line id (≥ 0 on survey lines; -1 elsewhere)
  double heading_deg = 0.0;   ///< course over ground, clockwise from north
  double speed_mps = 0.0;     ///< horizontal speed through the leg (0 for static)
  double depth_m = 0.0;       ///< target depth below the sea surface
  double length_m = 0.0;      ///< horizontal length (cruise legs; 0 = use duration)
  double duration_s = 0.0;    ///< duration (static legs, or cruise legs without length)
  bool tie = false;           ///< a gravity tie station (static legs only): written to ties.csv
};

struct Trajectory {
  double origin_lat_deg = 0.0;       ///< start (dock) position
  double origin_lon_deg = 0.0;
  std::string start_time_utc = "2026-01-01T00:00:00Z";
  double turn_radius_m = 250.0;      ///< mean radius of heading changes
  double max_accel_mps2 = 0.05;      ///< horizontal speed changes (AUV-typical 0.02–0.1 m/s²)
  double max_vertical_speed_mps = 0.5;  ///< descent/ascent rate (REMUS/HUGIN ~0.3–1 m/s)
  std::vector<Leg> legs;
};

/// Band-limited random motion: a sum of sinusoids with random phases and frequencies in [f_min, f_max],
/// scaled to the stated peak amplitude. Smooth (C∞), so its derivatives are exact.
struct Oscillation {
  bool enabled = true;
  double amplitude = 0.0;  ///< peak (m for heave, deg for angles)
  double f_min_hz = 0.02;
  double f_max_hz = 0.1;
};

struct Motion {
  Oscillation heave{true, 0.3, 0.02, 0.1};            ///< m (issue: ±0.3 m at 0.02–0.1 Hz)
  Oscillation pitch{true, 1.0, 0.02, 0.1};            ///< deg
  Oscillation roll{true, 0.5, 0.02, 0.1};             ///< deg
  Oscillation heading_wander{true, 1.0, 0.002, 0.02}; ///< deg (crab/heading wander)
  /// Slow tilt of a seafloor sensor: pitch and roll change linearly (deg/day), e.g. settling of a frame.
  double tilt_pitch_deg_per_day = 0.0;
  double tilt_roll_deg_per_day = 0.0;
};

/// Ground shaking (a nearby earthquake) applied to the vehicle/frame position: a band-limited random
/// displacement with a smooth (sin²) envelope, scaled so the peak acceleration is peak_accel_mps2 on the
/// horizontal axes and vertical_ratio × that on the vertical.
struct Shaking {
  bool enabled = false;
  double start_s = 0.0;          ///< from mission start
  double duration_s = 120.0;
  double peak_accel_mps2 = 9.8;  ///< ±1 g
  double vertical_ratio = 0.6;
  double f_min_hz = 0.5;
  double f_max_hz = 5.0;
};

struct Prism {
  double west_m, east_m, south_m, north_m;  ///< local ENU from the origin
  double top_below_seafloor_m;              ///< burial depth of the top face
  double thickness_m;
  double density_contrast_kgm3;
};
struct PointMass {
  double east_m, north_m;
  double depth_below_seafloor_m;
  double mass_kg;  ///< excess mass (may be negative)
};

struct AnomalyField {
  double seafloor_depth_m = 1500.0;         ///< flat seafloor below the sea surface
  std::vector<Prism> prisms;
  std::vector<PointMass> point_masses;
  double gradient_east_mgal_per_km = 0.0;   ///< optional regional gradient (vertical component)
  double gradient_north_mgal_per_km = 0.0;
};

struct Environment {
  double water_density_kgm3 = 1027.0;  ///< free-water gradient 0.3086 − 4πGρ_w mGal/m
  double geoid_height_m = 0.0;         ///< sea surface above the ellipsoid
  bool tide_enabled = true;            ///< Longman (1959) solid-earth tide
  /// Water temperature: surface value, linear decrease with depth to a floor, and a daily cycle.
  double surface_temp_degC = 15.0;
  double temp_gradient_degC_per_m = -0.01;
  double deep_temp_degC = 4.0;
  double daily_temp_amplitude_degC = 0.5;
};

/// Triax sensor error model (physics.md §5). Per-axis values are X, Y, Z.
struct Sensor {
  double log_rate_hz = 1.0;          ///< output (logging) rate
  double internal_rate_hz = 20.0;    ///< rate of the electronics' IIR; integer multiple of log_rate_hz
  double iir_corner_hz = 0.16;       ///< IA = 13 (seed)
  bool iir_enabled = true;
  double full_scale_g = 3.0;         ///< clipping at ±full_scale_g × 9.80665 m/s²
  bool clipping_enabled = true;
  double quantum_mps2 = 3.0e-8;      ///< ~1e-9 of full scale (seed: ppb resolution); 0 disables

  bool bias_enabled = true;
  double bias_mgal[3] = {20.0, -15.0, 8.0};
  bool scale_enabled = true;
  double scale_ppm[3] = {5.0, -3.0, 2.0};
  bool misalignment_enabled = true;
  double misalignment_urad[3] = {20.0, -10.0, 15.0};  ///< residual after the factory alignment
  /// Non-orthogonality (with misalignment_enabled), µrad: o = (o_x, o_y, o_z) is half the deviation
  /// from 90° of the Y–Z, X–Z and X–Y angles between the sensitive axes. The misalignment matrix is
  ///   M = I + [δ]× + O,  O = [0 o_z o_y; o_z 0 o_x; o_y o_x 0]
  /// ([δ]×: the rotation about X, Y, Z by misalignment_urad), applied as raw = f + (M − I)·f + …; a
  /// rotation of the triad ([δ]×) is invisible to a tumble in gravity, O is what it recovers.
  double nonorthogonality_urad[3] = {0.0, 0.0, 0.0};
  /// External mount angles: the sensor frame relative to the body (seed appendix pitch, roll, yaw).
  bool mount_enabled = true;
  double mount_pitch_deg = 0.3, mount_roll_deg = -0.2, mount_yaw_deg = 0.5;
  double lever_arm_m[3] = {0.0, 0.5, -0.2};  ///< nav reference → sensor, body RFU

  bool drift_enabled = true;
  double drift_mgal_per_day[3] = {0.5, -0.4, 0.8};
  double settling_mgal[3] = {0.0, 0.0, 1.5};  ///< a in a·(1 − e^{−t/τ})
  double settling_tau_day = 0.5;

  bool thermal_enabled = true;
  double thermal_mgal_per_degC[3] = {0.5, 0.5, 1.0};
  double t_ref_degC = 10.0;
  double housing_time_constant_s = 1800.0;  ///< sensor temperature follows water with this lag

  bool noise_enabled = true;
  double white_mps2_per_rthz = 2.0e-7;   ///< one-sided white noise density
  double flicker_mps2_per_rthz_at_1mhz = 1.0e-6;  ///< 1/f component, density at 1 mHz; 0 disables
};

/// Navigation (INS/DVL/pressure) error model.
struct Navigation {
  double rate_hz = 10.0;
  double time_offset_s = 0.0;   ///< nav clock − triax clock
  /// Time-stamp jitter, s: each fix's stamp gets an independent error uniform in ±time_jitter_s (1σ =
  /// time_jitter_s/√3); its values stay those of the true time. < 0.25/rate_hz, so stamps stay strictly
  /// increasing (two stamps move by less than half an interval). An error source: off with errors_enabled.
  double time_jitter_s = 0.0;
  bool errors_enabled = true;
  double position_drift_fraction = 0.001;  ///< random walk ~0.1 % of distance travelled
  double fix_interval_s = 600.0;           ///< USBL-like fix resets position error (0 = none)
  double fix_sigma_m = 2.0;
  double velocity_noise_mps = 0.01;        ///< DVL white noise (1σ)
  double velocity_bias_mps = 0.002;
  double heading_noise_deg = 0.05, heading_bias_deg = 0.05;
  double pitch_roll_noise_deg = 0.01, pitch_roll_bias_deg = 0.01;
  double depth_noise_m = 0.01;
  double dropout_probability = 0.0;        ///< per-sample probability that a nav sample is missing
};

struct Ties {
  double sigma_mgal = 0.02;   ///< uncertainty of the tie station values
  bool errors_enabled = true; ///< add a random error of sigma_mgal to each tie value
};

/// Expected bounds the engine must meet on this scenario (checked by `auvgrav scenario run`): the metric
/// must lie in [min, max]; an infinite bound is no bound (a file gives max, min or both).
struct Expectation {
  std::string metric;   ///< e.g. "rms_error_mgal", "drift_mgal_per_day", "within_2sigma_fraction"
  double max = std::numeric_limits<double>::infinity();
  double min = -std::numeric_limits<double>::infinity();
};

/// A multi-position calibration (tumble) on a rotation table or by hand, at a static leg: the table
/// sets the body attitude (body = table frame; with the mount disabled, the sensor's nominal axes).
/// Timeline from start_s: for each repeat r (0 … repeats − 1), soak_s at the current orientation (the
/// chamber, when enabled, at chamber_temp_degC + r × chamber_temp_step_degC; the sensor follows with
/// sensor.housing_time_constant_s), then each position of the design: a rotation from the previous
/// orientation about a fixed axis (quintic smoothstep, peak rate rotation_rate_deg_per_s), then dwell_s
/// at rest. A position is an up direction in the body frame; the orientation is the smallest rotation
/// that turns it up. Before start_s the table holds the first position.
struct Tumble {
  bool enabled = false;
  double start_s = 60.0;
  double dwell_s = 300.0;
  double rotation_rate_deg_per_s = 10.0;
  int repeats = 1;
  double soak_s = 0.0;
  bool chamber_enabled = false;
  double chamber_temp_degC = 20.0;
  double chamber_temp_step_degC = 0.0;
};

/// How the mission's instrument has changed since its bench calibration. Per seed, the Z axis's drift
/// rate gets b1_sigma_mgal_per_day · N(0,1) added and its settling amplitude settling_sigma_mgal · N(0,1)
/// (with sensor.drift_enabled; 0, the default, = no change). A `calibration.prior_scenario` (the bench)
/// does not take this section from the mission's `--set` overrides: it is the mission's own. With the
/// processing prior's σ here (calibration.prior.b1_change_sigma_mgal_per_day, .settling_sigma_mgal), an
/// ensemble of seeds draws its truths from the distribution the prior claims, which is what a check of
/// sigma's coverage over seeds needs (tests/scenario/ensemble_coverage_test.cpp).
struct SinceBench {
  double b1_sigma_mgal_per_day = 0.0;
  double settling_sigma_mgal = 0.0;
};

struct Scenario {
  std::string name;
  std::string description;
  std::uint64_t seed = 1;
  Trajectory trajectory;
  Motion motion;
  Shaking shaking;
  AnomalyField anomaly;
  Environment environment;
  Sensor sensor;
  Navigation navigation;
  Ties ties;
  Tumble tumble;
  SinceBench since_bench;
  std::vector<Expectation> expect;
};

}  // namespace auvgrav::scenarios
