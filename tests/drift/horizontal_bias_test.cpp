// drift/horizontal_bias.hpp: the in-mission estimate of the X/Y biases on synthetic tracks whose b, field
// and noise are known by construction.
#include "auvgrav/drift/horizontal_bias.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

namespace {

using auvgrav::drift::estimate_horizontal_bias;
using auvgrav::drift::HorizontalBiasOptions;
using auvgrav::drift::TiltSample;

constexpr double kMgal = 1e-5;  // m/s² per mGal
constexpr double kPi = 3.14159265358979323846;

// A 10-s track: a smooth field (wavelengths of 1.5–4 h), white noise smoothed over 300 s (a moving
// average of 30 outputs), and the leak b·d with d a pitched descent of `event_s` at 18° on the Y axis (a
// raised-cosine start and end of 300 s), starting at t = 2 h; with roll != 0 the same event on X at 6 h.
std::vector<TiltSample> track(double bx_mgal, double by_mgal, double event_s, double noise_mgal, unsigned seed,
                              double roll = 0.0) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> g(0.0, 1.0);
  const int n = 8 * 360;  // 8 h
  std::vector<double> white(n + 30);
  for (auto& w : white) w = g(rng);
  std::vector<TiltSample> s(static_cast<std::size_t>(n));
  const double t_start = 7200, ramp = 300, dy_max = std::sin(18.0 * kPi / 180.0);
  for (int i = 0; i < n; ++i) {
    auto& x = s[static_cast<std::size_t>(i)];
    x.t_s = 10.0 * i;
    const double t = x.t_s;
    double shape = 0;
    if (t > t_start && t < t_start + event_s) {
      const double a = std::min(1.0, (t - t_start) / ramp), b = std::min(1.0, (t_start + event_s - t) / ramp);
      shape = 0.5 * (1 - std::cos(kPi * std::min(a, b)));
    }
    x.dy = dy_max * shape;
    // The roll: the same event shape 4 h later (a rolled turn or a trim change), so X and Y separate.
    const double t2 = t - 4 * 3600.0;
    x.dx = t2 > t_start && t2 < t_start + event_s
               ? roll * 0.5 * (1 - std::cos(kPi * std::min(1.0, std::min(t2 - t_start, t_start + event_s - t2) / ramp)))
               : 0.0;
    double noise = 0;
    for (int k = 0; k < 30; ++k) noise += white[static_cast<std::size_t>(i + k)];
    noise *= noise_mgal / std::sqrt(30.0);
    const double field = 3.0 * std::sin(2 * kPi * t / 14400.0) + 1.5 * std::cos(2 * kPi * t / 5400.0 + 1.0);
    x.value_mps2 = (field + noise + bx_mgal * x.dx + by_mgal * x.dy) * kMgal;
  }
  return s;
}

TEST(HorizontalBias, RecoversTheBiasOfAPitchedDescentWithinItsSigma) {
  HorizontalBiasOptions o;
  o.prior_sigma_mps2 = 20 * kMgal;
  int within2 = 0;
  const int runs = 8;
  for (unsigned seed = 1; seed <= runs; ++seed) {
    const auto s = track(12.0, -15.0, 700.0, 0.15, seed);
    const auto e = estimate_horizontal_bias(s, o);
    ASSERT_TRUE(e.ran);
    ASSERT_FALSE(e.refused);
    EXPECT_EQ(e.events, 1);  // no roll here
    // Y is observed: σ far below the 20-mGal prior, and the error within 3σ.
    EXPECT_LT(e.sigma_mps2[1], 3.0 * kMgal);
    EXPECT_GT(e.sigma_mps2[1], 0.05 * kMgal);
    EXPECT_LT(std::fabs(e.b_mps2[1] / kMgal + 15.0), 3.0 * e.sigma_mps2[1] / kMgal);
    within2 += std::fabs(e.b_mps2[1] / kMgal + 15.0) < 2.0 * e.sigma_mps2[1] / kMgal ? 1 : 0;
    // X is not observed (no roll): the prior stands and the source says so.
    EXPECT_NEAR(e.sigma_mps2[0] / kMgal, 20.0, 0.5);
    EXPECT_NEAR(e.b_mps2[0] / kMgal, 0.0, 1.0);
    EXPECT_NE(e.source[0].find("the data add little"), std::string::npos) << e.source[0];
    EXPECT_NE(e.source[1].find("mission attitude changes"), std::string::npos) << e.source[1];
  }
  EXPECT_GE(within2, 6);  // of 8: a σ that covers (0.954 expected)
}

