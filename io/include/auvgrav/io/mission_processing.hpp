#pragma once
/// @file mission_processing.hpp
/// Post-mission reprocessing end to end, shared by `auvgrav process`, `fit` and `scenario run`:
/// readers → engine::Pipeline → track writers, with the calibration fitted from the tie windows in a
/// first pass when the plan asks for it. Streaming: memory does not grow with mission length.

#include "auvgrav/drift/calibration.hpp"
#include "auvgrav/engine/lowpass.hpp"
#include "auvgrav/engine/pipeline.hpp"
#include "auvgrav/engine/time_offset.hpp"
#include "auvgrav/io/csv_reader.hpp"
#include "auvgrav/io/process_config.hpp"

#include <functional>
#include <memory>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace auvgrav::io {

struct MissionInputs {
  std::vector<std::string> triax;  ///< triax files (CSV or binary, by magic), in time order
  std::vector<std::string> nav;    ///< navigation files
  std::string ties;                ///< ties.csv (may be empty)
  ColumnMap triax_map, nav_map;
  /// A live recording folder (or .db3, recording.hpp): when set, triax and nav come from it
  /// (recording_sources.hpp) and `triax`/`nav` must be empty.
  std::string record;
};

/// The sources of a mission: the recording's when `record` is set, else open_triax/open_nav (binary.hpp)
/// over the files. Defined in recording_sources.cpp.
std::unique_ptr<TriaxSource> open_mission_triax(const MissionInputs& inputs);
std::unique_ptr<NavSource> open_mission_nav(const MissionInputs& inputs);

/// Progress of a pass: data time reached and triax samples read so far.
using PassProgress = std::function<void(std::int64_t data_t_ns, std::uint64_t triax_samples)>;

/// Feeds both sources into the pipeline in time order (navigation merged on its triax-clock time,
/// stamp − nav_time_offset_s) and calls finish().
void feed_pipeline(engine::Pipeline& pipeline, TriaxSource& triax, NavSource& nav, double nav_time_offset_s,
                   const PassProgress& progress = {});

/// Calibration observations from the tie windows: per tie, the epochs in [t_start + margin,
/// t_end − margin] are averaged over `average_s` bins; each bin gives error = mean(g at the sensor) −
/// tie g, at the bin's mean time and temperature. σ per bin: the bins' own scatter (1.4826·MAD of
/// successive differences / √2, which slow drift and temperature do not inflate), and at least the bin's
/// own standard error (std of its epochs / √n: the unfiltered epochs carry the short-period residual of
/// the motion removal) and the configured sensor noise through the bin average (set_noise_floor).
/// The tie value's own uncertainty is common to all bins of a tie; it is not in the bin σ but added to
/// b0's variance after the fit (as σ_tie²/n_ties) by fit_from_ties.
class TieObservationCollector {
 public:
  /// The epochs are first put through the output low-pass of the engine configuration (kind, length):
  /// unfiltered epochs carry the short-period residual of the motion removal (tens of mGal at a dock
  /// where the vehicle bobs), which the track's own filter removes. Only filter windows lying wholly
  /// inside [t_start + margin, t_end − margin] of a tie are used.
  TieObservationCollector(std::vector<GravityTie> ties, const CalibrationPlan& plan,
                          engine::FilterKind filter_kind = engine::FilterKind::kBlackman, double filter_length_s = 300);
  void on_epoch(const engine::EpochTerms& e);
  std::vector<drift::CalibrationObservation> finish();
  /// Least σ per bin (m/s²): the sensor noise through the bin average.
  void set_noise_floor(double sigma_mps2) { noise_floor_mps2_ = sigma_mps2; }
  const std::vector<GravityTie>& ties() const { return ties_; }
  /// Epochs that fell in a tie window, per tie.
  const std::vector<std::int64_t>& epochs_per_tie() const { return n_per_tie_; }

