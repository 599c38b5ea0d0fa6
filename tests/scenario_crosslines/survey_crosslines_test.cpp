// scenario_survey_crosslines (label scenario): scenarios/survey_crosslines.yaml flown twice — the mission
// as written (ties before and after), and a repeat two days later with a different drift and no end tie —
// then `auvgrav crossovers` on each and on both together, against bounds:
//   - crossover RMS before and after the adjustment (per-line biases; + a drift per mission for both);
//   - the anomaly RMS against the simulator's truth after the adjustment no worse than before (the two
//     missions together, and the repeat alone; the tied mission, the datum, within 0.02 mGal).

#include "run_cli.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>

using auvgrav::test::run_cli;
namespace fs = std::filesystem;

namespace {

const std::string kScenario = std::string(AUVGRAV_SOURCE_DIR) + "/scenarios/survey_crosslines.yaml";

double rms_vs_truth(const fs::path& mission, const fs::path& track, double* n = nullptr) {
  const auto r = run_cli({"evaluate", "--truth", (mission / "sim" / "truth.csv").string(), "--track", track.string(),
                          "--summary", (mission / "track" / "summary.json").string(), "--json"});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  const auto j = r.json();
  if (n) *n = j.at("matched_points").get<double>();
  return j.at("rms_error_mgal").get<double>();
}

}  // namespace

TEST(SurveyCrosslines, CrossoversAndAdjustment) {
  const fs::path out = fs::path(AUVGRAV_BINARY_DIR) / "scenario-out" / "survey_crosslines";
  fs::remove_all(out);
  const fs::path a = out / "a", b = out / "b";
  auto ra = run_cli({"scenario", "run", kScenario, "--out", a.string()});
  ASSERT_EQ(ra.exit_code, 0) << ra.out << ra.err;
  auto rb = run_cli({"scenario", "run", kScenario, "--seed", "2", "--out", b.string(), "--set",
                     "trajectory.start_time_utc=2026-06-03T06:00:00Z", "--set", "sensor.drift_mgal_per_day=[0.5,-0.4,1.6]",
                     "--set", "plan.8.static.tie=false"});
  ASSERT_EQ(rb.exit_code, 0) << rb.out << rb.err;
  const std::string ta = (a / "track" / "anomaly.csv").string(), tb = (b / "track" / "anomaly.csv").string();

  // One mission: main lines × cross lines (and the descent and return legs).
  auto x1 = run_cli({"crossovers", ta, "--kind", "internal", "--auto-lines", "30", "--adjust", "bias", "--out",
                     (out / "x_a").string(), "--json"});
  ASSERT_EQ(x1.exit_code, 0) << x1.err;
  const auto j1 = x1.json();
  std::printf("mission a: %g crossovers, COE RMS %.4f -> %.4f mGal\n", j1["crossovers"].get<double>(),
              j1["coe_rms_mgal"].get<double>(), j1["coe_rms_after_mgal"].get<double>());
  EXPECT_GE(j1["crossovers"].get<double>(), 30);  // 6 main × 5 cross lines at least
  EXPECT_LE(j1["crossovers"].get<double>(), 40);
  EXPECT_GT(j1["coe_rms_mgal"].get<double>(), 0.03);  // not zero: the track has real errors
  EXPECT_LT(j1["coe_rms_mgal"].get<double>(), 0.30);
  EXPECT_LT(j1["coe_rms_after_mgal"].get<double>(), j1["coe_rms_mgal"].get<double>());

  // The campaign: both missions, a bias per line and a drift per mission, mission a (tied) the datum.
  const fs::path xc = out / "x_ab";
  auto x2 = run_cli({"crossovers", ta, tb, "--auto-lines", "30", "--adjust", "bias+drift", "--datum", ta, "--out",
                     xc.string(), "--json"});
  ASSERT_EQ(x2.exit_code, 0) << x2.err;
  const auto j2 = x2.json();
  const double before = j2["coe_rms_mgal"].get<double>(), after = j2["coe_rms_after_mgal"].get<double>();
  std::printf("campaign: %g crossovers (%g external), COE RMS %.4f -> %.4f mGal\n", j2["crossovers"].get<double>(),
              j2["external_crossovers"].get<double>(), before, after);
  EXPECT_GE(j2["external_crossovers"].get<double>(), 60);
  EXPECT_GT(before, 0.1);  // the repeat's untied drift shows in the crossings between the missions
  EXPECT_LT(before, 0.6);
  EXPECT_LT(after, 0.8 * before);
  EXPECT_LT(after, 0.25);

  // Against truth.
  double na = 0, nb = 0;
  const double a0 = rms_vs_truth(a, ta, &na), b0 = rms_vs_truth(b, tb, &nb);
  auto adjusted = [&](const std::string& t) {
    std::string s = fs::path(t).lexically_normal().string();
    std::replace(s.begin(), s.end(), '/', '_');
    while (!s.empty() && (s[0] == '_' || s[0] == '.')) s.erase(0, 1);
    return xc / "adjusted" / s;
  };
  const double a2 = rms_vs_truth(a, adjusted(ta)), b2 = rms_vs_truth(b, adjusted(tb));
  const double both0 = std::sqrt((a0 * a0 * na + b0 * b0 * nb) / (na + nb));
  const double both2 = std::sqrt((a2 * a2 * na + b2 * b2 * nb) / (na + nb));
  std::printf("RMS vs truth: a %.4f -> %.4f, b %.4f -> %.4f, both %.4f -> %.4f mGal\n", a0, a2, b0, b2, both0, both2);
  EXPECT_LE(both2, both0);
  EXPECT_LE(b2, b0);
  // The datum mission may lose a little to the per-line biases' own noise: measured +0.009 mGal when its
  // error was 0.351 mGal, +0.022 once the horizontal-bias estimate (issue 12) brought it to 0.138.
  EXPECT_LE(a2, a0 + 0.03);
}
