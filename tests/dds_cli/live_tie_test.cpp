// `auvgrav live --ties`: a bench calibration whose level b0 is off by 3 mGal (and whose t0 is 6 days before the
// mission) is corrected onboard by the mission's dock tie (io/live_tie.hpp). Runs the real binary over DDS
// (shared memory) on tests/data/scenarios/dds_short.yaml (a 900-s dock tie, then a line).
//
// The "bench" calibration is the mission's own post-processing tie fit (b0 only) with b0 + 3 mGal and t0 moved
// 6 days back: its true level is then known to be 3 mGal off, and the tie should take it back.
#include "run_cli.hpp"
#include "../support/dds_domain.hpp"
#include "../support/files.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

using auvgrav::test::CliResult;
using auvgrav::test::run_cli;
using auvgrav::test::slurp;

namespace {

const std::string kScenario = std::string(AUVGRAV_SOURCE_DIR) + "/tests/data/scenarios/dds_short.yaml";
constexpr double kB0OffsetMgal = 3.0;
constexpr unsigned kFlagTiltLeak = 1u << 7, kFlagCalibrationProvisional = 1u << 8;  // engine/track.hpp

// hh:mm:ss.s of an ISO 8601 UTC stamp as seconds of the day (dds_short stays within one day).
double seconds_of_day(const std::string& iso) {
  return std::stod(iso.substr(11, 2)) * 3600 + std::stod(iso.substr(14, 2)) * 60 + std::stod(iso.substr(17, 12));
}

struct Row {
  double t_s = 0, sigma_mgal = 0;
  unsigned flags = 0;
};
// anomaly.csv: time first, sigma_mgal by header name, flags last.
std::vector<Row> track_rows(const std::string& csv) {
  std::istringstream in(slurp(csv));
  std::string line;
  std::getline(in, line);
  int sigma_col = -1, col = 0;
  {
    std::istringstream h(line);
    std::string name;
    while (std::getline(h, name, ',')) {
      if (name == "sigma_mgal") sigma_col = col;
      ++col;
    }
  }
  std::vector<Row> rows;
  while (std::getline(in, line)) {
    Row r;
    r.t_s = seconds_of_day(line);
    std::istringstream f(line);
    std::string v;
    for (int c = 0; std::getline(f, v, ','); ++c)
      if (c == sigma_col) r.sigma_mgal = std::stod(v);
    r.flags = static_cast<unsigned>(std::stoul(line.substr(line.rfind(',') + 1)));
    rows.push_back(r);
  }
  EXPECT_GE(sigma_col, 0) << "no sigma_mgal column in " << csv;
  return rows;
}

// Mean error (mGal) of the compared points (`evaluate --errors-out`) that are not flagged `without`, and their count.
std::pair<double, int> mean_error_mgal(const std::string& truth, const std::string& track, const std::string& errors,
                                       unsigned without) {
  const auto r = run_cli({"evaluate", "--truth", truth, "--track", track, "--errors-out", errors});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  std::istringstream in(slurp(errors));
  std::string line;
  std::getline(in, line);  // time,track_mgal,truth_mgal,error_mgal,heading_deg,speed_mps,flags
  double sum = 0;
  int n = 0;
  while (std::getline(in, line)) {
    std::vector<std::string> f;
    std::istringstream ls(line);
    for (std::string v; std::getline(ls, v, ',');) f.push_back(v);
    if (f.size() != 7 || (static_cast<unsigned>(std::stoul(f[6])) & without) != 0) continue;
    sum += std::stod(f[3]);
    ++n;
  }
  return {n > 0 ? sum / n : NAN, n};
}

void write_linear_bench_config(const std::string& path) {
  std::ofstream(path) << "calibration:\n  prior: {settling_sigma_mgal: 0, b1_sigma_mgal_per_day: 1.0e-6}\n";
}

}  // namespace

