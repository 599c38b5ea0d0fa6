// scenario_ensemble_coverage (label scenario, issue 9 item 5): does sigma cover the error *over missions*?
//
// On one mission, the calibration's error is one draw shared by every output, so the fraction of outputs
// within 1σ is near 0 or near 1 for that term, whatever sigma is: with one tie, the survey's sigma
// "over-covers" (0.93 within 1σ, seed 517) only because the simulator's instrument, by default, has not
// changed since its bench, while the prior allows 0.3 mGal/day of change in b1 and a settling of 0 ± 2 mGal.
// Here the simulator draws those changes from the prior's own distribution (the scenario's since_bench
// section, settling base 0), so over many seeds the truth is distributed as the prior claims, and sigma is
// honest exactly when the pooled fraction is near 68 % / 95 %.
//
// The mission: survey_lawnmower shortened to 8 lines (~10 h), the end tie lost (the launch tie only: b1
// and the settling come from the prior, the hardest case for sigma). 16 seeds used nowhere else. With a
// calibrated sigma the pooled fraction within 1σ is 0.68 with a standard deviation of about 0.12 over 16
// missions (the calibration term is nearly one Bernoulli draw per mission), within 2σ 0.95 ± 0.055; the
// bounds are about two of those either side.
#include "run_cli.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

using auvgrav::test::run_cli;
namespace fs = std::filesystem;

TEST(EnsembleCoverage, OneTieSurveyOverSeedsWithTheBenchChangeDrawnFromThePrior) {
  const std::string scenario = std::string(AUVGRAV_SOURCE_DIR) + "/scenarios/survey_lawnmower.yaml";
  const fs::path out = fs::path(AUVGRAV_BINARY_DIR) / "scenario-out" / "ensemble";
  const int first_seed = 7001, n = 16;
  double in1 = 0, in2 = 0, weight = 0, sq_err = 0;
  int missions_within_1 = 0;
  for (int seed = first_seed; seed < first_seed + n; ++seed) {
    const fs::path dir = out / std::to_string(seed);
    fs::remove_all(dir);
    const auto r = run_cli({"scenario", "run", scenario, "--seed", std::to_string(seed), "--out", dir.string(),
                            "--json", "--set", "plan.4.static.tie=false", "--set", "plan.2.lawnmower.lines=8", "--set",
                            "since_bench.b1_sigma_mgal_per_day=0.3", "--set", "since_bench.settling_sigma_mgal=2",
                            "--set", "sensor.settling_mgal=[0,0,0]"});
    // The survey's own per-mission bounds do not hold for one draw (that is the point): exit 1 with its
    // JSON is fine; anything else is a failure.
    ASSERT_TRUE(r.exit_code == 0 || r.exit_code == 1) << r.err;
    const auto j = r.json();
    const double f1 = j.at("within_1sigma_fraction").get<double>(), f2 = j.at("within_2sigma_fraction").get<double>();
    const double rms = j.at("rms_error_mgal").get<double>();
    const double w = j.at("outputs").get<double>();
    std::printf("seed %d: b1 change %+.3f mGal/day, settling %+.3f mGal; RMS %.3f mGal, within 1σ %.3f, 2σ %.3f\n",
                seed, j.at("b1_change_since_bench_mgal_per_day").get<double>(),
                j.at("settling_change_since_bench_mgal").get<double>(), rms, f1, f2);
    in1 += w * f1;
    in2 += w * f2;
    weight += w;
    sq_err += w * rms * rms;
    if (f1 > 0.5) ++missions_within_1;
    fs::remove_all(dir);
  }
  const double pooled1 = in1 / weight, pooled2 = in2 / weight, rms = std::sqrt(sq_err / weight);
  std::printf("pooled over %d missions: within 1σ %.3f, within 2σ %.3f; RMS %.3f mGal; %d missions mostly within 1σ\n",
              n, pooled1, pooled2, rms, missions_within_1);
  EXPECT_GE(pooled1, 0.45);
  EXPECT_LE(pooled1, 0.90);
  EXPECT_GE(pooled2, 0.84);
  EXPECT_LE(pooled2, 1.00);
  // The draws are real: the ensemble's error is larger than a tied survey's 0.25 mGal, and bounded.
  EXPECT_GT(rms, 0.3);
  EXPECT_LT(rms, 2.0);
}
