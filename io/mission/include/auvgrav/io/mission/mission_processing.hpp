#pragma once
/// @file mission_processing.hpp
/// Post-mission reprocessing end to end, shared by `auvgrav process`, `fit` and `scenario run`:
/// readers → engine::Pipeline → track writers, with the calibration fitted from the tie windows in a
/// first pass when the plan asks for it. Streaming: memory does not grow with mission length.

#include "auvgrav/drift/calibration.hpp"
#include "auvgrav/drift/horizontal_bias.hpp"
#include "auvgrav/engine/lowpass.hpp"
#include "auvgrav/engine/pipeline.hpp"
#include "auvgrav/engine/static_detector.hpp"
#include "auvgrav/engine/time_offset.hpp"
#include "auvgrav/io/formats/csv_reader.hpp"
#include "auvgrav/io/formats/input_profile.hpp"
#include "auvgrav/io/config/process_config.hpp"
#include "auvgrav/models/conventions.hpp"

#include <functional>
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
  /// Input profiles (input_profile.hpp): when set, that stream's CSV files are read through it.
  std::shared_ptr<const InputProfile> triax_profile, nav_profile;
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

/// The calibration collectors' low-pass of (value, temp_degC, dT/dt) per epoch: the engine's output filter
/// (kind, length), zero-phase, designed at the interval of the first two epochs pushed, output every
/// min(10 s, average_s). Each filtered output goes to out(t_ns, value, temp, dtemp).
class EpochLowPass {
 public:
  EpochLowPass(engine::FilterKind kind, double length_s, double average_s)
      : kind_(kind), length_s_(length_s), average_s_(average_s) {}
  template <class Out>
  void push(std::int64_t t_ns, double value, double temp, double dtemp, Out&& out) {
    if (!lp_) {
      if (first_t_ == INT64_MIN) {
        first_t_ = t_ns;
        first_[0] = value;
        first_[1] = temp;
        first_[2] = dtemp;
        return;
      }
      make(seconds_from_ns(t_ns - first_t_));
      lp_->push(first_t_, first_);
    }
    const double v[3] = {value, temp, dtemp};
    lp_->push(t_ns, v);
    drain(out);
  }
  /// The filter's tail (the last windows) at the end of the data.
  template <class Out>
  void flush(Out&& out) {
    if (!lp_) return;
    lp_->flush();
    drain(out);
  }

 private:
  void make(double dt_s);
  template <class Out>
  void drain(Out& out) {
    engine::LowPassOutput o;
    while (lp_->pop(o)) out(o.t_ns, o.values[0], o.values[1], o.values[2]);
  }
  engine::FilterKind kind_;
  double length_s_, average_s_;
  std::unique_ptr<engine::LowPassFilter> lp_;
  std::int64_t first_t_ = INT64_MIN;
  double first_[3] = {0, 0, 0};
};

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
  /// The mean up direction's horizontal components (EpochTerms::up_x, up_y) over the epochs inside the
  /// tie windows' margins: the tilt at which b0 is tied (EngineConfig::tilt_reference_up). False: none.
  bool mean_up(double& ux, double& uy) const {
    if (n_up_ == 0) return false;
    ux = sum_up_[0] / static_cast<double>(n_up_);
    uy = sum_up_[1] / static_cast<double>(n_up_);
    return true;
  }

 private:
  void close_bin();
  void on_filtered(std::int64_t t_ns, double g, double temp, double dtemp);
  std::vector<GravityTie> ties_;
  double length_s_;
  CalibrationPlan plan_;
  EpochLowPass lp_;
  double noise_floor_mps2_ = 0;
  std::vector<std::int64_t> n_per_tie_;
  double sum_up_[2] = {0, 0};
  std::int64_t n_up_ = 0;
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

/// One static period as the calibration used it (or why it did not).
struct StaticPeriodUse {
  engine::StaticPeriod period;
  int group = -1;      ///< the fit's unknown-reference group (site or period), −1 = not used
  int bins = 0;        ///< observations it gave
  std::string note;    ///< why not used / what was checked
};

