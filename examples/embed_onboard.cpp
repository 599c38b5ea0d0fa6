// Embedding the onboard engine in vehicle software (a ROS 2 node, a MOOS app, a vendor logger):
// io::OnboardNode (io/onboard/include/auvgrav/io/onboard/onboard_node.hpp) is configured with one struct, runs in its own
// thread until a StopToken is set, and can be polled for its status from any thread. The host keeps its own
// main loop, signal handling and logging; the node brings DDS, recording, checkpoints and the causal engine.
//
//   auvgrav_embed_example --out DIR [--domain-id D] [--seconds S] [--calibration F] [--self-test]
//
// Without --self-test it listens on domain D for S seconds (default 10) to whatever publishes
// rt/auvgrav/triax + rt/auvgrav/nav (e.g. `auvgrav simulate scenarios/demo_live.yaml --publish`), printing
// the status twice a second. With --self-test (the ctest) it also plays the vehicle's sensor drivers: a
// thread publishes 2000 triax and 1000 nav samples, and the example exits 1 unless the node received them all.
#include "auvgrav/io/formats/calibration_file.hpp"
#include "auvgrav/io/dds/dds.hpp"
#include "auvgrav/io/onboard/onboard_node.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <string>
#include <thread>

using namespace auvgrav;
using namespace std::chrono_literals;

namespace {

// --self-test only: a DDS domain id in 200..224 no other run on this host uses (the lock files of
// tests/support/dds_domain.hpp). A vehicle uses its configured domain instead.
int free_test_domain() {
  for (int k = 0; k < 25; ++k) {
    const int d = 200 + static_cast<int>((::getpid() + k) % 25);
    const int fd = ::open(("/tmp/auvgrav_dds_domain_" + std::to_string(d) + ".lock").c_str(), O_RDWR | O_CREAT, 0666);
    if (fd >= 0 && ::flock(fd, LOCK_EX | LOCK_NB) == 0) return d;  // held until exit
    if (fd >= 0) ::close(fd);
  }
  return -1;
}

// --self-test: stands in for the vehicle's triax and navigation drivers (constant samples at 20 / 10 Hz).
void publish_samples(int domain, std::atomic<std::uint64_t>& triax_sent, std::atomic<std::uint64_t>& nav_sent) {
  io::DdsConfig d;
  d.domain_id = domain;
  d.participant_name = "embed-example-sensors";
  io::DdsNode node(d);
  io::TriaxWriter triax(node);
  io::NavWriter nav(node);
  // What this publisher wrote, for the engine's loss accounting (README "Loss accounting"): a driver sends it
  // at 1 Hz and once at the end of its stream (end_of_stream), so the engine can count a lost tail.
  io::SourceStatusWriter source(node);
  io::SourceStatusMsg status;
  status.source_id = node.source_id();
  status.source_name = node.participant_name();
  status.has_triax = status.has_nav = true;
  if (!triax.wait_for_matched(1, 20s) || !nav.wait_for_matched(1, 20s)) return;
  const std::int64_t t0 = 1780293600000000000LL;  // 2026-06-01T06:00:00Z
  for (std::uint32_t i = 0; i < 2000; ++i) {
    TriaxSample s;
    s.t_ns = t0 + std::int64_t{50000000} * i;
    s.az_mps2 = 9.80;
    s.v_mps2 = 9.80;
    s.temp_degC = 4.0;
    s.seq = i;
    while (!triax.publish(s)) {}
    ++triax_sent;
    if (i % 2 == 0) {
      NavSample n;
      n.t_ns = s.t_ns;
      n.lat_deg = 36.8;
      n.lon_deg = -122.0;
      n.depth_m = 50;
      while (!nav.publish(n)) {}
      ++nav_sent;
    }
  }
  triax.wait_for_acknowledgments(10s);
  nav.wait_for_acknowledgments(10s);
  status.t_ns = std::chrono::duration_cast<std::chrono::nanoseconds>(
                    std::chrono::system_clock::now().time_since_epoch()).count();
  status.end_of_stream = true;
  status.triax_written = static_cast<std::int64_t>(triax.stats().published);
  status.triax_last_seq = 1999;
  status.triax_last_t_ns = t0 + std::int64_t{50000000} * 1999;
  status.nav_written = static_cast<std::int64_t>(nav.stats().published);
  status.nav_last_t_ns = t0 + std::int64_t{50000000} * 1998;
  source.publish(status);
  source.wait_for_acknowledgments(10s);
}

}  // namespace

