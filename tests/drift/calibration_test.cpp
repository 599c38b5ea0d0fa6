// Sensor-error calibration fit (drift/calibration.hpp; physics.md §5). Synthetic observations are
// generated here directly from the model formula with seeded Gaussian noise; the library is never
// used to make its own test data. Tolerances are in the parameters' units (mGal, mGal/day, mGal/K).

#include "auvgrav/drift/calibration.hpp"

#include "../../drift/src/calibration_residuals.hpp"  // private functors, for GradientChecker
#include "auvgrav/models/conventions.hpp"

#include <Eigen/Cholesky>
#include <ceres/gradient_checker.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <memory>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

using namespace auvgrav;
using namespace auvgrav::drift;
using Obs = CalibrationObservation;

namespace {

constexpr std::int64_t kT0 = 1'709'251'200LL * kNsPerSecond;  // 2024-03-01T00:00:00Z
constexpr double kDayNs = 86400.0e9;

/// The model of physics.md §5 written out independently of the library, in mGal.
struct Truth {
  double b0_mgal = 0, b1_mgal_per_day = 0, c_mgal_per_K = 0, d_mgal_per_Kps = 0, a_mgal = 0, tau_day = 1;
  double t_ref_degC = 20.0;
  std::int64_t t0_ns = kT0;
  double error_mgal(std::int64_t t_ns, double temp_degC, double rate_Kps) const {
    const double dt = static_cast<double>(t_ns - t0_ns) / kDayNs;
    return b0_mgal + b1_mgal_per_day * dt + c_mgal_per_K * (temp_degC - t_ref_degC) + d_mgal_per_Kps * rate_Kps +
           a_mgal * (1.0 - std::exp(-dt / tau_day));
  }
};

/// Temperature history: 20 degC + a daily cycle (amplitude amp_daily) + a slower wander; and its rate.
struct TempProfile {
  double amp_daily = 1.0, amp_slow = 0.0, period_slow_day = 3.3;
  double temp(double dt_day) const {
    return 20.0 + amp_daily * std::sin(2 * kPi * dt_day) + amp_slow * std::sin(2 * kPi * dt_day / period_slow_day + 0.4);
  }
  double rate_Kps(double dt_day) const {
    return (amp_daily * 2 * kPi * std::cos(2 * kPi * dt_day) +
            amp_slow * 2 * kPi / period_slow_day * std::cos(2 * kPi * dt_day / period_slow_day + 0.4)) /
           86400.0;
  }
};

/// n observations every step_s from kT0, noise sigma_mgal, seeded.
std::vector<Obs> make_series(const Truth& truth, const TempProfile& tp, int n, double step_s, double sigma_mgal,
                             unsigned seed, Obs::Source source = Obs::Source::kBench) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> noise(0.0, sigma_mgal);
  std::vector<Obs> out;
  for (int i = 0; i < n; ++i) {
    Obs o;
    o.t_ns = kT0 + static_cast<std::int64_t>(std::llround(i * step_s * 1e9));
    const double dt = static_cast<double>(o.t_ns - kT0) / kDayNs;
    o.temp_degC = tp.temp(dt);
    o.dtemp_dt_Kps = tp.rate_Kps(dt);
    o.error_mps2 = mps2_from_mgal(truth.error_mgal(o.t_ns, o.temp_degC, o.dtemp_dt_Kps) + noise(rng));
    o.sigma_mps2 = mps2_from_mgal(sigma_mgal);
    o.source = source;
    out.push_back(o);
  }
  return out;
}

double mgal(const CalibrationModel& m, Parameter p) { return mgal_from_mps2(m.parameter(p).value); }
double sigma_mgal(const CalibrationModel& m, Parameter p) { return mgal_from_mps2(m.parameter(p).sigma); }

bool has_warning(const CalibrationModel& m, const std::string& start, const std::string& contains = "") {
  for (const auto& w : m.warnings())
    if (w.rfind(start, 0) == 0 && w.find(contains) != std::string::npos) return true;
  return false;
}

std::string all_warnings(const CalibrationModel& m) {
  std::string s;
  for (const auto& w : m.warnings()) s += w + "\n";
  return s;
}

}  // namespace

// ---------------------------------------------------------------------------------------------------
// Recovery of known parameters: the full model (b0, b1, c, d, a, τ), 50 seeds. Each estimate within
// 4σ of the truth for every seed; the reported σ within a factor 1.5 of the Monte-Carlo scatter; the
// propagated σ of the correction at one epoch likewise (GTSAM-style scatter vs predicted covariance).
TEST(Calibration, RecoversFullModelAndSigmaMatchesScatter) {
  Truth truth;
  truth.b0_mgal = 2.0, truth.b1_mgal_per_day = 0.8, truth.c_mgal_per_K = 1.0, truth.d_mgal_per_Kps = 600.0;
  truth.a_mgal = -3.0, truth.tau_day = 0.7;
  TempProfile tp;
  tp.amp_slow = 0.5;
  FitOptions opt;
  opt.thermal_rate = true;
  opt.settling = true;
  opt.t_ref_degC = truth.t_ref_degC;
  const double truth_si[kNumParameters] = {mps2_from_mgal(truth.b0_mgal), mps2_from_mgal(truth.b1_mgal_per_day),
                                           mps2_from_mgal(truth.c_mgal_per_K), mps2_from_mgal(truth.d_mgal_per_Kps),
                                           mps2_from_mgal(truth.a_mgal), truth.tau_day};
  const int kSeeds = 50;
  const std::int64_t t_probe = kT0 + static_cast<std::int64_t>(4.3 * kDayNs);
  const double T_probe = 21.2, rate_probe = 3e-5;
  double sum_err[kNumParameters] = {}, sum_err2[kNumParameters] = {}, sum_sigma[kNumParameters] = {};
  double sum_corr = 0, sum_corr2 = 0, sum_corr_sigma = 0;
  for (int s = 0; s < kSeeds; ++s) {
    // 5 days of 10-min values, 0.05 mGal noise.
    const auto obs = make_series(truth, tp, 720, 600.0, 0.05, 1000u + static_cast<unsigned>(s));
    const CalibrationModel m = fit_calibration(obs, opt);
    ASSERT_TRUE(m.warnings().empty()) << "seed " << s << ":\n" << all_warnings(m);
    for (Parameter p : kAllParameters) {
      const auto e = m.parameter(p);
      const int k = static_cast<int>(p);
      ASSERT_TRUE(e.estimated) << parameter_name(p);
      ASSERT_GT(e.sigma, 0.0) << parameter_name(p);
      const double err = e.value - truth_si[k];
      EXPECT_LT(std::abs(err), 4.0 * e.sigma) << "seed " << s << " " << parameter_name(p) << " = " << e.value
                                              << " truth " << truth_si[k] << " sigma " << e.sigma;
      sum_err[k] += err, sum_err2[k] += err * err, sum_sigma[k] += e.sigma;
    }
    const double corr_err = mgal_from_mps2(m.error_mps2(t_probe, T_probe, rate_probe)) -
                            truth.error_mgal(t_probe, T_probe, rate_probe);
    sum_corr += corr_err, sum_corr2 += corr_err * corr_err;
    sum_corr_sigma += mgal_from_mps2(m.sigma_mps2(t_probe, T_probe, rate_probe));
  }
  for (Parameter p : kAllParameters) {
    const int k = static_cast<int>(p);
    const double mean = sum_err[k] / kSeeds;
    const double scatter = std::sqrt((sum_err2[k] - kSeeds * mean * mean) / (kSeeds - 1));
    const double predicted = sum_sigma[k] / kSeeds;
    const double ratio = predicted / scatter;
    std::printf("  %-3s  mean error %+.3g  scatter %.3g  mean sigma %.3g  sigma/scatter %.3f  (%s)\n",
                std::string(parameter_name(p)).c_str(), mean, scatter, predicted, ratio,
                std::string(parameter_unit(p)).c_str());
    EXPECT_GT(ratio, 1.0 / 1.5) << parameter_name(p);
    EXPECT_LT(ratio, 1.5) << parameter_name(p);
    EXPECT_LT(std::abs(mean), 4.0 * predicted / std::sqrt(kSeeds)) << parameter_name(p) << " is biased";
  }
  const double cm = sum_corr / kSeeds;
  const double c_scatter = std::sqrt((sum_corr2 - kSeeds * cm * cm) / (kSeeds - 1));
  const double c_ratio = (sum_corr_sigma / kSeeds) / c_scatter;
  std::printf("  correction at probe: scatter %.3g mGal, mean sigma_mps2 %.3g mGal, ratio %.3f\n", c_scatter,
              sum_corr_sigma / kSeeds, c_ratio);
  EXPECT_GT(c_ratio, 1.0 / 1.5);
  EXPECT_LT(c_ratio, 1.5);
}

