// io::OnboardNode in-process, without the command line: the node runs in a thread on a reserved DDS domain,
// this thread publishes a short simulated mission with the input writers (as `simulate --publish` does), then
// stops the node with its StopToken. Checks: every published sample received, recorded and used; status()
// polled from another thread follows the run; the stop is prompt; the track equals replay_recording() of the
// recording, byte for byte; a second node on the same folder is refused without --resume.
#include "auvgrav/io/onboard/onboard_node.hpp"
#include "auvgrav/io/recording/recording.hpp"
#include "auvgrav/io/config/scenario_file.hpp"
#include "auvgrav/scenarios/simulator.hpp"
#include "../support/files.hpp"
#include "dds_test_util.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <mutex>
#include <vector>
#include <filesystem>
#include <stdexcept>
#include <thread>

namespace {

using namespace auvgrav;
using namespace std::chrono_literals;
namespace fs = std::filesystem;

// Stops the node and joins its thread when the test leaves its scope, a failed ASSERT included.
struct Joiner {
  io::StopToken& stop;
  std::thread& t;
  ~Joiner() {
    stop.request_stop();
    if (t.joinable()) t.join();
  }
};

// The dds_cli test mission shortened to 5 min of dock and a 300 m line (~9 min of data: ~560 triax at 1 Hz,
// ~5600 nav at 10 Hz).
scenarios::Scenario short_mission() {
  return io::load_scenario_file(std::string(AUVGRAV_SOURCE_DIR) + "/tests/data/scenarios/dds_short.yaml",
                                {"plan.0.static.duration_s=300", "plan.1.cruise.length_m=300"})
      .scenario;
}

// Publishes every simulated sample as fast as the reliable writers accept it (retrying on back-pressure).
class Publisher final : public scenarios::SimulationSink {
 public:
  explicit Publisher(io::DdsNode& node) : triax_(node), nav_(node) {}
  bool wait_for_subscriber(std::chrono::milliseconds t) {
    return triax_.wait_for_matched(1, t) && nav_.wait_for_matched(1, t);
  }
  void on_triax(const TriaxSample& s, const scenarios::TruthSample&) override {
    while (!triax_.publish(s)) ++retries;
    ++triax;
  }
  void on_nav(const NavSample& s) override {
    while (!nav_.publish(s)) ++retries;
    ++nav;
  }
  void on_tie(const GravityTie&) override {}
  void finish() {
    triax_.wait_for_acknowledgments(10000ms);
    nav_.wait_for_acknowledgments(10000ms);
  }
  std::uint64_t triax = 0, nav = 0, retries = 0;

 private:
  io::TriaxWriter triax_;
  io::NavWriter nav_;
};

io::OnboardConfig node_config(const std::string& out, int domain) {
  io::OnboardConfig c;
  c.out_dir = out;
  c.dds.domain_id = domain;
  c.dds.participant_name = "onboard-node-test";
  c.dds.transport = io::DdsConfig::Transport::kUdpLoopback;
  c.checkpoint_s = 0.5;
  c.sync_full = false;
  c.max_duration_s = 120;  // a bound if the stop never comes
  c.log = [](const std::string&) {};
  return c;
}

TEST(OnboardNode, RunsInAThreadReceivesEverythingStopsOnRequestAndReplaysIdentically) {
  test::TempDir dir("onboard_node", "run");
  const int domain = test::test_domain(test::Suite::kSpare, 0);
  io::OnboardConfig cfg = node_config(dir / "live", domain);
  std::atomic<std::uint64_t> outputs_seen{0}, status_calls{0};
  cfg.on_output = [&](const engine::TrackPoint&) { ++outputs_seen; };
  cfg.on_status = [&](const io::OnboardStatus&) { ++status_calls; };
  io::OnboardNode node(cfg);
  EXPECT_EQ(node.status().phase, io::OnboardStatus::Phase::kReady);
  EXPECT_EQ(node.config().recording_dir, (fs::path(dir / "live") / "recording").string());

  io::StopToken stop;
  io::OnboardSummary summary;
  std::exception_ptr failure;
  std::thread runner([&] {
    try {
      summary = node.run(stop);
    } catch (...) {
      failure = std::current_exception();
    }
  });
  const Joiner joiner{stop, runner};  // a failed ASSERT below still stops and joins the node's thread

  io::DdsNode pub_node([&] {
    io::DdsConfig d;
    d.domain_id = domain;
    d.participant_name = "onboard-node-test-pub";
    d.transport = io::DdsConfig::Transport::kUdpLoopback;
    return d;
  }());
  Publisher pub(pub_node);
  ASSERT_TRUE(pub.wait_for_subscriber(20s));
  scenarios::Simulator sim(short_mission());
  const scenarios::SimulationStats st = sim.run(pub);
  pub.finish();
  ASSERT_GT(pub.triax, 300u);
  EXPECT_EQ(static_cast<std::int64_t>(pub.triax), st.triax_samples);

  // Poll status() from this thread until the node has every sample and published a status (1 Hz; bounded).
  const auto deadline = std::chrono::steady_clock::now() + 60s;
  io::OnboardStatus s = node.status();
  while ((s.triax_received < pub.triax || s.nav_received < pub.nav || status_calls == 0) &&
         std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(50ms);
    s = node.status();
  }
  EXPECT_EQ(s.phase, io::OnboardStatus::Phase::kListening);
  EXPECT_EQ(s.triax_received, pub.triax);
  EXPECT_EQ(s.nav_received, pub.nav);

  const auto asked = std::chrono::steady_clock::now();
  stop.request_stop();
  runner.join();
  const double stop_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - asked).count();
  if (failure) std::rethrow_exception(failure);
  EXPECT_LT(stop_s, 5.0) << "run() took " << stop_s << " s to return after the stop request";
  EXPECT_EQ(node.status().phase, io::OnboardStatus::Phase::kStopped);

