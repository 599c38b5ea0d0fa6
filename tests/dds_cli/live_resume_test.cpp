// Issue #5, "the engine restarts mid-mission": `auvgrav live` is stopped mid-mission while
// `auvgrav simulate --publish` goes on — killed with SIGKILL (a real crash: no destructor, no checkpoint
// on the way out, an open recording transaction, buffered track lines) or stopped with SIGINT (a clean
// stop, which writes the filter tail) — and restarted with --resume after an outage. Then:
//   * the recording holds every published sample exactly once: per-topic counts equal the simulator's,
//     triax seq runs 0, 1, 2, … without a gap or repeat, nav times step by the nav interval;
//   * the track of the two runs equals `replay --record` of the final recording byte for byte (all three
//     files), and its epochs are strictly increasing at the output interval (flagged epochs aside);
//   * the resumed run reports nothing unrecovered (the publishers keep 5000 samples here, simulate
//     --backlog-samples) — and with a 300-sample history, it counts the nav hole exactly and warns;
//   * resuming is refused (exit != 0, message naming the problem) with another configuration, without
//     --resume on a folder holding a checkpoint, without a checkpoint, with a checkpoint missing a key,
//     and without the recording.
// Pace under the sanitizers: the mission is published at x50 / AUVGRAV_TEST_TIME_SCALE and every wait and
// the outage are that many times longer (../support/time_scale.hpp), so the outage holds the same number
// of samples in every build. At x50 under ASan + UBSan on a loaded machine, the instrumented live's restart
// (start-up, DDS discovery, the replay of ~5000 recorded inputs through the engine) took longer than the
// ~7 s of publishing that 5000 kept samples cover at 550 samples/s, so the covered cases lost nav samples
// (counted; reproduced in Release by holding the restarted live with SIGSTOP for 10 s: 60 nav counted lost).
// Real processes over shared memory on this host; every wait is bounded and the temp folder removed.
#include "auvgrav/io/recording/recording.hpp"
#include "run_cli.hpp"
#include "auvgrav/io/formats/track_readers.hpp"
#include "checkpoint_inputs.hpp"
#include "spawned.hpp"
#include "../support/dds_domain.hpp"
#include "../support/files.hpp"
#include "../support/time_scale.hpp"

#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

using auvgrav::test::CliResult;
using auvgrav::test::run_cli;
namespace fs = std::filesystem;
using namespace std::chrono_literals;

