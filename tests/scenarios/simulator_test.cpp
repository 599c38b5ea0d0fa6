// The simulator against physics computed here independently (textbook formulas, GeographicLib, the
// models' reference-tested functions), never against its own earlier output.
#include "auvgrav/models/conventions.hpp"
#include "auvgrav/models/frames.hpp"
#include "auvgrav/models/normal_gravity.hpp"
#include "auvgrav/models/rotation.hpp"
#include "auvgrav/models/tide.hpp"
#include "auvgrav/scenarios/plan.hpp"
#include "auvgrav/scenarios/simulator.hpp"
#include "../support/quiet_scenario.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

using namespace auvgrav;
using namespace auvgrav::scenarios;

namespace {

struct Collect : SimulationSink {
  std::vector<TriaxSample> triax;
  std::vector<TruthSample> truth;
  std::vector<NavSample> nav;
  std::vector<GravityTie> ties;
  void on_triax(const TriaxSample& s, const TruthSample& t) override {
    triax.push_back(s);
    truth.push_back(t);
  }
  void on_nav(const NavSample& s) override { nav.push_back(s); }
  void on_tie(const GravityTie& t) override { ties.push_back(t); }
};

// Every error source off, no motion, no anomaly, and no IIR: only the physics of the trajectory remains.
Scenario quiet() {
  Scenario s = test::quiet_scenario();
  s.sensor.iir_enabled = false;
  return s;
}

Leg static_leg(double depth_m, double duration_s, bool tie = false) {
  Leg l;
  l.kind = Leg::Kind::kStatic;
  l.depth_m = depth_m;
  l.duration_s = duration_s;
  l.tie = tie;
  return l;
}

Collect run(const Scenario& s) {
  Simulator sim(s);
  Collect c;
  sim.run(c);
  return c;
}

}  // namespace

// Zero-noise static case at the surface: |f| = γ(φ, h = N) + tide to 1e-9 m/s² (issue 3).
TEST(Simulator, StaticAtSurfaceReadsNormalGravityPlusTide) {
  Scenario s = quiet();
  s.environment.geoid_height_m = 12.0;
  s.trajectory.legs = {static_leg(0.0, 600.0)};
  const Collect c = run(s);
  ASSERT_GE(c.triax.size(), 600u);
  const double gamma = models::NormalGravity::WGS84().gamma_mps2(45.0, models::EllipsoidalHeight(12.0));
  for (std::size_t i = 0; i < c.triax.size(); i += 37) {
    const auto& t = c.triax[i];
    const double tide = models::longman_tide(t.t_ns, 45.0, -125.0, 0.0).total_mps2;
    EXPECT_NEAR(t.v_mps2, gamma + tide, 1e-9) << i;
    // Level, aligned sensor at rest: the whole vector is on Z (the seed's "elevator": AZ ≈ +g).
    EXPECT_GT(t.az_mps2, 9.8);
    EXPECT_NEAR(t.ax_mps2, 0.0, 1e-6);  // deflection of the normal field's vertical vs geodetic: 0
    EXPECT_NEAR(t.ay_mps2, 0.0, 1e-6);
  }
}

// Static inside the water column: gravity follows the free-water gradient (0.3086 − 4πGρ_w) mGal/m,
// not the exterior field continued downward (+0.3086 mGal/m).
TEST(Simulator, StaticAtDepthFollowsFreeWaterGradient) {
  Scenario s = quiet();
  s.environment.tide_enabled = false;
  s.trajectory.legs = {static_leg(1000.0, 120.0)};
  const Collect c = run(s);
  const double gamma0 = models::NormalGravity::WGS84().gamma_mps2(45.0, models::EllipsoidalHeight(0.0));
  const double grad = mps2_from_mgal(0.3086) - 4 * kPi * 6.6743e-11 * 1027.0;  // Poisson, physics.md §4
  const double expected = gamma0 + grad * 1000.0;
  EXPECT_NEAR(c.triax.back().v_mps2, expected, 1e-9);
  // ~86 mGal less than the exterior formula continued downward.
  const double exterior = models::NormalGravity::WGS84().gamma_mps2(45.0, models::EllipsoidalHeight(-1000.0));
  EXPECT_NEAR(mgal_from_mps2(exterior - c.triax.back().v_mps2), 86.1, 0.3);
}