// A 72-h bench run: 60-s averages, a 2 degC (peak to peak) daily temperature cycle, drift 0.8 mGal/day,
// c = 1 mGal/K, 0.1 mGal noise per average. The drift comes back within 0.02 mGal/day.
TEST(Calibration, Bench72h) {
  Truth truth;
  truth.b0_mgal = 5.0, truth.b1_mgal_per_day = 0.8, truth.c_mgal_per_K = 1.0;
  TempProfile tp;  // 20 ± 1 degC daily
  const auto obs = make_series(truth, tp, 72 * 60, 60.0, 0.1, 7u);
  const CalibrationModel m = fit_calibration(obs, FitOptions{});
  EXPECT_TRUE(m.warnings().empty()) << all_warnings(m);
  std::printf("  bench: b1 %.5f ± %.5f mGal/day, c %.5f ± %.5f mGal/K, b0 %.4f mGal (T_ref %.4f), rms %.4f mGal\n",
              mgal(m, Parameter::kB1), sigma_mgal(m, Parameter::kB1), mgal(m, Parameter::kC),
              sigma_mgal(m, Parameter::kC), mgal(m, Parameter::kB0), m.t_ref_degC(), mgal_from_mps2(m.residual_rms_mps2()));
  EXPECT_NEAR(mgal(m, Parameter::kB1), 0.8, 0.02);
  EXPECT_NEAR(mgal(m, Parameter::kC), 1.0, 0.02);
  EXPECT_LT(sigma_mgal(m, Parameter::kB1), 0.01);
  // T_ref defaults to the mean temperature, and b0 refers to it.
  double tsum = 0;
  for (const auto& o : obs) tsum += o.temp_degC;
  EXPECT_DOUBLE_EQ(m.t_ref_degC(), tsum / static_cast<double>(obs.size()));
  EXPECT_NEAR(mgal(m, Parameter::kB0), truth.b0_mgal + truth.c_mgal_per_K * (m.t_ref_degC() - truth.t_ref_degC), 0.03);
  EXPECT_EQ(m.t0_ns(), kT0);
  EXPECT_FALSE(m.parameter(Parameter::kD).estimated);
  EXPECT_FALSE(m.parameter(Parameter::kA).estimated);
  EXPECT_NEAR(mgal_from_mps2(m.residual_rms_mps2()), 0.1, 0.01);
  EXPECT_EQ(m.n_observations(), 72 * 60);
  EXPECT_NE(m.data_used().find("4320 observations (4320 bench)"), std::string::npos) << m.data_used();
}

// The same bench run with an exponential settling (a = −2 mGal, τ = 0.3 day) fitted with it.
TEST(Calibration, Bench72hWithSettling) {
  Truth truth;
  truth.b0_mgal = 5.0, truth.b1_mgal_per_day = 0.8, truth.c_mgal_per_K = 1.0, truth.a_mgal = -2.0, truth.tau_day = 0.3;
  TempProfile tp;
  const auto obs = make_series(truth, tp, 72 * 60, 60.0, 0.1, 8u);
  FitOptions opt;
  opt.settling = true;
  const CalibrationModel m = fit_calibration(obs, opt);
  EXPECT_TRUE(m.warnings().empty()) << all_warnings(m);
  std::printf("  bench+settling: b1 %.5f ± %.5f mGal/day, a %.4f ± %.4f mGal, tau %.4f ± %.4f day\n",
              mgal(m, Parameter::kB1), sigma_mgal(m, Parameter::kB1), mgal(m, Parameter::kA),
              sigma_mgal(m, Parameter::kA), m.parameter(Parameter::kTau).value, m.parameter(Parameter::kTau).sigma);
  EXPECT_NEAR(mgal(m, Parameter::kB1), 0.8, 0.02);
  EXPECT_NEAR(mgal(m, Parameter::kA), -2.0, 0.1);
  EXPECT_NEAR(m.parameter(Parameter::kTau).value, 0.3, 0.03);
}

