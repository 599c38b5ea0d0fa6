#pragma once
/// @file evaluation.hpp
/// Accuracy of a processed track against the simulator's truth (`auvgrav evaluate`, `scenario run`).
///
/// The truth anomaly (truth.csv, at every triax epoch) is filtered with the *same* output low-pass the
/// track was made with (kind, length, mode, output interval: from the track's summary.json), on the same
/// sample grid — the engine feeds its filter on the sensor's own time grid (engine/pipeline.hpp, "Time") —
/// so the two series are compared output by output at identical time stamps. Track points flagged as
/// filter edges or navigation gaps are left out of the statistics (and counted).
///
/// Of the compared points, mean / RMS / std / max |e| and the heading and speed fits use all; the drift
/// fit (mGal/day ± σ, with σ for AR(1)-correlated residuals: engine/error_stats.hpp) and the coverage of
/// the track's own `sigma_mgal` (fractions of |e| within 1σ and 2σ, RMS(e/σ)) use only the *unflagged*
/// ones: no flag set other than kFlagStatic (kDriftFitExcludedFlags: tilt leak, turn, clipped, rejected
/// input, no calibration — and nav gap / filter edge, which are not compared at all). A flagged output
/// is one the engine itself says not to trust; fitting a drift through it reports the flag, not the drift.

#include "auvgrav/engine/config.hpp"
#include "auvgrav/engine/error_stats.hpp"
#include "auvgrav/engine/track.hpp"

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace auvgrav::io {

/// Track flags that leave a compared point out of the drift fit and the coverage: all but kFlagStatic.
inline constexpr std::uint32_t kDriftFitExcludedFlags = ~static_cast<std::uint32_t>(engine::kFlagStatic);

struct TrackFilterSpec {
  engine::FilterKind kind = engine::FilterKind::kBlackman;
  double length_s = 300;
  engine::FilterMode mode = engine::FilterMode::kZeroPhase;
  double output_interval_s = 10;
};

/// Reads the filter of a track from its summary.json. @throws std::runtime_error naming the file/field.
TrackFilterSpec read_filter_spec(const std::string& summary_json_path);

struct EvaluationResult {
  /// Errors in mGal (track anomaly − filtered truth anomaly); the drift (stats.drift_per_day …, n_drift)
  /// and coverage (stats.within_1sigma_fraction …, n_coverage) over the unflagged points only.
  engine::ErrorStats stats;
  std::uint64_t matched = 0;       ///< track points compared
  std::uint64_t skipped_flagged = 0;
  std::uint64_t unmatched = 0;     ///< track points without a truth output at the same stamp
  double truth_rms_mgal = 0;       ///< RMS of the filtered truth anomaly itself (signal size)
  /// Of the compared points (they are in `stats`): those flagged kFlagTiltLeak, and the RMS / max |error|
  /// of the others (the track a user keeps after dropping the flagged outputs).
  std::uint64_t tilt_leak_points = 0;
  double rms_error_without_tilt_leak_mgal = 0, max_abs_error_without_tilt_leak_mgal = 0;
};

/// Compares track (anomaly.csv) with truth (truth.csv) under the filter spec. Streaming in both files.
/// @param skip_first_s ignore errors in the first seconds of the mission (e.g. the filter's start-up)
/// @throws std::runtime_error naming file and line for unreadable input.
/// @param errors_csv when not empty, every compared point is written there (time, track_mgal,
///        truth_mgal, error_mgal, heading_deg, speed_mps, flags) for plots and QC.
EvaluationResult evaluate_track(const std::string& truth_csv, const std::string& track_csv,
                                const TrackFilterSpec& filter, double skip_first_s = 0.0,
                                const std::string& errors_csv = {});

/// One line of an error budget: a run with one error source switched off (same seed, same processing).
struct BudgetLine {
  std::string source;             ///< name given (e.g. "noise", "sensor.drift_enabled")
  std::string track;              ///< its anomaly.csv
  std::uint64_t compared = 0;     ///< points in both tracks (unflagged, after skip_first_s)
  double diff_rms_mgal = 0;       ///< RMS of (all − without) over those points: this source's share
  double diff_mean_mgal = 0;      ///< mean of (all − without)
  double rms_without_mgal = 0;    ///< RMS error of the run without it against the truth
};

/// `auvgrav evaluate --without NAME=TRACK …`: the error of the all-sources track, and per source the
/// track difference and the error without it. rss_mgal = √Σ diff_rms²: for independent sources it is
/// close to the total RMS error (rss_ratio = rss / total RMS); correlated sources make it differ.
struct ErrorBudget {
  EvaluationResult total;
  std::vector<BudgetLine> lines;
  double rss_mgal = 0;
  double rss_ratio = 0;
};

/// @param without (name, anomaly.csv) per source, in the order to report. The tracks are merge-joined on
///        their time stamps; points flagged (filter edge, nav gap) in either are left out.
/// @throws std::runtime_error for unreadable input, or when a track shares no point with the total's.
ErrorBudget error_budget(const std::string& truth_csv, const std::string& all_track_csv,
                         const std::vector<std::pair<std::string, std::string>>& without, const TrackFilterSpec& filter,
                         double skip_first_s = 0.0);

}  // namespace auvgrav::io