 private:
  void close_bin();
  void on_filtered(std::int64_t t_ns, double g, double temp, double dtemp);
  std::vector<GravityTie> ties_;
  engine::FilterKind kind_;
  double length_s_;
  std::unique_ptr<engine::LowPassFilter> lp_;
  std::int64_t first_t_ = INT64_MIN;
  engine::EpochTerms first_{};
  CalibrationPlan plan_;
  double noise_floor_mps2_ = 0;
  std::vector<std::int64_t> n_per_tie_;
  struct Bin {
    int tie = -1;
    std::int64_t start_ns = 0;
    double sum_err = 0, sum_err2 = 0, sum_t = 0, sum_temp = 0, sum_dtemp = 0;
    std::int64_t n = 0;
  } bin_;
  struct Raw {
    int tie;
    std::int64_t t_ns;
    double err, temp, dtemp, sigma_within;
  };
  std::vector<Raw> bins_;  // one per bin (a few per hour of tie): bounded by the tie time, not the mission
};

struct FitReport {
  drift::CalibrationModel model = drift::CalibrationModel::none();
  std::vector<drift::CalibrationObservation> observations;
  std::vector<GravityTie> ties;
  engine::RunCounters counters;
};

/// The navigation as pass 1 read it, kept for pass 2 (process_mission) so that a CSV is parsed once:
/// every sample the reader returned, in order, in an AUVGRAV1 binary file (binary.hpp: doubles stored
/// bit for bit), and the reader's stats (bad lines, messages) for the run summary.
struct NavCache {
  std::string path;      ///< file to write (the caller removes it)
  bool written = false;  ///< set when pass 1 read the whole stream into `path`
  ReaderStats stats;     ///< the pass-1 reader's stats
};

/// Pass 1: runs the pipeline without the output filter over the inputs, collects the tie-window
/// observations and fits the sensor-error model (FitOptions from the plan; the prior's thermal terms
/// as a Gaussian prior). With nav_cache, the navigation read is also written there (NavCache).
/// @throws std::runtime_error when there are no ties or no tie epochs.
FitReport fit_from_ties(const ProcessConfig& config, const MissionInputs& inputs,
                        const std::optional<drift::CalibrationModel>& prior, const PassProgress& progress = {},
                        NavCache* nav_cache = nullptr);

/// Everything `process` reports (summary.json / summary.txt).
struct ProcessSummary {
  ProcessConfig config;
  MissionInputs inputs;
  engine::RunCounters counters;
  ReaderStats triax_reader, nav_reader;
  std::optional<engine::TimeOffsetEstimate> time_offset;
  drift::CalibrationModel calibration = drift::CalibrationModel::none();
  std::string calibration_source;  ///< "none", "file <path>", "fitted to N ties (prior <…>)"
  int filter_taps = 0;
  double filter_delay_s = 0;
  double filter_cutoff_3db_hz = 0;
  double median_speed_mps = 0;
  double half_wavelength_m = 0;    ///< at the median speed of the moving outputs
  std::uint64_t outputs = 0;
  double elapsed_s = 0;
  double samples_per_s = 0;
  std::string out_dir;
};

/// Estimates the nav–triax time offset from the first `window_s` of the inputs (bounded).
engine::TimeOffsetEstimate estimate_offset(const ProcessConfig& config, const MissionInputs& inputs,
                                           double window_s = 1800.0);

/// The whole of `auvgrav process`: optional offset estimate, optional tie fit (pass 1), then pass 2
/// writing anomaly.csv / .geojson / .m77t, calibration.json (when fitted), summary.json and summary.txt
/// into out_dir.
ProcessSummary process_mission(const ProcessConfig& config, const MissionInputs& inputs,
                               const std::optional<drift::CalibrationModel>& prior, const std::string& out_dir,
                               const PassProgress& progress = {});

void write_summary_json(const ProcessSummary& summary, const std::string& path);
void write_summary_text(const ProcessSummary& summary, std::ostream& out);

}  // namespace auvgrav::io