// 5 % outliers of +5 mGal: the Huber (and Cauchy) fit stays within 0.03 mGal (mGal/day, mGal/K) of
// the truth; plain least squares is pulled off by more than 0.15 mGal in b0 (≈ 0.05 × 5 mGal).
TEST(Calibration, RobustLossResistsOutliers) {
  Truth truth;
  truth.b0_mgal = 1.5, truth.b1_mgal_per_day = -0.3, truth.c_mgal_per_K = 0.8;
  TempProfile tp;
  tp.amp_slow = 0.7;
  auto obs = make_series(truth, tp, 500, 345.6, 0.05, 42u);  // 2 days
  std::mt19937_64 rng(4242);
  std::uniform_int_distribution<std::size_t> pick(0, obs.size() - 1);
  std::vector<bool> is_outlier(obs.size(), false);
  for (int n = 0; n < 25;) {
    const std::size_t i = pick(rng);
    if (is_outlier[i]) continue;
    is_outlier[i] = true;
    obs[i].error_mps2 += mps2_from_mgal(5.0);
    ++n;
  }
  FitOptions ls;
  ls.loss = FitOptions::Loss::kNone;
  FitOptions huber;  // default: Huber at 3 × median sigma = 0.15 mGal
  FitOptions cauchy;
  cauchy.loss = FitOptions::Loss::kCauchy;
  const CalibrationModel m_ls = fit_calibration(obs, ls);
  const CalibrationModel m_h = fit_calibration(obs, huber);
  const CalibrationModel m_c = fit_calibration(obs, cauchy);
  // b0 refers to the data's mean temperature; compare with the truth expressed at that T_ref.
  const double b0_true = truth.b0_mgal + truth.c_mgal_per_K * (m_h.t_ref_degC() - truth.t_ref_degC);
  for (const auto* m : {&m_h, &m_c}) {
    EXPECT_NEAR(mgal(*m, Parameter::kB0), b0_true, 0.03);
    EXPECT_NEAR(mgal(*m, Parameter::kB1), truth.b1_mgal_per_day, 0.03);
    EXPECT_NEAR(mgal(*m, Parameter::kC), truth.c_mgal_per_K, 0.03);
    EXPECT_GE(m->n_downweighted(), 25);
    EXPECT_LE(m->n_downweighted(), 32);
  }
  std::printf("  outliers: b0 error LS %+.4f, Huber %+.4f, Cauchy %+.4f mGal; b1 error LS %+.4f, Huber %+.4f mGal/day\n",
              mgal(m_ls, Parameter::kB0) - b0_true, mgal(m_h, Parameter::kB0) - b0_true,
              mgal(m_c, Parameter::kB0) - b0_true, mgal(m_ls, Parameter::kB1) - truth.b1_mgal_per_day,
              mgal(m_h, Parameter::kB1) - truth.b1_mgal_per_day);
  // Least squares: the outliers lift the fitted error at the centre of the data (mid-epoch, T_ref)
  // by ≈ 5 % × 5 mGal = 0.25 mGal; the robust fits stay within 0.03 mGal there.
  const std::int64_t t_mid = (obs.front().t_ns + obs.back().t_ns) / 2;
  const auto centre_error = [&](const CalibrationModel& m) {
    return mgal_from_mps2(m.error_mps2(t_mid, m.t_ref_degC(), 0.0)) - truth.error_mgal(t_mid, m.t_ref_degC(), 0.0);
  };
  std::printf("  outliers: error at the centre LS %+.4f, Huber %+.4f, Cauchy %+.4f mGal\n", centre_error(m_ls),
              centre_error(m_h), centre_error(m_c));
  EXPECT_GT(centre_error(m_ls), 0.15);
  EXPECT_LT(centre_error(m_ls), 0.35);
  EXPECT_NEAR(centre_error(m_h), 0.0, 0.03);
  EXPECT_NEAR(centre_error(m_c), 0.0, 0.03);
  EXPECT_EQ(m_ls.n_downweighted(), 0);
  // Least squares also says its residuals do not match the stated sigmas.
  EXPECT_TRUE(has_warning(m_ls, "the inlier residuals are")) << all_warnings(m_ls);
  EXPECT_FALSE(has_warning(m_h, "the inlier residuals are")) << all_warnings(m_h);
}

// ---------------------------------------------------------------------------------------------------
// Observability.

TEST(Calibration, ConstantTemperatureLeavesCUnestimated) {
  Truth truth;
  truth.b0_mgal = 3.0, truth.b1_mgal_per_day = 0.5;
  TempProfile constant;
  constant.amp_daily = 0.0;  // exactly 20 degC
  const auto obs = make_series(truth, constant, 200, 900.0, 0.05, 3u, Obs::Source::kStatic);
  const CalibrationModel m = fit_calibration(obs, FitOptions{});
  EXPECT_FALSE(m.parameter(Parameter::kC).estimated);
  EXPECT_EQ(m.parameter(Parameter::kC).value, 0.0);
  EXPECT_EQ(m.parameter(Parameter::kC).sigma, 0.0);
  ASSERT_EQ(m.warnings().size(), 1u) << all_warnings(m);
  EXPECT_TRUE(has_warning(m, "c not observable: the temperature is constant")) << all_warnings(m);
  EXPECT_TRUE(m.parameter(Parameter::kB0).estimated && m.parameter(Parameter::kB1).estimated);
  EXPECT_NEAR(mgal(m, Parameter::kB0), 3.0, 4 * sigma_mgal(m, Parameter::kB0));
  EXPECT_NEAR(mgal(m, Parameter::kB1), 0.5, 4 * sigma_mgal(m, Parameter::kB1));
  EXPECT_EQ(m.covariance().row(static_cast<int>(Parameter::kC)).norm(), 0.0);

  // With T_ref away from the (constant) temperature, c·(T − T_ref) is a second constant: collinear
  // with b0, and c (lower priority) is the one fixed.
  FitOptions away;
  away.t_ref_degC = 15.0;
  const CalibrationModel m2 = fit_calibration(obs, away);
  EXPECT_FALSE(m2.parameter(Parameter::kC).estimated);
  EXPECT_TRUE(m2.parameter(Parameter::kB0).estimated);
  EXPECT_TRUE(has_warning(m2, "c not observable", "indistinguishable from b0")) << all_warnings(m2);
  EXPECT_NEAR(mgal(m2, Parameter::kB0), 3.0, 4 * sigma_mgal(m2, Parameter::kB0));

  // strict: refused, naming c.
  FitOptions strict;
  strict.strict = true;
  try {
    fit_calibration(obs, strict);
    FAIL() << "strict fit accepted an unobservable c";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("parameter c not observable"), std::string::npos) << e.what();
  }
}

