#pragma once
/// @file config.hpp
/// Engine configuration: everything the pipeline needs to turn triax + navigation into gravity.
/// Validated once (EngineConfig::validate throws naming the field), then used read-only.
/// io/engine_config_file.hpp reads it from YAML; the same keys appear under `process:` in scenario files.

#include <cstdint>
#include <string>

namespace auvgrav::engine {

enum class MotionMode {
  kSisg,  ///< scalar, attitude-based: f_U from C_b^n · R_mount · f_s (physics.md §2)
  kRisg,  ///< rotation-invariant: g = √(V² − a_E² − a_N²) − a_U, no attitude needed
};

enum class FilterMode {
  kZeroPhase,  ///< reprocessing: symmetric FIR, outputs stamped at the window centre (no delay)
  kCausal,     ///< onboard: same FIR, outputs stamped at the newest input (delay = length/2, reported)
};

enum class FilterKind { kBlackman, kBoxcar };

struct EngineConfig {
  MotionMode mode = MotionMode::kSisg;

  // Sensor and mounting (sensor frame → body: R_mount = Yaw·Roll·Pitch, seed appendix).
  double mount_pitch_deg = 0.0, mount_roll_deg = 0.0, mount_yaw_deg = 0.0;
  /// 1σ of the mount pitch and roll, deg: how well the angles above are known. An error δ (a rotation of
  /// the sensor about its X and Y axes) moves SISG's gravity by δ·(u × a)/|u|², a the horizontal specific
  /// force of accelerations and turns (the navigation's; the constant −g|δ|²/2 is the ties' b0): it enters
  /// sigma_mps2 as σ_δ·|window mean of (u × a)_xy|/|u|², and with the tilt leak it sets kFlagTiltLeak. 0.5°: not measured
  /// (the seed's external alignment is "within about 1 degree or less"); give the alignment survey's σ.
  double mount_sigma_deg = 0.5;
  double lever_arm_m[3] = {0.0, 0.0, 0.0};  ///< nav reference → sensor, body RFU
  double iir_corner_hz = 0.16;              ///< the electronics' 5-stage IIR (IA = 13); 0 = not modelled
  double full_scale_g = 3.0;                ///< samples beyond this (or flagged) are rejected as clipped
  /// A triax epoch whose motion-corrected gravity (its anomaly before the sensor-error model) departs from
  /// the median of the last 5 minutes' (one epoch a second) by more than outlier_sigma robust σ (1.4826·MAD
  /// of those, and at least kOutlierFloor_mps2) is rejected as an outlier (counted, its outputs flagged
  /// rejected input): a logger's corrupted sample or a navigation glitch, not gravity. Tested once the
  /// navigation segment has a minute of them after the IIR model's warm-up. 0 = keep every epoch.
  double outlier_sigma = 8.0;
  /// 100 mGal: never rejected closer than this. A smaller spike on one epoch moves a 300-s filter's output
  /// at a 1-Hz log by under 0.7 mGal; the model's own fast errors (an unmeasured mount in turns: about 6
  /// mGal) stay far below it.
  static constexpr double kOutlierFloor_mps2 = 1e-3;

  // Timing.
  double nav_time_offset_s = 0.0;           ///< nav clock − triax clock (configured)
  bool estimate_time_offset = false;        ///< estimate by cross-correlation of vertical accelerations
  double max_time_offset_s = 5.0;           ///< search range of the estimate
  double max_nav_gap_s = 2.0;               ///< longer nav gaps: output flagged, filter restarted
  /// Horizontal accelerations are the slope of a least-squares line through the DVL velocities over
  /// velocity_smoothing_s (on the nav grid) instead of a three-point difference: the DVL's white noise
  /// differentiated at 10 Hz reaches gravity through the attitude's variation within the sensor IIR's
  /// memory (0.45 mGal RMS on the survey at 0.05 m/s noise). Smoothing the horizontal part
  /// matters little there: a horizontal-acceleration error cancels for a constant tilt. The window is
  /// centred (unbiased for a quadratic velocity), so nodes form velocity_smoothing_s / 2 later (live
  /// latency). SISG only; RISG and 0 keep the three-point difference.
  double velocity_smoothing_s = 30.0;
  double max_triax_gap_s = 5.0;             ///< longer triax gaps: filter restarted

  // Reference field and reductions.
  double water_density_kgm3 = 1027.0;
  double geoid_height_m = 0.0;
  bool tide = true;

  // Output filter.
  FilterKind filter_kind = FilterKind::kBlackman;
  double filter_length_s = 300.0;           ///< FIR length; the seed's preset: boxcar, 60 s
  FilterMode filter_mode = FilterMode::kZeroPhase;
  double output_interval_s = 10.0;
  bool emit_edges = true;                   ///< emit flagged outputs at data edges instead of dropping them

