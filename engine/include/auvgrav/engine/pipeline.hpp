#pragma once
/// @file pipeline.hpp
/// The streaming engine: triax + navigation samples in (any interleaving, each stream in time order),
/// gravity track points out. The same object serves onboard (causal filter, live DDS) and
/// reprocessing (zero-phase filter, files): only EngineConfig::filter_mode differs.
///
/// Per triax epoch (physics.md §2–§4):
///   1. Validation: bad samples are rejected and counted by reason, never repaired (RunCounters).
///   2. Navigation at the epoch: nav stamps are moved to the triax clock (t − nav_time_offset_s); at the
///      nav rate the engine forms v̇ (central differences of DVL velocity), v̇_U = −d̈ (pressure depth),
///      the lever-arm acceleration d²/dt²(C_b^n l), and the Coriolis + transport term (2ω_ie + ω_en) × v.
///   3. The sensor's 5-stage IIR is applied to every nav-derived quantity before it meets the sensor
///      output — including, in SISG, the attitude: with M(t) = R_mountᵀ C_b^n(t)ᵀ the electronics output
///      f̃_s = IIR[M (a + g ẑ)] = IIR[M a] + g · IIR[M ẑ], so with u = IIR[M ẑ]:
///        g_obs = u·(f̃_s − IIR[M a_kin]) / (u·u),   eotvos = −u·IIR[M a_cor] / (u·u).
///      (Rotating the already-filtered f̃_s with the current attitude instead costs g(1 − cos Δθ) with
///      Δθ the attitude change within the filter's memory: ~100 mGal for ±1° pitch at 0.05 Hz.)
///      RISG: g_obs = √(V² − ã_E² − ã_N²) − ã_kin,U with ã = IIR[a], eotvos = −ã_cor,U (no attitude).
///   4. Normal gravity at the sea surface, free-water (below) / free-air (above) reduction of the sensor
///      depth, Longman tide correction, drift and thermal model of the calibration.
///   5. The multi-channel output low-pass (lowpass.hpp) filters every term identically; the anomaly is
///      formed from the filtered terms (TrackPoint).
/// Time: the sensor output lags the gravity it measures by the IIR's delay D = 5/(2π f_c) (4.97 s at
/// 0.16 Hz) for slowly varying signals; the engine stamps each epoch D earlier (EpochTerms::t_ns), and
/// feeds the output filter with D rounded to whole triax sample intervals (≤ dt/2 off: at 1 Hz, 0.026 s,
/// i.e. 4 cm of track), so that its windows fall on the sensor's own time grid and an evaluation can
/// filter the truth on exactly the same windows.

#include "auvgrav/drift/calibration.hpp"
#include "auvgrav/engine/config.hpp"
#include "auvgrav/engine/output_stage.hpp"
#include "auvgrav/engine/track.hpp"
#include "auvgrav/models/samples.hpp"

#include <array>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace auvgrav::engine {

enum class Reject : int {
  kTriaxNonFinite = 0,
  kTriaxOutOfRange,
  kTriaxClipped,
  kTriaxTimeBackwards,
  kTriaxDuplicate,
  kTriaxNoNavigation,  ///< no navigation covers the epoch (before the first fix, or in a nav gap)
  kNavNonFinite,
  kNavOutOfRange,
  kNavTimeBackwards,
  kNavDuplicate,
  kTriaxOutlier,  ///< motion-corrected gravity far off its neighbours' (EngineConfig::outlier_sigma)
  kCount
};
const char* to_string(Reject r);

struct RunCounters {
  std::int64_t triax_in = 0, triax_used = 0, nav_in = 0, nav_used = 0;
  std::array<std::int64_t, static_cast<int>(Reject::kCount)> rejected{};
  std::int64_t triax_gaps = 0, nav_gaps = 0;
  std::int64_t outputs = 0, outputs_flagged = 0;
  std::int64_t count(Reject r) const { return rejected[static_cast<int>(r)]; }
};