  EXPECT_EQ(summary.triax.received, pub.triax);
  EXPECT_EQ(summary.nav.received, pub.nav);
  EXPECT_EQ(summary.triax.lost, 0u);
  EXPECT_EQ(summary.counters.triax_in, st.triax_samples);
  EXPECT_EQ(summary.counters.nav_in, st.nav_samples);
  EXPECT_GT(summary.counters.triax_used, st.triax_samples * 9 / 10);
  EXPECT_GT(summary.outputs, 0u);
  EXPECT_EQ(outputs_seen.load(), summary.outputs);  // every output published once, to the callback too
  EXPECT_GE(status_calls.load(), 1u);
  EXPECT_GE(summary.checkpoints, 2u);
  EXPECT_FALSE(summary.resume);
  EXPECT_GT(summary.latency.count, 0u);
  // The breakdown splits every counted epoch's latency: each part is counted for each of them, none is
  // negative, and the parts other than the wait for the navigation cannot exceed the whole (they add up to it).
  for (const io::LatencySummary* part :
       {&summary.transport_latency, &summary.nav_wait_latency, &summary.queue_latency, &summary.engine_latency,
        &summary.all_but_nav_wait_latency}) {
    EXPECT_EQ(part->count, summary.latency.count);
    EXPECT_GE(part->p50_s, 0.0);
    EXPECT_LE(part->p50_s, part->p99_s + 1e-12);
  }
  EXPECT_LE(summary.all_but_nav_wait_latency.max_s, summary.latency.max_s * 1.013);  // histogram bins ±1.2 %
  EXPECT_EQ(summary.record_call.count, pub.triax + pub.nav);

  const io::RecordingStats rs = io::RecordingReader(summary.recording_dir).stats();
  EXPECT_EQ(rs.triax, pub.triax);
  EXPECT_EQ(rs.nav, pub.nav);

  // The track equals the replay of the recording, byte for byte (all three files).
  io::OnboardConfig rcfg = node_config(dir / "replay", domain);
  const io::ReplaySummary r = io::replay_recording(rcfg, summary.recording_dir);
  EXPECT_EQ(r.inputs, pub.triax + pub.nav);
  EXPECT_EQ(r.outputs, summary.outputs);
  for (const char* f : {"anomaly.csv", "anomaly.geojson", "anomaly.m77t"}) {
    const std::string live = test::slurp(fs::path(dir / "live") / f), replay = test::slurp(fs::path(dir / "replay") / f);
    EXPECT_FALSE(live.empty()) << f;
    EXPECT_TRUE(live == replay) << f << " differs between the node and replay_recording";
  }

  // The folder now holds a checkpoint: a second node without resume is refused before creating anything.
  EXPECT_THROW(io::OnboardNode again(node_config(dir / "live", domain)), std::runtime_error);
}

