// `auvgrav process` killed (SIGKILL) at several moments of a 3.5-hour simulated mission: every file under
// a final name is then complete (parseable, every record whole) or absent, no pass-1 navigation cache is
// left in the folder, and a later run into the same folder gives the uninterrupted run's outputs byte for
// byte (a stale ".partial" file is overwritten, never trusted). `simulate` killed mid-run likewise.
#include "../support/files.hpp"
#include "run_cli.hpp"

#include <fcntl.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

using auvgrav::test::run_cli;
using auvgrav::test::slurp;
using auvgrav::test::TempDir;
namespace fs = std::filesystem;

namespace {

const std::string kScenario = std::string(AUVGRAV_SOURCE_DIR) + "/scenarios/demo_live.yaml";
const char* kConfig =
    "mount_pitch_deg: 0.3\nmount_roll_deg: -0.2\nmount_yaw_deg: 0.5\nlever_arm_m: [0.0, 0.5, -0.2]\n"
    "calibration: {fit: ties, drift_rate: false, thermal: false}\n";

std::vector<std::string> split_lines(const std::string& text, bool& last_complete) {
  std::vector<std::string> out;
  std::size_t a = 0;
  while (a < text.size()) {
    const std::size_t b = text.find('\n', a);
    if (b == std::string::npos) {
      out.push_back(text.substr(a));
      last_complete = false;
      return out;
    }
    out.push_back(text.substr(a, b - a));
    a = b + 1;
  }
  last_complete = true;
  return out;
}

std::size_t count_char(const std::string& s, char c) {
  std::size_t n = 0;
  for (char x : s) n += x == c ? 1 : 0;
  return n;
}

/// Empty when every file under a final name in dir is complete; else what is wrong.
std::string incomplete_files(const fs::path& dir) {
  std::string bad;
  for (const auto& e : fs::directory_iterator(dir)) {
    const std::string name = e.path().filename().string();
    if (name.rfind(".nav_pass1", 0) == 0) bad += name + ": the pass-1 cache was left behind; ";
  }
  std::int64_t points = -1;
  if (fs::exists(dir / "summary.json")) {
    try {
      points = nlohmann::json::parse(slurp(dir / "summary.json"))["outputs"]["points"].get<std::int64_t>();
    } catch (const std::exception& ex) {
      bad += std::string("summary.json: ") + ex.what() + "; ";
    }
  }
  for (const char* table : {"anomaly.csv", "anomaly.m77t"}) {
    if (!fs::exists(dir / table)) continue;
    bool complete = false;
    const auto lines = split_lines(slurp(dir / table), complete);
    const char sep = std::string(table) == "anomaly.csv" ? ',' : '\t';
    if (lines.empty() || !complete) {
      bad += std::string(table) + ": empty or cut inside a line; ";
      continue;
    }
    // anomaly.csv: a header line, then the points; anomaly.m77t: the header field ids and the header
    // record (the same count), then the points (26 fields).
    const bool m77t = std::string(table) == "anomaly.m77t";
    const std::size_t head = m77t ? 2 : 1;
    const std::size_t fields = m77t ? 25 : count_char(lines[0], sep);
    if (m77t && lines.size() >= 2 && count_char(lines[1], sep) != count_char(lines[0], sep))
      bad += "anomaly.m77t: header record torn; ";
    for (std::size_t i = head; i < lines.size(); ++i)
      if (count_char(lines[i], sep) != fields) bad += std::string(table) + ": line " + std::to_string(i + 1) + " torn; ";
    // A complete track has at least one point (the run fails otherwise).
    if (lines.size() < head + 1) bad += std::string(table) + ": header only; ";
    if (points >= 0 && static_cast<std::int64_t>(lines.size() - head) != points)
      bad += std::string(table) + ": " + std::to_string(lines.size() - head) + " points, summary.json says " +
             std::to_string(points) + "; ";
  }
  for (const char* js : {"anomaly.geojson", "anomaly_track.geojson", "calibration.json"}) {
    if (!fs::exists(dir / js)) continue;
    try {
      const auto j = nlohmann::json::parse(slurp(dir / js));
      if (std::string(js) == "anomaly.geojson" && points >= 0 &&
          static_cast<std::int64_t>(j["features"].size()) != points)
        bad += "anomaly.geojson: feature count does not match summary.json; ";
      if (std::string(js) == "anomaly_track.geojson" && points >= 0 &&
          j["features"].at(0)["properties"]["points"].get<std::int64_t>() != points)
        bad += "anomaly_track.geojson: points do not match summary.json; ";
    } catch (const std::exception& ex) {
      bad += std::string(js) + ": " + ex.what() + "; ";
    }
  }
  if (fs::exists(dir / "summary.txt")) {
    bool complete = false;
    const auto lines = split_lines(slurp(dir / "summary.txt"), complete);
    if (!complete || lines.empty() || lines.back().rfind("  time ", 0) != 0) bad += "summary.txt: cut; ";
  }
  // The calibration only with its track.
  if (fs::exists(dir / "calibration.json") && !fs::exists(dir / "anomaly.m77t"))
    bad += "calibration.json without the track; ";
  return bad;
}

pid_t spawn(const std::vector<std::string>& args) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    std::vector<char*> argv;
    static std::string bin = AUVGRAV_BIN;
    argv.push_back(bin.data());
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    const int devnull = ::open("/dev/null", O_WRONLY);
    ::dup2(devnull, 1);
    ::dup2(devnull, 2);
    ::execv(bin.c_str(), argv.data());
    ::_exit(127);
  }
  return pid;
}

}  // namespace