/// Calibration observations from static periods (CalibrationPlan::Static, engine/static_detector.hpp): the
/// vehicle rests at a site of unknown gravity, so each period (or site, when periods share a position)
/// gets one free offset in the fit (CalibrationObservation::group). The epochs go through the engine's
/// output low-pass (as the tie collector's) and into `average_s` bins on a fixed time grid of the value
///   u = gravity_at_sensor + free_water − gamma_surface
/// (constant at a fixed site but for the sensor error; the position terms make small depth/heave changes
/// at the site cancel). A bin is used when all its filter windows lie in [start + margin, end − margin]
/// of one period (declared windows first; detected periods overlapping a declared one are dropped).
/// σ per bin as the tie collector's (scatter of successive bins within a period, floors).
/// Memory: the bins of the current candidate static run only (plus those already assigned to a period),
/// so bounded by the static time, not the mission.
class StaticObservationCollector {
 public:
  /// @throws std::invalid_argument for a bad detector config or bad windows.
  StaticObservationCollector(const CalibrationPlan& plan, std::vector<std::pair<std::int64_t, std::int64_t>> declared,
                             engine::FilterKind filter_kind, double filter_length_s);
  void on_epoch(const engine::EpochTerms& e);
  void set_noise_floor(double sigma_mps2) { noise_floor_mps2_ = sigma_mps2; }
  /// Windows (ns) whose data are used otherwise (the tie windows in ties+static): a detected period that
  /// overlaps one is reported but not used (its data would count twice).
  void set_exclusions(std::vector<std::pair<std::int64_t, std::int64_t>> windows) { exclusions_ = std::move(windows); }
  /// Observations (group = site or period index) and the periods. Declared windows are checked against the
  /// data: a declared window in which the vehicle moves, or with no epochs, throws std::runtime_error naming
  /// it and the failed threshold.
  std::vector<drift::CalibrationObservation> finish(std::vector<StaticPeriodUse>& periods, int& n_groups);

 private:
  struct Bin {
    std::int64_t start_ns = 0, first_ns = 0, last_ns = 0;
    double sum_u = 0, sum_u2 = 0, sum_t = 0, sum_temp = 0, sum_dtemp = 0;
    std::int64_t n = 0;
  };
  struct Kept {
    int period;  // index into declared (0..nd−1) or nd + detected index
    std::int64_t t_ns;
    double u, temp, dtemp, sigma_within;
  };
  void on_filtered(std::int64_t t_ns, double u, double temp, double dtemp);
  void close_bin();
  void prune(bool all);
  int period_of(const Bin& b) const;

  CalibrationPlan plan_;
  double length_s_;
  engine::StaticDetector detector_;
  std::vector<std::pair<std::int64_t, std::int64_t>> declared_;  // trimmed by the margin
  EpochLowPass lp_;
  double noise_floor_mps2_ = 0;
  std::vector<std::pair<std::int64_t, std::int64_t>> exclusions_;
  Bin bin_;
  std::vector<Bin> pending_;  // closed bins not yet assigned (the current candidate run)
  std::vector<Kept> kept_;
};

/// Reads a static-windows file: one "start,end" a line (ISO 8601 UTC or Unix seconds), # comments and
/// blank lines ignored. @throws std::runtime_error "file:line: reason".
std::vector<std::pair<std::int64_t, std::int64_t>> read_static_windows(const std::string& path);

struct FitReport {
  drift::CalibrationModel model = drift::CalibrationModel::none();
  std::vector<drift::CalibrationObservation> observations;
  std::vector<GravityTie> ties;
  engine::RunCounters counters;
  std::vector<StaticPeriodUse> static_periods;  ///< detected and declared (fit: static, ties+static)
  /// The tilt at which the ties fixed b0 (TieObservationCollector::mean_up), for pass 2's leak σ.
  bool tie_up_set = false;
  double tie_up[2] = {0, 0};
  int static_groups = 0;                        ///< unknown-reference groups (sites or periods) used
  /// Per parameter (drift::Parameter order): where its value comes from, e.g. "ties + static periods",
  /// "fixed: not observable (…)", "not estimated".
  std::vector<std::string> parameter_sources;
};

