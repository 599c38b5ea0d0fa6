// Static rests on the fly (io/onboard/live_tie.hpp): a revisit of a rest site updates the drift rate
// onboard. Synthetic epoch stream (1 Hz, 24 h): a dock tie fixes b0, the sensor's drift rate differs from
// the bench's by +0.6 mGal/day (2σ of the assumed between-calibration change), and the vehicle rests twice
// at the same seafloor site 16 h apart. The revisit must move b1 to the truth within its (smaller) σ; a
// revisit at a site whose gravity differs by 5 mGal must be refused, not absorbed.
#include "auvgrav/io/onboard/live_tie.hpp"

#include "auvgrav/models/conventions.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <random>

namespace {

using namespace auvgrav;
constexpr std::int64_t kHourNs = 3600LL * 1000000000LL;
constexpr std::int64_t kT0 = 1780000000LL * 1000000000LL;  // mission start (2026-05-28)
constexpr double kMgal = 1e-5;
constexpr std::size_t kB1 = static_cast<std::size_t>(drift::Parameter::kB1);

drift::CalibrationModel bench(double b1_mgal_per_day) {
  drift::CalibrationModel::Contents c;
  c.t0_ns = kT0 - 72 * kHourNs;  // the bench ended three days before
  c.t_ref_degC = 10.0;
  c.parameters[0] = {3.0 * kMgal, 0, true};
  c.parameters[kB1] = {b1_mgal_per_day * kMgal, 0, true};
  c.parameters[static_cast<std::size_t>(drift::Parameter::kTau)] = {0.5, 0, false};  // no settling (a = 0)
  c.covariance(0, 0) = std::pow(0.02 * kMgal, 2);
  c.covariance(kB1, kB1) = std::pow(0.01 * kMgal, 2);
  c.data_used = "synthetic bench";
  return drift::CalibrationModel(c);
}

struct Mission {
  double b0_true_mgal = 1.0, b1_true_mgal_per_day = 1.1;
  double second_site_offset_mgal = 0.0;  // gravity of the second visit's spot minus the first's
};

// The sensor's error at t (the truth the calibration should learn).
double error_mps2(const Mission& m, std::int64_t t) {
  return (m.b0_true_mgal + m.b1_true_mgal_per_day * static_cast<double>(t - kT0) / (24.0 * static_cast<double>(kHourNs))) * kMgal;
}

std::unique_ptr<io::LiveTieCalibration> run(const Mission& m, std::vector<io::LiveRestUse>* rests) {
  io::ProcessConfig cfg;
  cfg.calibration.fit = io::CalibrationPlan::Fit::kTiesStatic;
  cfg.engine.filter_length_s = 300;
  GravityTie tie;
  const double g_dock = 9.8190;
  tie.t_start_ns = kT0;
  tie.t_end_ns = kT0 + 2 * kHourNs;
  tie.g_mps2 = g_dock;
  tie.sigma_mps2 = 0.02 * kMgal;
  auto owned = std::make_unique<io::LiveTieCalibration>(bench(0.5), std::vector<GravityTie>{tie}, cfg, 0.3 * kMgal);
  io::LiveTieCalibration& cal = *owned;
  std::mt19937_64 rng(7);
  std::normal_distribution<double> noise(0.0, 0.1 * kMgal);
  const double g_site = 9.8250;
  for (std::int64_t t = kT0; t < kT0 + 24 * kHourNs; t += 1000000000LL) {
    const double h = static_cast<double>(t - kT0) / static_cast<double>(kHourNs);
    engine::EpochTerms e;
    e.t_ns = t;
    e.t_sensor_ns = t;
    e.temp_degC = 10.0;
    e.heading_deg = 90.0;
    e.lat_deg = 60.0;
    e.lon_deg = 5.0;
    double g = 0;
    if (h < 2.0) {  // dock
      g = g_dock;
    } else if ((h >= 4.0 && h < 6.0) || (h >= 20.0 && h < 22.0)) {  // the seafloor site, 1000 m
      e.depth_m = 1000.0;
      e.lat_deg = 60.01;
      g = g_site + (h >= 20.0 ? m.second_site_offset_mgal * kMgal : 0.0);
    } else {  // under way: the motion residual is large
      e.speed_mps = 1.5;
      e.depth_m = 500.0 + 400.0 * std::sin(h);
      e.lat_deg = 60.0 + 0.001 * h;
      g = 9.82 + 50 * kMgal * std::sin(static_cast<double>(t - kT0) * 1e-11);
    }
    e.g_obs_mps2 = g + error_mps2(m, t) + noise(rng);
    cal.on_epoch(e);
  }
  cal.finish();
  *rests = cal.rests();
  return owned;
}

TEST(LiveRests, ARevisitOfARestSiteUpdatesTheDriftRate) {
  Mission m;
  std::vector<io::LiveRestUse> rests;
  const auto cal_p = run(m, &rests);
  const auto& cal = *cal_p;
  ASSERT_TRUE(cal.rests_enabled());
  ASSERT_TRUE(cal.updated()) << "the dock tie gives b0";
  // The tie at the dock is not a rest candidate here (it is inside the tie; detected or not, it is its own site).
  int used = 0;
  for (const auto& r : rests) {
    std::printf("rest site %d bins %d used %d: %s\n", r.site, r.bins, r.used ? 1 : 0, r.note.c_str());
    used += r.used ? 1 : 0;
  }
  ASSERT_EQ(used, 1);
  const auto b1 = cal.current().parameter(drift::Parameter::kB1);
  const double b1_mgal = b1.value / kMgal, s_mgal = b1.sigma / kMgal;
  std::printf("b1 %.3f +- %.3f mGal/day (truth %.3f; bench 0.5 +- 0.3)\n", b1_mgal, s_mgal, m.b1_true_mgal_per_day);
  EXPECT_LT(s_mgal, 0.1);  // the 16-h revisit knows b1 far better than the 0.3 mGal/day prior
  EXPECT_GT(s_mgal, 0.001);
  EXPECT_NEAR(b1_mgal, m.b1_true_mgal_per_day, 3.0 * s_mgal + 0.01);
  // The level at the end of the day follows: b0 + b1·t against the truth.
  const std::int64_t t_end = kT0 + 24 * kHourNs;
  const double err = (cal.current().drift_error_mps2(t_end) - error_mps2(m, t_end)) / kMgal;
  const double sig = cal.current().sigma_mps2(t_end, 10.0, 0.0) / kMgal;
  std::printf("drift model at 24 h: error %.4f mGal, sigma %.4f mGal\n", err, sig);
  EXPECT_LT(std::abs(err), 3.0 * sig + 0.005);
  EXPECT_LT(sig, 0.1);
}

TEST(LiveRests, ARevisitThatDisagreesIsRefusedWithTheReason) {
  Mission m;
  m.b1_true_mgal_per_day = 0.5;  // as the bench
  m.second_site_offset_mgal = 5.0;
  std::vector<io::LiveRestUse> rests;
  const auto cal_p = run(m, &rests);
  const auto& cal = *cal_p;
  int refused = 0;
  for (const auto& r : rests)
    if (!r.used && r.note.find("not used: it differs from the model") != std::string::npos) ++refused;
  EXPECT_EQ(refused, 1);
  const auto b1 = cal.current().parameter(drift::Parameter::kB1);
  EXPECT_NEAR(b1.value / kMgal, 0.5, 0.01) << "b1 stays at the bench's";
}

}  // namespace
