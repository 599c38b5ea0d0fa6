// Issue #11, item 2: every missing sample is counted or recovered. `auvgrav live` ← `auvgrav simulate
// --publish` over UDP, with the link broken while they run:
//   * with Fast DDS's own fault-injecting transport (test_UDPv4TransportDescriptor, through the test-only
//     AUVGRAV_TEST_DDS_FAULTS, io/dds/src/dds_test_faults.hpp): a random drop of 10 % of every message; a
//     two-way partition shorter than the lease; partitions longer than the lease whose lost stretch the
//     writers' transient-local history covers (recovered, the re-sent samples de-duplicated) or does not
//     (the holes counted, live exits 1 above --max-lost-fraction);
//   * between two network namespaces joined by a veth pair, the link set down for longer than the lease.
// In every case the loss live counts equals the real loss exactly: the set of samples published (seq
// 0..n-1 for triax; the first n nav time stamps of the simulator's nav.csv) minus the set in the
// recording, and the recording holds each sample once. The publisher reports what it wrote while no
// reader was matched. Each case runs ~10 s (10 s of stream at x100).
// The tail (issue #11: the samples after the last one received, from a publisher that left): a partition
// longer than the lease that lasts past the publisher's end of stream (the publisher holds its
// end-of-stream mark, rt/auvgrav/source_status, until a subscriber acknowledges it, --end-wait-s), and a
// publisher killed (SIGKILL) mid-stream, which leaves without an end mark: live warns.
// Under the sanitizers the pace is x100 / AUVGRAV_TEST_TIME_SCALE and the waits and the partitions longer
// than the lease are that many times longer (../support/time_scale.hpp), so each partition holds the same
// samples in every build; the one shorter than the lease (1 s against 4 s) is not scaled. (Under ASan at
// x100 on a loaded machine, the covered case once received nothing after the rediscovery before the
// publisher ended: 8 792 nav never arrived and, being the tail, were not counted; passed alone.)
#include "auvgrav/io/recording/recording.hpp"
#include "auvgrav/models/time.hpp"
#include "run_cli.hpp"
#include "checkpoint_inputs.hpp"
#include "spawned.hpp"
#include "../support/dds_domain.hpp"
#include "../support/files.hpp"
#include "../support/time_scale.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

using auvgrav::test::CliResult;
using auvgrav::test::Spawned;
using auvgrav::test::slurp;
namespace fs = std::filesystem;
using namespace std::chrono_literals;

namespace {

const std::string kScenario = std::string(AUVGRAV_SOURCE_DIR) + "/tests/data/scenarios/dds_short.yaml";
constexpr const char* kPublishUntilS = "1000";  // 1000 triax (1 Hz) + 10000 nav (10 Hz): 10 s at x100
// (6 s of stream after the 2.5-s partitions: under load the rediscovery once took longer than the 1.5 s
// that 5 s left, and the samples after the partition, never received, could not be counted)

int domain(int offset) { return auvgrav::test::reserved_dds_domain(200, 224, offset); }

struct TempDir : auvgrav::test::TempDir {
  explicit TempDir(const std::string& name) : auvgrav::test::TempDir("loss", name) {}
};

using Env = std::vector<std::pair<std::string, std::string>>;

using auvgrav::test::checkpoint_inputs;

// The folder of the case run_case is running (for a fault that watches the processes' output).
std::string current_case_dir;

// Waits until `file` contains `what` (bounded); true if it did.
bool wait_for_text(const std::string& file, const std::string& what, std::chrono::seconds timeout) {
  const auto until = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < until) {
    if (slurp(file).find(what) != std::string::npos) return true;
    std::this_thread::sleep_for(50ms);
  }
  return false;
}

struct Outcome {
  CliResult live, sim;
  nlohmann::json lj, sj, summary;  // summary: live's summary.json
  std::uint64_t real_triax_lost = 0, real_nav_lost = 0;
  std::uint64_t recorded_triax = 0, recorded_nav = 0;
  std::uint64_t recorded_twice = 0;
};

// The first `n` nav time stamps of the simulator's nav.csv (the ones published: no window start, no outage).
std::vector<std::int64_t> published_nav_times(const std::string& csv, std::uint64_t n) {
  std::ifstream in(csv);
  std::string line;
  std::getline(in, line);  // header
  std::vector<std::int64_t> t;
  while (t.size() < n && std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    t.push_back(auvgrav::models::parse_iso8601_utc_ns(line.substr(0, line.find(','))));
  }
  return t;
}

