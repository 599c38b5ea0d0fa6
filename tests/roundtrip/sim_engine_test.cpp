// Round trip: the simulator (specific force from the ECEF trajectory, jets, GeographicLib gravitation)
// → the engine (ENU strap-down formulas, Eötvös, free-water, tide, IIR model). With every error source
// off, the engine must recover the simulated truth; the tolerances say how well the two independent
// computations agree.
#include "auvgrav/engine/pipeline.hpp"
#include "auvgrav/engine/time_offset.hpp"
#include "auvgrav/models/conventions.hpp"
#include "auvgrav/scenarios/simulator.hpp"
#include "../support/quiet_scenario.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

using namespace auvgrav;
using namespace auvgrav::scenarios;

namespace {

Scenario quiet() { return test::quiet_scenario(); }

Leg leg(Leg::Kind kind, double heading, double speed, double depth, double duration) {
  Leg l;
  l.kind = kind;
  l.heading_deg = heading;
  l.speed_mps = speed;
  l.depth_m = depth;
  l.duration_s = duration;
  return l;
}

struct Result {
  std::vector<engine::TrackPoint> track;
  std::vector<TruthSample> truth;
};

// Simulates and processes in one go (samples go straight from the simulator into the pipeline).
Result run(const Scenario& s, engine::EngineConfig cfg) {
  struct Feed : SimulationSink {
    engine::Pipeline* p;
    std::vector<TruthSample>* truth;
    void on_triax(const TriaxSample& x, const TruthSample& t) override {
      p->push_triax(x);
      truth->push_back(t);
    }
    void on_nav(const NavSample& x) override { p->push_nav(x); }
    void on_tie(const GravityTie&) override {}
  };
  Result r;
  engine::Pipeline p(cfg, drift::CalibrationModel::none(), [&](const engine::TrackPoint& t) { r.track.push_back(t); });
  Feed f;
  f.p = &p;
  f.truth = &r.truth;
  Simulator sim(s);
  sim.run(f);
  p.finish();
  const auto& c = p.counters();
  EXPECT_EQ(c.count(engine::Reject::kTriaxNoNavigation), 2);  // the first epoch and the last
  EXPECT_EQ(c.triax_used + 2, c.triax_in);
  return r;
}

engine::EngineConfig config_for(const Scenario& s) {
  engine::EngineConfig c;
  c.iir_corner_hz = s.sensor.iir_enabled ? s.sensor.iir_corner_hz : 0.0;
  c.tide = s.environment.tide_enabled;
  c.filter_length_s = 120;
  c.output_interval_s = 10;
  c.emit_edges = false;
  if (s.sensor.mount_enabled) {
    c.mount_pitch_deg = s.sensor.mount_pitch_deg;
    c.mount_roll_deg = s.sensor.mount_roll_deg;
    c.mount_yaw_deg = s.sensor.mount_yaw_deg;
  }
  for (int i = 0; i < 3; ++i) c.lever_arm_m[i] = s.sensor.lever_arm_m[i];
  return c;
}

double max_abs_anomaly_mgal(const Result& r) {
  double m = 0;
  for (const auto& p : r.track) m = std::max(m, std::abs(mgal_from_mps2(p.anomaly_mps2)));
  return m;
}

}  // namespace

// Static at the surface and at depth: anomaly 0 (no bodies), through normal gravity, free-water and tide.
TEST(RoundTrip, StaticSurfaceAndDepth) {
  Scenario s = quiet();
  s.trajectory.legs = {leg(Leg::Kind::kStatic, 0, 0, 0, 1800), leg(Leg::Kind::kStatic, 0, 0, 800, 3600)};
  s.trajectory.max_vertical_speed_mps = 1.0;
  auto r = run(s, config_for(s));
  ASSERT_GT(r.track.size(), 100u);
  EXPECT_LT(max_abs_anomaly_mgal(r), 0.01);
  // The tide correction is really applied (Longman ±0.15 mGal, here nonzero).
  double tmax = 0;
  for (const auto& p : r.track) tmax = std::max(tmax, std::abs(mgal_from_mps2(p.tide_mps2)));
  EXPECT_GT(tmax, 0.01);
}