/// The unfiltered terms at one triax epoch (what goes into the output filter); exposed for ties,
/// static-period and bench calibration, and tests.
struct EpochTerms {
  std::int64_t t_ns = 0;         ///< the time the terms describe: sensor time − the IIR delay 5/(2π f_c)
  std::int64_t t_sensor_ns = 0;  ///< the triax sample's own stamp
  double lat_deg = 0, lon_deg = 0, depth_m = 0, heading_deg = 0, speed_mps = 0;
  double g_obs_mps2 = 0, kinematic_mps2 = 0, eotvos_mps2 = 0, gamma_surface_mps2 = 0, free_water_mps2 = 0,
         tide_mps2 = 0, drift_mps2 = 0, thermal_mps2 = 0;
  double temp_degC = 0, dtemp_dt_Kps = 0;
  /// 1σ of the horizontal-axis biases' projection into g_obs at this tilt (EngineConfig::horizontal_bias_mps2),
  /// relative to the tilt reference when there is one (EngineConfig::tilt_reference_set).
  double tilt_leak_sigma_mps2 = 0;
  /// The horizontal components of the measured up direction in the sensor frame (as the leak uses them:
  /// u_x/|u|², u_y/|u|² in SISG, f_x/V, f_y/V in RISG). A horizontal bias b leaks in as b·(up_x, up_y).
  double up_x = 0, up_y = 0;
  /// SISG: (u × a)_x, (u × a)_y / |u|², m/s², a the non-gravitational specific force the navigation
  /// predicts (kinematic + Coriolis): a mount error δ (rad, about the sensor's X, Y) moves gravity by
  /// δ_x·mount_x + δ_y·mount_y to first order (EngineConfig::mount_sigma_deg). 0 in RISG.
  double mount_x = 0, mount_y = 0;
  /// RISG only: g·(1 − |IIR[M ẑ]|), the shortening of V by attitude motion within the sensor IIR's
  /// memory, which RISG does not correct (it enters sigma); 0 in SISG.
  double model_sigma_mps2 = 0;
  /// The navigation noise the sigma uses at this epoch (NoiseEstimates, as of the bracketing nav node).
  double depth_noise_m = 0, velocity_noise_mps = 0;
  /// The depth noise's variance as the grid's second differences see it (m²): depth_noise_m² on an
  /// intact grid, more where missing fixes were interpolated (the fixes' weights are shared).
  double depth_noise_var_m2 = 0;
  /// The navigation's pitch/roll noise σ_δ (rad, NoiseEstimates) reaching g while the vehicle turns, as a
  /// variance per navigation fix (m²/s⁴): g²·σ_δ²·(5τ²)²·|ū × d²ū/dt²|², τ the sensor IIR's section
  /// constant, ū the IIR's up vector. An attitude error δ at one fix moves the up vector the sensor IIR
  /// sees by δ × u over its memory, while the vehicle turns on; its projection on the gravity the sensor
  /// measured is g·δ·(u × Σ w ū) ≈ g·δ·5τ²(u × ü) (the IIR's weights w, centred: their own variance 5τ²
  /// twice, halved). The output stage weighs it by the taps over the fixes (pipeline.cpp, to_lowpass).
  /// SISG only (0 in RISG, which does not project on the navigation's up vector).
  double attitude_noise_var_mps2sq = 0;
  std::uint32_t flags = 0;
  /// On an epoch, kFlagFilterEdge means the engine's model of the sensor's IIR is still warming up after
  /// the navigation started or restarted (src/iir_model.hpp, kIirWarmupTau): the motion correction is not
  /// yet the sensor's (by up to a tenth of g at a surface dock). Not calibration data.
  bool iir_model_warming_up() const { return (flags & kFlagFilterEdge) != 0; }
  /// Gravity at the sensor after motion, Eötvös and tide, before the sensor-error model:
  /// the quantity a tie compares with its station value.
  double gravity_at_sensor_mps2() const { return g_obs_mps2 + eotvos_mps2 + tide_mps2; }
};