// Compares what was published with what was recorded.
void measure_real_loss(const std::string& sim_out, const std::string& rec, Outcome& r) {
  const auto n_triax = r.sj["triax_published"].get<std::uint64_t>();
  const auto n_nav = r.sj["nav_published"].get<std::uint64_t>();
  std::multiset<std::uint32_t> seqs;
  std::multiset<std::int64_t> navs;
  auvgrav::io::RecordingReader reader(rec, auvgrav::io::RecordingReader::Order::kRecorded);
  auvgrav::io::RecordedMessage m;
  while (reader.next(m)) {
    if (const auto* t = std::get_if<auvgrav::TriaxSample>(&m.sample)) seqs.insert(t->seq);
    if (const auto* n = std::get_if<auvgrav::NavSample>(&m.sample)) navs.insert(n->t_ns);
  }
  r.recorded_triax = seqs.size();
  r.recorded_nav = navs.size();
  for (auto it = seqs.begin(); it != seqs.end(); it = seqs.upper_bound(*it)) r.recorded_twice += seqs.count(*it) - 1;
  for (auto it = navs.begin(); it != navs.end(); it = navs.upper_bound(*it)) r.recorded_twice += navs.count(*it) - 1;
  for (std::uint32_t s = 0; s < n_triax; ++s) r.real_triax_lost += seqs.count(s) ? 0 : 1;
  const auto times = published_nav_times(sim_out + "/nav.csv", n_nav);
  EXPECT_EQ(times.size(), n_nav);
  for (const auto t : times) r.real_nav_lost += navs.count(t) ? 0 : 1;
  EXPECT_EQ(seqs.size() - r.recorded_twice + r.real_triax_lost, n_triax) << "a recorded triax was never published";
}

// live and simulate over UDP with `env` (both) and the given per-side prefixes; `during` runs once live
// has recorded 1000 inputs (the fault), while the stream goes on.
Outcome run_case(const std::string& tag, int dom, int backlog, const Env& env, const std::function<void()>& during,
                 const std::vector<std::string>& live_prefix = {}, const std::vector<std::string>& sim_prefix = {},
                 const std::string& transport = "udp-loopback", std::vector<std::string> live_extra = {},
                 std::vector<std::string> sim_extra = {}) {
  TempDir dir(tag);
  current_case_dir = dir / "";
  const std::string out = dir / "live";
  using auvgrav::test::scaled_seconds_arg;
  const double scale = auvgrav::test::time_scale();
  const auto scaled = [scale](std::chrono::seconds t) {
    return std::chrono::seconds(static_cast<std::int64_t>(std::ceil(static_cast<double>(t.count()) * scale)));
  };
  std::vector<std::string> live_args = {"live",          "--out", out, "--domain-id", std::to_string(dom),
                                        "--transport",   transport, "--max-duration-s", scaled_seconds_arg(90),
                                        "--checkpoint-s", "0.2", "--json"};
  if (std::find(live_extra.begin(), live_extra.end(), "--idle-exit-s") == live_extra.end())
    live_args.insert(live_args.end(), {"--idle-exit-s", scaled_seconds_arg(6)});
  live_args.insert(live_args.end(), live_extra.begin(), live_extra.end());
  Spawned live(live_args, dir / "live.out", dir / "live.err", env, live_prefix);
  std::vector<std::string> sim_args = {"simulate", kScenario, "--publish", "--domain-id", std::to_string(dom),
                                       "--transport", transport, "--rate", "x" + std::to_string(100.0 / scale),
                                       "--publish-until-s", kPublishUntilS, "--backlog-samples", std::to_string(backlog),
                                       "--wait-for-subscriber-s", scaled_seconds_arg(30), "--json", "--out", dir / "sim"};
  sim_args.insert(sim_args.end(), sim_extra.begin(), sim_extra.end());
  Spawned sim(sim_args, dir / "sim.out", dir / "sim.err", env, sim_prefix);
  const auto until = std::chrono::steady_clock::now() + scaled(40s);
  while (checkpoint_inputs(out) < 1000 && std::chrono::steady_clock::now() < until) std::this_thread::sleep_for(20ms);
  Outcome r;
  EXPECT_GE(checkpoint_inputs(out), 1000u) << "live did not record in time: " << slurp(dir / "live.err");
  during();
  r.sim = sim.wait(scaled(120s));
  r.live = live.wait(scaled(120s));
  if (r.sim.exit_code != 0 || r.live.exit_code > 1) {
    ADD_FAILURE() << "sim rc " << r.sim.exit_code << ": " << r.sim.err << "\nlive rc " << r.live.exit_code << ": "
                  << r.live.err;
    return r;
  }
  r.sj = r.sim.json();
  r.lj = r.live.json();
  measure_real_loss(dir / "sim", out + "/recording", r);
  const auto summary = nlohmann::json::parse(slurp(fs::path(out) / "summary.json"));
  r.summary = summary;
  EXPECT_EQ(summary["live"]["triax_lost"], r.lj["triax_lost"]);
  EXPECT_EQ(summary["live"]["nav_lost"], r.lj["nav_lost"]);
  EXPECT_EQ(summary["live"]["triax_loss"]["recorded"].get<std::uint64_t>(), r.recorded_triax);
  ::testing::Test::RecordProperty(tag + "_triax_lost", std::to_string(r.real_triax_lost));
  ::testing::Test::RecordProperty(tag + "_nav_lost", std::to_string(r.real_nav_lost));
  ::testing::Test::RecordProperty(tag + "_triax_tail_lost", summary["live"]["triax_loss"]["tail_missing"].dump());
  ::testing::Test::RecordProperty(tag + "_nav_tail_lost", summary["live"]["nav_loss"]["tail_missing"].dump());
  ::testing::Test::RecordProperty(tag + "_triax_published", r.sj["triax_published"].dump());
  ::testing::Test::RecordProperty(tag + "_nav_published", r.sj["nav_published"].dump());
  ::testing::Test::RecordProperty(tag + "_duplicates",
                                  std::to_string(r.lj["triax_duplicates"].get<double>() + r.lj["nav_duplicates"].get<double>()));
  return r;
}

