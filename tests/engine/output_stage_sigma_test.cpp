// The second-order tilt term of sigma (output_stage.cpp, tilt_leak_sigma_mps2): the Z bias's b_z(1 − u_z)
// and the scale factors' g·(s_h − s_z)·u_h² are even in the tilt, so through an output window they follow
// the window's mean of |u_h|², not the square of its mean tilt. An attitude rolling ±10° about level has a
// mean tilt of 0 but a mean |u_h|² of sin²(10°)/2: the term must count it.
#include "auvgrav/engine/output_stage.hpp"
#include "auvgrav/models/conventions.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace {

using auvgrav::engine::EngineConfig;
using auvgrav::engine::FilteredWindow;
using auvgrav::engine::OutputConstants;
using auvgrav::engine::OutputStage;
using auvgrav::engine::tilt_leak_sigma_mps2;

constexpr double kG = 9.80665;
constexpr double kPi = 3.14159265358979323846;

// σ_q per unit |u_h|², written out from config.hpp's description: Z bias σ_h/2 and √2·g·scale_sigma.
double sigma_q(const EngineConfig& c) { return std::sqrt(std::pow(c.horizontal_bias_mps2 / 2, 2) + 2 * std::pow(kG * c.scale_sigma, 2)); }

TEST(OutputStageSigma, SecondOrderTiltTermFollowsTheWindowMeanOfTheSquaredTilt) {
  EngineConfig cfg;  // no tilt reference, no horizontal-bias estimate: σ_leak² = (σ_h|ū_h|)² + q²
  const double s = std::sin(10.0 * kPi / 180.0);
  const double mean_uh2 = s * s / 2.0;  // roll ±10° (sinusoid) about level
  const double level_only = tilt_leak_sigma_mps2(cfg, 0.0, 0.0);
  const double rolling = tilt_leak_sigma_mps2(cfg, 0.0, 0.0, mean_uh2);
  EXPECT_EQ(level_only, 0.0);
  EXPECT_NEAR(rolling * 1e5, sigma_q(cfg) * mean_uh2 * 1e5, 1e-9);  // mGal
  EXPECT_NEAR(rolling * 1e5, 0.184, 0.002);                           // ≈ 0.18 mGal with the defaults
  // A steady tilt: the mean of the square is the square of the mean, as for a single epoch.
  const double ux = 0.05, uy = -0.02;
  EXPECT_DOUBLE_EQ(tilt_leak_sigma_mps2(cfg, ux, uy, ux * ux + uy * uy), tilt_leak_sigma_mps2(cfg, ux, uy));
}

TEST(OutputStageSigma, WindowSigmaCarriesTheOscillationThroughTheStage) {
  EngineConfig cfg;
  cfg.sensor_white_mps2_per_rthz = 0;  // sigma of the window is then the tilt term alone
  cfg.mount_sigma_deg = 0;
  OutputStage stage(cfg, OutputConstants{1e-3, 20.0, 0.0});
  FilteredWindow w;
  w.weight = 1.0;
  w.values[FilteredWindow::kLat] = 45.0;
  w.values[FilteredWindow::kCosH] = 1.0;
  w.values[FilteredWindow::kSpeed] = 1.5;
  const double still = stage.emit(w).sigma_mps2;
  const double s = std::sin(10.0 * kPi / 180.0);
  w.values[FilteredWindow::kUpH2] = s * s / 2.0;
  const double rolling = stage.emit(w).sigma_mps2;
  EXPECT_EQ(still, 0.0);
  EXPECT_NEAR(rolling * 1e5, sigma_q(cfg) * s * s / 2.0 * 1e5, 1e-9);
}

