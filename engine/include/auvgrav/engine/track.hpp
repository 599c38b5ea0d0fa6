#pragma once
/// @file track.hpp
/// One point of the output gravity track, every term separate (physics.md §4). SI inside (m/s²);
/// writers convert to mGal at the edge. Sign convention (conventions.hpp): every correction is the
/// amount *added*:  anomaly = g_obs + eotvos + free_water − gamma_surface + tide_correction − drift − thermal
/// where g_obs is the motion-corrected gravity observed by the sensor before the sensor-error
/// corrections (kinematic already removed; `kinematic` reports what was removed).

#include <cstdint>

namespace auvgrav::engine {

/// Bits of TrackPoint::flags.
enum TrackFlag : std::uint32_t {
  kFlagNavGap = 1u << 0,        ///< navigation missing/interpolated over a gap longer than allowed
  kFlagClipped = 1u << 1,       ///< a triax sample in the window was clipped
  /// within one filter length of a data edge or gap (filter not fully supported), or the window holds an
  /// epoch of the sensor-IIR model's warm-up after a navigation (re)start (kIirWarmupTau, iir_model.hpp)
  kFlagFilterEdge = 1u << 2,
  kFlagTurn = 1u << 3,          ///< vehicle turning (|heading rate| above threshold)
  kFlagStatic = 1u << 4,        ///< vehicle static (tie or bench)
  kFlagRejectedInput = 1u << 5, ///< some input samples in the window were rejected
  kFlagNoCalibration = 1u << 6, ///< no drift/thermal calibration applied
  kFlagTiltLeak = 1u << 7,      ///< the attitude leaks: the horizontal biases' σ (tilt) with the mount angles' (accelerations) exceeds tilt_leak_flag_mps2
  /// Calibration provisional: an epoch in the window was corrected with a calibration still to be confirmed
  /// (onboard, the bench calibration extrapolated to the mission before the first tie; io/live_tie.hpp).
  kFlagCalibrationProvisional = 1u << 8,
  /// Calibration uncertain: the calibration's own 1σ at this output (the drift/thermal model's covariance,
  /// e.g. b1 known only from its prior, or no tie at all) exceeds calibration_flag_mps2. The value and its
  /// sigma are still stated; the level is not supported by the data well enough for the mGal goal.
  kFlagCalibrationUncertain = 1u << 9,
};

struct TrackPoint {
  std::int64_t t_ns = 0;
  double lat_deg = 0, lon_deg = 0, depth_m = 0;
  int line_id = -1;
  double heading_deg = 0, speed_mps = 0;
  // Terms, m/s² (filtered with the same low-pass as g_obs).
  double g_obs_mps2 = 0;            ///< observed gravity after motion removal (SISG or RISG)
  double kinematic_mps2 = 0;        ///< kinematic acceleration removed (vertical + horizontal terms)
  double eotvos_mps2 = 0;           ///< Eötvös correction (added)
  double gamma_surface_mps2 = 0;    ///< normal gravity at the sea surface (subtracted)
  double free_water_mps2 = 0;       ///< free-water correction (added; negative at depth)
  double tide_mps2 = 0;             ///< tide correction (added; = −tide effect)
  double drift_mps2 = 0;            ///< drift model value (subtracted)
  double thermal_mps2 = 0;          ///< thermal model value (subtracted)
  double anomaly_mps2 = 0;          ///< free-water anomaly at the sensor depth
  double sigma_mps2 = 0;            ///< 1σ of the anomaly (propagated noise + calibration covariance)
  double half_wavelength_m = 0;     ///< resolution: speed × filter length / 2
  std::uint32_t flags = 0;
  /// The output window's mean up direction in the sensor frame (EpochTerms::up_x, up_y through the output
  /// filter): a horizontal bias b reaches g_obs as b·(up − u_ref). Not written to the track files.
  double up_x = 0, up_y = 0;
};

}  // namespace auvgrav::engine