// The counted loss is the real loss, exactly, and nothing is recorded twice.
void expect_exact(const Outcome& r) {
  EXPECT_EQ(r.recorded_twice, 0u) << "a sample recorded twice (re-sent history not de-duplicated)";
  EXPECT_EQ(r.lj["triax_lost"].get<std::uint64_t>(), r.real_triax_lost) << r.live.err;
  EXPECT_EQ(r.lj["nav_lost"].get<std::uint64_t>(), r.real_nav_lost) << r.live.err;
  EXPECT_EQ(r.sj["publish_failed"].get<double>(), 0.0) << r.sim.err;
}

// A partition longer than the lease, in this build (time_scale(), as the pace).
std::chrono::milliseconds scaled_ms(std::chrono::milliseconds d) {
  return std::chrono::milliseconds(static_cast<std::int64_t>(static_cast<double>(d.count()) * auvgrav::test::time_scale()));
}

// A two-way partition through the shim: both processes drop everything they send while the file exists.
struct PartitionFile {
  std::string path;
  explicit PartitionFile(const std::string& tag)
      : path((fs::temp_directory_path() / ("auvgrav_loss_partition_" + tag + "_" + std::to_string(::getpid()))).string()) {
    fs::remove(path);
  }
  ~PartitionFile() { fs::remove(path); }
  void hold(std::chrono::milliseconds d) const {
    std::ofstream(path) << "partition\n";
    std::this_thread::sleep_for(d);
    fs::remove(path);
  }
};

}  // namespace

TEST(LiveLoss, RandomDropOfTenPercentIsRepairedAndCountedExactly) {
  const Outcome r = run_case("drop", domain(12), 1000, {{"AUVGRAV_TEST_DDS_FAULTS", "drop=10"}}, [] {});
  ASSERT_FALSE(r.lj.is_null());
  expect_exact(r);
  EXPECT_EQ(r.live.exit_code, 0) << r.live.err;
  EXPECT_EQ(r.real_triax_lost + r.real_nav_lost, 0u) << "reliable delivery repairs random drops";
  EXPECT_NE(r.live.err.find("TEST ONLY"), std::string::npos) << "the shim was not in use: " << r.live.err;
}

