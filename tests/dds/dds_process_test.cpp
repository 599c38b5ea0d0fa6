// Two processes over Fast DDS: a child (fork + exec of this same program, so it starts with a clean
// Fast DDS state) publishes, the parent subscribes. UDP loopback and shared memory only.
#include <gtest/gtest.h>
#include <fcntl.h>
#include <signal.h>
#include <sys/file.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "auvgrav/io/dds/dds.hpp"
#include "auvgrav/io/recording/recording.hpp"
#include "dds_test_util.hpp"
#include "../support/dds_domain.hpp"

using namespace std::chrono_literals;
using auvgrav::test::identical;

namespace auvgrav::io {
namespace {

// ---- the child --------------------------------------------------------------------------------------
// AUVGRAV_DDS_CHILD="<transport> <domain> <count> <rate_hz> [check_alone]" (rate 0 = as fast as DDS accepts).
// Publishes <count> triax samples (make_triax(0…)) and count/2 nav samples, waits until the reader
// acknowledged everything, exits 0; 2 = no reader matched, 3 = publish refused, 4 = not acknowledged,
// 5 = (check_alone 1) a reader other than the parent's is on the domain, nothing published.
int child_main(const char* spec) {
  char transport[32] = {0};
  int domain = 0, count = 0;
  double rate_hz = 0;
  int check_alone = 0;
  if (std::sscanf(spec, "%31s %d %d %lf %d", transport, &domain, &count, &rate_hz, &check_alone) < 4) return 10;
  DdsConfig c;
  c.domain_id = domain;
  c.transport = std::string(transport) == "shm" ? DdsConfig::Transport::kShm : DdsConfig::Transport::kUdpLoopback;
  c.participant_name = "auvgrav_dds_process_test_child";
  DdsNode node(c);
  WriterOptions wopt;
  wopt.max_blocking = 10s;
  TriaxWriter triax(node, wopt);
  NavWriter nav(node, wopt);
  if (!triax.wait_for_matched(1, 20s) || !nav.wait_for_matched(1, 20s)) return 2;
  if (check_alone) {
    // Only the parent may read these topics: a reliable KEEP_ALL writer waits for every matched reader,
    // so a foreign one (another run on the same domain id) that stops taking holds the burst back.
    std::this_thread::sleep_for(500ms);  // let discovery of anything else on the domain settle
    if (triax.matched_subscribers() != 1 || nav.matched_subscribers() != 1) {
      std::fprintf(stderr, "child: domain %d is not ours: readers matched: triax %d, nav %d\n", domain,
                   triax.matched_subscribers(), nav.matched_subscribers());
      return 5;
    }
  }
  const auto period =
      rate_hz > 0 ? std::chrono::nanoseconds(static_cast<std::int64_t>(1e9 / rate_hz)) : std::chrono::nanoseconds(0);
  auto next = std::chrono::steady_clock::now();
  for (int i = 0; i < count; ++i) {
    const auto t_publish = std::chrono::steady_clock::now();
    const bool ok = triax.publish(test::make_triax(static_cast<std::uint32_t>(i))) &&
                    (i % 2 != 0 || nav.publish(test::make_nav(static_cast<std::uint32_t>(i / 2))));
    if (!ok) {  // say who held it back: a reader that does not acknowledge (ours, or a foreign one)
      std::fprintf(stderr,
                   "child: publish refused at sample %d after %.3f s (max_blocking 10 s); readers matched: triax %d, "
                   "nav %d\n",
                   i, std::chrono::duration<double>(std::chrono::steady_clock::now() - t_publish).count(),
                   triax.matched_subscribers(), nav.matched_subscribers());
      return 3;
    }
    if (period.count() > 0) {
      next += period;
      std::this_thread::sleep_until(next);
    }
  }
  if (!triax.wait_for_acknowledgments(30s) || !nav.wait_for_acknowledgments(30s)) {
    std::fprintf(stderr, "child: not acknowledged; readers matched: triax %d, nav %d\n", triax.matched_subscribers(),
                 nav.matched_subscribers());
    return 4;
  }
  return 0;
}

// Runs before main(): a child does its job and leaves without running any test.
const bool g_is_child = [] {
  if (const char* spec = std::getenv("AUVGRAV_DDS_CHILD")) {
    int rc = 11;
    try {
      rc = child_main(spec);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "child: %s\n", e.what());
    }
    std::fflush(nullptr);
    std::_Exit(rc);
  }
  return false;
}();

class ShmHygiene : public ::testing::Environment {
 public:
  void SetUp() override { test::clean_shm_at_exit(); }
};
const auto* const g_env = ::testing::AddGlobalTestEnvironment(new ShmHygiene);

/// A publishing child process; killed if still running when destroyed.
class Child {
 public:
  Child(const std::string& transport, int domain, int count, double rate_hz, bool check_alone = false) {
    const std::string spec = transport + " " + std::to_string(domain) + " " + std::to_string(count) + " " +
                             std::to_string(rate_hz) + (check_alone ? " 1" : " 0");
    pid_ = fork();
    if (pid_ == 0) {
      setenv("AUVGRAV_DDS_CHILD", spec.c_str(), 1);
      execl("/proc/self/exe", "dds_process_test_child", static_cast<char*>(nullptr));
      std::_Exit(12);
    }
  }
  ~Child() {
    if (pid_ > 0) {
      kill(pid_, SIGKILL);
      waitpid(pid_, nullptr, 0);
    }
  }
  /// Exit code, or -1 if it did not exit in time (then it is killed).
  int wait(std::chrono::seconds timeout) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    while (std::chrono::steady_clock::now() < deadline) {
      int status = 0;
      if (waitpid(pid_, &status, WNOHANG) == pid_) {
        pid_ = -1;
        return WIFEXITED(status) ? WEXITSTATUS(status) : 100 + WTERMSIG(status);
      }
      std::this_thread::sleep_for(10ms);
    }
    return -1;
  }
  /// Exit code if it has exited by now, else -1 (does not wait).
  int exited() {
    int status = 0;
    if (pid_ > 0 && waitpid(pid_, &status, WNOHANG) == pid_) {
      pid_ = -1;
      return WIFEXITED(status) ? WEXITSTATUS(status) : 100 + WTERMSIG(status);
    }
    return -1;
  }
  bool started() const { return pid_ > 0; }

