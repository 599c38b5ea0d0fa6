// `auvgrav live` ← `auvgrav simulate --publish` over DDS (shared memory, this host), then `replay` and
// `process --record` on the recording, and the faults: a second triax publisher, a navigation outage,
// the publisher stopping and restarting mid-mission. Runs the real binary (two processes per case).
//
// Each case uses its own DDS domain id in 200..224 (the tests/dds suites use 100..199), reserved with a
// lock file, so parallel ctest runs and other people's runs never meet. Every case is bounded: live runs with
// --idle-exit-s and --max-duration-s, the publishers with --wait-for-subscriber-s.
#include "run_cli.hpp"
#include "../support/dds_domain.hpp"
#include "../support/files.hpp"
#include "../support/time_scale.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

using auvgrav::test::CliResult;
using auvgrav::test::run_cli;
namespace fs = std::filesystem;

namespace {

using auvgrav::test::slurp;

const std::string kScenario = std::string(AUVGRAV_SOURCE_DIR) + "/tests/data/scenarios/dds_short.yaml";

// A domain id in 200..224 reserved for this process and this offset (../support/dds_domain.hpp): the
// dds_cli tests run in parallel under ctest -j, and pid-based ids collided between them.
int domain(int offset) { return auvgrav::test::reserved_dds_domain(200, 224, offset); }

// A temporary folder, removed at the end of the test (../support/files.hpp).
struct TempDir : auvgrav::test::TempDir {
  explicit TempDir(const std::string& name) : auvgrav::test::TempDir("dds_cli", name) {}
};

// `auvgrav live` in a thread (run_cli blocks until the process exits).
struct LiveProcess {
  CliResult result;
  std::thread thread;
  LiveProcess(const std::string& out, int dom, std::vector<std::string> extra = {}) {
    std::vector<std::string> args = {"live",        "--out",          out,   "--domain-id",      std::to_string(dom),
                                     "--transport", "shm",            "--idle-exit-s", auvgrav::test::scaled_seconds_arg(3),
                                     "--max-duration-s", "150", "--json"};
    args.insert(args.end(), extra.begin(), extra.end());
    thread = std::thread([this, args] { result = run_cli(args); });
  }
  CliResult& wait() {
    if (thread.joinable()) thread.join();
    return result;
  }
  ~LiveProcess() { wait(); }
};

CliResult publish(int dom, std::vector<std::string> extra) {
  std::vector<std::string> args = {"simulate",    kScenario, "--publish", "--domain-id", std::to_string(dom),
                                   "--transport", "shm",     "--wait-for-subscriber-s", "30", "--json"};
  args.insert(args.end(), extra.begin(), extra.end());
  return run_cli(args);
}

// message_count of one topic in a recording's metadata.yaml.
std::uint64_t metadata_count(const std::string& folder, const std::string& topic) {
  const std::string y = slurp(fs::path(folder) / "metadata.yaml");
  const auto at = y.find("name: " + topic + "\n");
  if (at == std::string::npos) return 0;
  const auto mc = y.find("message_count: ", at);
  if (mc == std::string::npos) return 0;
  return std::stoull(y.substr(mc + 15));
}

// anomaly.csv rows: seconds since 00:00 of the mission day, and the flags column (the last).
struct Row {
  double t_s = 0;
  unsigned flags = 0;
};
std::vector<Row> track_rows(const std::string& csv) {
  std::istringstream in(slurp(csv));
  std::string line;
  std::getline(in, line);
  std::vector<Row> rows;
  while (std::getline(in, line)) {
    Row r;
    // 2026-03-01T00:08:59.000000000Z,...
    r.t_s = std::stod(line.substr(11, 2)) * 3600 + std::stod(line.substr(14, 2)) * 60 + std::stod(line.substr(17, 12));
    r.flags = static_cast<unsigned>(std::stoul(line.substr(line.rfind(',') + 1)));
    rows.push_back(r);
  }
  return rows;
}

std::size_t duplicated_times(const std::vector<Row>& rows) {
  std::set<double> seen;
  std::size_t dup = 0;
  for (const auto& r : rows) dup += seen.insert(r.t_s).second ? 0 : 1;
  return dup;
}

constexpr unsigned kFlagNavGap = 1u << 0, kFlagFilterEdge = 1u << 2;  // engine/track.hpp

}  // namespace

