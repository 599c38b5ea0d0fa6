#include "auvgrav/engine/output_stage.hpp"

#include "auvgrav/models/conventions.hpp"

#include <algorithm>
#include <cmath>

namespace auvgrav::engine {

using W = FilteredWindow;

OutputStage::OutputStage(const EngineConfig& config, const OutputConstants& constants)
    : cfg_((config.validate(), config)), k_(constants) {}

namespace {
// σ_q of EngineConfig::scale_sigma, m/s² per unit |u_h|².
double tilt2_sigma_mps2(const EngineConfig& cfg) {
  return std::hypot(cfg.horizontal_bias_mps2 / 2.0, std::sqrt(2.0) * kStandardGravity_mps2 * cfg.scale_sigma);
}
}  // namespace

double tilt_leak_sigma_mps2(const EngineConfig& cfg, double ux, double uy, double uh2) {
  const double rx = cfg.tilt_reference_set ? cfg.tilt_reference_up[0] : 0.0;
  const double ry = cfg.tilt_reference_set ? cfg.tilt_reference_up[1] : 0.0;
  const double dx = ux - rx, dy = uy - ry;
  // Second order in the tilt (EngineConfig::scale_sigma): the Z bias and the scale factors. Even in the
  // tilt, so through a window it is the window's mean of |u_h|², not |ū_h|²: an attitude oscillating
  // about level has ū_h ≈ 0 but leaks σ_q·mean |u_h|².
  const double h2 = uh2 >= 0.0 ? uh2 : ux * ux + uy * uy;
  const double q = tilt2_sigma_mps2(cfg) * std::abs(h2 - rx * rx - ry * ry);
  if (cfg.horizontal_bias_set) {
    const double* c = cfg.horizontal_bias_cov_mps2sq;
    return std::sqrt(std::max(0.0, c[0] * dx * dx + (c[1] + c[2]) * dx * dy + c[3] * dy * dy) + q * q);
  }
  return std::hypot(cfg.horizontal_bias_mps2 * std::hypot(dx, dy), q);
}

// The estimated horizontal biases' leak b·(ū − u_ref) (0 without an estimate).
double OutputStage::leak_correction(double ux, double uy) const {
  if (!cfg_.horizontal_bias_set) return 0.0;
  const double rx = cfg_.tilt_reference_set ? cfg_.tilt_reference_up[0] : 0.0;
  const double ry = cfg_.tilt_reference_set ? cfg_.tilt_reference_up[1] : 0.0;
  return cfg_.horizontal_bias_estimate_mps2[0] * (ux - rx) + cfg_.horizontal_bias_estimate_mps2[1] * (uy - ry);
}

TrackPoint OutputStage::emit(const FilteredWindow& w) {
  TrackPoint p;
  const double* v = w.values;
  p.t_ns = w.t_ns;
  p.g_obs_mps2 = v[W::kGObs] - leak_correction(v[W::kUpX], v[W::kUpY]);
  p.kinematic_mps2 = v[W::kKin];
  p.eotvos_mps2 = v[W::kEot];
  p.gamma_surface_mps2 = v[W::kGamma];
  p.free_water_mps2 = v[W::kFw];
  p.tide_mps2 = v[W::kTide];
  p.drift_mps2 = v[W::kDrift];
  p.thermal_mps2 = v[W::kThermal];
  p.lat_deg = v[W::kLat];
  p.lon_deg = v[W::kLon];
  p.depth_m = v[W::kDepth];
  p.heading_deg = deg_from_rad(std::atan2(v[W::kSinH], v[W::kCosH]));
  if (p.heading_deg < 0) p.heading_deg += 360.0;
  p.speed_mps = v[W::kSpeed];
  p.anomaly_mps2 = p.g_obs_mps2 + p.eotvos_mps2 + p.free_water_mps2 - p.gamma_surface_mps2 + p.tide_mps2 -
                   p.drift_mps2 - p.thermal_mps2;
  // Uncertainty: sensor white noise and DVL velocity noise through the output filter (Σh² of its taps),
  // Eötvös sensitivity ∂E/∂v_E = 2ω cos φ (+ 2v/R, negligible), and the calibration's covariance.
  // (Σh² over a truncated edge window is larger: taps renormalised by the weight.)
  const double h2 = k_.sum_h2 / (w.weight * w.weight);
  const double noise_in = cfg_.sensor_white_mps2_per_rthz * std::sqrt(0.5 * k_.fs_triax);
  const double sensor_sigma = noise_in * std::sqrt(h2);
  const double eot_sigma =
      2.0 * kOmegaEarth_radps * std::cos(rad_from_deg(p.lat_deg)) * v[W::kVelNoise] * std::sqrt(h2);
  // The pressure depth's white noise through its second difference (Pipeline's compute_depth_noise_gain).
  // Its variance is averaged over the window: interpolated nodes raise it (GridSample::noise_q).
  const double depth_sigma = std::sqrt(std::max(0.0, v[W::kDepthNoiseVar])) * k_.depth_gain / w.weight;
  // The calibration error is slow: its σ averaged over the window stands for the window's σ.
  const double cal_sigma = v[W::kCalSigma];
  // The horizontal biases are constant: their leak through the window is b·(window's mean up − the
  // tie's), so the oscillating attitude averages out (it did not when |u_h| itself was averaged).
  const double leak_sigma = tilt_leak_sigma_mps2(cfg_, v[W::kUpX], v[W::kUpY], v[W::kUpH2]);
  const double model_sigma = v[W::kModelSigma];  // RISG's attitude-filter shortfall (0 in SISG)
  // The mount angles' error is constant, and so is the navigation's pitch/roll bias, which tilts the up
  // direction the same way: through the window it is δ·(window's mean of u × a), σ_δ of the two together.
  const double mount_sigma = rad_from_deg(std::hypot(cfg_.mount_sigma_deg, cfg_.attitude_bias_deg)) *
                             std::hypot(v[W::kMountX], v[W::kMountY]);
  // The navigation's attitude noise reaching g while the vehicle turns (EpochTerms::attitude_noise_var_mps2sq):
  // white per fix, so through the taps as the sensor noise is.
  const double attitude_sigma = std::sqrt(std::max(0.0, v[W::kAttNoiseVar]) * h2);
  p.sigma_mps2 = std::sqrt(sensor_sigma * sensor_sigma + eot_sigma * eot_sigma + depth_sigma * depth_sigma +
                           cal_sigma * cal_sigma + leak_sigma * leak_sigma + model_sigma * model_sigma +
                           mount_sigma * mount_sigma + attitude_sigma * attitude_sigma);
  p.half_wavelength_m = p.speed_mps * cfg_.filter_length_s / 2.0;
  p.flags = w.flags;
  p.up_x = v[W::kUpX];
  p.up_y = v[W::kUpY];
  if (p.speed_mps < 0.05) p.flags |= kFlagStatic;
  if (std::hypot(leak_sigma, mount_sigma) > cfg_.tilt_leak_flag_mps2) p.flags |= kFlagTiltLeak;
  if (cal_sigma > cfg_.calibration_flag_mps2) p.flags |= kFlagCalibrationUncertain;
  ++outputs_;
  if (p.flags != 0 && p.flags != kFlagStatic) ++flagged_;
  return p;
}

}  // namespace auvgrav::engine
