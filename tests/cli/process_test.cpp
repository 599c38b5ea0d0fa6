// `auvgrav process`, `fit` and `evaluate` end to end on a short simulated mission (tests/data/scenarios).
#include "run_cli.hpp"
#include "../support/files.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

using auvgrav::test::run_cli;
using auvgrav::test::slurp;
namespace fs = std::filesystem;

namespace {
const std::string kScenario = std::string(AUVGRAV_SOURCE_DIR) + "/tests/data/scenarios/short_survey.yaml";
// The simulated sensor's mount and lever arm (scenario.hpp defaults): without them SISG mis-projects by
// g(1 − cos 0.36°) ≈ 19 mGal.
const char* kInstallation = "mount_pitch_deg: 0.3\nmount_roll_deg: -0.2\nmount_yaw_deg: 0.5\nlever_arm_m: [0.0, 0.5, -0.2]\n";

struct Mission {
  fs::path dir;
  Mission() {
    dir = fs::temp_directory_path() / ("auvgrav_process_test_" + std::to_string(::getpid()));
    fs::remove_all(dir);
    const auto r = run_cli({"simulate", kScenario, "--out", (dir / "sim").string()});
    EXPECT_EQ(r.exit_code, 0) << r.err;
  }
  ~Mission() { fs::remove_all(dir); }
  std::string f(const std::string& name) const { return (dir / "sim" / name).string(); }
};
const Mission& mission() {
  static Mission m;
  return m;
}
std::size_t lines(const fs::path& p) {
  std::ifstream in(p);
  std::size_t n = 0;
  std::string s;
  while (std::getline(in, s)) ++n;
  return n;
}
}  // namespace