TEST(Calibration, TiesAtOneEpochLeaveB1Unestimated) {
  // Five readings of a tie, all at the same epoch (e.g. 60-s averages stamped with the tie time).
  std::vector<Obs> obs;
  std::mt19937_64 rng(5);
  std::normal_distribution<double> noise(0, 0.05);
  for (int i = 0; i < 5; ++i) {
    Obs o;
    o.t_ns = kT0;
    o.temp_degC = 18.0 + 0.5 * i;
    o.error_mps2 = mps2_from_mgal(2.0 + 0.7 * (o.temp_degC - 19.0) + noise(rng));
    o.sigma_mps2 = mps2_from_mgal(0.05);
    obs.push_back(o);
  }
  const CalibrationModel m = fit_calibration(obs, FitOptions{});
  EXPECT_FALSE(m.parameter(Parameter::kB1).estimated);
  EXPECT_TRUE(has_warning(m, "b1 not observable: all observations are at one epoch")) << all_warnings(m);
  EXPECT_TRUE(m.parameter(Parameter::kC).estimated);  // the temperatures differ
  EXPECT_NEAR(mgal(m, Parameter::kC), 0.7, 4 * sigma_mgal(m, Parameter::kC));

  // With t0 before the tie the b1 regressor is a nonzero constant: collinear with b0.
  FitOptions early;
  early.t0_ns = kT0 - 86'400LL * kNsPerSecond;
  const CalibrationModel m2 = fit_calibration(obs, early);
  EXPECT_FALSE(m2.parameter(Parameter::kB1).estimated);
  EXPECT_TRUE(has_warning(m2, "b1 not observable", "indistinguishable from b0")) << all_warnings(m2);

  FitOptions strict;
  strict.strict = true;
  EXPECT_THROW(fit_calibration(obs, strict), std::invalid_argument);
  // Two tie epochs a day apart make b1 observable.
  auto two = obs;
  for (auto o : obs) {
    o.t_ns += 86'400LL * kNsPerSecond;
    o.error_mps2 += mps2_from_mgal(0.9);
    two.push_back(o);
  }
  const CalibrationModel m3 = fit_calibration(two, strict);
  EXPECT_TRUE(m3.parameter(Parameter::kB1).estimated);
  EXPECT_NEAR(mgal(m3, Parameter::kB1), 0.9, 4 * sigma_mgal(m3, Parameter::kB1));
}

TEST(Calibration, PerfectlyCorrelatedParametersAreNotInvented) {
  // Temperature rising linearly with time: c·(T − T_ref) = c·k·(t − t0) + const is collinear with
  // b0 + b1·(t − t0), and dT/dt is constant, collinear with b0.
  std::vector<Obs> obs;
  for (int i = 0; i < 100; ++i) {
    Obs o;
    o.t_ns = kT0 + static_cast<std::int64_t>(i) * 3600LL * kNsPerSecond;
    o.temp_degC = 15.0 + 0.1 * i;  // 0.1 K/h
    o.dtemp_dt_Kps = 0.1 / 3600.0;
    o.error_mps2 = mps2_from_mgal(1.0 + 0.01 * i);
    o.sigma_mps2 = mps2_from_mgal(0.05);
    obs.push_back(o);
  }
  FitOptions opt;
  opt.thermal_rate = true;
  const CalibrationModel m = fit_calibration(obs, opt);
  EXPECT_TRUE(m.parameter(Parameter::kB0).estimated);
  EXPECT_TRUE(m.parameter(Parameter::kB1).estimated);
  EXPECT_FALSE(m.parameter(Parameter::kC).estimated);
  EXPECT_FALSE(m.parameter(Parameter::kD).estimated);
  EXPECT_TRUE(has_warning(m, "d not observable: dT/dt is constant")) << all_warnings(m);
  EXPECT_TRUE(has_warning(m, "c not observable", "b1")) << all_warnings(m);
  EXPECT_NEAR(mgal(m, Parameter::kB1), 0.24, 1e-6);  // 0.01 mGal/h, noise-free
}

TEST(Calibration, SettlingNeedsEnoughEpochsAndASignal) {
  // Ties at three epochs only: b0, b1, a, τ cannot all be determined; τ (lowest priority) is fixed
  // at its initial value, a is then linear and estimated.
  Truth truth;
  truth.b0_mgal = 1.0, truth.b1_mgal_per_day = 0.2, truth.a_mgal = -2.0, truth.tau_day = 1.0;
  std::vector<Obs> obs;
  std::mt19937_64 rng(9);
  std::normal_distribution<double> noise(0, 0.02);
  for (double day : {0.0, 1.5, 4.0})
    for (int k = 0; k < 5; ++k) {
      Obs o;
      o.t_ns = kT0 + static_cast<std::int64_t>(day * kDayNs);
      o.temp_degC = 20.0;
      o.error_mps2 = mps2_from_mgal(truth.error_mgal(o.t_ns, 20.0, 0.0) + noise(rng));
      o.sigma_mps2 = mps2_from_mgal(0.02);
      obs.push_back(o);
    }
  FitOptions opt;
  opt.thermal = false;
  opt.settling = true;
  const CalibrationModel m = fit_calibration(obs, opt);
  EXPECT_FALSE(m.parameter(Parameter::kTau).estimated);
  EXPECT_DOUBLE_EQ(m.parameter(Parameter::kTau).value, 1.0);  // span 4 days / 4
  EXPECT_TRUE(m.parameter(Parameter::kA).estimated);
  EXPECT_TRUE(has_warning(m, "tau not observable")) << all_warnings(m);
  EXPECT_NEAR(mgal(m, Parameter::kA), -2.0, 4 * sigma_mgal(m, Parameter::kA));  // τ happens to be right

  // A dense series without any settling: a is not significant, so τ is not determined.
  Truth flat;
  flat.b0_mgal = 1.0, flat.b1_mgal_per_day = 0.5;
  TempProfile constant;
  constant.amp_daily = 0;
  const auto dense = make_series(flat, constant, 500, 600.0, 0.05, 10u);
  const CalibrationModel m2 = fit_calibration(dense, opt);
  EXPECT_FALSE(m2.parameter(Parameter::kTau).estimated) << all_warnings(m2);
  EXPECT_TRUE(has_warning(m2, "tau not observable")) << all_warnings(m2);
  FitOptions strict = opt;
  strict.strict = true;
  try {
    fit_calibration(dense, strict);
    FAIL() << "strict accepted an undetermined tau";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("parameter tau"), std::string::npos) << e.what();
  }
}

