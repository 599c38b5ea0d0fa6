#pragma once
/// @file lowpass.hpp
/// The engine's common low-pass (physics.md §3): a linear-phase FIR applied to every term of the track
/// identically, streaming, with bounded memory and no allocation per sample.
///
/// Design (LowPassDesign)
///   - Blackman-windowed sinc, as DGP's `lp_filter` (scipy.signal.firwin(n, f_c, window='blackman'),
///     then filtfilt): h[n] = 2 f_c dt · sinc(2 f_c dt · (n − (N−1)/2)) · w[n],
///     w[n] = 0.42 − 0.5 cos(2πn/(N−1)) + 0.08 cos(4πn/(N−1)) (symmetric Blackman, zero end taps),
///     normalised to Σh = 1 (unit DC gain). Harris (1978) Proc. IEEE 66(1) for the window.
///   - Boxcar: h[n] = 1/N (the seed's "60 s averages every minute" is boxcar 60 s at 1 Hz).
///   - The filter is specified by its length L (span of the taps, s) and the sample interval dt:
///     N = round(L/dt) taps. The Blackman sinc cutoff defaults to f_c = 1/L, which puts the measured
///     −3 dB point at ≈ 0.96/L, i.e. at the wavelength speed·L whose half, speed·L/2, is reported as the
///     resolution (physics.md §3). DGP (dgp/lib/filters.py, FIRlowpassfilter) takes N = 2·fs/f_c taps,
///     i.e. f_c = 2/L in our terms (sharper, more ringing: cutoff_hz = 2/L reproduces its taps), and runs
///     them forward and backward (filtfilt: |H|², zero phase). A symmetric FIR is already exactly
///     linear-phase, so we apply it once: the output is the input at the window centre (no phase error
///     there) with |H| not squared; the group delay is (N−1)·dt/2 = L/2 − dt/2.
///   - Reported figures are measured on the designed taps (amplitude response evaluated directly):
///     −3 dB (|H| = 1/√2) and −6 dB (|H| = 1/2) frequencies, the first null, and the stopband
///     attenuation = −20 log10 of the largest |H| beyond the first null (evaluated up to
///     min(Nyquist, max(f_c, 1/L) + 60/L); Blackman sidelobes fall 18 dB/octave, boxcar 6 dB/octave,
///     so the largest lies near the null). Blackman with f_c = 1/L: −3 dB at 0.965/L, −6 dB at 1.35/L,
///     first null ≈ 4.1/L, stopband ≈ 77 dB. Boxcar: −3 dB at 0.443/L, first null 1/L, 13.3 dB.
///
/// Streaming (LowPassFilter)
///   - push(t_ns, values[channels], flags): samples of one segment are taken as consecutive taps (the
///     caller supplies samples at the nominal interval dt; a step larger than max_gap_s, or time not
///     increasing, ends the segment and starts a new one). Memory: a ring of N samples per channel.
///   - Windows: window s covers segment samples s … s+N−1. Output decimation: a window is output when
///     its first sample is the first at or after a grid time anchor + k·output_interval (so with boxcar
///     60 s at 1 Hz, interval 60 s and anchor 0 the windows are exactly the UTC minutes); interval 0
///     outputs every window.
///   - Stamp: zero-phase mode (reprocessing) stamps the window centre (time of the middle sample, or the
///     midpoint of the two middle samples for even N): a symmetric FIR has no phase error there.
///     Causal mode (onboard) stamps the newest sample of the window: same taps, same values, available
///     as soon as that sample arrives, delayed by delay_s() = (N−1)·dt/2.
///   - Incomplete windows (within N−1 samples of a segment start or end, or segments shorter than N) are
///     not output by default; each one that would have been on the output grid is counted in
///     stats().windows_dropped. With emit_edges, they are output from the samples present, with the taps
///     renormalised by their sum (weight), flagged kFlagFilterEdge, provided weight ≥ min_weight
///     (default 0.5: the window centre lies in the data). Leading edges come out in both modes;
///     trailing edges (whose window extends past the last sample) only in zero-phase mode, at flush() or
///     when a gap ends the segment. Nothing is dropped without being counted.
///   - Input flags (uint32) are OR-ed over the samples used and returned with the output (e.g.
///     kFlagClipped or kFlagRejectedInput set by the caller on the samples concerned). A non-finite value
///     in one channel is excluded from that channel only (its taps renormalised over the finite
///     samples), counted in channel_support, and the output is flagged kFlagRejectedInput; a channel
///     whose finite samples carry less than min_weight of the taps outputs NaN.
///   - Outputs go to a small ring of ready outputs (capacity fixed at construction to the most one
///     push()/flush() can produce); drain it with pop() after every push()/flush(). Output views point
///     into the filter's storage and stay valid until the next push(), flush() or reset().
///   - Cost per output O(N·channels); per sample O(channels). No allocation after construction.
///
/// Times are int64 ns (conventions.hpp); values are unit-agnostic doubles (SI in the engine).

