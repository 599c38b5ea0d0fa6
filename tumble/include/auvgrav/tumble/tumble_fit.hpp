#pragma once
/// @file tumble_fit.hpp
/// Multi-position ("tumble") calibration of the triax in 1 G: from static positions at a site of known
/// gravity, estimate per-axis bias, scale factor and non-orthogonality (the internal alignment,
/// models/triax_alignment.hpp), with each axis's thermal coefficient and drift rate, by a robust Ceres
/// fit with covariance and observability checks.
///
/// Model of the mean raw vector m_k of position k (time t_k, sensor temperature T_k):
///   | A·(m_k − b(t_k, T_k)) | = g_ref(t_k),   b_i(t, T) = b_i + r_i·(t − t0)[day] + c_i·(T − T_ref)
/// with A = K(s, α)⁻¹ and g_ref(t) = g_site + the Longman tide effect at t. Compared with imu_tk's
/// multi-position calibration (Tedaldi et al. 2014: g = 9.81, no temperature, no settling):
///   - g_site is the site's normal gravity (models/normal_gravity.hpp, WGS84 at lat and height) or a
///     given absolute value (an absolute-gravity station), plus the solid-earth tide;
///   - each axis's bias follows the thermal model (thermal/thermal_model.hpp's linear term, per axis)
///     and a linear drift; c and r are MAP estimates with Gaussian priors (a tumble at one temperature
///     leaves c at its prior, and says so);
///   - the electronics' 5-stage IIR low-pass (models/iir_filter.hpp) is still settling after each
///     rotation: the detector skips, after the last moving sample, the time its step response takes to
///     fall below 1e-10 of the step (iir_settling_s), so no transient enters a position's mean.
///
/// Observability: at least 9 positions with at least 9 distinct up directions (5° apart); then the
/// whitened Jacobian of (b, s, α) is column-equilibrated and its singular values computed; a reciprocal
/// condition below 1e-6 refuses the fit and names the parameters of the near-null direction (e.g. six
/// axis-only directions cannot resolve α). The covariance is ceres::Covariance at the solution, scaled
/// up by the reduced χ² when the residuals exceed their stated σ (with a warning), plus the reference
/// gravity's σ as a common scale-factor uncertainty.

#include "auvgrav/models/samples.hpp"
#include "auvgrav/models/triax_alignment.hpp"

#include <Eigen/Core>

#include <array>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

