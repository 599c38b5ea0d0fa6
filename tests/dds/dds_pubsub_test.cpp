// In-process publish/subscribe over Fast DDS through the plain API of io/dds.hpp: exact round trips
// of every type, QoS behaviour (no loss under back-pressure, transient-local status), publisher
// matching, configuration errors, and the public headers' independence of Fast DDS.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <thread>

#include "auvgrav/engine/pipeline.hpp"
#include "auvgrav/io/dds/dds.hpp"
#include "dds_test_util.hpp"

using namespace std::chrono_literals;
using auvgrav::engine::TrackPoint;
using auvgrav::test::identical;

namespace auvgrav::io {
namespace {

class ShmHygiene : public ::testing::Environment {
 public:
  void SetUp() override { test::clean_shm_at_exit(); }
};
const auto* const g_env = ::testing::AddGlobalTestEnvironment(new ShmHygiene);

DdsConfig config(DdsConfig::Transport t = DdsConfig::Transport::kShm) {
  DdsConfig c;
  c.domain_id = test::test_domain(test::Suite::kPubSub);
  c.transport = t;
  c.participant_name = "auvgrav_dds_pubsub_test";
  return c;
}

TEST(DdsPubSub, TriaxRoundTripsExactlyOverEachTransport) {
  for (auto transport :
       {DdsConfig::Transport::kShm, DdsConfig::Transport::kUdpLoopback, DdsConfig::Transport::kDefault}) {
    SCOPED_TRACE(to_string(transport));
    DdsNode node(config(transport));
    InputSubscriber sub(node);
    TriaxWriter writer(node);
    ASSERT_TRUE(writer.wait_for_matched(1, 5s));
    ASSERT_TRUE(sub.wait_for_publishers(1, 0, 5s));
    const auto t_before =
        std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch())
            .count();
    constexpr std::uint32_t kN = 50;
    for (std::uint32_t i = 0; i < kN; ++i) ASSERT_TRUE(writer.publish(test::make_triax(i)));
    for (std::uint32_t i = 0; i < kN; ++i) {
      Input in;
      ASSERT_TRUE(sub.poll(in, 5s)) << "sample " << i;
      ASSERT_TRUE(in.is_triax());
      EXPECT_TRUE(identical(std::get<TriaxSample>(in.sample), test::make_triax(i))) << "sample " << i;
      // Receive and source stamps are UTC ns, taken after t_before and within a few seconds of it.
      EXPECT_GE(in.receive_time_ns, t_before);
      EXPECT_LT(in.receive_time_ns - t_before, 10'000'000'000LL);
      EXPECT_GE(in.source_time_ns, t_before);
      EXPECT_LE(in.source_time_ns, in.receive_time_ns + 1'000'000);
    }
    Input extra;
    EXPECT_FALSE(sub.poll(extra, 100ms));
    EXPECT_EQ(sub.triax_stats().received, kN);
    EXPECT_EQ(sub.triax_stats().lost, 0u);
    EXPECT_EQ(writer.stats().published, kN);
    EXPECT_EQ(writer.stats().failed, 0u);
  }
}

TEST(DdsPubSub, NavAndTriaxInterleaveWithEachStreamInOrder) {
  DdsNode node(config());
  InputSubscriber sub(node);
  TriaxWriter triax(node);
  NavWriter nav(node);
  ASSERT_TRUE(sub.wait_for_publishers(1, 1, 5s));
  constexpr std::uint32_t kN = 200;
  for (std::uint32_t i = 0; i < kN; ++i) {
    ASSERT_TRUE(triax.publish(test::make_triax(i)));
    if (i % 2 == 0) {
      ASSERT_TRUE(nav.publish(test::make_nav(i / 2)));
    }
  }
  std::uint32_t n_triax = 0, n_nav = 0;
  Input in;
  while (n_triax + n_nav < kN + kN / 2 && sub.poll(in, 5s)) {
    if (in.is_triax()) {
      EXPECT_TRUE(identical(std::get<TriaxSample>(in.sample), test::make_triax(n_triax))) << n_triax;
      ++n_triax;
    } else {
      EXPECT_TRUE(identical(std::get<NavSample>(in.sample), test::make_nav(n_nav))) << n_nav;
      ++n_nav;
    }
  }
  EXPECT_EQ(n_triax, kN);
  EXPECT_EQ(n_nav, kN / 2);
  EXPECT_EQ(sub.nav_stats().received, kN / 2);
}

TEST(DdsPubSub, GravityRoundTripsExactly) {
  DdsNode node(config());
  GravitySubscriber sub(node);
  GravityWriter writer(node);
  ASSERT_TRUE(writer.wait_for_matched(1, 5s));
  ASSERT_TRUE(sub.wait_for_publishers(1, 5s));
  for (int i = 0; i < 20; ++i) ASSERT_TRUE(writer.publish(test::make_track(i)));
  for (int i = 0; i < 20; ++i) {
    Received<TrackPoint> r;
    ASSERT_TRUE(sub.poll(r, 5s)) << i;
    EXPECT_TRUE(identical(r.sample, test::make_track(i))) << i;
  }
  Received<TrackPoint> none;
  EXPECT_FALSE(sub.poll(none, 50ms));
}

EngineStatusMsg make_status(int k) {
  EngineStatusMsg s;
  s.t_ns = 1717171717000000000LL + k;
  s.triax_in = 1000 + k;
  s.triax_used = 990 + k;
  s.nav_in = 500;
  s.nav_used = 499;
  for (int i = 0; i < kRejectReasons; ++i) s.rejected[static_cast<std::size_t>(i)] = i * 3 + k;
  s.triax_gaps = 1;
  s.nav_gaps = 2;
  s.outputs = 77;
  s.outputs_flagged = 5;
  s.lag_s = 150.25;
  s.health = k == 0 ? "ok" : "nav dropout 12.5 s";
  s.drift_b0_mps2 = 1.25e-5;
  s.drift_b1_mps2_per_day = -3e-7;
  s.thermal_c_mps2_per_K = 4e-6;
  s.thermal_d_mps2_per_Kps = 1e-3;
  s.triax_publishers = 2;
  s.nav_publishers = 1;
  return s;
}

TEST(DdsPubSub, StatusIsTransientLocalDepthOne) {
  DdsNode node(config());
  StatusWriter writer(node);
  ASSERT_TRUE(writer.publish(make_status(0)));
  ASSERT_TRUE(writer.publish(make_status(1)));
  // Subscribing after both were published: TRANSIENT_LOCAL depth 1 delivers the latest only.
  StatusSubscriber sub(node);
  Received<EngineStatusMsg> r;
  ASSERT_TRUE(sub.poll(r, 5s));
  EXPECT_TRUE(r.sample == make_status(1));
  EXPECT_EQ(r.sample.health, "nav dropout 12.5 s");
  EXPECT_FALSE(sub.poll(r, 200ms));
}

TEST(DdsPubSub, StatusHealthIsCutAtTheWireBound) {
  DdsNode node(config());
  StatusWriter writer(node);
  StatusSubscriber sub(node);
  ASSERT_TRUE(writer.wait_for_matched(1, 5s));
  EngineStatusMsg s = make_status(2);
  s.health = std::string(300, 'x');
  ASSERT_TRUE(writer.publish(s));
  Received<EngineStatusMsg> r;
  ASSERT_TRUE(sub.poll(r, 5s));
  EXPECT_EQ(r.sample.health, std::string(kHealthMaxLength, 'x'));
}

TEST(DdsPubSub, StatusTakesTheEngineCounters) {
  engine::RunCounters c;
  c.triax_in = 10;
  c.triax_used = 8;
  c.nav_in = 4;
  c.nav_used = 3;
  c.rejected[static_cast<int>(engine::Reject::kTriaxClipped)] = 2;
  c.rejected[static_cast<int>(engine::Reject::kNavDuplicate)] = 1;
  c.triax_gaps = 5;
  c.nav_gaps = 6;
  c.outputs = 7;
  c.outputs_flagged = 1;
  EngineStatusMsg s;
  s.set_counters(c);
  EXPECT_EQ(s.triax_in, 10);
  EXPECT_EQ(s.triax_used, 8);
  EXPECT_EQ(s.nav_in, 4);
  EXPECT_EQ(s.nav_used, 3);
  EXPECT_EQ(s.rejected[static_cast<int>(engine::Reject::kTriaxClipped)], 2);
  EXPECT_EQ(s.rejected[static_cast<int>(engine::Reject::kNavDuplicate)], 1);
  EXPECT_EQ(s.triax_gaps, 5);
  EXPECT_EQ(s.nav_gaps, 6);
  EXPECT_EQ(s.outputs, 7);
  EXPECT_EQ(s.outputs_flagged, 1);
}

// 10 000 triax samples published as fast as DDS accepts them into a subscriber whose bounded history
// holds 50 and whose consumer is slower than the producer: all arrive, in order, none lost.
TEST(DdsQos, TenThousandFastSamplesThroughABoundedQueueAreAllReceivedInOrder) {
  DdsNode node(config());
  InputSubscriber::Options opt;
  opt.history_depth = 50;
  InputSubscriber sub(node, opt);
  WriterOptions wopt;
  wopt.max_blocking = 5s;  // back-pressure waits, it never drops
  TriaxWriter writer(node, wopt);
  ASSERT_TRUE(writer.wait_for_matched(1, 5s));
  constexpr std::uint32_t kN = 10000;
  std::atomic<bool> producer_done{false};
  auto t0 = std::chrono::steady_clock::now();
  std::thread producer([&] {
    for (std::uint32_t i = 0; i < kN; ++i) {
      if (!writer.publish(test::make_triax(i))) return;  // stalled: stop, the test fails below
    }
    producer_done = true;
  });
  std::uint32_t got = 0;
  bool in_order = true;
  std::uint32_t max_backlog_seen = 0;
  Input in;
  while (got < kN && sub.poll(in, 10s)) {
    const auto& s = std::get<TriaxSample>(in.sample);
    if (!identical(s, test::make_triax(got))) in_order = false;
    ++got;
    if (got % 100 == 0) std::this_thread::sleep_for(1ms);  // a slow consumer
    const auto published = static_cast<std::uint32_t>(writer.stats().published);
    max_backlog_seen = std::max(max_backlog_seen, published > got ? published - got : 0u);
  }
  producer.join();
  const double dt = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("10000 triax in %.2f s; max published-but-unconsumed %u; reader rejected (held back) %llu\n", dt,
              max_backlog_seen, static_cast<unsigned long long>(sub.triax_stats().rejected));
  EXPECT_TRUE(producer_done);
  EXPECT_EQ(got, kN);
  EXPECT_TRUE(in_order);
  EXPECT_EQ(writer.stats().published, kN);
  EXPECT_EQ(writer.stats().failed, 0u);
  EXPECT_EQ(sub.triax_stats().lost, 0u);
  EXPECT_EQ(sub.triax_stats().received, kN);
  // Memory is bounded: the producer can never run further ahead than the two bounded histories (the
  // writer's is kInputBacklogDepth: it keeps that many for a restarting reader, dds.hpp).
  EXPECT_LE(max_backlog_seen, static_cast<std::uint32_t>(kInputBacklogDepth + opt.history_depth + 1));
}

// With nobody consuming, the bounded histories fill up and publish() reports it (false) instead of
// dropping anything; everything that publish() accepted is then delivered.
TEST(DdsQos, BackPressureIsReportedNotSilent) {
  DdsNode node(config());
  InputSubscriber::Options opt;
  opt.history_depth = 10;
  InputSubscriber sub(node, opt);
  WriterOptions wopt;
  wopt.max_blocking = 50ms;
  TriaxWriter writer(node, wopt);
  ASSERT_TRUE(writer.wait_for_matched(1, 5s));
  std::uint32_t accepted = 0;
  bool refused = false;
  for (std::uint32_t i = 0; i < 3 * kInputBacklogDepth && !refused; ++i) {
    if (writer.publish(test::make_triax(accepted))) {
      ++accepted;
    } else {
      refused = true;
    }
  }
  ASSERT_TRUE(refused) << "a full KEEP_ALL history must refuse, not overwrite";
  EXPECT_EQ(writer.stats().failed, 1u);
  EXPECT_GE(accepted, static_cast<std::uint32_t>(opt.history_depth));
  EXPECT_LE(accepted, static_cast<std::uint32_t>(kInputBacklogDepth + opt.history_depth));
  std::uint32_t got = 0;
  Input in;
  while (sub.poll(in, 500ms)) {
    EXPECT_TRUE(identical(std::get<TriaxSample>(in.sample), test::make_triax(got))) << got;
    ++got;
  }
  EXPECT_EQ(got, accepted);
  EXPECT_EQ(sub.triax_stats().lost, 0u);
}

TEST(DdsMatching, ASecondTriaxPublisherIsDetectedAndReported) {
  DdsNode node(config());
  InputSubscriber sub(node);
  EXPECT_EQ(sub.triax_publishers(), 0);
  TriaxWriter first(node);
  ASSERT_TRUE(sub.wait_for_publishers(1, 0, 5s));
  {
    DdsNode other(config());  // another participant, as another process would be
    TriaxWriter second(other);
    ASSERT_TRUE(sub.wait_for_publishers(2, 0, 5s));
    EXPECT_EQ(sub.triax_publishers(), 2);
    EXPECT_EQ(sub.nav_publishers(), 0);
    EXPECT_EQ(sub.triax_stats().max_publishers, 2);
  }
  // The second one left again.
  const auto deadline = std::chrono::steady_clock::now() + 5s;
  while (sub.triax_publishers() != 1 && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(10ms);
  }
  EXPECT_EQ(sub.triax_publishers(), 1);
  const auto events = sub.take_match_events();
  ASSERT_EQ(events.size(), 3u);
  EXPECT_EQ(events[0].topic, InputTopic::kTriax);
  EXPECT_EQ(events[0].current_count, 1);
  EXPECT_EQ(events[0].change, 1);
  EXPECT_EQ(events[1].current_count, 2);
  EXPECT_EQ(events[1].change, 1);
  EXPECT_EQ(events[2].current_count, 1);
  EXPECT_EQ(events[2].change, -1);
  EXPECT_LE(events[0].t_ns, events[1].t_ns);
  EXPECT_TRUE(sub.take_match_events().empty());
  EXPECT_EQ(sub.triax_stats().max_publishers, 2);
}

TEST(DdsConfig, BadConfigurationThrowsNamingTheField) {
  DdsConfig c = config();
  c.domain_id = 233;
  try {
    DdsNode node(c);
    FAIL() << "domain 233 accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("domain_id"), std::string::npos) << e.what();
  }
  c = config();
  c.security.identity_ca = "/nonexistent/ca.pem";
  try {
    c.validate();
    FAIL() << "partial security accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("identity_certificate"), std::string::npos) << e.what();
  }
  c = config();
  c.participant_name.clear();
  EXPECT_THROW(c.validate(), std::invalid_argument);
  EXPECT_NO_THROW(config().validate());
}

TEST(DdsLifetime, ObjectsMayOutliveTheirNodeHandle) {
  auto node = std::make_unique<DdsNode>(config());
  auto sub = std::make_unique<GravitySubscriber>(*node);
  auto writer = std::make_unique<GravityWriter>(*node);
  node.reset();  // the participant stays alive while writers/subscribers use it
  ASSERT_TRUE(writer->wait_for_matched(1, 5s));
  ASSERT_TRUE(writer->publish(test::make_track(3)));
  Received<TrackPoint> r;
  ASSERT_TRUE(sub->poll(r, 5s));
  EXPECT_TRUE(identical(r.sample, test::make_track(3)));
  sub.reset();
  writer.reset();
}

// style.md point 2: no Fast DDS, fastcdr, SQLite or generated type in a public header of io/.
TEST(DdsHeaders, PublicHeadersIncludeNoMiddleware) {
  const std::regex include_re(R"(^\s*#\s*include\s*[<"]([^>"]+)[>"])");
  const std::regex forbidden(R"(fastdds|fastrtps|fastcdr|sqlite|yaml-cpp|PubSubTypes|auvgrav_msgs|eprosima)",
                             std::regex::icase);
  // Every public header of every room of io/ (io/<room>/include/…).
  std::vector<std::string> headers;
  for (const auto& room : std::filesystem::directory_iterator(std::string(AUVGRAV_SOURCE_DIR) + "/io")) {
    const auto inc = room.path() / "include";
    if (!std::filesystem::is_directory(inc)) continue;
    for (const auto& f : std::filesystem::recursive_directory_iterator(inc))
      if (f.path().extension() == ".hpp") headers.push_back(f.path().string());
  }
  ASSERT_GE(headers.size(), 15u);  // (19 when written: the rooms are found, not listed)
  for (const std::string& header : headers) {
    std::ifstream in(header);
    ASSERT_TRUE(in) << header;
    std::string line;
    int includes = 0;
    while (std::getline(in, line)) {
      std::smatch m;
      if (std::regex_search(line, m, include_re)) {
        ++includes;
        const std::string inc = m[1];
        EXPECT_FALSE(std::regex_search(inc, forbidden)) << header << " includes " << inc;
        EXPECT_TRUE(inc.rfind("auvgrav/", 0) == 0 || inc.find('/') == std::string::npos)
            << header << " includes a non-standard, non-auvgrav header " << inc;
      }
      // Nor may a middleware type be named in code (comments may mention Fast DDS).
      const auto code = line.substr(0, line.find("//"));
      EXPECT_EQ(code.find("eprosima"), std::string::npos) << header << ": " << line;
      EXPECT_EQ(code.find("sqlite3"), std::string::npos) << header << ": " << line;
    }
    EXPECT_GT(includes, 0) << header;  // the scan did read the header
  }
}

}  // namespace
}  // namespace auvgrav::io
