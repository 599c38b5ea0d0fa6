// Static-period detector (engine/static_detector.hpp) on synthetic epoch streams with known rests.

#include "auvgrav/engine/static_detector.hpp"

#include "auvgrav/models/conventions.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <random>
#include <stdexcept>
#include <vector>

using namespace auvgrav;
using namespace auvgrav::engine;

namespace {

constexpr std::int64_t kT0 = 1'780'000'000LL * kNsPerSecond;

struct Segment {
  double duration_s;
  bool rest;
  double lat_deg, lon_deg;  // position while resting (moving segments move north from here)
  double depth_m;
};

/// 1-Hz epochs: moving at 1.5 m/s (heading 0, depth swinging ±3 m) or resting (speed ≤ 0.03 m/s noise,
/// heave ±0.3 m, heading wander ±0.5° around 359.8°: across the 0/360 wrap, gravity scatter 1 mGal).
std::vector<EpochTerms> stream(const std::vector<Segment>& segs, unsigned seed = 1) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> n01(0, 1);
  std::vector<EpochTerms> out;
  double t = 0;
  for (const auto& s : segs) {
    for (double k = 0; k < s.duration_s; k += 1.0, t += 1.0) {
      EpochTerms e;
      e.t_ns = kT0 + static_cast<std::int64_t>(t * 1e9);
      e.g_obs_mps2 = 9.81 + mps2_from_mgal(1.0) * n01(rng);
      if (s.rest) {
        e.lat_deg = s.lat_deg + 1e-7 * n01(rng);
        e.lon_deg = s.lon_deg + 1e-7 * n01(rng);
        e.speed_mps = std::abs(0.01 * n01(rng));
        e.depth_m = s.depth_m + 0.3 * std::sin(2 * kPi * 0.05 * t);
        e.heading_deg = std::fmod(359.8 + 0.5 * std::sin(2 * kPi * 0.003 * t) + 360.0, 360.0);
      } else {
        e.lat_deg = s.lat_deg + 1.5 * k / 111320.0;
        e.lon_deg = s.lon_deg;
        e.speed_mps = 1.5 + 0.01 * n01(rng);
        e.depth_m = s.depth_m + 3.0 * std::sin(2 * kPi * 0.01 * t);
        e.heading_deg = 0.0;
      }
      out.push_back(e);
    }
  }
  return out;
}

}  // namespace

TEST(StaticDetector, FindsRestsAndTheirSites) {
  const double A[2] = {58.0, 10.0}, B[2] = {58.0, 10.07};  // ~4.1 km apart
  const std::vector<Segment> segs = {
      {1800, false, A[0], A[1], 200}, {7200, true, A[0], A[1], 600},  {3600, false, A[0], A[1], 200},
      {5400, true, B[0], B[1], 600},  {900, false, B[0], B[1], 200},  {1200, true, B[0], B[1], 600},  // too short
      {900, false, B[0], B[1], 200},  {7200, true, A[0], A[1], 600},  {600, false, A[0], A[1], 200}};
  StaticDetectorConfig cfg;  // the documented defaults
  StaticDetector det(cfg);
  for (const auto& e : stream(segs)) det.on_epoch(e);
  det.finish();
  const auto& p = det.detected();
  ASSERT_EQ(p.size(), 3u);
  // Starts/ends within one block (60 s) of the true rest edges.
  const double starts[3] = {1800, 1800 + 7200 + 3600, 1800 + 7200 + 3600 + 5400 + 900 + 1200 + 900};
  const double lengths[3] = {7200, 5400, 7200};
  for (int i = 0; i < 3; ++i) {
    const double s = static_cast<double>(p[static_cast<std::size_t>(i)].start_ns - kT0) * 1e-9;
    const double e = static_cast<double>(p[static_cast<std::size_t>(i)].end_ns - kT0) * 1e-9;
    EXPECT_NEAR(s, starts[i], 60.0) << i;
    EXPECT_NEAR(e, starts[i] + lengths[i], 60.0) << i;
    EXPECT_NEAR(p[static_cast<std::size_t>(i)].stats.depth_m, 600.0, 0.05) << i;
    EXPECT_LT(p[static_cast<std::size_t>(i)].stats.max_speed_mps, cfg.max_speed_mps);
    EXPECT_LT(p[static_cast<std::size_t>(i)].stats.max_heading_range_deg, 1.5);  // wrap handled: not ~360
  }
  std::vector<StaticPeriod> copy = p;
  std::vector<StaticPeriod*> ptrs = {&copy[0], &copy[1], &copy[2]};
  EXPECT_EQ(assign_sites(ptrs, cfg), 2);
  EXPECT_EQ(copy[0].site, 0);
  EXPECT_EQ(copy[1].site, 1);
  EXPECT_EQ(copy[2].site, 0);  // the revisit of A
}