/// The navigation's white noise as the data show it (pipeline.cpp, NoiseEstimator): from each three
/// successive fixes, the middle one's deviation from the line through its neighbours (uneven steps
/// allowed), normalised to the noise of one fix; 1.4826·median per block of 256 triples, blocks combined
/// geometrically (the most recent ~64 weigh most). The same from the fourth differences of five fixes on
/// a near-uniform step, which a slowly sampled motion's curvature does not reach; the smaller of the two
/// is used. Until the first block is complete, the configured value.
struct NoiseEstimates {
  double depth_noise_m = 0;          ///< in use (estimated, or configured until estimated)
  double velocity_noise_mps = 0;     ///< DVL horizontal velocity, per axis
  double attitude_noise_rad = 0;     ///< pitch and roll, per angle
  bool depth_estimated = false, velocity_estimated = false, attitude_estimated = false;
  /// Output σ per metre of depth noise: the gain of second difference → sensor IIR → triax epochs →
  /// output filter, computed from the configured chain (0 until the filter is built).
  double depth_noise_gain_mps2_per_m = 0;
  std::int64_t nav_grid_step_ns = 0;  ///< the uniform grid the fixes are put on (0: not yet known)
  std::int64_t nav_irregular_steps = 0;  ///< fix intervals more than 25 % off the grid step
};

class Pipeline {
 public:
  using TrackSink = std::function<void(const TrackPoint&)>;
  using EpochTap = std::function<void(const EpochTerms&)>;
  using WindowTap = std::function<void(const FilteredWindow&)>;

  /// @throws std::invalid_argument (from EngineConfig::validate) naming a bad field.
  Pipeline(const EngineConfig& config, const drift::CalibrationModel& calibration, TrackSink sink,
           EpochTap tap = {});
  ~Pipeline();
  Pipeline(const Pipeline&) = delete;
  Pipeline& operator=(const Pipeline&) = delete;

  /// Light pass: only the triax epochs whose sensor stamp falls inside one of these closed windows
  /// [first, second] (ns, triax clock) are processed (tapped, filtered). Every triax sample is still
  /// validated and counted and its temperature kept (dT/dt); every fix is validated and counted, but
  /// only the fixes from max(600 s, 120 τ) + velocity_smoothing_s before a window (τ the sensor IIR's
  /// stage constant) to 120 s + velocity_smoothing_s after it are processed, each such stretch as a
  /// segment of its own. The sensor-IIR model's memory of the fixes skipped is below 1e-40 of them, so
  /// the epochs inside the windows are those of a full run to rounding (the running sums of the velocity
  /// smoothing start afresh: tests/roundtrip/light_pass_test.cpp bounds the difference), provided each
  /// window starts at least 300 s before the first epoch wanted (the outlier test's reference,
  /// EngineConfig::outlier_sigma, is the 5 minutes before an epoch; the dT/dt history the 60 s before
  /// it). Call before the first sample.
  /// Empty (the default): every epoch.
  void restrict_to_windows(std::vector<std::pair<std::int64_t, std::int64_t>> sensor_windows);

  void push_nav(const NavSample& s);
  void push_triax(const TriaxSample& s);
  /// Processes everything still buffered and flushes the output filter (edge outputs flagged).
  void finish();

  const RunCounters& counters() const;
  NoiseEstimates noise_estimates() const;
  /// Replaces the calibration applied to the epochs processed from now on (those already in the output
  /// filter keep theirs); `epoch_flags` are OR-ed into every epoch's flags until the next call (e.g.
  /// kFlagCalibrationProvisional). May be called from the EpochTap: it then applies from the next epoch.
  void set_calibration(const drift::CalibrationModel& calibration, std::uint32_t epoch_flags = 0);
  /// Sets the tilt at which b0 was tied (EngineConfig::tilt_reference_up), e.g. when an onboard tie
  /// closes: the horizontal-bias leak σ of the outputs emitted from now on is relative to it.
  void set_tilt_reference(double up_x, double up_y);
  /// Every output window, just before the output stage makes its TrackPoint (output_stage.hpp): keep
  /// them to emit the run's outputs again under other output-stage settings (output_stage()).
  void set_window_tap(WindowTap tap);
  /// An output stage with this run's constants and `config` (the run's, with other output-stage
  /// settings): OutputStage::emit of the tapped windows gives, bit for bit, the TrackPoints a run with
  /// `config` would emit. @throws std::logic_error before the output filter is built (two triax samples).
  OutputStage output_stage(const EngineConfig& config) const;
  /// Output filter: taps, delay (s; 0 in zero-phase mode), and half-wavelength at 1 m/s.
  double filter_delay_s() const;
  double filter_length_s() const;
  int filter_taps() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace auvgrav::engine
