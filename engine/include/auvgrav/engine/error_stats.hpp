#pragma once
/// @file error_stats.hpp
/// Statistics of an error series e_i = track_i − truth_i, as `auvgrav evaluate` reports them (the CLI
/// converts to mGal at its edge; these functions are unit-agnostic: the results carry the unit of e,
/// and "per day" for the drift).
///
///   n, mean, RMS, std (population, ddof = 0, so RMS² = mean² + std²), max |e| and its time;
///   linear drift: least-squares e = c0 + c1·(t − t_ref), t in days, t_ref = first sample (of any kind),
///     over the samples *not flagged* (ErrorSample::flagged: the caller's choice, `auvgrav evaluate` flags
///     every output carrying a track flag other than kFlagStatic). n_drift samples. Its standard error:
///       σ_iid(c1) = √(RSS/(n − 2) / Σ(t − t̄)²)            (independent residuals, ordinary least squares)
///       ρ = Σ r_k r_{k−1} / Σ r_k²                        (lag-1 autocorrelation of the fit residuals r_k,
///                                                           consecutive samples of the fit in add() order)
///       n_eff = n·(1 − ρ)/(1 + ρ), ρ clamped to [0, 1)    (AR(1) effective sample count; Bayley &
///                                                           Hammersley 1946; von Storch & Zwiers 1999
///                                                           §6.6.8; a negative ρ is taken as 0, never
///                                                           making the σ smaller than σ_iid)
///       σ(c1) = σ_iid(c1)·√(n/n_eff) = σ_iid·√((1 + ρ)/(1 − ρ))
///     A low-passed error series sampled faster than the filter length is strongly autocorrelated, so
///     σ_iid is optimistic by about √(correlation length / spacing); σ(c1) is the honest one. Samples are
///     expected in time order (the lag is between consecutive add() calls). RMS after removing the trend
///     = √(RSS/n_drift), over the same samples;
///   coverage: of the unflagged samples with a finite σ > 0 (ErrorSample::sigma, the track's own 1σ),
///     the fractions with |e| ≤ σ and |e| ≤ 2σ (0.683 and 0.954 for Gaussian errors of that σ) and
///     RMS(e/σ) (1 when σ is right);
///   heading: least-squares e = a0 + a1 sin ψ + a2 cos ψ → amplitude √(a1² + a2²). If the headings do not
///     span both regressors (e.g. only north/south lines: sin ψ constant) the fit drops the regressor with
///     no variance and reports heading_rank = 1 (amplitude = |the other coefficient|); rank 0 (one
///     heading) reports NaN;
///   speed: least-squares e = b0 + b1·(v − v̄) → speed-correlated RMS |b1|·std(v) (std ddof = 0), NaN
///     when the speed does not vary.
///
/// Streaming: ErrorStatsAccumulator keeps only running means and co-moments (Welford 1962; the
/// multivariate update of Pébay 2008, SAND2008-6212), so memory is O(1) and large offsets (e ≈ 1e5 with
/// variations of 1e-3) lose no precision. Non-finite errors are skipped and counted; non-finite heading
/// or speed only leave that sample out of the heading or speed fit.

#include <array>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <vector>

namespace auvgrav::engine {

struct ErrorSample {
  std::int64_t t_ns = 0;                                          ///< time, ns since the Unix epoch
  double error = 0.0;                                             ///< e = track − truth (any unit)
  double heading_rad = std::numeric_limits<double>::quiet_NaN();  ///< ψ, rad (NaN: not in the heading fit)
  double speed_mps = std::numeric_limits<double>::quiet_NaN();    ///< v, m/s (NaN: not in the speed fit)
  double sigma = std::numeric_limits<double>::quiet_NaN();        ///< stated 1σ of e (unit of e; NaN: not in the coverage)
  bool flagged = false;  ///< left out of the drift fit and the coverage (still in mean/RMS/max/heading/speed)
};

struct ErrorStats {
  static constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  std::size_t n = 0;            ///< finite errors used
  std::size_t n_nonfinite = 0;  ///< errors skipped (NaN/Inf)
  double mean = kNaN, rms = kNaN, std = kNaN, max_abs = kNaN;
  std::int64_t t_max_abs_ns = 0;