// Crossovers / static periods at unknown gravity: groups sharing an unknown offset. Only differences
// within a group constrain the model, so with groups alone b0 is not observable but b1 and c are.
TEST(Calibration, UnknownReferenceGroups) {
  Truth truth;
  truth.b0_mgal = 4.0, truth.b1_mgal_per_day = 1.2, truth.c_mgal_per_K = 0.6;
  std::mt19937_64 rng(77);
  std::normal_distribution<double> noise(0, 0.05);
  std::uniform_real_distribution<double> when(0.0, 3.0), temp(18.0, 22.0), site(-50.0, 50.0);
  std::vector<Obs> obs;
  for (int g = 0; g < 40; ++g) {
    const double g_site = site(rng);  // the unknown anomaly at the crossing, mGal
    for (int side = 0; side < 2; ++side) {
      Obs o;
      o.t_ns = kT0 + static_cast<std::int64_t>(when(rng) * kDayNs);
      o.temp_degC = temp(rng);
      o.error_mps2 = mps2_from_mgal(g_site + truth.error_mgal(o.t_ns, o.temp_degC, 0.0) + noise(rng));
      o.sigma_mps2 = mps2_from_mgal(0.05);
      o.source = Obs::Source::kCrossover;
      o.group = 100 + g;
      obs.push_back(o);
    }
  }
  FitOptions opt;
  opt.t_ref_degC = 20.0;
  const CalibrationModel m = fit_calibration(obs, opt);
  EXPECT_FALSE(m.parameter(Parameter::kB0).estimated);
  EXPECT_TRUE(has_warning(m, "b0 not observable: every observation has an unknown reference")) << all_warnings(m);
  EXPECT_NEAR(mgal(m, Parameter::kB1), 1.2, 4 * sigma_mgal(m, Parameter::kB1));
  EXPECT_NEAR(mgal(m, Parameter::kC), 0.6, 4 * sigma_mgal(m, Parameter::kC));
  EXPECT_LT(sigma_mgal(m, Parameter::kB1), 0.05);
  EXPECT_NE(m.data_used().find("80 observations (80 crossover) in 40 unknown-reference groups"), std::string::npos)
      << m.data_used();

  // One tie at a known station on top fixes the absolute level: b0 becomes observable.
  Obs tie;
  tie.t_ns = kT0;
  tie.temp_degC = 20.0;
  tie.error_mps2 = mps2_from_mgal(truth.error_mgal(tie.t_ns, 20.0, 0.0));
  tie.sigma_mps2 = mps2_from_mgal(0.02);
  obs.push_back(tie);
  const CalibrationModel m2 = fit_calibration(obs, opt);
  EXPECT_TRUE(m2.parameter(Parameter::kB0).estimated) << all_warnings(m2);
  EXPECT_NEAR(mgal(m2, Parameter::kB0), 4.0, 4 * sigma_mgal(m2, Parameter::kB0));
}

// An earlier bench calibration supplies c to a survey whose temperature barely changes.
TEST(Calibration, ThermalPriorFromAnEarlierFit) {
  Truth truth;
  truth.b0_mgal = 5.0, truth.b1_mgal_per_day = 0.8, truth.c_mgal_per_K = 1.0;
  const CalibrationModel bench = fit_calibration(make_series(truth, TempProfile{}, 72 * 60, 60.0, 0.1, 7u), FitOptions{});
  Truth survey = truth;
  survey.b0_mgal = -2.0, survey.b1_mgal_per_day = 0.3;
  TempProfile constant;
  constant.amp_daily = 0;
  const auto obs = make_series(survey, constant, 100, 1800.0, 0.05, 11u, Obs::Source::kTie);
  FitOptions opt;
  opt.thermal_prior = bench;
  const CalibrationModel m = fit_calibration(obs, opt);
  EXPECT_TRUE(m.warnings().empty()) << all_warnings(m);
  ASSERT_TRUE(m.parameter(Parameter::kC).estimated);
  EXPECT_NEAR(m.parameter(Parameter::kC).value, bench.parameter(Parameter::kC).value,
              1e-3 * bench.parameter(Parameter::kC).sigma);
  EXPECT_NEAR(m.parameter(Parameter::kC).sigma, bench.parameter(Parameter::kC).sigma,
              1e-3 * bench.parameter(Parameter::kC).sigma);
  EXPECT_NEAR(mgal(m, Parameter::kB1), 0.3, 4 * sigma_mgal(m, Parameter::kB1));
  EXPECT_NE(m.data_used().find("Gaussian prior on c"), std::string::npos) << m.data_used();
}

// ---------------------------------------------------------------------------------------------------
// Residual functors: autodiff Jacobians vs numerical ones (ceres::GradientChecker).
TEST(CalibrationResiduals, JacobiansMatchNumerical) {
  ceres::NumericDiffOptions nd;
  std::unique_ptr<ceres::CostFunction> cost(
      detail::ObservationResidual::Create(1.7, 21.3, 4e-5, 20.0, mps2_from_mgal(3.0), mps2_from_mgal(0.05)));
  // b0, b1, c, d, a (solver units), τ (day), group offset (mGal): a ≠ 0 so ∂/∂τ is exercised.
  const double v[7] = {2.0, 0.8, 1.1, 0.3, -3.0, 0.7, 12.0};
  const double* params[7] = {&v[0], &v[1], &v[2], &v[3], &v[4], &v[5], &v[6]};
  ceres::GradientChecker checker(cost.get(), static_cast<const std::vector<const ceres::Manifold*>*>(nullptr), nd);
  ceres::GradientChecker::ProbeResults results;
  EXPECT_TRUE(checker.Probe(params, 1e-7, &results)) << results.error_log;
  EXPECT_LT(results.maximum_relative_error, 1e-7);
  // And the residual itself against the formula, in mGal: (2 + 0.8·1.7 + 1.1·1.3 + 0.3·(4e-5·3600)
  // − 3·(1 − e^{−1.7/0.7}) + 12 − 3) / 0.05.
  const double expect = (2.0 + 0.8 * 1.7 + 1.1 * 1.3 + 0.3 * 4e-5 * 3600 - 3.0 * (1 - std::exp(-1.7 / 0.7)) + 12 - 3) / 0.05;
  EXPECT_NEAR(results.residuals(0), expect, 1e-9 * std::abs(expect));

  std::unique_ptr<ceres::CostFunction> prior(detail::ThermalPriorResidual::Create(1.0, 0.2, 50.0, -3.0, 20.0));
  const double cd[2] = {1.3, -0.4};
  const double* pp[2] = {&cd[0], &cd[1]};
  ceres::GradientChecker pchecker(prior.get(), static_cast<const std::vector<const ceres::Manifold*>*>(nullptr), nd);
  EXPECT_TRUE(pchecker.Probe(pp, 1e-7, &results)) << results.error_log;
  EXPECT_NEAR(results.residuals(0), 50.0 * 0.3 - 3.0 * -0.6, 1e-12);
  EXPECT_NEAR(results.residuals(1), 20.0 * -0.6, 1e-12);
}

