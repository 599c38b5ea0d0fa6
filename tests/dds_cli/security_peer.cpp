// auvgrav_security_peer — a DDS participant for tests/dds_cli/security_live_test.cpp: an intruder that tries to
// inject triax/nav samples into `auvgrav live` and to read its gravity output, or the authorised monitor that
// reads the gravity. It uses the library's own participant code (io::DdsNode, DdsSecurity::from_dir), so the
// only difference between an intruder and a legitimate peer is its security folder.
//
//   auvgrav_security_peer --domain D --transport udp-loopback|shm [--security DIR] [--publish-triax]
//                         [--publish-nav] [--read-gravity] [--ready-file F] [--duration-s S]
//                         [--clock-offset-s S]
//
// Publishes one sample per 20 ms on each --publish-* topic (triax seq from 900000, so an injected one is
// recognisable), reads gravity, until --duration-s or SIGTERM/SIGINT. --ready-file is created once every
// requested endpoint exists and, with --read-gravity, a gravity publisher is matched. Prints one JSON object:
//   participant        "ok" or "refused" (Fast DDS refused to create it: the message is in participant_error)
//   <topic>_endpoint   "ok" or "refused" (the local access control refused the writer/reader), per topic asked
//   <topic>_published, <topic>_max_matched   samples written, most readers matched at once
//   gravity_received, gravity_max_publishers
// Exit 0 whatever was refused (the test judges); 2 on bad usage.
//
// --clock-offset-s S shifts the calendar clock this process's certificate and permission checks read by S
// seconds (negative: in the past), so that a participant holding a certificate that has already expired
// still accepts it itself and the test can check that *live* refuses it. OpenSSL 3.0 (X509_verify_cert,
// PKCS7_verify) and Fast DDS 2.9's access control take the time of day from time(); this program defines
// time() (exported: tests/CMakeLists.txt), which the dynamic linker binds those libraries' calls to. The
// RTPS timestamps and std::chrono (clock_gettime) are not shifted. (libfaketime did this before; it cannot
// start inside an ASan process, which intercepts the same clock functions at start-up.)
#include <time.h>

#include <atomic>
#include <csignal>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <memory>
#include <optional>
#include <string>
#include <thread>

#include "auvgrav/io/dds/dds.hpp"

namespace {
std::atomic<long long> g_clock_offset_s{0};
}  // namespace

extern "C" time_t time(time_t* t) {
  timespec ts{};
  clock_gettime(CLOCK_REALTIME, &ts);
  const time_t now = ts.tv_sec + static_cast<time_t>(g_clock_offset_s.load());
  if (t) *t = now;
  return now;
}

namespace {

volatile std::sig_atomic_t g_stop = 0;
extern "C" void on_signal(int) { g_stop = 1; }

std::string json_string(const std::string& s) {
  std::string o = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') o += '\\';
    if (c == '\n') {
      o += "\\n";
      continue;
    }
    o += c;
  }
  return o + "\"";
}

}  // namespace

