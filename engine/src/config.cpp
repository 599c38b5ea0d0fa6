#include "auvgrav/engine/config.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace auvgrav::engine {
namespace {

void require(bool ok, const std::string& field, const std::string& rule, double value) {
  if (!ok) throw std::invalid_argument(field + " = " + std::to_string(value) + ": " + rule);
}
void finite(double v, const std::string& field) { require(std::isfinite(v), field, "must be finite", v); }

}  // namespace

void EngineConfig::validate() const {
  for (double v : {mount_pitch_deg, mount_roll_deg, mount_yaw_deg}) finite(v, "mount_*_deg");
  for (int i = 0; i < 3; ++i) finite(lever_arm_m[i], "lever_arm_m");
  if (sensor_correction) {
    for (double v : sensor_alignment) finite(v, "sensor_alignment");
    for (int i = 0; i < 3; ++i) finite(sensor_bias_mps2[i], "sensor_bias_mps2");
    for (int i = 0; i < 3; ++i) finite(sensor_thermal_mps2_per_K[i], "sensor_thermal_mps2_per_K");
    finite(sensor_t_ref_degC, "sensor_t_ref_degC");
  }
  require(std::isfinite(iir_corner_hz) && iir_corner_hz >= 0, "iir_corner_hz", "must be >= 0 (0 = not modelled)",
          iir_corner_hz);
  require(std::isfinite(full_scale_g) && full_scale_g > 0.5 && full_scale_g <= 10, "full_scale_g", "must be in (0.5, 10]",
          full_scale_g);
  require(std::isfinite(outlier_sigma) && (outlier_sigma == 0 || (outlier_sigma >= 3 && outlier_sigma <= 1e6)),
          "outlier_sigma", "must be 0 (off) or in [3, 1e6]", outlier_sigma);
  // Times are int64 ns (±9.2e9 s): the upper bounds keep every seconds → ns conversion, and its sum with a
  // time stamp of this era, inside that range (config.hpp).
  finite(nav_time_offset_s, "nav_time_offset_s");
  require(std::abs(nav_time_offset_s) <= kMaxClockOffset_s, "nav_time_offset_s",
          "must be in [-1e9, 1e9] s (a clock offset; 1e9 s is 32 years)", nav_time_offset_s);
  require(std::isfinite(max_time_offset_s) && max_time_offset_s > 0, "max_time_offset_s", "must be > 0", max_time_offset_s);
  require(max_time_offset_s <= kMaxOffsetSearch_s, "max_time_offset_s", "must be in (0, 86400] s", max_time_offset_s);
  require(std::isfinite(max_nav_gap_s) && max_nav_gap_s > 0, "max_nav_gap_s", "must be > 0", max_nav_gap_s);
  require(max_nav_gap_s <= kMaxDuration_s, "max_nav_gap_s", "must be in (0, 1e8] s", max_nav_gap_s);
  require(std::isfinite(velocity_smoothing_s) && velocity_smoothing_s >= 0 && velocity_smoothing_s <= 600,
          "velocity_smoothing_s", "must be in [0, 600]", velocity_smoothing_s);
  require(std::isfinite(max_triax_gap_s) && max_triax_gap_s > 0, "max_triax_gap_s", "must be > 0", max_triax_gap_s);
  require(max_triax_gap_s <= kMaxDuration_s, "max_triax_gap_s", "must be in (0, 1e8] s", max_triax_gap_s);
  require(std::isfinite(water_density_kgm3) && water_density_kgm3 >= 900 && water_density_kgm3 <= 1100,
          "water_density_kgm3", "must be in [900, 1100]", water_density_kgm3);
  require(std::isfinite(geoid_height_m) && std::abs(geoid_height_m) <= 200, "geoid_height_m", "must be in [-200, 200]",
          geoid_height_m);
  require(std::isfinite(filter_length_s) && filter_length_s > 0, "filter_length_s", "must be > 0", filter_length_s);
  require(filter_length_s <= kMaxFilterLength_s, "filter_length_s", "must be in (0, 1e6] s", filter_length_s);
  require(std::isfinite(output_interval_s) && output_interval_s > 0, "output_interval_s", "must be > 0",
          output_interval_s);
  require(output_interval_s <= kMaxFilterLength_s, "output_interval_s", "must be in (0, 1e6] s", output_interval_s);
  require(std::isfinite(sensor_white_mps2_per_rthz) && sensor_white_mps2_per_rthz >= 0, "sensor_white_mps2_per_rthz",
          "must be >= 0", sensor_white_mps2_per_rthz);
  require(std::isfinite(velocity_noise_mps) && velocity_noise_mps >= 0, "velocity_noise_mps", "must be >= 0",
          velocity_noise_mps);
  require(std::isfinite(depth_noise_m) && depth_noise_m >= 0, "depth_noise_m", "must be >= 0", depth_noise_m);
  require(std::isfinite(horizontal_bias_mps2) && horizontal_bias_mps2 >= 0, "horizontal_bias_mps2", "must be >= 0",
          horizontal_bias_mps2);
  require(std::isfinite(scale_sigma) && scale_sigma >= 0 && scale_sigma < 1e-2, "scale_sigma", "must be in [0, 1e-2)",
          scale_sigma);
  require(std::isfinite(tilt_leak_flag_mps2) && tilt_leak_flag_mps2 > 0, "tilt_leak_flag_mps2", "must be > 0",
          tilt_leak_flag_mps2);
  require(std::isfinite(calibration_flag_mps2) && calibration_flag_mps2 > 0, "calibration_flag_mps2", "must be > 0",
          calibration_flag_mps2);
  require(std::isfinite(attitude_noise_deg) && attitude_noise_deg >= 0 && attitude_noise_deg < 10, "attitude_noise_deg",
          "must be in [0, 10)", attitude_noise_deg);
  require(std::isfinite(attitude_bias_deg) && attitude_bias_deg >= 0 && attitude_bias_deg <= 10, "attitude_bias_deg",
          "must be in [0, 10]", attitude_bias_deg);
}

std::string to_string(MotionMode m) { return m == MotionMode::kSisg ? "sisg" : "risg"; }
std::string to_string(FilterMode m) { return m == FilterMode::kZeroPhase ? "zero_phase" : "causal"; }
std::string to_string(FilterKind k) { return k == FilterKind::kBlackman ? "blackman" : "boxcar"; }

}  // namespace auvgrav::engine
