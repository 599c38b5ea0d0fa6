#pragma once
/// @file tumble_file.hpp
/// The tumble calibration file (`auvgrav calibrate tumble --out F`, read by process/live/replay's
/// `--tumble F`): JSON, SI inside, with the full 15 × 15 covariance (tumble/tumble_fit.hpp):
///   {"format": "auvgrav-tumble-calibration", "version": 1, "t0": ISO 8601, "t_ref_degC": …,
///    "site": {lat_deg, lon_deg, height_m, g_reference_mps2, g_source},
///    "bias_mps2": [x, y, z], "scale": [..], "alpha": [yx, zx, zy], "thermal_mps2_per_K": [..],
///    "drift_mps2_per_day": [..], "parameter_order": [15 names], "covariance_si": [[15] × 15],
///    "source": {name: text}, "alignment_matrix": [[3] × 3] (A = K⁻¹, informational),
///    "residual_rms_mps2", "chi2_per_dof", "n_positions", "n_directions", "n_downweighted",
///    "warnings": [...], "positions": [{t_start, t_end, t_mean, mean_mps2, sigma_mps2, temp_degC, residual_mgal}]}
/// The reader refuses a wrong format or version, a missing or non-finite field, implausible values
/// (|bias| > 0.1 m/s² = 10 000 mGal, |scale| > 1e-2, |alpha| > 0.05, |thermal| > 1e-3 m/s²/K,
/// |drift| > 1e-2 m/s²/day) and a covariance that is not symmetric with a non-negative diagonal, naming
/// the file and the field.

#include "auvgrav/tumble/tumble_fit.hpp"

#include <iosfwd>
#include <string>

namespace auvgrav::io {

void write_tumble_calibration(const tumble::TumbleCalibration& cal, std::ostream& out);
/// Written as PATH.partial and renamed when complete. @throws std::runtime_error on I/O failure.
void write_tumble_calibration(const tumble::TumbleCalibration& cal, const std::string& path);
/// @throws std::invalid_argument "PATH: field: why" for bad content; std::runtime_error if unreadable.
tumble::TumbleCalibration read_tumble_calibration(const std::string& path);

}  // namespace auvgrav::io

namespace auvgrav::engine {
struct EngineConfig;
}

namespace auvgrav::io {

/// Puts a tumble calibration into the engine's sensor-correction step (EngineConfig::sensor_correction:
/// A, b at T_ref, c, T_ref) and sets horizontal_bias_mps2 to the residual X/Y bias σ:
///   σ_h = √(max_{X,Y; T = T_ref ± 15 K} σ_b(t0, T)² + change²)
/// (σ_b from the tumble's covariance; `change_mps2` = the assumed 1σ change of the X/Y biases between the
/// tumble and the mission: drift since, power cycles, transport — not measured by the tumble).
void apply_tumble_calibration(engine::EngineConfig& config, const tumble::TumbleCalibration& cal, double change_mps2);

/// Default `change_mps2` of the CLI's --tumble-change-mgal: 1 mGal (an assumption, like live's b0 change).
inline constexpr double kDefaultTumbleChangeMps2 = 1e-5;

}  // namespace auvgrav::io
