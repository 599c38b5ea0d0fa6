// TEST ONLY: AUVGRAV_TEST_DDS_FAULTS (dds_test_faults.hpp).
#include "dds_test_faults.hpp"

#include <fastdds/rtps/transport/test_UDPv4TransportDescriptor.h>

#include <sys/stat.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <mutex>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>

namespace auvgrav::io::detail {

namespace {

constexpr const char* kVar = "AUVGRAV_TEST_DDS_FAULTS";

// The partition flag: one watcher thread per process (detached, lives as long as the process) sets it
// while the file exists; the shim's filter reads it for every message sent.
std::atomic<bool> g_partitioned{false};

void start_partition_watcher(const std::string& file) {
  static std::once_flag once;
  std::call_once(once, [file] {
    std::thread([file] {
      bool last = false;
      for (;;) {
        struct stat st {};
        const bool now = ::stat(file.c_str(), &st) == 0;
        g_partitioned.store(now, std::memory_order_relaxed);
        if (now != last) {
          std::fprintf(stderr, "auvgrav: TEST %s: partition %s\n", kVar, now ? "on (sending nothing)" : "off");
          last = now;
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(10));
      }
    }).detach();
  });
}

double number(const std::string& item, const std::string& value) {
  char* end = nullptr;
  const double v = std::strtod(value.c_str(), &end);
  if (value.empty() || end == nullptr || *end != '\0' || !(v >= 0)) {
    throw std::invalid_argument(std::string(kVar) + ": '" + item + "' needs a number >= 0");
  }
  return v;
}

}  // namespace

void apply_test_faults(eprosima::fastdds::dds::DomainParticipantQos& qos, bool loopback_only) {
  const char* env = std::getenv(kVar);
  if (env == nullptr || *env == '\0') return;
  auto shim = std::make_shared<eprosima::fastdds::rtps::test_UDPv4TransportDescriptor>();
  if (loopback_only) shim->interfaceWhiteList = {"127.0.0.1"};
  std::istringstream in(env);
  std::string item;
  std::string partition_file;
  while (std::getline(in, item, ',')) {
    const auto eq = item.find('=');
    const std::string key = item.substr(0, eq), value = eq == std::string::npos ? "" : item.substr(eq + 1);
    if (key == "drop") {
      const double p = number(item, value);
      if (p > 100) throw std::invalid_argument(std::string(kVar) + ": '" + item + "': a percentage 0..100");
      shim->percentageOfMessagesToDrop = static_cast<std::uint8_t>(p);
    } else if (key == "lease_s") {
      const double s = number(item, value);
      if (s < 0.5) throw std::invalid_argument(std::string(kVar) + ": '" + item + "': at least 0.5 s");
      auto& d = qos.wire_protocol().builtin.discovery_config;
      const auto ms = static_cast<std::int64_t>(s * 1000);
      d.leaseDuration = eprosima::fastrtps::Duration_t(static_cast<std::int32_t>(ms / 1000),
                                                       static_cast<std::uint32_t>((ms % 1000) * 1000000));
      const std::int64_t a = ms / 4;
      d.leaseDuration_announcementperiod = eprosima::fastrtps::Duration_t(
          static_cast<std::int32_t>(a / 1000), static_cast<std::uint32_t>((a % 1000) * 1000000));
    } else if (key == "partition_file") {
      if (value.empty()) throw std::invalid_argument(std::string(kVar) + ": 'partition_file=' needs a path");
      partition_file = value;
    } else {
      throw std::invalid_argument(std::string(kVar) + ": unknown item '" + item +
                                  "' (drop=P, lease_s=S, partition_file=F; test only)");
    }
  }
  const bool need_shim = shim->percentageOfMessagesToDrop > 0 || !partition_file.empty();
  if (!partition_file.empty()) {
    start_partition_watcher(partition_file);
    shim->messages_filter_ = [](eprosima::fastrtps::rtps::CDRMessage_t&) {
      return g_partitioned.load(std::memory_order_relaxed);
    };
  }
  if (need_shim) {
    qos.transport().use_builtin_transports = false;
    qos.transport().user_transports.clear();
    qos.transport().user_transports.push_back(shim);
  }
  std::fprintf(stderr, "auvgrav: TEST ONLY: %s=%s%s\n", kVar, env,
               need_shim ? " (Fast DDS test_UDPv4 shim transport)" : "");
}

}  // namespace auvgrav::io::detail