int main(int argc, char** argv) {
  std::string out, calibration;
  int domain = 0;
  double seconds = 10;
  bool self_test = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    const bool has_value = i + 1 < argc;
    if (a == "--out" && has_value) out = argv[++i];
    else if (a == "--domain-id" && has_value) domain = std::atoi(argv[++i]);
    else if (a == "--seconds" && has_value) seconds = std::atof(argv[++i]);
    else if (a == "--calibration" && has_value) calibration = argv[++i];
    else if (a == "--self-test") self_test = true;
    else {
      std::fprintf(stderr, "usage: %s --out DIR [--domain-id D] [--seconds S] [--calibration F] [--self-test]\n", argv[0]);
      return 2;
    }
  }
  if (out.empty()) {
    std::fprintf(stderr, "--out: required\n");
    return 2;
  }
  if (self_test && (domain = free_test_domain()) < 0) {
    std::fprintf(stderr, "no free DDS domain id in 200..224\n");
    return 1;
  }
  try {
    // 1. Configure: one struct (process config defaults here; a host would load its YAML with
    //    io::load_process_config and the bench calibration with io::read_calibration).
    io::OnboardConfig config;
    config.out_dir = out;
    if (!calibration.empty()) config.calibration = io::read_calibration(calibration);
    config.dds.domain_id = domain;
    config.dds.participant_name = "embed-example";
    config.checkpoint_s = 1;
    config.log = [](const std::string& line) { std::printf("[node] %s\n", line.c_str()); };  // the host's logger
    config.on_output = [](const engine::TrackPoint&) { /* e.g. republish as a ROS 2 message */ };
    io::OnboardNode node(config);  // throws on a bad configuration, naming the field

    // 2. Run in a thread of its own until the stop token is set.
    io::StopToken stop;
    std::exception_ptr failure;
    std::thread engine_thread([&] {
      try {
        node.run(stop);
      } catch (...) {
        failure = std::current_exception();
      }
    });
    std::atomic<std::uint64_t> triax_sent{0}, nav_sent{0};
    std::thread sensors;
    if (self_test) sensors = std::thread([&] { publish_samples(domain, triax_sent, nav_sent); });

    // 3. The host's own loop: poll the status (thread-safe) — a ROS 2 diagnostic, a MOOS Notify().
    const auto start = std::chrono::steady_clock::now();
    io::OnboardStatus s;
    bool sensors_done = !self_test;
    while (std::chrono::steady_clock::now() - start < std::chrono::duration<double>(seconds)) {
      std::this_thread::sleep_for(500ms);
      s = node.status();
      std::printf("status: phase %d, triax %llu, nav %llu, outputs %llu, publishers %d/%d, health %s\n",
                  static_cast<int>(s.phase), static_cast<unsigned long long>(s.triax_received),
                  static_cast<unsigned long long>(s.nav_received), static_cast<unsigned long long>(s.outputs),
                  s.triax_publishers, s.nav_publishers, s.health.c_str());
      if (s.phase == io::OnboardStatus::Phase::kFailed) break;
      if (self_test && !sensors_done && triax_sent == 2000 && s.triax_received >= triax_sent &&
          s.nav_received >= nav_sent)
        sensors_done = true;
      if (self_test && sensors_done) break;
    }

    // 4. Stop: request, then join (run() writes the filter's tail, the last checkpoint and summary.json).
    stop.request_stop();
    engine_thread.join();
    if (sensors.joinable()) sensors.join();
    if (failure) std::rethrow_exception(failure);
    s = node.status();
    std::printf("stopped: triax %llu, nav %llu received; %llu outputs in %s\n",
                static_cast<unsigned long long>(s.triax_received), static_cast<unsigned long long>(s.nav_received),
                static_cast<unsigned long long>(s.outputs), out.c_str());
    if (self_test && (s.triax_received != triax_sent || s.nav_received != nav_sent || triax_sent != 2000)) {
      std::fprintf(stderr, "self-test: sent %llu triax / %llu nav, received %llu / %llu\n",
                   static_cast<unsigned long long>(triax_sent.load()), static_cast<unsigned long long>(nav_sent.load()),
                   static_cast<unsigned long long>(s.triax_received), static_cast<unsigned long long>(s.nav_received));
      return 1;
    }
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "embed_onboard: %s\n", e.what());
    return 1;
  }
}