TEST(CliProcess, WritesTrackFilesAndSummary) {
  const auto& m = mission();
  const fs::path out = m.dir / "track";
  // The installation of the simulated sensor (scenario.hpp defaults); no bench prior here: the single tie
  // fixes the bias; no drift rate or thermal from one tie.
  std::ofstream(m.dir / "cfg.yaml") << kInstallation << "calibration: {fit: ties, drift_rate: false, thermal: false}\n"
                                    << "filter: {length_s: 300, output_interval_s: 10}\n";
  auto r = run_cli({"process", "--triax", m.f("triax.csv"), "--nav", m.f("nav.csv"), "--ties", m.f("ties.csv"),
                    "--config", (m.dir / "cfg.yaml").string(), "--out", out.string(), "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = r.json();
  EXPECT_EQ(j["triax_in"].get<double>(), static_cast<double>(lines(m.f("triax.csv")) - 1));
  EXPECT_GT(j["outputs"].get<double>(), 50);
  for (const char* f : {"anomaly.csv", "anomaly.geojson", "anomaly.m77t", "summary.json", "summary.txt", "calibration.json"})
    EXPECT_TRUE(fs::exists(out / f)) << f;
  EXPECT_EQ(lines(out / "anomaly.csv") - 1, j["outputs"].get<std::size_t>());
  // The track against the truth: one tie fixes the bias, so the error is bounded by the
  // unmodelled drift and thermal terms over 20 minutes plus noise.
  r = run_cli({"evaluate", "--truth", m.f("truth.csv"), "--track", (out / "anomaly.csv").string(), "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto e = r.json();
  EXPECT_GT(e["matched_points"].get<double>(), 50);
  EXPECT_LT(e["rms_error_mgal"].get<double>(), 2.0);
  EXPECT_GE(e["rms_error_mgal"].get<double>(), 0.0);
}

// The sensor's IIR configured away (iir_corner_hz: 0) under a 1-Hz log of 10-Hz navigation: each triax
// sample reads the depth's unsmoothed second difference, whose noise no output filter removes (aliased).
// Sigma says so (thousands of mGal); the summary must also say why, with what to check. With the
// sensor's own corner, no such warning.
TEST(CliProcess, DepthNoiseThatSwampsTheTrackIsNamedWithItsCause) {
  const auto& m = mission();
  const auto run = [&](const std::string& extra, const std::string& name) {
    std::ofstream(m.dir / (name + ".yaml")) << kInstallation << extra
                                            << "calibration: {fit: ties, drift_rate: false, thermal: false}\n";
    return run_cli({"process", "--triax", m.f("triax.csv"), "--nav", m.f("nav.csv"), "--ties", m.f("ties.csv"),
                    "--config", (m.dir / (name + ".yaml")).string(), "--out", (m.dir / name).string(), "--json"});
  };
  const auto has_depth_warning = [](const nlohmann::json& j) {
    for (const auto& [k, v] : j.items())
      if (k.rfind("warning", 0) == 0 && v.is_string() && v.get<std::string>().find("pressure depth's noise") != std::string::npos)
        return true;
    return false;
  };
  const auto bad = run("iir_corner_hz: 0\n", "no_iir");
  ASSERT_EQ(bad.exit_code, 0) << bad.err;  // a track whose sigma is honest: flagged and warned, not refused
  EXPECT_TRUE(has_depth_warning(bad.json())) << bad.out;
  EXPECT_NE(bad.err.find("Check iir_corner_hz against the sensor's own IIR"), std::string::npos) << bad.err;  // stderr too
  const auto good = run("", "own_iir");
  ASSERT_EQ(good.exit_code, 0) << good.err;
  EXPECT_FALSE(has_depth_warning(good.json())) << good.out;
}

// A 10-s navigation gap in the dock tie: the engine's IIR model restarts after it and warms up for 20 τ,
// its motion correction not yet the sensor's (heave at the surface). The tie's averages leave those epochs
// out; they had put b0 at −0.9 ± 181.8 mGal (14.9 ± 0.16 without the gap).
TEST(CliProcess, ANavigationGapInTheTieLeavesItsLevel) {
  const auto& m = mission();
  {
    std::ifstream in(m.f("nav.csv"));
    std::ofstream out(m.dir / "nav_tie_gap.csv");
    std::string line;
    int dropped = 0;
    while (std::getline(in, line)) {
      const std::string hms = line.size() > 19 ? line.substr(11, 8) : "";
      if (hms >= "00:05:00" && hms < "00:05:10") {
        ++dropped;
        continue;
      }
      out << line << "\n";
    }
    ASSERT_EQ(dropped, 100);  // 10 s of 10-Hz fixes, inside the 00:00–00:15 dock tie
  }
  std::ofstream(m.dir / "tie_gap.yaml") << kInstallation << "calibration: {fit: ties, drift_rate: false, thermal: false}\n"
                                        << "filter: {kind: boxcar, length_s: 60, output_interval_s: 10}\n";
  const auto run = [&](const std::string& nav, const std::string& out) {
    auto r = run_cli({"process", "--triax", m.f("triax.csv"), "--nav", nav, "--ties", m.f("ties.csv"), "--config",
                      (m.dir / "tie_gap.yaml").string(), "--out", (m.dir / out).string(), "--json"});
    EXPECT_EQ(r.exit_code, 0) << r.err;
    return r.json();
  };
  const auto whole = run(m.f("nav.csv"), "tie_whole"), gap = run((m.dir / "nav_tie_gap.csv").string(), "tie_gap");
  EXPECT_NEAR(gap["b0_mgal"].get<double>(), whole["b0_mgal"].get<double>(), 0.3);  // mGal
  EXPECT_LT(gap["b0_sigma_mgal"].get<double>(), 2 * whole["b0_sigma_mgal"].get<double>());
  EXPECT_GT(gap["b0_sigma_mgal"].get<double>(), 0.9 * whole["b0_sigma_mgal"].get<double>());  // fewer bins, not more
}

// A tie the data do not reach (here a day before the mission) is named in the warnings, and the
// calibration's t0 is the mission's start, not the first tie bin: the settling runs from the power-on.
// (With the start tie lost, t0 had sat at the end tie, and the model held no settling, with no
// uncertainty, over the whole mission before it.)
TEST(CliProcess, ATieOutsideTheDataIsNamedAndT0IsTheMissionStart) {
  const auto& m = mission();
  {
    std::ifstream in(m.f("ties.csv"));
    std::ofstream out(m.dir / "ties_outside.csv");
    std::string header, line;
    std::getline(in, header);
    out << header << "\n";
    out << "2026-02-28T00:00:00Z,2026-02-28T00:30:00Z,36.8,-122,0.2,979888.3,0.02\n";
    while (std::getline(in, line)) out << line << "\n";
  }
  std::ofstream(m.dir / "tie_out.yaml") << kInstallation << "calibration: {fit: ties, drift_rate: false, thermal: false}\n";
  const auto r = run_cli({"process", "--triax", m.f("triax.csv"), "--nav", m.f("nav.csv"), "--ties",
                          (m.dir / "ties_outside.csv").string(), "--config", (m.dir / "tie_out.yaml").string(), "--out",
                          (m.dir / "tie_out").string(), "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("the tie 2026-02-28T00:00:00.000000000Z – 2026-02-28T00:30:00.000000000Z gave no observations"),
            std::string::npos)
      << r.err;
  std::ifstream cal(m.dir / "tie_out" / "calibration.json");
  const auto j = nlohmann::json::parse(cal);
  EXPECT_EQ(j["t0"].get<std::string>(), "2026-03-01T00:00:00.000000000Z");  // the first fix (before: 00:04:04)
}

TEST(CliProcess, BadLinesAreCountedAndTheRunContinues) {
  const auto& m = mission();
  // Copy triax.csv with three damaged lines.
  std::ifstream in(m.f("triax.csv"));
  std::ofstream out(m.dir / "triax_bad.csv");
  std::string s;
  int i = 0;
  while (std::getline(in, s)) {
    if (i == 100) s = s.substr(0, s.find(','));           // field count
    if (i == 200) s += " m/s2";                            // unit in a number
    if (i == 300) s.replace(s.find(',') + 1, 1, "x");      // not a number
    out << s << '\n';
    ++i;
  }
  out.close();
  std::ofstream(m.dir / "cfg2.yaml") << "calibration: {fit: none}\nfilter: {length_s: 120}\n";
  auto r = run_cli({"process", "--triax", (m.dir / "triax_bad.csv").string(), "--nav", m.f("nav.csv"), "--config",
                    (m.dir / "cfg2.yaml").string(), "--out", (m.dir / "bad").string(), "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto text = [](const fs::path& p) {
    std::ifstream f(p);
    std::stringstream b;
    b << f.rdbuf();
    return b.str();
  };
  const std::string txt = text(m.dir / "bad" / "summary.txt");
  EXPECT_NE(txt.find("triax_bad.csv:101"), std::string::npos) << txt;
  EXPECT_NE(txt.find("triax_bad.csv:201"), std::string::npos) << txt;
  EXPECT_NE(txt.find("triax_bad.csv:301"), std::string::npos) << txt;
  EXPECT_EQ(r.json()["triax_in"].get<double>(), static_cast<double>(lines(m.f("triax.csv")) - 1 - 3));

  // The same run with the triax parsed on the engine's thread (pass 2 reads CSV on a second one by
  // default, io/formats/prefetch_source.hpp): the same track, bytes, and the same counts and messages.
  ::setenv("AUVGRAV_READ_THREAD", "0", 1);
  const auto one = run_cli({"process", "--triax", (m.dir / "triax_bad.csv").string(), "--nav", m.f("nav.csv"),
                            "--config", (m.dir / "cfg2.yaml").string(), "--out", (m.dir / "bad1").string(), "--json"});
  ::unsetenv("AUVGRAV_READ_THREAD");
  ASSERT_EQ(one.exit_code, 0) << one.err;
  EXPECT_FALSE(text(m.dir / "bad" / "anomaly.csv").empty());
  EXPECT_EQ(text(m.dir / "bad" / "anomaly.csv"), text(m.dir / "bad1" / "anomaly.csv"));
  for (const char* key : {"triax_in", "outputs", "triax_bad_lines"}) {
    if (!r.json().contains(key)) continue;
    EXPECT_EQ(r.json()[key], one.json()[key]) << key;
  }
  const std::string txt1 = text(m.dir / "bad1" / "summary.txt");
  for (const char* where : {"triax_bad.csv:101", "triax_bad.csv:201", "triax_bad.csv:301"})
    EXPECT_NE(txt1.find(where), std::string::npos) << txt1;
}

TEST(CliProcess, FitWritesACalibrationAndRefusesWithoutTies) {
  const auto& m = mission();
  const std::string cal = (m.dir / "cal.json").string();
  std::ofstream(m.dir / "inst.yaml") << kInstallation;
  auto r = run_cli({"fit", "--config", (m.dir / "inst.yaml").string(), "--triax", m.f("triax.csv"), "--nav",
                    m.f("nav.csv"), "--ties", m.f("ties.csv"), "--no-drift-rate", "--no-thermal", "--out", cal, "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(fs::exists(cal));
  // b0 at the dock: Z bias 8 mGal + Z scale 2 ppm of g (1.96 mGal) + the thermal error there,
  // 1 mGal/K × (15 − 10) °C = 5 mGal (simulator truth: 14.8 mGal); ± 1 mGal for noise and the tie.
  const double b0 = r.json()["b0_mgal"].get<double>();
  EXPECT_NEAR(b0, 14.8, 1.0);
  r = run_cli({"fit", "--triax", m.f("triax.csv"), "--nav", m.f("nav.csv"), "--out", cal});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--ties"), std::string::npos) << r.err;
}

// ------------------------------------------------------------------------------------------------
// Error budget (`evaluate --without`, `scenario run --budget`).

namespace {

/// Copy of anomaly.csv with offset_mgal added to the anomaly_mgal column (written with 17 digits).
void offset_track(const fs::path& in_path, const fs::path& out_path, double offset_mgal) {
  std::ifstream in(in_path);
  std::ofstream out(out_path);
  std::string line;
  std::getline(in, line);
  out << line << "\n";
  std::vector<std::string> head;
  {
    std::stringstream ss(line);
    std::string x;
    while (std::getline(ss, x, ',')) head.push_back(x);
  }
  const auto col = static_cast<std::size_t>(std::find(head.begin(), head.end(), "anomaly_mgal") - head.begin());
  ASSERT_LT(col, head.size());
  while (std::getline(in, line)) {
    std::vector<std::string> f;
    std::stringstream ss(line);
    std::string x;
    while (std::getline(ss, x, ',')) f.push_back(x);
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.17g", std::stod(f.at(col)) + offset_mgal);
    f[col] = buf;
    for (std::size_t i = 0; i < f.size(); ++i) out << (i ? "," : "") << f[i];
    out << "\n";
  }
}

}  // namespace

TEST(CliEvaluate, BudgetOfAnIdenticalRunIsZeroAndAnInjectedOffsetShowsAsItself) {
  const auto& m = mission();
  const fs::path out = m.dir / "budget_track";
  std::ofstream(m.dir / "bcfg.yaml") << kInstallation << "calibration: {fit: ties, drift_rate: false, thermal: false}\n";
  auto r = run_cli({"process", "--triax", m.f("triax.csv"), "--nav", m.f("nav.csv"), "--ties", m.f("ties.csv"),
                    "--config", (m.dir / "bcfg.yaml").string(), "--out", out.string(), "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const fs::path track = out / "anomaly.csv";
  offset_track(track, m.dir / "offset.csv", 1.25);
  r = run_cli({"evaluate", "--truth", m.f("truth.csv"), "--track", track.string(), "--summary",
               (out / "summary.json").string(), "--without", "same=" + track.string(), "--without",
               "offset=" + (m.dir / "offset.csv").string(), "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = r.json();
  EXPECT_GT(j["budget_same_compared_points"].get<double>(), 50);
  EXPECT_NEAR(j["budget_same_diff_rms_mgal"].get<double>(), 0.0, 1e-9);
  EXPECT_NEAR(j["budget_same_rms_without_mgal"].get<double>(), j["rms_error_mgal"].get<double>(), 1e-9);
  // all − without = −1.25 mGal at every point.
  EXPECT_NEAR(j["budget_offset_diff_mean_mgal"].get<double>(), -1.25, 1e-9);
  EXPECT_NEAR(j["budget_offset_diff_rms_mgal"].get<double>(), 1.25, 1e-9);
  EXPECT_NEAR(j["budget_rss_mgal"].get<double>(), 1.25, 1e-9);
  // The error without the offset: RMS of (error + 1.25) = √(rms² + 2·1.25·mean + 1.25²).
  const double rms = j["rms_error_mgal"].get<double>(), mean = j["mean_error_mgal"].get<double>();
  EXPECT_NEAR(j["budget_offset_rms_without_mgal"].get<double>(), std::sqrt(rms * rms + 2.5 * mean + 1.5625), 1e-6);
  // Bad usage names the option.
  r = run_cli({"evaluate", "--truth", m.f("truth.csv"), "--track", track.string(), "--without", track.string()});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--without"), std::string::npos) << r.err;
}

// Outputs flagged kFlagTiltLeak (128) stay in the error statistics, and are also counted and left out of
// a second RMS / max: here every other unflagged point is flagged too and given a 10 mGal error on top.
TEST(CliEvaluate, TiltLeakFlaggedPointsAreCountedAndLeftOutOfTheSecondRms) {
  const auto& m = mission();
  const fs::path out = m.dir / "tilt_track";
  std::ofstream(m.dir / "tcfg.yaml") << kInstallation << "calibration: {fit: ties, drift_rate: false, thermal: false}\n";
  auto r = run_cli({"process", "--triax", m.f("triax.csv"), "--nav", m.f("nav.csv"), "--ties", m.f("ties.csv"),
                    "--config", (m.dir / "tcfg.yaml").string(), "--out", out.string(), "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const fs::path errs = m.dir / "tilt_errors.csv";
  r = run_cli({"evaluate", "--truth", m.f("truth.csv"), "--track", (out / "anomaly.csv").string(), "--errors-out",
               errs.string(), "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto plain = r.json();
  // The compared points: time → (error, flags), from --errors-out.
  std::map<std::string, std::pair<double, unsigned long>> error_at;
  {
    std::ifstream in(errs);
    std::string line;
    std::getline(in, line);
    while (std::getline(in, line)) {
      std::vector<std::string> f;
      std::stringstream ss(line);
      std::string x;
      while (std::getline(ss, x, ',')) f.push_back(x);
      error_at[f.at(0)] = {std::stod(f.at(3)), std::stoul(f.at(6))};
    }
  }
  ASSERT_GT(error_at.size(), 50u);
  {
    // The mission's descents are flagged already; the second RMS leaves them out.
    double ss0 = 0;
    std::size_t n0 = 0, f0 = 0;
    for (const auto& kv : error_at) {
      if (kv.second.second & 128u) {
        ++f0;
      } else {
        ss0 += kv.second.first * kv.second.first;
        ++n0;
      }
    }
    EXPECT_EQ(plain["tilt_leak_points"].get<double>(), static_cast<double>(f0));
    EXPECT_NEAR(plain["rms_error_without_tilt_leak_mgal"].get<double>(), std::sqrt(ss0 / static_cast<double>(n0)), 1e-9);
  }
  // Flag every other compared row (+10 mGal); the RMS of the rest is what the second RMS must give.
  std::ifstream in(out / "anomaly.csv");
  std::ofstream mod(m.dir / "tilt_modified.csv");
  std::string line;
  std::getline(in, line);
  mod << line << "\n";
  std::vector<std::string> head;
  {
    std::stringstream ss(line);
    std::string x;
    while (std::getline(ss, x, ',')) head.push_back(x);
  }
  const auto col = [&](const char* name) {
    return static_cast<std::size_t>(std::find(head.begin(), head.end(), name) - head.begin());
  };
  const std::size_t c_time = col("time"), c_anom = col("anomaly_mgal"), c_flags = col("flags");
  ASSERT_LT(c_flags, head.size());
  std::size_t k = 0, flagged = 0;
  double ss_rest = 0, max_rest = 0;
  std::size_t n_rest = 0;
  while (std::getline(in, line)) {
    std::vector<std::string> f;
    std::stringstream ss(line);
    std::string x;
    while (std::getline(ss, x, ',')) f.push_back(x);
    const auto it = error_at.find(f.at(c_time));
    if (it != error_at.end()) {
      if ((it->second.second & 128u) != 0) {
        ++flagged;
      } else if (k++ % 2 == 0) {
        char buf[64];
        std::snprintf(buf, sizeof buf, "%.17g", std::stod(f[c_anom]) + 10.0);
        f[c_anom] = buf;
        f[c_flags] = std::to_string(std::stoul(f[c_flags]) | 128u);
        ++flagged;
      } else {
        ss_rest += it->second.first * it->second.first;
        max_rest = std::max(max_rest, std::abs(it->second.first));
        ++n_rest;
      }
    }
    for (std::size_t i = 0; i < f.size(); ++i) mod << (i ? "," : "") << f[i];
    mod << "\n";
  }
  mod.close();
  r = run_cli({"evaluate", "--truth", m.f("truth.csv"), "--track", (m.dir / "tilt_modified.csv").string(), "--summary",
               (out / "summary.json").string(), "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = r.json();
  EXPECT_EQ(j["matched_points"].get<double>(), plain["matched_points"].get<double>());  // still compared
  EXPECT_EQ(j["tilt_leak_points"].get<double>(), static_cast<double>(flagged));
  EXPECT_GT(j["rms_error_mgal"].get<double>(), 5.0);  // the flagged +10 mGal are in the main RMS
  // error_at holds the errors as the CSV printed them (shortest round trip): equal to ~1e-9 mGal.
  EXPECT_NEAR(j["rms_error_without_tilt_leak_mgal"].get<double>(), std::sqrt(ss_rest / static_cast<double>(n_rest)), 1e-9);
  EXPECT_NEAR(j["max_abs_error_without_tilt_leak_mgal"].get<double>(), max_rest, 1e-9);
}

// The drift fit and the σ coverage use only unflagged outputs (any flag but static): a track where every
// fourth row is flagged (turn, 8) and given a ramp of +50 … +150 mGal reports the same drift, σ, ρ and
// coverage as the same track with those rows deleted; the flagged rows are still in the RMS.
TEST(CliEvaluate, FlaggedOutputsStayOutOfTheDriftFitAndTheCoverage) {
  const auto& m = mission();
  const fs::path out = m.dir / "drift_track";
  std::ofstream(m.dir / "dcfg.yaml") << kInstallation << "calibration: {fit: ties, drift_rate: false, thermal: false}\n";
  auto r = run_cli({"process", "--triax", m.f("triax.csv"), "--nav", m.f("nav.csv"), "--ties", m.f("ties.csv"),
                    "--config", (m.dir / "dcfg.yaml").string(), "--out", out.string(), "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::ifstream in(out / "anomaly.csv");
  std::ofstream flagged(m.dir / "drift_flagged.csv"), removed(m.dir / "drift_removed.csv");
  std::string line;
  std::getline(in, line);
  flagged << line << "\n";
  removed << line << "\n";
  std::vector<std::string> head;
  {
    std::stringstream ss(line);
    std::string x;
    while (std::getline(ss, x, ',')) head.push_back(x);
  }
  const auto col = [&](const char* name) {
    return static_cast<std::size_t>(std::find(head.begin(), head.end(), name) - head.begin());
  };
  const std::size_t c_anom = col("anomaly_mgal"), c_flags = col("flags");
  ASSERT_LT(c_flags, head.size());
  std::vector<std::string> rows;
  while (std::getline(in, line)) rows.push_back(line);
  ASSERT_GT(rows.size(), 50u);
  for (std::size_t k = 0; k < rows.size(); ++k) {
    if (k % 4 != 1) {
      flagged << rows[k] << "\n";
      removed << rows[k] << "\n";
      continue;
    }
    std::vector<std::string> f;
    std::stringstream ss(rows[k]);
    std::string x;
    while (std::getline(ss, x, ',')) f.push_back(x);
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.17g", std::stod(f[c_anom]) + 50.0 + 100.0 * static_cast<double>(k) / static_cast<double>(rows.size()));
    f[c_anom] = buf;
    f[c_flags] = std::to_string(std::stoul(f[c_flags]) | 8u);
    for (std::size_t i = 0; i < f.size(); ++i) flagged << (i ? "," : "") << f[i];
    flagged << "\n";
  }
  flagged.close();
  removed.close();
  const auto eval = [&](const fs::path& track) {
    const auto res = run_cli({"evaluate", "--truth", m.f("truth.csv"), "--track", track.string(), "--summary",
                              (out / "summary.json").string(), "--json"});
    EXPECT_EQ(res.exit_code, 0) << res.err;
    return res.json();
  };
  const auto a = eval(m.dir / "drift_flagged.csv"), b = eval(m.dir / "drift_removed.csv");
  EXPECT_GT(a["matched_points"].get<double>(), b["matched_points"].get<double>());
  EXPECT_GT(b["drift_points"].get<double>(), 50);
  for (const char* key : {"drift_points", "drift_mgal_per_day", "drift_sigma_mgal_per_day", "drift_sigma_iid_mgal_per_day",
                          "residual_lag1_corr", "n_effective", "rms_detrended_mgal", "coverage_points",
                          "within_1sigma_fraction", "within_2sigma_fraction", "sigma_ratio_rms"}) {
    EXPECT_EQ(a[key].get<double>(), b[key].get<double>()) << key;
  }
  EXPECT_GT(a["rms_error_mgal"].get<double>(), 40.0);  // the flagged rows' +50 … +150 mGal are in the RMS
  // Within [0, 1], and the AR(1) σ is never below the independent-residual one.
  EXPECT_GE(b["within_1sigma_fraction"].get<double>(), 0.0);
  EXPECT_LE(b["within_1sigma_fraction"].get<double>(), b["within_2sigma_fraction"].get<double>());
  EXPECT_LE(b["within_2sigma_fraction"].get<double>(), 1.0);
  EXPECT_GE(b["drift_sigma_mgal_per_day"].get<double>(), b["drift_sigma_iid_mgal_per_day"].get<double>());
}

TEST(CliScenario, BudgetSwitchesSourcesOffInTurn) {
  const auto& m = mission();
  const fs::path out = m.dir / "scenario_budget";
  // Drift already off in the scenario: it is not run, and named. The processing as in the tests above.
  std::ofstream(m.dir / "budget_scenario.yaml") << [] {
    std::ifstream in(kScenario);
    std::stringstream ss;
    ss << in.rdbuf();
    // A bound that always holds, so that a plain `scenario run` writes a track too.
    return ss.str() + "\nexpect:\n  - {metric: rms_error_mgal, max: 1000}\n";
  }();
  auto r = run_cli({"scenario", "run", (m.dir / "budget_scenario.yaml").string(), "--out", out.string(), "--set",
                    "sensor.drift_enabled=false", "--set", "process.calibration.drift_rate=false", "--set",
                    "process.calibration.thermal=false", "--budget", "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err << r.out;
  const auto j = r.json();
  EXPECT_EQ(j["budget_off_in_scenario"].get<std::string>(), "drift");
  EXPECT_FALSE(j.contains("budget_drift_diff_rms_mgal"));
  for (const char* s : {"noise", "bias", "scale", "misalignment", "thermal", "navigation", "ties"}) {
    const std::string k = std::string("budget_") + s;
    ASSERT_TRUE(j.contains(k + "_diff_rms_mgal")) << s;
    EXPECT_GT(j[k + "_compared_points"].get<double>(), 50) << s;
    EXPECT_GE(j[k + "_diff_rms_mgal"].get<double>(), 0.0) << s;
  }
  // Sensor noise and the tie error are each a real, non-zero share. (Not a constant offset for the tie:
  // the simulator draws every random source from one stream, so switching one off re-draws the others;
  // see the README's error-budget notes.)
  EXPECT_GT(j["budget_noise_diff_rms_mgal"].get<double>(), 1e-4);
  EXPECT_GT(j["budget_ties_diff_rms_mgal"].get<double>(), 1e-4);
  // The bias is by far the largest error source of this 20-minute mission with one tie (horizontal biases
  // of ±20 mGal projected by the pitched descent): its share exceeds the noise's.
  EXPECT_GT(j["budget_bias_diff_rms_mgal"].get<double>(), j["budget_noise_diff_rms_mgal"].get<double>());
  // RSS: the root-sum-square of the shares as printed.
  double ss = 0;
  for (const char* s : {"noise", "bias", "scale", "misalignment", "thermal", "navigation", "ties"})
    ss += std::pow(j[std::string("budget_") + s + "_diff_rms_mgal"].get<double>(), 2);
  EXPECT_NEAR(j["budget_rss_mgal"].get<double>(), std::sqrt(ss), 1e-6);
  EXPECT_NEAR(j["budget_rss_over_total"].get<double>(), std::sqrt(ss) / j["total_rms_error_mgal"].get<double>(), 1e-6);

  // A source off in both runs: the same scenario with drift off, run again as the "without drift" run,
  // gives a difference of 0 (the runs are deterministic for a seed).
  const fs::path again = m.dir / "scenario_again";
  r = run_cli({"scenario", "run", (m.dir / "budget_scenario.yaml").string(), "--out", again.string(), "--set",
               "sensor.drift_enabled=false", "--set", "process.calibration.drift_rate=false", "--set",
               "process.calibration.thermal=false", "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  r = run_cli({"evaluate", "--truth", (out / "all" / "sim" / "truth.csv").string(), "--track",
               (out / "all" / "track" / "anomaly.csv").string(), "--without",
               "drift=" + (again / "track" / "anomaly.csv").string(), "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NEAR(r.json()["budget_drift_diff_rms_mgal"].get<double>(), 0.0, 1e-9);
}

// A resolved scenario file repeats its run, prior included: `--seed` and `--set sensor.…` reach the prior
// (bench) scenario, so the mission's resolved file names the prior as the run simulated it
// (DIR/prior/sim/scenario.resolved.yaml). Before, it named the bench file, whose own seed and sensor the
// rerun's prior then had: another bench fit, another track.
TEST(CliScenario, ResolvedFileRepeatsTheRunWithItsPrior) {
  const auto& m = mission();
  const std::string base = slurp(kScenario);
  const fs::path d = m.dir / "resolved_prior";
  fs::create_directories(d);
  std::ofstream(d / "bench.yaml") << base;  // the same instrument on the same dock: its own seed 7
  // The noise-floor metric runs the scenario (and its prior) again with only the sensor noise on.
  std::ofstream(d / "survey.yaml")
      << base << "process:\n  filter: {kind: boxcar, length_s: 60, output_interval_s: 10}\n"
      << "  calibration: {fit: ties, drift_rate: false, thermal: false, prior_scenario: bench.yaml}\n"
      << "expect:\n  - {metric: rms_error_mgal, max: 1000}\n  - {metric: noise_floor_ratio, max: 1000}\n";
  const fs::path a = d / "a", b = d / "b";
  auto r = run_cli({"scenario", "run", (d / "survey.yaml").string(), "--seed", "11", "--set", "sensor.log_rate_hz=2",
                    "--out", a.string(), "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err << r.out;
  const std::string resolved = slurp(a / "sim" / "scenario.resolved.yaml");
  EXPECT_NE(resolved.find("\n    prior_scenario: \"../prior/sim/scenario.resolved.yaml\"\n"), std::string::npos) << resolved;
  const std::string prior_resolved = slurp(a / "prior" / "sim" / "scenario.resolved.yaml");
  EXPECT_NE(prior_resolved.find("\nseed: 11\n"), std::string::npos) << prior_resolved;
  EXPECT_NE(prior_resolved.find("\n  log_rate_hz: 2\n"), std::string::npos) << prior_resolved;
  // The floor's bench has the floor's error sources: only the noise.
  const std::string floor_prior = slurp(a / "noise_floor" / "prior" / "sim" / "scenario.resolved.yaml");
  EXPECT_NE(floor_prior.find("\n  bias_enabled: false\n"), std::string::npos) << floor_prior;
  EXPECT_NE(floor_prior.find("\n  noise_enabled: true\n"), std::string::npos) << floor_prior;

  r = run_cli({"scenario", "run", (a / "sim" / "scenario.resolved.yaml").string(), "--out", b.string(), "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err << r.out;
  // The same fit; its data_used names its own folder.
  std::string cal_a = slurp(a / "prior" / "calibration.json");
  const std::string from = (a / "prior" / "sim").string(), to = (b / "prior" / "sim").string();
  ASSERT_NE(cal_a.find(from), std::string::npos);
  cal_a.replace(cal_a.find(from), from.size(), to);
  EXPECT_EQ(slurp(b / "prior" / "calibration.json"), cal_a);
  const std::string track_a = slurp(a / "track" / "anomaly.csv");
  EXPECT_GT(track_a.size(), 1000u);
  EXPECT_EQ(slurp(b / "track" / "anomaly.csv"), track_a);
  EXPECT_EQ(slurp(b / "prior" / "sim" / "scenario.resolved.yaml"), prior_resolved);
}

// ------------------------------------------------------------------------------------------------
// Static periods declared in the configuration (fit --fit static / ties+static).

TEST(CliFit, DeclaredStaticWindowsAreUsedAndChecked) {
  const auto& m = mission();
  const std::string cal = (m.dir / "static_cal.json").string();
  // The mission's 900-s dock (2026-03-01T00:00:00Z–00:15:00Z) declared static; 60-s filter, 60-s margins.
  std::ofstream(m.dir / "static_ok.yaml")
      << kInstallation << "filter: {length_s: 60, output_interval_s: 10}\n"
      << "calibration:\n  thermal: false\n  static: {detect: false, margin_s: 60, windows: "
         "[[2026-03-01T00:00:00Z, 2026-03-01T00:15:00Z]]}\n";
  auto r = run_cli({"fit", "--fit", "static", "--config", (m.dir / "static_ok.yaml").string(), "--triax",
                    m.f("triax.csv"), "--nav", m.f("nav.csv"), "--out", cal, "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  auto j = r.json();
  EXPECT_EQ(j["fit"].get<std::string>(), "static");
  EXPECT_EQ(j["static_periods_used"].get<double>(), 1.0);
  EXPECT_EQ(j["static_groups"].get<double>(), 1.0);
  // b0 is absorbed by the period's unknown gravity: reported, not invented.
  EXPECT_FALSE(j.contains("b0_mgal"));
  EXPECT_NE(j["source_b0"].get<std::string>().find("not observable"), std::string::npos) << j["source_b0"];
  // One 15-min rest cannot tell a drift rate: b1 stays at its prior, and says so.
  EXPECT_NE(j["source_b1"].get<std::string>().find("prior (the data add little"), std::string::npos) << j["source_b1"];

  // ties+static: the tie gives b0 (the simulator's truth 14.8 mGal at the dock, see above).
  r = run_cli({"fit", "--fit", "ties+static", "--config", (m.dir / "static_ok.yaml").string(), "--triax",
               m.f("triax.csv"), "--nav", m.f("nav.csv"), "--ties", m.f("ties.csv"), "--no-drift-rate", "--out", cal,
               "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  j = r.json();
  EXPECT_NEAR(j["b0_mgal"].get<double>(), 14.8, 1.0);
  EXPECT_EQ(j["source_b0"].get<std::string>(), "ties");

  // process with fit: static: summary.json lists the period and each parameter's source.
  std::ofstream(m.dir / "static_process.yaml")
      << kInstallation << "filter: {length_s: 60, output_interval_s: 10}\n"
      << "calibration:\n  fit: static\n  thermal: false\n  static: {detect: false, margin_s: 60, windows: "
         "[[2026-03-01T00:00:00Z, 2026-03-01T00:15:00Z]]}\n";
  r = run_cli({"process", "--config", (m.dir / "static_process.yaml").string(), "--triax", m.f("triax.csv"), "--nav",
               m.f("nav.csv"), "--out", (m.dir / "static_track").string(), "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  {
    std::ifstream in(m.dir / "static_track" / "summary.json");
    const auto s = nlohmann::json::parse(in);
    const auto& c = s.at("calibration");
    EXPECT_EQ(c.at("fit").get<std::string>(), "static");
    ASSERT_EQ(c.at("static_periods").size(), 1u);
    const auto& p = c.at("static_periods")[0];
    EXPECT_EQ(p.at("source").get<std::string>(), "declared");
    EXPECT_TRUE(p.at("used").get<bool>());
    EXPECT_GT(p.at("bins").get<int>(), 5);
    EXPECT_EQ(p.at("start").get<std::string>(), "2026-03-01T00:01:00.000000000Z");  // after the margin
    EXPECT_NE(c.at("parameter_sources").at("b0").get<std::string>().find("not observable"), std::string::npos);
    EXPECT_FALSE(c.at("b0").at("estimated").get<bool>());
    std::ifstream txt(m.dir / "static_track" / "summary.txt");
    std::stringstream ss;
    ss << txt.rdbuf();
    EXPECT_NE(ss.str().find("static period    2026-03-01T00:01:00 to 2026-03-01T00:14:00 (declared"), std::string::npos)
        << ss.str();
  }

  // --fit overrides the configuration's calibration.fit.
  r = run_cli({"process", "--config", (m.dir / "static_process.yaml").string(), "--fit", "ties+static", "--ties",
               m.f("ties.csv"), "--triax", m.f("triax.csv"), "--nav", m.f("nav.csv"), "--out",
               (m.dir / "static_track2").string(), "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.json()["calibration_fit"].get<std::string>(), "ties+static");
  EXPECT_NE(r.json()["calibration"].get<std::string>().find("1 tie(s)"), std::string::npos) << r.out;
  {
    std::ifstream in(m.dir / "static_track2" / "summary.json");
    const auto w = nlohmann::json::parse(in).at("calibration").at("warnings").dump();
    EXPECT_NE(w.find("overlaps the tie window"), std::string::npos) << w;
  }

  // A declared window that runs onto the cruise leg: refused, naming the window and the failed threshold.
  std::ofstream(m.dir / "static_bad.yaml")
      << kInstallation << "filter: {length_s: 60, output_interval_s: 10}\n"
      << "calibration:\n  thermal: false\n  static: {detect: false, margin_s: 60, windows: "
         "[[2026-03-01T00:00:00Z, 2026-03-01T00:25:00Z]]}\n";
  r = run_cli({"fit", "--fit", "static", "--config", (m.dir / "static_bad.yaml").string(), "--triax",
               m.f("triax.csv"), "--nav", m.f("nav.csv"), "--out", cal});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("declared static window [2026-03-01T00:01:00"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("not at rest"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("speed"), std::string::npos) << r.err;

  // The same windows from a file; a bad line is reported with file:line.
  std::ofstream(m.dir / "windows.txt") << "# dock\n\n1772323200, 2026-03-01T00:15:00Z\n";
  std::ofstream(m.dir / "static_file.yaml")
      << kInstallation << "filter: {length_s: 60, output_interval_s: 10}\n"
      << "calibration:\n  thermal: false\n  static: {detect: false, margin_s: 60, windows_file: windows.txt}\n";
  r = run_cli({"fit", "--fit", "static", "--config", (m.dir / "static_file.yaml").string(), "--triax",
               m.f("triax.csv"), "--nav", m.f("nav.csv"), "--out", cal, "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.json()["static_periods_used"].get<double>(), 1.0);
  std::ofstream(m.dir / "windows.txt") << "# dock\n1772323200; 2026-03-01T00:15:00Z\n";
  r = run_cli({"fit", "--fit", "static", "--config", (m.dir / "static_file.yaml").string(), "--triax",
               m.f("triax.csv"), "--nav", m.f("nav.csv"), "--out", cal});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("windows.txt:2:"), std::string::npos) << r.err;
}
