// Error statistics for `auvgrav evaluate` (engine/error_stats.hpp): hand-computed small series, known
// drift / heading / speed signals recovered (exactly without noise, within stated σ-based tolerances with
// noise), rank-deficient heading sets, large offsets, non-finite input, streaming = batch; the drift σ for
// AR(1) residuals against Monte-Carlo scatter, flagged samples out of the drift, coverage of a stated σ.
#include "auvgrav/engine/error_stats.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include "auvgrav/models/conventions.hpp"

using namespace auvgrav::engine;
using auvgrav::kNsPerSecond;
using auvgrav::kPi;

namespace {
constexpr std::int64_t kT0 = 1'700'000'000LL * kNsPerSecond;
constexpr std::int64_t kHour = 3600 * kNsPerSecond;
}  // namespace

// e = {1, −2, 3, −4}: mean −0.5, RMS √(30/4) = 2.7386…, std (ddof 0) √(7.5 − 0.25) = 2.6926…, max 4 at the
// fourth sample.
TEST(ErrorStats, SmallSeriesByHand) {
  ErrorStatsAccumulator acc;
  const double e[] = {1.0, -2.0, 3.0, -4.0};
  for (int i = 0; i < 4; ++i) acc.add(kT0 + i * kHour, e[i]);
  const ErrorStats s = acc.result();
  EXPECT_EQ(s.n, 4u);
  EXPECT_NEAR(s.mean, -0.5, 1e-15);
  EXPECT_NEAR(s.rms, std::sqrt(7.5), 1e-15);
  EXPECT_NEAR(s.std, std::sqrt(7.25), 1e-15);
  EXPECT_EQ(s.max_abs, 4.0);
  EXPECT_EQ(s.t_max_abs_ns, kT0 + 3 * kHour);
  EXPECT_EQ(s.t_ref_ns, kT0);
  // Least squares on t = 0, 1, 2, 3 h: S_te = Σ(t − t̄)(e − ē) = −5, S_tt = 5 → slope −1 per hour
  // = −24 per day, intercept ē − slope·t̄ = 1; RSS = S_ee − S_te²/S_tt = 29 − 5 = 24 → detrended RMS √6,
  // σ(slope) = √(24/2/5) per hour.
  EXPECT_NEAR(s.drift_per_day, -24.0, 1e-12);
  EXPECT_NEAR(s.drift_intercept, 1.0, 1e-12);
  EXPECT_NEAR(s.rms_detrended, std::sqrt(6.0), 1e-12);
  EXPECT_NEAR(s.drift_per_day_sigma_iid, std::sqrt(2.4) * 24.0, 1e-11);
  // Residuals r = e − (1 − t) = {0, −2, 4, −2}: Σ r_k r_{k−1} = 0 − 8 − 8 = −16, ρ = −16/24 = −2/3. A
  // negative ρ counts as 0 (n_eff = n): the σ is never made smaller than the independent one.
  EXPECT_EQ(s.n_drift, 4u);
  EXPECT_NEAR(s.residual_lag1_corr, -2.0 / 3.0, 1e-12);
  EXPECT_NEAR(s.n_effective, 4.0, 1e-12);
  EXPECT_NEAR(s.drift_per_day_sigma, s.drift_per_day_sigma_iid, 1e-12);
  EXPECT_EQ(s.n_coverage, 0u);  // no σ given
  EXPECT_TRUE(std::isnan(s.within_1sigma_fraction));
  // No heading or speed given.
  EXPECT_EQ(s.n_heading, 0u);
  EXPECT_EQ(s.heading_rank, 0);
  EXPECT_TRUE(std::isnan(s.heading_amplitude));
  EXPECT_TRUE(std::isnan(s.speed_rms));
}

TEST(ErrorStats, EmptyAndSingleSample) {
  ErrorStatsAccumulator acc;
  ErrorStats s = acc.result();
  EXPECT_EQ(s.n, 0u);
  EXPECT_TRUE(std::isnan(s.mean));
  acc.add(kT0, 0.7, 0.0, 1.5);
  s = acc.result();
  EXPECT_EQ(s.n, 1u);
  EXPECT_EQ(s.mean, 0.7);
  EXPECT_EQ(s.rms, 0.7);
  EXPECT_EQ(s.std, 0.0);
  EXPECT_TRUE(std::isnan(s.drift_per_day));  // one time: no slope
  EXPECT_EQ(s.heading_rank, 0);
  EXPECT_TRUE(std::isnan(s.speed_rms));
}