// Midway through a smooth 90° turn the heading acceleration is zero and the rate is 1.875·Δψ/T, so the
// body-lateral (starboard) specific force is the centripetal u·ψ̇, minus the horizontal Coriolis
// 2ω sin φ · u, minus the transport-rate term u·v_E tan φ/(R_N + h). Textbook: Jekeli 2001 eq. 4.88,
// f = v̇ + (2ω_ie + ω_en) × v − g.
TEST(Simulator, TurnGivesAnalyticCentripetalAcceleration) {
  Scenario s = quiet();
  s.environment.tide_enabled = false;
  s.sensor.log_rate_hz = 20.0;
  const double u = 1.5, T = 200.0;
  s.trajectory.turn_radius_m = u * T / (kPi / 2);  // T = |Δψ|·R/u
  Leg a;
  a.kind = Leg::Kind::kCruise;
  a.heading_deg = 0;
  a.speed_mps = u;
  a.duration_s = 100;
  a.depth_m = 0;
  Leg b = a;
  b.heading_deg = 90;
  b.duration_s = 400;
  s.trajectory.legs = {a, b};
  const Collect c = run(s);
  const double t_mid = 100.0 + T / 2;
  const std::size_t i = static_cast<std::size_t>(std::llround(t_mid * 20.0));
  ASSERT_LT(i, c.triax.size());
  const auto& tr = c.truth[i];
  EXPECT_NEAR(tr.heading_deg, 45.0, 1e-6);
  const double psidot = 1.875 * (kPi / 2) / T;
  const double lat = rad_from_deg(tr.lat_deg);
  const double RN = 6378137.0 / std::sqrt(1 - 0.00669437999014 * std::sin(lat) * std::sin(lat));
  const double expected = u * psidot - 2 * kOmegaEarth_radps * std::sin(lat) * u -
                          u * (u * std::sin(kPi / 4)) * std::tan(lat) / RN;
  // Body x = starboard; sensor aligned with the body (mount off).
  EXPECT_NEAR(c.triax[i].ax_mps2, expected, 2e-8) << "centripetal " << u * psidot;
  // Along-track: no speed change, so only the Coriolis/transport terms, |·| < 1e-6.
  EXPECT_NEAR(c.triax[i].ay_mps2, 0.0, 1e-6);
}

// Switching one source off removes exactly its term from the truth and from the output.
TEST(Simulator, SwitchingASourceOffRemovesExactlyItsTerm) {
  Scenario on = quiet();
  on.sensor.thermal_enabled = on.sensor.drift_enabled = on.sensor.noise_enabled = on.sensor.bias_enabled = true;
  on.sensor.iir_enabled = true;
  on.trajectory.legs = {static_leg(0.0, 3600.0)};
  on.environment.daily_temp_amplitude_degC = 1.0;
  Scenario off = on;
  off.sensor.thermal_enabled = false;
  const Collect a = run(on), b = run(off);
  ASSERT_EQ(a.truth.size(), b.truth.size());
  double max_thermal = 0;
  for (std::size_t i = 0; i < a.truth.size(); ++i) {
    EXPECT_EQ(b.truth[i].thermal_mps2, 0.0);
    EXPECT_EQ(a.truth[i].noise_mps2, b.truth[i].noise_mps2);  // independent random streams
    EXPECT_EQ(a.truth[i].drift_mps2, b.truth[i].drift_mps2);
    EXPECT_EQ(a.truth[i].bias_mps2, b.truth[i].bias_mps2);
    // First order in the errors; the cross term e_bias,h · e_thermal,h / V (20 mGal × 0.5 mGal / g) is
    // ~1e-10 m/s².
    EXPECT_NEAR(a.triax[i].v_mps2 - b.triax[i].v_mps2, a.truth[i].thermal_mps2, 1e-9);
    max_thermal = std::max(max_thermal, std::abs(a.truth[i].thermal_mps2));
  }
  EXPECT_GT(max_thermal, mps2_from_mgal(0.1));  // the term was really there
}