  // Noise assumed for the uncertainty (1σ per output). The navigation's white noise (velocity_noise_mps,
  // depth_noise_m) is estimated from the data as soon as there are enough fixes (NoiseEstimates); the
  // configured values stand until then, and a summary warns when the data disagree with them.
  double sensor_white_mps2_per_rthz = 2.0e-7;
  double velocity_noise_mps = 0.01;
  /// 1σ white noise of the pressure depth, m: its second differences enter the vertical acceleration.
  double depth_noise_m = 0.01;
  /// 1σ of each horizontal axis's uncalibrated bias (X, Y). A tilted sensor projects it into gravity,
  /// (u_x b_x + u_y b_y) in SISG with u the measured up direction in the sensor frame, (f_x b_x + f_y b_y)/V
  /// in RISG: σ_leak = σ_h·|u_h|, ≈ σ_h·sin(tilt). Enters sigma_mps2; 20 mGal is the magnitude of a
  /// triax's horizontal biases without a multi-position (tumble) calibration.
  double horizontal_bias_mps2 = 2.0e-4;
  /// 1σ of each axis's scale-factor error (dimensionless). With the Z bias (σ as horizontal_bias_mps2), it
  /// leaks at second order in the tilt, which neither the ties (level) nor the horizontal-bias estimate
  /// (first order) take: b_z(1 − u_z) ≈ b_z|u_h|²/2, s_h·g·|u_h|² and −s_z·g·|u_h|². Sigma adds
  /// σ_q·| |ū_h|² − |u_ref|² | with σ_q = √((σ_h/2)² + 2(g·σ_s)²): 12 mGal per unit |u_h|² (1.1 mGal at
  /// 18°) for 20 mGal and 5 ppm, the class of an uncalibrated triax (measured on survey_deep_3000m: a
  /// systematic −8.5 mGal per unit). A tumble calibration (apply_tumble_calibration) sets it to the
  /// tumble's own scale σ.
  double scale_sigma = 5.0e-6;
  /// The tilt at which the level b0 was tied (the ties' mean up_x, up_y; EpochTerms): the ties' b0
  /// absorbs the biases' leak b·u_ref, so what remains is b·(ū − u_ref), ū the output window's mean up
  /// direction: σ_leak = σ_h·|ū − u_ref|. Without a reference (no ties), u_ref = 0.
  bool tilt_reference_set = false;
  double tilt_reference_up[2] = {0.0, 0.0};
  /// The horizontal biases estimated in the mission (io/mission horizontal_bias_fit.hpp: the attitude
  /// changes against a smooth field): when set, every output's g_obs loses b·(ū − u_ref) and the tilt-leak
  /// σ becomes √(dᵀ C d), d = ū − u_ref, C the estimate's 2 × 2 covariance (row-major, (m/s²)²), instead of
  /// σ_h·|d|. The kFlagTiltLeak threshold then applies to that residual σ.
  bool horizontal_bias_set = false;
  double horizontal_bias_estimate_mps2[2] = {0.0, 0.0};
  double horizontal_bias_cov_mps2sq[4] = {0.0, 0.0, 0.0, 0.0};
  /// Sensor correction from a tumble calibration (tumble/tumble_fit.hpp; io/formats/tumble_file.hpp
  /// apply_tumble_calibration fills it): every triax sample is replaced, before anything else, by
  ///   f = A·(raw − b − c∘(T − T_ref)),  V = |f|
  /// (A the internal alignment matrix, row-major; b, c per axis). The per-axis drift is not extrapolated
  /// (a power cycle restarts it; the Z level is the ties' b0); horizontal_bias_mps2 then carries the
  /// tumble's residual X/Y bias σ instead of the uncalibrated 20 mGal.
  bool sensor_correction = false;
  double sensor_alignment[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
  double sensor_bias_mps2[3] = {0, 0, 0};
  double sensor_thermal_mps2_per_K[3] = {0, 0, 0};
  double sensor_t_ref_degC = 0;
  /// Outputs whose σ_leak exceeds this are flagged kFlagTiltLeak (e.g. pitched descents).
  double tilt_leak_flag_mps2 = 1.0e-5;
  /// Pitch/roll white noise per fix (1σ, deg) until the navigation's own is estimated (NoiseEstimates):
  /// it enters sigma through the attitude's motion (EpochTerms::attitude_noise_var_mps2sq).
  double attitude_noise_deg = 0.01;
  /// 1σ of the navigation's pitch and roll error that stays over the mission (its bias: the INS's stated
  /// attitude accuracy), deg. It tilts the up direction as a mount error does, so it moves SISG's gravity
  /// by δ·(u × a)/|u|² in turns and accelerations and enters sigma with mount_sigma_deg in quadrature
  /// (σ_δ² = mount_sigma_deg² + attitude_bias_deg²; kFlagTiltLeak alike). Its white part is
  /// attitude_noise_deg. Unlike the noise, it cannot be estimated from the data. 0.01: a survey-grade INS.
  double attitude_bias_deg = 0.01;
  /// Outputs whose calibration σ (the drift/thermal model's covariance at that time) exceeds this are
  /// flagged kFlagCalibrationUncertain.
  double calibration_flag_mps2 = 1.0e-5;

  /// Upper bounds of validate() on the durations (s). Times are int64 ns (±9.2e9 s): these keep every
  /// seconds → ns conversion, and its sum with a time stamp of this era, inside that range.
  static constexpr double kMaxClockOffset_s = 1e9;   ///< |nav_time_offset_s|: 32 years (a GPS week rollover is 619 315 200 s)
  static constexpr double kMaxOffsetSearch_s = 86400.0;  ///< max_time_offset_s: one day
  static constexpr double kMaxDuration_s = 1e8;      ///< max_nav_gap_s, max_triax_gap_s: 3.2 years
  static constexpr double kMaxFilterLength_s = 1e6;  ///< filter_length_s, output_interval_s: 11.6 days

  /// @throws std::invalid_argument naming the field (e.g. "filter_length_s must be > 0").
  void validate() const;
};

std::string to_string(MotionMode m);
std::string to_string(FilterMode m);
std::string to_string(FilterKind k);

}  // namespace auvgrav::engine
