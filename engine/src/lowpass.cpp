#include "auvgrav/engine/lowpass.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstring>
#include <cstdlib>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>

#include "auvgrav/models/conventions.hpp"

namespace auvgrav::engine {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

[[noreturn]] void bad(const char* where, const std::string& what) {
  throw std::invalid_argument(std::string(where) + ": " + what);
}

double checked_positive(double v, const char* where, const char* name) {
  if (!std::isfinite(v) || !(v > 0.0))
    bad(where, std::string(name) + " = " + std::to_string(v) + " must be positive and finite");
  return v;
}

std::int64_t ns_from_s(double s) { return static_cast<std::int64_t>(std::llround(s * 1e9)); }

// Floor division for a possibly negative numerator, positive denominator.
std::int64_t floor_div(std::int64_t a, std::int64_t b) {
  std::int64_t q = a / b;
  if ((a % b != 0) && (a < 0)) --q;
  return q;
}

}  // namespace

// ---------------------------------------------------------------------------------------------------------
// Design

LowPassDesign::LowPassDesign(Kind kind, double length_s, double sample_interval_s, double cutoff_hz)
    : kind_(kind), dt_s_(checked_positive(sample_interval_s, "LowPassDesign", "sample_interval_s")) {
  checked_positive(length_s, "LowPassDesign", "length_s");
  const double n_real = std::round(length_s / dt_s_);
  if (!(n_real >= 1.0) || n_real > 1e8) {
    bad("LowPassDesign", "length_s = " + std::to_string(length_s) + " gives " + std::to_string(n_real) +
                             " taps at sample_interval_s = " + std::to_string(dt_s_) + " (need 1 … 1e8)");
  }
  const auto n = static_cast<std::size_t>(n_real);
  const double nyquist_hz = 0.5 / dt_s_;
  taps_.assign(n, 0.0);

  if (kind_ == Kind::kBoxcar) {
    if (cutoff_hz != 0.0) bad("LowPassDesign", "cutoff_hz must be 0 for a boxcar (its response is fixed by length_s)");
    std::fill(taps_.begin(), taps_.end(), 1.0 / static_cast<double>(n));
  } else {
    if (n < 3)
      bad("LowPassDesign", "length_s = " + std::to_string(length_s) + " gives " + std::to_string(n) +
                               " taps; a Blackman design needs at least 3");
    if (!std::isfinite(cutoff_hz) || cutoff_hz < 0.0) {
      bad("LowPassDesign", "cutoff_hz = " + std::to_string(cutoff_hz) + " must be ≥ 0 (0 = default 1/length)");
    }
    sinc_cutoff_hz_ = cutoff_hz == 0.0 ? 1.0 / (static_cast<double>(n) * dt_s_) : cutoff_hz;
    if (sinc_cutoff_hz_ >= nyquist_hz) {
      bad("LowPassDesign",
          "cutoff_hz = " + std::to_string(sinc_cutoff_hz_) +
              " must be below the Nyquist frequency 1/(2 sample_interval_s) = " + std::to_string(nyquist_hz) + " Hz");
    }
    // scipy.signal.firwin(N, f_c, window='blackman', scale=True): ideal low-pass 2 f_c dt·sinc(2 f_c dt m)
    // times the symmetric Blackman window (Harris 1978, eq. 32), then Σh = 1. Computed for the first half
    // and mirrored so the taps are exactly symmetric (exactly linear phase).
    const double nm1 = static_cast<double>(n - 1);
    const double wc = 2.0 * sinc_cutoff_hz_ * dt_s_;
    for (std::size_t i = 0; i <= (n - 1) / 2; ++i) {
      const double di = static_cast<double>(i);
      const double m = di - 0.5 * nm1;
      const double x = kPi * wc * m;
      const double sinc = (m == 0.0) ? 1.0 : std::sin(x) / x;
      const double w = (i == 0) ? 0.0  // 0.42 − 0.5 + 0.08 = 0 exactly (avoid the −1e-17 of rounding)
                                : 0.42 - 0.5 * std::cos(2.0 * kPi * di / nm1) + 0.08 * std::cos(4.0 * kPi * di / nm1);
      taps_[i] = wc * sinc * w;
      taps_[n - 1 - i] = taps_[i];
    }
    double sum = 0.0;
    for (double h : taps_) sum += h;
    for (double& h : taps_) h /= sum;
  }
}

