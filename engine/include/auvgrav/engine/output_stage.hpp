#pragma once
/// @file output_stage.hpp
/// The engine's last step, apart: one window of the output low-pass (every term filtered alike) becomes
/// a TrackPoint: the estimated horizontal biases' leak removed, the anomaly formed from the filtered terms,
/// its sigma and its flags. A run's windows can be kept (Pipeline::set_window_tap) and put through the
/// stage again under other output-stage settings (Pipeline::output_stage): bit for bit what a run with
/// those settings emits, without running the engine again. `process` uses it for the in-mission
/// horizontal-bias estimate (drift/horizontal_bias.hpp), which needs a run's outputs before it can set
/// the correction those outputs get.

#include "auvgrav/engine/config.hpp"
#include "auvgrav/engine/track.hpp"

#include <cstdint>

namespace auvgrav::engine {

/// One output window of the low-pass, before the output stage. Plain data (fixed size, no pointers):
/// it may be written to and read back from a scratch file by the process that made it.
struct FilteredWindow {
  /// The output filter's channels, in this order (pipeline.cpp fills them per epoch).
  enum Channel : int {
    kGObs, kKin, kEot, kGamma, kFw, kTide, kDrift, kThermal, kLat, kLon, kDepth, kSinH, kCosH, kSpeed, kCalSigma,
    kUpX, kUpY, kModelSigma, kDepthNoiseVar, kVelNoise, kMountX, kMountY,
    kUpH2,  ///< |u_h|² = up_x² + up_y²: its window mean carries the tilt's even (second-order) terms
    kAttNoiseVar,  ///< EpochTerms::attitude_noise_var_mps2sq × (triax rate / nav rate): Σh² of the taps gives its σ²
    kChannels
  };
  std::int64_t t_ns = 0;
  std::uint32_t flags = 0;  ///< the low-pass output's flags (inputs' OR, filter edge, rejected input)
  double weight = 0;        ///< Σ taps over the samples present (1 for a complete window)
  double values[kChannels] = {};
};

/// The constants of a run that the output stage needs besides the configuration: fixed when the output
/// filter is built (the triax interval is known), the same for every window of the run.
struct OutputConstants {
  double sum_h2 = 0;        ///< Σ h² of the output filter's taps
  double fs_triax = 0;      ///< triax rate, Hz
  double depth_gain = 0;    ///< output σ per metre of white depth noise (Pipeline's compute_depth_noise_gain)
};

/// 1σ of the horizontal biases' leak into g at the up direction (ux, uy) (EpochTerms::up_x, up_y):
/// relative to the tilt reference (EngineConfig::tilt_reference_up), the estimate's covariance when there
/// is one (horizontal_bias_set) or σ_h·|u − u_ref|, and the second-order term of the Z bias and the scale
/// factors (EngineConfig::scale_sigma), which is even in the tilt: it takes `uh2`, the mean of |u_h|²
/// over the window (≥ ux² + uy², more when the attitude oscillates); uh2 < 0 stands for ux² + uy² (one epoch).
double tilt_leak_sigma_mps2(const EngineConfig& config, double ux, double uy, double uh2 = -1.0);

class OutputStage {
 public:
  /// `config`: the run's EngineConfig; only its output-stage fields may differ from the run's (the
  /// horizontal biases: horizontal_bias_*, tilt_reference_*, scale_sigma; the flag thresholds; the noise
  /// and mount σ the sigma uses). @throws std::invalid_argument (EngineConfig::validate).
  OutputStage(const EngineConfig& config, const OutputConstants& constants);

  /// The track point of one window. Counts it (outputs(), outputs_flagged()).
  TrackPoint emit(const FilteredWindow& w);

  std::int64_t outputs() const { return outputs_; }
  std::int64_t outputs_flagged() const { return flagged_; }
  const EngineConfig& config() const { return cfg_; }
  EngineConfig& config() { return cfg_; }
  const OutputConstants& constants() const { return k_; }

 private:
  double leak_correction(double ux, double uy) const;

  EngineConfig cfg_;
  OutputConstants k_;
  std::int64_t outputs_ = 0, flagged_ = 0;
};

}  // namespace auvgrav::engine