// Each random source has its own stream: switching the tie or navigation errors off leaves the sensor
// noise bit for bit, and switching the sensor noise off leaves the navigation errors and the tie values.
// (A std::normal_distribution shared by several engines caches the second value of a pair and hands it
// to whichever stream draws next: this test failed that way.)
TEST(Simulator, RandomStreamsAreIndependentAcrossSources) {
  Scenario all = quiet();
  all.sensor.noise_enabled = true;
  all.navigation.errors_enabled = true;
  all.ties.errors_enabled = true;
  all.trajectory.legs = {static_leg(0.0, 120.0, true), static_leg(0.0, 60.0), static_leg(0.0, 120.0, true)};
  Scenario no_ties = all, no_nav = all, no_noise = all;
  no_ties.ties.errors_enabled = false;
  no_nav.navigation.errors_enabled = false;
  no_noise.sensor.noise_enabled = false;
  const Collect a = run(all), t = run(no_ties), n = run(no_nav), q = run(no_noise);
  ASSERT_EQ(a.truth.size(), t.truth.size());
  ASSERT_EQ(a.truth.size(), n.truth.size());
  ASSERT_EQ(a.nav.size(), q.nav.size());
  ASSERT_EQ(a.ties.size(), 2u);
  ASSERT_EQ(q.ties.size(), 2u);
  for (std::size_t i = 0; i < a.truth.size(); ++i) {
    ASSERT_EQ(a.truth[i].noise_mps2, t.truth[i].noise_mps2) << i;
    ASSERT_EQ(a.truth[i].noise_mps2, n.truth[i].noise_mps2) << i;
  }
  bool nav_err = false;
  for (std::size_t i = 0; i < a.nav.size(); ++i) {
    ASSERT_EQ(a.nav[i].depth_m, q.nav[i].depth_m) << i;
    ASSERT_EQ(a.nav[i].v_east_mps, q.nav[i].v_east_mps) << i;
    ASSERT_EQ(a.nav[i].heading_deg, q.nav[i].heading_deg) << i;
    nav_err = nav_err || a.nav[i].depth_m != n.nav[i].depth_m;
  }
  EXPECT_TRUE(nav_err);  // the navigation errors were really drawn
  for (std::size_t k = 0; k < 2; ++k) EXPECT_EQ(a.ties[k].g_mps2, q.ties[k].g_mps2) << k;
  EXPECT_NE(a.ties[0].g_mps2, t.ties[0].g_mps2);  // the tie error was really drawn
}

// The error terms in truth.csv add up to the measured error of V.
TEST(Simulator, TruthErrorTermsExplainTheOutput) {
  Scenario s = quiet();
  s.sensor.bias_enabled = s.sensor.scale_enabled = s.sensor.drift_enabled = s.sensor.thermal_enabled = true;
  s.sensor.noise_enabled = s.sensor.iir_enabled = true;
  s.environment.tide_enabled = true;
  s.trajectory.legs = {static_leg(0.0, 7200.0)};
  const Collect c = run(s);
  for (std::size_t i = 100; i < c.truth.size(); i += 101) {
    const auto& t = c.truth[i];
    const double sum = t.bias_mps2 + t.scale_mps2 + t.misalignment_mps2 + t.drift_mps2 + t.thermal_mps2 + t.noise_mps2;
    // First order in the errors: the horizontal bias (25 mGal) adds |e_h|²/(2V) ≈ 3e-9 m/s²; f_true is
    // unfiltered, but static, so the filter changes it by < 1e-10 m/s² (tide drift over 5 s).
    EXPECT_NEAR(c.triax[i].v_mps2 - t.f_true_mps2, sum, 1e-8) << i;
  }
}

TEST(Simulator, SameSeedSameOutputOtherSeedDifferent) {
  Scenario s = quiet();
  s.sensor.noise_enabled = true;
  s.navigation.errors_enabled = true;
  s.trajectory.legs = {static_leg(0.0, 300.0)};
  const Collect a = run(s), b = run(s);
  s.seed = 2;
  const Collect c = run(s);
  ASSERT_EQ(a.triax.size(), b.triax.size());
  bool differs = false;
  for (std::size_t i = 0; i < a.triax.size(); ++i) {
    EXPECT_EQ(a.triax[i].az_mps2, b.triax[i].az_mps2);
    differs = differs || a.triax[i].az_mps2 != c.triax[i].az_mps2;
  }
  EXPECT_TRUE(differs);
}