TEST(OnboardNode, RefusesABadConfigurationByField) {
  test::TempDir dir("onboard_node", "bad");
  io::OnboardConfig c = node_config(dir / "out", test::test_domain(test::Suite::kSpare, 1));
  c.checkpoint_s = 0;
  try {
    io::OnboardNode node(c);
    FAIL() << "checkpoint_s = 0 accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("checkpoint_s"), std::string::npos) << e.what();
  }
  c = node_config(dir / "out", test::test_domain(test::Suite::kSpare, 1));
  c.resume = true;  // nothing to resume
  EXPECT_THROW(io::OnboardNode node(c), std::runtime_error);
  EXPECT_FALSE(fs::exists(dir / "out")) << "a refused resume created the output folder";
}

// The source status (rt/auvgrav/source_status) against what arrived, and the loss fields of the status
// topic (rt/auvgrav/status) as a subscriber sees them. A publisher participant writes triax seq 0..99 (1 Hz)
// and nav 0..999 (10 Hz), then a source status saying it wrote 150 triax (last seq 149) and 1500 nav (last
// t = t0 + 149.9 s): the 50 triax and 500 nav after the last ones received never arrive. The publisher
// then leaves, either after that status marked as its end of stream, or without an end mark (a publisher
// that dies). Either way the node counts 50 triax and 500 nav lost (the tail, after the last received);
// without an end mark it warns that what the source wrote after its last status cannot be counted.
struct TailOutcome {
  io::OnboardSummary summary;
  std::vector<std::string> log;
  io::EngineStatusMsg status;  // the first EngineStatus a monitor received that carries the tail
  bool status_seen = false;
};

TailOutcome run_tail_case(const std::string& tag, int domain, bool end_of_stream) {
  test::TempDir dir("onboard_node", tag);
  TailOutcome r;
  std::mutex log_m;
  io::OnboardConfig cfg = node_config(dir / "live", domain);
  cfg.log = [&](const std::string& line) {
    std::lock_guard<std::mutex> lock(log_m);
    r.log.push_back(line);
  };
  io::OnboardNode node(cfg);
  io::StopToken stop;
  std::exception_ptr failure;
  std::thread runner([&] {
    try {
      r.summary = node.run(stop);
    } catch (...) {
      failure = std::current_exception();
    }
  });
  const Joiner joiner{stop, runner};
  const auto dds = [&](const char* name) {
    io::DdsConfig d;
    d.domain_id = domain;
    d.participant_name = name;
    d.transport = io::DdsConfig::Transport::kUdpLoopback;
    return d;
  };
  io::DdsNode monitor_node(dds("onboard-node-test-monitor"));
  io::StatusSubscriber monitor(monitor_node);
  const std::int64_t t0 = 1'772'323'200'000'000'000;  // 2026-03-01T00:00:00Z
  {
    auto pub_node = std::make_unique<io::DdsNode>(dds("onboard-node-test-source"));
    io::TriaxWriter triax(*pub_node);
    io::NavWriter nav(*pub_node);
    io::SourceStatusWriter source(*pub_node);
    EXPECT_TRUE(triax.wait_for_matched(1, 20s) && nav.wait_for_matched(1, 20s) && source.wait_for_matched(1, 20s));
    for (std::uint32_t i = 0; i < 1000; ++i) {
      NavSample n;
      n.t_ns = t0 + static_cast<std::int64_t>(i) * 100'000'000;
      n.lat_deg = 54.0;
      n.lon_deg = 10.0;
      n.depth_m = 100;
      while (!nav.publish(n)) {
      }
      if (i % 10 == 0) {
        TriaxSample t;
        t.t_ns = n.t_ns;
        t.az_mps2 = t.v_mps2 = 9.81;
        t.temp_degC = 20;
        t.seq = i / 10;
        while (!triax.publish(t)) {
        }
      }
    }
    EXPECT_TRUE(triax.wait_for_acknowledgments(10s) && nav.wait_for_acknowledgments(10s));
    io::SourceStatusMsg m;
    m.t_ns = t0;
    m.source_id = pub_node->source_id();
    m.source_name = "tail-source";
    m.end_of_stream = end_of_stream;
    m.has_triax = m.has_nav = true;
    m.triax_written = 150;
    m.triax_last_seq = 149;
    m.triax_last_t_ns = t0 + 149'000'000'000;
    m.nav_written = 1500;
    m.nav_last_t_ns = t0 + 1499 * 100'000'000LL;
    EXPECT_TRUE(source.publish(m));
    EXPECT_TRUE(source.wait_for_acknowledgments(10s));
    const auto deadline = std::chrono::steady_clock::now() + 20s;
    while (node.status().sources < 1 && std::chrono::steady_clock::now() < deadline) std::this_thread::sleep_for(20ms);
    EXPECT_EQ(node.status().sources, 1u);
  }  // the publisher leaves (its writers, then its participant)
  // The monitor sees the loss fields on the status topic (1 Hz) once the tail counts (a departed source
  // after 1 s, an ended one after 2 s).
  const auto deadline = std::chrono::steady_clock::now() + 20s;
  io::Received<io::EngineStatusMsg> st;
  while (!r.status_seen && std::chrono::steady_clock::now() < deadline) {
    if (monitor.poll(st, 200ms) && st.sample.triax_tail_lost > 0) {
      r.status = st.sample;
      r.status_seen = true;
    }
  }
  stop.request_stop();
  runner.join();
  if (failure) std::rethrow_exception(failure);
  // The recording holds the source status, and replays (the replay ignores it).
  const io::RecordingStats rs = io::RecordingReader(r.summary.recording_dir).stats();
  EXPECT_EQ(rs.source_status, 1u);
  EXPECT_EQ(rs.other, 0u);
  const io::ReplaySummary rep = io::replay_recording(node_config(dir / "replay", domain), r.summary.recording_dir);
  EXPECT_EQ(rep.inputs, 1100u);
  return r;
}