// Straight legs east, north, west at 2 m/s and a speed change: Eötvös up to ~21 mGal is removed.
TEST(RoundTrip, EotvosOnStraightLegsSisgAndRisg) {
  Scenario s = quiet();
  s.trajectory.legs = {leg(Leg::Kind::kCruise, 90, 2.0, 200, 3600), leg(Leg::Kind::kCruise, 0, 2.0, 200, 3600),
                       leg(Leg::Kind::kCruise, 270, 1.0, 200, 3600)};
  for (auto mode : {engine::MotionMode::kSisg, engine::MotionMode::kRisg}) {
    auto cfg = config_for(s);
    cfg.mode = mode;
    auto r = run(s, cfg);
    ASSERT_GT(r.track.size(), 500u);
    double emax = 0;
    for (const auto& p : r.track) emax = std::max(emax, mgal_from_mps2(p.eotvos_mps2));
    EXPECT_NEAR(emax, 2 * 7.292115e-5 * std::cos(rad_from_deg(45)) * 2.0 * 1e5, 0.5);  // ≈ 20.6 mGal
    EXPECT_LT(max_abs_anomaly_mgal(r), 0.05) << engine::to_string(mode);
  }
}

// Full vehicle motion (heave, pitch, roll, heading wander), lever arm and mount, turns: SISG with the
// IIR-aware formulation recovers gravity.
TEST(RoundTrip, MotionLeverArmMountSisg) {
  Scenario s = quiet();
  s.motion = Motion{};
  s.sensor.mount_enabled = true;
  s.sensor.lever_arm_m[0] = 0.0;
  s.sensor.lever_arm_m[1] = 0.5;
  s.sensor.lever_arm_m[2] = -0.2;
  s.trajectory.legs = {leg(Leg::Kind::kCruise, 0, 1.5, 200, 3600), leg(Leg::Kind::kCruise, 90, 1.5, 200, 1200),
                       leg(Leg::Kind::kCruise, 180, 1.5, 200, 3600)};
  auto cfg = config_for(s);
  cfg.filter_length_s = 300;
  auto r = run(s, cfg);
  ASSERT_GT(r.track.size(), 500u);
  double ss = 0;
  for (const auto& p : r.track) ss += std::pow(mgal_from_mps2(p.anomaly_mps2), 2);
  const double rms = std::sqrt(ss / static_cast<double>(r.track.size()));
  RecordProperty("rms_mgal", std::to_string(rms));
  EXPECT_LT(rms, 0.05);
  EXPECT_LT(max_abs_anomaly_mgal(r), 0.2);
}

// Nav–triax clock offset by cross-correlation of vertical accelerations (heave ±0.3 m): the simulator's
// nav clock runs 0.35 s ahead; the estimate must find it.
TEST(RoundTrip, TimeOffsetEstimate) {
  Scenario s = quiet();
  s.motion = Motion{};
  s.navigation.time_offset_s = 0.35;
  s.navigation.errors_enabled = true;  // 1 cm depth noise and DVL noise included
  s.sensor.noise_enabled = true;
  s.trajectory.legs = {leg(Leg::Kind::kCruise, 0, 1.5, 100, 1800)};
  s.trajectory.legs.front().depth_m = 100;
  struct Keep : SimulationSink {
    std::vector<TriaxSample> t;
    std::vector<NavSample> n;
    void on_triax(const TriaxSample& x, const TruthSample&) override { t.push_back(x); }
    void on_nav(const NavSample& x) override { n.push_back(x); }
    void on_tie(const GravityTie&) override {}
  } k;
  Simulator(s).run(k);
  const auto est = engine::estimate_time_offset(k.t, k.n, 2.0, 0.16);
  EXPECT_TRUE(est.reliable) << est.message;
  EXPECT_NEAR(est.offset_s, 0.35, 0.05) << "correlation " << est.correlation;
}
