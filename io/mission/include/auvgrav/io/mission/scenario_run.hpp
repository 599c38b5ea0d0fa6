#pragma once
/// @file scenario_run.hpp
/// `auvgrav scenario run`: simulate a scenario, process it as its `process:` section says, evaluate
/// against the truth, and check the scenario's own expected bounds.
///
/// Metrics (scenario_file.hpp lists the names):
///   rms_error_mgal, max_abs_error_mgal, mean_error_mgal, drift_mgal_per_day, heading_correlated_mgal,
///   speed_correlated_mgal — of track anomaly − truth anomaly through the same low-pass (evaluation.hpp);
///   drift_sigma_mgal_per_day — the drift's σ for AR(1)-correlated residuals; within_1sigma_fraction,
///   within_2sigma_fraction, sigma_ratio_rms — how well the track's own sigma_mgal covers its error
///   (drift and coverage over the unflagged outputs, evaluation.hpp);
/// A bound is `max`, `min` or both: the metric passes when finite and within them.
///   rms_60s_error_mgal — the scatter (std about the mean) of the error when the track's filter is the
///     seed's 60-s boxcar (refused otherwise); the mean is the tie reference's own error (mean_error_mgal);
///   noise_floor_ratio — rms_60s scatter ÷ the scatter of a second run of the same scenario (same seed)
///     with every error source off except the sensor noise: the issue's "within 1.25× of what the sensor
///     noise alone leaves through the same filter";
///   tilt_error_rad — the largest difference between the seed's tilt formulas (models/tilt.hpp) applied to
///     the first and last hour of the triax output (AZ drift-corrected as the seed's example: a change of V
///     is drift, attributed to Z) and the same formulas on the true sensor attitude;
///   gravity_vector_change_mgal — |ΔV| between the 5 minutes before shaking starts and the 5 minutes after
///     it ends (+1 min settling), minus the true change of |g| over the same windows.
/// The installation (mount angles, lever arm, IIR corner, full scale) is taken from the scenario's sensor
/// unless the process section sets it: the installation of a real vehicle is surveyed, not guessed.

#include "auvgrav/io/mission/evaluation.hpp"
#include "auvgrav/io/config/process_config.hpp"
#include "auvgrav/scenarios/scenario.hpp"

#include <functional>
#include <limits>
#include <string>
#include <utility>
#include <vector>

namespace auvgrav::io {

struct MetricResult {
  std::string metric;
  double value = 0;
  double max = std::numeric_limits<double>::infinity();   ///< upper bound (infinite: none)
  double min = -std::numeric_limits<double>::infinity();  ///< lower bound (infinite: none)
  bool pass = false;  ///< value finite and in [min, max]
};

struct ScenarioRunResult {
  std::string name;
  std::string out_dir;
  std::vector<MetricResult> metrics;
  std::uint64_t triax_samples = 0, clipped_samples = 0, outputs = 0;
  /// The Z axis's drawn change since the bench (the scenario's since_bench section; 0 without it).
  double b1_change_since_bench_mgal_per_day = 0, settling_change_since_bench_mgal = 0;
  double simulate_s = 0, process_s = 0, evaluate_s = 0;
  std::string mode;
  bool all_pass() const;
};

struct ScenarioRunOptions {
  std::vector<std::string> overrides;   ///< --set key=value (scenario keys and process.* keys)
  bool keep_files = true;               ///< leave sim/ and track/ in out_dir
  bool force_track = false;             ///< process and evaluate even when no bound needs the track
  std::function<void(const std::string&)> status;  ///< progress lines (stage names)
  /// A tumble calibration (io/formats/tumble_file.hpp) applied to the mission and to its prior scenario's
  /// bench fit (both must see the same corrected axes); "" = none.
  std::string tumble_file;
  double tumble_change_mps2 = 1e-5;  ///< apply_tumble_calibration's change σ
};

/// @throws ScenarioError for a bad scenario; std::runtime_error when a stage fails.
ScenarioRunResult run_scenario(const std::string& scenario_path, const std::string& out_dir,
                               const ScenarioRunOptions& options = {});

/// `auvgrav scenario run X.yaml --budget`: the scenario run once with every error source as the file says
/// ("all", in out_dir/all), then once per error source of the sensor and navigation models that is on in
/// the scenario, with that source switched off by an override (same seed, same processing; in
/// out_dir/without_<name>), and the error budget of the tracks (evaluation.hpp error_budget).
/// Sources (name → override): noise → sensor.noise_enabled, bias → sensor.bias_enabled, scale →
/// sensor.scale_enabled, misalignment → sensor.misalignment_enabled, drift → sensor.drift_enabled,
/// thermal → sensor.thermal_enabled, navigation → navigation.errors_enabled, ties → ties.errors_enabled.
struct ScenarioBudgetResult {
  ScenarioRunResult all;                 ///< the all-sources run (its bounds checked as usual)
  ErrorBudget budget;
  std::vector<std::string> sources_off;  ///< sources already off in the scenario (not run)
};
/// The error sources in the order of the table: (name, override key).
const std::vector<std::pair<std::string, std::string>>& budget_sources();
ScenarioBudgetResult run_scenario_budget(const std::string& scenario_path, const std::string& out_dir,
                                         const ScenarioRunOptions& options = {});

/// Fills the installation keys of `config` from the scenario's sensor, and noise.attitude_bias_deg from its
/// navigation's pitch_roll_bias_deg (0 without navigation errors), where the config does not set them.
void fill_installation(ProcessConfig& config, const scenarios::Scenario& scenario);

}  // namespace auvgrav::io