// A tie leg whose transitions (here the ascent from 20 m: 1.875·20 m / 0.5 m/s = 75 s) leave less than
// kMinTieSettledS = 60 s at the station is refused, naming the leg and the figures; 75 + 60 = 135 s is the
// least duration, and then the tie spans the 60 s settled (to one 20 Hz step).
TEST(Simulator, TieLegWithoutSettledTimeIsRefused) {
  Scenario s = quiet();
  Leg up = static_leg(0.0, 100.0, true);
  up.label = "dock after";
  s.trajectory.legs = {static_leg(0.0, 100.0, true), static_leg(20.0, 200.0), up};
  try {
    Simulator sim(s);
    ADD_FAILURE() << "a tie leg with 25 s settled was accepted";
  } catch (const LegError& e) {
    EXPECT_EQ(e.leg_index(), 2u);
    const std::string what = e.what();
    for (const char* part : {"trajectory.legs[2] (static \"dock after\")", "at least 60 s settled",
                             "they take 75 s (depth 20 m -> 0 m", "duration_s 100 s", "leaving 25 s",
                             "duration_s >= 135 s"}) {
      EXPECT_NE(what.find(part), std::string::npos) << part << " not in: " << what;
    }
  }
  // Stretched legs: a duration shorter than the ascent itself leaves nothing.
  s.trajectory.legs[2].duration_s = 30.0;
  EXPECT_THROW(check_timeline(s.trajectory), LegError);
  s.trajectory.legs[2].duration_s = 134.9;
  EXPECT_THROW(check_timeline(s.trajectory), LegError);
  s.trajectory.legs[2].duration_s = 135.0;
  EXPECT_NO_THROW(check_timeline(s.trajectory));
  const Collect c = run(s);
  ASSERT_EQ(c.ties.size(), 2u);
  EXPECT_NEAR(seconds_from_ns(c.ties[1].t_end_ns - c.ties[1].t_start_ns), 60.0, 0.05 + 1e-9);
  // The same leg without tie: no settled time needed.
  s.trajectory.legs[2].duration_s = 30.0;
  s.trajectory.legs[2].tie = false;
  EXPECT_NO_THROW(check_timeline(s.trajectory));
}

// navigation.time_jitter_s = J: each nav stamp is off by an independent error uniform in ±J (std J/√3),
// its values are those of the true time, and the stamps stay strictly increasing. Its own random stream:
// the navigation values (and everything else) are bit for bit those of the run without jitter. With 6000
// fixes the sample std has a relative standard error √((κ − 1)/(4n)) = √(0.8/24000) = 0.6 % (κ = 1.8 for a
// uniform): ±3 % is 5σ; the mean is 0 within 5·(J/√3)/√n.
TEST(Simulator, NavigationStampJitterIsUniformAndLeavesTheValues) {
  Scenario s = quiet();
  s.navigation.errors_enabled = true;  // jitter is a navigation error (and the other nav errors stay on)
  s.navigation.rate_hz = 10.0;
  s.trajectory.legs = {static_leg(0.0, 100.0), static_leg(50.0, 500.0)};
  const Collect plain = run(s);
  s.navigation.time_jitter_s = 0.024;  // just below 0.25 × 0.1 s
  const Collect jit = run(s);
  ASSERT_EQ(plain.nav.size(), jit.nav.size());
  ASSERT_GE(jit.nav.size(), 6000u);
  double sum = 0, sum2 = 0, max_abs = 0;
  for (std::size_t k = 0; k < jit.nav.size(); ++k) {
    const NavSample &a = plain.nav[k], &b = jit.nav[k];
    EXPECT_EQ(a.lat_deg, b.lat_deg);
    EXPECT_EQ(a.depth_m, b.depth_m);
    EXPECT_EQ(a.v_up_mps, b.v_up_mps);
    EXPECT_EQ(a.heading_deg, b.heading_deg);
    const double d = seconds_from_ns(b.t_ns - a.t_ns);
    sum += d;
    sum2 += d * d;
    max_abs = std::max(max_abs, std::abs(d));
    if (k > 0) {
      EXPECT_GT(b.t_ns, jit.nav[k - 1].t_ns) << k;
    }
  }
  const double n = static_cast<double>(jit.nav.size());
  const double sd = 0.024 / std::sqrt(3.0);
  EXPECT_NEAR(std::sqrt(sum2 / n - (sum / n) * (sum / n)), sd, 0.03 * sd);
  EXPECT_NEAR(sum / n, 0.0, 5.0 * sd / std::sqrt(n));
  EXPECT_LE(max_abs, 0.024 + 1e-9);  // bounded: uniform
  ASSERT_EQ(plain.triax.size(), jit.triax.size());
  for (std::size_t k = 0; k < jit.triax.size(); k += 97) EXPECT_EQ(plain.triax[k].az_mps2, jit.triax[k].az_mps2);
  // Off with the navigation errors; a quarter interval or more is refused.
  s.navigation.errors_enabled = false;
  const Collect off = run(s);
  for (std::size_t k = 1; k < off.nav.size(); ++k) ASSERT_EQ(off.nav[k].t_ns - off.nav[k - 1].t_ns, 100'000'000);
  s.navigation.time_jitter_s = 0.025;
  EXPECT_THROW(Simulator{s}, std::invalid_argument);
}