TEST(LiveLoss, PartitionShorterThanTheLeaseLosesNothing) {
  PartitionFile pf("short");
  const Outcome r = run_case("short", domain(13), 1000,
                             {{"AUVGRAV_TEST_DDS_FAULTS", "lease_s=4,partition_file=" + pf.path}},
                             [&] { pf.hold(1000ms); });
  ASSERT_FALSE(r.lj.is_null());
  expect_exact(r);
  EXPECT_EQ(r.live.exit_code, 0) << r.live.err;
  EXPECT_EQ(r.real_triax_lost + r.real_nav_lost, 0u);
  EXPECT_EQ(r.sj["triax_published_unmatched"].get<double>(), 0.0) << "the lease did not expire";
  EXPECT_NE(r.live.err.find("partition on"), std::string::npos) << r.live.err;
}

TEST(LiveLoss, PartitionLongerThanTheLeaseCoveredByTheHistoryIsRecoveredWithoutDuplicates) {
  PartitionFile pf("covered");
  const Outcome r = run_case("covered", domain(14), 5000,
                             {{"AUVGRAV_TEST_DDS_FAULTS", "lease_s=1,partition_file=" + pf.path}},
                             [&] { pf.hold(scaled_ms(2500ms)); });
  ASSERT_FALSE(r.lj.is_null());
  expect_exact(r);
  EXPECT_EQ(r.live.exit_code, 0) << r.live.err;
  EXPECT_EQ(r.real_triax_lost + r.real_nav_lost, 0u) << "5000 kept samples cover 2.5 s at x100";
  EXPECT_GT(r.sj["nav_published_unmatched"].get<double>(), 0.0) << "the lease should have expired: " << r.sim.err;
  EXPECT_NE(r.sim.err.find("while no subscriber was matched"), std::string::npos) << r.sim.err;
  // The samples published while unmatched reached the recording from the history re-sent on
  // rediscovery. (Fast DDS 2.9's reader remembers what it took per writer GUID, so it does not hand out
  // the overlap again here: live's own de-duplication is exercised by a restart, live_resume_test.)
  EXPECT_EQ(r.recorded_nav, r.sj["nav_published"].get<std::uint64_t>());
}

TEST(LiveLoss, PartitionLongerThanTheLeaseAndTheHistoryIsCountedExactlyAndFailsTheRun) {
  PartitionFile pf("uncovered");
  const Outcome r = run_case("uncovered", domain(15), 100,
                             {{"AUVGRAV_TEST_DDS_FAULTS", "lease_s=1,partition_file=" + pf.path}},
                             [&] { pf.hold(scaled_ms(2500ms)); });
  ASSERT_FALSE(r.lj.is_null());
  expect_exact(r);
  EXPECT_GT(r.real_triax_lost, 50u) << "100 kept samples do not cover ~250 triax";
  EXPECT_GT(r.real_nav_lost, 1000u) << "nor ~2500 nav";
  EXPECT_EQ(r.live.exit_code, 1) << "more than --max-lost-fraction 0.05 lost: " << r.live.err;
  EXPECT_NE(r.live.err.find("samples LOST"), std::string::npos) << r.live.err;
  EXPECT_NE(r.live.err.find("ERROR"), std::string::npos) << r.live.err;
  EXPECT_GT(r.sj["triax_published_unmatched"].get<double>(), 0.0) << r.sim.err;
}