TEST(OutputStageSigma, AttitudeNoiseWhileTurningEntersThroughTheTaps) {
  // The channel holds the per-fix variance times (triax rate / nav rate); the stage weighs it by Σh² of
  // the taps (over the window's weight²), as the sensor's white noise.
  EngineConfig cfg;
  cfg.sensor_white_mps2_per_rthz = 0;
  cfg.mount_sigma_deg = 0;
  const double sum_h2 = 1.0 / 180.0;  // about a 300-s Blackman at 1 Hz
  OutputStage stage(cfg, OutputConstants{sum_h2, 1.0, 0.0});
  FilteredWindow w;
  w.weight = 1.0;
  w.values[FilteredWindow::kCosH] = 1.0;
  EXPECT_EQ(stage.emit(w).sigma_mps2, 0.0);
  // g·σ_δ·5τ²·|u × ü| with σ_δ = 0.01°, τ = 1 s, |u × ü| = 0.01 rad/s², per fix at 10 Hz, triax at 1 Hz.
  const double per_fix = std::pow(kG * (0.01 * kPi / 180.0) * 5.0 * 1.0 * 0.01, 2);
  w.values[FilteredWindow::kAttNoiseVar] = per_fix * 0.1;
  const double expected = std::sqrt(per_fix * 0.1 * sum_h2);
  EXPECT_NEAR(stage.emit(w).sigma_mps2 * 1e5, expected * 1e5, 1e-9);
  EXPECT_NEAR(expected * 1e5, 0.20, 0.01);  // mGal: the size that was missing at 5° of roll
  w.weight = 0.5;  // a truncated edge window: Σh² of the renormalised taps is 4× larger
  EXPECT_NEAR(stage.emit(w).sigma_mps2 * 1e5, 2.0 * expected * 1e5, 1e-9);
}

// The navigation's pitch/roll bias is a constant tilt of the up direction, as a mount error is: with the
// window's mean (u × a) at 900 mGal (1.5 m/s on a 250-m turn) a 0.01° bias moves gravity by up to 0.157
// mGal. Sigma carries the two in quadrature, and the flag counts them both.
TEST(OutputStageSigma, NavigationAttitudeBiasLeaksTurnsAsAMountErrorDoes) {
  EngineConfig cfg;
  cfg.sensor_white_mps2_per_rthz = 0;
  cfg.mount_sigma_deg = 0;
  cfg.attitude_bias_deg = 0;
  FilteredWindow w;
  w.weight = 1.0;
  w.values[FilteredWindow::kCosH] = 1.0;
  w.values[FilteredWindow::kMountX] = 0.0;
  w.values[FilteredWindow::kMountY] = 1.5 * 1.5 / 250.0;  // m/s², the centripetal acceleration
  const auto sigma_mgal = [&](const EngineConfig& c) { return OutputStage(c, OutputConstants{1e-3, 20.0, 0.0}).emit(w).sigma_mps2 * 1e5; };
  EXPECT_EQ(sigma_mgal(cfg), 0.0);  // neither known error: nothing (the old scenario-run sigma in turns)
  cfg.attitude_bias_deg = 0.01;
  const double bias_only = sigma_mgal(cfg);
  EXPECT_NEAR(bias_only, 0.01 * kPi / 180.0 * 900.0, 1e-9);
  EXPECT_NEAR(bias_only, 0.157, 0.001);
  cfg.mount_sigma_deg = 0.02;
  EXPECT_NEAR(sigma_mgal(cfg), std::hypot(0.01, 0.02) * kPi / 180.0 * 900.0, 1e-9);
  // Flag: 0.1° of bias alone at 900 mGal is 1.57 mGal, above the 1-mGal tilt-leak flag level.
  cfg.mount_sigma_deg = 0;
  cfg.attitude_bias_deg = 0.1;
  EXPECT_NE(OutputStage(cfg, OutputConstants{1e-3, 20.0, 0.0}).emit(w).flags & auvgrav::engine::kFlagTiltLeak, 0u);
  cfg.attitude_bias_deg = 0.05;  // 0.79 mGal: below it
  EXPECT_EQ(OutputStage(cfg, OutputConstants{1e-3, 20.0, 0.0}).emit(w).flags & auvgrav::engine::kFlagTiltLeak, 0u);
}

}  // namespace
