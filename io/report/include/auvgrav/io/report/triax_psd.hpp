#pragma once
/// @file triax_psd.hpp
/// The power spectral density of the triax's axes and of its total (gravity) vector V, from triax files
/// (CSV or AUVGRAV1 binary), by Welch's method with scipy.signal.welch's conventions (engine/psd.hpp):
/// periodic Hann window, segment mean removed, one-sided density in (m/s²)²/Hz = m²/s⁴/Hz, segments
/// averaged. The seed's Fig. 3 is this PSD of the gravity vector (microseismic peak and noise floor).
///
/// Streaming in bounded memory: one engine::WelchAccumulator per axis and per segment length tried
/// (O(nperseg) each, whatever the file length). The sampling interval is the median of the first (up to)
/// 16 intervals (the lower median for an even count); a sample whose interval differs from it by more than half of it (a gap, a repeated or
/// backward time stamp) or that is flagged clipped ends the current segment of every axis: segments never
/// span a gap (WelchAccumulator::restart), and the breaks are counted by reason.
///
/// Segment length: `nperseg` when given; otherwise ("auto") the longest of 4096, 1024, 256, 64, 16 that
/// gives at least kAutoMinSegments segments (else the longest that gives any), so a day at 1 Hz gets
/// 68-min segments (2.4e-4 Hz resolution, 41 segments) and a short file still gets a spectrum.

#include "auvgrav/engine/psd.hpp"
#include "auvgrav/io/formats/csv_reader.hpp"

#include <cstdint>
#include <limits>
#include <string>
#include <vector>

namespace auvgrav::io {

enum class PsdAxis { kX, kY, kZ, kV };
/// "x", "y", "z", "v".
const char* to_string(PsdAxis axis);
/// Parses "x", "y", "z", "v" or "all" (= x, y, z, v). @throws std::invalid_argument naming the text.
std::vector<PsdAxis> parse_psd_axes(const std::string& text);

inline constexpr std::size_t kAutoMinSegments = 8;

struct TriaxPsdOptions {
  std::vector<PsdAxis> axes{PsdAxis::kV};
  std::size_t nperseg = 0;   ///< samples per segment; 0 = auto (see the file comment)
  long noverlap = -1;        ///< −1 = nperseg/2 (50 %, scipy's default)
  engine::PsdScaling scaling = engine::PsdScaling::kDensity;
  /// Only samples with from_ns ≤ t ≤ until_ns are used (e.g. a rest, for the noise floor).
  std::int64_t from_ns = std::numeric_limits<std::int64_t>::min();
  std::int64_t until_ns = std::numeric_limits<std::int64_t>::max();
  /// Band of the noise-floor estimate (the median PSD over it, engine::noise_floor). When lo ≥ hi the
  /// band is [0.3 fs, 0.45 fs]: the top of the spectrum, where the record is flat at its noise floor
  /// (above the microseismic peak and, at the seed's 1-Hz logging with the IIR corner at 0.16 Hz, past
  /// the filter's roll-off), below Nyquist.
  double floor_lo_hz = 0.0, floor_hi_hz = 0.0;
};

struct AxisPsd {
  PsdAxis axis = PsdAxis::kV;
  engine::Psd psd;            ///< f_hz and psd ((m/s²)²/Hz, or (m/s²)² with spectrum scaling)
  double noise_floor = 0.0;   ///< median PSD over [floor_lo_hz, floor_hi_hz], same unit
  double rms_mps2 = 0.0;      ///< RMS of the segment-detrended signal over the used segments: √(Σ psd·df)
};

struct TriaxPsdResult {
  double fs_hz = 0.0;          ///< from the median sampling interval
  std::size_t nperseg = 0;
  long noverlap = 0;
  std::size_t segments = 0;    ///< segments averaged (the same for every axis)
  engine::PsdScaling scaling = engine::PsdScaling::kDensity;
  bool auto_nperseg = false;
  double floor_lo_hz = 0.0, floor_hi_hz = 0.0;
  std::uint64_t samples_read = 0;     ///< samples returned by the reader
  std::uint64_t samples_in_window = 0;
  std::uint64_t samples_in_segments = 0;  ///< distinct samples covered by averaged segments
  std::uint64_t breaks_gap = 0, breaks_backward = 0, breaks_clipped = 0;
  std::int64_t t_first_ns = 0, t_last_ns = 0;  ///< of the samples in the window
  std::vector<AxisPsd> axes;
  ReaderStats reader;
};

/// Reads the triax files (in time order, as `process` takes them) and computes the PSD.
/// @throws std::invalid_argument for bad options; std::runtime_error naming the files when there are
/// fewer than 3 samples in the window or no complete segment (with the longest run found).
TriaxPsdResult triax_psd(const std::vector<std::string>& triax_paths, const TriaxPsdOptions& options = {});

/// "m2/s4/Hz" (density) or "m2/s4" (spectrum).
std::string psd_unit(const TriaxPsdResult& r);
/// 10·log10(psd / 1 (m/s²)²/Hz): dB re 1 (m/s²)²/Hz; −infinity for 0.
double psd_db(double psd);

/// Writes the PSD as CSV: f_hz, then per axis psd_<a>_m2_per_s4_per_hz and psd_<a>_db (spectrum
/// scaling: psd_<a>_m2_per_s4 and psd_<a>_db re 1 (m/s²)²); a dB field is empty where the PSD is 0.
/// Staged (written as .partial, renamed when complete). @throws std::runtime_error naming the path.
void write_psd_csv(const TriaxPsdResult& r, const std::string& path);
/// The same as one JSON object: method, window, overlap, units, fs, counts, noise floors and the arrays.
std::string psd_json(const TriaxPsdResult& r, const std::vector<std::string>& inputs);
void write_psd_json(const TriaxPsdResult& r, const std::vector<std::string>& inputs, const std::string& path);

}  // namespace auvgrav::io