namespace auvgrav::tumble {

/// Time for the 5-stage IIR's unit-step response to come within `fraction` of its final value, s:
/// 1 − y(t) = e^{−x}·Σ_{k<5} x^k/k!, x = 2π f_c t (the analog cascade).
/// @throws std::invalid_argument if corner_hz ≤ 0 or fraction not in (0, 1).
double iir_settling_s(double corner_hz, double fraction);

/// How static positions are found in the triax stream.
struct DetectOptions {
  /// A sample is moving when |f(k) − f(k−1)|/Δt exceeds this, m/s² per s.
  double motion_threshold_mps2_per_s = 1e-4;
  double iir_corner_hz = 0.16;     ///< the electronics' IIR (IA = 13); 0 = not modelled (no settling skip)
  /// Skipped after the last moving sample: NaN = iir_settling_s(iir_corner_hz, 1e-10).
  double settle_s = std::numeric_limits<double>::quiet_NaN();
  double margin_before_s = 5.0;    ///< skipped before the first moving sample of the next rotation
  double min_dwell_s = 60.0;       ///< shorter static parts (after the skips) are not positions
  double block_s = 10.0;           ///< the scatter of block means gives each position's σ
};

/// One static position: means over its usable part.
struct StaticPosition {
  std::int64_t t_start_ns = 0, t_end_ns = 0, t_mean_ns = 0;
  Eigen::Vector3d mean_mps2 = Eigen::Vector3d::Zero();   ///< mean raw X, Y, Z
  Eigen::Vector3d sigma_mps2 = Eigen::Vector3d::Zero();  ///< 1σ of the means (block scatter)
  double temp_degC = 0;
  int n_samples = 0;
};

/// Finds the static positions (time order). Samples must be in time order (others are refused).
/// @throws std::invalid_argument for bad options or samples out of order.
std::vector<StaticPosition> detect_positions(const std::vector<TriaxSample>& samples, const DetectOptions& options);

/// Where the tumble was made and what gravity is there.
struct Site {
  double lat_deg = std::numeric_limits<double>::quiet_NaN();
  double lon_deg = 0.0;
  double height_m = 0.0;  ///< ellipsoidal
  /// Absolute gravity at the sensor, m/s² (tide-free); NaN = WGS84 normal gravity at lat, height.
  double g_mps2 = std::numeric_limits<double>::quiet_NaN();
  double g_sigma_mps2 = 0.0;  ///< 1σ of g_mps2 (or of the normal-gravity assumption)
  bool tide = true;           ///< add the Longman tide effect
};

struct TumbleFitOptions {
  Site site;
  double t_ref_degC = std::numeric_limits<double>::quiet_NaN();  ///< NaN = mean position temperature
  std::int64_t t0_ns = std::numeric_limits<std::int64_t>::min();  ///< INT64_MIN = first position's mean time
  std::array<double, 3> thermal_prior_mps2_per_K{0, 0, 0};       ///< c prior value per axis
  double thermal_prior_sigma_mps2_per_K = 2e-5;                  ///< 2 mGal/K (the class prior)
  double drift_prior_sigma_mps2_per_day = 1e-5;                  ///< 1 mGal/day (the class prior)
  /// Huber threshold, m/s² (not whitened); NaN = 3 × the median position σ.
  double loss_scale_mps2 = std::numeric_limits<double>::quiet_NaN();
  int min_positions = 9;
  double min_direction_separation_deg = 5.0;
};

/// Parameters in solver order: bias x,y,z; scale x,y,z; alpha yx,zx,zy; thermal x,y,z; drift x,y,z.
inline constexpr int kTumbleParameters = 15;
/// "bias_x" … "drift_z".
const char* tumble_parameter_name(int k);
/// The SI unit of parameter k: "m/s^2", "1", "1", "m/s^2/K", "m/s^2/day".
const char* tumble_parameter_unit(int k);

/// A tumble calibration: the fitted error model and how to apply it. Value type.
struct TumbleCalibration {
  models::TriaxErrorModel<double> model;     ///< b at (t0, T_ref), s, α
  std::array<double, 3> thermal_mps2_per_K{0, 0, 0};
  std::array<double, 3> drift_mps2_per_day{0, 0, 0};
  std::int64_t t0_ns = 0;
  double t_ref_degC = 0;
  /// Covariance of the 15 parameters, SI (tumble_parameter_unit).
  Eigen::Matrix<double, kTumbleParameters, kTumbleParameters> covariance =
      Eigen::Matrix<double, kTumbleParameters, kTumbleParameters>::Zero();
  /// Per parameter: "tumble" (the data), or "prior (…)" when the data add little to its prior.
  std::array<std::string, kTumbleParameters> source{};
  double g_reference_mps2 = 0;       ///< g_site used (tide-free)
  std::string g_source;              ///< "WGS84 normal gravity at …" or "given"
  double lat_deg = 0, lon_deg = 0, height_m = 0;
  double residual_rms_mps2 = 0;      ///< RMS of |A(m − b)| − g_ref over the positions
  double chi2_per_dof = 0;           ///< reduced χ² of the whitened residuals (before scaling)
  int n_positions = 0, n_directions = 0, n_downweighted = 0;
  std::vector<StaticPosition> positions;
  std::vector<double> residuals_mps2;  ///< per position
  std::vector<std::string> warnings;

  /// The internal alignment matrix A = K⁻¹.
  Eigen::Matrix3d alignment_matrix() const;
  /// b(t, T) per axis, m/s². The drift is extrapolated from t0 (its σ grows with it).
  Eigen::Vector3d bias_mps2(std::int64_t t_ns, double temp_degC) const;
  /// Corrected (aligned, bias- and scale-free) specific force: A·(raw − b(t, T)).
  Eigen::Vector3d correct(const Eigen::Vector3d& raw_mps2, std::int64_t t_ns, double temp_degC) const;
  /// 1σ of b_i(t, T), m/s², from the covariance.
  double bias_sigma_mps2(int axis, std::int64_t t_ns, double temp_degC) const;
};

/// Fits the tumble model. @throws std::invalid_argument naming the problem: too few positions, too
/// few distinct directions, a degenerate design (naming what cannot be resolved), bad options.
/// @throws std::runtime_error if the solver fails.
TumbleCalibration fit_tumble(const std::vector<StaticPosition>& positions, const TumbleFitOptions& options);

}  // namespace auvgrav::tumble