#include <cstddef>
#include <cstdint>
#include <vector>

#include "auvgrav/engine/track.hpp"

namespace auvgrav::engine {

enum class LowPassKind {
  kBlackman,  ///< Blackman-windowed sinc (DGP)
  kBoxcar,    ///< uniform average (the seed's 60-s means)
};

/// The taps and their measured figures. Validated at construction, then immutable.
class LowPassDesign {
 public:
  using Kind = LowPassKind;

  /// @param kind               kBlackman or kBoxcar
  /// @param length_s           filter length L (span of the taps), s; N = round(L/dt) taps
  ///                           (Blackman needs N ≥ 3, boxcar N ≥ 1)
  /// @param sample_interval_s  sample interval dt, s
  /// @param cutoff_hz          Blackman sinc cutoff f_c, Hz, 0 < f_c < 1/(2 dt); 0 selects the default
  ///                           1/L. Must be 0 for kBoxcar.
  /// @throws std::invalid_argument naming the argument.
  LowPassDesign(Kind kind, double length_s, double sample_interval_s, double cutoff_hz = 0.0);

  /// The seed's processing: 60-s boxcar averages of a 1 Hz log.
  static LowPassDesign boxcar_60s_1hz() { return LowPassDesign(Kind::kBoxcar, 60.0, 1.0); }

  Kind kind() const { return kind_; }
  std::size_t num_taps() const { return taps_.size(); }
  const std::vector<double>& taps() const { return taps_; }
  double sample_interval_s() const { return dt_s_; }
  /// N·dt, s (the requested length rounded to whole samples).
  double length_s() const { return static_cast<double>(taps_.size()) * dt_s_; }
  /// Sinc cutoff f_c used in the design, Hz (0 for a boxcar).
  double sinc_cutoff_hz() const { return sinc_cutoff_hz_; }
  /// Group delay (N−1)·dt/2, s: the delay of causal-mode outputs (= L/2 − dt/2).
  double delay_s() const { return 0.5 * static_cast<double>(taps_.size() - 1) * dt_s_; }
  /// Measured frequency where |H| first falls to 1/√2 (half power), Hz; NaN if not below Nyquist.
  double cutoff_3db_hz() const {
    if (!measured_ && !measured_3db_) {  // alone, the same grid scan and bisection, stopped at the crossing
      measured_3db_ = true;
      cutoff_3db_hz_ = measure_3db();
    }
    return cutoff_3db_hz_;
  }
  /// Measured frequency where |H| first falls to 1/2 (−6.02 dB), Hz; NaN if not below Nyquist.
  double cutoff_6db_hz() const {
    measure_once();
    return cutoff_6db_hz_;
  }
  /// First local minimum of |H| above the −6 dB point, Hz (±1/(512 L)); NaN if none below Nyquist.
  double first_null_hz() const {
    measure_once();
    return first_null_hz_;
  }
  /// −20 log10 max |H(f)| for f beyond the first null (see file comment for the range), dB.
  double stopband_attenuation_db() const {
    measure_once();
    return stopband_attenuation_db_;
  }
  /// Resolution as half-wavelength, m: speed × L / 2 (physics.md §3).
  /// @param speed_mps  vehicle speed over ground, m/s
  double half_wavelength_m(double speed_mps) const { return 0.5 * speed_mps * length_s(); }
  /// Zero-phase amplitude response A(f) = Σ h[n] cos(2πf (n − (N−1)/2) dt) (real, may be negative);
  /// H(f) = A(f)·e^{−j2πf·delay}. @param f_hz frequency, Hz
  double response(double f_hz) const;

