#pragma once
/// @file horizontal_bias.hpp
/// In-mission estimate of the triax's horizontal-axis biases b = (b_x, b_y) from the vehicle's own attitude
/// changes (issue 12, item 4).
///
/// A horizontal bias reaches the tied gravity as b·d(t), d = ū − u_ref the output window's mean up direction
/// in the sensor frame minus the ties' (engine/config.hpp tilt_reference_up). Wherever d changes (pitched
/// descents and ascents, trim changes, rolled turns) the track is
///     y(t) = F(t) + b·d(t) + e(t),
/// F the unknown field along the track plus whatever slow calibration error is left: a smooth nuisance,
/// modelled per attitude event as a uniform cubic B-spline with knots `knot_spacing_s` apart over the event
/// and `pad_s` either side, its coefficients a random walk as rough as the level flight shows the field. What the spline cannot follow — the fast part of d, its steps at the start
/// and end of a descent — carries b. Least squares (Eigen) with the prior as two residuals, a Huber loss by
/// iterative reweighting, and the data's covariance inflated by n/n_eff, n_eff = one residual per
/// `correlation_s` (the residuals of a low-passed track are correlated over the filter length).
/// Pure numerics: no engine or file types.

#include <string>
#include <vector>

namespace auvgrav::drift {

struct TiltSample {
  double t_s = 0;          ///< time, s (any origin; increasing)
  double value_mps2 = 0;   ///< the track's value (anomaly), m/s²
  double dx = 0, dy = 0;   ///< ū − u_ref, dimensionless
  bool usable = true;      ///< false: a flagged output (gap, edge, clipped …) kept out of the fit
};

struct HorizontalBiasOptions {
  double prior_mps2[2] = {0.0, 0.0};
  double prior_sigma_mps2 = 2.0e-4;     ///< per axis, 1σ
  std::string prior_source = "default prior";
  double event_threshold = 0.01;        ///< |d| above which an output belongs to an attitude event (0.57°)
  double knot_spacing_s = 900.0;        ///< the nuisance spline's knot spacing
  double pad_s = 1800.0;                ///< window beyond each event
  double correlation_s = 300.0;         ///< one independent residual per correlation_s
  double max_gap_s = 60.0;              ///< a gap longer than this ends a window
  double huber_k = 1.5;                 ///< Huber threshold in units of the residual σ
  double min_dof = 3.0;                 ///< n_eff − nuisance parameters below this: the data are not used
  double plausible_chi2 = 13.8;         ///< data vs prior, 2 dof, 99.9 %: beyond it the estimate is refused
  /// The field's prior roughness: consecutive spline coefficients differ by N(0, σ_Δ²) (a random walk at
  /// the knot spacing). 0: σ_Δ from the mission's own level flight, the RMS change of the track over one knot
  /// spacing outside the attitude events (the field as the vehicle saw it, with every error, so on the
  /// generous side); < 0: no roughness prior (knots alone).
  double field_step_sigma_mps2 = 0.0;
};

struct HorizontalBiasEstimate {
  bool ran = false;          ///< there were events and enough data
  bool refused = false;      ///< the data contradict the prior (or are degenerate): nothing applied; for a
                             ///< contradiction sigma_mps2 is the prior's widened to |b_data − prior| + 2σ_data
  double b_mps2[2] = {0, 0};               ///< posterior mean
  double cov_mps2sq[4] = {0, 0, 0, 0};     ///< posterior covariance, row-major
  double sigma_mps2[2] = {0, 0};
  double data_b_mps2[2] = {0, 0};          ///< the data alone (when both axes are observed), else the posterior
  double information_ratio[2] = {0, 0};    ///< data information / prior information per axis
  std::string source[2];                   ///< per axis: where the value comes from
  int events = 0, windows = 0, points = 0, nuisance_parameters = 0;
  double n_effective = 0;
  double residual_sigma_mps2 = 0;
  double chi2_vs_prior = 0;
  double field_step_sigma_mps2 = 0;        ///< the σ_Δ used (0: none)
  int field_step_pairs = 0;                ///< level-flight pairs it was estimated from
  std::vector<std::string> warnings;
};

/// @throws std::invalid_argument for bad options (non-positive spacings, σ).
HorizontalBiasEstimate estimate_horizontal_bias(const std::vector<TiltSample>& samples,
                                                const HorizontalBiasOptions& options);

}  // namespace auvgrav::drift
