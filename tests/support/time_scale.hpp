// How much longer the tests' wall-clock bounds are in this build: AUVGRAV_TEST_TIME_SCALE (a number >= 1;
// 1 when unset or not a number >= 1). The sanitizer build sets it for every test
// (cmake/AuvgravHelpers.cmake, auvgrav_sanitizer_test_environment): under ASan + UBSan a process starts and
// runs several times slower, so an idle bound tuned on Release (e.g. `live --idle-exit-s 3` outliving the
// gap between two publishers) would fire early. Only bounds on waiting scale; no assertion on a result does.
#pragma once

#include <cmath>
#include <cstdlib>
#include <string>

namespace auvgrav::test {

inline double time_scale() {
  const char* e = std::getenv("AUVGRAV_TEST_TIME_SCALE");
  if (e == nullptr) return 1.0;
  char* end = nullptr;
  const double v = std::strtod(e, &end);
  return end != e && *end == '\0' && std::isfinite(v) && v >= 1.0 ? v : 1.0;
}

/// `seconds` times time_scale(), as a command-line argument (e.g. for --idle-exit-s).
inline std::string scaled_seconds_arg(double seconds) { return std::to_string(seconds * time_scale()); }

}  // namespace auvgrav::test