// The partition with a real link between two network namespaces (a veth pair set down and up), live in
// one and simulate in the other, plain UDP on the veth. Needs root and `ip netns`; skipped with the reason
// otherwise (ctest reports it as skipped, not passed).
TEST(LiveLoss, NetworkNamespacesLinkDownLongerThanTheLeaseIsCountedExactly) {
  const std::string id = std::to_string(::getpid() % 100000);
  const std::string ns_a = "agl" + id + "a", ns_b = "agl" + id + "b", va = "agl" + id + "va", vb = "agl" + id + "vb";
  const auto sh = [](const std::string& cmd) { return std::system((cmd + " >/dev/null 2>&1").c_str()) == 0; };
  if (::geteuid() != 0 || !sh("ip netns add " + ns_a)) GTEST_SKIP() << "ip netns unavailable (not root, or no permission)";
  struct Cleanup {
    std::string a, b;
    ~Cleanup() {
      (void)std::system(("ip netns del " + a + " >/dev/null 2>&1").c_str());
      (void)std::system(("ip netns del " + b + " >/dev/null 2>&1").c_str());
    }
  } cleanup{ns_a, ns_b};
  const auto routes = [&] {
    return sh("ip -n " + ns_a + " route replace 224.0.0.0/4 dev " + va) &&
           sh("ip -n " + ns_b + " route replace 224.0.0.0/4 dev " + vb);
  };
  ASSERT_TRUE(sh("ip netns add " + ns_b) && sh("ip link add " + va + " type veth peer name " + vb) &&
              sh("ip link set " + va + " netns " + ns_a) && sh("ip link set " + vb + " netns " + ns_b) &&
              sh("ip -n " + ns_a + " addr add 10.231.0.1/24 dev " + va) &&
              sh("ip -n " + ns_b + " addr add 10.231.0.2/24 dev " + vb) && sh("ip -n " + ns_a + " link set lo up") &&
              sh("ip -n " + ns_b + " link set lo up") && sh("ip -n " + ns_a + " link set " + va + " up") &&
              sh("ip -n " + ns_b + " link set " + vb + " up") && routes())
      << "could not set up the namespaces";
  const Outcome r = run_case(
      "netns", domain(16), 100, {{"AUVGRAV_TEST_DDS_FAULTS", "lease_s=1"}},
      [&] {
        ASSERT_TRUE(sh("ip -n " + ns_a + " link set " + va + " down"));
        std::this_thread::sleep_for(scaled_ms(2500ms));
        ASSERT_TRUE(sh("ip -n " + ns_a + " link set " + va + " up"));
        routes();  // the multicast route went with the link
      },
      {"ip", "netns", "exec", ns_a}, {"ip", "netns", "exec", ns_b}, "udp", {"--max-lost-fraction", "1"});
  ASSERT_FALSE(r.lj.is_null());
  expect_exact(r);
  EXPECT_EQ(r.live.exit_code, 0) << "--max-lost-fraction 1: " << r.live.err;
  EXPECT_GT(r.real_triax_lost + r.real_nav_lost, 0u) << "2.5 s down at x100 with 100 kept samples loses some";
  EXPECT_GT(r.sj["nav_published_unmatched"].get<double>(), 0.0) << r.sim.err;
}

// The publisher finishes during a partition longer than the lease: its stream ends while no subscriber is
// matched. Before the source status, simulate then exited at once and the samples after the last one live
// received were invisible: live said 0 lost and exited 0. Now the publisher holds its end-of-stream mark
// (and its kept history) until a subscriber acknowledges them (--end-wait-s); the partition lifts while it
// waits, live gets the mark and counts every missing sample, the tail included, and exits 1.
TEST(LiveLoss, PartitionLongerThanTheLeaseOverThePublishersEndCountsTheTailExactlyAndFailsTheRun) {
  PartitionFile pf("end");
  const Outcome r = run_case(
      "end", domain(17), 100, {{"AUVGRAV_TEST_DDS_FAULTS", "lease_s=1,partition_file=" + pf.path}},
      [&] {
        std::ofstream(pf.path) << "partition\n";
        // The partition lasts until the publisher has written its last sample and waits for a subscriber.
        EXPECT_TRUE(wait_for_text(current_case_dir + "sim.err", "is not acknowledged by a subscriber",
                                  std::chrono::seconds(static_cast<int>(60 * auvgrav::test::time_scale()))))
            << slurp(current_case_dir + "sim.err");
        std::this_thread::sleep_for(scaled_ms(1500ms));  // longer than the lease after the end, too
        fs::remove(pf.path);
      },
      {}, {}, "udp-loopback", {"--idle-exit-s", auvgrav::test::scaled_seconds_arg(15)},
      {"--end-wait-s", auvgrav::test::scaled_seconds_arg(60)});
  ASSERT_FALSE(r.lj.is_null());
  expect_exact(r);
  EXPECT_GT(r.real_triax_lost, 500u) << "the partition covers most of the stream";
  EXPECT_GT(r.real_nav_lost, 5000u);
  EXPECT_EQ(r.live.exit_code, 1) << "more than --max-lost-fraction 0.05 lost: " << r.live.err;
  EXPECT_NE(r.live.err.find("samples LOST"), std::string::npos) << r.live.err;
  EXPECT_NE(r.live.err.find("ended its stream (end-of-stream mark)"), std::string::npos) << r.live.err;
  EXPECT_EQ(r.sj["end_of_stream_acknowledged"].get<double>(), 1.0) << r.sim.err;
  EXPECT_GT(r.sj["triax_published_unmatched"].get<double>(), 0.0) << r.sim.err;
  const auto& sources = r.summary["live"]["sources"];
  ASSERT_EQ(sources.size(), 1u) << sources.dump();
  EXPECT_TRUE(sources[0]["end_of_stream"].get<bool>());
  EXPECT_EQ(sources[0]["triax_written"], r.sj["triax_published"]);
  EXPECT_EQ(sources[0]["nav_written"], r.sj["nav_published"]);
  EXPECT_EQ(sources[0]["triax_written_unmatched"], r.sj["triax_published_unmatched"]);
  EXPECT_EQ(sources[0]["triax_last_seq"].get<std::uint64_t>() + 1, r.sj["triax_published"].get<std::uint64_t>());
}