TEST(StaticDetector, ThresholdsDecide) {
  const std::vector<Segment> segs = {{600, false, 58.0, 10.0, 200}, {3600, true, 58.0, 10.0, 600},
                                     {600, false, 58.0, 10.0, 200}};
  const auto epochs = stream(segs, 3);
  // Gravity scatter 1 mGal: a 0.5 mGal limit rejects every block.
  StaticDetectorConfig tight;
  tight.max_gravity_std_mgal = 0.5;
  StaticDetector a(tight);
  for (const auto& e : epochs) a.on_epoch(e);
  a.finish();
  EXPECT_TRUE(a.detected().empty());
  // Heave ±0.3 m: a depth-range limit of 0.3 m rejects every block.
  StaticDetectorConfig depth;
  depth.max_depth_range_m = 0.3;
  StaticDetector b(depth);
  for (const auto& e : epochs) b.on_epoch(e);
  b.finish();
  EXPECT_TRUE(b.detected().empty());
  // The rest is 3600 s: a 4000-s minimum duration drops it, a 3000-s one keeps it.
  StaticDetectorConfig longer;
  longer.min_duration_s = 4000;
  StaticDetector c(longer);
  StaticDetectorConfig shorter;
  shorter.min_duration_s = 3000;
  StaticDetector d(shorter);
  for (const auto& e : epochs) {
    c.on_epoch(e);
    d.on_epoch(e);
  }
  c.finish();
  d.finish();
  EXPECT_TRUE(c.detected().empty());
  EXPECT_EQ(d.detected().size(), 1u);
}

TEST(StaticDetector, DeclaredWindowsAreChecked) {
  const std::vector<Segment> segs = {{600, false, 58.0, 10.0, 200}, {3600, true, 58.0, 10.0, 600},
                                     {1200, false, 58.0, 10.0, 200}};
  const auto epochs = stream(segs, 5);
  const std::int64_t s = kT0 + 900LL * kNsPerSecond, e_ok = kT0 + 4000LL * kNsPerSecond,
                     e_bad = kT0 + 4800LL * kNsPerSecond;  // runs 600 s into the moving leg
  StaticDetector det(StaticDetectorConfig{}, {{s, e_ok}, {s, e_bad}});
  for (const auto& e : epochs) det.on_epoch(e);
  det.finish();
  ASSERT_EQ(det.declared().size(), 2u);
  const auto& ok = det.declared()[0].stats;
  const auto& bad = det.declared()[1].stats;
  EXPECT_GT(ok.n_blocks, 40);
  EXPECT_EQ(ok.n_moving_blocks, 0);
  EXPECT_NEAR(ok.depth_m, 600.0, 0.05);
  EXPECT_GE(bad.n_moving_blocks, 8);  // ~10 blocks of 60 s in the moving part
  EXPECT_NE(bad.first_moving_reason.find("speed"), std::string::npos) << bad.first_moving_reason;
  EXPECT_NEAR(static_cast<double>(bad.first_moving_ns - kT0) * 1e-9, 4200.0, 60.0);
}

TEST(StaticDetector, BadConfigIsRefusedNamingTheField) {
  StaticDetectorConfig c;
  c.max_speed_mps = 0;
  try {
    StaticDetector d(c);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("max_speed_mps"), std::string::npos) << e.what();
  }
  StaticDetectorConfig m;
  m.min_duration_s = 30;
  EXPECT_THROW(StaticDetector{m}, std::invalid_argument);
  EXPECT_THROW(StaticDetector(StaticDetectorConfig{}, {{kT0, kT0}}), std::invalid_argument);
}