// e = 0.3 + 0.8·t[day] exactly: the fit returns it, the detrended RMS is 0. With white noise σ = 0.1 the
// slope lies within 4 of its reported σ, and that σ matches σ_noise/√S_tt within 10 %.
TEST(ErrorStats, LinearDriftRecovered) {
  const int n = 1000;
  const double dt_day = 10.0 / n;
  {
    ErrorStatsAccumulator acc;
    for (int i = 0; i < n; ++i)
      acc.add(kT0 + static_cast<std::int64_t>(i) * 864 * kNsPerSecond, 0.3 + 0.8 * i * dt_day);
    const ErrorStats s = acc.result();
    EXPECT_NEAR(s.drift_per_day, 0.8, 1e-12);
    EXPECT_NEAR(s.drift_intercept, 0.3, 1e-12);
    EXPECT_NEAR(s.rms_detrended, 0.0, 1e-12);
    EXPECT_NEAR(s.drift_per_day_sigma, 0.0, 1e-12);
    EXPECT_NEAR(s.mean, 0.3 + 0.8 * 0.5 * (n - 1) * dt_day, 1e-12);
  }
  std::mt19937_64 rng(7);
  std::normal_distribution<double> noise(0.0, 0.1);
  ErrorStatsAccumulator acc;
  double stt = 0.0;
  const double tbar = 0.5 * (n - 1) * dt_day;
  for (int i = 0; i < n; ++i) {
    acc.add(kT0 + static_cast<std::int64_t>(i) * 864 * kNsPerSecond, 0.3 + 0.8 * i * dt_day + noise(rng));
    stt += (i * dt_day - tbar) * (i * dt_day - tbar);
  }
  const ErrorStats s = acc.result();
  EXPECT_NEAR(s.drift_per_day, 0.8, 4.0 * s.drift_per_day_sigma);
  EXPECT_NEAR(s.drift_per_day_sigma_iid, 0.1 / std::sqrt(stt), 0.1 * 0.1 / std::sqrt(stt));
  // White residuals: ρ ≈ 0 within 4/√n, so the AR(1) σ stays within a factor √((1+ρ)/(1−ρ)) ≤ 1.14.
  EXPECT_NEAR(s.residual_lag1_corr, 0.0, 4.0 / std::sqrt(n));
  EXPECT_GE(s.drift_per_day_sigma, s.drift_per_day_sigma_iid);
  EXPECT_LE(s.drift_per_day_sigma, 1.14 * s.drift_per_day_sigma_iid);
  EXPECT_NEAR(s.rms_detrended, 0.1, 0.01);
  EXPECT_GT(s.rms, s.rms_detrended);  // the trend is part of the raw RMS
}

// e = 0.1 + 0.3 sin ψ + 0.4 cos ψ: amplitude 0.5, exactly without noise; with noise σ = 0.2 over 2000
// random headings each coefficient has σ ≈ 0.2·√(2/2000) = 0.0063: amplitude within 0.03 (≈ 5σ).
TEST(ErrorStats, HeadingAmplitudeRecovered) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> heading(0.0, 2.0 * kPi);
  std::normal_distribution<double> noise(0.0, 0.2);
  ErrorStatsAccumulator exact, noisy;
  for (int i = 0; i < 2000; ++i) {
    const double psi = heading(rng);
    const double e = 0.1 + 0.3 * std::sin(psi) + 0.4 * std::cos(psi);
    exact.add(kT0 + i * kNsPerSecond, e, psi);
    noisy.add(kT0 + i * kNsPerSecond, e + noise(rng), psi);
  }
  const ErrorStats s = exact.result();
  EXPECT_EQ(s.heading_rank, 2);
  EXPECT_EQ(s.n_heading, 2000u);
  EXPECT_NEAR(s.heading_a0, 0.1, 1e-12);
  EXPECT_NEAR(s.heading_a1_sin, 0.3, 1e-12);
  EXPECT_NEAR(s.heading_a2_cos, 0.4, 1e-12);
  EXPECT_NEAR(s.heading_amplitude, 0.5, 1e-12);
  const ErrorStats t = noisy.result();
  EXPECT_NEAR(t.heading_amplitude, 0.5, 0.03);
  EXPECT_NEAR(t.heading_a0, 0.1, 0.03);
  // A heading-independent error has (nearly) no heading amplitude: ≲ 3σ·√2 of pure noise.
  ErrorStatsAccumulator flat;
  std::mt19937_64 rng2(12);
  for (int i = 0; i < 2000; ++i) flat.add(kT0 + i * kNsPerSecond, 0.1 + noise(rng2), heading(rng2));
  EXPECT_LT(flat.result().heading_amplitude, 0.03);
}