// (a) + (b): one live run shared by the two cases.
class LiveRun : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new TempDir("run");
    const int dom = domain(0);
    LiveProcess live((*dir_) / "live", dom);
    sim_ = publish(dom, {"--rate", "max", "--out", (*dir_) / "sim"});
    live_ = live.wait();
  }
  static void TearDownTestSuite() {
    delete dir_;
    dir_ = nullptr;
  }
  static TempDir* dir_;
  static CliResult sim_, live_;
};
TempDir* LiveRun::dir_ = nullptr;
CliResult LiveRun::sim_, LiveRun::live_;

TEST_F(LiveRun, EveryPublishedSampleIsReceivedAndRecordedAndReplayIsIdentical) {
  ASSERT_EQ(sim_.exit_code, 0) << sim_.err;
  ASSERT_EQ(live_.exit_code, 0) << live_.err;
  const auto s = sim_.json(), l = live_.json();
  const auto n_triax = s["triax_samples"].get<std::uint64_t>(), n_nav = s["nav_samples"].get<std::uint64_t>();
  EXPECT_EQ(s["publish_failed"].get<double>(), 0.0);
  EXPECT_EQ(s["published"].get<std::uint64_t>(), n_triax + n_nav);
  EXPECT_EQ(l["triax_received"].get<std::uint64_t>(), n_triax);
  EXPECT_EQ(l["nav_received"].get<std::uint64_t>(), n_nav);
  EXPECT_EQ(l["triax_lost"].get<double>(), 0.0);
  EXPECT_EQ(l["nav_lost"].get<double>(), 0.0);
  const std::string rec = (*dir_) / "live/recording";
  EXPECT_EQ(metadata_count(rec, "/auvgrav/triax"), n_triax);
  EXPECT_EQ(metadata_count(rec, "/auvgrav/nav"), n_nav);
  EXPECT_EQ(metadata_count(rec, "/auvgrav/gravity"), l["outputs"].get<std::uint64_t>());
  // Latency figures are present and plausible.
  // Every used epoch is counted, but those only the end of the stream completed (the nav look-ahead of
  // velocity_smoothing_s / 2 never came): 15 s of 1 Hz triax here.
  EXPECT_EQ(l["latency_count"].get<std::uint64_t>() + l["latency_epochs_at_stop"].get<std::uint64_t>(),
            l["triax_used"].get<std::uint64_t>());
  EXPECT_GE(l["latency_epochs_at_stop"].get<std::uint64_t>(), 10u);
  EXPECT_LE(l["latency_epochs_at_stop"].get<std::uint64_t>(), 20u);
  EXPECT_GT(l["latency_p50_s"].get<double>(), 0.0);
  EXPECT_GE(l["latency_p99_s"].get<double>(), l["latency_p50_s"].get<double>());
  EXPECT_GT(l["filter_delay_s"].get<double>(), 0.0);
  const auto summary = nlohmann::json::parse(slurp((*dir_) / "live/summary.json"));
  EXPECT_EQ(summary["live"]["latency_count"], l["latency_count"]);
  EXPECT_EQ(summary["live"]["triax_received"].get<std::uint64_t>(), n_triax);

  const auto rows = track_rows((*dir_) / "live/anomaly.csv");
  ASSERT_GT(rows.size(), 10u);
  EXPECT_EQ(duplicated_times(rows), 0u);
  const auto r = run_cli({"replay", "--record", rec, "--out", (*dir_) / "replay", "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.json()["inputs"].get<std::uint64_t>(), n_triax + n_nav);
  EXPECT_EQ(slurp((*dir_) / "replay/anomaly.csv"), slurp((*dir_) / "live/anomaly.csv"))
      << "replay differs from live";
  // The navigation's warnings reach the onboard path's summary as `process`'s do (they came from
  // `process` only): the sensor's IIR not modelled under the 1-Hz triax log lets the 10-Hz depth's second
  // differences in unsmoothed.
  const std::string no_iir = (*dir_) / "no_iir.yaml";
  std::ofstream(no_iir) << "iir_corner_hz: 0\n";
  const auto w = run_cli({"replay", "--record", rec, "--config", no_iir, "--out", (*dir_) / "replay_no_iir", "--json"});
  ASSERT_EQ(w.exit_code, 0) << w.err;  // a track whose sigma carries it: warned, not refused
  EXPECT_NE(w.err.find("auvgrav replay: warning: the pressure depth's noise"), std::string::npos) << w.err;
  EXPECT_NE(w.json()["warning"].get<std::string>().find("Check iir_corner_hz"), std::string::npos) << w.out;
  const auto no_iir_summary = nlohmann::json::parse(slurp((*dir_) / "replay_no_iir/summary.json"));
  ASSERT_EQ(no_iir_summary["warnings"].size(), 1u) << no_iir_summary["warnings"];
  EXPECT_NE(no_iir_summary["warnings"][0].get<std::string>().find("pressure depth's noise"), std::string::npos);
  // With the sensor's IIR modelled (the recording's own run), nothing to say.
  EXPECT_EQ(nlohmann::json::parse(slurp((*dir_) / "live/summary.json"))["warnings"].size(), 0u);
  EXPECT_EQ(l.count("warning"), 0u) << live_.out;
  // Both write anomaly.nc: replay in its one pass, live at its stop from the whole anomaly.csv. ncdump -h,
  // xarray and netCDF4 (Debian's python3) read every variable equal to the folder's anomaly.csv
  // (tests/tools/field_tools_test.py), so the two NetCDF files hold the same values.
  for (const char* d : {"live", "replay"}) {
    ASSERT_TRUE(fs::exists(fs::path((*dir_) / d) / "anomaly.nc")) << d;
    EXPECT_FALSE(fs::exists(fs::path((*dir_) / d) / "anomaly.nc.partial")) << d;
    std::string out;
    const std::string src = AUVGRAV_SOURCE_DIR;
    const std::string cmd = "/usr/bin/python3 '" + src + "/tests/tools/field_tools_test.py' - '" + src + "' '" +
                            std::string((*dir_) / "nc_check") + "' netcdf '" + std::string((*dir_) / d) + "' 2>&1";
    std::unique_ptr<FILE, int (*)(FILE*)> p(popen(cmd.c_str(), "r"), pclose);
    ASSERT_TRUE(p);
    char buf[4096];
    while (std::fgets(buf, sizeof buf, p.get()) != nullptr) out += buf;
    const int status = pclose(p.release());
    EXPECT_EQ(status, 0) << d << ": " << out;
    EXPECT_NE(out.find("netcdf: all checks passed"), std::string::npos) << d << ": " << out;
  }
}

TEST_F(LiveRun, ProcessRecordMatchesProcessOnTheSimulatorFiles) {
  ASSERT_EQ(live_.exit_code, 0) << live_.err;
  const std::string ties = (*dir_) / "sim/ties.csv";
  const auto a = run_cli({"process", "--record", (*dir_) / "live/recording", "--ties", ties, "--out",
                          (*dir_) / "proc_rec", "--json"});
  const auto b = run_cli({"process", "--triax", (*dir_) / "sim/triax.csv", "--nav", (*dir_) / "sim/nav.csv", "--ties",
                          ties, "--out", (*dir_) / "proc_csv", "--json"});
  ASSERT_EQ(a.exit_code, 0) << a.err;
  ASSERT_EQ(b.exit_code, 0) << b.err;
  const auto ja = a.json(), jb = b.json();
  for (const char* k : {"triax_in", "triax_used", "nav_in", "rejected", "outputs", "outputs_flagged"})
    EXPECT_EQ(ja[k], jb[k]) << k;
  EXPECT_EQ(ja["triax_in"].get<std::uint64_t>(), sim_.json()["triax_samples"].get<std::uint64_t>());
  // The recording holds the simulator's samples exactly (CDR doubles; the CSV round-trips them).
  EXPECT_EQ(slurp((*dir_) / "proc_rec/anomaly.csv"), slurp((*dir_) / "proc_csv/anomaly.csv"));
  // --record excludes --triax / --nav; without either, a usage error.
  EXPECT_NE(run_cli({"process", "--record", (*dir_) / "live/recording", "--triax", (*dir_) / "sim/triax.csv", "--out",
                     (*dir_) / "x"})
                .exit_code,
            0);
  EXPECT_NE(run_cli({"process", "--out", (*dir_) / "x"}).exit_code, 0);
}

// (c) A second triax publisher on the topic is detected and reported; nothing it sent is lost.
TEST(LiveFaults, SecondTriaxPublisherIsReported) {
  TempDir dir("second");
  const int dom = domain(1);
  LiveProcess live(dir / "live", dom);
  CliResult first, second;
  std::thread t1([&] { first = publish(dom, {"--rate", "x200"}); });
  std::this_thread::sleep_for(std::chrono::milliseconds(1500));
  second = publish(dom, {"--rate", "max", "--publish-until-s", "30"});
  t1.join();
  const auto& l = live.wait();
  ASSERT_EQ(first.exit_code, 0) << first.err;
  ASSERT_EQ(second.exit_code, 0) << second.err;
  ASSERT_EQ(l.exit_code, 0) << l.err;
  const auto j = l.json();
  EXPECT_GE(j["max_triax_publishers"].get<int>(), 2) << l.err;
  EXPECT_NE(l.err.find("triax publishers on one topic"), std::string::npos) << l.err;
  const auto summary = nlohmann::json::parse(slurp(fs::path(dir / "live") / "summary.json"));
  EXPECT_GE(summary["live"]["max_triax_publishers"].get<int>(), 2);
  // Everything both sent was received and recorded.
  const auto sent = first.json()["published"].get<std::uint64_t>() + second.json()["published"].get<std::uint64_t>();
  EXPECT_EQ(j["triax_received"].get<std::uint64_t>() + j["nav_received"].get<std::uint64_t>(), sent);
  const std::string rec = dir / "live/recording";
  EXPECT_EQ(metadata_count(rec, "/auvgrav/triax") + metadata_count(rec, "/auvgrav/nav"), sent);
  EXPECT_EQ(duplicated_times(track_rows(dir / "live/anomaly.csv")), 0u);
}

// (d) Navigation drops out on the wire for 60 s: no output is invented in the gap, the outputs after
// it are flagged, the triax samples without navigation are rejected (counted), and all is recorded.
TEST(LiveFaults, NavigationOutageIsFlaggedNotInvented) {
  TempDir dir("navgap");
  const int dom = domain(2);
  const double gap_from = 1100, gap_to = 1160;  // s after the first sample (00:00:00): on the line
  LiveProcess live(dir / "live", dom);
  const auto sim = publish(dom, {"--rate", "max", "--nav-outage-s", "1100,1160", "--out", dir / "sim"});
  const auto& l = live.wait();
  ASSERT_EQ(sim.exit_code, 0) << sim.err;
  ASSERT_EQ(l.exit_code, 0) << l.err;
  const auto s = sim.json(), j = l.json();
  const auto withheld = s["nav_withheld"].get<std::uint64_t>();
  EXPECT_NEAR(static_cast<double>(withheld), 600.0, 2.0);  // 60 s at 10 Hz
  // Counted, not silent (issue #11): the hole in the nav time stamps is the withheld samples, exactly.
  EXPECT_EQ(j["nav_lost"].get<std::uint64_t>(), withheld) << l.err;
  EXPECT_EQ(j["triax_lost"].get<std::uint64_t>(), 0u) << l.err;
  EXPECT_NE(l.err.find("nav sample(s) missing"), std::string::npos) << l.err;
  EXPECT_EQ(j["nav_received"].get<std::uint64_t>(), s["nav_samples"].get<std::uint64_t>() - withheld);
  EXPECT_EQ(j["triax_received"].get<std::uint64_t>(), s["triax_samples"].get<std::uint64_t>());
  EXPECT_EQ(metadata_count(dir / "live/recording", "/auvgrav/nav"), j["nav_received"].get<std::uint64_t>());
  const auto summary = nlohmann::json::parse(slurp(fs::path(dir / "live") / "summary.json"));
  EXPECT_GE(summary["samples"]["nav_gaps"].get<int>(), 1);
  EXPECT_NEAR(summary["samples"]["rejected"]["triax_no_navigation"].get<double>(), gap_to - gap_from, 3.0);
  const auto rows = track_rows(dir / "live/anomaly.csv");
  ASSERT_FALSE(rows.empty());
  const double delay = j["filter_delay_s"].get<double>();
  bool after = false;
  for (const auto& r : rows) {
    EXPECT_FALSE(r.t_s >= gap_from && r.t_s < gap_to) << "output at " << r.t_s << " s, inside the navigation gap";
    if (r.t_s >= gap_to && r.t_s < gap_to + 2 * delay) {
      after = true;
      EXPECT_TRUE(r.flags & (kFlagNavGap | kFlagFilterEdge)) << "unflagged output at " << r.t_s << " s after the gap";
    }
  }
  EXPECT_TRUE(after) << "no output after the gap";
  EXPECT_EQ(duplicated_times(rows), 0u);
}

// (e) The publisher stops at 600 s and a new one starts, re-sending from 500 s: live keeps running,
// receives and records both, rejects the re-sent samples, and writes no time stamp twice.
TEST(LiveFaults, PublisherStopsAndRestartsMidMission) {
  TempDir dir("restart");
  const int dom = domain(3);
  LiveProcess live(dir / "live", dom);
  const auto first = publish(dom, {"--rate", "max", "--publish-until-s", "600"});
  const auto second = publish(dom, {"--rate", "max", "--publish-from-s", "500", "--out", dir / "sim"});
  const auto& l = live.wait();
  ASSERT_EQ(first.exit_code, 0) << first.err;
  ASSERT_EQ(second.exit_code, 0) << second.err;
  ASSERT_EQ(l.exit_code, 0) << l.err;
  const auto j = l.json();
  const auto sent = first.json()["published"].get<std::uint64_t>() + second.json()["published"].get<std::uint64_t>();
  EXPECT_EQ(j["triax_received"].get<std::uint64_t>() + j["nav_received"].get<std::uint64_t>(), sent);
  const std::string rec = dir / "live/recording";
  EXPECT_EQ(metadata_count(rec, "/auvgrav/triax") + metadata_count(rec, "/auvgrav/nav"), sent);
  // Two publisher sessions seen by one live process.
  std::size_t appeared = 0;
  for (auto at = l.err.find("triax publisher appeared"); at != std::string::npos;
       at = l.err.find("triax publisher appeared", at + 1))
    ++appeared;
  EXPECT_EQ(appeared, 2u) << l.err;
  // The 100 s re-sent (about 100 triax, 1000 nav samples) are rejected, not used twice.
  const auto summary = nlohmann::json::parse(slurp(fs::path(dir / "live") / "summary.json"));
  const auto& rej = summary["samples"]["rejected"];
  EXPECT_NEAR(rej["triax_time_backwards"].get<double>() + rej["triax_duplicate"].get<double>(), 100.0, 2.0);
  const auto n_triax = second.json()["triax_samples"].get<std::int64_t>();
  EXPECT_EQ(j["triax_received"].get<std::int64_t>(), n_triax + 100);
  EXPECT_LE(j["triax_used"].get<std::int64_t>(), n_triax);
  EXPECT_GE(j["triax_used"].get<std::int64_t>(), n_triax - 3);
  const auto rows = track_rows(dir / "live/anomaly.csv");
  ASSERT_GT(rows.size(), 10u);
  EXPECT_EQ(duplicated_times(rows), 0u);
  for (std::size_t i = 1; i < rows.size(); ++i) EXPECT_GT(rows[i].t_s, rows[i - 1].t_s) << "row " << i;
  // And the recording replays to the same track.
  const auto r = run_cli({"replay", "--record", rec, "--out", dir / "replay"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(slurp(fs::path(dir / "replay") / "anomaly.csv"), slurp(fs::path(dir / "live") / "anomaly.csv"));
}