 private:
  // The figures are measured on first use (a few million cosines for a long filter: a pipeline that
  // only filters never pays for them). Not thread-safe on a shared design before the first call.
  void measure_once() const {
    if (!measured_) {
      measured_ = true;
      measure();
    }
  }
  void measure() const;
  double measure_3db() const;

  Kind kind_;
  double dt_s_;
  double sinc_cutoff_hz_ = 0.0;
  std::vector<double> taps_;
  mutable double cutoff_3db_hz_ = 0.0, cutoff_6db_hz_ = 0.0, first_null_hz_ = 0.0, stopband_attenuation_db_ = 0.0;
  mutable bool measured_ = false;
  mutable bool measured_3db_ = false;  // cutoff_3db_hz_ alone (what a run summary asks for)
};

enum class LowPassMode {
  kZeroPhase,  ///< stamp at the window centre (reprocessing)
  kCausal,     ///< stamp at the newest sample, delayed by delay_s() (onboard)
};

struct LowPassConfig {
  std::size_t channels = 1;  ///< values per sample, ≥ 1
  LowPassMode mode = LowPassMode::kZeroPhase;
  double output_interval_s = 0.0;     ///< decimation, s; 0 = every window
  std::int64_t output_anchor_ns = 0;  ///< output grid phase: window starts at anchor + k·interval
  double max_gap_s = 0.0;             ///< a step > max_gap_s ends the segment; 0 = 1.5·dt; ≥ dt
  bool emit_edges = false;            ///< output truncated windows, flagged kFlagFilterEdge
  double min_weight = 0.5;            ///< least tap weight for an edge output / a channel, (0, 1]
};

/// One output. A view: `values` and `channel_support` point into the filter, valid until the next
/// push(), flush() or reset().
struct LowPassOutput {
  std::int64_t t_ns = 0;                         ///< stamp (window centre, or newest sample in causal mode)
  std::int64_t t_first_ns = 0;                   ///< time of the first sample used
  std::int64_t t_last_ns = 0;                    ///< time of the last sample used
  std::uint32_t flags = 0;                       ///< OR of the input flags used | kFlagFilterEdge | kFlagRejectedInput
  std::size_t support = 0;                       ///< samples of the window present (= num_taps for a complete window)
  double weight = 0.0;                           ///< Σ taps over the samples present (1 for a complete window)
  const double* values = nullptr;                ///< [channels] filtered values
  const std::size_t* channel_support = nullptr;  ///< [channels] finite samples used per channel
  double value(std::size_t c) const { return values[c]; }
  bool complete() const { return (flags & kFlagFilterEdge) == 0; }
};

/// Counters for the run summary.
struct LowPassStats {
  std::uint64_t samples = 0;            ///< push() calls
  std::uint64_t nonfinite_values = 0;   ///< non-finite channel values pushed (excluded per channel)
  std::uint64_t outputs = 0;            ///< complete windows output
  std::uint64_t edge_outputs = 0;       ///< truncated windows output (emit_edges)
  std::uint64_t windows_dropped = 0;    ///< windows on the output grid not output (incomplete / low weight)
  std::uint64_t resets_gap = 0;         ///< segments ended by a step > max_gap_s
  std::uint64_t resets_backwards = 0;   ///< segments ended by time not increasing
  std::uint64_t steps_off_nominal = 0;  ///< steps within a segment differing from dt by more than dt/4
};

class LowPassFilter {
 public:
  /// @throws std::invalid_argument naming the LowPassConfig field.
  LowPassFilter(LowPassDesign design, LowPassConfig config);