// Lawnmower lines north/south only (ψ = 0, π): sin ψ has no variance, so only a2 is fitted (rank 1);
// east/west only: only a1. One heading: nothing (rank 0, NaN).
TEST(ErrorStats, HeadingFitWithTwoOppositeOrOneHeading) {
  ErrorStatsAccumulator ns, ew, one;
  for (int i = 0; i < 200; ++i) {
    const double psi_ns = (i / 20) % 2 == 0 ? 0.0 : kPi;
    ns.add(kT0 + i * kNsPerSecond, 0.2 + 0.25 * std::cos(psi_ns), psi_ns);
    const double psi_ew = (i / 20) % 2 == 0 ? 0.5 * kPi : 1.5 * kPi;
    ew.add(kT0 + i * kNsPerSecond, -0.1 + 0.15 * std::sin(psi_ew), psi_ew);
    one.add(kT0 + i * kNsPerSecond, 0.3 + 1e-3 * i, 1.0);
  }
  const ErrorStats a = ns.result(), b = ew.result(), c = one.result();
  EXPECT_EQ(a.heading_rank, 1);
  EXPECT_NEAR(a.heading_a2_cos, 0.25, 1e-12);
  EXPECT_EQ(a.heading_a1_sin, 0.0);
  EXPECT_NEAR(a.heading_amplitude, 0.25, 1e-12);
  EXPECT_NEAR(a.heading_a0, 0.2, 1e-12);
  EXPECT_EQ(b.heading_rank, 1);
  EXPECT_NEAR(b.heading_a1_sin, 0.15, 1e-12);
  EXPECT_NEAR(b.heading_amplitude, 0.15, 1e-12);
  EXPECT_EQ(c.heading_rank, 0);
  EXPECT_TRUE(std::isnan(c.heading_amplitude));
}

// e = 0.2 + 0.05 (v − v̄) + noise-free: b1 = 0.05, speed RMS = 0.05·std(v); constant speed: NaN.
TEST(ErrorStats, SpeedCorrelatedPartRecovered) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> speed(1.0, 2.0);
  std::vector<double> v(5000);
  double vbar = 0.0;
  for (auto& x : v) vbar += (x = speed(rng));
  vbar /= static_cast<double>(v.size());
  double svv = 0.0;
  for (double x : v) svv += (x - vbar) * (x - vbar);
  const double v_std = std::sqrt(svv / static_cast<double>(v.size()));
  ErrorStatsAccumulator acc, constant;
  for (std::size_t i = 0; i < v.size(); ++i) {
    acc.add(kT0 + static_cast<std::int64_t>(i) * kNsPerSecond, 0.2 + 0.05 * (v[i] - vbar), ErrorStats::kNaN, v[i]);
    constant.add(kT0 + static_cast<std::int64_t>(i) * kNsPerSecond, 0.2 + 0.01 * std::sin(0.1 * static_cast<double>(i)),
                 ErrorStats::kNaN, 1.5);
  }
  const ErrorStats s = acc.result();
  EXPECT_EQ(s.n_speed, v.size());
  EXPECT_NEAR(s.speed_b1_per_mps, 0.05, 1e-12);
  EXPECT_NEAR(s.speed_mean_mps, vbar, 1e-12);
  EXPECT_NEAR(s.speed_std_mps, v_std, 1e-12);
  EXPECT_NEAR(s.speed_rms, 0.05 * v_std, 1e-12);
  EXPECT_NEAR(s.speed_b0, 0.2, 1e-12);
  EXPECT_NEAR(v_std, 1.0 / std::sqrt(12.0), 0.01);  // uniform on [1, 2]
  const ErrorStats c = constant.result();
  EXPECT_TRUE(std::isnan(c.speed_rms));
  EXPECT_EQ(c.speed_std_mps, 0.0);
}