// ---------------------------------------------------------------------------------------------------
// error_mps2 / sigma_mps2 consistency.
TEST(CalibrationModelTest, ErrorAndSigmaAreConsistent) {
  Truth truth;
  truth.b0_mgal = 2.0, truth.b1_mgal_per_day = 0.8, truth.c_mgal_per_K = 1.0, truth.d_mgal_per_Kps = 600.0;
  truth.a_mgal = -3.0, truth.tau_day = 0.7;
  TempProfile tp;
  tp.amp_slow = 0.5;
  FitOptions opt;
  opt.thermal_rate = opt.settling = true;
  const CalibrationModel m = fit_calibration(make_series(truth, tp, 720, 600.0, 0.05, 1u), opt);
  ASSERT_EQ(m.estimated_parameters().size(), 6u);

  const std::int64_t t = kT0 + static_cast<std::int64_t>(2.2 * kDayNs);
  const double T = 19.1, rate = -2e-5;
  // error = drift part + thermal part = the formula with the fitted values.
  const double dt = 2.2;
  const double formula = m.parameter(Parameter::kB0).value + m.parameter(Parameter::kB1).value * dt +
                         m.parameter(Parameter::kC).value * (T - m.t_ref_degC()) + m.parameter(Parameter::kD).value * rate +
                         m.parameter(Parameter::kA).value * (1 - std::exp(-dt / m.parameter(Parameter::kTau).value));
  EXPECT_NEAR(m.error_mps2(t, T, rate), formula, 1e-15);
  EXPECT_NEAR(m.error_mps2(t, T, rate), m.drift_error_mps2(t) + m.thermal_error_mps2(T, rate), 1e-18);
  EXPECT_NEAR(m.drift_error_mps2(t), m.drift_model().error_mps2(dt), 1e-15);
  EXPECT_NEAR(m.thermal_error_mps2(T, rate), m.thermal_model().error_mps2(T, rate), 1e-18);
  // Before t0 the settling term is zero.
  const std::int64_t before = kT0 - 86'400LL * kNsPerSecond;
  EXPECT_NEAR(m.drift_error_mps2(before), m.parameter(Parameter::kB0).value - m.parameter(Parameter::kB1).value, 1e-15);

  // σ at t0, T_ref, dT/dt = 0 is σ_b0 (every other gradient component is zero there).
  EXPECT_NEAR(m.sigma_mps2(kT0, m.t_ref_degC(), 0.0), m.parameter(Parameter::kB0).sigma, 1e-6 * m.parameter(Parameter::kB0).sigma);
  // σ equals √(gᵀΣg) with g from central differences of error_mps2 over models with one parameter
  // perturbed.
  Eigen::Matrix<double, kNumParameters, 1> g;
  for (Parameter p : kAllParameters) {
    const int k = static_cast<int>(p);
    const double h = 1e-6 * std::max(std::abs(m.parameter(p).value), 1e-5);
    auto plus = m.contents(), minus = m.contents();
    plus.parameters[static_cast<std::size_t>(k)].value += h;
    minus.parameters[static_cast<std::size_t>(k)].value -= h;
    g(k) = (CalibrationModel(plus).error_mps2(t, T, rate) - CalibrationModel(minus).error_mps2(t, T, rate)) / (2 * h);
  }
  EXPECT_LT((g - m.gradient(t, T, rate)).norm(), 1e-6 * g.norm());
  const double sigma_fd = std::sqrt(g.dot(m.covariance() * g));
  EXPECT_NEAR(m.sigma_mps2(t, T, rate), sigma_fd, 1e-5 * sigma_fd);
  // The estimated-only covariance is the corresponding block.
  EXPECT_EQ(m.estimated_covariance(), m.covariance());
  // Positive definite.
  Eigen::LLT<Eigen::MatrixXd> llt(m.estimated_covariance());
  EXPECT_EQ(llt.info(), Eigen::Success);
}

TEST(CalibrationModelTest, NoneIsZero) {
  const CalibrationModel n = CalibrationModel::none();
  EXPECT_TRUE(n.is_none());
  EXPECT_EQ(n.error_mps2(kT0, 25.0, 1e-3), 0.0);
  EXPECT_EQ(n.sigma_mps2(kT0, 25.0, 1e-3), 0.0);
  EXPECT_TRUE(n.estimated_parameters().empty());
  EXPECT_FALSE(fit_calibration(make_series(Truth{}, TempProfile{}, 50, 600, 0.05, 2u), FitOptions{}).is_none());
}

TEST(CalibrationModelTest, ConstructorValidates) {
  CalibrationModel::Contents c;
  c.parameters[static_cast<std::size_t>(Parameter::kTau)].value = 1.0;
  c.parameters[0].estimated = true;
  c.covariance(0, 0) = 1e-12;
  EXPECT_NO_THROW(CalibrationModel{c});
  auto bad = c;
  bad.covariance(1, 1) = 1e-12;  // b1 not estimated
  EXPECT_THROW(CalibrationModel{bad}, std::invalid_argument);
  bad = c;
  bad.covariance(0, 0) = -1e-12;
  EXPECT_THROW(CalibrationModel{bad}, std::invalid_argument);
  bad = c;
  bad.parameters[static_cast<std::size_t>(Parameter::kTau)].value = 0.0;
  try {
    CalibrationModel{bad};
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("tau"), std::string::npos) << e.what();
  }
  bad = c;
  bad.n_downweighted = 3;  // > n_observations = 0
  EXPECT_THROW(CalibrationModel{bad}, std::invalid_argument);
  bad = c;
  bad.parameters[2].value = std::nan("");
  EXPECT_THROW(CalibrationModel{bad}, std::invalid_argument);
}

