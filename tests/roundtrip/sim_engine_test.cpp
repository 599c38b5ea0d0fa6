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
#include <cstdio>
#include <random>
#include <vector>

using namespace auvgrav;
using namespace auvgrav::scenarios;

namespace {

Scenario quiet() { return test::quiet_scenario(); }

using test::leg;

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
  c.mount_sigma_deg = 0.0;  // the angles are the simulator's own
  c.attitude_bias_deg = s.navigation.errors_enabled ? s.navigation.pitch_roll_bias_deg : 0.0;  // its stated σ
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

// Horizontal-axis biases leak into gravity when the sensor tilts: (u_x b_x + u_y b_y), u the up direction
// in the sensor frame. In an 18° descent (0.5 m/s down at 1.5 m/s) the simulator's −15 mGal Y (forward)
// bias moves the anomaly by 4.7 mGal. The engine cannot remove what it does not know, but it must say so:
// sigma includes σ_h·|u_h| (σ_h = horizontal_bias_mps2, 20 mGal) and the outputs are flagged
// kFlagTiltLeak; level outputs are not.
TEST(RoundTrip, TiltedSensorHorizontalBiasLeakIsInSigmaAndFlagged) {
  Scenario s = quiet();
  s.sensor.bias_enabled = true;
  s.sensor.bias_mgal[0] = 20.0;
  s.sensor.bias_mgal[1] = -15.0;
  s.sensor.bias_mgal[2] = 0.0;  // the vertical bias is what ties calibrate; here only the leak remains
  s.trajectory.legs = {leg(Leg::Kind::kCruise, 0, 1.5, 0, 1800), leg(Leg::Kind::kCruise, 0, 1.5, 600, 4000)};
  for (auto mode : {engine::MotionMode::kSisg, engine::MotionMode::kRisg}) {
    auto cfg = config_for(s);
    cfg.mode = mode;
    auto r = run(s, cfg);
    ASSERT_GT(r.track.size(), 300u);
    // The true pitch over the output's window (120 s): its extremes.
    auto pitch_range = [&](std::int64_t t_ns) {
      double lo = 90, hi = -90;
      for (const auto& x : r.truth) {
        if (std::llabs(x.t_ns - t_ns) > 60 * kNsPerSecond) continue;
        lo = std::min(lo, x.pitch_deg);
        hi = std::max(hi, x.pitch_deg);
      }
      return std::make_pair(lo, hi);
    };
    int level = 0, steep = 0;
    double max_leak = 0;
    for (const auto& p : r.track) {
      const auto [lo, hi] = pitch_range(p.t_ns);
      const double e = mgal_from_mps2(p.anomaly_mps2), sigma = mgal_from_mps2(p.sigma_mps2);
      if (std::max(std::abs(lo), std::abs(hi)) < 0.05) {  // level: no leak, no flag
        ++level;
        EXPECT_EQ(p.flags & engine::kFlagTiltLeak, 0u);
        EXPECT_LT(std::abs(e), 0.05);
        EXPECT_LT(sigma, 0.1);
      } else if (std::abs(hi - lo) < 0.5 && std::abs(lo) > 15) {  // a steady, steep descent
        ++steep;
        const double expect = 20.0 * std::sin(rad_from_deg(std::abs(lo + hi) / 2));  // σ_h·|u_h|
        EXPECT_NE(p.flags & engine::kFlagTiltLeak, 0u) << lo;
        EXPECT_NEAR(sigma, expect, 0.05 * expect) << lo;
        // The actual leak is b_y·sin(pitch): the sensor's Y axis is forward (body RFU), no roll. Real,
        // and covered by sigma.
        EXPECT_NEAR(std::abs(e), 15.0 * std::sin(rad_from_deg(std::abs(lo + hi) / 2)), 0.2) << lo;
        EXPECT_LT(std::abs(e), 2 * sigma) << lo;
        max_leak = std::max(max_leak, std::abs(e));
      }
    }
    EXPECT_GT(level, 100) << engine::to_string(mode);
    EXPECT_GT(steep, 10) << engine::to_string(mode);  // 16 outputs (160 s) of steady 18.4° pitch
    RecordProperty("max_leak_mgal_" + engine::to_string(mode), std::to_string(max_leak));
  }
}

// A mount that is not what the configuration says: the simulator's 0.3° pitch / −0.2° roll / 0.5° yaw, the
// engine told 0° and not told how well it knows them (mount_sigma_deg 0.5, "not measured"). Leaving rest
// and turning, the horizontal specific force leaks δ·(u × a) into gravity (the demo mission processed
// without a configuration: −7.3 mGal at σ 0.42 at its launch). Sigma must cover it and the outputs be
// flagged; told σ = 0 (what the engine assumed before), the same errors are many σ.
TEST(RoundTrip, UnmeasuredMountLeaksAccelerationsIntoSigmaAndTheFlag) {
  Scenario s = quiet();
  s.sensor.mount_enabled = true;
  s.trajectory.legs = {leg(Leg::Kind::kStatic, 0, 0, 0, 900), leg(Leg::Kind::kCruise, 0, 1.5, 0, 1200),
                       leg(Leg::Kind::kCruise, 90, 1.5, 0, 1200), leg(Leg::Kind::kCruise, 180, 1.5, 0, 1200)};
  auto cfg = config_for(s);
  cfg.mount_pitch_deg = cfg.mount_roll_deg = cfg.mount_yaw_deg = 0.0;
  cfg.mount_sigma_deg = 0.5;
  const auto r = run(s, cfg);
  ASSERT_GT(r.track.size(), 300u);
  auto old = cfg;
  old.mount_sigma_deg = 0.0;
  const auto r_old = run(s, old);
  ASSERT_EQ(r_old.track.size(), r.track.size());
  // The wrong up direction also costs a constant −g|δ|²/2 (19.4 mGal here): what a tie's b0 takes. The
  // rest before the start is the tie: its mean error is removed, as b0 would.
  double ref = 0;
  int n_ref = 0;
  for (const auto& p : r.track) {
    if (p.speed_mps > 0.01) break;
    ref += mgal_from_mps2(p.anomaly_mps2);
    ++n_ref;
  }
  ASSERT_GT(n_ref, 30);
  ref /= n_ref;
  EXPECT_NEAR(ref, -19.4, 1.0);  // g·|δ|²/2 with |δ| = 0.36° (pitch 0.3°, roll −0.2°)
  int leaking = 0, old_within_2 = 0;
  double sum_z2 = 0, max_e = 0;
  for (std::size_t i = 0; i < r.track.size(); ++i) {
    const auto& p = r.track[i];
    const double e = mgal_from_mps2(p.anomaly_mps2) - ref, sigma = mgal_from_mps2(p.sigma_mps2);
    ASSERT_EQ(r_old.track[i].anomaly_mps2, p.anomaly_mps2);  // sigma changes, the anomaly does not
    EXPECT_LE(std::abs(e), 2.0 * sigma + 0.05) << i;          // covered everywhere
    max_e = std::max(max_e, std::abs(e));
    if (std::abs(e) < 0.5) continue;
    ++leaking;
    EXPECT_NE(p.flags & engine::kFlagTiltLeak, 0u) << i;
    sum_z2 += (e / sigma) * (e / sigma);
    if (std::abs(e) <= 2.0 * mgal_from_mps2(r_old.track[i].sigma_mps2)) ++old_within_2;
  }
  const double rms_z = std::sqrt(sum_z2 / std::max(1, leaking));
  std::printf("mount leak: max |e| %.2f mGal; %d outputs above 0.5 mGal, RMS e/σ %.2f; within 2σ of the old sigma: %d\n",
              max_e, leaking, rms_z, old_within_2);
  EXPECT_GE(leaking, 5);  // the leak was really there (turns and the start)
  // Not absurdly wide either: the true δ (0.3°, −0.2°) against σ 0.5° per axis.
  EXPECT_GT(rms_z, 0.2);
  EXPECT_LT(rms_z, 1.5);
  EXPECT_LT(old_within_2, leaking / 2);  // the old sigma missed them
}

// The navigation's pitch/roll noise on a lever arm: the lever's acceleration is a second derivative of
// the attitude, and the node's rotation is noisy by the same noise, so the three-point stencil's product
// was rectified into a fluctuating bias (0.18 mGal RMS on the survey for 0.05° on a 0.5 m lever). With
// the derivative from the quadratic fit over ±0.5 s the bias is 1/86 of the stencil's: the track with the
// lever against the same mission (the same noise) without it, no ties here to take the bias out (6.04 mGal
// RMS with the stencil, 0.071 now; the rest is the fit's own, smaller rectified bias).
TEST(RoundTrip, AttitudeNoiseOnTheLeverArm) {
  Scenario s = quiet();
  s.navigation.errors_enabled = true;
  s.navigation.position_drift_fraction = 0;
  s.navigation.fix_sigma_m = 0;
  s.navigation.velocity_noise_mps = s.navigation.velocity_bias_mps = 0;
  s.navigation.heading_noise_deg = s.navigation.heading_bias_deg = 0;
  s.navigation.pitch_roll_bias_deg = 0;
  s.navigation.depth_noise_m = 0;
  s.navigation.pitch_roll_noise_deg = 0.05;
  s.trajectory.legs = {leg(Leg::Kind::kCruise, 0, 1.5, 200, 3600), leg(Leg::Kind::kCruise, 180, 1.5, 200, 3600)};
  Scenario s0 = s;
  s.sensor.lever_arm_m[1] = 0.5;
  s.sensor.lever_arm_m[2] = -0.2;
  auto cfg = config_for(s), cfg0 = config_for(s0);
  cfg.filter_length_s = cfg0.filter_length_s = 300;
  const auto r = run(s, cfg), r0 = run(s0, cfg0);
  ASSERT_EQ(r.track.size(), r0.track.size());
  ASSERT_GT(r.track.size(), 500u);
  double ss = 0;
  for (std::size_t i = 0; i < r.track.size(); ++i) {
    ASSERT_EQ(r.track[i].t_ns, r0.track[i].t_ns);
    ss += std::pow(mgal_from_mps2(r.track[i].anomaly_mps2 - r0.track[i].anomaly_mps2), 2);
  }
  const double rms = std::sqrt(ss / static_cast<double>(r.track.size()));
  std::printf("0.05 deg attitude noise: track with the 0.5 m lever minus without, RMS %.4f mGal\n", rms);
  EXPECT_LT(rms, 0.15);
}

// Nav–triax clock offset by cross-correlation of vertical accelerations (heave ±0.3 m) on a 30-min cruise
// with the scenario's motion (roll amplitude roll_deg), nav clock offset_s ahead, 1 cm depth noise, DVL
// and sensor noise included.
namespace {
// duplicate_every > 0: every so many fixes is logged twice (a logger's repeated line).
engine::TimeOffsetEstimate offset_on_cruise(double offset_s, double roll_deg, int duplicate_every = 0) {
  Scenario s = quiet();
  s.motion = Motion{};
  s.motion.roll.amplitude = roll_deg;
  s.navigation.time_offset_s = offset_s;
  s.navigation.errors_enabled = true;
  s.sensor.noise_enabled = true;
  s.trajectory.legs = {leg(Leg::Kind::kCruise, 0, 1.5, 100, 1800)};
  s.trajectory.legs.front().depth_m = 100;
  struct Keep : SimulationSink {
    std::vector<TriaxSample> t;
    std::vector<NavSample> n;
    void on_triax(const TriaxSample& x, const TruthSample&) override { t.push_back(x); }
    int every = 0;
    void on_nav(const NavSample& x) override {
      n.push_back(x);
      if (every > 0 && n.size() % static_cast<std::size_t>(every) == 0) n.push_back(x);
    }
    void on_tie(const GravityTie&) override {}
  } k;
  k.every = duplicate_every;
  Simulator(s).run(k);
  return engine::estimate_time_offset(k.t, k.n, 2.0, 0.16);
}
}  // namespace

// The simulator's nav clock runs 0.35 s ahead; the estimate must find it.
TEST(RoundTrip, TimeOffsetEstimate) {
  const auto est = offset_on_cruise(0.35, Motion{}.roll.amplitude);
  EXPECT_TRUE(est.reliable) << est.message;
  EXPECT_NEAR(est.offset_s, 0.35, 0.05) << "correlation " << est.correlation;
}

// Every 37th fix logged twice: the duplicates are dropped, as the pipeline drops them. Kept, each had made
// the estimator's IIR model skip a step without its time: here 0.111 s off, and 0.173 s for a true 0 on
// the survey with 1 % of its fixes twice at random (seed 9101), which `process` then applied although
// estimate_time_offset was off (its check of the configured offset takes a reliable estimate): 0.174 mGal
// RMS and max 1.29 mGal against 0.163 and 0.77.
TEST(RoundTrip, TimeOffsetEstimateWithDuplicatedFixes) {
  for (const double offset_s : {0.0, 0.35}) {
    const auto est = offset_on_cruise(offset_s, Motion{}.roll.amplitude, 37);
    EXPECT_TRUE(est.reliable) << est.message;
    EXPECT_NEAR(est.offset_s, offset_s, 0.015) << "correlation " << est.correlation;  // 0.111 s off before
    EXPECT_GT(est.correlation, 0.95);  // 0.999 as without the duplicates (0.450 before)
  }
}

// The same under a 10° roll (0.02–0.1 Hz) with the heave: the IIR shortens the turning sensor's up vector,
// so V falls with the attitude rate by as much as the heave moves it. The estimator used to predict V
// from the heave alone; its peak then sat 60 ms off a true offset of 0 on the survey (seed 93), and
// `process` applied the 60 ms (it uses a reliable estimate more than 50 ms from the configured offset):
// 0.84 mGal RMS with error-free data, against 0.21 with the rotation's term in the prediction.
TEST(RoundTrip, TimeOffsetEstimateUnderHarshRoll) {
  for (const double offset_s : {0.0, 0.35}) {
    const auto est = offset_on_cruise(offset_s, 10.0);
    std::printf("10 deg roll, true offset %.2f s: estimate %.4f s (correlation %.3f)\n", offset_s, est.offset_s,
                est.correlation);
    EXPECT_TRUE(est.reliable) << est.message;
    EXPECT_NEAR(est.offset_s, offset_s, 0.015) << "correlation " << est.correlation;
  }
}

// Irregular navigation: fixes missing at random and time stamps with ±20 ms of jitter must leave the
// track where the intact record puts it. Kinematic accelerations are second differences of the pressure
// depth (1 cm noise here): on the raw uneven steps the stencils do not telescope through the IIR and
// the noise leaks into gravity (tens of mGal for 5 % dropped fixes, before the engine put the fixes on a
// uniform grid); on the grid the difference to the intact run is a small fraction of a mGal.
namespace {

struct IrregularFeed : SimulationSink {
  engine::Pipeline* p = nullptr;
  double drop = 0, jitter_s = 0;
  std::mt19937_64 rng{20261218};
  void on_triax(const TriaxSample& x, const TruthSample&) override { p->push_triax(x); }
  void on_nav(const NavSample& x) override {
    std::uniform_real_distribution<double> u(0.0, 1.0);
    if (drop > 0 && u(rng) < drop) return;
    NavSample y = x;
    if (jitter_s > 0) y.t_ns += static_cast<std::int64_t>(std::llround((2 * u(rng) - 1) * jitter_s * 1e9));
    p->push_nav(y);
  }
  void on_tie(const GravityTie&) override {}
};

std::vector<engine::TrackPoint> run_irregular(const Scenario& s, const engine::EngineConfig& cfg, double drop,
                                              double jitter_s) {
  std::vector<engine::TrackPoint> track;
  engine::Pipeline p(cfg, drift::CalibrationModel::none(), [&](const engine::TrackPoint& t) { track.push_back(t); });
  IrregularFeed f;
  f.p = &p;
  f.drop = drop;
  f.jitter_s = jitter_s;
  Simulator sim(s);
  sim.run(f);
  p.finish();
  return track;
}

// RMS anomaly of the unflagged-by-edge/gap outputs: with no bodies, the truth is zero and this is the error.
double rms_error_mgal(const std::vector<engine::TrackPoint>& t, std::size_t* n_out, double* rms_sigma_mgal = nullptr) {
  double ss = 0, s2 = 0;
  std::size_t n = 0;
  for (const auto& p : t) {
    if ((p.flags & (engine::kFlagFilterEdge | engine::kFlagNavGap)) != 0) continue;
    ss += std::pow(mgal_from_mps2(p.anomaly_mps2), 2);
    s2 += std::pow(mgal_from_mps2(p.sigma_mps2), 2);
    ++n;
  }
  if (rms_sigma_mgal) *rms_sigma_mgal = n ? std::sqrt(s2 / static_cast<double>(n)) : INFINITY;
  *n_out = n;
  return n ? std::sqrt(ss / static_cast<double>(n)) : INFINITY;
}

// A cruise at 200 m with the scenario's motion whose only error is the pressure depth's white noise.
Scenario depth_noise_only_cruise(double duration_s, double depth_noise_m) {
  Scenario s = quiet();
  s.motion = Motion{};
  s.navigation.errors_enabled = true;
  auto& nv = s.navigation;
  nv.position_drift_fraction = 0, nv.fix_interval_s = 0, nv.fix_sigma_m = 0;
  nv.velocity_noise_mps = nv.velocity_bias_mps = 0;
  nv.heading_noise_deg = nv.heading_bias_deg = nv.pitch_roll_noise_deg = nv.pitch_roll_bias_deg = 0;
  nv.depth_noise_m = depth_noise_m;
  s.trajectory.legs = {leg(Leg::Kind::kCruise, 0, 1.5, 200, duration_s)};
  return s;
}

}  // namespace

TEST(RoundTrip, DroppedAndJitteredNavFixesLeaveTheTrack) {
  Scenario s = depth_noise_only_cruise(3600, 0.01);  // only the pressure depth's noise: the term that leaked
  s.sensor.lever_arm_m[1] = 0.5;
  s.trajectory.legs = {leg(Leg::Kind::kCruise, 0, 1.5, 200, 3600), leg(Leg::Kind::kCruise, 90, 1.5, 200, 1800)};
  auto cfg = config_for(s);
  cfg.filter_length_s = 300;
  std::size_t n0 = 0;
  double s0 = 0;
  const double e0 = rms_error_mgal(run_irregular(s, cfg, 0, 0), &n0, &s0);
  ASSERT_GT(n0, 400u);
  std::printf("intact: RMS error %.4f mGal, RMS sigma %.4f mGal over %zu outputs\n", e0, s0, n0);
  EXPECT_GT(e0, 0.005);  // the depth noise is visible at all (else the comparison says nothing)
  EXPECT_LT(e0, 0.2);
  for (auto [drop, jitter] : {std::pair{0.01, 0.0}, std::pair{0.05, 0.0}, std::pair{0.30, 0.0}, std::pair{0.0, 0.02},
                              std::pair{0.05, 0.02}}) {
    std::size_t n = 0;
    double sg = 0;
    const double e = rms_error_mgal(run_irregular(s, cfg, drop, jitter), &n, &sg);
    std::printf("drop %.2f jitter %.3f s: RMS error %.4f mGal, RMS sigma %.4f mGal over %zu outputs\n", drop, jitter,
                e, sg, n);
    EXPECT_GE(n, n0 * 9 / 10) << "drop " << drop << " jitter " << jitter;
    // Target of the issue: irregular navigation costs no more than the intact run's RMS grown by what
    // the data lose, within 10 % (the noise realisation differs, so a floor of 0.02 mGal on top). What
    // they lose is the depth noise's interpolation weight (≈ 1.3× at 30 % missing fixes), which sigma
    // carries and DepthNoiseSigmaFollowsMissingFixes checks against the error; the bound scales e0
    // by the sigma's growth. (Until the up vector's IIR model followed the arc, e0 held a 0.04-mGal
    // motion error that the plain 1.1·e0 also allowed for: 0.118 then, 0.111 now.)
    const double growth = std::max(1.0, sg / s0);
    EXPECT_LT(growth, 1.4) << "drop " << drop << " jitter " << jitter;
    EXPECT_LT(e, 1.1 * e0 * growth + 0.02) << "drop " << drop << " jitter " << jitter;
  }
}

// The depth-noise term of sigma when the triax samples fall between the navigation's nodes: 1-Hz fixes
// under a 10-Hz log. Its gain (pipeline.cpp, compute_depth_noise_gain) sampled the IIR model's response
// to a depth impulse without the interpolation's ramp from the node before it, so the response no longer
// summed to the second difference's zero, and sigma's depth term was 7.3× the error it stands for (on
// the survey at these rates: 98 % within 1σ). Measured here: the same mission with and without the depth
// noise (its own random stream: the rest is the same), the tracks' difference against the term.
TEST(RoundTrip, DepthNoiseSigmaWithTheTriaxFasterThanTheNavigation) {
  Scenario s = depth_noise_only_cruise(6 * 3600.0, 0.05);
  s.navigation.rate_hz = 1.0;
  s.sensor.log_rate_hz = 10.0;
  Scenario s0 = s;
  s0.navigation.depth_noise_m = 0.0;
  auto cfg = config_for(s);
  cfg.filter_length_s = 300;
  cfg.sensor_white_mps2_per_rthz = 0;
  cfg.velocity_noise_mps = 0;
  cfg.depth_noise_m = 0.05;
  const auto r = run_irregular(s, cfg, 0, 0), r0 = run_irregular(s0, cfg, 0, 0);
  ASSERT_EQ(r.size(), r0.size());
  std::size_t n = 0;
  double ss = 0, s2 = 0, s02 = 0;
  for (std::size_t i = 0; i < r.size(); ++i) {
    ASSERT_EQ(r[i].t_ns, r0[i].t_ns);
    if ((r[i].flags & (engine::kFlagFilterEdge | engine::kFlagNavGap)) != 0) continue;
    ss += std::pow(mgal_from_mps2(r[i].anomaly_mps2 - r0[i].anomaly_mps2), 2);
    s2 += std::pow(mgal_from_mps2(r[i].sigma_mps2), 2);
    s02 += std::pow(mgal_from_mps2(r0[i].sigma_mps2), 2);  // the other terms (the tilt leak), the same in both
    ++n;
  }
  ASSERT_GT(n, 2000u);
  const double e = std::sqrt(ss / static_cast<double>(n)), term = std::sqrt(std::max(0.0, (s2 - s02) / static_cast<double>(n)));
  std::printf("1-Hz nav, 10-Hz triax, 5 cm depth noise: its error %.4f mGal, its sigma term %.4f mGal\n", e, term);
  // The gain is 3.76 mGal/m at these rates (0.19 mGal for 5 cm, the depth noise estimated from the fixes);
  // it was 27.7 (1.38 mGal).
  EXPECT_GT(term, 0.15);
  EXPECT_LT(term, 0.23);
  // About 72 independent filter windows over 6 h: ±20 % covers the scatter of an RMS from them.
  EXPECT_GT(e / term, 0.8);
  EXPECT_LT(e / term, 1.25);
}

// Sigma follows the interpolation: a missing fix's grid node is interpolated from its neighbours, so
// the remaining fixes' depth noise reaches the second differences with more weight each, and the
// output error grows (≈ 1.2× at 30 % missing). The depth-noise variance carried per grid node
// (GridSample::noise_q) must raise sigma by the same factor, and sigma must still match the error.
TEST(RoundTrip, DepthNoiseSigmaFollowsMissingFixes) {
  const Scenario s = depth_noise_only_cruise(3 * 3600.0, 0.02);
  auto cfg = config_for(s);
  cfg.filter_length_s = 300;
  cfg.sensor_white_mps2_per_rthz = 0;  // sigma = the depth-noise term alone
  cfg.velocity_noise_mps = 0;
  cfg.depth_noise_m = 0.02;
  const auto stats = [&](double drop, double* err_rms, double* sig_rms) {
    std::size_t n = 0;
    double ss = 0, s2 = 0;
    for (const auto& p : run_irregular(s, cfg, drop, 0)) {
      if ((p.flags & (engine::kFlagFilterEdge | engine::kFlagNavGap)) != 0) continue;
      ss += std::pow(mgal_from_mps2(p.anomaly_mps2), 2);
      s2 += std::pow(mgal_from_mps2(p.sigma_mps2), 2);
      ++n;
    }
    ASSERT_GT(n, 800u);
    *err_rms = std::sqrt(ss / static_cast<double>(n));
    *sig_rms = std::sqrt(s2 / static_cast<double>(n));
  };
  double e0 = 0, s0 = 0, e30 = 0, s30 = 0;
  stats(0.0, &e0, &s0);
  stats(0.30, &e30, &s30);
  std::printf("intact: error %.4f sigma %.4f mGal; 30 %% missing: error %.4f sigma %.4f mGal\n", e0, s0, e30, s30);
  // Sigma rises with the missing fixes (expected ≈ 1.15–1.2 for 30 % missing at random)...
  EXPECT_GT(s30 / s0, 1.08);
  EXPECT_LT(s30 / s0, 1.35);
  // ...and states the error: RMS error / RMS sigma near 1 in both (about 36 independent filter windows:
  // ±25 % covers the scatter of an RMS from them).
  EXPECT_GT(e0 / s0, 0.75);
  EXPECT_LT(e0 / s0, 1.3);
  EXPECT_GT(e30 / s30, 0.75);
  EXPECT_LT(e30 / s30, 1.3);
}

// The IIR model is primed on the first navigation node as if the input had been constant for ever; the
// sensor's own IIR remembers the motion before it (here the simulator's, primed on the specific force at
// its start). At a dock at the surface, heave and attitude motion make the two differ by up to a tenth
// of g, and the difference decays over about 15 τ: a 60-s boxcar that reaches into it erred by hundreds
// of mGal, unflagged (−222 mGal at σ 1 mGal on the CLI tests' short survey). Epochs within 20 τ of the
// priming are now flagged filter edge (iir_model.hpp kIirWarmupTau), and no more than those.
TEST(RoundTrip, TheIirModelsWarmUpIsFlaggedAsAnEdge) {
  Scenario s = quiet();
  s.motion = Motion{};  // heave ±0.3 m, pitch ±1°, roll ±0.5° at 0.02–0.1 Hz, heading wander
  s.trajectory.legs = {leg(Leg::Kind::kStatic, 0, 0, 0, 1200)};
  engine::EngineConfig cfg = config_for(s);
  cfg.filter_kind = engine::FilterKind::kBoxcar;
  cfg.filter_length_s = 60;
  cfg.output_interval_s = 5;
  cfg.emit_edges = true;
  const auto r = run(s, cfg);
  ASSERT_GT(r.track.size(), 200u);
  const std::int64_t t0 = r.truth.front().t_ns;
  const double tau_s = 1.0 / (2.0 * M_PI * s.sensor.iir_corner_hz);
  double worst_unflagged = 0, worst_warm = 0;
  for (const auto& p : r.track) {
    const double err = std::abs(mgal_from_mps2(p.anomaly_mps2));  // no bodies: the truth is 0
    // The IIR delay restamps the epochs 5τ early; the window reaches half the filter back from the output.
    const double window_start_s = seconds_from_ns(p.t_ns - t0) + 5 * tau_s - cfg.filter_length_s / 2;
    const bool edge = (p.flags & engine::kFlagFilterEdge) != 0;
    // A complete window is flagged exactly when it starts within the warm-up (20 τ = 19.9 s; ±1.5 s
    // for the 1-Hz log's epochs and the navigation's first node).
    if (window_start_s > 0.5 && window_start_s < 1200 - cfg.filter_length_s - 1 &&
        std::abs(window_start_s - 20 * tau_s) > 1.5) {
      EXPECT_EQ(edge, window_start_s < 20 * tau_s) << window_start_s;
    }
    if (!edge) worst_unflagged = std::max(worst_unflagged, err);
    if (edge && window_start_s > -1.0) worst_warm = std::max(worst_warm, err);  // complete, in the warm-up
  }
  // mGal. What the round trip leaves at the dock: 0.1–0.3 mGal of heave through the 60-s boxcar at the
  // 1-Hz log. The complete windows in the warm-up err by up to 6.8 mGal here (quiet navigation, no lever
  // arm); with the short survey's errors on, by 222.
  EXPECT_LT(worst_unflagged, 0.5);
  EXPECT_GT(worst_warm, 2.0);
}

// Absurd values inside the full scale: two triax samples with +1 m/s² on Z (a logger's corrupted
// sample) and two pressure depths 5 m off (a navigation glitch). Without the outlier test they reach the
// track unflagged (hundreds of mGal at a 1-Hz log for the samples, mGal for the depths); with it the
// epochs are rejected (counted, their outputs flagged rejected input), every unflagged output is the
// clean run's to a fraction of its sigma, and the clean run rejects nothing.
namespace {
struct GlitchFeed : SimulationSink {
  engine::Pipeline* p = nullptr;
  bool glitch = false;
  std::size_t n_triax = 0, n_nav = 0;
  void on_triax(const TriaxSample& x, const TruthSample&) override {
    TriaxSample y = x;
    if (glitch && (n_triax == 3000 || n_triax == 7000)) {
      y.az_mps2 += 1.0;
      y.v_mps2 += 1.0;
    }
    ++n_triax;
    p->push_triax(y);
  }
  void on_nav(const NavSample& x) override {
    NavSample y = x;
    if (glitch && (n_nav == 50000 || n_nav == 90000)) y.depth_m += 5.0;
    ++n_nav;
    p->push_nav(y);
  }
  void on_tie(const GravityTie&) override {}
};
}  // namespace

TEST(RoundTrip, CorruptedSamplesAndNavigationGlitchesAreRejectedAsOutliers) {
  Scenario s = quiet();
  s.motion = Motion{};
  s.navigation.errors_enabled = true;  // the default navigation noise and biases
  s.sensor.noise_enabled = true;
  s.trajectory.legs = {leg(Leg::Kind::kCruise, 0, 1.5, 200, 3 * 3600), leg(Leg::Kind::kCruise, 90, 1.5, 200, 1800)};
  const auto run = [&](bool glitch, double outlier_sigma, engine::RunCounters* counters) {
    engine::EngineConfig cfg = config_for(s);
    cfg.filter_length_s = 300;
    cfg.outlier_sigma = outlier_sigma;
    std::vector<engine::TrackPoint> track;
    engine::Pipeline p(cfg, drift::CalibrationModel::none(), [&](const engine::TrackPoint& t) { track.push_back(t); });
    GlitchFeed f;
    f.p = &p;
    f.glitch = glitch;
    Simulator(s).run(f);
    p.finish();
    if (counters) *counters = p.counters();
    return track;
  };
  engine::RunCounters clean_c, glitch_c, off_c;
  const auto clean = run(false, 8.0, &clean_c), caught = run(true, 8.0, &glitch_c), missed = run(true, 0.0, &off_c);
  EXPECT_EQ(clean_c.count(engine::Reject::kTriaxOutlier), 0);
  EXPECT_EQ(off_c.count(engine::Reject::kTriaxOutlier), 0);
  EXPECT_GE(glitch_c.count(engine::Reject::kTriaxOutlier), 4);  // both samples, and each depth's epochs
  EXPECT_LE(glitch_c.count(engine::Reject::kTriaxOutlier), 40);
  ASSERT_EQ(missed.size(), clean.size());
  double worst_caught = 0, worst_missed = 0;
  for (std::size_t i = 0; i < clean.size(); ++i) {
    ASSERT_EQ(missed[i].t_ns, clean[i].t_ns);
    if ((clean[i].flags & engine::kFlagFilterEdge) == 0)
      worst_missed = std::max(worst_missed, std::abs(mgal_from_mps2(missed[i].anomaly_mps2 - clean[i].anomaly_mps2)));
  }
  // The rejected epochs leave a hole in the output filter's samples (a window that lost one spans a
  // second more; a hole longer than max_triax_gap_s restarts it, with edge outputs around it): the
  // caught run's outputs are compared with the clean run's nearest, at most 5 s away (8 m along track).
  std::size_t flagged = 0, compared = 0, j = 0;
  for (const auto& c : caught) {
    const bool rejected_in_window = (c.flags & engine::kFlagRejectedInput) != 0;
    flagged += rejected_in_window ? 1 : 0;
    if ((c.flags & engine::kFlagFilterEdge) != 0) continue;
    // A flagged window may still hold the tails of a glitch below the limit (a depth 5 m off reaches
    // the epochs through the IIR model for about 15 s: 7.9 mGal in the flagged outputs here).
    if (rejected_in_window) continue;
    while (j + 1 < clean.size() && std::llabs(clean[j + 1].t_ns - c.t_ns) <= std::llabs(clean[j].t_ns - c.t_ns)) ++j;
    if (std::llabs(clean[j].t_ns - c.t_ns) > 5 * kNsPerSecond || (clean[j].flags & engine::kFlagFilterEdge) != 0) continue;
    worst_caught = std::max(worst_caught, std::abs(mgal_from_mps2(c.anomaly_mps2 - clean[j].anomaly_mps2)));
    ++compared;
  }
  EXPECT_GT(compared, clean.size() * 8 / 10);
  std::printf("outliers: %lld rejected; worst change of an unflagged output %.4f mGal caught, %.1f mGal not (%zu flagged)\n",
              static_cast<long long>(glitch_c.count(engine::Reject::kTriaxOutlier)), worst_caught, worst_missed, flagged);
  EXPECT_GT(worst_missed, 50.0);   // mGal: what they do unchecked
  EXPECT_LT(worst_caught, 0.01);   // mGal: the unflagged outputs are the clean run's
  EXPECT_GT(flagged, 40u);         // the windows that held them (30 outputs each)
}

// A triax line logged twice loses nothing: counted as a duplicate, its outputs not flagged, the track the
// same bit for bit. A second line at the same stamp with other values is a conflict: counted, and the
// outputs that held it flagged rejected input. (Every duplicate flagged had flagged 8 315 of the survey's
// 8 700 outputs at 1 % of its lines twice, and left its horizontal-bias estimate "20 effective residuals
// for 16 nuisance parameters": not applied, 0.26 mGal RMS instead of 0.16.)
TEST(RoundTrip, ATriaxLineLoggedTwiceIsCountedNotFlagged) {
  Scenario s = quiet();
  s.motion = Motion{};
  s.sensor.noise_enabled = true;
  s.trajectory.legs = {leg(Leg::Kind::kCruise, 0, 1.5, 200, 2 * 3600)};
  struct Repeat : SimulationSink {
    engine::Pipeline* p = nullptr;
    int mode = 0;  // 0: as simulated; 1: every 100th line twice; 2: … twice, the second with another Z
    std::size_t n = 0;
    void on_triax(const TriaxSample& x, const TruthSample&) override {
      p->push_triax(x);
      if (mode > 0 && ++n % 100 == 0) {
        TriaxSample y = x;
        if (mode == 2) y.az_mps2 += 1e-6;
        p->push_triax(y);
      }
    }
    void on_nav(const NavSample& x) override { p->push_nav(x); }
    void on_tie(const GravityTie&) override {}
  };
  const auto run = [&](int mode, engine::RunCounters& c) {
    std::vector<engine::TrackPoint> track;
    engine::Pipeline p(config_for(s), drift::CalibrationModel::none(), [&](const engine::TrackPoint& t) { track.push_back(t); });
    Repeat f;
    f.p = &p;
    f.mode = mode;
    Simulator(s).run(f);
    p.finish();
    c = p.counters();
    return track;
  };
  engine::RunCounters c0, c1, c2;
  const auto t0 = run(0, c0), t1 = run(1, c1), t2 = run(2, c2);
  EXPECT_EQ(c0.count(engine::Reject::kTriaxDuplicate), 0);
  EXPECT_EQ(c1.count(engine::Reject::kTriaxDuplicate), 72);  // 7 200 lines, every 100th twice
  EXPECT_EQ(c2.count(engine::Reject::kTriaxDuplicate), 72);
  EXPECT_EQ(c1.triax_used, c0.triax_used);
  ASSERT_EQ(t1.size(), t0.size());
  ASSERT_EQ(t2.size(), t0.size());
  std::size_t flagged2 = 0;
  for (std::size_t i = 0; i < t0.size(); ++i) {
    EXPECT_EQ(t1[i].flags, t0[i].flags) << i;
    EXPECT_EQ(t1[i].anomaly_mps2, t0[i].anomaly_mps2) << i;
    EXPECT_EQ(t2[i].anomaly_mps2, t0[i].anomaly_mps2) << i;  // the first of the two is kept
    flagged2 += (t2[i].flags & engine::kFlagRejectedInput) != 0 ? 1 : 0;
  }
  EXPECT_GT(flagged2, t0.size() / 2);  // a duplicate every 100 s: nearly every 120-s window holds one
}