// Welford's update keeps precision with a large offset: e = 1e5 + 1e-3·(±1) has std 1e-3 to 1e-9.
TEST(ErrorStats, LargeOffsetKeepsPrecision) {
  ErrorStatsAccumulator acc;
  for (int i = 0; i < 100000; ++i) acc.add(kT0 + i * kNsPerSecond, 1e5 + (i % 2 == 0 ? 1e-3 : -1e-3));
  const ErrorStats s = acc.result();
  EXPECT_NEAR(s.std, 1e-3, 1e-9);
  EXPECT_NEAR(s.mean, 1e5, 1e-9);
  EXPECT_NEAR(s.drift_per_day, 0.0, 1e-6);
  // The lag-1 sum is formed from centred co-moments too: alternating residuals give ρ = −1 exactly
  // (−(n−1)/n), not a cancellation of 1e10-sized sums.
  EXPECT_NEAR(s.residual_lag1_corr, -1.0, 1e-4);
}

namespace {
// e_k = c1·t_k + a_k with AR(1) a_k = ρ a_{k−1} + w_k, w ~ N(0, s_w²), started in its stationary state.
std::vector<ErrorSample> ar1_series(std::mt19937_64& rng, int n, double rho, double slope_per_day,
                                    std::int64_t step_ns) {
  std::normal_distribution<double> w(0.0, 0.1);
  std::vector<ErrorSample> out;
  double a = w(rng) / std::sqrt(1.0 - rho * rho);
  for (int k = 0; k < n; ++k) {
    if (k > 0) a = rho * a + w(rng);
    ErrorSample s;
    s.t_ns = kT0 + k * step_ns;
    s.error = slope_per_day * static_cast<double>(k * step_ns) / 86400e9 + a;
    out.push_back(s);
  }
  return out;
}
}  // namespace

// AR(1) residuals of known ρ = 0.8: n_eff = n·(1 − ρ)/(1 + ρ) = n/9. The estimate ρ̂ has a standard error
// √((1 − ρ²)/n) = 0.0042 at n = 20 000; d(n_eff/n)/dρ = −2/(1 + ρ)² = −0.62, so n_eff/n is within ±0.012
// (≈ 4.6σ) of 1/9 and ρ̂ within ±0.02. Same seed, same figures: the tolerance is statistical, not tuned.
TEST(ErrorStats, Ar1ResidualsGiveTheEffectiveSampleCount) {
  std::mt19937_64 rng(20240518);
  const int n = 20000;
  const double rho = 0.8;
  const ErrorStats s = compute_error_stats(ar1_series(rng, n, rho, 0.5, 10 * kNsPerSecond));
  EXPECT_EQ(s.n_drift, static_cast<std::size_t>(n));
  EXPECT_NEAR(s.residual_lag1_corr, rho, 0.02);
  EXPECT_NEAR(s.n_effective / n, (1.0 - rho) / (1.0 + rho), 0.012);
  // σ = σ_iid·√(n/n_eff): ×3 for ρ = 0.8.
  EXPECT_NEAR(s.drift_per_day_sigma / s.drift_per_day_sigma_iid, std::sqrt(n / s.n_effective), 1e-9);
  EXPECT_NEAR(s.drift_per_day_sigma / s.drift_per_day_sigma_iid, 3.0, 0.2);
}