bool logged(const TailOutcome& r, const std::string& what) {
  for (const auto& l : r.log)
    if (l.find(what) != std::string::npos) return true;
  return false;
}

void expect_tail_counted(const TailOutcome& r) {
  EXPECT_EQ(r.summary.triax_loss.recorded, 100u);
  EXPECT_EQ(r.summary.nav_loss.recorded, 1000u);
  EXPECT_EQ(r.summary.triax_loss.tail_missing, 50u);
  EXPECT_EQ(r.summary.nav_loss.tail_missing, 500u);
  EXPECT_EQ(r.summary.triax_loss.missing, 50u) << "no gap before the tail";
  EXPECT_EQ(r.summary.nav_loss.missing, 500u);
  ASSERT_EQ(r.summary.sources.size(), 1u);
  EXPECT_EQ(r.summary.sources[0].name, "tail-source");
  EXPECT_EQ(r.summary.sources[0].triax_received_last_seq, 99u);
  ASSERT_TRUE(r.status_seen) << "no EngineStatus with the tail";
  EXPECT_EQ(r.status.triax_lost, 50);
  EXPECT_EQ(r.status.nav_lost, 500);
  EXPECT_EQ(r.status.triax_tail_lost, 50);
  EXPECT_EQ(r.status.nav_tail_lost, 500);
  EXPECT_EQ(r.status.triax_duplicates, 0);
  EXPECT_EQ(r.status.sources, 1u);
  EXPECT_NE(r.status.health.find("lost 50 triax"), std::string::npos) << r.status.health;
}

TEST(OnboardNode, CountsTheTailAnEndOfStreamMarkReportsAndPublishesTheLossFields) {
  const TailOutcome r = run_tail_case("tail_end", test::test_domain(test::Suite::kSpare, 2), true);
  expect_tail_counted(r);
  EXPECT_TRUE(r.summary.sources.at(0).end_of_stream);
  EXPECT_FALSE(r.summary.sources.at(0).lost);
  EXPECT_EQ(r.status.sources_ended, 1u);
  EXPECT_EQ(r.status.sources_lost, 0u);
  EXPECT_TRUE(logged(r, "ended its stream"));
  EXPECT_FALSE(logged(r, "without an end-of-stream mark"));
}

TEST(OnboardNode, ASourceLeavingWithoutAnEndMarkIsWarnedAboutAndItsLastStatusCounted) {
  const TailOutcome r = run_tail_case("tail_gone", test::test_domain(test::Suite::kSpare, 3), false);
  expect_tail_counted(r);
  EXPECT_FALSE(r.summary.sources.at(0).end_of_stream);
  EXPECT_TRUE(r.summary.sources.at(0).lost);
  EXPECT_EQ(r.status.sources_ended, 0u);
  EXPECT_EQ(r.status.sources_lost, 1u);
  EXPECT_TRUE(logged(r, "source tail-source stopped without an end-of-stream mark; samples after its last status "
                        "(triax seq 149, nav 2026-03-01T00:02:29.900000000Z) cannot be counted"));
}

}  // namespace
