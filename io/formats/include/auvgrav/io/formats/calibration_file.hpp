#pragma once
/// @file calibration_file.hpp
/// The calibration file: a drift::CalibrationModel as JSON (nlohmann-json). mGal at this edge, SI
/// inside (conversion through kMgalPerMps2). Written by `auvgrav fit`, read by `auvgrav process`
/// and as FitOptions::thermal_prior.
///
///   {
///     "format": "auvgrav.calibration", "version": 1,
///     "model": "g_meas - g_true = b0 + b1*(t - t0)[day] + c*(T - T_ref) + d*dT/dt + a*(1 - exp(-(t - t0)/tau))",
///     "units": {"b0_mgal": "mGal", "b1_mgal_per_day": "mGal/day", "c_mgal_per_K": "mGal/K",
///               "d_mgal_per_Kps": "mGal/(K/s)", "a_mgal": "mGal", "tau_day": "day", "t0": "ISO 8601 UTC",
///               "t_ref_degC": "degC", "covariance_mgal2": "...", "residual_rms_mgal": "mGal"},
///     "t0": "2024-03-01T00:00:00.000000000Z",
///     "t_ref_degC": 20.1,
///     "parameters": {"b0_mgal": {"value": 2.0, "sigma": 0.01, "estimated": true}, "b1_mgal_per_day": {...},
///                    "c_mgal_per_K": {...}, "d_mgal_per_Kps": {...}, "a_mgal": {...}, "tau_day": {...}},
///     "covariance_parameters": ["b0_mgal", "b1_mgal_per_day", "c_mgal_per_K"],   (the estimated ones)
///     "covariance_mgal2": [[...], [...], [...]],   entry (i, j) in unit(i)·unit(j) of covariance_parameters
///     "residual_rms_mgal": 0.1, "n_observations": 4320, "n_downweighted": 3,
///     "data_used": "...", "warnings": ["c not observable: ..."]
///   }
///
/// A parameter that is not estimated has sigma 0 and its value is the one it was fixed at. Numbers
/// are written with round-trip precision. Reading is strict: every key above is required, no other key
/// is accepted, `units` must state exactly these units, `covariance_parameters` must list the estimated
/// parameters in this order, the covariance must be symmetric with √diagonal = sigma (relative 1e-6).
///
/// Physical bounds on the values (a value beyond is a unit slip or a corrupted file, not a sensor; the
/// simulated triax has biases of tens of mGal and drifts below 1 mGal/day): |b0| <= 1000 mGal,
/// |b1| <= 100 mGal/day, |c| <= 100 mGal/K, |d| <= 1e6 mGal/(K/s) (1000 mGal at 1 mK/s), |a| <= 1000 mGal,
/// 0 < tau <= 1000 day, t_ref_degC in [-10, 60] (the engine's triax temperature range). A number that
/// JSON cannot hold as a double (1e999) is refused naming the key being read.

#include "auvgrav/drift/calibration.hpp"

#include <istream>
#include <ostream>
#include <stdexcept>
#include <string>

namespace auvgrav::io {

/// A calibration file that cannot be accepted. what() is "FILE: FIELD: message" (FIELD a key path such
/// as "parameters.c_mgal_per_K.sigma", or empty for file-level errors: "FILE: message").
class CalibrationFileError : public std::runtime_error {
 public:
  CalibrationFileError(std::string file, std::string field, std::string message);
  const std::string& file() const { return file_; }
  const std::string& field() const { return field_; }
  const std::string& message() const { return message_; }

 private:
  std::string file_, field_, message_;
};

/// Writes the model as JSON (indented, one trailing newline).
void write_calibration(const drift::CalibrationModel& model, std::ostream& out);
/// Writes to a file. @throws std::runtime_error naming the path if it cannot be written.
void write_calibration(const drift::CalibrationModel& model, const std::string& path);

/// Reads a calibration file. @throws CalibrationFileError naming the path and the field.
drift::CalibrationModel read_calibration(const std::string& path);
/// Reads from a stream; `name` is used in messages in place of the path.
drift::CalibrationModel read_calibration(std::istream& in, const std::string& name);

}  // namespace auvgrav::io