 private:
  pid_t pid_ = -1;
};

DdsConfig parent_config(DdsConfig::Transport t, int domain) {
  DdsConfig c;
  c.domain_id = domain;
  c.transport = t;
  c.participant_name = "auvgrav_dds_process_test_parent";
  return c;
}

struct Received200 {
  std::uint32_t triax = 0, nav = 0;
  bool identical_all = true;
  std::vector<double> one_way_us;  // reception − source stamp
  std::vector<double> poll_us;     // handed to the caller − source stamp
};

Received200 receive(InputSubscriber& sub, std::uint32_t n_triax, std::uint32_t n_nav, Recorder* recorder,
                    int slow_every = 0, const Input* first = nullptr) {
  Received200 r;
  Input in;
  if (first != nullptr) in = *first;
  while ((r.triax < n_triax || r.nav < n_nav) && (first != nullptr || sub.poll(in, 15s))) {
    first = nullptr;
    const auto now_ns =
        std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch())
            .count();
    if (in.is_triax()) {
      const auto& s = std::get<TriaxSample>(in.sample);
      r.identical_all = r.identical_all && identical(s, test::make_triax(r.triax));
      ++r.triax;
      if (recorder != nullptr) recorder->record(s, in.receive_time_ns);
      r.one_way_us.push_back(1e-3 * static_cast<double>(in.receive_time_ns - in.source_time_ns));
      r.poll_us.push_back(1e-3 * static_cast<double>(now_ns - in.source_time_ns));
      if (slow_every > 0 && r.triax % static_cast<std::uint32_t>(slow_every) == 0) std::this_thread::sleep_for(1ms);
    } else {
      const auto& s = std::get<NavSample>(in.sample);
      r.identical_all = r.identical_all && identical(s, test::make_nav(r.nav));
      ++r.nav;
      if (recorder != nullptr) recorder->record(s, in.receive_time_ns);
    }
  }
  return r;
}

double percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(p * static_cast<double>(v.size() - 1))];
}

void two_process_run(DdsConfig::Transport transport, const char* name, int offset) {
  const int domain = test::test_domain(test::Suite::kProcess, offset);
  DdsNode node(parent_config(transport, domain));
  InputSubscriber sub(node);
  Child child(name, domain, 200, 100.0);  // 200 triax at 100 Hz (+100 nav at 50 Hz), as a vehicle would
  ASSERT_TRUE(child.started());
  ASSERT_TRUE(sub.wait_for_publishers(1, 1, 20s)) << "the child's writers were not discovered";
  const auto r = receive(sub, 200, 100, nullptr);
  EXPECT_EQ(r.triax, 200u);
  EXPECT_EQ(r.nav, 100u);
  EXPECT_TRUE(r.identical_all);
  EXPECT_EQ(child.wait(30s), 0);
  EXPECT_EQ(sub.triax_stats().lost, 0u);
  EXPECT_EQ(sub.triax_stats().max_publishers, 1);
  std::printf(
      "%s, two processes: triax %u/200, nav %u/100; one-way (reception stamp) median %.0f us, p99 %.0f us; "
      "to poll() median %.0f us, p99 %.0f us\n",
      name, r.triax, r.nav, percentile(r.one_way_us, 0.5), percentile(r.one_way_us, 0.99), percentile(r.poll_us, 0.5),
      percentile(r.poll_us, 0.99));
  // A publisher that leaves is seen leaving.
  const auto deadline = std::chrono::steady_clock::now() + 10s;
  while (sub.triax_publishers() != 0 && std::chrono::steady_clock::now() < deadline) std::this_thread::sleep_for(10ms);
  EXPECT_EQ(sub.triax_publishers(), 0);
  const auto events = sub.take_match_events();
  ASSERT_GE(events.size(), 4u);
  EXPECT_EQ(events.back().current_count, 0);
}

