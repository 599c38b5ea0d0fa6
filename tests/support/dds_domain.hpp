// DDS domain ids for tests: reserved with a lock file so that tests running in parallel (ctest -j), and
// runs by other people on the same host, never share one. A reliable KEEP_ALL writer waits for every
// matched reader, so a foreign reader on "our" domain (another run whose consumer stopped taking) holds
// a test's publisher back; pid-based ids alone collided (tests/dds/dds_process_test.cpp, the burst).
//
// Ranges: tests/dds 100..199 (25 per suite), the burst 20..59, tests/dds_interop 60..94,
// tests/dds_cli 200..224, tools/main-job.sh 225..232 (flock(1) on the same lock files; 232 is the largest id DDS maps to UDP ports).
#pragma once

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <algorithm>
#include <map>
#include <stdexcept>
#include <string>
#include <tuple>
#include <vector>

namespace auvgrav::test {

/// The first id in first..last, starting at a pid-based offset and skipping `avoid`, whose lock file
/// /tmp/auvgrav_dds_domain_<id>.lock this process can flock() exclusively. The lock is held until the
/// process exits (the descriptor is never closed). -1 when every id is taken.
inline int reserve_dds_domain(int first, int last, const std::vector<int>& avoid = {}) {
  const int n = last - first + 1;
  for (int k = 0; k < n; ++k) {
    const int d = first + static_cast<int>((::getpid() + k) % n);
    if (std::find(avoid.begin(), avoid.end(), d) != avoid.end()) continue;
    const std::string path = "/tmp/auvgrav_dds_domain_" + std::to_string(d) + ".lock";
    const int fd = ::open(path.c_str(), O_RDWR | O_CREAT, 0666);
    if (fd < 0) continue;
    if (::flock(fd, LOCK_EX | LOCK_NB) == 0) return d;
    ::close(fd);
  }
  return -1;
}

/// reserve_dds_domain(first, last) once per `key` in this process, the same id on every later call (so that
/// a test's publisher and subscriber, configured separately, meet). @throws std::runtime_error when every
/// id in the range is taken.
inline int reserved_dds_domain(int first, int last, int key) {
  static std::map<std::tuple<int, int, int>, int> reserved;
  const auto k = std::make_tuple(first, last, key);
  auto it = reserved.find(k);
  if (it == reserved.end()) {
    const int d = reserve_dds_domain(first, last);
    if (d < 0)
      throw std::runtime_error("no free DDS domain id in " + std::to_string(first) + ".." + std::to_string(last) +
                               " (/tmp/auvgrav_dds_domain_*.lock)");
    it = reserved.emplace(k, d).first;
  }
  return it->second;
}

}  // namespace auvgrav::test