double LowPassDesign::response(double f_hz) const {
  // Symmetric taps: A(f) = Σ h[n] cos(2πf (n − c) dt), c = (N−1)/2 (pairs summed, centre tap once).
  const std::size_t n = taps_.size();
  const double c = 0.5 * static_cast<double>(n - 1);
  const double w = 2.0 * kPi * f_hz * dt_s_;
  double a = 0.0;
  for (std::size_t i = 0; i < n / 2; ++i) a += 2.0 * taps_[i] * std::cos(w * (static_cast<double>(i) - c));
  if (n % 2 == 1) a += taps_[n / 2];
  return a;
}

namespace {
// The frequency grid of LowPassDesign::measure (shared with measure_3db, so both give the same figure).
struct MeasureGrid {
  double f_end, step;
  std::size_t n;
  MeasureGrid(double length, double dt_s, double sinc_cutoff_hz) {
    const double nyquist_hz = 0.5 / dt_s;
    f_end = std::min(nyquist_hz, std::max(sinc_cutoff_hz, 1.0 / length) + 60.0 / length);
    step = std::max(1.0 / (32.0 * length), f_end / 8192.0);
    n = static_cast<std::size_t>(std::ceil(f_end / step));
  }
  double f(std::size_t i) const { return i >= n ? f_end : static_cast<double>(i) * step; }
};
// First crossing of |H| = mag(f) below `level` in (lo, hi], refined by bisection (|H| ≥ level at lo).
template <class Mag>
double level_crossing(const Mag& mag, double lo, double hi, double level) {
  for (int it = 0; it < 80 && hi - lo > 1e-15 * hi; ++it) {
    const double mid = 0.5 * (lo + hi);
    (mag(mid) >= level ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}
}  // namespace

double LowPassDesign::measure_3db() const {
  if (taps_.size() < 2) return kNaN;
  const MeasureGrid grid(length_s(), dt_s_, sinc_cutoff_hz_);
  auto mag = [&](double f) { return std::fabs(response(f)); };
  const double l3 = std::sqrt(0.5);
  double prev_f = 0.0;
  for (std::size_t i = 1; i <= grid.n; ++i) {
    const double f = grid.f(i);
    if (mag(f) < l3) return level_crossing(mag, prev_f, f, l3);
    prev_f = f;
  }
  return kNaN;
}

void LowPassDesign::measure() const {
  cutoff_3db_hz_ = cutoff_6db_hz_ = first_null_hz_ = stopband_attenuation_db_ = kNaN;
  const std::size_t n = taps_.size();
  if (n < 2) return;  // a single tap passes everything
  const double length = length_s();
  const MeasureGrid grid(length, dt_s_, sinc_cutoff_hz_);
  const double f_end = grid.f_end, step = grid.step;
  const std::size_t n_grid = grid.n;
  auto grid_f = [&](std::size_t i) { return grid.f(i); };
  auto mag = [&](double f) { return std::fabs(response(f)); };
  auto crossing = [&](double lo, double hi, double level) { return level_crossing(mag, lo, hi, level); };
  // Golden-section search for an extremum of |H| in [lo, hi] (sign +1: maximum, −1: minimum).
  auto golden = [&](double lo, double hi, double sign) {
    const double r = 0.5 * (std::sqrt(5.0) - 1.0);
    double x1 = hi - r * (hi - lo), x2 = lo + r * (hi - lo);
    double y1 = sign * mag(x1), y2 = sign * mag(x2);
    for (int it = 0; it < 100 && hi - lo > 1e-12 / length; ++it) {
      if (y1 > y2) {
        hi = x2, x2 = x1, y2 = y1, x1 = hi - r * (hi - lo), y1 = sign * mag(x1);
      } else {
        lo = x1, x1 = x2, y1 = y2, x2 = lo + r * (hi - lo), y2 = sign * mag(x2);
      }
    }
    return 0.5 * (lo + hi);
  };

  const double l3 = std::sqrt(0.5), l6 = 0.5;
  double prev_f = 0.0, prev_a = mag(0.0), prev2_f = 0.0;
  std::size_t null_i = 0;
  double peak_a = -1.0, peak_f = 0.0;
  for (std::size_t i = 1; i <= n_grid; ++i) {
    const double f = grid_f(i);
    const double a = mag(f);
    if (std::isnan(cutoff_3db_hz_) && a < l3) cutoff_3db_hz_ = crossing(prev_f, f, l3);
    if (std::isnan(cutoff_6db_hz_) && a < l6) cutoff_6db_hz_ = crossing(prev_f, f, l6);
    if (!std::isnan(cutoff_6db_hz_) && null_i == 0 && a > prev_a) {
      first_null_hz_ = golden(prev2_f, f, -1.0);
      null_i = i;
    }
    if (null_i != 0 && a > peak_a) {
      peak_a = a;
      peak_f = f;
    }
    prev2_f = prev_f;
    prev_f = f;
    prev_a = a;
  }
  if (null_i != 0 && peak_a > 0.0) {
    const double lo = std::max(first_null_hz_, peak_f - step), hi = std::min(f_end, peak_f + step);
    peak_a = std::max(peak_a, mag(golden(lo, hi, +1.0)));
    stopband_attenuation_db_ = -20.0 * std::log10(peak_a);
  }
}

// ---------------------------------------------------------------------------------------------------------
// Streaming filter

LowPassFilter::LowPassFilter(LowPassDesign design, LowPassConfig config)
    : design_(std::move(design)),
      config_(config),
      channels_(config.channels),
      n_taps_(static_cast<std::int64_t>(design_.num_taps())),
      dt_ns_(ns_from_s(design_.sample_interval_s())),
      interval_ns_(0),
      max_gap_ns_(0),
      uniform_(design_.kind() == LowPassKind::kBoxcar),
      out_cap_(0) {
  const char* where = "LowPassFilter";
  if (channels_ < 1) bad(where, "channels must be at least 1");
  if (dt_ns_ < 1) bad(where, "design sample_interval_s is below 1 ns");
  if (!std::isfinite(config_.output_interval_s) || config_.output_interval_s < 0.0) {
    bad(where, "output_interval_s = " + std::to_string(config_.output_interval_s) + " must be ≥ 0 and finite");
  }
  interval_ns_ = ns_from_s(config_.output_interval_s);
  if (config_.output_interval_s > 0.0 && interval_ns_ < 1) bad(where, "output_interval_s is below 1 ns");
  if (!std::isfinite(config_.max_gap_s) || config_.max_gap_s < 0.0) {
    bad(where, "max_gap_s = " + std::to_string(config_.max_gap_s) + " must be ≥ 0 and finite (0 = 1.5 dt)");
  }
  if (config_.max_gap_s == 0.0) {
    max_gap_ns_ = dt_ns_ + dt_ns_ / 2;
  } else {
    max_gap_ns_ = ns_from_s(config_.max_gap_s);
    if (max_gap_ns_ < dt_ns_) {
      bad(where, "max_gap_s = " + std::to_string(config_.max_gap_s) + " must be at least the sample interval " +
                     std::to_string(design_.sample_interval_s()) + " s");
    }
  }
  if (!(config_.min_weight > 0.0 && config_.min_weight <= 1.0)) {
    bad(where, "min_weight = " + std::to_string(config_.min_weight) + " must be in (0, 1]");
  }

  const auto n = static_cast<std::size_t>(n_taps_);
  prefix_.assign(n + 1, 0.0);
  for (std::size_t k = 0; k < n; ++k) prefix_[k + 1] = prefix_[k] + design_.taps()[k];
  t_.assign(n, 0);
  flags_.assign(n, 0u);
  row_nonfinite_.assign(n, 0u);
  values_.assign(2 * n * channels_, 0.0);
  nonfinite_.assign(channels_, 0);

  // Most outputs one call can make: the trailing windows of the ending segment (≤ N − 1, and at most
  // one per grid point over their span ≤ (N − 1)·max_gap) plus the window of the new sample.
  std::size_t trailing = n - 1;
  if (interval_ns_ > 0) {
    const double span = static_cast<double>(n) * static_cast<double>(max_gap_ns_);
    const double grid_points = std::floor(span / static_cast<double>(interval_ns_)) + 2.0;
    if (grid_points < static_cast<double>(trailing)) trailing = static_cast<std::size_t>(grid_points);
  }
  out_cap_ = trailing + 1;
  out_.assign(out_cap_, LowPassOutput{});
  out_values_.assign(out_cap_ * channels_, 0.0);
  out_support_.assign(out_cap_ * channels_, 0);
}

std::size_t LowPassFilter::window_support() const { return static_cast<std::size_t>(std::min(n_, n_taps_)); }

std::uint32_t LowPassFilter::window_flags() const {
  std::uint32_t f = 0;
  for (std::int64_t idx = std::max<std::int64_t>(0, n_ - n_taps_); idx < n_; ++idx) {
    f |= flags_[static_cast<std::size_t>(idx % n_taps_)];
  }
  return f;
}

std::int64_t LowPassFilter::time_of(std::int64_t idx) const {
  if (idx < 0) return t0_ns_ + idx * dt_ns_;                     // before the segment: nominal
  if (idx >= n_) return t_last_ns_ + (idx - (n_ - 1)) * dt_ns_;  // after it: nominal
  if (idx >= n_ - n_taps_) {  // slot idx % N, from slot_ = n_ % N (idx is 1 … N samples back)
    std::int64_t j = slot_ - (n_ - idx);
    if (j < 0) j += n_taps_;
    return t_[static_cast<std::size_t>(j)];
  }
  assert(idx == n_ - 1 - n_taps_ && "time of a sample that has left the ring");
  return t_evicted_ns_;
}

std::int64_t LowPassFilter::grid_index(std::int64_t t_ns) const {
  // floor((t − anchor) / interval), remembered with the interval [lo, hi) of times that share it: the
  // window starts advance by one sample per push, so nearly every call falls in the remembered interval
  // and costs no division.
  if (grid_have_ && t_ns >= grid_lo_ns_ && t_ns < grid_hi_ns_) return grid_k_;
  const std::int64_t d = t_ns - config_.output_anchor_ns;
  const std::int64_t k = floor_div(d, interval_ns_);
  const std::int64_t into = d - k * interval_ns_;  // in [0, interval)
  grid_k_ = k;
  grid_lo_ns_ = t_ns - into;
  grid_hi_ns_ = grid_lo_ns_ <= INT64_MAX - interval_ns_ ? grid_lo_ns_ + interval_ns_ : INT64_MAX;
  grid_have_ = true;
  return k;
}

bool LowPassFilter::on_grid(std::int64_t a_ns, std::int64_t b_ns) const {
  if (interval_ns_ == 0) return true;
  // A grid time anchor + k·interval in (a, b]: the window's first sample is the first at or after it.
  const std::int64_t kb = grid_index(b_ns);
  return kb > grid_index(a_ns);
}

void LowPassFilter::consider_window(std::int64_t s, bool trailing) {
  if (!on_grid(time_of(s - 1), time_of(s))) return;
  const std::int64_t lo = std::max<std::int64_t>(s, 0);
  const std::int64_t hi = std::min(s + n_taps_ - 1, n_ - 1);
  if (lo == s && hi == s + n_taps_ - 1) {
    emit(s);
    return;
  }
  if (!config_.emit_edges || (trailing && config_.mode == LowPassMode::kCausal)) {
    ++stats_.windows_dropped;
    return;
  }
  const auto k0 = static_cast<std::size_t>(lo - s), k1 = static_cast<std::size_t>(hi - s + 1);
  const double weight =
      uniform_ ? static_cast<double>(k1 - k0) / static_cast<double>(n_taps_) : prefix_[k1] - prefix_[k0];
  if (weight < config_.min_weight - 1e-12) {
    ++stats_.windows_dropped;
    return;
  }
  emit(s);
}

namespace {
// Σ_i h[i]·x[i][c] for every channel c of rows x[i] (channel-interleaved, `stride` doubles apart). Each
// channel's sum runs over i in order, bit for bit the single-channel loop; the channels side by side let
// the compiler use SIMD across channels and keep independent add chains.
template <std::size_t C>
void weighted_rows_fixed(const double* taps, const double* x, std::size_t len, double* acc_out) {
  double acc[C] = {};
  for (std::size_t i = 0; i < len; ++i) {
    const double h = taps[i];
    const double* r = x + i * C;
    for (std::size_t c = 0; c < C; ++c) acc[c] += h * r[c];
  }
  for (std::size_t c = 0; c < C; ++c) acc_out[c] = acc[c];
}
#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
// The pipeline's channels with AVX2 where the CPU has it: 4 lanes instead of SSE2's 2, the same
// IEEE multiplies and adds in the same order per channel (no FMA: "avx2" does not enable it), so the
// same bits (engine_lowpass_test compares the two).
__attribute__((target("avx2"))) void weighted_rows_pipeline_avx2(const double* taps, const double* x, std::size_t len,
                                                                double* acc_out) {
  constexpr std::size_t C = kLowPassPipelineChannels;
  double acc[C] = {};
  for (std::size_t i = 0; i < len; ++i) {
    const double h = taps[i];
    const double* r = x + i * C;
    for (std::size_t c = 0; c < C; ++c) acc[c] += h * r[c];
  }
  for (std::size_t c = 0; c < C; ++c) acc_out[c] = acc[c];
}
const bool kHaveAvx2 = [] {
  __builtin_cpu_init();  // (this initialiser may run before libgcc's own)
  return __builtin_cpu_supports("avx2") && !std::getenv("AUVGRAV_NO_AVX2");
}();
#else
constexpr bool kHaveAvx2 = false;
void weighted_rows_pipeline_avx2(const double*, const double*, std::size_t, double*) {}
#endif
}  // namespace

/// For tests: whether the output filter's pipeline sweep uses AVX2 (AUVGRAV_NO_AVX2=1: never).
bool lowpass_uses_avx2() { return kHaveAvx2; }

namespace {
void weighted_rows(const double* taps, const double* x, std::size_t len, std::size_t channels, double* acc) {
  switch (channels) {
    case kLowPassPipelineChannels:  // the pipeline's output filter (kOutN)
      if (kHaveAvx2) {
        weighted_rows_pipeline_avx2(taps, x, len, acc);
      } else {
        weighted_rows_fixed<kLowPassPipelineChannels>(taps, x, len, acc);
      }
      return;
    case 22: weighted_rows_fixed<22>(taps, x, len, acc); return;
    case 20: weighted_rows_fixed<20>(taps, x, len, acc); return;
    case 15: weighted_rows_fixed<15>(taps, x, len, acc); return;
    case 8: weighted_rows_fixed<8>(taps, x, len, acc); return;
    case 4: weighted_rows_fixed<4>(taps, x, len, acc); return;
    case 1: weighted_rows_fixed<1>(taps, x, len, acc); return;
    default: break;
  }
  // Other counts: blocks of 4 channels in local accumulators (the same order per channel, bit for bit;
  // accumulating through `acc` itself would store every partial sum, as the compiler cannot prove that
  // acc and x do not alias).
  std::size_t c0 = 0;
  for (; c0 + 4 <= channels; c0 += 4) {
    double a[4] = {};
    for (std::size_t i = 0; i < len; ++i) {
      const double h = taps[i];
      const double* r = x + i * channels + c0;
      for (std::size_t c = 0; c < 4; ++c) a[c] += h * r[c];
    }
    for (std::size_t c = 0; c < 4; ++c) acc[c0 + c] = a[c];
  }
  for (; c0 < channels; ++c0) {
    double a = 0.0;
    for (std::size_t i = 0; i < len; ++i) a += taps[i] * x[i * channels + c0];
    acc[c0] = a;
  }
}
}  // namespace

void LowPassFilter::emit(std::int64_t s) {
  if (ready_count_ >= out_cap_) throw std::logic_error("LowPassFilter: ready-output ring overflow");
  const std::size_t slot = (ready_head_ + ready_count_) % out_cap_;
  const std::int64_t lo = std::max<std::int64_t>(s, 0);
  const std::int64_t hi = std::min(s + n_taps_ - 1, n_ - 1);
  const auto n = static_cast<std::size_t>(n_taps_);
  const auto len = static_cast<std::size_t>(hi - lo + 1);
  const auto k0 = static_cast<std::size_t>(lo - s);
  const auto p0 = static_cast<std::size_t>(lo % n_taps_);
  const bool complete = (len == n);
  const double* taps = design_.taps().data() + k0;
  const double min_w = config_.min_weight - 1e-12;

  LowPassOutput& out = out_[slot];
  double* vals = &out_values_[slot * channels_];
  std::size_t* sup = &out_support_[slot * channels_];
  bool any_nonfinite = false;
  // Complete weighted windows: every channel in one sweep over the rows (channels whose window holds a
  // non-finite value are redone below).
  const bool swept = complete && !uniform_;
  if (swept) weighted_rows(taps, &values_[p0 * channels_], len, channels_, vals);
  for (std::size_t c = 0; c < channels_; ++c) {
    // Mirrored ring of interleaved rows: channel c of the window's samples is x[0], x[C], … x[(len−1)·C].
    const std::size_t C = channels_;
    const double* x = &values_[p0 * C + c];
    if (complete && nonfinite_[c] == 0 && swept) {
      sup[c] = len;
      continue;
    }
    if (complete && nonfinite_[c] == 0) {
      double sum = 0.0;
      if (uniform_) {
        for (std::size_t i = 0; i < len; ++i) sum += x[i * C];  // time order: the plain mean, bit for bit
        vals[c] = sum / static_cast<double>(len);
      } else {
        for (std::size_t i = 0; i < len; ++i) sum += taps[i] * x[i * C];
        vals[c] = sum;  // Σh = 1
      }
      sup[c] = len;
      continue;
    }
    double sx = 0.0, sw = 0.0;
    std::size_t cnt = 0;
    for (std::size_t i = 0; i < len; ++i) {
      if (!std::isfinite(x[i * C])) continue;
      ++cnt;
      if (uniform_) {
        sx += x[i * C];
      } else {
        sx += taps[i] * x[i * C];
        sw += taps[i];
      }
    }
    if (cnt < len) any_nonfinite = true;
    const double wc = uniform_ ? static_cast<double>(cnt) / static_cast<double>(n) : sw;
    if (cnt == 0 || wc < min_w || !(wc > 0.0)) {
      vals[c] = kNaN;
    } else {
      vals[c] = uniform_ ? sx / static_cast<double>(cnt) : sx / sw;  // renormalised truncated window
    }
    sup[c] = cnt;
  }

  std::uint32_t flags = 0;
  {
    // The window's flags: slots p0 … p0 + len − 1 of the ring, in at most two contiguous runs.
    const std::size_t run1 = std::min(len, n - p0);
    for (std::size_t i = 0; i < run1; ++i) flags |= flags_[p0 + i];
    for (std::size_t i = 0; i < len - run1; ++i) flags |= flags_[i];
  }
  if (!complete) flags |= kFlagFilterEdge;
  if (any_nonfinite) flags |= kFlagRejectedInput;

  std::int64_t stamp;
  if (config_.mode == LowPassMode::kCausal) {
    stamp = time_of(s + n_taps_ - 1);
  } else if (n_taps_ % 2 == 1) {
    stamp = time_of(s + (n_taps_ - 1) / 2);
  } else {
    const std::int64_t a = time_of(s + n_taps_ / 2 - 1), b = time_of(s + n_taps_ / 2);
    stamp = a + (b - a) / 2;
  }

  out.t_ns = stamp;
  out.t_first_ns = time_of(lo);
  out.t_last_ns = time_of(hi);
  out.flags = flags;
  out.support = len;
  out.weight =
      complete ? 1.0 : (uniform_ ? static_cast<double>(len) / static_cast<double>(n) : prefix_[k0 + len] - prefix_[k0]);
  out.values = vals;
  out.channel_support = sup;
  ++ready_count_;
  ++(complete ? stats_.outputs : stats_.edge_outputs);
}

void LowPassFilter::end_segment() {
  if (n_ == 0) return;
  for (std::int64_t s = n_ - n_taps_ + 1; s <= n_ - 1; ++s) consider_window(s, true);
  n_ = 0;
  slot_ = 0;
  std::fill(nonfinite_.begin(), nonfinite_.end(), 0);
}

std::size_t LowPassFilter::push(std::int64_t t_ns, const double* values, std::uint32_t flags) {
  assert(values != nullptr);
  if (ready_count_ != 0) throw std::logic_error("LowPassFilter::push: drain the ready outputs with pop() first");
  ready_head_ = 0;
  ++stats_.samples;
  if (n_ > 0) {
    const std::int64_t step = t_ns - t_last_ns_;
    if (step <= 0) {
      ++stats_.resets_backwards;
      end_segment();
    } else if (step > max_gap_ns_) {
      ++stats_.resets_gap;
      end_segment();
    } else if (4 * std::llabs(step - dt_ns_) > dt_ns_) {
      ++stats_.steps_off_nominal;
    }
  }
  const auto n = static_cast<std::size_t>(n_taps_);
  const auto p = static_cast<std::size_t>(slot_);  // n_ % N
  if (n_ == 0) t0_ns_ = t_ns;
  if (n_ >= n_taps_) {  // slot p holds sample n_ − N, which leaves the window
    t_evicted_ns_ = t_[p];
    if (row_nonfinite_[p] != 0) {
      for (std::size_t c = 0; c < channels_; ++c) {
        if (!std::isfinite(values_[p * channels_ + c])) --nonfinite_[c];
      }
    }
  }
  t_[p] = t_ns;
  flags_[p] = flags;
  // The row, mirrored at slot p and p + N; the per-channel counts only for a row that holds a non-finite
  // value (row_nonfinite_ tells the eviction above whether it has to look).
  double* row = &values_[p * channels_];
  std::uint32_t bad_in_row = 0;
  if (channels_ == kLowPassPipelineChannels) {
    // The pipeline's rows: fixed-size copies (no memmove call per row), and the finiteness from the sum,
    // which is finite only if every value is (a NaN or ±inf makes it NaN or ±inf; an overflow to inf
    // makes it count one by one below).
    constexpr std::size_t C = kLowPassPipelineChannels;
    std::memcpy(row, values, C * sizeof(double));
    std::memcpy(row + n * C, values, C * sizeof(double));
    double sum = 0.0;
    for (std::size_t c = 0; c < C; ++c) sum += values[c];
    if (!std::isfinite(sum))
      for (std::size_t c = 0; c < C; ++c) bad_in_row += std::isfinite(values[c]) ? 0u : 1u;
  } else {
    std::copy(values, values + channels_, row);
    std::copy(values, values + channels_, row + n * channels_);
    for (std::size_t c = 0; c < channels_; ++c) bad_in_row += std::isfinite(values[c]) ? 0u : 1u;
  }
  row_nonfinite_[p] = bad_in_row;
  if (bad_in_row != 0) {
    for (std::size_t c = 0; c < channels_; ++c) {
      if (!std::isfinite(values[c])) ++nonfinite_[c];
    }
    stats_.nonfinite_values += bad_in_row;
  }
  t_last_ns_ = t_ns;
  ++n_;
  if (++slot_ == n_taps_) slot_ = 0;
  consider_window(n_ - n_taps_, false);
  return ready_count_;
}

std::size_t LowPassFilter::flush() {
  if (ready_count_ != 0) throw std::logic_error("LowPassFilter::flush: drain the ready outputs with pop() first");
  ready_head_ = 0;
  end_segment();
  return ready_count_;
}

void LowPassFilter::reset() {
  n_ = 0;
  slot_ = 0;
  std::fill(nonfinite_.begin(), nonfinite_.end(), 0);
  ready_head_ = ready_count_ = 0;
}

bool LowPassFilter::pop(LowPassOutput& out) {
  if (ready_count_ == 0) return false;
  out = out_[ready_head_];
  ready_head_ = (ready_head_ + 1) % out_cap_;
  --ready_count_;
  return true;
}

}  // namespace auvgrav::engine