TEST(LiveTie, DockTieTakesBackABenchLevelOffByThreeMgalAndReplayIsIdentical) {
  auvgrav::test::TempDir dir("dds_cli", "tie");
  // The mission plan's tie file (and the data for the reference fit): same scenario and seed as the stream.
  ASSERT_EQ(run_cli({"simulate", kScenario, "--out", dir / "plan"}).exit_code, 0);
  const std::string ties = dir / "plan/ties.csv";
  // A bench of the linear model: b1 held at 0 (a prior of 1e-6 mGal/day), no settling term.
  write_linear_bench_config(dir / "linear.yaml");
  const auto fit = run_cli({"fit", "--triax", dir / "plan/triax.csv", "--nav", dir / "plan/nav.csv", "--ties", ties,
                            "--config", dir / "linear.yaml", "--no-drift-rate", "--no-thermal", "--out",
                            dir / "fit.json", "--json"});
  ASSERT_EQ(fit.exit_code, 0) << fit.err;
  auto cal = nlohmann::json::parse(slurp(dir / "fit.json"));
  const double b0_fit_mgal = cal["parameters"]["b0_mgal"]["value"].get<double>();
  cal["parameters"]["b0_mgal"]["value"] = b0_fit_mgal + kB0OffsetMgal;
  cal["t0"] = "2026-02-23T00:00:00.000000000Z";  // 6 days before the mission (dds_short starts 2026-03-01)
  {
    std::ofstream f(dir / "bench.json");
    f << cal.dump(2) << "\n";
  }

  const int dom = auvgrav::test::reserved_dds_domain(200, 224, 10);
  CliResult live;
  std::thread t([&] {
    live = run_cli({"live", "--out", dir / "live", "--calibration", dir / "bench.json", "--ties", ties, "--domain-id",
                    std::to_string(dom), "--transport", "shm", "--idle-exit-s", "3", "--max-duration-s", "150",
                    "--json"});
  });
  const auto sim = run_cli({"simulate", kScenario, "--publish", "--rate", "max", "--out", dir / "sim", "--domain-id",
                            std::to_string(dom), "--transport", "shm", "--wait-for-subscriber-s", "30"});
  t.join();
  ASSERT_EQ(sim.exit_code, 0) << sim.err;
  ASSERT_EQ(live.exit_code, 0) << live.err;

  // What live did: one tie used, b0 taken back by the offset (two-sided).
  const auto summary = nlohmann::json::parse(slurp(dir / "live/summary.json"));
  const auto& tc = summary["tie_calibration"];
  ASSERT_TRUE(tc.is_object()) << summary.dump(2);
  EXPECT_TRUE(tc["updated"].get<bool>());
  ASSERT_EQ(tc["ties_used"].get<int>(), 1);
  const auto& tie = tc["ties"][0];
  EXPECT_GT(tie["bins"].get<int>(), 2);
  const double b0_before = tie["b0_before_mgal"].get<double>(), b0_after = tie["b0_after_mgal"].get<double>();
  EXPECT_NEAR(b0_before, b0_fit_mgal + kB0OffsetMgal, 1e-6);  // b1 = 0: the bench level, extrapolated
  EXPECT_NEAR(b0_after, b0_fit_mgal, 0.1);                     // the post-processing fit to the same tie
  // σ before: the level's change between calibrations (io::kDefaultB0ChangeMgal, 5 mGal), the extrapolation
  // over 6 days at 0.3 mGal/day (1.8 mGal) and the fit's own: √(5² + 1.8²) = 5.31 mGal; after: the tie's.
  EXPECT_GT(tie["b0_before_sigma_mgal"].get<double>(), 5.2);
  EXPECT_LT(tie["b0_before_sigma_mgal"].get<double>(), 5.5);
  EXPECT_GT(tie["b0_after_sigma_mgal"].get<double>(), 0.0);
  EXPECT_LT(tie["b0_after_sigma_mgal"].get<double>(), 0.2);
  EXPECT_EQ(live.json()["ties_used"].get<double>(), 1.0);

  // The track after the tie (points not flagged provisional or tilt leak): mean error small; the control
  // (replay without --ties, bench calibration as it is) is off by the offset at the same points.
  const auto [mean_live, n_live] = mean_error_mgal(dir / "sim/truth.csv", dir / "live/anomaly.csv", dir / "live_err.csv",
                                                   kFlagCalibrationProvisional | kFlagTiltLeak);
  const auto ctrl = run_cli({"replay", "--record", dir / "live/recording", "--calibration", dir / "bench.json", "--out",
                             dir / "control"});
  ASSERT_EQ(ctrl.exit_code, 0) << ctrl.err;
  const auto [mean_all_ctrl, n_all] = mean_error_mgal(dir / "sim/truth.csv", dir / "control/anomaly.csv",
                                                      dir / "control_err.csv", 0);
  // The control's points at the same times: its errors file row by row against live's flags.
  double sum_ctrl = 0;
  int n_ctrl = 0;
  {
    std::istringstream a(slurp(dir / "live_err.csv")), b(slurp(dir / "control_err.csv"));
    std::string la, lb;
    while (std::getline(a, la) && std::getline(b, lb)) {
      if (la.substr(0, la.find(',')) != lb.substr(0, lb.find(','))) break;
      if (la.rfind("time,", 0) == 0) continue;  // the header
      const unsigned flags = static_cast<unsigned>(std::stoul(la.substr(la.rfind(',') + 1)));
      if ((flags & (kFlagCalibrationProvisional | kFlagTiltLeak)) != 0) continue;
      std::istringstream ls(lb);
      std::string v;
      for (int c = 0; c < 4; ++c) std::getline(ls, v, ',');
      sum_ctrl += std::stod(v);
      ++n_ctrl;
    }
  }
  std::printf("after the tie: %d points, mean error %.3f mGal with --ties, %.3f without (%d of %d points compared)\n",
              n_live, mean_live, n_ctrl ? sum_ctrl / n_ctrl : NAN, n_ctrl, n_all);
  ASSERT_GT(n_live, 20);
  ASSERT_EQ(n_ctrl, n_live);
  EXPECT_GT(mean_live, -0.5);
  EXPECT_LT(mean_live, 0.5);
  const double mean_ctrl = sum_ctrl / n_ctrl;
  EXPECT_GT(mean_ctrl - mean_live, -kB0OffsetMgal - 0.2);
  EXPECT_LT(mean_ctrl - mean_live, -kB0OffsetMgal + 0.2);
  (void)mean_all_ctrl;

  // Outputs before the tie's end are flagged provisional and carry the extrapolation σ; those whose filter
  // window (300 s) starts after it are not flagged.
  const double t_end = seconds_of_day(tie["t_end"].get<std::string>());
  const auto rows = track_rows(dir / "live/anomaly.csv");
  ASSERT_GT(rows.size(), 50u);
  int before = 0, after = 0;
  for (const auto& r : rows) {
    if (r.t_s < t_end) {
      ++before;
      EXPECT_NE(r.flags & kFlagCalibrationProvisional, 0u) << r.t_s;
      EXPECT_GT(r.sigma_mgal, 1.7) << r.t_s;
    } else if (r.t_s > t_end + 300) {
      ++after;
      EXPECT_EQ(r.flags & kFlagCalibrationProvisional, 0u) << r.t_s;
      if ((r.flags & kFlagTiltLeak) == 0) {  // (the descent's leak σ is large)
        EXPECT_LT(r.sigma_mgal, 1.0) << r.t_s;
      }
    }
  }
  EXPECT_GT(before, 10);
  EXPECT_GT(after, 10);

  // replay with the same --ties: bit-identical to live.
  const auto rep = run_cli({"replay", "--record", dir / "live/recording", "--calibration", dir / "bench.json", "--ties",
                            ties, "--out", dir / "replay"});
  ASSERT_EQ(rep.exit_code, 0) << rep.err;
  EXPECT_EQ(slurp(dir / "replay/anomaly.csv"), slurp(dir / "live/anomaly.csv")) << "replay differs from live";
}