/// Pass 1 over the whole mission (every epoch: detection needs them all) with the static collector, and
/// the tie collector too for ties+static; fits with one offset per site/period. The static bins are
/// correlated (low-passed epochs, slow residuals), so after a first fit their σ is raised to
/// σ_m·√((1+ρ)/(1−ρ)) — σ_m the residual scatter (group means removed), ρ the lag-1 correlation of
/// successive bins of a period (AR(1) effective count) — and the fit repeated; data_used states both.
/// Without a tie, b0 is
/// not observable: the fit reports it (warning, or a refusal with strict) and leaves it at 0.
/// @throws std::runtime_error when no static period gives observations, or ties+static has no ties file.
FitReport fit_from_static(const ProcessConfig& config, const MissionInputs& inputs,
                          const std::optional<drift::CalibrationModel>& prior, const PassProgress& progress = {});

/// The navigation as pass 1 read it, kept for pass 2 (process_mission) so that a CSV is parsed once:
/// every sample the reader returned, in order, in an AUVGRAV1 binary file (binary.hpp: doubles stored
/// bit for bit), and the reader's stats (bad lines, messages) for the run summary.
struct NavCache {
  std::string path;      ///< file to write (the caller removes it)
  bool written = false;  ///< set when pass 1 read the whole stream into `path`
  ReaderStats stats;     ///< the pass-1 reader's stats
};

/// The calibration the plan asks for: fit_from_ties (fit: ties), or fit_from_static (static, ties+static).
/// With nav_cache, fit: ties keeps pass 1's navigation there for pass 2 (the static pass does not).
/// @throws std::runtime_error as those do; std::invalid_argument for fit: none.
FitReport fit_mission_calibration(const ProcessConfig& config, const MissionInputs& inputs,
                                  const std::optional<drift::CalibrationModel>& prior, const PassProgress& progress = {},
                                  NavCache* nav_cache = nullptr);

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
  std::vector<StaticPeriodUse> static_periods;  ///< when the plan used static periods
  std::vector<std::string> parameter_sources;   ///< when fitted (FitReport::parameter_sources)
  int filter_taps = 0;
  double filter_delay_s = 0;
  double filter_cutoff_3db_hz = 0;
  double median_speed_mps = 0;
  double half_wavelength_m = 0;    ///< at the median speed of the moving outputs
  std::uint64_t outputs = 0;
  double elapsed_s = 0;
  double samples_per_s = 0;
  std::string out_dir;
  engine::NoiseEstimates noise;        ///< the navigation noise the sigma used (pass 2)
  std::vector<std::string> warnings;   ///< what the data disagree with (clock offset, noise levels)
  /// The in-mission estimate of the X/Y biases (calibration.horizontal_bias), when it ran; `applied` when
  /// pass 2 removed its leak (not refused).
  std::optional<drift::HorizontalBiasEstimate> horizontal_bias;
  bool horizontal_bias_applied = false;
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

/// What the navigation says about the chain, after a run (`process`, and `live` / `replay` at the stop):
/// the noise in the data against the configuration's, the pressure depth's noise when its term of sigma
/// alone exceeds 1 mGal (with the chain's step, IIR corner and triax interval, and what to check), and
/// fixes off the uniform grid. Empty when there is nothing to say.
std::vector<std::string> navigation_warnings(const engine::NoiseEstimates& noise, const engine::EngineConfig& config,
                                             const engine::Pipeline& pipeline);

void write_summary_json(const ProcessSummary& summary, const std::string& path);
void write_summary_text(const ProcessSummary& summary, std::ostream& out);

}  // namespace auvgrav::io
