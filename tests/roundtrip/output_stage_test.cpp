// The output stage run again over a run's kept windows (Pipeline::set_window_tap, Pipeline::output_stage)
// must give, bit for bit, what a run made with those output-stage settings emits: `process` replaces its
// second engine pass with it (the in-mission horizontal-bias estimate, mission_processing.cpp).
// The case has pitch and roll (the vehicle's own motion on), so the bias correction b·(ū − u_ref) and
// its σ move the anomaly, the sigma and the tilt-leak flags; the test checks that they do.
#include "auvgrav/engine/pipeline.hpp"
#include "auvgrav/models/conventions.hpp"
#include "auvgrav/scenarios/simulator.hpp"
#include "../support/quiet_scenario.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <vector>

using namespace auvgrav;
using namespace auvgrav::scenarios;

namespace {

struct Feed : SimulationSink {
  std::vector<engine::Pipeline*> p;
  void on_triax(const TriaxSample& x, const TruthSample&) override {
    for (auto* q : p) q->push_triax(x);
  }
  void on_nav(const NavSample& x) override {
    for (auto* q : p) q->push_nav(x);
  }
  void on_tie(const GravityTie&) override {}
};

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

}  // namespace

TEST(OutputStage, ReplayOfTheWindowsEqualsARunWithTheSettings) {
  Scenario s = test::quiet_scenario();
  s.motion.pitch.enabled = s.motion.roll.enabled = s.motion.heave.enabled = true;
  s.sensor.noise_enabled = true;
  s.sensor.log_rate_hz = 5.0;
  s.sensor.internal_rate_hz = 5.0;
  s.navigation.rate_hz = 5.0;
  s.trajectory.max_vertical_speed_mps = 0.5;
  s.trajectory.legs = {test::leg(Leg::Kind::kCruise, 90, 1.5, 200, 3600), test::leg(Leg::Kind::kCruise, 0, 1.5, 800, 3600)};
  engine::EngineConfig with;
  with.filter_length_s = 120;
  with.output_interval_s = 10;
  with.tilt_reference_set = true;
  with.tilt_reference_up[0] = 0.002;
  with.tilt_reference_up[1] = -0.001;
  with.horizontal_bias_set = true;
  with.horizontal_bias_estimate_mps2[0] = 3.0e-4;  // 30 mGal, a tumble's size
  with.horizontal_bias_estimate_mps2[1] = -2.0e-4;
  const double cov[4] = {4e-10, 1e-11, 1e-11, 9e-10};
  std::memcpy(with.horizontal_bias_cov_mps2sq, cov, sizeof cov);
  engine::EngineConfig without = with;
  without.horizontal_bias_set = false;

  std::vector<engine::TrackPoint> direct, plain;
  std::vector<engine::FilteredWindow> windows;
  engine::Pipeline a(with, drift::CalibrationModel::none(), [&](const engine::TrackPoint& p) { direct.push_back(p); });
  engine::Pipeline b(without, drift::CalibrationModel::none(), [&](const engine::TrackPoint& p) { plain.push_back(p); });
  b.set_window_tap([&](const engine::FilteredWindow& w) { windows.push_back(w); });
  Feed f;
  f.p = {&a, &b};
  Simulator sim(s);
  sim.run(f);
  a.finish();
  b.finish();
  ASSERT_GT(direct.size(), 500u);
  ASSERT_EQ(windows.size(), direct.size());
  ASSERT_EQ(plain.size(), direct.size());

  engine::OutputStage stage = b.output_stage(with);
  std::size_t moved = 0, flags_changed = 0;
  for (std::size_t i = 0; i < windows.size(); ++i) {
    const engine::TrackPoint r = stage.emit(windows[i]);
    const engine::TrackPoint& d = direct[i];
    ASSERT_EQ(r.t_ns, d.t_ns) << i;
    ASSERT_EQ(r.flags, d.flags) << i;
    for (const auto field : {&engine::TrackPoint::g_obs_mps2, &engine::TrackPoint::kinematic_mps2,
                             &engine::TrackPoint::eotvos_mps2, &engine::TrackPoint::anomaly_mps2,
                             &engine::TrackPoint::sigma_mps2, &engine::TrackPoint::lat_deg, &engine::TrackPoint::lon_deg,
                             &engine::TrackPoint::depth_m, &engine::TrackPoint::heading_deg, &engine::TrackPoint::speed_mps,
                             &engine::TrackPoint::tide_mps2, &engine::TrackPoint::half_wavelength_m,
                             &engine::TrackPoint::up_x, &engine::TrackPoint::up_y})
      ASSERT_TRUE(same_bits(r.*field, d.*field)) << "output " << i << ": " << r.*field << " vs " << d.*field;
    if (std::abs(d.anomaly_mps2 - plain[i].anomaly_mps2) > 1e-7) ++moved;  // 0.01 mGal
    if (d.flags != plain[i].flags) ++flags_changed;
  }
  EXPECT_EQ(stage.outputs(), a.counters().outputs);
  EXPECT_EQ(stage.outputs_flagged(), a.counters().outputs_flagged);
  // The settings matter in this case (otherwise the equality above proves nothing).
  EXPECT_GT(moved, direct.size() / 2);
  std::printf("output stage replay: %zu outputs equal bit for bit; the bias setting moved %zu anomalies by > 0.01 mGal "
              "and changed %zu flags\n", direct.size(), moved, flags_changed);
}