int main(int argc, char** argv) {
  using namespace auvgrav;
  io::DdsConfig cfg;
  cfg.participant_name = "auvgrav-security-peer";
  cfg.transport = io::DdsConfig::Transport::kUdpLoopback;
  std::string security, ready_file;
  bool pub_triax = false, pub_nav = false, read_gravity = false;
  double duration_s = 30;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) {
        std::cerr << "security_peer: " << a << " needs a value\n";
        std::exit(2);
      }
      return argv[++i];
    };
    if (a == "--domain") cfg.domain_id = std::stoi(value());
    else if (a == "--transport") {
      const std::string t = value();
      cfg.transport = t == "shm" ? io::DdsConfig::Transport::kShm : io::DdsConfig::Transport::kUdpLoopback;
    } else if (a == "--security") security = value();
    else if (a == "--publish-triax") pub_triax = true;
    else if (a == "--publish-nav") pub_nav = true;
    else if (a == "--read-gravity") read_gravity = true;
    else if (a == "--ready-file") ready_file = value();
    else if (a == "--duration-s") duration_s = std::stod(value());
    else if (a == "--clock-offset-s") g_clock_offset_s = std::stoll(value());
    else {
      std::cerr << "security_peer: unknown argument " << a << "\n";
      return 2;
    }
  }
  std::signal(SIGTERM, on_signal);
  std::signal(SIGINT, on_signal);

  std::string out = "{";
  auto add = [&](const std::string& k, const std::string& v) {
    if (out.size() > 1) out += ",";
    out += json_string(k) + ":" + v;
  };
  std::optional<io::DdsNode> node;
  try {
    if (!security.empty()) cfg.security = io::DdsSecurity::from_dir(security);
    node.emplace(cfg);
    add("participant", json_string("ok"));
    add("security_enabled", node->security_enabled() ? "true" : "false");
  } catch (const std::exception& e) {
    add("participant", json_string("refused"));
    add("participant_error", json_string(e.what()));
    std::cout << out << "}\n";
    return 0;
  }
  auto refused = [&](const std::string& topic, const std::exception& e) {
    add(topic + "_endpoint", json_string("refused"));
    add(topic + "_error", json_string(e.what()));
  };
  std::unique_ptr<io::TriaxWriter> triax;
  std::unique_ptr<io::NavWriter> nav;
  std::unique_ptr<io::GravitySubscriber> gravity;
  if (pub_triax) {
    try {
      triax = std::make_unique<io::TriaxWriter>(*node);
      add("triax_endpoint", json_string("ok"));
    } catch (const std::exception& e) {
      refused("triax", e);
    }
  }
  if (pub_nav) {
    try {
      nav = std::make_unique<io::NavWriter>(*node);
      add("nav_endpoint", json_string("ok"));
    } catch (const std::exception& e) {
      refused("nav", e);
    }
  }
  if (read_gravity) {
    try {
      gravity = std::make_unique<io::GravitySubscriber>(*node);
      add("gravity_endpoint", json_string("ok"));
    } catch (const std::exception& e) {
      refused("gravity", e);
    }
  }

  std::uint64_t triax_published = 0, nav_published = 0, gravity_received = 0;
  int triax_max = 0, nav_max = 0, gravity_max = 0;
  bool ready = false;
  const auto t_end = std::chrono::steady_clock::now() + std::chrono::duration<double>(duration_s);
  const std::int64_t t0_ns =
      std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch()).count();
  std::uint32_t k = 0;
  while (!g_stop && std::chrono::steady_clock::now() < t_end) {
    const std::int64_t t_ns = t0_ns + static_cast<std::int64_t>(k) * 20000000LL;
    if (triax) {
      TriaxSample s;
      s.t_ns = t_ns;
      s.seq = 900000 + k;
      s.ax_mps2 = 0.001;
      s.ay_mps2 = -0.002;
      s.az_mps2 = 9.8;
      s.temp_degC = 20;
      if (triax->publish(s)) ++triax_published;
      triax_max = std::max(triax_max, triax->matched_subscribers());
    }
    if (nav) {
      NavSample s;
      s.t_ns = t_ns;
      s.lat_deg = 36.8;
      s.lon_deg = -122.0;
      if (nav->publish(s)) ++nav_published;
      nav_max = std::max(nav_max, nav->matched_subscribers());
    }
    if (gravity) {
      io::Received<engine::TrackPoint> p;
      while (gravity->poll(p, std::chrono::milliseconds(0))) ++gravity_received;
      gravity_max = std::max(gravity_max, gravity->publishers());
    }
    ++k;
    if (!ready && !ready_file.empty() && (!read_gravity || gravity_max > 0 || !gravity)) {
      std::ofstream(ready_file) << "ready\n";
      ready = true;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  if (gravity) {  // what is still queued
    io::Received<engine::TrackPoint> p;
    while (gravity->poll(p, std::chrono::milliseconds(200))) ++gravity_received;
  }
  if (triax) {
    add("triax_published", std::to_string(triax_published));
    add("triax_max_matched", std::to_string(triax_max));
  }
  if (nav) {
    add("nav_published", std::to_string(nav_published));
    add("nav_max_matched", std::to_string(nav_max));
  }
  if (gravity) {
    add("gravity_received", std::to_string(gravity_received));
    add("gravity_max_publishers", std::to_string(gravity_max));
  }
  std::cout << out << "}\n";
  return 0;
}