// A tie whose window ends before the data start: no usable epochs, warned, the bench calibration stays
// (provisional, flagged).
TEST(LiveTie, ATieOutsideTheDataKeepsTheBenchCalibrationProvisional) {
  auvgrav::test::TempDir dir("dds_cli", "tie_outside");
  ASSERT_EQ(run_cli({"simulate", kScenario, "--out", dir / "plan"}).exit_code, 0);
  // A recording to replay (live without --ties).
  const int dom = auvgrav::test::reserved_dds_domain(200, 224, 11);
  CliResult live;
  std::thread t([&] {
    live = run_cli({"live", "--out", dir / "live", "--domain-id", std::to_string(dom), "--transport", "shm",
                    "--idle-exit-s", "3", "--max-duration-s", "150"});
  });
  const auto sim = run_cli({"simulate", kScenario, "--publish", "--rate", "max", "--out", dir / "sim", "--domain-id",
                            std::to_string(dom), "--transport", "shm", "--wait-for-subscriber-s", "30"});
  t.join();
  ASSERT_EQ(sim.exit_code, 0) << sim.err;
  ASSERT_EQ(live.exit_code, 0) << live.err;
  write_linear_bench_config(dir / "linear.yaml");
  const auto fit = run_cli({"fit", "--triax", dir / "plan/triax.csv", "--nav", dir / "plan/nav.csv", "--ties",
                            dir / "plan/ties.csv", "--config", dir / "linear.yaml", "--no-drift-rate", "--no-thermal",
                            "--out", dir / "bench.json"});
  ASSERT_EQ(fit.exit_code, 0) << fit.err;
  {
    std::ofstream f(dir / "late_ties.csv");
    std::istringstream in(slurp(dir / "plan/ties.csv"));
    std::string header;
    std::getline(in, header);
    f << header << "\n";
    // The tie a day before the mission: same columns, earlier times.
    std::string line;
    std::getline(in, line);
    line.replace(0, 10, "2026-02-28");
    const auto comma = line.find(',');
    line.replace(comma + 1, 10, "2026-02-28");
    f << line << "\n";
  }
  const auto rep = run_cli({"replay", "--record", dir / "live/recording", "--calibration", dir / "bench.json", "--ties",
                            dir / "late_ties.csv", "--out", dir / "replay", "--json"});
  ASSERT_EQ(rep.exit_code, 0) << rep.err;
  EXPECT_NE(rep.err.find("not used"), std::string::npos) << rep.err;
  const auto summary = nlohmann::json::parse(slurp(dir / "replay/summary.json"));
  EXPECT_FALSE(summary["tie_calibration"]["updated"].get<bool>());
  EXPECT_EQ(rep.json()["ties_used"].get<double>(), 0.0);
  const auto rows = track_rows(dir / "replay/anomaly.csv");
  ASSERT_GT(rows.size(), 10u);
  for (const auto& r : rows) EXPECT_NE(r.flags & kFlagCalibrationProvisional, 0u) << r.t_s;
}