TEST(DdsTwoProcess, TwoHundredSamplesOverUdpLoopback) {
  two_process_run(DdsConfig::Transport::kUdpLoopback, "udp-loopback", 1);
}

TEST(DdsTwoProcess, TwoHundredSamplesOverSharedMemory) { two_process_run(DdsConfig::Transport::kShm, "shm", 2); }

// A burst of 10 000 from another process into a consumer slower than the producer: reliability and
// the bounded KEEP_ALL histories hold the producer back, nothing is lost, and everything received is
// recorded (the recording holds exactly what arrived).
//
// Isolation (this was the "1 run in 4" stall): a reliable KEEP_ALL writer may only drop a sample once
// every matched reader has acknowledged it, so any foreign reader of rt/auvgrav/triax on the same domain
// id — another run of these tests, whose parent had stopped taking, or a main job — held the burst at
// the writer's 1000-sample history with our reader idle (nothing lost, nothing rejected). The pid-based
// ids of test_domain() are shared by everyone on this host. So the burst runs on a domain id of its own
// range 20..59 (no other test or tool uses it), reserved with a lock file, and the child first checks
// that the parent's reader is the only one; if not, the next free id is tried.
TEST(DdsTwoProcess, TenThousandBurstIntoASlowConsumerLosesNothingAndIsRecorded) {
  const auto dir = std::filesystem::temp_directory_path() / ("auvgrav_dds_burst_" + std::to_string(getpid()));
  std::filesystem::remove_all(dir);
  std::vector<int> busy;
  std::unique_ptr<DdsNode> node;
  std::unique_ptr<InputSubscriber> sub;
  std::unique_ptr<Child> child;
  Input first;
  bool have_first = false;
  for (int attempt = 0; attempt < 5 && !have_first; ++attempt) {
    const int domain = test::reserve_dds_domain(20, 59, busy);
    ASSERT_GE(domain, 0) << "no free DDS domain id in 20..59 (lock files /tmp/auvgrav_dds_domain_*.lock)";
    sub.reset();
    node = std::make_unique<DdsNode>(parent_config(DdsConfig::Transport::kUdpLoopback, domain));
    sub = std::make_unique<InputSubscriber>(*node);
    child = std::make_unique<Child>("udp", domain, 10000, 0.0, true);
    ASSERT_TRUE(child->started());
    ASSERT_TRUE(sub->wait_for_publishers(1, 1, 20s));
    // The first sample, or the child's verdict that the domain is not ours.
    const auto deadline = std::chrono::steady_clock::now() + 20s;
    int rc = -1;
    while (!have_first && rc < 0 && std::chrono::steady_clock::now() < deadline) {
      have_first = sub->poll(first, 50ms);
      if (!have_first) rc = child->exited();
    }
    if (have_first) {
      std::printf("burst on DDS domain %d\n", domain);
      break;
    }
    ASSERT_EQ(rc, 5) << "the child published nothing on domain " << domain;
    std::printf("DDS domain %d has a foreign reader of rt/auvgrav/triax or nav: trying another\n", domain);
    busy.push_back(domain);
  }
  ASSERT_TRUE(have_first) << "every domain tried had a foreign reader";
  Received200 r;
  {
    Recorder recorder(dir.string());
    const auto t0 = std::chrono::steady_clock::now();
    r = receive(*sub, 10000, 5000, &recorder, 50, &first);
    const double dt = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::printf(
        "burst, two processes over UDP loopback: triax %u/10000, nav %u/5000 in %.2f s; lost %llu; "
        "reader held back (rejected, re-sent) %llu; most triax writers matched %d\n",
        r.triax, r.nav, dt, static_cast<unsigned long long>(sub->triax_stats().lost),
        static_cast<unsigned long long>(sub->triax_stats().rejected), sub->triax_stats().max_publishers);
    recorder.close();
  }
  EXPECT_EQ(r.triax, 10000u);
  EXPECT_EQ(r.nav, 5000u);
  EXPECT_TRUE(r.identical_all);
  EXPECT_EQ(sub->triax_stats().lost, 0u);
  EXPECT_EQ(sub->nav_stats().lost, 0u);
  EXPECT_EQ(sub->triax_stats().max_publishers, 1);  // and no foreign writer either
  EXPECT_EQ(child->wait(60s), 0);
  RecordingReader reader(dir.string(), RecordingReader::Order::kRecorded);
  const auto stats = reader.stats();
  EXPECT_EQ(stats.triax, 10000u);
  EXPECT_EQ(stats.nav, 5000u);
  std::uint32_t n = 0;
  RecordedMessage m;
  bool same = true;
  while (reader.next(m)) {
    if (m.topic == kRosTopicTriax) same = same && identical(std::get<TriaxSample>(m.sample), test::make_triax(n++));
  }
  EXPECT_EQ(n, 10000u);
  EXPECT_TRUE(same);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace auvgrav::io