// ---------------------------------------------------------------------------------------------------
// Bad input names the field.
TEST(Calibration, RejectsBadInputNamingTheField) {
  const auto good = make_series(Truth{}, TempProfile{}, 20, 600, 0.05, 2u);
  const auto expect_field = [](const std::vector<Obs>& obs, const FitOptions& opt, const std::string& field) {
    try {
      fit_calibration(obs, opt);
      ADD_FAILURE() << "accepted bad " << field;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
    }
  };
  expect_field({}, FitOptions{}, "observations");
  auto o = good;
  o[3].temp_degC = std::nan("");
  expect_field(o, FitOptions{}, "observations[3].temp_degC");
  o = good;
  o[4].dtemp_dt_Kps = INFINITY;
  expect_field(o, FitOptions{}, "observations[4].dtemp_dt_Kps");
  o = good;
  o[5].error_mps2 = std::nan("");
  expect_field(o, FitOptions{}, "observations[5].error_mps2");
  o = good;
  o[6].sigma_mps2 = 0.0;
  expect_field(o, FitOptions{}, "observations[6].sigma_mps2");
  o[6].sigma_mps2 = -1e-7;
  expect_field(o, FitOptions{}, "observations[6].sigma_mps2");
  o = good;
  o[7].group = -5;
  expect_field(o, FitOptions{}, "observations[7].group");
  FitOptions opt;
  opt.loss_scale_mps2 = 0.0;
  expect_field(good, opt, "options.loss_scale_mps2");
  opt = FitOptions{};
  opt.tau_initial_day = -1.0;
  expect_field(good, opt, "options.tau_initial_day");
  opt = FitOptions{};
  opt.t_ref_degC = INFINITY;
  expect_field(good, opt, "options.t_ref_degC");
  opt = FitOptions{};
  opt.settling = true;
  opt.t0_ns = good[2].t_ns;
  expect_field(good, opt, "options.t0_ns");
  opt = FitOptions{};
  opt.t0_ns = std::numeric_limits<std::int64_t>::max();  // ~2262, more than 100 years away
  expect_field(good, opt, "options.t0_ns");
  o = good;
  o[1].t_ns = std::numeric_limits<std::int64_t>::min() + 1;  // span of centuries: refused, no overflow
  expect_field(o, FitOptions{}, "observations");
}

// ------------------------------------------------------------------------------------------------
// Static periods (physics.md §5, issue #4): the vehicle rests at a site of unknown gravity; each
// period's (or site's) gravity is a free nuisance offset. Within-period and across-revisit variation
// determine b1, c (and a, τ); b0 is absorbed by the offsets unless a tie fixes the level.

namespace {

/// Six 3-hour rests over 3 days at 3 sites (site 0 revisited at the start, the middle and the end),
/// 60-s bins, temperature following a daily cycle plus a slower wander. Returns the observations with
/// group = site (per_site) or group = period.
std::vector<Obs> static_periods(const Truth& truth, bool per_site, unsigned seed, double sigma_mgal = 0.03) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> noise(0.0, sigma_mgal);
  const double site_mgal[3] = {12.0, -37.5, 4.25};  // the unknown site anomalies
  const int site_of[6] = {0, 1, 0, 2, 1, 0};
  const double start_day[6] = {0.0, 0.45, 1.1, 1.6, 2.2, 2.85};
  TempProfile tp;
  tp.amp_daily = 0.8, tp.amp_slow = 1.5;
  std::vector<Obs> out;
  for (int p = 0; p < 6; ++p) {
    for (int k = 0; k < 180; ++k) {
      Obs o;
      o.t_ns = kT0 + static_cast<std::int64_t>(std::llround((start_day[p] * 86400.0 + 60.0 * k) * 1e9));
      const double dt = static_cast<double>(o.t_ns - kT0) / kDayNs;
      o.temp_degC = tp.temp(dt);
      o.dtemp_dt_Kps = tp.rate_Kps(dt);
      o.error_mps2 = mps2_from_mgal(site_mgal[site_of[p]] + truth.error_mgal(o.t_ns, o.temp_degC, o.dtemp_dt_Kps) +
                                    noise(rng));
      o.sigma_mps2 = mps2_from_mgal(sigma_mgal);
      o.source = Obs::Source::kStatic;
      o.group = per_site ? site_of[p] : 10 + p;
      out.push_back(o);
    }
  }
  return out;
}

}  // namespace

TEST(CalibrationStatic, PerPeriodOffsetsGiveDriftAndThermalButNotB0) {
  Truth truth;
  truth.b0_mgal = 3.0, truth.b1_mgal_per_day = 0.9, truth.c_mgal_per_K = 0.7;
  const auto obs = static_periods(truth, false, 5u);
  FitOptions opt;
  opt.t_ref_degC = 20.0;
  const CalibrationModel m = fit_calibration(obs, opt);
  // b0: reported, not invented.
  EXPECT_FALSE(m.parameter(Parameter::kB0).estimated);
  EXPECT_EQ(m.parameter(Parameter::kB0).value, 0.0);
  EXPECT_TRUE(has_warning(m, "b0 not observable: every observation has an unknown reference")) << all_warnings(m);
  ASSERT_TRUE(m.parameter(Parameter::kB1).estimated);
  ASSERT_TRUE(m.parameter(Parameter::kC).estimated);
  // Two-sided, in units: the truth within 4σ, and σ small enough that this means something.
  EXPECT_NEAR(mgal(m, Parameter::kB1), 0.9, 4 * sigma_mgal(m, Parameter::kB1));
  EXPECT_NEAR(mgal(m, Parameter::kC), 0.7, 4 * sigma_mgal(m, Parameter::kC));
  EXPECT_LT(sigma_mgal(m, Parameter::kB1), 0.1);
  EXPECT_LT(sigma_mgal(m, Parameter::kC), 0.05);
  EXPECT_NE(m.data_used().find("1080 observations (1080 static) in 6 unknown-reference groups"), std::string::npos)
      << m.data_used();
  // Strict mode refuses instead.
  FitOptions strict = opt;
  strict.strict = true;
  try {
    fit_calibration(obs, strict);
    FAIL() << "strict accepted an unobservable b0";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("parameter b0 not observable"), std::string::npos) << e.what();
  }
}

// Revisits of a site (one offset per site) constrain the drift between visits: σ(b1) shrinks
// compared with one offset per period, and the estimates stay right.
TEST(CalibrationStatic, SiteRevisitsTightenTheDrift) {
  Truth truth;
  truth.b0_mgal = -1.0, truth.b1_mgal_per_day = 0.6, truth.c_mgal_per_K = 0.4;
  FitOptions opt;
  opt.t_ref_degC = 20.0;
  const CalibrationModel per_period = fit_calibration(static_periods(truth, false, 9u), opt);
  const CalibrationModel per_site = fit_calibration(static_periods(truth, true, 9u), opt);
  EXPECT_NEAR(mgal(per_site, Parameter::kB1), 0.6, 4 * sigma_mgal(per_site, Parameter::kB1));
  EXPECT_NEAR(mgal(per_site, Parameter::kC), 0.4, 4 * sigma_mgal(per_site, Parameter::kC));
  EXPECT_LT(sigma_mgal(per_site, Parameter::kB1), 0.5 * sigma_mgal(per_period, Parameter::kB1))
      << "per site " << sigma_mgal(per_site, Parameter::kB1) << ", per period " << sigma_mgal(per_period, Parameter::kB1);
  EXPECT_FALSE(per_site.parameter(Parameter::kB0).estimated);
}