// The point of the correction: over 400 realisations (n = 1000, ρ = 0.8) the scatter of the fitted slope
// matches the mean AR(1) σ within ±20 % (the scatter's own relative error is 1/√(2·400) = 3.5 %, the
// AR(1) large-n formula a few % at n/n_eff = 9), while the independent-residual σ is about 3× too small.
TEST(ErrorStats, Ar1SigmaMatchesTheScatterOfTheSlope) {
  std::mt19937_64 rng(99);
  const int runs = 400, n = 1000;
  const double slope = 0.5;
  double sum_d = 0, sum_d2 = 0, sum_sigma = 0, sum_sigma_iid = 0;
  for (int r = 0; r < runs; ++r) {
    const ErrorStats s = compute_error_stats(ar1_series(rng, n, 0.8, slope, 60 * kNsPerSecond));
    const double d = s.drift_per_day - slope;
    sum_d += d;
    sum_d2 += d * d;
    sum_sigma += s.drift_per_day_sigma;
    sum_sigma_iid += s.drift_per_day_sigma_iid;
  }
  const double mean_d = sum_d / runs;
  const double scatter = std::sqrt(sum_d2 / runs - mean_d * mean_d);
  const double sigma = sum_sigma / runs, sigma_iid = sum_sigma_iid / runs;
  EXPECT_NEAR(sigma / scatter, 1.0, 0.2);
  EXPECT_LT(sigma_iid / scatter, 0.5);
  EXPECT_NEAR(mean_d, 0.0, 4.0 * scatter / std::sqrt(runs));  // unbiased
}

// Flagged samples with a huge error (+1000, and a ramp of 1e4 per day on them) leave the drift fit, its σ,
// ρ and the coverage exactly as without them; they are still in the mean, RMS and max.
TEST(ErrorStats, FlaggedSamplesDoNotMoveTheDrift) {
  std::mt19937_64 rng(5);
  const std::vector<ErrorSample> clean = ar1_series(rng, 3000, 0.5, 0.8, 10 * kNsPerSecond);
  ErrorStatsAccumulator only_clean, mixed;
  std::size_t n_flagged = 0;
  for (std::size_t k = 0; k < clean.size(); ++k) {
    ErrorSample s = clean[k];
    s.sigma = 0.1;
    only_clean.add(s);
    mixed.add(s);
    if (k % 3 == 1) {  // a flagged output between two clean ones
      ErrorSample f = s;
      f.t_ns += 5 * kNsPerSecond;
      f.error = 1000.0 + 1e4 * static_cast<double>(f.t_ns - kT0) / 86400e9;
      f.flagged = true;
      mixed.add(f);
      ++n_flagged;
    }
  }
  const ErrorStats a = only_clean.result(), b = mixed.result();
  EXPECT_EQ(b.n, a.n + n_flagged);
  EXPECT_EQ(b.n_drift, a.n_drift);
  EXPECT_EQ(b.drift_per_day, a.drift_per_day);
  EXPECT_EQ(b.drift_per_day_sigma, a.drift_per_day_sigma);
  EXPECT_EQ(b.residual_lag1_corr, a.residual_lag1_corr);
  EXPECT_EQ(b.rms_detrended, a.rms_detrended);
  EXPECT_EQ(b.n_coverage, a.n_coverage);
  EXPECT_EQ(b.within_2sigma_fraction, a.within_2sigma_fraction);
  EXPECT_NEAR(a.drift_per_day, 0.8, 4.0 * a.drift_per_day_sigma);
  EXPECT_GT(b.mean, 300.0);  // the flagged errors are in the mean (a third of the samples at ~1000)
  EXPECT_GT(b.max_abs, 1000.0);
}