// A publisher killed mid-stream (SIGKILL: no end-of-stream mark, its kept history gone) leaves live with
// its last periodic status only: live warns that what it wrote after that status cannot be counted, lists
// the source as lost in summary.json, and counts what that status proves missing (here nothing: every
// sample it counted arrived).
TEST(LiveLoss, PublisherKilledMidStreamIsWarnedAboutItsMissingEndMark) {
  TempDir dir("killed");
  const int dom = domain(18);
  const std::string out = dir / "live";
  const Env env = {{"AUVGRAV_TEST_DDS_FAULTS", "lease_s=1"}};
  using auvgrav::test::scaled_seconds_arg;
  const double scale = auvgrav::test::time_scale();
  Spawned live({"live", "--out", out, "--domain-id", std::to_string(dom), "--transport", "udp-loopback",
                "--idle-exit-s", scaled_seconds_arg(4), "--max-duration-s", scaled_seconds_arg(90), "--checkpoint-s",
                "0.2", "--json"},
               dir / "live.out", dir / "live.err", env);
  Spawned sim({"simulate", kScenario, "--publish", "--domain-id", std::to_string(dom), "--transport", "udp-loopback",
               "--rate", "x" + std::to_string(100.0 / scale), "--publish-until-s", kPublishUntilS,
               "--wait-for-subscriber-s", scaled_seconds_arg(30), "--json"},
              dir / "sim.out", dir / "sim.err", env);
  // Killed after live has recorded 3000 inputs (~3 s of the 10-s stream; 2+ periodic statuses sent).
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(static_cast<int>(40 * scale));
  while (checkpoint_inputs(out) < 3000 && std::chrono::steady_clock::now() < until) std::this_thread::sleep_for(20ms);
  ASSERT_GE(checkpoint_inputs(out), 3000u) << slurp(dir / "live.err");
  sim.signal(SIGKILL);
  const CliResult s = sim.wait(std::chrono::seconds(30));
  EXPECT_NE(s.exit_code, 0);
  const CliResult l = live.wait(std::chrono::seconds(static_cast<int>(120 * scale)));
  ASSERT_LE(l.exit_code, 1) << l.err;
  EXPECT_NE(l.err.find("stopped without an end-of-stream mark; samples after its last status (triax seq "),
            std::string::npos)
      << l.err;
  EXPECT_EQ(l.err.find("ended its stream"), std::string::npos) << l.err;
  const auto summary = nlohmann::json::parse(slurp(fs::path(out) / "summary.json"));
  const auto& sources = summary["live"]["sources"];
  ASSERT_EQ(sources.size(), 1u) << sources.dump();
  EXPECT_FALSE(sources[0]["end_of_stream"].get<bool>());
  EXPECT_TRUE(sources[0]["lost_without_end_of_stream"].get<bool>());
  // Its last status counted no more than live received (the link never failed), and live counts what the
  // status proves: nothing.
  const auto written = sources[0]["triax_written"].get<std::uint64_t>();
  EXPECT_GT(written, 0u);
  EXPECT_LE(written, summary["live"]["triax_loss"]["recorded"].get<std::uint64_t>());
  EXPECT_EQ(sources[0]["triax_tail_missing"].get<std::uint64_t>(), 0u);
  EXPECT_EQ(summary["live"]["triax_loss"]["tail_missing"].get<std::uint64_t>(), 0u);
}