TEST(CliProcessKill, KilledRunsLeaveOnlyCompleteFilesUnderFinalNames) {
  TempDir tmp("process_kill", "mission");
  auto r = run_cli({"simulate", kScenario, "--out", tmp / "sim"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::ofstream(tmp / "cfg.yaml") << kConfig;
  const auto args = [&](const std::string& out) {
    return std::vector<std::string>{"process",  "--triax", tmp / "sim/triax.csv", "--nav", tmp / "sim/nav.csv",
                                    "--ties",   tmp / "sim/ties.csv", "--config", tmp / "cfg.yaml", "--out", out};
  };
  // The uninterrupted run: the reference, and how long a run takes.
  const auto t0 = std::chrono::steady_clock::now();
  r = run_cli(args(tmp / "ref"));
  const double run_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  ASSERT_EQ(r.exit_code, 0) << r.err;
  ASSERT_EQ(incomplete_files(tmp.path / "ref"), "");

  // Kill moments: fractions of the uninterrupted run's time (pass 1, pass 2, the end), and the moments
  // a given file appears (pass 2 has started, the staged outputs are being renamed).
  struct Moment {
    double fraction;       // of run_s, when waiting for nothing
    const char* wait_for;  // else: kill as soon as this file exists
  };
  const std::vector<Moment> moments = {{0.05, nullptr}, {0.3, nullptr}, {0.6, nullptr}, {0.85, nullptr},
                                       {0, "anomaly.csv.partial"}, {0, "summary.json.partial"}, {0, "anomaly.csv"}};
  int killed_running = 0;
  for (std::size_t k = 0; k < moments.size(); ++k) {
    const fs::path out = tmp.path / ("kill" + std::to_string(k));
    const pid_t pid = spawn(args(out.string()));
    ASSERT_GT(pid, 0);
    const auto start = std::chrono::steady_clock::now();
    if (moments[k].wait_for) {
      while (!fs::exists(out / moments[k].wait_for) &&
             std::chrono::steady_clock::now() - start < std::chrono::seconds(60)) {
        int st = 0;
        if (::waitpid(pid, &st, WNOHANG) == pid) break;  // finished before: nothing to kill
        std::this_thread::sleep_for(std::chrono::microseconds(200));
      }
    } else {
      std::this_thread::sleep_for(std::chrono::duration<double>(moments[k].fraction * run_s));
    }
    ::kill(pid, SIGKILL);
    int status = 0;
    ::waitpid(pid, &status, 0);
    if (WIFSIGNALED(status)) ++killed_running;
    if (fs::exists(out)) {
      EXPECT_EQ(incomplete_files(out), "") << "killed at moment " << k;
    }
    // A later run into the same folder: the uninterrupted run's outputs, byte for byte.
    if (k % 2 == 0) {
      r = run_cli(args(out.string()));
      ASSERT_EQ(r.exit_code, 0) << r.err;
      for (const char* f : {"anomaly.csv", "anomaly.geojson", "anomaly_track.geojson", "anomaly.m77t", "calibration.json"})
        EXPECT_EQ(slurp(out / f), slurp(tmp.path / "ref" / f)) << f << " after the kill at moment " << k;
      for (const auto& e : fs::directory_iterator(out))
        EXPECT_NE(e.path().extension(), ".partial") << e.path() << " left after a complete run";
    }
  }
  // The test means something only if most kills hit a running process.
  EXPECT_GE(killed_running, 4) << "of " << moments.size() << " (run time " << run_s << " s)";
}

// `auvgrav simulate` killed mid-run leaves no CSV under its final name (each is staged and renamed at the end).
TEST(CliSimulateKill, AKilledSimulationLeavesNoCutCsv) {
  TempDir tmp("simulate_kill", "mission");
  const auto t0 = std::chrono::steady_clock::now();
  auto r = run_cli({"simulate", kScenario, "--out", tmp / "ref"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const double run_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  for (const char* f : {"triax.csv", "nav.csv", "ties.csv", "truth.csv", "scenario.resolved.yaml"})
    EXPECT_TRUE(fs::exists(tmp.path / "ref" / f)) << f;
  int killed_running = 0;
  for (double fraction : {0.2, 0.5, 0.8}) {
    const fs::path out = tmp.path / ("kill" + std::to_string(static_cast<int>(fraction * 10)));
    const pid_t pid = spawn({"simulate", kScenario, "--out", out.string()});
    ASSERT_GT(pid, 0);
    std::this_thread::sleep_for(std::chrono::duration<double>(fraction * run_s));
    ::kill(pid, SIGKILL);
    int status = 0;
    ::waitpid(pid, &status, 0);
    if (!WIFSIGNALED(status)) continue;
    ++killed_running;
    // Killed: every file under a final name is the whole file (as the uninterrupted run's), or absent.
    for (const char* f : {"triax.csv", "nav.csv", "ties.csv", "truth.csv", "scenario.resolved.yaml"})
      if (fs::exists(out / f)) {
        EXPECT_EQ(slurp(out / f), slurp(tmp.path / "ref" / f)) << f << " at " << fraction;
      }
  }
  EXPECT_GE(killed_running, 2) << "(run time " << run_s << " s)";
}