// The covariance of the real parameters accounts for the nuisance offsets: Monte-Carlo scatter of b1
// and c over 40 noise seeds matches the reported σ (within the sampling error of a 40-sample std,
// two-sided: ratio in [0.7, 1.4]). Without marginalising the offsets, σ(b1) would be far too small.
TEST(CalibrationStatic, CovarianceIncludesTheOffsets) {
  Truth truth;
  truth.b1_mgal_per_day = 0.5, truth.c_mgal_per_K = 0.3;
  FitOptions opt;
  opt.t_ref_degC = 20.0;
  std::vector<double> b1, c;
  double sb1 = 0, sc = 0;
  for (unsigned s = 0; s < 40; ++s) {
    const CalibrationModel m = fit_calibration(static_periods(truth, false, 1000u + s, 0.05), opt);
    b1.push_back(mgal(m, Parameter::kB1));
    c.push_back(mgal(m, Parameter::kC));
    sb1 = sigma_mgal(m, Parameter::kB1);
    sc = sigma_mgal(m, Parameter::kC);
  }
  const auto stdev = [](const std::vector<double>& v) {
    double mean = 0, ss = 0;
    for (double x : v) mean += x;
    mean /= static_cast<double>(v.size());
    for (double x : v) ss += (x - mean) * (x - mean);
    return std::sqrt(ss / static_cast<double>(v.size() - 1));
  };
  EXPECT_GT(stdev(b1) / sb1, 0.7);
  EXPECT_LT(stdev(b1) / sb1, 1.4);
  EXPECT_GT(stdev(c) / sc, 0.7);
  EXPECT_LT(stdev(c) / sc, 1.4);
}

// Static periods plus one tie at a known station: b0 becomes observable and right.
TEST(CalibrationStatic, OneTieFixesB0) {
  Truth truth;
  truth.b0_mgal = 3.0, truth.b1_mgal_per_day = 0.9, truth.c_mgal_per_K = 0.7;
  auto obs = static_periods(truth, true, 21u);
  std::mt19937_64 rng(3);
  std::normal_distribution<double> noise(0.0, 0.03);
  for (int k = 0; k < 30; ++k) {  // 30 min at the dock before the mission, 20 degC
    Obs tie;
    tie.t_ns = kT0 - static_cast<std::int64_t>((3600 - 60 * k) * 1e9);
    tie.temp_degC = 20.0;
    tie.error_mps2 = mps2_from_mgal(truth.error_mgal(tie.t_ns, 20.0, 0.0) + noise(rng));
    tie.sigma_mps2 = mps2_from_mgal(0.03);
    tie.source = Obs::Source::kTie;
    obs.push_back(tie);
  }
  FitOptions opt;
  opt.t_ref_degC = 20.0;
  opt.t0_ns = kT0;  // b0 is the error at the truth's t0 (the tie is an hour before it)
  const CalibrationModel m = fit_calibration(obs, opt);
  ASSERT_TRUE(m.parameter(Parameter::kB0).estimated) << all_warnings(m);
  EXPECT_NEAR(mgal(m, Parameter::kB0), 3.0, 4 * sigma_mgal(m, Parameter::kB0));
  EXPECT_LT(sigma_mgal(m, Parameter::kB0), 0.1);
  EXPECT_NEAR(mgal(m, Parameter::kB1), 0.9, 4 * sigma_mgal(m, Parameter::kB1));
  EXPECT_NEAR(mgal(m, Parameter::kC), 0.7, 4 * sigma_mgal(m, Parameter::kC));
}

// CalibrationModel::evaluate is the engine's per-epoch call: it must give the bits of the three separate
// calls (drift_error_mps2, thermal_error_mps2, sigma_mps2) everywhere, before t0 (no settling) included.
TEST(CalibrationModel, EvaluateEqualsTheSeparateCallsBitForBit) {
  CalibrationModel::Contents c;
  c.t0_ns = 1'430'000'000'000'000'000;
  c.t_ref_degC = 4.2;
  const double values[kNumParameters] = {3.1e-5, -2.0e-6, 1.5e-5, 0.8, 7.0e-6, 2.0e-4};
  for (auto p : kAllParameters) {
    const auto k = static_cast<std::size_t>(p);
    c.parameters[k].value = values[k];
    c.parameters[k].estimated = true;
  }
  Eigen::Matrix<double, kNumParameters, kNumParameters> a;
  std::mt19937_64 rng(16);
  std::normal_distribution<double> n01;
  for (int i = 0; i < kNumParameters; ++i)
    for (int j = 0; j < kNumParameters; ++j) a(i, j) = 1e-6 * n01(rng);
  c.covariance = a * a.transpose();
  const CalibrationModel m(c);
  std::uniform_real_distribution<double> day(-3.0, 40.0), temp(-2.0, 30.0), rate(-0.01, 0.01);
  int before_t0 = 0;
  const auto bits = [](double x) {
    std::uint64_t u;
    std::memcpy(&u, &x, sizeof u);
    return u;
  };
  for (int i = 0; i < 20000; ++i) {
    const auto t = c.t0_ns + static_cast<std::int64_t>(day(rng) * 86400e9);
    const double T = temp(rng), dT = rate(rng);
    before_t0 += t < c.t0_ns;
    const auto e = m.evaluate(t, T, dT);
    ASSERT_EQ(bits(e.drift_mps2), bits(m.drift_error_mps2(t))) << i;
    ASSERT_EQ(bits(e.thermal_mps2), bits(m.thermal_error_mps2(T, dT))) << i;
    ASSERT_EQ(bits(e.sigma_mps2), bits(m.sigma_mps2(t, T, dT))) << i;
  }
  EXPECT_GT(before_t0, 500);
  const auto none = CalibrationModel::none().evaluate(c.t0_ns, 10.0, 0.0);
  EXPECT_EQ(none.drift_mps2, 0.0);
  EXPECT_EQ(none.sigma_mps2, 0.0);
}
