#pragma once
// Helpers shared by the tests/dds/*_test.cpp executables: a domain id away from other test processes,
// /dev/shm hygiene, bit-exact comparisons of the plain sample structs.

#include "../support/dds_domain.hpp"

#include <dirent.h>
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <set>
#include <string>
#include <vector>

#include "auvgrav/engine/track.hpp"
#include "auvgrav/models/samples.hpp"

namespace auvgrav::test {

/// Which test executable asks (each gets its own block of 25 domain ids, so the dds tests never meet
/// each other when ctest runs them in parallel).
enum class Suite { kPubSub = 0, kProcess = 1, kSecurity = 2, kSpare = 3 };

/// A domain id in 100..199 from the suite's block of 25, reserved for this process with a lock file
/// (../support/dds_domain.hpp), one per (suite, offset 0..4) and the same on every call, so that a
/// publisher and a subscriber configured separately meet, and no other run on this host is on it.
inline int test_domain(Suite suite, int offset = 0) {
  const int first = 100 + 25 * static_cast<int>(suite);
  return reserved_dds_domain(first, first + 24, offset % 5);
}

inline bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

inline bool identical(const TriaxSample& a, const TriaxSample& b) {
  return a.t_ns == b.t_ns && same_bits(a.ax_mps2, b.ax_mps2) && same_bits(a.ay_mps2, b.ay_mps2) &&
         same_bits(a.az_mps2, b.az_mps2) && same_bits(a.v_mps2, b.v_mps2) && same_bits(a.temp_degC, b.temp_degC) &&
         a.seq == b.seq && a.status == b.status;
}

inline bool identical(const NavSample& a, const NavSample& b) {
  return a.t_ns == b.t_ns && same_bits(a.lat_deg, b.lat_deg) && same_bits(a.lon_deg, b.lon_deg) &&
         same_bits(a.depth_m, b.depth_m) && same_bits(a.v_east_mps, b.v_east_mps) &&
         same_bits(a.v_north_mps, b.v_north_mps) && same_bits(a.v_up_mps, b.v_up_mps) &&
         same_bits(a.heading_deg, b.heading_deg) && same_bits(a.pitch_deg, b.pitch_deg) &&
         same_bits(a.roll_deg, b.roll_deg) && a.quality == b.quality;
}

inline bool identical(const engine::TrackPoint& a, const engine::TrackPoint& b) {
  return a.t_ns == b.t_ns && same_bits(a.lat_deg, b.lat_deg) && same_bits(a.lon_deg, b.lon_deg) &&
         same_bits(a.depth_m, b.depth_m) && a.line_id == b.line_id && same_bits(a.heading_deg, b.heading_deg) &&
         same_bits(a.speed_mps, b.speed_mps) && same_bits(a.g_obs_mps2, b.g_obs_mps2) &&
         same_bits(a.kinematic_mps2, b.kinematic_mps2) && same_bits(a.eotvos_mps2, b.eotvos_mps2) &&
         same_bits(a.gamma_surface_mps2, b.gamma_surface_mps2) && same_bits(a.free_water_mps2, b.free_water_mps2) &&
         same_bits(a.tide_mps2, b.tide_mps2) && same_bits(a.drift_mps2, b.drift_mps2) &&
         same_bits(a.thermal_mps2, b.thermal_mps2) && same_bits(a.anomaly_mps2, b.anomaly_mps2) &&
         same_bits(a.sigma_mps2, b.sigma_mps2) && same_bits(a.half_wavelength_m, b.half_wavelength_m) &&
         a.flags == b.flags;
}

/// Distinct, awkward values per index: negative zero, subnormals, extremes, many mantissa bits.
inline TriaxSample make_triax(std::uint32_t i) {
  TriaxSample s;
  s.t_ns = 1717171717000000000LL + static_cast<std::int64_t>(i) * 10000000LL + 7;
  s.ax_mps2 = (i % 7 == 0) ? -0.0 : 1e-3 * i + 0.1234567890123456789;
  s.ay_mps2 = (i % 11 == 0) ? 4.9406564584124654e-324 : -2.5e-4 * i - 1.0 / 3.0;
  s.az_mps2 = 9.80665 + 1e-9 * i;
  s.v_mps2 = (i % 13 == 0) ? 1.7976931348623157e308 : 9.81 + 1e-12 * i;
  s.temp_degC = 4.25 - 1e-5 * i;
  s.seq = 0xFFFFFF00u + i;  // wraps during long runs
  s.status = (i % 5 == 0) ? kTriaxStatusClipped : 0u;
  return s;
}

inline NavSample make_nav(std::uint32_t i) {
  NavSample s;
  s.t_ns = 1717171717000000000LL + static_cast<std::int64_t>(i) * 20000000LL + 3;
  s.lat_deg = -89.999999999 + 1e-7 * i;
  s.lon_deg = 179.99999999 - 1e-7 * i;
  s.depth_m = 1234.5 + 0.001 * i;
  s.v_east_mps = 1.5 + 1e-4 * i;
  s.v_north_mps = -0.25;
  s.v_up_mps = (i % 3 == 0) ? -0.0 : 1e-3;
  s.heading_deg = 359.9999;
  s.pitch_deg = -1.25 + 1e-6 * i;
  s.roll_deg = 0.5;
  s.quality = i % 4;
  return s;
}

inline engine::TrackPoint make_track(int i) {
  engine::TrackPoint p;
  p.t_ns = 1717171717000000000LL + static_cast<std::int64_t>(i) * 10000000000LL;
  p.lat_deg = 54.123456789 + 1e-6 * i;
  p.lon_deg = 10.987654321;
  p.depth_m = 250.0 + i;
  p.line_id = i % 2 == 0 ? -1 : 2147483647;
  p.heading_deg = 90.0;
  p.speed_mps = 1.543;
  p.g_obs_mps2 = 9.8144321 + 1e-8 * i;
  p.kinematic_mps2 = -1.2e-4;
  p.eotvos_mps2 = 3.4e-5;
  p.gamma_surface_mps2 = 9.8145678;
  p.free_water_mps2 = -5.9e-4;
  p.tide_mps2 = 1.1e-6;
  p.drift_mps2 = 2e-6;
  p.thermal_mps2 = -3e-7;
  p.anomaly_mps2 = 2.5e-4;
  p.sigma_mps2 = 1e-5;
  p.half_wavelength_m = 231.45;
  p.flags = engine::kFlagFilterEdge | engine::kFlagTurn;
  return p;
}

/// Names in /dev/shm that Fast DDS creates (shared-memory transport ports/segments, data sharing).
inline std::set<std::string> fastdds_shm_entries() {
  std::set<std::string> out;
  if (DIR* d = opendir("/dev/shm")) {
    while (dirent* e = readdir(d)) {
      const std::string n = e->d_name;
      if (n.rfind("fastrtps_", 0) == 0 || n.rfind("fast_datasharing", 0) == 0 || n.rfind("sem.fastrtps_", 0) == 0) {
        out.insert(n);
      }
    }
    closedir(d);
  }
  return out;
}

/// True if any process maps /dev/shm/<name> (i.e. the segment is in use, not a leftover).
inline bool shm_in_use(const std::string& name) {
  const std::string needle = "/dev/shm/" + name;
  DIR* proc = opendir("/proc");
  if (proc == nullptr) return true;  // cannot tell: treat as in use, never delete
  bool used = false;
  while (!used) {
    dirent* e = readdir(proc);
    if (e == nullptr) break;
    if (e->d_name[0] < '0' || e->d_name[0] > '9') continue;
    std::ifstream maps(std::string("/proc/") + e->d_name + "/maps");
    std::string line;
    while (std::getline(maps, line)) {
      if (line.find(needle) != std::string::npos) {
        used = true;
        break;
      }
    }
  }
  closedir(proc);
  return used;
}

/// Removes the Fast DDS /dev/shm entries created since `before` that no process maps any more.
/// Returns the names it removed.
inline std::vector<std::string> remove_shm_leftovers(const std::set<std::string>& before) {
  std::vector<std::string> removed;
  auto strip_suffix = [](std::string& s, const std::string& suffix) {
    if (s.size() > suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0) {
      s.resize(s.size() - suffix.size());
    }
  };
  for (const auto& n : fastdds_shm_entries()) {
    if (before.count(n) != 0) continue;
    // Lock files ("…_el", "…_sl") and the port semaphore ("sem.…_mutex") belong to the segment or
    // port file of the same base name, which is mapped while in use.
    std::string base = n;
    if (base.rfind("sem.", 0) == 0) base = base.substr(4);
    for (const char* suffix : {"_el", "_sl", "_mutex"}) strip_suffix(base, suffix);
    if (shm_in_use(base)) continue;
    if (::unlink(("/dev/shm/" + n).c_str()) == 0) removed.push_back(n);
  }
  return removed;
}

/// Call first thing in a test program (before any DDS object exists): remembers the Fast DDS entries
/// of /dev/shm and, at exit — after Fast DDS's own singletons are gone, since it is registered before
/// they are constructed — removes the new ones nobody maps (those of a killed child, say).
inline void clean_shm_at_exit() {
  static std::set<std::string> before = fastdds_shm_entries();
  std::atexit([] {
    const auto removed = remove_shm_leftovers(before);
    if (!removed.empty()) std::printf("removed %zu stale Fast DDS /dev/shm entries\n", removed.size());
  });
}

}  // namespace auvgrav::test