TEST(HorizontalBias, LongDescentObservedFromItsEdges) {
  HorizontalBiasOptions o;
  o.prior_sigma_mps2 = 20 * kMgal;
  const auto s = track(0.0, -15.0, 6000.0, 0.15, 11);
  const auto e = estimate_horizontal_bias(s, o);
  ASSERT_TRUE(e.ran);
  EXPECT_LT(e.sigma_mps2[1], 5.0 * kMgal);
  EXPECT_LT(std::fabs(e.b_mps2[1] / kMgal + 15.0), 3.0 * e.sigma_mps2[1] / kMgal);
}

TEST(HorizontalBias, RollObservesX) {
  HorizontalBiasOptions o;
  o.prior_sigma_mps2 = 20 * kMgal;
  const auto s = track(12.0, -15.0, 700.0, 0.15, 5, 0.2);
  const auto e = estimate_horizontal_bias(s, o);
  ASSERT_TRUE(e.ran);
  EXPECT_EQ(e.events, 2);
  EXPECT_LT(e.sigma_mps2[0], 3.0 * kMgal);
  EXPECT_LT(std::fabs(e.b_mps2[0] / kMgal - 12.0), 3.0 * e.sigma_mps2[0] / kMgal);
}

TEST(HorizontalBias, NoAttitudeChangeLeavesThePrior) {
  HorizontalBiasOptions o;
  o.prior_sigma_mps2 = 2 * kMgal;
  o.prior_source = "tumble prior";
  const auto s = track(12.0, -15.0, 0.0, 0.15, 3);
  const auto e = estimate_horizontal_bias(s, o);
  EXPECT_FALSE(e.ran);
  EXPECT_EQ(e.events, 0);
  EXPECT_DOUBLE_EQ(e.sigma_mps2[0], 2 * kMgal);
  EXPECT_DOUBLE_EQ(e.b_mps2[1], 0.0);
  EXPECT_NE(e.source[1].find("no attitude change"), std::string::npos);
}

TEST(HorizontalBias, ImplausibleAgainstATightPriorIsRefused) {
  HorizontalBiasOptions o;
  o.prior_sigma_mps2 = 0.5 * kMgal;  // a tumble that says |b| < 1 mGal
  const auto s = track(0.0, -40.0, 700.0, 0.15, 4);
  const auto e = estimate_horizontal_bias(s, o);
  ASSERT_TRUE(e.ran);
  EXPECT_TRUE(e.refused);
  EXPECT_GT(e.chi2_vs_prior, o.plausible_chi2);
  ASSERT_FALSE(e.warnings.empty());
  EXPECT_NE(e.warnings[0].find("implausible"), std::string::npos);
  EXPECT_DOUBLE_EQ(e.b_mps2[1], 0.0);  // the prior's mean stands
  // ... but not its σ: widened to cover the 40 mGal the data show, so the leak is flagged, not hidden.
  EXPECT_GT(e.sigma_mps2[1], 40.0 * kMgal);
  EXPECT_LT(e.sigma_mps2[1], 60.0 * kMgal);
  EXPECT_EQ(e.warnings[0].find("b_x"), std::string::npos) << "X is not observed: " << e.warnings[0];
}

TEST(HorizontalBias, BadOptionsThrow) {
  HorizontalBiasOptions o;
  o.knot_spacing_s = 0;
  EXPECT_THROW(estimate_horizontal_bias({}, o), std::invalid_argument);
}

}  // namespace
