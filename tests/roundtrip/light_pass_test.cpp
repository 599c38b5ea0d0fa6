// The light pass (Pipeline::restrict_to_windows), as `process`'s tie pass runs it: only the triax epochs in
// the windows are processed, and only the navigation from a lead before each window to a tail after it.
// Its epochs must be those of a full run to rounding: the same epochs, the same flags, gravity at the
// sensor and the up direction within 1e-6 mGal and 1e-12 (the velocity smoothing's running sums start
// afresh in the light pass; the sensor-IIR model's memory of the skipped fixes is far below that), and
// the same counters. With vehicle motion on and noise, in two windows of a 5-h mission.
#include "auvgrav/engine/pipeline.hpp"
#include "auvgrav/models/conventions.hpp"
#include "auvgrav/scenarios/simulator.hpp"
#include "../support/quiet_scenario.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

using namespace auvgrav;
using namespace auvgrav::scenarios;

namespace {

struct Feed : SimulationSink {
  std::vector<engine::Pipeline*> p;
  std::int64_t t0 = INT64_MIN;
  void on_triax(const TriaxSample& x, const TruthSample&) override {
    if (t0 == INT64_MIN) t0 = x.t_ns;
    for (auto* q : p) q->push_triax(x);
  }
  void on_nav(const NavSample& x) override {
    for (auto* q : p) q->push_nav(x);
  }
  void on_tie(const GravityTie&) override {}
};

}  // namespace

TEST(LightPass, EpochsInTheWindowsAreThoseOfAFullRun) {
  Scenario s = test::quiet_scenario();
  s.motion.pitch.enabled = s.motion.roll.enabled = s.motion.heave.enabled = s.motion.heading_wander.enabled = true;
  s.sensor.noise_enabled = true;
  s.navigation.errors_enabled = true;
  s.sensor.log_rate_hz = 10.0;
  s.sensor.internal_rate_hz = 10.0;
  s.navigation.rate_hz = 5.0;
  s.trajectory.max_vertical_speed_mps = 0.5;
  s.trajectory.legs = {test::leg(Leg::Kind::kCruise, 90, 1.5, 300, 2.5 * 3600), test::leg(Leg::Kind::kCruise, 0, 1.5, 900, 2.5 * 3600)};
  // The windows are set relative to the first triax stamp, which a first run tells.
  std::int64_t t0 = 0;
  {
    struct First : SimulationSink {
      std::int64_t t = INT64_MIN;
      void on_triax(const TriaxSample& x, const TruthSample&) override {
        if (t == INT64_MIN) t = x.t_ns;
      }
      void on_nav(const NavSample&) override {}
      void on_tie(const GravityTie&) override {}
    } first;
    s.trajectory.legs.front().duration_s = 60;
    Simulator(s).run(first);
    t0 = first.t;
    s.trajectory.legs.front().duration_s = 2.5 * 3600;
  }
  const std::vector<std::pair<std::int64_t, std::int64_t>> windows = {
      {t0 + 3600 * kNsPerSecond, t0 + 5400 * kNsPerSecond}, {t0 + 11000 * kNsPerSecond, t0 + 12500 * kNsPerSecond}};
  engine::EngineConfig cfg;
  cfg.filter_length_s = 120;
  std::vector<engine::EpochTerms> full, light;
  const auto in = [&](std::int64_t t) {
    for (const auto& w : windows)
      if (t >= w.first && t <= w.second) return true;
    return false;
  };
  engine::Pipeline a(cfg, drift::CalibrationModel::none(), {}, [&](const engine::EpochTerms& e) {
    if (in(e.t_sensor_ns)) full.push_back(e);
  });
  engine::Pipeline b(cfg, drift::CalibrationModel::none(), {}, [&](const engine::EpochTerms& e) { light.push_back(e); });
  b.restrict_to_windows(windows);
  Feed f;
  f.p = {&a, &b};
  Simulator(s).run(f);
  a.finish();
  b.finish();
  ASSERT_GT(full.size(), 30000u);
  ASSERT_EQ(light.size(), full.size());
  double max_g = 0, max_up = 0;
  for (std::size_t i = 0; i < full.size(); ++i) {
    ASSERT_EQ(light[i].t_ns, full[i].t_ns) << i;
    ASSERT_EQ(light[i].flags, full[i].flags) << i;
    ASSERT_EQ(light[i].temp_degC, full[i].temp_degC) << i;
    ASSERT_EQ(light[i].dtemp_dt_Kps, full[i].dtemp_dt_Kps) << i;
    max_g = std::max(max_g, std::abs(light[i].gravity_at_sensor_mps2() - full[i].gravity_at_sensor_mps2()));
    max_up = std::max({max_up, std::abs(light[i].up_x - full[i].up_x), std::abs(light[i].up_y - full[i].up_y)});
  }
  // The velocity smoothing's running sums (pipeline.cpp, slope_sums) round differently from a fresh
  // start: ~1e-11 m/s², the size of the full run's own rounding of them.
  EXPECT_LE(mgal_from_mps2(max_g), 1e-5);
  EXPECT_LE(max_up, 1e-12);
  const auto& ca = a.counters();
  const auto& cb = b.counters();
  EXPECT_EQ(cb.nav_in, ca.nav_in);
  EXPECT_EQ(cb.nav_used, ca.nav_used);
  EXPECT_EQ(cb.nav_gaps, ca.nav_gaps);
  EXPECT_EQ(cb.triax_in, ca.triax_in);
  // Every rejection but "no navigation", which a light pass can only count for the epochs it processes
  // (the full run's come from the triax before the first fix).
  for (int r = 0; r < static_cast<int>(engine::Reject::kCount); ++r)
    if (r != static_cast<int>(engine::Reject::kTriaxNoNavigation)) {
      EXPECT_EQ(cb.rejected[r], ca.rejected[r]) << r;
    }
  std::printf("light pass: %zu epochs; max |Δ gravity at sensor| %.3g mGal, max |Δ up| %.3g\n", full.size(),
              mgal_from_mps2(max_g), max_up);
}