TEST(Simulator, NavigationRateOffsetAndTies) {
  Scenario s = quiet();
  s.navigation.time_offset_s = 0.25;
  s.navigation.rate_hz = 10.0;
  s.trajectory.legs = {static_leg(0.0, 100.0, true), static_leg(0.0, 50.0), static_leg(0.0, 100.0, true)};
  const Collect c = run(s);
  ASSERT_GE(c.nav.size(), 2500u);
  EXPECT_EQ(c.nav[1].t_ns - c.nav[0].t_ns, 100'000'000);
  EXPECT_EQ(c.nav[0].t_ns - c.triax[0].t_ns, 250'000'000);  // nav clock = true time + offset
  ASSERT_EQ(c.ties.size(), 2u);
  const double gamma = models::NormalGravity::WGS84().gamma_mps2(45.0, models::EllipsoidalHeight(0.0));
  for (const auto& t : c.ties) EXPECT_NEAR(t.g_mps2, gamma, 1e-9);  // tide-free station value
  EXPECT_NEAR(seconds_from_ns(c.ties[1].t_start_ns - c.ties[0].t_start_ns), 150.0, 1e-6);
}

TEST(Simulator, RefusesImpossibleRates) {
  Scenario s = quiet();
  s.trajectory.legs = {static_leg(0.0, 10.0)};
  s.sensor.internal_rate_hz = 20.0;
  s.sensor.log_rate_hz = 3.0;
  EXPECT_THROW(Simulator{s}, std::invalid_argument);
  s.sensor.log_rate_hz = 1.0;
  s.navigation.rate_hz = 30.0;
  EXPECT_THROW(Simulator{s}, std::invalid_argument);
}

// The simulator's own (jet) attitude matrix against models::body_to_enu, through the physics: a static,
// tilting frame reads f_s = R_mountᵀ C_b_nᵀ (0, 0, |f|) with the truth attitude.
TEST(Simulator, AttitudeAndMountAgreeWithTheModelsFrames) {
  Scenario s = quiet();
  s.environment.tide_enabled = false;
  s.sensor.mount_enabled = true;  // pitch 0.3°, roll −0.2°, yaw 0.5° (defaults)
  s.motion.tilt_pitch_deg_per_day = 40.0;
  s.motion.tilt_roll_deg_per_day = -25.0;
  Leg l = static_leg(0.0, 7200.0);
  l.heading_deg = 30.0;
  s.trajectory.legs = {l};
  const Collect c = run(s);
  const Eigen::Matrix3d R = models::alignment_matrix(rad_from_deg(0.3), rad_from_deg(-0.2), rad_from_deg(0.5));
  for (std::size_t i = 0; i < c.triax.size(); i += 600) {
    const auto& t = c.truth[i];
    const Eigen::Matrix3d C = models::body_to_enu(rad_from_deg(t.heading_deg), rad_from_deg(t.pitch_deg),
                                                  rad_from_deg(t.roll_deg));
    const Eigen::Vector3d expect = R.transpose() * C.transpose() * Eigen::Vector3d(0, 0, c.triax[i].v_mps2);
    const Eigen::Vector3d got(c.triax[i].ax_mps2, c.triax[i].ay_mps2, c.triax[i].az_mps2);
    EXPECT_LT((got - expect).norm(), 1e-7) << i << " pitch " << t.pitch_deg;  // 0.01 mGal
  }
  EXPECT_NEAR(c.truth.back().pitch_deg, 40.0 * 2 / 24, 1e-6);
}