  // Linear drift over the unflagged samples (needs n_drift ≥ 2 distinct times; σ needs n_drift ≥ 3).
  std::size_t n_drift = 0;                ///< unflagged finite samples in the fit
  std::int64_t t_ref_ns = 0;              ///< time origin of the fit (first sample, flagged or not)
  double drift_intercept = kNaN;          ///< c0, e at t_ref
  double drift_per_day = kNaN;            ///< c1, unit of e per day
  double drift_per_day_sigma = kNaN;      ///< σ(c1) for AR(1) residuals: σ_iid·√(n_drift/n_effective)
  double drift_per_day_sigma_iid = kNaN;  ///< σ(c1) for independent residuals (plain OLS)
  double residual_lag1_corr = kNaN;       ///< ρ of the fit residuals (unclamped; needs n_drift ≥ 3)
  double n_effective = kNaN;              ///< n_drift·(1 − ρ)/(1 + ρ), ρ clamped to [0, 1)
  double rms_detrended = kNaN;            ///< √(RSS/n_drift) after removing c0 + c1 t

  // Coverage of the stated σ over the unflagged samples with a finite σ > 0.
  std::size_t n_coverage = 0;
  double within_1sigma_fraction = kNaN;  ///< fraction with |e| ≤ σ
  double within_2sigma_fraction = kNaN;  ///< fraction with |e| ≤ 2σ
  double sigma_ratio_rms = kNaN;         ///< √(mean (e/σ)²)

  // Heading fit e = a0 + a1 sin ψ + a2 cos ψ.
  std::size_t n_heading = 0;
  int heading_rank = 0;  ///< 2: full fit; 1: one regressor dropped (no variance); 0: none
  double heading_a0 = kNaN, heading_a1_sin = kNaN, heading_a2_cos = kNaN;
  double heading_amplitude = kNaN;  ///< √(a1² + a2²)

  // Speed fit e = b0 + b1 (v − v̄).
  std::size_t n_speed = 0;
  double speed_mean_mps = kNaN, speed_std_mps = kNaN;
  double speed_b0 = kNaN;          ///< e at the mean speed
  double speed_b1_per_mps = kNaN;  ///< b1, unit of e per m/s
  double speed_rms = kNaN;         ///< |b1|·std(v): RMS of the speed-correlated part
};

namespace detail {
/// Running means and co-moments of K variables (Pébay 2008, eq. 3.12 for the pairwise co-moment).
template <std::size_t K>
struct CoMoments {
  std::size_t n = 0;
  std::array<double, K> mean{};
  std::array<std::array<double, K>, K> m2{};  ///< Σ (x_i − x̄)(x_j − x̄)
  void add(const std::array<double, K>& x) {
    ++n;
    std::array<double, K> d{};
    for (std::size_t i = 0; i < K; ++i) d[i] = x[i] - mean[i];
    const double inv_n = 1.0 / static_cast<double>(n);
    for (std::size_t i = 0; i < K; ++i) mean[i] += d[i] * inv_n;
    for (std::size_t i = 0; i < K; ++i)
      for (std::size_t j = 0; j < K; ++j) m2[i][j] += d[i] * (x[j] - mean[j]);
  }
};
}  // namespace detail

class ErrorStatsAccumulator {
 public:
  /// @param t_ns         time, ns since the Unix epoch
  /// @param error        e = track − truth
  /// @param heading_rad  ψ, rad, or NaN to leave the sample out of the heading fit
  /// @param speed_mps    v, m/s, or NaN to leave it out of the speed fit
  /// @param sigma        stated 1σ of the error (unit of e), or NaN to leave it out of the coverage
  /// @param flagged      leave it out of the drift fit and the coverage
  void add(std::int64_t t_ns, double error, double heading_rad = ErrorStats::kNaN, double speed_mps = ErrorStats::kNaN,
           double sigma = ErrorStats::kNaN, bool flagged = false);
  void add(const ErrorSample& s) { add(s.t_ns, s.error, s.heading_rad, s.speed_mps, s.sigma, s.flagged); }
  /// The statistics of everything added so far.
  ErrorStats result() const;
  std::size_t count() const { return te_.n; }

 private:
  std::size_t n_nonfinite_ = 0;
  bool have_ref_ = false;
  std::int64_t t_ref_ns_ = 0;
  double max_abs_ = -1.0;
  std::int64_t t_max_abs_ns_ = 0;
  detail::CoMoments<2> te_;   // (t_day, e), every finite sample
  detail::CoMoments<2> td_;   // (t_day, e), the unflagged ones (drift fit)
  detail::CoMoments<4> lag_;  // (t_k, e_k, t_{k−1}, e_{k−1}) over consecutive unflagged samples
  bool have_prev_ = false;
  double prev_t_day_ = 0.0, prev_e_ = 0.0;
  std::size_t n_cov_ = 0, n_within1_ = 0, n_within2_ = 0;
  double sum_z2_ = 0.0;
  detail::CoMoments<3> hsc_;  // (e, sin ψ, cos ψ)
  detail::CoMoments<2> ve_;   // (v, e)
};

/// Batch form of the same.
ErrorStats compute_error_stats(const std::vector<ErrorSample>& samples);

}  // namespace auvgrav::engine
