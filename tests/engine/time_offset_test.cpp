// engine::estimate_time_offset on inputs it cannot use: it refuses with a reason (reliable = false) instead
// of computing its window from a negative or zero triax interval (UB before: 60 / dt_mean < 0 converted to
// size_t, found by UBSan on a reversed triax file in tests/cli/process_checks_test.cpp).

#include "auvgrav/engine/time_offset.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <vector>

namespace {

using auvgrav::NavSample;
using auvgrav::TriaxSample;

constexpr std::int64_t kT0_ns = 1'780'000'000'000'000'000;

std::vector<NavSample> nav_10hz(int n) {
  std::vector<NavSample> v(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    v[static_cast<std::size_t>(i)].t_ns = kT0_ns + i * 100'000'000LL;
    v[static_cast<std::size_t>(i)].depth_m = 100.0 + 0.5 * (i % 20);
  }
  return v;
}

std::vector<TriaxSample> triax_1hz(int n, std::int64_t step_ns) {
  std::vector<TriaxSample> v(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    v[static_cast<std::size_t>(i)].t_ns = kT0_ns + i * step_ns;
    v[static_cast<std::size_t>(i)].v_mps2 = 9.8 + 1e-4 * (i % 7);
  }
  return v;
}

TEST(TimeOffset, ReversedTriaxIsRefusedWithTheReason) {
  const auto r = auvgrav::engine::estimate_time_offset(triax_1hz(300, -1'000'000'000LL), nav_10hz(3000), 2.0, 0.16);
  EXPECT_FALSE(r.reliable);
  EXPECT_EQ(r.offset_s, 0.0);
  EXPECT_NE(r.message.find("do not increase"), std::string::npos) << r.message;
}

TEST(TimeOffset, TriaxAtOneTimeIsRefusedWithTheReason) {
  const auto r = auvgrav::engine::estimate_time_offset(triax_1hz(300, 0), nav_10hz(3000), 2.0, 0.16);
  EXPECT_FALSE(r.reliable);
  EXPECT_NE(r.message.find("do not increase"), std::string::npos) << r.message;
}

TEST(TimeOffset, TooFewSamplesIsRefusedWithTheReason) {
  const auto r = auvgrav::engine::estimate_time_offset(triax_1hz(50, 1'000'000'000LL), nav_10hz(3000), 2.0, 0.16);
  EXPECT_FALSE(r.reliable);
  EXPECT_NE(r.message.find("too few"), std::string::npos) << r.message;
}

}  // namespace
