// The engine's dT/dt (EpochTerms::dtemp_dt_Kps, the thermal model's d term): the chord slope of the
// sensor temperature over the last 60 s, from the newest sample back to the last one at least 60 s older
// (engine/src/pipeline.cpp, push_triax). A fixed ring of 4 096 temperatures held 60 s only up to 68 Hz:
// at 200 Hz the window was 20.5 s. With T(t) = T0 + k·t², the chord over a window W ending at t has the
// slope k·(2t − W), so the window's length shows in the slope: 60 s against 20.5 s is 0.0079 K/s apart
// here, while the test allows the rounding of the temperatures' differences (1e-9 K/s).
#include "auvgrav/engine/pipeline.hpp"
#include "auvgrav/models/conventions.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

using namespace auvgrav;

namespace {

// The temperature of the test: a quadratic in the seconds since the start.
constexpr double kT0 = 10.0, kK = 1e-4;  // degC, K/s²
double temp_at(double t_s) { return kT0 + kK * t_s * t_s; }

// dT/dt at each epoch of `seconds` of triax at `rate_hz` over a vehicle at rest (10-Hz navigation).
std::vector<engine::EpochTerms> run(double rate_hz, double seconds) {
  engine::EngineConfig cfg;
  cfg.tide = false;
  std::vector<engine::EpochTerms> epochs;
  engine::Pipeline p(cfg, drift::CalibrationModel::none(), {}, [&](const engine::EpochTerms& e) { epochs.push_back(e); });
  const std::int64_t t0 = 1'700'000'000LL * kNsPerSecond;
  const auto triax_step = static_cast<std::int64_t>(std::llround(1e9 / rate_hz));
  const std::int64_t nav_step = 100'000'000;  // 10 Hz
  std::int64_t next_nav = t0 - 2 * nav_step;
  const auto n = static_cast<std::int64_t>(seconds * rate_hz);
  for (std::int64_t i = 0; i < n; ++i) {
    const std::int64_t t = t0 + i * triax_step;
    while (next_nav <= t + 2 * nav_step) {  // the navigation a little ahead, as a logger delivers it
      NavSample s;
      s.t_ns = next_nav;
      s.lat_deg = 45.0;
      s.lon_deg = 10.0;
      s.depth_m = 100.0;
      p.push_nav(s);
      next_nav += nav_step;
    }
    TriaxSample x;
    x.t_ns = t;
    x.az_mps2 = x.v_mps2 = 9.806;
    x.temp_degC = temp_at(seconds_from_ns(t - t0));
    p.push_triax(x);
  }
  p.finish();
  return epochs;
}

// The slope the engine should give at the sample i (0-based) of a logger at rate_hz.
double expected_slope(double rate_hz, std::int64_t i) {
  const double dt = 1.0 / rate_hz;
  const double t = static_cast<double>(i) * dt;
  // The last sample at least 60 s before t (or the first sample, early on).
  const double lag_samples = std::ceil(60.0 / dt - 1e-9);
  const double t_front = std::max(0.0, t - lag_samples * dt);
  return t > t_front ? (temp_at(t) - temp_at(t_front)) / (t - t_front) : 0.0;
}

}  // namespace

TEST(TemperatureRate, TheWindowIsSixtySecondsAtEveryLoggingRate) {
  for (double rate_hz : {1.0, 20.0, 100.0, 200.0}) {
    const double seconds = 150.0;
    const auto epochs = run(rate_hz, seconds);
    ASSERT_GT(epochs.size(), static_cast<std::size_t>(0.9 * seconds * rate_hz)) << rate_hz;
    const std::int64_t t0 = 1'700'000'000LL * kNsPerSecond;
    const auto triax_step = static_cast<std::int64_t>(std::llround(1e9 / rate_hz));
    std::size_t checked = 0;
    for (const auto& e : epochs) {
      const std::int64_t i = (e.t_sensor_ns - t0) / triax_step;
      if (static_cast<double>(i) / rate_hz < 90.0) continue;  // past the first 60 s (and the start-up)
      ASSERT_NEAR(e.dtemp_dt_Kps, expected_slope(rate_hz, i), 1e-9) << rate_hz << " Hz, sample " << i;
      ++checked;
    }
    // The epochs after 90 s, but those the navigation no longer covers at the end.
    EXPECT_GT(checked, static_cast<std::size_t>(0.5 * 60.0 * rate_hz)) << rate_hz;
  }
}