// Gaussian errors with their correct, varying σ: the fractions within 1σ and 2σ are 0.6827 and 0.9545
// (erf(1/√2), erf(√2)) within 4 binomial standard errors √(p(1 − p)/n) at n = 10 000 (±0.019, ±0.0083);
// RMS(e/σ) = 1 within 4·√(1/(2n)) = ±0.028. With σ stated at half the truth, the 1σ fraction is
// erf(0.5/√2) = 0.3829 and RMS(e/σ) = 2. Non-finite and non-positive σ and flagged samples are not counted.
TEST(ErrorStats, CoverageOfGaussianErrorsWithTheirSigma) {
  std::mt19937_64 rng(683);
  std::normal_distribution<double> z(0.0, 1.0);
  std::uniform_real_distribution<double> sig(0.05, 2.0);
  const int n = 10000;
  ErrorStatsAccumulator right, half;
  for (int k = 0; k < n; ++k) {
    const double sigma = sig(rng), e = sigma * z(rng);
    const std::int64_t t = kT0 + k * 10 * kNsPerSecond;
    right.add(t, e, ErrorStats::kNaN, ErrorStats::kNaN, sigma);
    half.add(t, e, ErrorStats::kNaN, ErrorStats::kNaN, 0.5 * sigma);
  }
  right.add(kT0 + n * 10 * kNsPerSecond, 50.0, ErrorStats::kNaN, ErrorStats::kNaN, 1.0, /*flagged=*/true);
  right.add(kT0 + (n + 1) * 10 * kNsPerSecond, 50.0, ErrorStats::kNaN, ErrorStats::kNaN, ErrorStats::kNaN);
  right.add(kT0 + (n + 2) * 10 * kNsPerSecond, 50.0, ErrorStats::kNaN, ErrorStats::kNaN, 0.0);
  const ErrorStats r = right.result(), h = half.result();
  const auto binomial_tol = [&](double p) { return 4.0 * std::sqrt(p * (1.0 - p) / n); };
  EXPECT_EQ(r.n_coverage, static_cast<std::size_t>(n));
  EXPECT_NEAR(r.within_1sigma_fraction, 0.6827, binomial_tol(0.6827));
  EXPECT_NEAR(r.within_2sigma_fraction, 0.9545, binomial_tol(0.9545));
  EXPECT_NEAR(r.sigma_ratio_rms, 1.0, 4.0 * std::sqrt(0.5 / n));
  EXPECT_NEAR(h.within_1sigma_fraction, 0.3829, binomial_tol(0.3829));
  EXPECT_NEAR(h.within_2sigma_fraction, 0.6827, binomial_tol(0.6827));
  EXPECT_NEAR(h.sigma_ratio_rms, 2.0, 8.0 * std::sqrt(0.5 / n));
}

TEST(ErrorStats, NonFiniteErrorsAreSkippedAndCounted) {
  ErrorStatsAccumulator acc;
  acc.add(kT0, 1.0, 0.0, 1.0);
  acc.add(kT0 + kHour, std::nan(""), 1.0, 1.0);
  acc.add(kT0 + 2 * kHour, INFINITY, 1.0, 1.0);
  acc.add(kT0 + 3 * kHour, 3.0, std::nan(""), 2.0);  // error used; heading left out
  const ErrorStats s = acc.result();
  EXPECT_EQ(s.n, 2u);
  EXPECT_EQ(s.n_nonfinite, 2u);
  EXPECT_EQ(s.mean, 2.0);
  EXPECT_EQ(s.n_heading, 1u);
  EXPECT_EQ(s.n_speed, 2u);
  EXPECT_NEAR(s.speed_b1_per_mps, 2.0, 1e-12);
  EXPECT_NEAR(s.drift_per_day, 2.0 / (3.0 / 24.0), 1e-9);
}

TEST(ErrorStats, BatchEqualsStreaming) {
  std::vector<ErrorSample> samples;
  ErrorStatsAccumulator acc;
  for (int i = 0; i < 500; ++i) {
    ErrorSample s{kT0 + i * 60 * kNsPerSecond, 0.01 * i + std::sin(0.3 * i), 0.01 * i, 1.0 + 0.001 * i};
    samples.push_back(s);
    acc.add(s);
  }
  const ErrorStats a = compute_error_stats(samples), b = acc.result();
  EXPECT_EQ(a.n, b.n);
  EXPECT_EQ(a.rms, b.rms);
  EXPECT_EQ(a.drift_per_day, b.drift_per_day);
  EXPECT_EQ(a.heading_amplitude, b.heading_amplitude);
  EXPECT_EQ(a.speed_rms, b.speed_rms);
  EXPECT_EQ(acc.count(), 500u);
}