// since_bench: per seed, the Z drift rate and settling amplitude get σ·N(0,1) added; the truth's drift
// term carries exactly that change, the draws are N(0, σ²) over seeds, and one σ at 0 leaves the other's
// draw unchanged (both are always drawn).
TEST(Simulator, SinceBenchDrawsTheChangeOfTheZDriftPerSeed) {
  Scenario base = quiet();
  base.sensor.drift_enabled = true;
  base.trajectory.legs = {static_leg(0.0, 7200.0)};
  Scenario changed = base;
  changed.since_bench.b1_sigma_mgal_per_day = 0.3;
  changed.since_bench.settling_sigma_mgal = 2.0;
  Simulator sa(base), sb(changed);
  Collect a, b;
  const SimulationStats st_a = sa.run(a), st_b = sb.run(b);
  EXPECT_EQ(st_a.b1_change_mgal_per_day, 0.0);
  EXPECT_EQ(st_a.settling_change_mgal, 0.0);
  ASSERT_NE(st_b.b1_change_mgal_per_day, 0.0);
  ASSERT_EQ(a.truth.size(), b.truth.size());
  const double tau_day = base.sensor.settling_tau_day;
  for (std::size_t i = 0; i < a.truth.size(); i += 97) {
    const double t_day = static_cast<double>(a.truth[i].t_ns - a.truth[0].t_ns) * 1e-9 / 86400.0;
    const double expect = mps2_from_mgal(st_b.b1_change_mgal_per_day * t_day +
                                         st_b.settling_change_mgal * (1.0 - std::exp(-t_day / tau_day)));
    // Upright at rest: the Z axis is the measured one; 1e-9 m/s² covers the time origin (the first sample
    // is one step after t = 0) and the projection.
    EXPECT_NEAR(b.truth[i].drift_mps2 - a.truth[i].drift_mps2, expect, 1e-9) << i;
  }
  // Only the settling σ at 0: the b1 draw is the same.
  Scenario b1_only = changed;
  b1_only.since_bench.settling_sigma_mgal = 0.0;
  Simulator sc(b1_only);
  Collect c;
  const SimulationStats st_c = sc.run(c);
  EXPECT_EQ(st_c.b1_change_mgal_per_day, st_b.b1_change_mgal_per_day);
  EXPECT_EQ(st_c.settling_change_mgal, 0.0);

  // Over 400 seeds: mean 0 and SD σ (standard errors 5 % and 3.5 % of σ; bounds at about 3 and 4 of them).
  Scenario tiny = changed;
  tiny.trajectory.legs = {static_leg(0.0, 1.0)};
  double s1 = 0, s2 = 0, t1 = 0, t2 = 0;
  const int n = 400;
  for (int k = 0; k < n; ++k) {
    tiny.seed = 1000 + static_cast<std::uint64_t>(k);
    Simulator sim(tiny);
    Collect sink;
    const SimulationStats st = sim.run(sink);
    s1 += st.b1_change_mgal_per_day;
    s2 += st.b1_change_mgal_per_day * st.b1_change_mgal_per_day;
    t1 += st.settling_change_mgal;
    t2 += st.settling_change_mgal * st.settling_change_mgal;
  }
  const double m_b1 = s1 / n, sd_b1 = std::sqrt(s2 / n - m_b1 * m_b1);
  const double m_a = t1 / n, sd_a = std::sqrt(t2 / n - m_a * m_a);
  EXPECT_NEAR(m_b1, 0.0, 0.15 * 0.3);
  EXPECT_NEAR(sd_b1, 0.3, 0.15 * 0.3);
  EXPECT_NEAR(m_a, 0.0, 0.15 * 2.0);
  EXPECT_NEAR(sd_a, 2.0, 0.15 * 2.0);
}