  /// Adds one sample. Returns the number of outputs now ready.
  /// @param t_ns    sample time, ns since the Unix epoch
  /// @param values  [channels] values (non-finite = missing in that channel)
  /// @param flags   flag bits of this sample, OR-ed into every output that uses it
  /// @throws std::logic_error if outputs of the previous call were not drained.
  std::size_t push(std::int64_t t_ns, const double* values, std::uint32_t flags = 0);
  /// Ends the current segment (end of data): in zero-phase mode with emit_edges the trailing edge
  /// windows are output. The next push() starts a new segment. Returns the outputs ready.
  std::size_t flush();
  /// Discards the current segment and any undrained outputs (no outputs, nothing counted).
  void reset();
  /// Takes the oldest ready output; false if none.
  bool pop(LowPassOutput& out);
  std::size_t ready() const { return ready_count_; }
  std::size_t ready_capacity() const { return out_cap_; }

  const LowPassDesign& design() const { return design_; }
  const LowPassConfig& config() const { return config_; }
  std::size_t channels() const { return channels_; }
  /// Delay of the stamps relative to the data they represent, s: 0 (zero-phase) or design().delay_s().
  double delay_s() const { return config_.mode == LowPassMode::kCausal ? design_.delay_s() : 0.0; }
  /// Samples currently in the window (the newest min(N, segment length)).
  std::size_t window_support() const;
  /// Finite values of channel c among them.
  std::size_t window_finite(std::size_t c) const { return window_support() - nonfinite_[c]; }
  /// OR of the flags of the samples currently in the window (O(N)).
  std::uint32_t window_flags() const;
  const LowPassStats& stats() const { return stats_; }

 private:
  std::int64_t time_of(std::int64_t idx) const;
  bool on_grid(std::int64_t a_ns, std::int64_t b_ns) const;
  std::int64_t grid_index(std::int64_t t_ns) const;
  void consider_window(std::int64_t s, bool trailing);
  void emit(std::int64_t s);
  void end_segment();

  LowPassDesign design_;
  LowPassConfig config_;
  std::size_t channels_;
  std::int64_t n_taps_;
  std::int64_t dt_ns_;
  std::int64_t interval_ns_;
  std::int64_t max_gap_ns_;
  bool uniform_;
  std::vector<double> prefix_;  // prefix_[k] = Σ_{j<k} taps[j]

  // Ring of the newest N samples of the segment: values_ holds one row of channels per slot (sample-major,
  // so a window is len contiguous rows), mirrored at slot p and p+N.
  std::vector<std::int64_t> t_;
  std::vector<std::uint32_t> flags_;
  std::vector<std::uint32_t> row_nonfinite_;  // non-finite values in the row of each slot
  std::vector<double> values_;
  std::vector<std::size_t> nonfinite_;
  std::int64_t n_ = 0;             // samples in the current segment
  std::int64_t slot_ = 0;          // n_ % N, kept as n_ moves (no 64-bit division per sample)
  std::int64_t t0_ns_ = 0;         // first sample time of the segment
  std::int64_t t_last_ns_ = 0;     // newest sample time
  std::int64_t t_evicted_ns_ = 0;  // time of sample n_ − 1 − N (left the ring at the last push)
  // grid_index's one-entry cache: index grid_k_ for times in [grid_lo_ns_, grid_hi_ns_).
  mutable bool grid_have_ = false;
  mutable std::int64_t grid_k_ = 0, grid_lo_ns_ = 0, grid_hi_ns_ = 0;

  // Ready outputs.
  std::size_t out_cap_;
  std::size_t ready_head_ = 0, ready_count_ = 0;
  std::vector<LowPassOutput> out_;
  std::vector<double> out_values_;
  std::vector<std::size_t> out_support_;

  LowPassStats stats_;
};

/// The pipeline's output-filter channel count (FilteredWindow::kChannels): the sweep of complete windows
/// has a fixed-width path for it (lowpass.cpp), with AVX2 where the CPU has it.
constexpr std::size_t kLowPassPipelineChannels = 24;

/// Whether the pipeline's sweep of complete windows (kLowPassPipelineChannels) runs with AVX2: on
/// x86-64 CPUs that have it, unless AUVGRAV_NO_AVX2 is set when the program starts. The same bits either way.
bool lowpass_uses_avx2();

}  // namespace auvgrav::engine