namespace {

using auvgrav::test::slurp;

const std::string kScenario = std::string(AUVGRAV_SOURCE_DIR) + "/tests/data/scenarios/dds_short.yaml";
const std::string kOtherConfig = std::string(AUVGRAV_SOURCE_DIR) + "/scenarios/demo_live_processing.yaml";

// A domain id in 200..224 reserved for this process and this offset (../support/dds_domain.hpp): the
// dds_cli tests run in parallel under ctest -j, and pid-based ids collided between them.
int domain(int offset) { return auvgrav::test::reserved_dds_domain(200, 224, offset); }

// A temporary folder, removed at the end of the test (../support/files.hpp).
struct TempDir : auvgrav::test::TempDir {
  explicit TempDir(const std::string& name) : auvgrav::test::TempDir("resume", name) {}
};

using auvgrav::test::Spawned;  // spawned.hpp

using auvgrav::test::scaled_seconds_arg;
using auvgrav::test::time_scale;
// A wall-clock wait of `s` seconds in this build (time_scale()).
std::chrono::seconds scaled(std::chrono::seconds s) {
  return std::chrono::seconds(static_cast<std::int64_t>(std::ceil(static_cast<double>(s.count()) * time_scale())));
}

std::vector<std::string> live_args(const std::string& out, int dom, std::vector<std::string> extra = {}) {
  std::vector<std::string> a = {"live",  "--out",          out,   "--domain-id",      std::to_string(dom),
                                "--transport", "shm",      "--idle-exit-s", scaled_seconds_arg(3), "--max-duration-s",
                                scaled_seconds_arg(150), "--checkpoint-s", "0.5", "--json"};
  a.insert(a.end(), extra.begin(), extra.end());
  return a;
}

using auvgrav::test::checkpoint_inputs;

struct Row {
  std::int64_t t_ms = 0;
  unsigned flags = 0;
};
std::vector<Row> track_rows(const std::string& csv) {
  std::istringstream in(slurp(csv));
  std::string line;
  std::getline(in, line);
  std::vector<Row> rows;
  while (std::getline(in, line)) {
    Row r;  // 2026-03-01T00:08:59.000000000Z,...
    r.t_ms = (std::stoll(line.substr(11, 2)) * 3600 + std::stoll(line.substr(14, 2)) * 60 + std::stoll(line.substr(17, 2))) * 1000 +
             std::stoll(line.substr(20, 3));
    r.flags = static_cast<unsigned>(std::stoul(line.substr(line.rfind(',') + 1)));
    rows.push_back(r);
  }
  return rows;
}

constexpr unsigned kFlagNavGap = 1u << 0, kFlagFilterEdge = 1u << 2;  // engine/track.hpp

// backlog: the publishers' kept history (simulate --backlog-samples). 5000 covers the outage; 300 does
// not cover the ~1000 nav samples published meanwhile (x50: 500 nav/s), and the hole must be counted.
void restart_mid_mission(int sig, const std::string& tag, int dom, int backlog = 5000) {
  const bool covered = backlog >= 5000;
  TempDir dir(tag);
  const std::string out = dir / "live";
  Spawned live1(live_args(out, dom), dir / "live1.out", dir / "live1.err");
  Spawned sim({"simulate", kScenario, "--publish", "--domain-id", std::to_string(dom), "--transport", "shm", "--rate",
               "x" + std::to_string(50.0 / time_scale()), "--backlog-samples", std::to_string(backlog),
               "--wait-for-subscriber-s", scaled_seconds_arg(30), "--json", "--out", dir / "sim"},
              dir / "sim.out", dir / "sim.err");
  // Stop live part way: once about a quarter of the mission's 19 011 samples is recorded.
  const auto until = std::chrono::steady_clock::now() + scaled(60s);
  while (checkpoint_inputs(out) < 5000 && std::chrono::steady_clock::now() < until) std::this_thread::sleep_for(50ms);
  ASSERT_GE(checkpoint_inputs(out), 5000u) << "live did not record in time: " << slurp(dir / "live1.err");
  live1.signal(sig);
  const CliResult r1 = live1.wait(scaled(30s));
  EXPECT_EQ(r1.exit_code, sig == SIGKILL ? 128 + SIGKILL : 0) << r1.err;
  std::this_thread::sleep_for(scaled(2s));  // the outage: the publisher goes on meanwhile
  // Uncovered, the hole is ~700–1100 nav samples (4–6 % of the stream, depending on how long the restart
  // took): a 2 % --max-lost-fraction makes the exit code independent of that timing.
  Spawned live2(live_args(out, dom, covered ? std::vector<std::string>{"--resume"}
                                            : std::vector<std::string>{"--resume", "--max-lost-fraction", "0.02"}),
                dir / "live2.out", dir / "live2.err");
  const CliResult s = sim.wait(scaled(200s));
  const CliResult r2 = live2.wait(scaled(200s));
  ASSERT_EQ(s.exit_code, 0) << s.err;
  // Not covered: ~700–1100 of 17 282 nav samples never arrive, more than --max-lost-fraction 0.02: the
  // run says so and exits 1 (its files are complete, the gap flagged).
  ASSERT_EQ(r2.exit_code, covered ? 0 : 1) << r2.err;
  if (!covered) {
    EXPECT_NE(r2.err.find("ERROR: "), std::string::npos) << r2.err;
  }
  const auto sj = s.json(), lj = r2.json();
  const auto n_triax = sj["triax_samples"].get<std::uint64_t>(), n_nav = sj["nav_samples"].get<std::uint64_t>();
  EXPECT_EQ(sj["publish_failed"].get<double>(), 0.0);
  EXPECT_EQ(sj["published"].get<std::uint64_t>(), n_triax + n_nav);
  EXPECT_EQ(lj["resumed"].get<double>(), 1.0);
  EXPECT_GT(lj["replayed_inputs"].get<double>(), 4000.0);
  const auto nav_unrecovered = lj["nav_unrecovered_estimate"].get<std::uint64_t>();
  // ~150 triax in the outage: 300 kept cover it unless the restart takes over 6 s (a loaded machine);
  // then the hole is counted exactly, like the nav one.
  const auto triax_unrecovered = lj["triax_unrecovered"].get<std::uint64_t>();
  if (covered) {
    EXPECT_EQ(triax_unrecovered, 0u) << r2.err;
  }
  if (covered) {
    EXPECT_EQ(nav_unrecovered, 0u) << r2.err;
  } else {
    EXPECT_GT(nav_unrecovered, 100u) << r2.err;
    EXPECT_NE(r2.err.find("WARNING: the outage was not fully covered"), std::string::npos) << r2.err;
  }
  // Issue #11 finding 9: Fast DDS's SAMPLE_LOST (triax_dds_sample_lost / nav_dds_sample_lost) may be
  // hundreds after a restart: the oldest samples of the writer's kept history, evicted before the
  // catching-up reader got them — samples the recording already holds. triax_lost / nav_lost count what
  // the recording misses (by seq, by the nav interval), so they are the unrecovered hole and nothing more.
  EXPECT_EQ(lj["triax_lost"].get<std::uint64_t>(), triax_unrecovered) << r2.err;
  EXPECT_EQ(lj["nav_lost"].get<std::uint64_t>(), nav_unrecovered) << r2.err;
  if (covered) {
    EXPECT_EQ(r2.err.find("samples LOST"), std::string::npos) << r2.err;
  }
  ::testing::Test::RecordProperty("resumed_triax_dds_lost", std::to_string(lj["triax_dds_sample_lost"].get<double>()));
  ::testing::Test::RecordProperty("resumed_nav_dds_lost", std::to_string(lj["nav_dds_sample_lost"].get<double>()));

  // The recording: every published sample exactly once, in order per topic.
  const std::string rec = out + "/recording";
  {
    auvgrav::io::RecordingReader reader(rec, auvgrav::io::RecordingReader::Order::kRecorded);
    const auto st = reader.stats();
    EXPECT_EQ(st.triax + triax_unrecovered, n_triax) << "triax: recorded + counted as unrecovered != published";
    EXPECT_EQ(st.nav + nav_unrecovered, n_nav) << "nav: recorded + counted as unrecovered != published";
    auvgrav::io::RecordedMessage m;
    std::uint32_t next_seq = 0;
    std::uint64_t seq_breaks = 0, nav_breaks = 0;
    std::int64_t last_nav = 0, nav_dt = 0;
    while (reader.next(m)) {
      if (const auto* t = std::get_if<auvgrav::TriaxSample>(&m.sample)) {
        seq_breaks += t->seq == next_seq ? 0 : 1;
        next_seq = t->seq + 1;
      } else if (const auto* n = std::get_if<auvgrav::NavSample>(&m.sample)) {
        if (last_nav != 0) {
          if (nav_dt == 0) nav_dt = n->t_ns - last_nav;
          nav_breaks += n->t_ns - last_nav == nav_dt ? 0 : 1;
        }
        last_nav = n->t_ns;
      }
    }
    EXPECT_EQ(seq_breaks, triax_unrecovered > 0 ? 1u : 0u) << "triax seq not 0, 1, 2, … in the recording (but for one counted hole)";
    EXPECT_EQ(next_seq, n_triax);
    EXPECT_EQ(nav_dt, 100'000'000) << "nav at 10 Hz";
    EXPECT_EQ(nav_breaks, covered ? 0u : 1u) << "nav times not evenly spaced in the recording (but for one counted hole)";
  }
  ASSERT_TRUE(fs::exists(rec + "/metadata.yaml"));

  // The track: the oracle is one uninterrupted replay of the final recording.
  const auto rp = run_cli({"replay", "--record", rec, "--out", dir / "replay", "--json"});
  ASSERT_EQ(rp.exit_code, 0) << rp.err;
  EXPECT_EQ(rp.json()["inputs"].get<std::uint64_t>(), n_triax + n_nav - nav_unrecovered - triax_unrecovered);
  for (const char* f : {"anomaly.csv", "anomaly.geojson", "anomaly.m77t"}) {
    EXPECT_EQ(slurp(fs::path(out) / f), slurp(fs::path(dir / "replay") / f)) << f << ": live (two runs) != replay";
  }
  EXPECT_EQ(lj["outputs"].get<std::uint64_t>(), rp.json()["outputs"].get<std::uint64_t>());
  // anomaly.nc: live makes it at its (last) stop from the whole, continued CSV; it equals replay's, made in
  // one pass from the track points, variable for variable.
  {
    const std::vector<std::string> vars = {"lat", "lon", "depth", "anomaly_mgal", "sigma_mgal", "g_obs_mgal", "flags", "line_id"};
    const auto a = auvgrav::io::read_netcdf_track_columns((fs::path(out) / "anomaly.nc").string(), vars);
    const auto b = auvgrav::io::read_netcdf_track_columns((fs::path(dir / "replay") / "anomaly.nc").string(), vars);
    EXPECT_EQ(a.t_ns, b.t_ns);
    EXPECT_GT(a.t_ns.size(), 50u);
    for (std::size_t k = 0; k < vars.size(); ++k) {
      ASSERT_EQ(a.values[k].size(), b.values[k].size()) << vars[k];
      for (std::size_t i = 0; i < a.values[k].size(); ++i) {
        const double x = a.values[k][i], y = b.values[k][i];
        if (!(x == y || (std::isnan(x) && std::isnan(y)))) {
          ADD_FAILURE() << vars[k] << " obs " << i << ": live " << x << ", replay " << y;
          break;
        }
      }
    }
  }
  const auto rows = track_rows(out + "/anomaly.csv");
  ASSERT_GT(rows.size(), 50u);
  std::map<std::int64_t, int> steps;
  for (std::size_t i = 1; i < rows.size(); ++i) ++steps[rows[i].t_ms - rows[i - 1].t_ms];
  const std::int64_t interval = std::max_element(steps.begin(), steps.end(), [](auto& a, auto& b) {
                                  return a.second < b.second;
                                })->first;
  EXPECT_GT(interval, 0);
  for (std::size_t i = 1; i < rows.size(); ++i) {
    EXPECT_GT(rows[i].t_ms, rows[i - 1].t_ms) << "row " << i << ": time not increasing (duplicate?)";
    const bool flagged = ((rows[i].flags | rows[i - 1].flags) & (kFlagNavGap | kFlagFilterEdge)) != 0;
    if (!flagged) {
      EXPECT_EQ(rows[i].t_ms - rows[i - 1].t_ms, interval) << "row " << i << ": a gap or a duplicate";
    }
  }
  const auto summary = nlohmann::json::parse(slurp(fs::path(out) / "summary.json"));
  const auto& res = summary["live"]["resume"];
  ASSERT_TRUE(res.is_object());
  EXPECT_EQ(res["triax_unrecovered"].get<std::uint64_t>(), triax_unrecovered);
  // The publisher's source status (rt/auvgrav/source_status), recorded before the restart and received
  // after it, is one source (the same participant): its end-of-stream mark says it wrote every triax, and
  // nothing after the last one received is missing.
  const auto& sources = summary["live"]["sources"];
  ASSERT_EQ(sources.size(), 1u) << sources.dump();
  EXPECT_TRUE(sources[0]["end_of_stream"].get<bool>()) << sources.dump();
  EXPECT_EQ(sources[0]["triax_written"].get<std::uint64_t>(), sj["triax_published"].get<std::uint64_t>());
  EXPECT_EQ(sources[0]["triax_tail_missing"].get<std::uint64_t>(), 0u);
  EXPECT_EQ(sources[0]["nav_tail_missing"].get<std::uint64_t>(), 0u);
  if (sig == SIGINT) {
    // What the clean stop wrote after its checkpoint (the GeoJSON LineString feature and brackets, and any
    // output pipeline.finish() gave) is cut and written again.
    EXPECT_GT(res["track_bytes_cut"].get<std::uint64_t>(), 0u) << "the clean stop's closing tail was not cut";
  }

  // Refusals, before anything is touched.
  const std::string before = slurp(fs::path(out) / "anomaly.csv");
  auto bad = run_cli(live_args(out, dom, {"--resume", "--config", kOtherConfig}));
  EXPECT_NE(bad.exit_code, 0);
  EXPECT_NE(bad.err.find("fingerprint"), std::string::npos) << bad.err;
  bad = run_cli(live_args(out, dom));
  EXPECT_NE(bad.exit_code, 0);
  EXPECT_NE(bad.err.find("--resume"), std::string::npos) << bad.err;
  bad = run_cli(live_args(dir / "elsewhere", dom, {"--resume"}));
  EXPECT_NE(bad.exit_code, 0);
  EXPECT_NE(bad.err.find("no checkpoint"), std::string::npos) << bad.err;
  const std::string ckpt = slurp(fs::path(out) / "checkpoint.json");
  std::ofstream(fs::path(out) / "checkpoint.json") << "{\"format\": \"auvgrav-live-checkpoint\", \"version\": 2}\n";
  bad = run_cli(live_args(out, dom, {"--resume"}));
  EXPECT_NE(bad.exit_code, 0);
  EXPECT_NE(bad.err.find("no key 'recording'"), std::string::npos) << bad.err;
  std::ofstream(fs::path(out) / "checkpoint.json") << ckpt;
  fs::rename(rec, out + "/recording.moved");
  bad = run_cli(live_args(out, dom, {"--resume"}));
  EXPECT_NE(bad.exit_code, 0);
  EXPECT_NE(bad.err.find("cannot resume"), std::string::npos) << bad.err;
  fs::rename(out + "/recording.moved", rec);
  EXPECT_EQ(slurp(fs::path(out) / "anomaly.csv"), before);
}

}  // namespace

TEST(LiveResume, KilledMidMissionResumesWithoutGapOrDuplicate) { restart_mid_mission(SIGKILL, "kill", domain(0)); }

TEST(LiveResume, StoppedCleanlyMidMissionResumesWithoutGapOrDuplicate) {
  restart_mid_mission(SIGINT, "int", domain(2));
}

// An outage longer than the publishers' kept history: the samples that could not be recovered are
// counted (recorded + counted = published) and warned about, never silently missing.
TEST(LiveResume, AnOutageLongerThanThePublishersHistoryIsCountedNotSilent) {
  restart_mid_mission(SIGINT, "short_backlog", domain(4), 300);
}
